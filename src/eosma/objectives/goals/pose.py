"""``Pose(T)``: the tool frame at T, position and rotation to ``tol`` (m and rad).

Rows (6): e = (p_T − p, ω), ω the rotation vector of R_T·Rᵀ (:func:`residual`, the one pose
error of eosma: EOSMA-LM's local phase refines it too); Jacobian rows (J_v, J_ω). Error:
‖p_T − p‖ and the angle of R_Tᵀ·R.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from eosma._jit import njit
from eosma.checks import is_rotation, real_array
from eosma.objectives.goals.base import Goal
from eosma.objectives.goals.layout import P0, POSE


@dataclass(frozen=True)
class Pose(Goal):
    """The tool frame at ``T``: a 4×4 matrix, or an :class:`eosma.Pose` of one rotation."""

    T: Any
    weight: float = 1.0
    kind = POSE
    unit = "m, rad"

    def __post_init__(self) -> None:
        super().__post_init__()
        T = self.T
        if hasattr(T, "rotations"):  # an eosma.Pose
            if T.rotations.shape[0] != 1:
                raise ValueError("goals.Pose needs one rotation; a position alone is "
                                 "goals.Position, and an Eq. 26 triple names four rotations: "
                                 "give the matrix you mean")
            T = T.matrix()
        T = real_array(T, "goals.Pose matrix")
        if T.shape != (4, 4) or T[3].tolist() != [0.0, 0.0, 0.0, 1.0]:
            raise ValueError(f"goals.Pose needs a 4×4 pose matrix with last row (0, 0, 0, 1), "
                             f"got shape {T.shape}")
        R = T[:3, :3]
        if not is_rotation(R, 1e-5):
            raise ValueError("goals.Pose: the upper-left 3×3 block is not a rotation")
        object.__setattr__(self, "T", T)

    def _numbers(self) -> list[float]:  # FLAG unused, then T's first 3 rows from P0
        return [0.0, *self.T[:3].ravel().tolist()]


@njit(cache=True, error_model="numpy")
def residual(T, target, use_rot, e):
    """Fill e with (p_target − p, ω), ω the rotation vector of R_target·Rᵀ (or the position
    part alone); return (‖Δp‖, rotation angle)."""
    e[0] = target[0, 3] - T[0, 3]
    e[1] = target[1, 3] - T[1, 3]
    e[2] = target[2, 3] - T[2, 3]
    pos = np.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
    if not use_rot:
        return pos, 0.0
    return pos, rotation_vector(T, target, e, 3)


@njit(cache=True, error_model="numpy", inner=True)
def rotation_vector(T, R, e, o):
    """Fill e[o:o + 3] with ω, the rotation vector of R·R_Tᵀ (R: the target's rotation in
    R[:3, :3], a 3×3 or the 3×4 of a pose); return its angle."""
    r00 = R[0, 0] * T[0, 0] + R[0, 1] * T[0, 1] + R[0, 2] * T[0, 2]
    r11 = R[1, 0] * T[1, 0] + R[1, 1] * T[1, 1] + R[1, 2] * T[1, 2]
    r22 = R[2, 0] * T[2, 0] + R[2, 1] * T[2, 1] + R[2, 2] * T[2, 2]
    r01 = R[0, 0] * T[1, 0] + R[0, 1] * T[1, 1] + R[0, 2] * T[1, 2]
    r10 = R[1, 0] * T[0, 0] + R[1, 1] * T[0, 1] + R[1, 2] * T[0, 2]
    r02 = R[0, 0] * T[2, 0] + R[0, 1] * T[2, 1] + R[0, 2] * T[2, 2]
    r20 = R[2, 0] * T[0, 0] + R[2, 1] * T[0, 1] + R[2, 2] * T[0, 2]
    r12 = R[1, 0] * T[2, 0] + R[1, 1] * T[2, 1] + R[1, 2] * T[2, 2]
    r21 = R[2, 0] * T[1, 0] + R[2, 1] * T[1, 1] + R[2, 2] * T[1, 2]
    vx = 0.5 * (r21 - r12)
    vy = 0.5 * (r02 - r20)
    vz = 0.5 * (r10 - r01)
    s = np.sqrt(vx * vx + vy * vy + vz * vz)
    c = 0.5 * (r00 + r11 + r22 - 1.0)
    angle = math.atan2(s, c)
    if s > 1e-12:
        k = angle / s
        e[o], e[o + 1], e[o + 2] = k * vx, k * vy, k * vz
    elif c > 0:  # tiny angle: the rotation vector is v itself
        e[o], e[o + 1], e[o + 2] = vx, vy, vz
    else:  # angle ≈ π: the axis from the largest diagonal entry of (R_err + I) / 2
        d0, d1, d2 = r00 + 1.0, r11 + 1.0, r22 + 1.0
        if d0 >= d1 and d0 >= d2:
            ax, ay, az = d0, 0.5 * (r10 + r01), 0.5 * (r20 + r02)
        elif d1 >= d2:
            ax, ay, az = 0.5 * (r01 + r10), d1, 0.5 * (r21 + r12)
        else:
            ax, ay, az = 0.5 * (r02 + r20), 0.5 * (r12 + r21), d2
        norm = np.sqrt(ax * ax + ay * ay + az * az)
        e[o], e[o + 1], e[o + 2] = angle * ax / norm, angle * ay / norm, angle * az / norm
    return angle


@njit(cache=True, error_model="numpy", inner=True)
def pose_rows(g, T, J, e, Je, r):
    """Rows r…r+5 of (e, Je) for a Pose goal row g; returns (position error, angle)."""
    pos, ang = residual(T, g[P0:P0 + 12].reshape((3, 4)), np.bool_(True), e[r:r + 6])
    for k in range(6):
        for j in range(J.shape[1]):
            Je[r + k, j] = J[k, j]
    return pos, ang
