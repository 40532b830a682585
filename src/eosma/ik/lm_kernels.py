"""The local phase of EOSMA-LM, compiled: projected damped least squares to a target
(:func:`converge`) on the pose residual (:func:`eosma.objectives.goals.pose.residual`:
position and rotation vector), and the null-space walk that keeps a solution while moving it
towards a reference configuration (:func:`closest`)."""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma._loops import copy_mat, copy_vec, distance
from eosma.kinematics._kernels import fk_jacobian
from eosma.objectives.goals.pose import residual

_LAMBDA0 = 1e-2  # initial damping
_LAMBDA_MAX = 1e6  # damping at which a run counts as stalled


@njit(cache=True, error_model="numpy")
def nearest(T, targets, use_rot):
    """Index of the target rotation (of ``targets`` (K, 3, 4)) nearest to T's: the largest
    trace of R_kᵀ·R, the first of equals; 0 when there is one target or no rotation."""
    if targets.shape[0] == 1 or not use_rot:
        return 0
    best = -np.inf
    k_best = 0
    for k in range(targets.shape[0]):
        c = 0.0
        for r in range(3):
            for col in range(3):
                c += targets[k, r, col] * T[r, col]
        if c > best:
            best = c
            k_best = k
    return k_best


@njit(cache=True, error_model="numpy", inline="always")
def residual_set(T, targets, aim, use_rot, e):
    """:func:`residual` to the nearest of the target rotations (all share one position), or
    to rotation ``aim`` when it is ≥ 0."""
    k = nearest(T, targets, use_rot) if aim < 0 else aim
    return residual(T, targets[k], use_rot, e)


@njit(cache=True, error_model="numpy")
def _damped_step(J, e, m, n, lam2, free, A, y, dq):
    """dq = J_fᵀ·(J_f·J_fᵀ + λ²I)⁻¹·e over the free joints (a 3×3 / 6×6 Cholesky solve)."""
    for r in range(m):
        for c in range(r + 1):
            s = 0.0
            for j in range(n):
                if free[j]:
                    s += J[r, j] * J[c, j]
            A[r, c] = s
        A[r, r] += lam2
    for j in range(m):  # Cholesky, lower triangle in place
        s = A[j, j]
        for k in range(j):
            s -= A[j, k] * A[j, k]
        if s <= 0.0:
            return False
        d = np.sqrt(s)
        A[j, j] = d
        for i in range(j + 1, m):
            t = A[i, j]
            for k in range(j):
                t -= A[i, k] * A[j, k]
            A[i, j] = t / d
    for i in range(m):  # L·z = e, then Lᵀ·y = z
        t = e[i]
        for k in range(i):
            t -= A[i, k] * y[k]
        y[i] = t / A[i, i]
    for i in range(m - 1, -1, -1):
        t = y[i]
        for k in range(i + 1, m):
            t -= A[k, i] * y[k]
        y[i] = t / A[i, i]
    for j in range(n):
        s = 0.0
        if free[j]:
            for r in range(m):
                s += J[r, j] * y[r]
        dq[j] = s
    return True


