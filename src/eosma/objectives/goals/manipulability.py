"""``Manipulability()``: Yoshikawa's measure w = √det(J·Jᵀ) of the tip's 6×n geometric
Jacobian (m and rad; √det(Jᵀ·J) for n < 6), maximised (cost −w), as TRAC-IK's Manip1 and
PyRoki's manipulability cost.

Gradient: ∂w/∂q_k = w·Σ_i B_iᵀ·∂J_i/∂q_k with B = (J·Jᵀ)⁻¹·J (J·(Jᵀ·J)⁻¹ for n < 6), from
d det A = det A·tr(A⁻¹·dA). The kinematic Hessian comes from J alone (Haviland and Corke,
"Manipulator differential kinematics", 2023, Part II): ∂J_v,i/∂q_k = J_ω,min(i,k) ×
J_v,max(i,k) and ∂J_ω,i/∂q_k = J_ω,k × J_ω,i for k < i, else 0; it holds for prismatic
joints too, whose J_ω is zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eosma._jit import njit
from eosma.objectives.goals.base import Goal
from eosma.objectives.goals.layout import MANIPULABILITY, WEIGHT
from eosma.objectives.goals.linalg import cholesky, cholesky_solve


@dataclass(frozen=True)
class Manipulability(Goal):
    """The solution with the largest √det(J·Jᵀ) the constraints allow."""

    weight: float = 1.0
    is_cost = True
    kind = MANIPULABILITY
    sense = "max"
    unit = "m·rad"


@njit(cache=True, error_model="numpy", inner=True)
def manipulability_cost(g, J, grad, with_grad):
    """−w; with ``with_grad``, g's weight × the gradient of −w is added to grad."""
    n = J.shape[1]
    k = 6 if n >= 6 else n
    A = np.empty((k, k))
    for a in range(k):
        for b in range(k):
            s = 0.0
            if n >= 6:
                for j in range(n):
                    s += J[a, j] * J[b, j]
            else:
                for r in range(6):
                    s += J[r, a] * J[r, b]
            A[a, b] = s
    if not cholesky(A, k):
        return 0.0
    w = 1.0
    for a in range(k):
        w *= A[a, a]
    if not with_grad:
        return -w
    B = np.empty((6, n))
    x = np.empty(k)
    if n >= 6:  # B = A⁻¹·J, column by column
        for j in range(n):
            for r in range(6):
                x[r] = J[r, j]
            cholesky_solve(A, k, x)
            for r in range(6):
                B[r, j] = x[r]
    else:  # B = J·A⁻¹, row by row
        for r in range(6):
            for j in range(n):
                x[j] = J[r, j]
            cholesky_solve(A, k, x)
            for j in range(n):
                B[r, j] = x[j]
    for kk in range(n):
        s = 0.0
        for i in range(n):
            lo, hi = min(i, kk), max(i, kk)
            wx, wy, wz = J[3, lo], J[4, lo], J[5, lo]
            vx, vy, vz = J[0, hi], J[1, hi], J[2, hi]
            s += B[0, i] * (wy * vz - wz * vy) + B[1, i] * (wz * vx - wx * vz) \
                + B[2, i] * (wx * vy - wy * vx)
            if kk < i:
                ax, ay, az = J[3, kk], J[4, kk], J[5, kk]
                bx, by, bz = J[3, i], J[4, i], J[5, i]
                s += B[3, i] * (ay * bz - az * by) + B[4, i] * (az * bx - ax * bz) \
                    + B[5, i] * (ax * by - ay * bx)
        grad[kk] -= g[WEIGHT] * w * s
    return -w
