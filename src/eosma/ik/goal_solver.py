"""Compiled core of EOSMA-LM on goals (:mod:`eosma.objectives.goals`): projected
Levenberg–Marquardt on the stacked constraint rows (:func:`converge_goals`), descent of the
costs in the constraints' null space (:func:`descend`), and the multi-start search that keeps
the best exact solution (:func:`solve_goals`).

Per target, the starts come in EOSMA-LM's order (``x0``, the named configurations, uniform
random starts; :func:`eosma.ik._solver.attempt_stream` gives attempt a its stream, so a
target's answer depends only on the seed, the goals and its index). Without costs the first
start whose constraints all reach ``tol`` ends the search. With costs the search goes on until
``budget[B_EXACT]`` exact solutions are in hand (or the starts run out); the
``budget[B_DESCENDED]`` least costly of them walk down the costs (:func:`descend`), and the
least costly walk is returned. An LM start is cheap beside a walk, and exact solutions land
on the self-motion branches with unequal odds, so many starts find the best branch more often
than many walks.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma._loops import clip_vec, copy_vec, stable_argsort
from eosma.ik._solver import (
    _EOSMA_PARAMS,
    ATTEMPTS,
    FROM_GLOBAL,
    FROM_NAMED,
    FROM_RANDOM,
    FROM_X0,
    NFEV,
    NOT_REACHED,
    STATUS,
    WITHIN,
    attempt_stream,
)
from eosma.kinematics._kernels import ChainArrays, fk_jacobian
from eosma.objectives.dispatch import IK_GOALS
from eosma.objectives.goals.layout import KIND, LIMIT_MARGIN
from eosma.objectives.goals.linalg import cholesky, cholesky_solve
from eosma.objectives.goals.table import constraint_rows, cost_terms
from eosma.optim.eosma import eosma_kernel
from eosma.optim.rng import rand

# Columns of ``stats`` beyond those of eosma.ik._solver it shares (NFEV, ATTEMPTS, STATUS,
# WITHIN): the largest constraint error, the total cost, the exact solutions found
WORST, COST, EXACT = 0, 1, 7
N_STATS = 9
# Fields of the int64 budget: starts, exact solutions to collect (with costs), LM steps per
# start descent steps per exact solution, exact solutions walked, then the EOSMA phase: its
# starts, population, iterations and LM steps after each
B_STARTS, B_EXACT, B_STEPS, B_DESCENT, B_DESCENDED, B_GLOBAL, B_POP, B_ITERS, B_LONG_STEPS \
    = range(9)
N_BUDGET = 9

_LAMBDA0 = 1e-2
_LAMBDA_MAX = 1e6
_STEP0, _STEP_MAX, _STEP_MIN = 0.1, 0.5, 1e-7  # descent steps, rad
_CORRECTION_STEPS = 20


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
def converge_goals(frames, jtypes, q, lb, ub, table, m, tol, max_iter, errors):
    """Projected LM from q (in place, inside [lb, ub]) until every constraint of ``table``
    holds to ``tol``; a joint at a limit that the step pushes outwards is frozen for that
    step, as in :func:`eosma.ik.lm_kernels.converge`. Returns (largest error, steps), with
    each goal's errors in ``errors`` (G, 2)."""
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
    fk_jacobian(frames, jtypes, q, T, J)
    worst = constraint_rows(table, T, J, e, Je, errors)
    cost = 0.0
    for r in range(m):
        cost += e[r] * e[r]
    lam = _LAMBDA0
    it = 0
    while it < max_iter and not worst <= tol:
        it += 1
        for j in range(n):
            free[j] = True
        if not _normal_step(Je, e, m, lam * lam, free, N, dq):
            break
        blocked = False
        for j in range(n):
            if (q[j] <= lb[j] and dq[j] < 0.0) or (q[j] >= ub[j] and dq[j] > 0.0):
                free[j] = False
                blocked = True
        if blocked and not _normal_step(Je, e, m, lam * lam, free, N, dq):
            break
        for j in range(n):
            q_new[j] = min(max(q[j] + dq[j], lb[j]), ub[j])
        fk_jacobian(frames, jtypes, q_new, T, J)
        worst_new = constraint_rows(table, T, J, e_new, Je_new, errors)
        cost_new = 0.0
        for r in range(m):
            cost_new += e_new[r] * e_new[r]
        if cost_new < cost:
            copy_vec(q, q_new)
            for r in range(m):
                e[r] = e_new[r]
                for j in range(n):
                    Je[r, j] = Je_new[r, j]
            worst, cost = worst_new, cost_new
            lam = max(lam / 3.0, 1e-12)
        else:
            lam *= 4.0
            if lam > _LAMBDA_MAX:
                break
    fk_jacobian(frames, jtypes, q, T, J)  # errors of q itself (a rejected trial wrote them)
    worst = constraint_rows(table, T, J, e, Je, errors)
    return worst, it


