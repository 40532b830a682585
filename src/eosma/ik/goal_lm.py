"""The local kernels of EOSMA-LM on goals: projected Levenberg–Marquardt on the stacked
constraint rows (:func:`converge_goals`) and the descent of the costs in the constraints'
null space (:func:`descend`), both over the goal table's dispatcher
(:mod:`eosma.objectives.goals.table`)."""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma._loops import copy_vec
from eosma.ik.goal_clear import MAX_ACTIVE, project
from eosma.kinematics._kernels import REVOLUTE, fk_jacobian
from eosma.objectives.goals.clearance import (
    BAND,
    ONLY_CLOSEST,
    clearance_index,
    clearance_state,
)
from eosma.objectives.goals.layout import KIND, LIMIT_MARGIN, P0
from eosma.objectives.goals.linalg import cholesky, cholesky_solve
from eosma.objectives.goals.table import constraint_rows, cost_terms

# The rows' damping λ² + ERROR_DAMPING·‖e‖², from λ = LAMBDA0: Sugihara's error-dependent
# damping (IEEE T-RO 27(5), 2011: large far from the goal, vanishing at it, so the last steps
# stay Gauss–Newton). Measured on 300 random targets of each of the Panda, iiwa14, xArm7 and
# UR5, four constraint sets (position + axis, box + cone, tool box + axis cone, position +
# look-at), against λ = 1e-2 with no error term: the mean LM iterations per solve fell by
# 4–38 % in all 16 cases (Panda position + axis 27.7 → 17.3, UR5 position + axis 58.7 →
# 47.7), every target still solved. Of the variants tried on the Panda (ERROR_DAMPING 0.03,
# 0.05, 0.1, 0.3; LAMBDA0 1e-2, 1e-1), 0.1 with 1e-1 took the fewest.
LAMBDA0 = 1e-1
ERROR_DAMPING = 0.1
_LAMBDA0_CLEAR = 1e-2  # λ when the Clearance's rows join (the rows then hold to tol)
_LAMBDA_MAX = 1e6
_STEP0, _STEP_MAX, _STEP_MIN = 0.1, 0.5, 1e-9  # descent steps, rad
_CORRECTION_STEPS = 20
_LAMBDA_MIN_CLEAR = 1e-5  # λ's floor with a Clearance: H⁻¹ moves the active rows (goal_clear)
# A start's LM gives up (``give_up``) when, over GIVE_UP_EVERY steps, the rows' squared error
# fell by less than 1/GIVE_UP_RATIO while its largest error is above GIVE_UP_ERROR: a local
# minimum at the limits (the 30 steps of a failing random start ended 0.01–0.4 off on xArm7 and
# UR5 box + cone targets, 100 or 300 steps reached few more). Measured on 300 random targets of
# each of the xArm7 and UR5, four constraint sets (position + axis, box + cone, tool box + axis
# cone, position + look-at), against no giving up: mean LM iterations per solve −13 to −26 %
# (UR5 position + axis 51.0 → 37.5), mean attempts +4 to +10 %, every target still solved; of
# the rules tried (every 4, 5, 6, 8, 10 steps; ratio 0.1, 0.25, 0.5; error 1e-3, 1e-2), this one
# had the fewest iterations for the fewest added attempts.
GIVE_UP_EVERY, GIVE_UP_RATIO, GIVE_UP_ERROR = 8, 0.25, 1e-3
# With ``give_up`` a start's repair (the steps after its rows hold, moving it off collisions) gets
# at most REPAIR_STEPS steps, not max_iter: of the repairs that succeeded from up to 80 starts per
# target (Panda, 200 targets each in the MotionBenchMaker cage and the slot of
# benchmarks/bench_clearance.py), 59 and 61 % took 3–6 steps; of those that failed, 102 of 138 and
# 163 of 245 ran all 30, each step a distance query. Measured on those 200 targets per scene (each
# timed by its fastest of 3 solves), against 30: the mean solve Panda slot 0.577 → 0.330 ms, cage
# 0.368 → 0.267, iiwa14 slot 0.220 → 0.157, Panda collision_table 0.128 → 0.133 (mean attempts
# 4.34 → 5.17, 2.51 → 3.19, 2.25 → 2.56, 1.70 → 1.72), every target still solved; 8 and 10 steps
# saved less in the slot (0.418, 0.376–0.423 ms).
REPAIR_STEPS = 6


