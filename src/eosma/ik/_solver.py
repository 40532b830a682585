"""Compiled core of eosma's default IK method (EOSMA-LM): one call solves one target, or a
whole batch, with no Python between its phases.

Per target, in order (each attempt is a projected Levenberg–Marquardt run, :func:`converge`):

1. the warm start ``x0``, then ``q_ref``;
2. with either, local starts drawn in boxes of 0.05·2^k rad around it (k = 0, 1, …);
3. the robot's named configurations;
4. uniform random starts, then short EOSMA global phases (Eq. 15–18,
   :func:`eosma.optim.eosma.eosma_kernel`) whose best point starts a longer refinement.

A target is (K, 3, 4) pose rows sharing one position: one rotation (K = 1), or the four that
an Eq. 26 triple names (K = 4), of which every step aims at the nearest (:func:`nearest`); the
k-th EOSMA start aims at rotation k mod K. The first attempt that reaches the tolerances ends
the search; with a ``q_ref`` its answer then walks in the Jacobian's null space towards
``q_ref`` (:func:`closest`). Streams: target
``index`` and fallback attempt ``a`` draw from xoshiro256++ seeded by SplitMix64 of the root
words, the index and the attempt, so no two targets or attempts share a stream and a target's
answer depends only on the seed, the target and its index: not on the batch size, the chunking
or the thread count.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange, uint64

from eosma._loops import copy_mat, copy_vec, distance, fill_vec
from eosma.kinematics._kernels import euler_eq26, fk_jacobian
from eosma.objectives.ik_kernel import IK_POSE_GEODESIC, IK_POSITION
from eosma.optim._random import rand
from eosma.optim.eosma import eosma_kernel

# Outcome codes (``stats[:, STATUS]``)
FROM_X0, FROM_Q_REF, FROM_NAMED, FROM_LOCAL, FROM_RANDOM, FROM_GLOBAL, NOT_REACHED, BAD_TARGET = \
    range(8)
# Columns of ``stats``; ROTATION: which of the target's rotations was reached
POS, ROT, EQ30, NFEV, ATTEMPTS, STATUS, WITHIN, ROTATION = range(8)
N_STATS = 8
# Fields of the int64 ``budget`` record: local / random / global starts, EOSMA population and
# iterations, LM steps per start (short; long after an EOSMA start)
B_LOCAL, B_RANDOM, B_GLOBAL, B_POP, B_ITERS, B_STEPS, B_LONG_STEPS = range(7)
N_BUDGET = 7

_LAMBDA0 = 1e-2  # initial damping
_LAMBDA_MAX = 1e6  # damping at which a run counts as stalled
# The global phase: EOSMA with the scenario 2 operators (q = 1, a1 = 2, a2 = 2), other
# parameters as Table 3 (z = 0.5, V = 1, GP = 0.5, SF ∈ [0.3, 0.6]).
_EOSMA_PARAMS = np.array([0.5, 1.0, 2.0, 2.0, 1.0, 0.5, 0.3, 0.6])
_EOSMA_PARAMS.setflags(write=False)
# Its objective, Eq. 28: w1 = w2 = 0.5, no Eq. 31 penalty (the layout of objectives.ik' params)
GLOBAL_WEIGHTS = np.array([0.5, 0.5, 0.0, 0.0, 0.0, 0.0])
GLOBAL_WEIGHTS.setflags(write=False)


@njit(inline="always")
def _splitmix(x):
    x = x + uint64(0x9E3779B97F4A7C15)
    x = (x ^ (x >> uint64(30))) * uint64(0xBF58476D1CE4E5B9)
    x = (x ^ (x >> uint64(27))) * uint64(0x94D049BB133111EB)
    return x ^ (x >> uint64(31))


@njit(cache=True)
def attempt_stream(root, index, attempt, st):
    """xoshiro256++ state of (target ``index``, fallback ``attempt``) from the root words."""
    key = _splitmix(_splitmix(uint64(index)) ^ uint64(attempt))
    for k in range(4):
        st[k] = _splitmix(root[k] ^ _splitmix(key + uint64(k)))
    if st[0] == 0 and st[1] == 0 and st[2] == 0 and st[3] == 0:
        st[0] = uint64(0x9E3779B97F4A7C15)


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
    r00 = target[0, 0] * T[0, 0] + target[0, 1] * T[0, 1] + target[0, 2] * T[0, 2]
    r11 = target[1, 0] * T[1, 0] + target[1, 1] * T[1, 1] + target[1, 2] * T[1, 2]
    r22 = target[2, 0] * T[2, 0] + target[2, 1] * T[2, 1] + target[2, 2] * T[2, 2]
    r01 = target[0, 0] * T[1, 0] + target[0, 1] * T[1, 1] + target[0, 2] * T[1, 2]
    r10 = target[1, 0] * T[0, 0] + target[1, 1] * T[0, 1] + target[1, 2] * T[0, 2]
    r02 = target[0, 0] * T[2, 0] + target[0, 1] * T[2, 1] + target[0, 2] * T[2, 2]
    r20 = target[2, 0] * T[0, 0] + target[2, 1] * T[0, 1] + target[2, 2] * T[0, 2]
    r12 = target[1, 0] * T[2, 0] + target[1, 1] * T[2, 1] + target[1, 2] * T[2, 2]
    r21 = target[2, 0] * T[1, 0] + target[2, 1] * T[1, 1] + target[2, 2] * T[1, 2]
    vx = 0.5 * (r21 - r12)
    vy = 0.5 * (r02 - r20)
    vz = 0.5 * (r10 - r01)
    s = np.sqrt(vx * vx + vy * vy + vz * vz)
    c = 0.5 * (r00 + r11 + r22 - 1.0)
    angle = np.arctan2(s, c)
    if s > 1e-12:
        k = angle / s
        e[3], e[4], e[5] = k * vx, k * vy, k * vz
    elif c > 0:  # tiny angle: the rotation vector is v itself
        e[3], e[4], e[5] = vx, vy, vz
    else:  # angle ≈ π: the axis from the largest diagonal entry of (R_err + I) / 2
        d0, d1, d2 = r00 + 1.0, r11 + 1.0, r22 + 1.0
        if d0 >= d1 and d0 >= d2:
            ax, ay, az = d0, 0.5 * (r10 + r01), 0.5 * (r20 + r02)
        elif d1 >= d2:
            ax, ay, az = 0.5 * (r01 + r10), d1, 0.5 * (r21 + r12)
        else:
            ax, ay, az = 0.5 * (r02 + r20), 0.5 * (r12 + r21), d2
        norm = np.sqrt(ax * ax + ay * ay + az * az)
        e[3], e[4], e[5] = angle * ax / norm, angle * ay / norm, angle * az / norm
    return pos, angle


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
def residual_set(T, targets, use_rot, e):
    """:func:`residual` to the nearest of the target rotations (all share one position)."""
    return residual(T, targets[nearest(T, targets, use_rot)], use_rot, e)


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
def converge(frames, jtypes, q, lb, ub, targets, use_rot, tol, max_iter):
    """Projected Levenberg–Marquardt from q (changed in place, kept inside [lb, ub]) towards
    ``targets`` (K, 3, 4): one pose, or one position with K rotations of which the nearest
    counts (:func:`residual_set`).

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
    pos, ang = residual_set(T, targets, use_rot, e)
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
        pos_new, ang_new = residual_set(T_new, targets, use_rot, e_new)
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
    pos, ang = residual_set(T, targets, use_rot, e)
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
        p2, a2, k2 = converge(frames, jtypes, trial, lb, ub, targets, use_rot, tol,
                              np.int64(20))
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


