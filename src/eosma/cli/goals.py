"""The goal options of ``eosma solve`` (``--axis``, ``--position-box``, ``--orientation-cone``,
``--look-at``, ``--maximize``, ``--posture``, ``--goals FILE``): the list of
:mod:`eosma.goals` a command line stands for, and one line per goal at the answer.

The target's constraint comes first (a :class:`~eosma.goals.Pose`, or a
:class:`~eosma.goals.Position` with ``--position-box`` and an
:class:`~eosma.goals.Orientation` with ``--orientation-cone``), then ``--axis``, ``--look-at``
and the file's goals in its order, then the costs. Options are in ``--length-unit`` and
``--angle-unit``; a goals file is in m and rad."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from eosma.cli.common import LENGTH_UNITS, joint_values, refuse_without
from eosma.cli.io import InputError, distances, read_json, read_text

# The goal options (argparse dests), in the order the help lists them
GOAL_OPTIONS = ("axis", "axis_cone", "position_box", "box_frame", "orientation_cone", "look_at",
                "look_axis", "maximize", "posture", "goals", "scene", "margin", "ignore_world")
_NEEDS = {"axis_cone": "axis", "box_frame": "position_box", "look_axis": "look_at",
          "margin": "scene", "ignore_world": "scene"}
_TARGET_OPTIONS = ("target", "matrix_json", "quat", "rpy", "euler")
GOAL_FILE_TYPES = (".toml", ".json")
MAXIMIZE = ("manipulability", "margin")
_ORIENTATION_OPTIONS = "--quat, --rpy, --euler or --matrix-json"


def option(dest: str) -> str:
    return "--" + dest.replace("_", "-")


def given_goal_options(args: argparse.Namespace) -> list[str]:
    """The goal options on the command line, as written (``--axis``, …)."""
    return [option(d) for d in GOAL_OPTIONS if getattr(args, d, None) is not None]


def has_target(args: argparse.Namespace) -> bool:
    return any(getattr(args, o, None) is not None for o in _TARGET_OPTIONS)


def check_goal_options(args: argparse.Namespace, given: list[str], method) -> None:
    """What goes with the goal options, before any file is read (``method``: the
    :class:`~eosma.ik.IKMethod` of ``--method``, which must take goals)."""
    refuse_without(method, "goals", given[0] + " goes with --method {methods} (the methods "
                                    "that take goals), not --method {method}; drop --method")
    if args.metric is not None and args.metric not in method.metrics:
        raise InputError(f"{given[0]} solves with {method.name}, which uses the "
                         f"{' or '.join(method.metrics)} rotation error; drop --metric "
                         f"{args.metric}")
    for dest, needs in _NEEDS.items():
        if getattr(args, dest) is not None and getattr(args, needs) is None:
            raise InputError(f"{option(dest)} goes with {option(needs)}")
    if not has_target(args):
        for dest in ("position_box", "orientation_cone"):
            if getattr(args, dest) is not None:
                raise InputError(f"{option(dest)} loosens the target: give --target X Y Z (with "
                                 f"{_ORIENTATION_OPTIONS} for --orientation-cone)")
        if args.mode is not None:
            raise InputError("--mode goes with a target (--target or --matrix-json)")


def _angle(value: float, what: str, unit: str) -> float:
    """A cone's half-angle in rad, in [0, π]."""
    rad = math.radians(value) if unit == "deg" else float(value)
    if not rad <= math.pi:
        hint = "; did you mean --angle-unit deg?" if unit == "rad" else ""
        raise InputError(f"{what} must be at most 180° (π rad), got {value:g} {unit}{hint}")
    return rad


def _direction(values, what: str) -> np.ndarray:
    v = np.asarray(values, dtype=float)
    if not np.any(v != 0):
        raise InputError(f"{what} must be a direction, not 0 0 0")
    return v


