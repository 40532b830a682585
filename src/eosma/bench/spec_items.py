"""The items of an experiment spec: its algorithm entries and its targets, and the value checks
every part of a spec shares (each failure a :class:`~eosma.bench.errors.SpecError` saying what
and where)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from eosma.bench.errors import SpecError

RESERVED_PARAMS = ("pop_size", "max_iter", "archive_size")  # set for a whole spec
_ALGORITHM_KEYS = ("name", "label", "params")

# What one experiment may hold: its targets and tasks live in memory in the parent
MAX_TARGETS = 1_000_000
MAX_TASKS = 2_000_000


def integer(value: Any, what: str, minimum: int, maximum: int | None = None) -> int:
    """``value`` as an integer in [minimum, maximum]."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise SpecError(f"{what} must be an integer, got {value!r}")
    if value < minimum:
        raise SpecError(f"{what} must be at least {minimum}, got {value}")
    if maximum is not None and value > maximum:
        raise SpecError(f"{what} must be at most {maximum:,}, got {value:,}")
    return value


def number(value: Any, what: str) -> float:
    """``value`` as a finite float."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise SpecError(f"{what} must be a finite number, got {value!r}")
    return float(value)


def check_keys(data: Mapping[str, Any], allowed: Sequence[str], where: str) -> None:
    """A SpecError naming the keys of ``data`` that are not ``allowed``."""
    unknown = sorted(set(data) - set(allowed))
    if unknown:
        raise SpecError(f"unknown key{'s' if len(unknown) > 1 else ''} {', '.join(unknown)} in "
                        f"{where}; allowed: {', '.join(allowed)}")


def canonical_algorithm(name: Any, multiobjective: bool = False) -> str:
    """The registry's spelling of a single-objective IK method (eosma's EOSMA-LM, one of
    ``register_ik_method`` or an algorithm of the registry) or, with ``multiobjective``, a
    multi-objective one (eosma's MOEOSMA-LM included), or a :class:`SpecError`."""
    from eosma.ik.methods import ik_method_names

    names = ik_method_names(multiobjective=bool(multiobjective))
    if not isinstance(name, str):
        raise SpecError(f"algorithm name must be a string, got {name!r}")
    found = {n.upper(): n for n in names}.get(name.upper())
    if found is None:
        kind = "multi-objective" if multiobjective else "single-objective"
        raise SpecError(f"unknown algorithm {name!r}; available ({kind}): {', '.join(names)}")
    return found


@dataclass(frozen=True)
class AlgorithmEntry:
    """One algorithm of a spec: registry ``method``, unique ``label``, parameter overrides."""

    method: str
    label: str
    params: Mapping[str, float] = field(default_factory=dict)

    @classmethod
    def parse(cls, item: Any, where: str, multiobjective: bool = False,
              stored: bool = False) -> AlgorithmEntry:
        """An entry from a name or a table; ``stored``: from a store, whose names are
        canonical already (so a report needs no plugin that ran the study)."""
        def canonical(name: Any) -> str:
            if stored and isinstance(name, str):
                return name
            return canonical_algorithm(name, multiobjective)

        if isinstance(item, str):
            method = canonical(item)
            return cls(method, method)
        if not isinstance(item, Mapping):
            raise SpecError(f"{where} must be a name or a table with name, label, params")
        check_keys(item, _ALGORITHM_KEYS, where)
        if "name" not in item:
            raise SpecError(f"{where} needs a name")
        method = canonical(item["name"])
        label = item.get("label", method)
        if not isinstance(label, str) or not label.strip() or label != label.strip():
            raise SpecError(f"{where}: label must be a non-empty string without outer spaces")
        params = item.get("params", {})
        if not isinstance(params, Mapping):
            raise SpecError(f"{where}: params must be a table of numbers")
        clean = {}
        for key, value in params.items():
            if key in RESERVED_PARAMS:
                raise SpecError(f"{where}: {key} is set for the whole spec, not per algorithm")
            clean[str(key)] = number(value, f"{where}: params.{key}")
        return cls(method, label, dict(sorted(clean.items())))

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.method, "label": self.label, "params": dict(self.params)}