@njit(cache=True, error_model="numpy", inline="always")
def _start(a, x0, q_ref, named, lb, ub, root, index, budget, frames, jtypes, targets, use_rot,
           weights, X0, st, q):
    """Write the start of attempt ``a`` into q: x0, q_ref, the local starts around them, the
    named configurations, the random starts, the EOSMA starts (global start g aims at target
    rotation g mod K). Returns (its kind, evaluations spent)."""
    n = lb.shape[0]
    has_x0 = x0.shape[0] == n
    has_ref = q_ref.shape[0] == n
    if has_x0:
        if a == 0:
            copy_vec(q, x0)
            return FROM_X0, 0
        a -= 1
    if has_ref:
        if a == 0:
            copy_vec(q, q_ref)
            return FROM_Q_REF, 0
        a -= 1
    attempt_stream(root, index, a, st)
    if a < budget[B_LOCAL]:  # near the warm start or q_ref: a box of 0.05·2^a rad
        centre = x0 if has_x0 else q_ref
        width = 0.05 * 2.0 ** a
        for j in range(n):
            q[j] = centre[j] + width * (2.0 * rand(st) - 1.0)
        return FROM_LOCAL, 0
    a -= budget[B_LOCAL]
    if a < named.shape[0]:
        copy_vec(q, named[a])
        return FROM_NAMED, 0
    a -= named.shape[0]
    if a < budget[B_RANDOM]:
        for j in range(n):
            q[j] = lb[j] + (ub[j] - lb[j]) * rand(st)
        return FROM_RANDOM, 0
    a -= budget[B_RANDOM]
    problem = (np.int64(IK_POSE_GEODESIC if use_rot else IK_POSITION), np.int64(1), frames,
               jtypes, targets[a % targets.shape[0]], weights, weights[:0], np.int64(0))
    for i in range(X0.shape[0]):
        for j in range(n):
            X0[i, j] = lb[j] + (ub[j] - lb[j]) * rand(st)
    x, _, ev, _, _ = eosma_kernel(problem, lb, ub, X0, budget[B_ITERS], np.int64(1 << 62),
                                  -np.inf, st, _EOSMA_PARAMS)
    copy_vec(q, x)
    return FROM_GLOBAL, ev


