"""MOGWO: the multi-objective grey wolf optimizer of Mirjalili, Saremi, Mirjalili and Coelho
(2016), with the parameters of the paper's Table 4 (α 0.1, 10 grids, β 4, γ 2).

Mirjalili S., Saremi S., Mirjalili S. M., Coelho L. S. "Multi-objective grey wolf optimizer: A
novel algorithm for multi-criterion optimization", Expert Systems with Applications 47, 106-119
(2016): GWO's hunting (Eq. 3.1-3.11: D = |C·X_p − X|, X_k = X_p − A·D, C = 2·r2, A = 2a·r1 − a,
X ← (X1 + X2 + X3)/3, a from 2 to 0) with the three leaders drawn from an archive of
non-dominated solutions through MOPSO's adaptive grid. Where the paper is silent or short,
this follows the authors' code (``MOGWO.m`` and its helpers, built on Kalami Heris's 2011 MOPSO
code):

* grid (:mod:`._grid`): ``CreateHypercubes`` puts nGrid − 1 boundaries per objective over the
  range inflated by α (nGrid − 2 inner cells plus two open ones);
* leaders: ``SelectLeader`` draws an occupied cell by roulette on n^(−β) (a power, not the
  exponential of Yarpiz's MOPSO), then a uniform member of it. Per wolf, delta is drawn from the
  archive, beta from the archive without delta, alpha from the archive without delta and beta,
  each with the occupancy of its own reduced archive; with two members alpha is drawn from the
  whole archive, with one all three are that member (the code's ``rep2``/``rep3``);
* A: the code draws A per coordinate for the delta term but one scalar A per wolf for the beta
  and the alpha terms (``A=2.*a.*rand()-a``); C = 2·rand per coordinate for all three. This
  follows the code;
* a = 2 − 2t/T for t = 1 … T (``a=2-it*((2)/MaxIt)``);
* archive: the wolves are merged after every iteration and only non-dominated, duplicate-free
  objective vectors kept (the code keeps duplicates); grid indices are computed in the *old*
  grid; only when the archive is over capacity are members deleted (roulette on n^γ, occupancy
  recounted after each deletion, ``DeleteFromRep``) and the grid rebuilt from the remaining
  members, whose indices are recomputed at the next update, as in the code. An initial archive
  over capacity is cut the same way (the code does not cut it before the first iteration);
* bounds: clipping before evaluation.

Evaluations: N before the loop, N per iteration (the code evaluates each wolf after its move;
the leaders do not change within an iteration, so evaluating the pack as a batch is the same).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.baselines._grid import (
    grid_create,
    grid_delete,
    grid_index,
    grid_select,
    merge_nondominated,
)
from eosma.optim.ops import archive_buffers, clip_bounds, evaluate_multi_budget
from eosma.optim.pareto import archive_stop, budget_spent
from eosma.optim.rng import rand


@njit(cache=True, inner=True)
def select_leaders(idx, count, active, beta, rng):
    """Delta, beta and alpha rows of ``MOGWO.m`` (see the module docstring)."""
    for i in range(count):
        active[i] = True
    d = grid_select(idx, count, active, beta, True, rng)
    if count == 1:
        return d, d, d
    active[d] = False
    b = grid_select(idx, count, active, beta, True, rng)
    if count == 2:
        active[d] = True
        a = grid_select(idx, count, active, beta, True, rng)
        return d, b, a
    active[b] = False
    a = grid_select(idx, count, active, beta, True, rng)
    return d, b, a


@njit(cache=True, inner=True)
def _truncate(AX, AF, idx, count, capacity, edges, n_edges, alpha, gamma, rng):
    if count > capacity:
        count = grid_delete(AX, AF, idx, count, count - capacity, gamma, True, rng)
        edges = grid_create(AF, count, n_edges, alpha)
    return count, edges


@njit(cache=True)
def mogwo_kernel(problem, lb, ub, X, max_iter, max_nfev, capacity, rng, params):
    alpha, n_grid, beta, gamma = params[0], params[1], params[2], params[3]
    n_edges = max(int(n_grid) - 1, 1)
    N, D = X.shape
    M = problem[1]
    X = X.copy()
    F = np.empty((N, M))
    AX, AF = archive_buffers(capacity, N, D, M)
    idx = np.zeros(capacity + N, dtype=np.int64)
    active = np.ones(capacity + N, dtype=np.bool_)
    nfev = evaluate_multi_budget(problem, X, F, 0, max_nfev)
    count = merge_nondominated(AX, AF, 0, X, F)
    edges = grid_create(AF, count, n_edges, alpha)
    grid_index(AF, count, edges, idx)
    count, edges = _truncate(AX, AF, idx, count, capacity, edges, n_edges, alpha, gamma, rng)
    nit = 0
    if archive_stop(nfev, max_nfev, count):
        return AX[:count].copy(), AF[:count].copy(), nfev, nit
    for t in range(1, max_iter + 1):
        a = 2.0 - t * (2.0 / max_iter)
        for i in range(N):
            d, b, al = select_leaders(idx, count, active, beta, rng)
            A2 = 2.0 * a * rand(rng) - a
            A3 = 2.0 * a * rand(rng) - a
            for j in range(D):
                x = X[i, j]
                A1 = 2.0 * a * rand(rng) - a
                x1 = AX[d, j] - A1 * abs(2.0 * rand(rng) * AX[d, j] - x)
                x2 = AX[b, j] - A2 * abs(2.0 * rand(rng) * AX[b, j] - x)
                x3 = AX[al, j] - A3 * abs(2.0 * rand(rng) * AX[al, j] - x)
                X[i, j] = (x1 + x2 + x3) / 3.0
        clip_bounds(X, lb, ub)
        nfev += evaluate_multi_budget(problem, X, F, nfev, max_nfev)
        count = merge_nondominated(AX, AF, count, X, F)
        grid_index(AF, count, edges, idx)
        count, edges = _truncate(AX, AF, idx, count, capacity, edges, n_edges, alpha, gamma,
                                 rng)
        nit = t
        if budget_spent(nfev, max_nfev):
            break
    return AX[:count].copy(), AF[:count].copy(), nfev, nit


MOGWO = AlgorithmSpec(
    name="MOGWO",
    kernel=mogwo_kernel,
    domains={"alpha": Param(0.1, 0), "n_grid": Param(10.0, 1, 1000, integer=True),
             "beta": Param(4.0, 0), "gamma": Param(2.0, 0)},
    pop_size=100,
    max_iter=1000,
    citation="Mirjalili, Saremi, Mirjalili, Coelho (2016), Expert Syst. Appl. 47:106-119; "
             "code: Mirjalili, MOGWO.m v1.0",
    multiobjective=True,
    min_pop_size=2,
)