@njit(cache=True, error_model="numpy")
def descend(frames, jtypes, q, lb, ub, table, m, tol, max_steps, errors):
    """Walk an exact solution q (in place) down the costs of ``table`` while every constraint
    holds to ``tol``: each trial moves ``step`` rad along −(I − J⁺J)·∇c (the cost gradient
    with the constraint rows' part taken out, joints at a limit held), then LM corrects it
    back to ``tol``; it is kept when it holds and costs less (the step doubles, at most
    0.5 rad), else the step halves. Stops below 1e-7 rad or after ``max_steps`` trials. With
    a LimitMargin, whose smooth stand-in sharpens, two more walks at 10× and 100× the
    sharpness go on from there. Returns (the true cost, FK evaluations)."""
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
        if table[k, KIND] == LIMIT_MARGIN:
            levels = 3
    evals = 0
    for level in range(levels):
        evals += _walk(frames, jtypes, q, lb, ub, table, m, tol, max_steps, 10.0 ** level,
                       _STEP0 if level == 0 else 0.01, errors, T, J, e, Je, g, g_trial, x, d,
                       trial, N)
    fk_jacobian(frames, jtypes, q, T, J)
    constraint_rows(table, T, J, e, Je, errors)
    return cost_terms(table, q, T, J, lb, ub, g, 0.0), evals


@njit(cache=True, error_model="numpy", inner=True)
def _walk(frames, jtypes, q, lb, ub, table, m, tol, max_steps, sharpness, step, errors, T, J,
          e, Je, g, g_trial, x, d, trial, N):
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
        worst, it = converge_goals(frames, jtypes, trial, lb, ub, table, m, tol,
                                   _CORRECTION_STEPS, errors)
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


@njit(cache=True, error_model="numpy")
def solve_goals(frames, jtypes, lb, ub, table, m, has_costs, tol, x0, named, root, index,
                budget, q_out, stats, errors):
    """The goals of ``table`` (m stacked constraint rows) for one target into q_out (n,),
    stats (N_STATS,) and each goal's errors (G, 2); see the module text."""
    n = lb.shape[0]
    q = np.empty(n)
    st = np.empty(4, dtype=np.uint64)
    T = np.empty((3, 4))
    J = np.empty((6, n))
    g = np.empty(n)
    has_x0 = x0.shape[0] == n
    n_seeded = (1 if has_x0 else 0) + named.shape[0]
    pool = np.empty((budget[B_EXACT] if has_costs else 0, n))
    pool_cost = np.empty(pool.shape[0])
    pool_kind = np.empty(pool.shape[0], dtype=np.int64)
    best_worst = np.inf
    found = 0
    stats[NFEV] = 0.0
    stats[ATTEMPTS] = 0.0
    status = NOT_REACHED
    for a in range(n_seeded + budget[B_STARTS]):
        if has_x0 and a == 0:
            copy_vec(q, x0)
            kind = FROM_X0
        elif a < n_seeded:
            copy_vec(q, named[a - (1 if has_x0 else 0)])
            kind = FROM_NAMED
        else:
            attempt_stream(root, index, a - n_seeded, st)
            for j in range(n):
                q[j] = lb[j] + (ub[j] - lb[j]) * rand(st)
            kind = FROM_RANDOM
        clip_vec(q, lb, ub)
        worst, it = converge_goals(frames, jtypes, q, lb, ub, table, m, tol, budget[B_STEPS],
                                   errors)
        stats[NFEV] += it + 1
        stats[ATTEMPTS] += 1
        if not worst <= tol:
            if found == 0 and (a == 0 or worst < best_worst):  # the nearest miss so far
                best_worst = worst
                copy_vec(q_out, q)
            continue
        if not has_costs:
            copy_vec(q_out, q)
            status = kind
            found = 1
            break
        copy_vec(pool[found], q)
        fk_jacobian(frames, jtypes, q, T, J)
        pool_cost[found] = cost_terms(table, q, T, J, lb, ub, g, 0.0)
        pool_kind[found] = kind
        found += 1
        if found == pool.shape[0]:
            break
    if found > 0 and has_costs:
        order = stable_argsort(pool_cost[:found])
        best = np.inf
        for t in range(min(found, budget[B_DESCENDED])):
            copy_vec(q, pool[order[t]])
            cost, evals = descend(frames, jtypes, q, lb, ub, table, m, tol, budget[B_DESCENT],
                                  errors)
            stats[NFEV] += evals
            if cost < best:
                best = cost
                copy_vec(q_out, q)
                status = pool_kind[order[t]]
    _finish(frames, jtypes, lb, ub, table, m, q_out, status, found, stats, errors)


