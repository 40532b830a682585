"""What the commands share: units, the robot of ``--robot`` / ``--urdf``, joint values, the
target of ``--target`` / ``--quat`` / ``--rpy`` / ``--euler`` / ``--matrix-json`` with its
unit-mistake checks, one result printed, and figures saved."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from eosma.cli.io import (
    InputError,
    distances,
    input_file,
    json_numbers,
    json_text,
    note,
    number,
    read_json,
)
from eosma.kinematics.orientation import EQ26_BOUND

LENGTH_UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}
ANGLE_UNITS = ("rad", "deg")
FULL_TURN = 2 * np.pi  # a joint value this far past its limits is a unit mistake
EQ26_HELP = ("the paper's Eq. 26 angles: α = atan(−a_y/a_z), β = atan(a_x/√(n_x²+s_x²)), "
             "γ = atan(−s_x/n_x), each in [−90°, 90°]; the four rotations that share them "
             "all count")
FIGURE_TYPES = (".png", ".svg")
DEFAULT_ROBOT = "paper7dof"
LISTED = 10  # failed rows / discontinuities printed in full; the rest counted


def to_rad(values: np.ndarray, unit: str) -> np.ndarray:
    return np.deg2rad(values) if unit == "deg" else values


def from_rad(values: np.ndarray, unit: str) -> np.ndarray:
    return np.rad2deg(values) if unit == "deg" else values


def finite(values: ArrayLike, what: str) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{what} contains NaN or inf")
    return arr


def chain_of(args: argparse.Namespace):
    """The chain of ``--robot`` or of ``--urdf FILE [--base-link L] [--tip-link L]``."""
    from eosma.kinematics import get_robot

    if args.urdf is None:
        links = [o for o, v in (("--base-link", args.base_link), ("--tip-link", args.tip_link))
                 if v is not None]
        if links:
            raise InputError(f"{links[0]} goes with --urdf")
    elif args.robot is not None:
        raise InputError("give either --robot or --urdf, not both")
    try:
        if args.urdf is not None:
            return _urdf_chain(args)
        return get_robot(DEFAULT_ROBOT if args.robot is None else args.robot)
    except ValueError as exc:
        raise InputError(str(exc)) from None


def _urdf_chain(args: argparse.Namespace):
    """The chain of ``--urdf``; without ``--tip-link`` a note says which chain was taken and
    why (and the loader's warning of a gripper joint at its end is that note's last words)."""
    import warnings

    from eosma.kinematics.urdf import load_urdf

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UserWarning)
        chain = load_urdf(input_file(args.urdf, "--urdf"), base_link=args.base_link,
                          tip_link=args.tip_link)
    if args.tip_link is None:
        extra = "".join(f"; warning: {w.message}" for w in caught)
        note(f"{chain.description.replace('tip_link', '--tip-link')}: "
             f"{', '.join(chain.joint_names)}{extra.replace('tip_link=', '--tip-link ')}")
    return chain


def joint_values(values, option: str, chain, angle_unit: str) -> np.ndarray:
    """``option``'s joint values in rad: one per joint, finite, and none more than a full
    turn outside its joint's limits (degrees passed as radians)."""
    q = finite(values, option)
    if q.shape[0] != chain.dof:
        raise InputError(f"{option} needs {chain.dof} values for {chain.name}, got "
                         f"{q.shape[0]}")
    q = to_rad(q, angle_unit)
    wild = np.flatnonzero((q < chain.lower - FULL_TURN) | (q > chain.upper + FULL_TURN))
    if wild.size:
        j = int(wild[0])
        hint = ("did you mean --angle-unit deg?" if angle_unit == "rad" else
                "check the values (they are read in degrees, as --angle-unit deg says)")
        raise InputError(f"{option}: joint {j + 1} = {q[j]:.4g} rad is more than a full turn "
                         f"outside its limits [{chain.lower[j]:.4g}, {chain.upper[j]:.4g}] rad; "
                         f"{hint}")
    return q


