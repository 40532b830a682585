"""Front polish of MOEOSMA-LM (eosma's hybrid, not the paper's): every member of a
multi-objective archive is refined by weighted least squares, compiled.

For a weight μ > 0, a minimizer of f1² + μ·f2² (f1 the Eq. 29 position error, f2 the Eq. 30
Euler error or the geodesic angle) is Pareto optimal, so a weighted Levenberg–Marquardt run
moves a point onto the front. Each member k gets the weight at which it would be optimal
where it stands, from the slope of the front through its neighbours (sorted by f1):

    μ_k = −(Δf1 / Δf2) · f1_k / f2_k,

and the two end members get 1e-10 and 1e10, which drive them to the extremes (least position
error, least posture error). Residual e = (p_target − p, √μ·δ) with δ = Eq. 26 angles of the
target minus those of q (Jacobian of the angles by central differences, h = 1e-6) or the
rotation vector of R_target·Rᵀ (geometric Jacobian); steps as in
:func:`eosma.ik.lm_kernels.converge` (damped, projected onto the joint box, kept only when
‖e‖² falls).
:func:`eosma.ik.pareto.pareto_ik` polishes random joint vectors too, with log-spaced weights.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.ik.lm_kernels import residual as _residual
from eosma.kinematics._kernels import euler_eq26, fk34, fk_jacobian

MU_END = 1e10  # weight at the ends of the front: 1/MU_END for the least position error
_H = 1e-6  # central-difference step for the Jacobian of Eq. 26's angles
REL_TOL = 1e-10  # stop when a step lowers ‖e‖² by less than this fraction


@njit(cache=True, error_model="numpy")
def _cost(frames, jtypes, q, target, euler0, use_euler, s, T, e, ang):
    """Fill e (6) with the weighted residual at q (s = √μ); return ‖e‖²."""
    fk34(frames, jtypes, q, T)
    # the rotation residual unless Euler: one call, as a literal flag would compile it twice
    _residual(T, target, not use_euler, e)
    if use_euler:
        euler_eq26(T, ang)
        for k in range(3):
            e[3 + k] = euler0[k] - ang[k]
    cost = 0.0
    for k in range(6):
        if k >= 3:
            e[k] *= s
        cost += e[k] * e[k]
    return cost


@njit(cache=True, error_model="numpy")
def _jacobian(frames, jtypes, q, use_euler, s, T, Jg, J, ang, qh):
    """Fill J (6×n), the Jacobian of the weighted residual's model at q."""
    n = q.shape[0]
    fk_jacobian(frames, jtypes, q, T, Jg)
    for j in range(n):
        for k in range(3):
            J[k, j] = Jg[k, j]
            J[3 + k, j] = s * Jg[3 + k, j]
    if not use_euler:
        return
    for j in range(n):
        qh[:] = q
        qh[j] = q[j] + _H
        fk34(frames, jtypes, qh, T)
        euler_eq26(T, ang)
        for k in range(3):
            J[3 + k, j] = ang[k]
        qh[j] = q[j] - _H
        fk34(frames, jtypes, qh, T)
        euler_eq26(T, ang)
        for k in range(3):
            J[3 + k, j] = s * (J[3 + k, j] - ang[k]) / (2.0 * _H)


@njit(cache=True, error_model="numpy")
def weighted_lm(frames, jtypes, q, lb, ub, target, euler0, use_euler, mu, max_iter):
    """Projected Levenberg–Marquardt on f1² + μ·f2² from q (changed in place); returns the
    number of trial points evaluated. The Jacobian is formed again only after a step is
    kept; a run stops when a kept step lowers the cost by less than ``REL_TOL`` of it, the
    step vanishes, or the damping has grown past use."""
    n = q.shape[0]
    s = np.sqrt(mu)
    T = np.empty((3, 4))
    Jg = np.empty((6, n))
    J = np.empty((6, n))
    e = np.zeros(6)
    e_new = np.zeros(6)
    ang = np.empty(3)
    qh = np.empty(n)
    q_new = np.empty(n)
    cost = _cost(frames, jtypes, q, target, euler0, use_euler, s, T, e, ang)
    _jacobian(frames, jtypes, q, use_euler, s, T, Jg, J, ang, qh)
    lam = 1e-2 * max(1.0, s)
    trials = 0
    while trials < max_iter and cost > 1e-30:
        A = J @ J.T
        for k in range(6):
            A[k, k] += lam * lam
        dq = J.T @ np.linalg.solve(A, e)
        moved = 0.0
        for j in range(n):
            q_new[j] = min(max(q[j] + dq[j], lb[j]), ub[j])
            moved = max(moved, abs(q_new[j] - q[j]))
        if moved == 0.0:
            break
        trials += 1
        cost_new = _cost(frames, jtypes, q_new, target, euler0, use_euler, s, T, e_new, ang)
        if cost_new < cost:
            gain = cost - cost_new
            q[:] = q_new
            e[:] = e_new
            cost = cost_new
            lam = max(lam / 3.0, 1e-12)
            if gain <= REL_TOL * cost:
                break
            _jacobian(frames, jtypes, q, use_euler, s, T, Jg, J, ang, qh)
        else:
            lam *= 4.0
            if lam > 1e8 * max(1.0, s):
                break
    return trials


def front_weights(F: np.ndarray) -> np.ndarray:
    """μ_k for each row of a front F (K, 2) sorted by f1 (module docstring)."""
    K = F.shape[0]
    mu = np.ones(K)
    if K == 1:
        return mu
    for k in range(K):
        lo, hi = max(k - 1, 0), min(k + 1, K - 1)
        d1 = F[hi, 0] - F[lo, 0]
        d2 = F[hi, 1] - F[lo, 1]
        if d2 < 0 and d1 > 0 and F[k, 1] > 0:
            mu[k] = -(d1 / d2) * F[k, 0] / F[k, 1]
    mu[0] = 1.0 / MU_END
    mu[-1] = MU_END
    return np.clip(mu, 1.0 / MU_END, MU_END)


@njit(cache=True)
def polish_front(frames, jtypes, Q, mu, lb, ub, target, euler0, use_euler, max_iter):
    """Refine every row of Q (changed in place) with its weight; returns the trial count."""
    total = 0
    for k in range(Q.shape[0]):
        total += weighted_lm(frames, jtypes, Q[k], lb, ub, target, euler0, use_euler, mu[k],
                             max_iter)
    return total