@njit(cache=True, error_model="numpy")
def converge(frames, jtypes, q, lb, ub, targets, aim, use_rot, tol, max_iter):
    """Projected Levenberg–Marquardt from q (changed in place, kept inside [lb, ub]) towards
    ``targets`` (K, 3, 4): one pose, or one position with K rotations of which the nearest
    counts (:func:`residual_set`; ``aim`` ≥ 0: that rotation only).

    Each step solves (J·Jᵀ + λ²I)·y = e and tries q + Jᵀ·y clipped to the box; a joint at a
    limit that the step pushes outwards is frozen for that step (its Jacobian column left
    out), so the other joints still make progress. A step is kept only when ½‖e‖² falls (λ
    shrinks ×⅓), else λ grows ×4; the run stops at the tolerances, after ``max_iter`` steps
    or when λ passes 1e6 (stalled). Returns (position error, angle, steps).
    """
    n = q.shape[0]
    m = 6 if use_rot else 3
    T = np.empty((3, 4))
    J = np.empty((6, n))
    e = np.zeros(6)
    T_new = np.empty((3, 4))
    J_new = np.empty((6, n))
    e_new = np.zeros(6)
    q_new = np.empty(n)
    dq = np.empty(n)
    A = np.empty((6, 6))
    y = np.empty(6)
    free = np.ones(n, dtype=np.bool_)
    fk_jacobian(frames, jtypes, q, T, J)
    pos, ang = residual_set(T, targets, aim, use_rot, e)
    cost = 0.0
    for k in range(m):
        cost += e[k] * e[k]
    lam = _LAMBDA0
    it = 0
    while it < max_iter and not (pos <= tol and ang <= tol):
        it += 1
        for j in range(n):
            free[j] = True
        if not _damped_step(J, e, m, n, lam * lam, free, A, y, dq):
            break
        blocked = False
        for j in range(n):  # a joint at a limit that the step pushes outwards: frozen
            if (q[j] <= lb[j] and dq[j] < 0.0) or (q[j] >= ub[j] and dq[j] > 0.0):
                free[j] = False
                blocked = True
        if blocked and not _damped_step(J, e, m, n, lam * lam, free, A, y, dq):
            break
        for j in range(n):
            q_new[j] = min(max(q[j] + dq[j], lb[j]), ub[j])
        fk_jacobian(frames, jtypes, q_new, T_new, J_new)
        pos_new, ang_new = residual_set(T_new, targets, aim, use_rot, e_new)
        cost_new = 0.0
        for k in range(m):
            cost_new += e_new[k] * e_new[k]
        if cost_new < cost:
            copy_vec(q, q_new)
            copy_mat(J, J_new)
            copy_vec(e, e_new)
            pos, ang, cost = pos_new, ang_new, cost_new
            lam = max(lam / 3.0, 1e-12)
        else:
            lam *= 4.0
            if lam > _LAMBDA_MAX:
                break
    return pos, ang, it


@njit(cache=True, error_model="numpy")
def closest(frames, jtypes, q, lb, ub, targets, use_rot, tol, q_ref, gain0, max_steps):
    """Walk a solution q (in place) towards q_ref while it stays within the tolerances.

    Each trial step is gain·(I − J⁺J)·(q_ref − q), the part of the way to q_ref that leaves
    the pose unchanged to first order, followed by LM corrections back to the tolerances; it
    is kept when it converged and came closer (the gain doubles, at most 1), otherwise the
    gain halves. Stops when the gain falls below gain0/1000, a step gains under 1e-9 rad, or
    after ``max_steps`` trials. Returns (position error, angle, steps).
    """
    n = q.shape[0]
    m = 6 if use_rot else 3
    T = np.empty((3, 4))
    J = np.empty((6, n))
    A = np.empty((6, 6))
    y = np.empty(6)
    g = np.empty(n)
    Jg = np.zeros(6)
    corr = np.empty(n)
    trial = np.empty(n)
    free = np.ones(n, dtype=np.bool_)
    e = np.zeros(6)
    fk_jacobian(frames, jtypes, q, T, J)
    pos, ang = residual_set(T, targets, np.int64(-1), use_rot, e)
    dist = distance(q, q_ref)
    gain = gain0
    steps = 0
    while dist > 1e-12 and gain > 1e-3 * gain0 and steps < max_steps:
        steps += 1
        for j in range(n):
            g[j] = gain * (q_ref[j] - q[j])
        for r in range(m):
            s = 0.0
            for j in range(n):
                s += J[r, j] * g[j]
            Jg[r] = s
        if not _damped_step(J, Jg, m, n, 1e-12, free, A, y, corr):
            break
        for j in range(n):
            trial[j] = min(max(q[j] + g[j] - corr[j], lb[j]), ub[j])
        p2, a2, k2 = converge(frames, jtypes, trial, lb, ub, targets, np.int64(-1), use_rot,
                              tol, np.int64(20))
        steps += k2
        d2 = distance(trial, q_ref)
        if p2 <= tol and a2 <= tol and d2 < dist - 1e-12:
            improvement = dist - d2
            copy_vec(q, trial)
            pos, ang, dist = p2, a2, d2
            gain = min(2.0 * gain, 1.0)
            fk_jacobian(frames, jtypes, q, T, J)
            if improvement < 1e-9:
                break
        else:
            gain *= 0.5
    return pos, ang, steps