@njit(cache=True, error_model="numpy", inner=True)
def _normal_step(Je, e, m, lam2, free, N, dq):
    """dq = (J_fᵀ·J_f + λ²I)⁻¹·J_fᵀ·e over the free joints (frozen ones: dq = 0)."""
    n = dq.shape[0]
    for a in range(n):
        for b in range(a + 1):
            s = 0.0
            if free[a] and free[b]:
                for r in range(m):
                    s += Je[r, a] * Je[r, b]
            N[a, b] = s
            N[b, a] = s
        N[a, a] += lam2 if free[a] else 1.0
        s = 0.0
        if free[a]:
            for r in range(m):
                s += Je[r, a] * e[r]
        dq[a] = s
    if not cholesky(N, n):
        return False
    cholesky_solve(N, n, dq)
    return True


@njit(cache=True, error_model="numpy")
def converge_goals(frames, jtypes, q, lb, ub, table, coll, m, tol, max_iter, errors, give_up):
    """Projected LM from q (in place, inside [lb, ub]) until every constraint of ``table``
    holds to ``tol``; a joint at a limit that the step pushes outwards is frozen for that
    step, as in :func:`eosma.ik.lm_kernels.converge`. With a Clearance (its shapes and
    obstacles in ``coll``) the rows converge first as without one (no distances: most
    starts that reach the pose are clear, and that is rejection sampling's cost); an exact
    q closer than the margin is then repaired for up to ``max_iter`` more steps
    (:data:`REPAIR_STEPS` with ``give_up``), each moved
    onto the near pairs' linearised rows (:func:`eosma.ik.goal_clear.project`), a trial
    kept while clearance is violated when it lowers the violation, after that when it
    keeps it within ``tol`` and lowers the rows' cost. With ``give_up`` (a start's first
    steps) the rows stop early at a local minimum (:data:`GIVE_UP_EVERY`). Returns (largest
    error, steps), with each goal's errors in ``errors`` (G, 2; a Clearance's: its violation
    and d_min)."""
    n = q.shape[0]
    T = np.empty((3, 4))
    J = np.empty((6, n))
    e = np.zeros(max(m, 1))
    Je = np.zeros((max(m, 1), n))
    e_new = np.zeros(max(m, 1))
    Je_new = np.zeros((max(m, 1), n))
    q_new = np.empty(n)
    dq = np.empty(n)
    N = np.empty((n, n))
    free = np.ones(n, dtype=np.bool_)
    kc = clearance_index(table)
    P = coll.checked.shape[0] * coll.kind.shape[0] + coll.pairs.shape[0] if kc >= 0 else 0
    d, d_new = np.empty(P), np.empty(P)
    G, G_new = np.empty((P, n)), np.empty((P, n))
    idx, idx_new = np.empty(P, dtype=np.int64), np.empty(P, dtype=np.int64)
    Hg, M = np.empty((MAX_ACTIVE, n)), np.empty((MAX_ACTIVE, MAX_ACTIVE))
    y, act = np.empty(MAX_ACTIVE), np.empty(MAX_ACTIVE, dtype=np.int64)
    margin = table[kc, P0] if kc >= 0 else 0.0
    viol, dmin, count = 0.0, np.inf, 0
    viol_new, dmin_new, count_new = 0.0, np.inf, 0
    active = False  # the Clearance's rows in the steps (after the rows converged)
    fk_jacobian(frames, jtypes, q, T, J)
    worst = constraint_rows(table, T, J, e, Je, errors)
    cost = 0.0
    for r in range(m):
        cost += e[r] * e[r]
    lam = LAMBDA0
    it = 0
    limit = max_iter
    checkpoint = cost
    while True:
        if give_up and it > 0 and it % GIVE_UP_EVERY == 0 and not active:
            if worst > GIVE_UP_ERROR and cost > GIVE_UP_RATIO * checkpoint:
                break
            checkpoint = cost
        if not (it < limit and not (worst <= tol and viol <= tol)):
            if kc < 0 or active:
                break
            active = True
            dmin, _, count = clearance_state(frames, jtypes, q, coll, margin + BAND, d, G, idx)
            viol = max(0.0, margin - dmin)
            if viol <= tol or not worst <= tol:  # clear, or the rows not reached
                break
            limit = it + (min(max_iter, REPAIR_STEPS) if give_up else max_iter)
            lam = _LAMBDA0_CLEAR
        it += 1
        for j in range(n):
            free[j] = True
        damping = lam * lam + ERROR_DAMPING * cost
        if not _normal_step(Je, e, m, damping, free, N, dq):
            break
        blocked = False
        for j in range(n):
            if (q[j] <= lb[j] and dq[j] < 0.0) or (q[j] >= ub[j] and dq[j] > 0.0):
                free[j] = False
                blocked = True
        if blocked and not _normal_step(Je, e, m, damping, free, N, dq):
            break
        if count > 0:
            project(dq, N, free, G, d, idx, count, margin + 0.5 * BAND, 1.0 / (1.0 + lam),
                    Hg, M, y, act)
        for j in range(n):
            q_new[j] = min(max(q[j] + dq[j], lb[j]), ub[j])
        fk_jacobian(frames, jtypes, q_new, T, J)
        worst_new = constraint_rows(table, T, J, e_new, Je_new, errors)
        cost_new = 0.0
        for r in range(m):
            cost_new += e_new[r] * e_new[r]
        if active:
            dmin_new, _, count_new = clearance_state(frames, jtypes, q_new, coll,
                                                     margin + BAND, d_new, G_new, idx_new)
            viol_new = max(0.0, margin - dmin_new)
            keep = viol_new < viol if viol > tol else viol_new <= tol and cost_new < cost
        else:
            keep = cost_new < cost
        if keep:
            copy_vec(q, q_new)
            for r in range(m):
                e[r] = e_new[r]
                for j in range(n):
                    Je[r, j] = Je_new[r, j]
            worst, cost = worst_new, cost_new
            lam = max(lam / 3.0, _LAMBDA_MIN_CLEAR if active else 1e-12)
            if active:
                d, d_new, G, G_new, idx, idx_new = d_new, d, G_new, G, idx_new, idx
                viol, dmin, count = viol_new, dmin_new, count_new
        else:
            lam *= 4.0
            if lam > _LAMBDA_MAX:
                if kc < 0 or active:
                    break
                limit = it  # the rows stalled: the clearance of q decides above
    fk_jacobian(frames, jtypes, q, T, J)  # errors of q itself (a rejected trial wrote them)
    worst = constraint_rows(table, T, J, e, Je, errors)
    if kc >= 0:
        if not active:  # the steps stopped before the rows converged
            dmin, _, _ = clearance_state(frames, jtypes, q, coll, ONLY_CLOSEST, d, G, idx)
            viol = max(0.0, margin - dmin)
        errors[kc, 0], errors[kc, 1] = viol, dmin
        worst = max(worst, viol)
    return worst, it