def start_joints(args: argparse.Namespace, chain) -> dict[str, np.ndarray]:
    """``q_ref`` and ``x0`` of ``--q-ref`` and ``--x0`` where given, in rad."""
    return {name: joint_values(values, option, chain, args.angle_unit)
            for name, option, values in (("q_ref", "--q-ref", args.q_ref),
                                         ("x0", "--x0", args.x0)) if values is not None}


def ik_method(name: str, multiobjective: bool | None = False):
    """The IK method ``name`` (:func:`eosma.ik.get_ik_method`), or an InputError."""
    from eosma.ik import get_ik_method

    try:
        return get_ik_method(name, multiobjective=multiobjective)
    except ValueError as exc:
        raise InputError(str(exc)) from None


def refuse_without(method, capability: str, message: str) -> None:
    """An InputError when ``method`` lacks ``capability``: ``message`` with ``{methods}``, the
    methods that have it (``A or B``), and ``{method}``, its name."""
    if capability in method.capabilities:
        return
    from eosma.ik import ik_method_names

    names = ik_method_names(multiobjective=None, capability=capability)
    listed = (" or ".join(names) if len(names) <= 3
              else f"{', '.join(names[:3])}, … ({len(names)} methods)")
    raise InputError(message.format(methods=listed, method=method.name))


def method_starts(args: argparse.Namespace, chain, method) -> dict[str, Any]:
    """``q_ref`` and ``x0`` of ``--q-ref`` and ``--x0`` for ``method``, with what it adds to a
    ``q_ref`` (the paper's rule: Eq. 31's penalty), or an InputError for a method without the
    ``starts`` capability."""
    starts = start_joints(args, chain)
    if not starts:
        return {}
    refuse_without(method, "starts", "--q-ref and --x0 go with --method {methods}, not "
                                      "--method {method} (which takes no starts)")
    return {**starts, **(method.q_ref_keywords if "q_ref" in starts else {})}


def check_eq26(angles: np.ndarray, what: str, unit: str = "rad") -> None:
    """Angles (rad) that cannot come from Eq. 26 are a unit mistake or another convention; the
    hint suggests ``--angle-unit deg`` only where the angles were not given in degrees."""
    with np.errstate(invalid="ignore"):
        wild = np.abs(angles) > EQ26_BOUND + 1e-12
    if np.any(wild):
        shown = f"{what}: {np.rad2deg(angles[wild].flat[0]):.4g}° is outside Eq. 26's range " \
                "[−90°, 90°]"
        if unit == "rad":
            raise InputError(f"{shown}; did you mean --angle-unit deg, or roll-pitch-yaw angles "
                             "(--target X Y Z --rpy R P Y)?")
        raise InputError(f"{shown}, so it is no Eq. 26 angle (`eosma fk` prints a pose's); for "
                         "roll-pitch-yaw angles give --target X Y Z --rpy R P Y")


def check_turns(values: np.ndarray, option: str, unit: str) -> None:
    """Orientation angles in rad (``--rpy``, ``--euler``) more than a full turn from zero are
    degrees given as radians, as for joints and Eq. 26 angles."""
    wild = np.flatnonzero(np.abs(values) > FULL_TURN)
    if unit == "rad" and wild.size:
        raise InputError(f"{option}: {values[wild[0]]:.4g} rad is more than a full turn; did "
                         "you mean --angle-unit deg?")


def check_reach(position: np.ndarray, chain) -> None:
    distance = float(distances(position, chain.frames[0, :, 3]))
    if distance > 10 * chain.reach:
        far = f"{distance:.4g} m" if np.isfinite(distance) else \
            f"more than {np.finfo(float).max:.4g} m"
        raise InputError(f"target is {far} from the base, far beyond the reach of "
                         f"{chain.name} (at most {chain.reach:.3f} m); check --length-unit")


def _read_matrix(path: str, scale: float) -> np.ndarray:
    data = read_json(path, "--matrix-json")
    if isinstance(data, dict):
        data = data.get("matrix")
    T = json_numbers(data)
    if T is None or T.shape != (4, 4):
        raise InputError(f"--matrix-json {path} must hold a 4×4 matrix of numbers")
    T = finite(T, "--matrix-json")
    T[:3, 3] *= scale
    return T