def _target_goals(args: argparse.Namespace, target: np.ndarray) -> list:
    """The target's constraint: Position (a position, or --mode position), Pose, or with
    --position-box / --orientation-cone a Position with its box and an Orientation."""
    from eosma import goals

    oriented = target.ndim == 2 or target.shape[0] == 6
    mode = args.mode or ("pose" if oriented else "position")
    if mode == "pose" and not oriented:
        raise InputError(f"--mode pose needs an orientation: {_ORIENTATION_OPTIONS}")
    if mode == "pose" and target.ndim == 1:
        raise InputError("with goal options give the target's orientation as --quat, --rpy, "
                         "--euler or --matrix-json (the 6-number --target's Eq. 26 angles name "
                         "four rotations), or add --mode position")
    if mode == "position" and args.orientation_cone is not None:
        drop = " and drop --mode position" if args.mode == "position" else ""
        raise InputError(f"--orientation-cone needs a target orientation: give "
                         f"{_ORIENTATION_OPTIONS}{drop}")
    position = target[:3, 3] if target.ndim == 2 else target[:3]
    box = None
    if args.position_box is not None:
        box = np.asarray(args.position_box, dtype=float) * LENGTH_UNITS[args.length_unit]
    frame = args.box_frame or "world"
    if mode == "position":
        return [goals.Position(position, box=box, frame=frame)]
    if box is None and args.orientation_cone is None:
        return [goals.Pose(target)]
    cone = 0.0 if args.orientation_cone is None else _angle(
        args.orientation_cone, "--orientation-cone", args.angle_unit)
    return [goals.Position(position, box=box, frame=frame),
            goals.Orientation(target[:3, :3], cone=cone)]


def goal_list(args: argparse.Namespace, chain, target: np.ndarray | None) -> list:
    """The goals of the command line: the target's constraint (``target`` as
    :func:`~eosma.cli.common.parse_target` gives it, or None), the options' and the file's."""
    from eosma import goals

    listed = [] if target is None else _target_goals(args, target)
    if args.axis is not None:
        cone = 0.0 if args.axis_cone is None else _angle(args.axis_cone, "--axis-cone",
                                                         args.angle_unit)
        listed.append(goals.Axis(_direction(args.axis[:3], "--axis's tool axis AX AY AZ"),
                                 _direction(args.axis[3:], "--axis's direction DX DY DZ"),
                                 cone=cone))
    if args.look_at is not None:
        axis = (0.0, 0.0, 1.0) if args.look_axis is None else _direction(args.look_axis,
                                                                         "--look-axis")
        point = np.asarray(args.look_at, dtype=float) * LENGTH_UNITS[args.length_unit]
        listed.append(goals.LookAt(point, local_axis=axis))
    if args.goals is not None:
        listed.extend(read_goals_file(args.goals, chain))
    if args.posture is not None:
        listed.append(goals.Posture(joint_values(args.posture, "--posture", chain,
                                                 args.angle_unit)))
    if args.scene is not None:
        listed.append(clearance(args, chain))
    for what in dict.fromkeys(args.maximize or ()):
        listed.append(goals.Manipulability() if what == "manipulability" else
                      goals.LimitMargin())
    if all(g.is_cost for g in listed):
        raise InputError("goals need a constraint to reach: give --target, --axis, --look-at "
                         "or a constraint (Pose, Position, Orientation, Axis, LookAt, "
                         "Clearance) in --goals FILE")
    return listed


def clearance(args: argparse.Namespace, chain):
    """``--scene FILE [--margin M] [--ignore-world LINK …]``'s Clearance goal (margin in
    --length-unit)."""
    from eosma import goals
    from eosma.cli.io import input_file
    from eosma.collision import Scene
    from eosma.collision.builtin import builtin_geometry

    if chain.geometry is None and builtin_geometry(chain) is None:
        raise InputError(f"--scene needs the robot's collision shapes: {chain.name} has none; "
                         "give --robot panda or iiwa14, or --urdf FILE with <collision> "
                         "elements")
    margin = 0.0 if args.margin is None else args.margin * LENGTH_UNITS[args.length_unit]
    if not margin >= 0.0:
        raise InputError(f"--margin must be ≥ 0, got {args.margin}")
    goal = goals.Clearance(Scene.from_yaml(input_file(args.scene, "--scene")), margin=margin,
                           ignore_world=tuple(args.ignore_world or ()))
    try:
        goal.model(chain)
    except ValueError as exc:
        raise InputError(f"--ignore-world: {exc}") from None
    return goal


