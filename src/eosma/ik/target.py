"""IK targets: a position, or a pose in any of its forms (4×4 matrix, six numbers with Eq. 26
angles, a :class:`~eosma.kinematics.Pose`), checked and turned into the arrays the IK
objectives (:mod:`eosma.objectives.ik`) and the solver take."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from eosma._tiers import quick
from eosma.checks import real_array
from eosma.kinematics import Chain, _kernels, euler_eq26, euler_to_matrix
from eosma.kinematics.orientation import EQ26_BOUND, check_eq26, eq26_rotations
from eosma.kinematics.pose import ROTATION_TOL, Pose
from eosma.objectives import Problem, ik_objective


@dataclass(frozen=True)
class Target:
    """A desired end-effector position, with, for a full pose, the rotation the objectives aim
    at, its Eq. 26 angles and every rotation that counts as reached (``rotations`` (K, 3, 3):
    the four of an Eq. 26 triple, else the one)."""

    position: np.ndarray
    rotation: np.ndarray | None = None
    euler: np.ndarray | None = None
    rotations: np.ndarray | None = None
    convention: str = "position"  # how it was given: "matrix", "eq26", "quaternion", …

    @property
    def has_orientation(self) -> bool:
        return self.rotation is not None

    @property
    def matrix(self) -> np.ndarray:
        T = np.eye(4)
        T[:3, 3] = self.position
        if self.rotation is not None:
            T[:3, :3] = self.rotation
        return T

    def rows(self) -> np.ndarray:
        """The (K, 3, 4) pose rows the compiled solver takes (K = 1 for a position)."""
        rotations = self.rotations if self.rotations is not None else np.eye(3)[None]
        rows = np.empty((rotations.shape[0], 3, 4))
        rows[:, :, :3] = rotations
        rows[:, :, 3] = self.position
        return rows


def _finite(values: np.ndarray, what: str) -> np.ndarray:
    if not np.all(np.isfinite(values)):
        raise ValueError(f"{what} contains NaN or inf")
    return values


def distance(a, b) -> float:
    """‖a − b‖ as NumPy's norm gives it, and for vectors so large that its squares overflow,
    by ``math.hypot`` (so a target 1e200 m away is 1e200 m away, not inf, and warns nothing)."""
    with np.errstate(over="ignore"):
        d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
        value = float(np.linalg.norm(d))
    return value if math.isfinite(value) or not np.isfinite(d).all() else math.hypot(*d)


def beyond_reach(chain: Chain, position: np.ndarray) -> str:
    """The note for a failed solve whose target position is out of the arm's reach, else
    ''."""
    far = distance(position, chain.frames[0, :, 3])
    if not far > chain.reach:  # within reach, or NaN
        return ""
    shown = f"{far:.3f}" if far < 1e6 else f"{far:.3g}"
    return (f"; the target is {shown} m from the base, beyond the arm's reach of at most "
            f"{chain.reach:.3f} m")


FAR = 10  # a target more than FAR × the arm's reach from its base is a unit mistake


def far_problem(chain: Chain, position: np.ndarray) -> str | None:
    """Why the solvers refuse ``position``: more than :data:`FAR` times the arm's reach from
    its base (millimetres given for metres; from about 1e150 m on, every error overflows to
    inf and no attempt is better than another), as the command line's reach check; else
    None."""
    far = distance(position, chain.frames[0, :, 3])
    if not far > FAR * chain.reach:  # within, or NaN (reported as such)
        return None
    shown = f"{far:.4g} m" if math.isfinite(far) else f"more than {np.finfo(float).max:.4g} m"
    return (f"the target is {shown} from the base, more than {FAR} times the reach of "
            f"{chain.name} (at most {chain.reach:.3f} m); give positions in metres")


def check_reach(chain: Chain, position: np.ndarray, what: str = "") -> None:
    """A ValueError (prefixed with ``what``) when :func:`far_problem` refuses ``position``."""
    problem = far_problem(chain, position)
    if problem is not None:
        raise ValueError(what + problem)


def far_rows(chain: Chain, rows: np.ndarray) -> dict[int, str]:
    """Row index → why, for each row of (M, K, 3, 4) pose rows that :func:`far_problem`
    refuses (NaN rows are not among them)."""
    with np.errstate(over="ignore", invalid="ignore"):
        d = np.linalg.norm(rows[:, 0, :, 3] - chain.frames[0, :, 3], axis=1)
    found = {}
    for i in np.flatnonzero(d > FAR * chain.reach * (1 - 1e-9)):  # an overflow is inf
        problem = far_problem(chain, rows[i, 0, :, 3])  # the same test, as one vector
        if problem is not None:
            found[int(i)] = problem
    return found


def mark_far_rows(chain: Chain, rows: np.ndarray, reasons: list[str | None]) -> None:
    """Make every row of (M, K, 3, 4) pose rows that :func:`far_problem` refuses a bad row,
    in place: NaN (the solver skips it) with its reason."""
    for i, problem in far_rows(chain, rows).items():
        reasons[i] = problem
        rows[i] = np.nan


_POSE_FAULTS = {_kernels.POSE_OK: None, _kernels.POSE_NOT_FINITE: "contains NaN or inf",
                _kernels.POSE_NOT_ROTATION: "the upper-left 3×3 block is not a rotation",
                _kernels.POSE_LAST_ROW: "last row must be (0, 0, 0, 1)"}


def pose_matrix_problem(T: np.ndarray, fault=None) -> str | None:
    """Why a 4×4 float array is not a homogeneous pose (NaN or inf, no rotation block, a wrong
    last row), or None when it is one. ``fault``: the check, by default
    :func:`~eosma.kinematics._kernels.pose_fault` as :func:`~eosma._tiers.quick` gives it (a
    batch passes the compiled kernel)."""
    return _POSE_FAULTS[(fault or quick(_kernels.pose_fault))(T, ROTATION_TOL)]


def as_target(target) -> Target:
    """A :class:`Target` from 3 numbers (position, m), 6 numbers (position m + an Eq. 26
    triple, rad, each in [−π/2, π/2]: its four rotations count), a 4×4 homogeneous matrix or
    a :class:`~eosma.kinematics.pose.Pose`."""
    if isinstance(target, Target):
        return target
    if isinstance(target, Pose):
        if not target.has_rotation:
            return Target(target.position.copy())
        R = target.rotations[0]
        return Target(target.position.copy(), R.copy(), euler_eq26(R), target.rotations.copy(),
                      target.convention)
    arr = real_array(target, "target", finite=False)
    if arr.shape == (4, 4):
        problem = pose_matrix_problem(arr)
        if problem is not None:
            raise ValueError(f"target matrix: {problem}")
        R = arr[:3, :3].copy()
        return Target(arr[:3, 3].copy(), R, euler_eq26(R), R[None], "matrix")
    arr = arr.reshape(-1)
    _finite(arr, "target")
    if arr.shape[0] == 3:
        return Target(arr.copy())
    if arr.shape[0] == 6:
        angles = check_eq26(arr[3:], "target's Eq. 26 angles")
        return Target(arr[:3].copy(), euler_to_matrix(angles), angles.copy(),
                      eq26_rotations(angles), "eq26")
    raise ValueError(f"target must have 3 numbers (x y z), 6 numbers (x y z α β γ) or be a 4×4 "
                     f"matrix; got {arr.shape[0]} numbers")


def as_pose_rows(targets, name: str = "targets") -> tuple[np.ndarray, bool,
                                                           list[str | None]]:
    """Many targets as (M, K, 3, 4) pose rows: ``targets`` is (M, 3) positions, (M, 6)
    positions + Eq. 26 triples (K = 4: each triple's four rotations count) or (M, 4, 4)
    matrices. Returns the rows, whether they carry a rotation, and per row ``None`` or why it
    cannot be solved (NaN or inf, not a rotation); such rows are NaN, so the solver skips them
    and still solves the others. A triple outside Eq. 26's range is a ValueError (a unit
    mistake), not a row to skip."""
    arr = real_array(targets, name, finite=False)  # NaN rows are reported per row
    if arr.ndim == 3 and arr.shape[1:] == (4, 4):
        rows = np.array(arr[:, None, :3, :], order="C")  # a copy: bad rows are set to NaN
        has_rotation = True
    elif arr.ndim == 2 and arr.shape[1] in (3, 6):
        has_rotation = arr.shape[1] == 6
        rows = np.zeros((arr.shape[0], 4 if has_rotation else 1, 3, 4))
        rows[:, :, :, 3] = arr[:, None, :3]
        if has_rotation:
            angles = arr[:, 3:]
            outside = np.flatnonzero((np.abs(angles) > EQ26_BOUND + 1e-12).any(axis=1))
            if outside.size:  # NaN rows compare False: they are reported per row below
                check_eq26(angles[outside[0]], f"{name} row {outside[0]}: Eq. 26 angles")
            rows[:, :, :, :3] = eq26_rotations(angles)
        else:
            rows[:, :, :, :3] = np.eye(3)
    else:
        raise ValueError(f"{name} must be (M, 3) positions, (M, 6) poses (x y z α β γ) or "
                         f"(M, 4, 4) matrices; got shape {arr.shape}")
    if rows.shape[0] == 0:
        raise ValueError(f"{name} is empty")
    reasons: list[str | None] = [None] * rows.shape[0]
    if arr.ndim == 3:
        for i in range(rows.shape[0]):
            problem = pose_matrix_problem(arr[i], _kernels.pose_fault)
            reasons[i] = None if problem is None else f"the target matrix: {problem}"
    else:
        finite = np.isfinite(arr).all(axis=1)
        for k in np.flatnonzero(~finite):
            reasons[k] = "the target contains NaN or inf"
    bad = [i for i, r in enumerate(reasons) if r is not None]
    rows[bad] = np.nan
    return rows, has_rotation, reasons


def ik_problem(chain: Chain, target, **keywords) -> Problem:
    """The IK fitness of ``target`` (any form :func:`as_target` takes) for ``chain``: the
    compiled problem of :func:`eosma.objectives.ik_objective`, which takes the keywords
    (``mode``, ``metric``, ``w1``, ``w2``, ``penalty``, ``q_ref``)."""
    tgt = as_target(target)
    return ik_objective(chain, tgt.matrix, tgt.euler, has_orientation=tgt.has_orientation,
                        **keywords)