@njit(cache=True, error_model="numpy")
def descend(frames, jtypes, q, lb, ub, table, coll, m, tol, max_steps, errors,
            sharpen=True):
    """Walk an exact solution q (in place) down the costs of ``table`` while every constraint
    holds to ``tol``: each trial moves ``step`` rad along −(I − J⁺J)·∇c (the cost gradient
    with the constraint rows' part taken out, joints at a limit held), then LM corrects it
    back to ``tol``; it is kept when it holds and costs less (the step doubles, at most
    0.5 rad), else the step halves. Stops below 1e-9 rad or after ``max_steps`` trials. With
    a LimitMargin, whose smooth stand-in sharpens, two more walks at 10× and 100× the
    sharpness go on from there (unless ``sharpen`` is False: a short walk that only ranks).
    Returns (the true cost, FK evaluations)."""
    n = q.shape[0]
    T = np.empty((3, 4))
    J = np.empty((6, n))
    e = np.zeros(max(m, 1))
    Je = np.zeros((max(m, 1), n))
    g = np.empty(n)
    g_trial = np.empty(n)
    x = np.empty(n)
    d = np.empty(n)
    trial = np.empty(n)
    N = np.empty((n, n))
    levels = 1
    for k in range(table.shape[0]):
        if sharpen and table[k, KIND] == LIMIT_MARGIN:
            levels = 3
    evals = 0
    for level in range(levels):
        evals += _walk(frames, jtypes, q, lb, ub, table, coll, m, tol, max_steps,
                       10.0 ** level, _STEP0 if level == 0 else 0.01, errors, T, J, e, Je,
                       g, g_trial, x, d, trial, N)
    fk_jacobian(frames, jtypes, q, T, J)
    constraint_rows(table, T, J, e, Je, errors)
    return cost_terms(table, q, T, J, lb, ub, g, 0.0), evals


