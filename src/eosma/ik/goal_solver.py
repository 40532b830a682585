"""Compiled core of EOSMA-LM on goals (:mod:`eosma.objectives.goals`): the multi-start search
that keeps the best exact solution (:func:`solve_goals`), its EOSMA phase
(:func:`solve_goals_global`) and their batches, over the local kernels of
:mod:`eosma.ik.goal_lm` (LM on the constraint rows, descent of the costs in their null space).

Per target, the starts come in EOSMA-LM's order: ``x0``, the named configurations, then the
middle of the limits, then uniform random starts (:func:`eosma.ik._solver.attempt_stream`
gives random start a its stream, so a target's answer depends only on the seed, the goals and
its index). Every start but ``x0`` gives up early at a local minimum
(:data:`~eosma.ik.goal_lm.GIVE_UP_EVERY`). Why the middle: from it, 30 LM steps reached the
goals of 65–88 % of 300 random targets per arm and constraint set (position + axis, box +
cone, tool box + axis cone, position + look-at on the xArm7, UR5 and Panda), from one uniform
random start 38–59 % (at the limits LM stalls in local minima); with it, the mean LM
iterations per solve fell by a further 26–31 % (xArm7 box + cone 38.8 → 27.3, UR5 position +
axis 37.5 → 26.0) and the median solve took one start on every arm. Random starts drawn from
the middle half of the ranges did little more (mean attempts 1.56 → 1.45 on xArm7 box + cone,
medians unchanged), so they stay uniform, as EOSMA-LM's. Without costs the first start whose
constraints all reach ``tol`` ends the search. With costs the search
goes on until ``budget[B_EXACT]`` exact solutions are in hand (or the starts run out); the
``budget[B_DESCENDED]`` least costly of them (each first moved to its cheapest full-turn
copy, :func:`~eosma.ik.goal_lm.best_turns`) walk a short way down the costs
(:func:`~eosma.ik.goal_lm.descend`), the two best of those walk on to the end, and the least
costly is returned. An LM start is cheap beside a walk, and exact solutions land
on the self-motion branches with unequal odds, so many starts find the best branch more often
than many walks.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit, prange
from eosma._loops import clip_vec, copy_vec, stable_argsort
from eosma.collision.distance import CollisionArrays
from eosma.ik._solver import (
    _EOSMA_PARAMS,
    ATTEMPTS,
    FROM_GLOBAL,
    FROM_NAMED,
    FROM_RANDOM,
    FROM_X0,
    NFEV,
    NOT_REACHED,
    PENDING,
    STATUS,
    WITHIN,
    _row,
    attempt_stream,
)
from eosma.ik.goal_lm import best_turns, converge_goals, descend
from eosma.kinematics._kernels import ChainArrays, fk_jacobian
from eosma.objectives.dispatch import IK_GOALS
from eosma.objectives.goals.clearance import ONLY_CLOSEST, clearance_index, clearance_state
from eosma.objectives.goals.layout import KIND, LIMIT_MARGIN, MANIPULABILITY, P0, POSTURE, VEC
from eosma.objectives.goals.table import constraint_rows, cost_terms, goal_values, stacked_rows
from eosma.optim.eosma import eosma_kernel
from eosma.optim.rng import rand

# Columns of ``stats`` beyond those of eosma.ik._solver it shares (NFEV, ATTEMPTS, STATUS,
# WITHIN): the largest constraint error, the total cost, the exact solutions found, and with
# a Clearance the pair at the smallest distance (−1: none)
WORST, COST, EXACT, CLOSEST = 0, 1, 7, 9
N_STATS = 10
# Fields of the int64 budget: starts, exact solutions to collect (with costs), LM steps per
# start descent steps per exact solution, exact solutions walked, then the EOSMA phase: its
# starts, population, iterations and LM steps after each
B_STARTS, B_EXACT, B_STEPS, B_DESCENT, B_DESCENDED, B_GLOBAL, B_POP, B_ITERS, B_LONG_STEPS \
    = range(9)
N_BUDGET = 9
FINALISTS = 2  # walks that go on to the end
FROM_MIDDLE = PENDING + 1  # status: found from the middle of the joint limits
POLISH_TOL = 1e-3  # × tol: where an exact answer is polished to (_polish)

@njit(cache=True, error_model="numpy")
def solve_goals(frames, jtypes, lb, ub, table, coll, m, has_costs, tol, x0, named, root,
                index, budget, q_out, stats, errors):
    """The goals of ``table`` (m stacked constraint rows; a Clearance's shapes and
    obstacles in ``coll``) for one target into q_out (n,), stats (N_STATS,) and each goal's
    errors (G, 2); see the module text."""
    n = lb.shape[0]
    q = np.empty(n)
    st = np.empty(4, dtype=np.uint64)
    T = np.empty((3, 4))
    J = np.empty((6, n))
    g = np.empty(n)
    has_x0 = x0.shape[0] == n
    n_seeded = (1 if has_x0 else 0) + named.shape[0] + 1  # + the middle of the limits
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
        elif a < n_seeded - 1:
            copy_vec(q, named[a - (1 if has_x0 else 0)])
            kind = FROM_NAMED
        elif a == n_seeded - 1:
            for j in range(n):
                q[j] = 0.5 * (lb[j] + ub[j])
            kind = FROM_MIDDLE
        else:
            attempt_stream(root, index, a - n_seeded, st)
            for j in range(n):
                q[j] = lb[j] + (ub[j] - lb[j]) * rand(st)
            kind = FROM_RANDOM
        clip_vec(q, lb, ub)
        worst, it = converge_goals(frames, jtypes, q, lb, ub, table, coll, m, tol,  # x0 never
                                   budget[B_STEPS], errors, a > 0 or not has_x0)  # gives up
        stats[NFEV] += it + 1
        stats[ATTEMPTS] += 1
        if not worst <= tol:
            if found == 0 and (a == 0 or worst < best_worst):  # the nearest miss so far
                best_worst = worst
                copy_vec(q_out, q)
            continue
        if not has_costs:
            if worst > POLISH_TOL * tol:
                stats[NFEV] += _polish(frames, jtypes, q, lb, ub, table, coll, m, tol, errors)
            copy_vec(q_out, q)
            status = kind
            found = 1
            break
        fk_jacobian(frames, jtypes, q, T, J)
        pool_cost[found] = best_turns(jtypes, q, lb, ub, table, T, J, g)
        copy_vec(pool[found], q)
        pool_kind[found] = kind
        found += 1
        if found == pool.shape[0]:
            break
    if found > 0 and has_costs:
        status = _walk_pool(frames, jtypes, lb, ub, table, coll, m, tol, budget, pool,
                            pool_cost, pool_kind, found, q_out, stats, errors)
    _finish(frames, jtypes, lb, ub, table, coll, m, q_out, status, found, stats, errors)


@njit(cache=True, error_model="numpy", inline="always")
def _walk_pool(frames, jtypes, lb, ub, table, coll, m, tol, budget, pool, pool_cost,
               pool_kind, found, q_out, stats, errors):
    """The walks of the exact solutions in ``pool``: the ``budget[B_DESCENDED]`` least costly
    walk a quarter of ``budget[B_DESCENT]`` steps each (LimitMargin's stand-in unsharpened:
    they only rank), then the :data:`FINALISTS` best of those walk on for
    ``budget[B_DESCENT]`` more, are polished and take their cheapest full-turn copy again
    (:func:`~eosma.ik.goal_lm.best_turns`); the least costly goes to q_out. Returns its
    start's kind."""
    walked = min(found, budget[B_DESCENDED])
    order = stable_argsort(pool_cost[:found])
    W = np.empty((walked, q_out.shape[0]))
    c = np.empty(walked)
    for t in range(walked):
        copy_vec(W[t], pool[order[t]])
        c[t], evals = descend(frames, jtypes, W[t], lb, ub, table, coll, m, tol,
                              max(budget[B_DESCENT] // 4, 1), errors, False)
        stats[NFEV] += evals
    best = np.inf
    status = NOT_REACHED
    ranked = stable_argsort(c)
    T = np.empty((3, 4))
    J = np.empty((6, q_out.shape[0]))
    g = np.empty(q_out.shape[0])
    for u in range(min(walked, FINALISTS)):
        t = ranked[u]
        _, evals = descend(frames, jtypes, W[t], lb, ub, table, coll, m, tol,
                           budget[B_DESCENT], errors, True)
        stats[NFEV] += evals + _polish(frames, jtypes, W[t], lb, ub, table, coll, m, tol,
                                       errors)
        fk_jacobian(frames, jtypes, W[t], T, J)  # the walk may have moved the binding joint
        cost = best_turns(jtypes, W[t], lb, ub, table, T, J, g)
        if cost < best:
            best = cost
            copy_vec(q_out, W[t])
            status = pool_kind[order[t]]
    return status


@njit(cache=True, error_model="numpy", inline="always")
def _polish(frames, jtypes, q, lb, ub, table, coll, m, tol, errors):
    """An exact solution holds to tol but, its last step having stopped at tol, maybe only
    just (a walked one; or an LM start: 2 of 1200 Panda and iiwa14 constraint solves ended at
    9.7–9.98e-10 rad, which pinocchio's FK read as over 1e-9): a few LM steps towards
    1e-3·tol take it well inside, where another FK of the same arm (pinocchio's differs from
    eosma's by ~1e-11) reads it within tol too; none when it is there already. Returns the
    steps (q moves by about tol, a cost by less)."""
    trial = q.copy()
    worst, it = converge_goals(frames, jtypes, trial, lb, ub, table, coll, m, POLISH_TOL * tol,
                               10, errors, False)
    if worst <= tol:
        copy_vec(q, trial)
    return it


@njit(cache=True, error_model="numpy", inline="always")
def _finish(frames, jtypes, lb, ub, table, coll, m, q_out, status, found, stats, errors):
    """Fill stats and each goal's values (errors, and the costs' values in their own sense:
    :func:`~eosma.objectives.goals.table.goal_values`) for the answer q_out."""
    n = q_out.shape[0]
    T = np.empty((3, 4))
    J = np.empty((6, n))
    e = np.zeros(max(m, 1))
    Je = np.zeros((max(m, 1), n))
    g = np.empty(n)
    fk_jacobian(frames, jtypes, q_out, T, J)
    stats[WORST] = constraint_rows(table, T, J, e, Je, errors)
    stats[COST] = cost_terms(table, q_out, T, J, lb, ub, g, 0.0)
    goal_values(table, q_out, T, J, lb, ub, errors)
    stats[CLOSEST] = -1.0
    kc = clearance_index(table)
    if kc >= 0:
        P = coll.checked.shape[0] * coll.kind.shape[0] + coll.pairs.shape[0]
        d = np.empty(P)
        dmin, at, _ = clearance_state(frames, jtypes, q_out, coll, ONLY_CLOSEST, d,
                                      np.empty((0, n)), np.empty(0, dtype=np.int64))
        errors[kc, 0] = max(0.0, table[kc, P0] - dmin)
        errors[kc, 1] = dmin
        stats[WORST] = max(stats[WORST], errors[kc, 0])
        stats[CLOSEST] = at
    stats[EXACT] = found
    stats[STATUS] = status
    within = True
    for j in range(n):
        within = within and lb[j] <= q_out[j] <= ub[j]
    stats[WITHIN] = 1.0 if within else 0.0


@njit(cache=True, error_model="numpy")
def solve_goals_global(frames, jtypes, lb, ub, table, coll, m, has_costs, tol, root, index,
                       budget, q_out, stats, errors):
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
               coll)
    q = np.empty(n)
    st = np.empty(4, dtype=np.uint64)
    T = np.empty((3, 4))
    J = np.empty((6, n))
    g = np.empty(n)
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
        worst, it = converge_goals(frames, jtypes, q, lb, ub, table, coll, m, tol,
                                   budget[B_LONG_STEPS], errors, False)
        stats[NFEV] += ev + it + 1
        stats[ATTEMPTS] += 1
        if not worst <= tol:
            if found == 0 and worst < nearest:
                nearest = worst
                copy_vec(q_out, q)
            continue
        cost = 0.0
        if has_costs:
            fk_jacobian(frames, jtypes, q, T, J)
            best_turns(jtypes, q, lb, ub, table, T, J, g)
            cost, evals = descend(frames, jtypes, q, lb, ub, table, coll, m, tol,
                                  budget[B_DESCENT], errors, True)
            stats[NFEV] += evals
        stats[NFEV] += _polish(frames, jtypes, q, lb, ub, table, coll, m, tol, errors)
        if found == 0 or cost < best:
            best = cost
            copy_vec(q_out, q)
            status = FROM_GLOBAL
        found += 1
        if not has_costs:
            break
    _finish(frames, jtypes, lb, ub, table, coll, m, q_out, status, found, stats, errors)


@njit(cache=True, error_model="numpy", inline="always")
def _table_shape(table):
    """(stacked constraint rows, whether it has costs) of one goal table."""
    has_costs = False
    for k in range(table.shape[0]):
        kind = int(table[k, KIND])
        if kind == POSTURE or kind == LIMIT_MARGIN or kind == MANIPULABILITY:
            has_costs = True
    return stacked_rows(table), has_costs


@njit(cache=True, error_model="numpy")
def solve_one(frames, jtypes, lb, ub, table, body, ends, radius, checked, pairs, kind, pose,
              dims, tol, x0, named, root, budget, q_out, stats, errors):
    """:func:`solve_goals` on one target from Python (index 0), the collision record given
    as its eight arrays (numba types a NamedTuple argument anew on each call, 6–8 µs; arrays
    take its fast path) and m, has_costs read off the table."""
    coll = CollisionArrays(body, ends, radius, checked, pairs, kind, pose, dims)
    m, has_costs = _table_shape(table)
    solve_goals(frames, jtypes, lb, ub, table, coll, m, has_costs, tol, x0, named, root, 0,
                budget, q_out, stats, errors)


@njit(cache=True, error_model="numpy")
def solve_one_global(frames, jtypes, lb, ub, table, body, ends, radius, checked, pairs, kind,
                     pose, dims, tol, root, budget, q_out, stats, errors):
    """:func:`solve_goals_global` after :func:`solve_one`, its arguments given alike."""
    coll = CollisionArrays(body, ends, radius, checked, pairs, kind, pose, dims)
    m, has_costs = _table_shape(table)
    solve_goals_global(frames, jtypes, lb, ub, table, coll, m, has_costs, tol, root, 0,
                       budget, q_out, stats, errors)


@njit(cache=True, error_model="numpy", parallel=True)
def solve_goals_many(frames, jtypes, lb, ub, tables, coll, tol, X0, named, root, first_index,
                     budget, Q, S, E):
    """:func:`solve_goals` on every table of ``tables`` (M, G, W) over all threads; X0 has 0,
    1 or M rows. Row i draws from streams of its index alone, as one solve does."""
    for i in prange(tables.shape[0]):
        m, has_costs = _table_shape(tables[i])
        solve_goals(frames, jtypes, lb, ub, tables[i], coll, m, has_costs, tol, _row(X0, i),
                    named, root, first_index + i, budget, Q[i], S[i], E[i])


@njit(cache=True, error_model="numpy", parallel=True)
def solve_goals_pending(frames, jtypes, lb, ub, tables, coll, tol, root, first_index, budget,
                        rows, Q, S, E):
    """:func:`solve_goals_global` on the rows ``rows`` (int64) over all threads."""
    for p in prange(rows.shape[0]):
        i = rows[p]
        m, has_costs = _table_shape(tables[i])
        solve_goals_global(frames, jtypes, lb, ub, tables[i], coll, m, has_costs, tol, root,
                           first_index + i, budget, Q[i], S[i], E[i])


@njit(cache=True, error_model="numpy")
def track_goals(frames, jtypes, lb, ub, tables, writable, coll, tol, q0, named, root, budget,
                Q, S, E):
    """A path of goal tables (K, G, W) whose last goal is a Displacement, given read-only (as
    every other goal kernel takes them, so that they compile once for all) and as a writable
    view of the same memory: waypoint
    k starts from the answer to k − 1 (k = 0 from q0), which its Displacement row is set to,
    so each answer is the solution closest to the previous one that the walk reaches; the
    random starts and the EOSMA phase run only where that start fails. After a waypoint not
    reached, the next starts from the last answer that was."""
    n = lb.shape[0]
    prev = np.empty(n)
    copy_vec(prev, q0)
    last = tables.shape[1] - 1
    for k in range(tables.shape[0]):
        table = tables[k]
        for j in range(n):
            writable[k, last, VEC + j] = prev[j]
        m, has_costs = _table_shape(table)
        solve_goals(frames, jtypes, lb, ub, table, coll, m, has_costs, tol, prev, named, root,
                    k, budget, Q[k], S[k], E[k])
        if S[k, STATUS] == NOT_REACHED:
            solve_goals_global(frames, jtypes, lb, ub, table, coll, m, has_costs, tol, root, k,
                               budget, Q[k], S[k], E[k])
        if S[k, STATUS] != NOT_REACHED:
            copy_vec(prev, Q[k])