# ----------------------------------------------------------------- --goals FILE
def _entries(path: str) -> list:
    """The list of goal tables of a TOML (``[[goals]]``) or JSON (a list of objects, or
    ``{"goals": [...]}``) file."""
    suffix = Path(path).suffix.lower()
    if suffix not in GOAL_FILE_TYPES:
        raise InputError(f"--goals {path}: give a .toml or .json file")
    example = ('[[goals]] tables, e.g. [[goals]] kind = "Axis" local_axis = [0, 0, 1] '
               'direction = [0, 0, -1]') if suffix == ".toml" else \
        'a list of goal objects, e.g. [{"kind": "Axis", "local_axis": [0, 0, 1], ' \
        '"direction": [0, 0, -1]}]'
    if suffix == ".json":
        data = read_json(path, "--goals")
        if isinstance(data, dict) and set(data) == {"goals"}:
            data = data["goals"]
    else:
        import tomllib

        text = read_text(path, "--goals")
        try:
            table = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise InputError(f"--goals {path} is not TOML: {exc}") from None
        extra = sorted(set(table) - {"goals"})
        if extra:
            raise InputError(f"--goals {path}: unknown key {extra[0]!r} at the top; give the "
                             f"goals as {example}")
        data = table.get("goals")
    if not isinstance(data, list):
        raise InputError(f"--goals {path} must hold {example}")
    if not data:
        raise InputError(f"--goals {path} holds no goals; give {example}")
    return data


def _file_goal(entry, where: str, chain):
    """One goal of a goals file, checked for ``chain``."""
    from eosma.objectives.goals.mapping import goal_from_mapping

    try:
        goal = goal_from_mapping(entry, where, chain.dof, chain.lower, chain.upper)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    cls = type(goal)
    position = {"Position": lambda g: g.p, "Pose": lambda g: g.T[:3, 3]}.get(cls.__name__)
    if position is not None:
        distance = float(distances(position(goal), chain.frames[0, :, 3]))
        if distance > 10 * chain.reach:
            raise InputError(f"{where} ({cls.__name__}): the position is {distance:.4g} m from "
                             f"the base, far beyond the reach of {chain.name} (at most "
                             f"{chain.reach:.3f} m); lengths in a goals file are in m")
    return goal


def read_goals_file(path: str, chain) -> list:
    """The goals of ``--goals FILE``: kinds by class name, keys the constructor's keyword
    names, lengths in m and angles in rad; one :class:`InputError` for anything else."""
    return [_file_goal(entry, f"--goals {path}: goal {i + 1}", chain)
            for i, entry in enumerate(_entries(path))]


# ----------------------------------------------------------------- output
def goal_lines(values) -> list[str]:
    """One line per goal at the answer (``res.goals``): name, constraint or cost, its error or
    value with the unit, and for a constraint whether it holds."""
    width = max((len(v.goal.label) for v in values), default=0)
    lines = []
    for v in values:
        g = v.goal
        if g.is_cost:
            lines.append(f"goal {g.label:<{width}}  cost ({g.sense})    {v.value:.6g} {g.unit}")
            continue
        if g.label == "Clearance":
            lines.append(f"goal {g.label:<{width}}  constraint  violation {v.value:.3e} m "
                         f"(margin {g.margin:g} m)  {'holds' if v.holds else 'MISSED'}")
            continue
        units = g.unit.split(", ")
        errors = ", ".join(f"{e:.3e} {u}" for e, u in zip(v.errors, units, strict=False))
        lines.append(f"goal {g.label:<{width}}  constraint  error {errors}  "
                     f"{'holds' if v.holds else 'MISSED'}")
    return lines