@njit(cache=True, error_model="numpy")
def solve_one(frames, jtypes, lb, ub, targets, use_rot, tol, x0, q_ref, named, null_gain,
              root, index, budget, weights, q_out, stats):
    """Solve one target into q_out (n,) and stats (N_STATS,); see the module text.

    ``targets`` (K, 3, 4) is one pose (K = 1) or one position with the K rotations that all
    count (the four of an Eq. 26 triple); the nearest one is the goal at every step. ``x0``
    and ``q_ref`` are (n,) or empty, ``named`` (C, n), ``budget`` the int64 record indexed by
    ``B_*``, ``weights`` the global phase's Eq. 28 weights (:data:`GLOBAL_WEIGHTS`, read-only
    like ``targets``, so that its problem record has the type of a
    :class:`~eosma.objectives.Problem`'s and one compiled EOSMA serves both). The best attempt
    is kept when none reaches ``tol``.
    """
    n = lb.shape[0]
    for r in range(3):
        for c in range(4):
            if not np.isfinite(targets[0, r, c]):
                fill_vec(q_out, np.nan)
                fill_vec(stats, np.nan)
                stats[NFEV] = 0.0
                stats[ATTEMPTS] = 0.0
                stats[STATUS] = BAD_TARGET
                stats[WITHIN] = 0.0
                return
    has_start = x0.shape[0] == n or q_ref.shape[0] == n
    n_seeds = (1 if x0.shape[0] == n else 0) + (1 if q_ref.shape[0] == n else 0) + named.shape[0]
    local_budget = np.empty_like(budget)
    copy_vec(local_budget, budget)
    if not has_start:  # no warm start to search around: those starts become random ones
        local_budget[B_RANDOM] += budget[B_LOCAL]
        local_budget[B_LOCAL] = 0
    n_total = n_seeds + budget[B_LOCAL] + budget[B_RANDOM] + budget[B_GLOBAL]
    q = np.empty(n)
    st = np.empty(4, dtype=np.uint64)
    X0 = np.empty((budget[B_POP], n))
    T = np.empty((3, 4))
    J = np.empty((6, n))
    best = np.inf
    status = NOT_REACHED
    nfev = 0
    attempts = 0
    for a in range(n_total):
        attempts += 1
        kind, ev = _start(a, x0, q_ref, named, lb, ub, root, index, local_budget, frames,
                          jtypes, targets, use_rot, weights, X0, st, q)
        nfev += ev
        for j in range(n):
            q[j] = min(max(q[j], lb[j]), ub[j])
        steps = budget[B_LONG_STEPS] if kind == FROM_GLOBAL else budget[B_STEPS]
        pos, ang, it = converge(frames, jtypes, q, lb, ub, targets, use_rot, tol, steps)
        nfev += it + 1
        if pos + ang < best:
            best = pos + ang
            copy_vec(q_out, q)
        if pos <= tol and ang <= tol:
            status = kind
            break
    if status != NOT_REACHED and null_gain > 0.0 and q_ref.shape[0] == n:
        _, _, it = closest(frames, jtypes, q_out, lb, ub, targets, use_rot, tol, q_ref,
                           null_gain, 20 * budget[B_STEPS])
        nfev += it
    e = np.zeros(6)
    fk_jacobian(frames, jtypes, q_out, T, J)
    k = nearest(T, targets, use_rot)
    pos, ang = residual(T, targets[k], np.bool_(True), e)
    stats[POS] = pos
    stats[ROT] = ang
    stats[ROTATION] = k
    ea = np.empty(3)
    eb = np.empty(3)
    euler_eq26(T, ea)
    euler_eq26(targets[0], eb)
    stats[EQ30] = np.sqrt((ea[0] - eb[0]) ** 2 + (ea[1] - eb[1]) ** 2 + (ea[2] - eb[2]) ** 2)
    stats[NFEV] = nfev
    stats[ATTEMPTS] = attempts
    stats[STATUS] = status
    within = True
    for j in range(n):
        within = within and lb[j] <= q_out[j] <= ub[j]
    stats[WITHIN] = 1.0 if within else 0.0