def parse_target(args: argparse.Namespace, chain) -> np.ndarray:
    """The target as 3 numbers (position, m), 6 (+ Eq. 26 angles, rad) or a 4×4 matrix (one
    rotation: --quat, --rpy, --euler, --matrix-json)."""
    scale = LENGTH_UNITS[args.length_unit]
    if args.matrix_json:
        if args.target is not None or any(getattr(args, o, None) is not None
                                          for o in ("quat", "rpy", "euler")):
            raise InputError("give either --matrix-json or --target, not both")
        T = _read_matrix(args.matrix_json, scale)
        check_reach(T[:3, 3], chain)
        return T
    if args.target is None:
        raise InputError("give the target: --target X Y Z [A B G], --target X Y Z with --quat, "
                         "--rpy or --euler, or --matrix-json FILE")
    values = finite(args.target, "--target")
    if values.shape[0] not in (3, 6):
        raise InputError(f"--target takes 3 numbers (x y z) or 6 (x y z α β γ), got "
                         f"{values.shape[0]}")
    values = values.copy()
    values[:3] *= scale
    check_reach(values[:3], chain)
    given = [name for name in ("quat", "rpy", "euler") if getattr(args, name, None) is not None]
    if len(given) > 1:
        raise InputError(f"give one orientation, not --{' and --'.join(given)}")
    if given:
        if values.shape[0] != 3:
            raise InputError(f"--{given[0]} goes with a 3-number --target (the position)")
        return _oriented(values, args, given[0]).matrix()
    if values.shape[0] == 6:
        values[3:] = to_rad(values[3:], args.angle_unit)
        check_eq26(values[3:], "--target's Eq. 26 angles", args.angle_unit)
    return values


def _oriented(position: np.ndarray, args: argparse.Namespace, option: str):
    """The Pose of ``position`` (m) and ``--quat``, ``--rpy`` or ``--euler``."""
    from eosma.kinematics import Pose

    degrees = args.angle_unit == "deg"
    try:
        if option == "quat":
            return Pose.from_quaternion(position, finite(args.quat, "--quat"))
        if option == "rpy":
            check_turns(finite(args.rpy, "--rpy"), "--rpy", args.angle_unit)
            return Pose.from_rpy(position, finite(args.rpy, "--rpy"), degrees=degrees)
        seq, *angles = args.euler
        try:
            values = [number(a) for a in angles]
        except ValueError:
            raise InputError(f"--euler takes SEQ then three angles, got {args.euler}") from None
        check_turns(finite(values, "--euler"), "--euler", args.angle_unit)
        return Pose.from_euler(position, seq, finite(values, "--euler"), degrees=degrees)
    except ValueError as exc:
        raise InputError(f"--{option}: {exc}") from None


def print_result(res, args, extra: dict | None = None) -> None:
    data = res.as_dict(args.angle_unit)
    if extra:
        data.update(extra)
    if args.json:
        print(json_text(data))
        return
    status = "success" if res.success else "FAILED"
    print(f"{status}: {res.reason}")
    print(f"q ({args.angle_unit}): " + "  ".join(f"{v:.6f}" for v in data["q"]))
    print(f"position error: {res.position_error:.3e} m")
    if res.orientation_error is not None:
        print(f"orientation error (Eq. 30): {res.orientation_error:.3e} rad")
    if res.rotation_error is not None:
        print(f"rotation error (geodesic): {res.rotation_error:.3e} rad")
    if getattr(res, "min_distance", None) is not None:
        pair = " – ".join(res.closest) if res.closest else "no pair"
        print(f"smallest distance {res.min_distance:.6g} m ({pair})")
    ran = "" if res.compiled else " (run as Python, as a process's first solves are)"
    print(f"fitness {res.fitness:.3e}  evaluations {res.nfev}  restarts {res.restarts}  "
          f"time {res.time_s * 1e3:.1f} ms{ran}  ({res.method}, mode {res.mode}, "
          f"seed {res.seed})")


def pyplot():
    from eosma.extras import pyplot

    return pyplot()


def save_figure(fig, path) -> None:
    fig.tight_layout()
    fig.savefig(path)
    pyplot().close(fig)
