"""Goals as plain tables, for files and study specs: ``{"kind": "Axis", "local_axis": [0, 0, 1],
"direction": [0, 0, -1]}``. A kind is its class name (any case); the keys are its
constructor's keyword names, lengths in m and angles in rad. :func:`goal_from_mapping` reads
one (a ValueError saying what is wrong and what the kind takes), :func:`goal_mapping` writes
one back (canonical: the class name, lists of floats, defaults left out), and the two round
trip. A Clearance's ``scene`` is a cuRobo world file's path in a table
(``{"kind": "Clearance", "scene": "table.yml", "margin": 0.01}``), read when the goal is made
and written back as that path."""

from __future__ import annotations

import inspect
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from eosma.objectives.goals.base import Goal


def _kinds() -> dict[str, type[Goal]]:
    from eosma.objectives.goals import KINDS

    return {k.__name__.lower(): k for k in KINDS}


def _parameters(cls: type[Goal]) -> Mapping[str, inspect.Parameter]:
    return inspect.signature(cls).parameters


def goal_from_mapping(entry: Any, where: str, dof: int, lower: np.ndarray,
                      upper: np.ndarray) -> Goal:
    """The goal of table ``entry``, checked for an arm of ``dof`` joints with these limits;
    ``where`` names it in the error."""
    kinds = _kinds()
    names = ", ".join(k.__name__ for k in kinds.values())
    if not isinstance(entry, Mapping):
        raise ValueError(f"{where} is {json.dumps(entry, default=str)[:40]}, not a table; give "
                         f"kind = one of {names} and its keys")
    kind = entry.get("kind")
    if kind is None:
        raise ValueError(f"{where} has no kind; give kind = one of {names}")
    cls = kinds.get(kind.lower()) if isinstance(kind, str) else None
    if cls is None:
        raise ValueError(f"{where}: unknown kind {kind!r}; the kinds are {names}")
    params = _parameters(cls)
    keys = {k: v for k, v in entry.items() if k != "kind"}
    unknown = [k for k in keys if k not in params]
    if unknown:
        raise ValueError(f"{where} ({cls.__name__}): unknown key {unknown[0]!r}; "
                         f"{cls.__name__} takes {', '.join(params)}")
    missing = [k for k, p in params.items()
               if p.default is inspect.Parameter.empty and k not in keys]
    if missing:
        raise ValueError(f"{where} ({cls.__name__}) needs {' and '.join(missing)}; "
                         f"{cls.__name__} takes {', '.join(params)}")
    try:
        if cls.__name__ == "Clearance":
            keys = _scene_file(keys, where)
        goal = cls(**keys)
        goal.encode(dof, lower, upper)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"{where} ({cls.__name__}): {exc} (lengths in m, angles in rad)") \
            from None
    return goal


def _scene_file(keys: dict, where: str) -> dict:
    """A Clearance's keys with its ``scene`` path read as a Scene that remembers the path."""
    from eosma.collision.scene import Scene

    path = keys.get("scene")
    if not isinstance(path, str):
        raise ValueError(f"scene must be the path of a cuRobo world YAML file, got "
                         f"{json.dumps(path, default=str)[:40]}")
    scene = Scene.from_yaml(Path(path))
    scene.source = path
    return {**keys, "scene": scene}


def _plain(value: Any) -> Any:
    if isinstance(value, tuple):  # link names
        return list(value)
    if hasattr(value, "add_box"):  # a Scene: the file it came from
        source = getattr(value, "source", None)
        if source is None:
            raise ValueError("a Clearance whose scene was built in Python has no file to name "
                             "in a goals table; read it with Scene.from_yaml(path)")
        return source
    if isinstance(value, np.ndarray | np.generic):
        return value.tolist()
    if hasattr(value, "as_matrix"):  # a SciPy Rotation
        return value.as_matrix().tolist()
    return value


def _same(default: Any, value: Any) -> bool:
    if default is None or value is None or isinstance(default, str):
        return default == value
    try:
        return bool(np.array_equal(np.asarray(default, float), np.asarray(value, float)))
    except (TypeError, ValueError):
        return False


def goal_mapping(goal: Goal) -> dict[str, Any]:
    """``goal`` as a JSON-ready table that :func:`goal_from_mapping` reads back to an equal
    goal (keys at their default are left out)."""
    cls = type(goal)
    out: dict[str, Any] = {"kind": cls.__name__}
    for name, p in _parameters(cls).items():
        value = _plain(getattr(goal, "q" if name == "q_from" else name))
        if p.default is not inspect.Parameter.empty and _same(p.default, value):
            continue
        out[name] = value
    return out