@njit(cache=True, error_model="numpy")
def _row(A, i):
    """Row i of a per-target array, or its only row when it is shared (A has 0 or 1 rows)."""
    if A.shape[0] > 1:
        return A[i]
    return A[0] if A.shape[0] == 1 else A.ravel()[:0]


@njit(cache=True, error_model="numpy")
def solve_many(frames, jtypes, lb, ub, targets, use_rot, tol, X0, Q_ref, named, null_gain,
               root, first_index, budget, weights, Q, S):
    """Targets (M, K, 3, 4) one after another; X0 / Q_ref have 0, 1 or M rows."""
    for i in range(targets.shape[0]):
        solve_one(frames, jtypes, lb, ub, targets[i], use_rot, tol, _row(X0, i),
                  _row(Q_ref, i), named, null_gain, root, first_index + i, budget, weights, Q[i],
                  S[i])


@njit(cache=True, error_model="numpy", parallel=True)
def solve_many_parallel(frames, jtypes, lb, ub, targets, use_rot, tol, X0, Q_ref, named,
                        null_gain, root, first_index, budget, weights, Q, S):
    """:func:`solve_many` over all threads (numba's prange): the same answers, target by
    target, since each target's streams depend only on its index."""
    for i in prange(targets.shape[0]):
        solve_one(frames, jtypes, lb, ub, targets[i], use_rot, tol, _row(X0, i),
                  _row(Q_ref, i), named, null_gain, root, first_index + i, budget, weights, Q[i],
                  S[i])


@njit(cache=True, error_model="numpy")
def track(frames, jtypes, lb, ub, targets, use_rot, tol, q0, named, null_gain, root, budget,
          weights, Q, S):
    """A path: pose k is refined from the answer to pose k − 1 (pose 0 from q0), which is
    also its q_ref (with the null-space walk towards it when null_gain > 0), so the closest
    branch is followed; the fallbacks run only where that fails."""
    n = lb.shape[0]
    prev = np.empty(n)
    copy_vec(prev, q0)
    empty = np.empty(0)
    for k in range(targets.shape[0]):
        solve_one(frames, jtypes, lb, ub, targets[k], use_rot, tol, empty, prev, named,
                  null_gain, root, k, budget, weights, Q[k], S[k])
        if S[k, STATUS] != BAD_TARGET:
            for j in range(n):
                prev[j] = Q[k, j]