@njit(cache=True, error_model="numpy", inline="always")
def _finish(frames, jtypes, lb, ub, table, m, q_out, status, found, stats, errors):
    """Fill stats (and each goal's errors) for the answer q_out."""
    n = q_out.shape[0]
    T = np.empty((3, 4))
    J = np.empty((6, n))
    e = np.zeros(max(m, 1))
    Je = np.zeros((max(m, 1), n))
    g = np.empty(n)
    fk_jacobian(frames, jtypes, q_out, T, J)
    stats[WORST] = constraint_rows(table, T, J, e, Je, errors)
    stats[COST] = cost_terms(table, q_out, T, J, lb, ub, g, 0.0)
    stats[EXACT] = found
    stats[STATUS] = status
    within = True
    for j in range(n):
        within = within and lb[j] <= q_out[j] <= ub[j]
    stats[WITHIN] = 1.0 if within else 0.0


@njit(cache=True, error_model="numpy")
def solve_goals_global(frames, jtypes, lb, ub, table, m, has_costs, tol, root, index, budget,
                       q_out, stats, errors):
    """The EOSMA phase after :func:`solve_goals` (q_out and stats as it left them), compiled
    apart so that a first goal solve compiles no EOSMA: ``budget[B_GLOBAL]`` runs of EOSMA
    (N = ``budget[B_POP]``, ``budget[B_ITERS]`` iterations, the scenario 2 operators of
    EOSMA-LM's global phase) on the goals' fitness
    (:func:`~eosma.objectives.goals.table.goal_fitness`: the constraints' weighted errors
    plus the costs), each best point refined by ``budget[B_LONG_STEPS]`` LM steps; an exact
    one walks down the costs, and the least costly answer of both phases is kept. Without
    costs the first exact run ends it."""
    n = lb.shape[0]
    problem = (np.int64(IK_GOALS), np.int64(1), ChainArrays(frames, jtypes), table, lb, ub,
               np.int64(0))
    q = np.empty(n)
    st = np.empty(4, dtype=np.uint64)
    X0 = np.empty((budget[B_POP], n))
    found = int(stats[EXACT])
    best = stats[COST] if found > 0 else np.inf
    nearest = stats[WORST]
    status = int(stats[STATUS])
    for r in range(budget[B_GLOBAL]):
        attempt_stream(root, index, budget[B_STARTS] + r, st)
        for i in range(X0.shape[0]):
            for j in range(n):
                X0[i, j] = lb[j] + (ub[j] - lb[j]) * rand(st)
        x, _, ev, _, _ = eosma_kernel(problem, lb, ub, X0, budget[B_ITERS], np.int64(1 << 62),
                                      -np.inf, st, _EOSMA_PARAMS)
        copy_vec(q, x)
        clip_vec(q, lb, ub)
        worst, it = converge_goals(frames, jtypes, q, lb, ub, table, m, tol,
                                   budget[B_LONG_STEPS], errors)
        stats[NFEV] += ev + it + 1
        stats[ATTEMPTS] += 1
        if not worst <= tol:
            if found == 0 and worst < nearest:
                nearest = worst
                copy_vec(q_out, q)
            continue
        cost = 0.0
        if has_costs:
            cost, evals = descend(frames, jtypes, q, lb, ub, table, m, tol, budget[B_DESCENT],
                                  errors)
            stats[NFEV] += evals
        if found == 0 or cost < best:
            best = cost
            copy_vec(q_out, q)
            status = FROM_GLOBAL
        found += 1
        if not has_costs:
            break
    _finish(frames, jtypes, lb, ub, table, m, q_out, status, found, stats, errors)