@njit(cache=True, error_model="numpy", inner=True)
def _walk(frames, jtypes, q, lb, ub, table, coll, m, tol, max_steps, sharpness, step, errors,
          T, J, e, Je, g, g_trial, x, d, trial, N):
    """One walk of :func:`descend` at one sharpness; returns its FK evaluations."""
    n = q.shape[0]
    fk_jacobian(frames, jtypes, q, T, J)
    constraint_rows(table, T, J, e, Je, errors)
    c = cost_terms(table, q, T, J, lb, ub, g, sharpness)
    evals = 1
    k = 0
    while k < max_steps and step > _STEP_MIN:
        k += 1
        # x = (JeᵀJe + εI)⁻¹·JeᵀJe·g: the part of g that moves the constraint rows
        for j in range(n):
            s = 0.0
            for r in range(m):
                t = 0.0
                for i in range(n):
                    t += Je[r, i] * g[i]
                s += Je[r, j] * t
            x[j] = s
        for a in range(n):
            for b in range(a + 1):
                s = 0.0
                for r in range(m):
                    s += Je[r, a] * Je[r, b]
                N[a, b] = s
                N[b, a] = s
            N[a, a] += 1e-10
        if not cholesky(N, n):
            break
        cholesky_solve(N, n, x)
        norm = 0.0
        for j in range(n):
            d[j] = x[j] - g[j]
            if (q[j] <= lb[j] and d[j] < 0.0) or (q[j] >= ub[j] and d[j] > 0.0):
                d[j] = 0.0
            norm += d[j] * d[j]
        norm = np.sqrt(norm)
        if not norm > 1e-14:
            break
        for j in range(n):
            trial[j] = min(max(q[j] + step * d[j] / norm, lb[j]), ub[j])
        worst, it = converge_goals(frames, jtypes, trial, lb, ub, table, coll, m, tol,
                                   _CORRECTION_STEPS, errors, False)
        evals += it + 2
        if worst <= tol:
            fk_jacobian(frames, jtypes, trial, T, J)
            c_trial = cost_terms(table, trial, T, J, lb, ub, g_trial, sharpness)
            if c_trial < c:
                copy_vec(q, trial)
                copy_vec(g, g_trial)
                constraint_rows(table, T, J, e, Je, errors)
                c = c_trial
                step = min(2.0 * step, _STEP_MAX)
                continue
        step *= 0.5
    return evals


@njit(cache=True, error_model="numpy", inner=True)
def best_turns(jtypes, q, lb, ub, table, T, J, g):
    """The cheapest full-turn copy of the exact solution q (in place), joint by joint: a
    revolute joint whose range spans more than a turn reaches the same pose at q_j + 2πk, and
    no walk moves it there, so each such k inside the limits is tried, the joints in order,
    each keeping the k of least cost, in passes until one changes nothing (LimitMargin's
    smallest margin moves to another joint as one turns: a joint that did not bind in one
    pass may in the next). Exact for Posture and Displacement, which part by joint;
    Manipulability and the constraints do not change. T, J: q's FK and Jacobian, the same for
    every copy. Returns the cost (sharpness 0: the true one)."""
    c = cost_terms(table, q, T, J, lb, ub, g, 0.0)
    turn = 2.0 * np.pi
    for _ in range(q.shape[0]):
        changed = False
        for j in range(q.shape[0]):
            if jtypes[j] != REVOLUTE or ub[j] - lb[j] <= turn:
                continue
            base = q[j]
            best = base
            for k in range(int(np.ceil((lb[j] - base) / turn)),
                           int(np.floor((ub[j] - base) / turn)) + 1):
                if k == 0:
                    continue
                q[j] = base + k * turn
                if not lb[j] <= q[j] <= ub[j]:
                    continue
                c_k = cost_terms(table, q, T, J, lb, ub, g, 0.0)
                if c_k < c:
                    c = c_k
                    best = q[j]
            q[j] = best
            changed = changed or best != base
        if not changed:
            break
    return c