@dataclass(frozen=True)
class TargetSpec:
    """Random targets (``count`` from ``seed``, default the spec seed) or a targets ``file``
    (of which the first ``count`` are used, all when ``count`` is None); or, for bi-objective
    specs, one pose: the paper's ``pose`` (``"P1"`` / ``"P2"``) or six ``values`` (x y z in
    m, Eq. 26 angles α β γ in rad)."""

    count: int | None = 100
    seed: int | None = None
    file: str | None = None
    pose: str | None = None
    values: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        if self.single_pose:
            if (self.count, self.seed, self.file) != (None, None, None):
                raise SpecError("targets: a pose or values is one target; give no count, "
                                "seed or file with it")
            if self.pose is not None and self.values is not None:
                raise SpecError("targets: give a pose name or values, not both")
            if self.pose is not None:
                from eosma.ik.pareto import PAPER_POSES

                # "P2-mo" names Table 8's P2 apart from the simulation's P2 (P2-sim)
                name = str(self.pose).upper().removesuffix("-MO")
                found = {n.upper(): n for n in PAPER_POSES}.get(name)
                if not isinstance(self.pose, str) or found is None:
                    raise SpecError(f"targets.pose must be one of the paper's poses "
                                    f"{', '.join(f'{p}-mo' for p in PAPER_POSES)} (Table 8; "
                                    f"also written {', '.join(PAPER_POSES)}), got "
                                    f"{self.pose!r}")
                object.__setattr__(self, "pose", found)
            else:
                if not isinstance(self.values, list | tuple) or len(self.values) != 6:
                    raise SpecError("targets.values must be 6 numbers: x y z (m) and the "
                                    "Eq. 26 angles α β γ (rad)")
                object.__setattr__(self, "values", tuple(
                    number(v, "targets.values") for v in self.values))
            return
        if self.count is not None:
            integer(self.count, "targets.count", 1, MAX_TARGETS)
        elif self.file is None:
            raise SpecError("targets need a count or a file")
        if self.seed is not None:
            integer(self.seed, "targets.seed", 0)
        if self.file is not None and self.seed is not None:
            raise SpecError("targets: give a seed (random targets) or a file, not both")

    @property
    def single_pose(self) -> bool:
        """One pose given by name or values (the bi-objective experiments' target)."""
        return self.pose is not None or self.values is not None

    def vector(self) -> tuple[float, ...]:
        """The six numbers of a single-pose target (m, rad)."""
        if self.values is not None:
            return self.values
        from eosma.ik.pareto import PAPER_POSES

        assert self.pose is not None, "not a single-pose target"
        return tuple(float(v) for v in PAPER_POSES[self.pose][0])

    def to_dict(self) -> dict[str, Any]:
        if self.single_pose:
            return {"pose": self.pose,
                    "values": None if self.values is None else list(self.values)}
        return {"count": self.count, "seed": self.seed, "file": self.file}


def parse_goals(raw: Any, chain, mode: str, methods: Sequence[str]) -> tuple[dict, ...]:
    """A spec's ``goals`` (a list of tables, TOML ``[[goals]]``, as in ``eosma solve --goals``)
    checked for ``chain`` and canonical (:func:`~eosma.objectives.goals.mapping.goal_mapping`).
    Every target is then a ``Position`` (mode ``"position"``) or ``Pose`` constraint beside
    them; a cost needs methods with the ``goals`` capability, a constraint ``constraints``."""
    from eosma.ik.methods import get_ik_method, ik_method_names
    from eosma.objectives import BIOBJECTIVE
    from eosma.objectives.goals.mapping import goal_from_mapping, goal_mapping

    if mode == BIOBJECTIVE:
        raise SpecError('goals are for single-objective specs, not mode = "biobjective"')
    if not isinstance(raw, list | tuple) or not raw:
        raise SpecError('goals must be a non-empty list of tables, e.g. [[goals]] kind = "Axis" '
                        "local_axis = [0, 0, 1] direction = [0, 0, -1]")
    try:
        goals = [goal_from_mapping(entry, f"goals[{i}]", chain.dof, chain.lower, chain.upper)
                 for i, entry in enumerate(raw)]
    except ValueError as exc:
        raise SpecError(str(exc)) from None
    need = "goals" if any(g.is_cost for g in goals) else "constraints"
    for name in methods:
        caps = get_ik_method(name).capabilities
        if need not in caps and "goals" not in caps:
            what = "costs" if need == "goals" else "constraint goals"
            raise SpecError(f"{name} does not take {what}; methods that do: "
                            f"{', '.join(ik_method_names(capability=need))}")
    return tuple(goal_mapping(g) for g in goals)
