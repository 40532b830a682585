"""``Orientation(R, cone=0.0)``: the tool's rotation at R, or within ``cone`` rad of it.

Rows: with no cone, the rotation vector ω of R·R_toolᵀ (3 rows, Jacobian J_ω), as
:func:`~eosma.objectives.goals.pose.residual` gives it; with a cone, the turn by the excess
only, (θ − cone)·û (û = ω/θ, θ = ‖ω‖; zero rows inside the cone), with the same Jacobian J_ω.
One scalar row θ − cone with Jacobian ûᵀ·J_ω was tried first: its minimum-norm step adds
rotation across û, and per random start it reached the goal less often (box + cone on the
Panda, 30 LM steps: 24 % of starts against 39 % with the three rows). Error: the angle beyond
the cone.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from eosma._jit import njit
from eosma.checks import is_rotation, real_array
from eosma.objectives.goals.base import Goal, cone
from eosma.objectives.goals.layout import FLAG, ORIENTATION, P0
from eosma.objectives.goals.pose import rotation_vector


def rotation3(R, what: str) -> np.ndarray:
    """A 3×3 rotation matrix (or a SciPy ``Rotation``)."""
    if hasattr(R, "as_matrix"):
        R = R.as_matrix()
    R = real_array(R, what)
    if R.shape != (3, 3) or not is_rotation(R, 1e-5):
        raise ValueError(f"{what} must be a 3×3 rotation matrix")
    return R


@dataclass(frozen=True)
class Orientation(Goal):
    """The tool's rotation at ``R`` (3×3 or SciPy ``Rotation``), within ``cone`` rad."""

    R: Any
    cone: float = 0.0
    weight: float = 1.0
    kind = ORIENTATION
    unit = "rad"

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "R", rotation3(self.R, "Orientation R"))
        object.__setattr__(self, "cone", cone(self.cone))

    def _numbers(self) -> list[float]:  # FLAG, then R row by row from P0
        r0, r1, r2 = self.R.tolist()
        return [self.cone, *r0, *r1, *r2]


@njit(cache=True, error_model="numpy", inner=True)
def orientation_rows(g, T, J, e, Je, r):
    """Rows r…r+2 of (e, Je) for an Orientation goal row g; returns (error, 0)."""
    n = J.shape[1]
    angle = rotation_vector(T, g[P0:P0 + 9].reshape((3, 3)), e, r)
    half = g[FLAG]
    if half == 0.0:
        for k in range(3):
            for j in range(n):
                Je[r + k, j] = J[3 + k, j]
        return angle, 0.0
    excess = max(angle - half, 0.0)
    scale = excess / angle if excess > 0.0 else 0.0
    for k in range(3):  # the turn by the excess about the error's axis, as with no cone
        e[r + k] = scale * e[r + k]
        for j in range(n):
            Je[r + k, j] = J[3 + k, j] if excess > 0.0 else 0.0
    return excess, 0.0
