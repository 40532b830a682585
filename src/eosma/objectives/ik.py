"""IK objectives of the paper as :class:`~eosma.objectives.Problem` records.

* ``position``: Eq. 29, f1 = ‖p − p0‖ (m).
* ``pose``: Eq. 28, w1·f1 + w2·f2, with f2 the Eq. 30 Euler error (``metric="euler"``, the
  paper's) or the geodesic rotation angle (``metric="geodesic"``).
* ``biobjective``: (f1, f2) for the multi-objective algorithms.
* ``penalty`` w > 0 adds Eq. 31's w·‖θ − θ_ref‖ to the single-objective forms.

The target comes as arrays (its 3×4 pose and, for Eq. 30, its Eq. 26 angles); from a pose in
any form, :func:`eosma.ik.ik_problem` builds them.
"""

from __future__ import annotations

import numpy as np

from eosma.checks import Param
from eosma.kinematics import Chain
from eosma.objectives import ik_kernel as kinds
from eosma.objectives.problem import Problem

BIOBJECTIVE = "biobjective"  # the multi-objective mode: (f1, f2) for pareto_ik
MODES = ("position", "pose", BIOBJECTIVE)
METRICS = ("euler", "geodesic")
_WEIGHT = Param(0.5, 0)  # w1, w2 and the Eq. 31 penalty: finite, ≥ 0
_KINDS = {
    ("position", "euler"): kinds.IK_POSITION,
    ("position", "geodesic"): kinds.IK_POSITION,
    ("pose", "euler"): kinds.IK_POSE_EULER,
    ("pose", "geodesic"): kinds.IK_POSE_GEODESIC,
    ("biobjective", "euler"): kinds.IK_BI_EULER,
    ("biobjective", "geodesic"): kinds.IK_BI_GEODESIC,
}


def ik_objective(
    chain: Chain,
    pose: np.ndarray,
    euler: np.ndarray | None = None,
    *,
    has_orientation: bool = True,
    mode: str = "pose",
    metric: str = "euler",
    w1: float = 0.5,
    w2: float = 0.5,
    penalty: float = 0.0,
    q_ref: np.ndarray | None = None,
) -> Problem:
    """The IK fitness of the target ``pose`` (4×4 or 3×4; its Eq. 26 angles ``euler`` for
    ``metric="euler"``) for ``chain``, as a compiled problem over the joint box."""
    if mode not in MODES:
        raise ValueError(f"unknown mode {mode!r}; choose from {', '.join(MODES)}")
    if metric not in METRICS:
        raise ValueError(f"unknown orientation metric {metric!r}; choose from "
                         f"{', '.join(METRICS)}")
    if mode != "position" and not has_orientation:
        raise ValueError(f"mode {mode!r} needs an orientation: give 6 numbers or a 4×4 matrix")
    w1, w2, penalty = (_WEIGHT.check(v, name) for name, v in (("w1", w1), ("w2", w2),
                                                              ("penalty", penalty)))
    if penalty > 0 and q_ref is None:
        raise ValueError("the joint-change penalty (Eq. 31) needs q_ref, the current joints")
    ref = np.zeros(chain.dof) if q_ref is None else chain.check_q(q_ref, name="q_ref", ndim=1)
    angles = np.zeros(3) if euler is None else euler
    params = np.array([w1, w2, penalty, *angles], dtype=np.float64)
    return Problem(
        kind=_KINDS[(mode, metric)], lower=chain.lower, upper=chain.upper,
        n_obj=2 if mode == BIOBJECTIVE else 1,
        frames=chain.frames, joint_types=chain.joint_types,
        target=np.ascontiguousarray(np.asarray(pose)[:3, :]), params=params,
        vec=np.ascontiguousarray(ref, dtype=np.float64),
        name=f"{chain.name}:{mode}:{metric}",
    )
