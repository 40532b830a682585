"""MOEOSMA: the multi-objective EOSMA of Yin et al. (2022), "EOSMA for multi-objective
problems" and Algorithm 2 (Eq. 15–21), with Table 4's parameters.

The EOSMA operators (Eq. 15–17) stay as in :mod:`eosma.optim.eosma`; around them:

* an archive of non-dominated solutions, capacity = archive size, updated by steps (1)–(5)
  (:func:`eosma.optim.pareto.archive_update`): merge, drop dominated and duplicate objective
  vectors, rank by congestion, remove crowded members by roulette (Eq. 20) while over capacity;
* congestion: members within (max − min) / archive size of a member in every objective (Eq.
  19). The paper calls this a hypersphere of radius vector hr; with one radius per objective the
  region is a box, which is also what the authors' MOEOSMA code and Mirjalili's MOALO/MSSA
  ranking use;
* equilibrium pool = every archive member of the lowest congestion (so its size varies); each
  agent draws its X_eq (EO branch) or gBest (SMA branch) from it. "Each iteration randomly
  selects a solution in the equilibrium pool as gBest" reads either as once per iteration or
  afresh for each agent; the authors' MOEOSMA code draws per agent, and so does this;
* Eq. 4's weights sort the population on objective rem(t, M) + 1 (Eq. 21), t = 1 … max_t;
* Eq. 18 for several objectives (the paper states it for one fitness only): as in the
  authors' MOEOSMA code, the new point replaces pBest_i unless pBest_i is strictly better in
  every objective. ``pbest_dominance=1`` takes the other reading, replace only when the new
  point dominates pBest_i (Eq. 11). Measured: at P2, 168 of 200 runs reach the largest HV
  with the authors' rule, 177 of 200 with dominance (a difference within noise); at P1, mean
  HV 5.0332 against 5.0366 (20 runs); on ZDT1 (5-D, N = 50, 300 iterations, 10 seeds) the
  median IGD is 0.014 against 0.090: with dominance the personal bests stop moving along
  the front;
* the archive is updated after both evaluations of an iteration (Algorithm 2, lines 7 and 29).

Other choices are those of :mod:`eosma.optim.eosma` (log10 weights, SF once per iteration …).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.baselines.sma import slime_weight_scale
from eosma.optim.eosma import (
    adaptive_t1_a,
    difference_mutation,
    eo_move,
    slime_move,
)
from eosma.optim.ops import archive_buffers, evaluate_multi_budget, repair_midpoint
from eosma.optim.pareto import (
    all_finite,
    archive_stop,
    archive_update,
    budget_spent,
    dominates,
)
from eosma.optim.rng import rand, randint


@njit(cache=True, inner=True)
def _update_pbest(pbest, pF, X, F, pbest_dominance):
    """Eq. 18: pBest_i ← X_i unless pBest_i is strictly better in every objective (the
    authors' code); with ``pbest_dominance``, only when X_i dominates pBest_i (Eq. 11)."""
    N, M = F.shape
    for i in range(N):
        if not all_finite(F[i]):
            continue
        if pbest_dominance:
            if not all_finite(pF[i]) or dominates(F[i], pF[i]):
                pbest[i] = X[i]
                pF[i] = F[i]
            continue
        old_better = True  # in every objective, strictly
        for k in range(M):
            if not pF[i, k] < F[i, k]:
                old_better = False
        if not old_better:
            pbest[i] = X[i]
            pF[i] = F[i]


@njit(cache=True, inner=True)
def _least_crowded(ranks, count):
    m = ranks[0]
    for i in range(count):
        m = min(m, ranks[i])
    idx = np.empty(count, dtype=np.int64)
    n = 0
    for i in range(count):
        if ranks[i] == m:
            idx[n] = i
            n += 1
    return idx[:n]


@njit(cache=True)
def moeosma_kernel(problem, lb, ub, X, max_iter, max_nfev, capacity, rng, params):
    z, q, a1, a2, V, GP, sf_min, sf_max = params[0], params[1], params[2], params[3], params[4], \
        params[5], params[6], params[7]
    pbest_dominance = params[8] > 0.5
    N, D = X.shape
    M = problem[1]
    X = X.copy()
    X_old = X.copy()
    F = np.empty((N, M))
    pbest = X.copy()
    pF = np.full((N, M), np.inf)
    AX, AF = archive_buffers(capacity, N, D, M)
    ranks = np.zeros(capacity + N, dtype=np.int64)
    count = np.int64(0)  # not a literal 0: numba would compile the archive update for it too
    w_scale = np.zeros(N)
    S = np.empty(N)
    nfev = 0
    nit = 0
    for t in range(1, max_iter + 1):
        repair_midpoint(X, X_old, lb, ub)
        nfev += evaluate_multi_budget(problem, X, F, nfev, max_nfev)
        count = archive_update(AX, AF, count, X, F, capacity, rng, ranks)
        _update_pbest(pbest, pF, X, F, pbest_dominance)
        nit = t
        if archive_stop(nfev, max_nfev, count):
            break
        pool = _least_crowded(ranks, count)
        n_pool = pool.shape[0]
        obj = t % M  # Eq. 21: objective rem(t, M) + 1, counted from 1
        for i in range(N):
            S[i] = F[i, obj]
        slime_weight_scale(S, w_scale)
        t1, a = adaptive_t1_a(t, max_iter, a2)
        X_old[:, :] = X
        for i in range(N):
            leader = AX[pool[randint(rng, n_pool)]]  # X_eq or gBest, from the pool
            if rand(rng) < z:
                eo_move(X, i, pbest, leader, a1, t1, GP, V, rng)
            else:
                slime_move(X, i, leader, pbest, w_scale[i], a, rng)
        if rand(rng) < q:
            repair_midpoint(X, X_old, lb, ub)
            nfev += evaluate_multi_budget(problem, X, F, nfev, max_nfev)
            count = archive_update(AX, AF, count, X, F, capacity, rng, ranks)
            _update_pbest(pbest, pF, X, F, pbest_dominance)
            if budget_spent(nfev, max_nfev):
                break
            X_old[:, :] = X
            difference_mutation(X, pbest, sf_min, sf_max, rng)
    return AX[:count].copy(), AF[:count].copy(), nfev, nit


MOEOSMA = AlgorithmSpec(
    name="MOEOSMA",
    kernel=moeosma_kernel,
    domains={
        "z": Param(0.5, 0, 1, note="probability of the EO move"),
        "q": Param(1.0, 0, 1, note="probability of the difference mutation"),
        "a1": Param(2.0, 0, low_open=True), "a2": Param(2.0, 0, low_open=True),
        "V": Param(1.0, 1e-6, 1e6, note="unit volume"), "GP": Param(0.5, 0, 1),
        "sf_min": Param(0.3, 0, 2), "sf_max": Param(0.6, 0, 2),
        "pbest_dominance": Param(0.0, 0, 1, integer=True)},
    pop_size=100,
    max_iter=1000,
    citation="Yin, Luo, Zhou, Zhou, Zhu (2022), Sci. Rep. 12:9421, Eq. 15-21, Algorithm 2, "
             "Table 4",
    multiobjective=True,
    evals_per_iter=lambda n, p: n * (1.0 + min(max(p["q"], 0.0), 1.0)),
    min_pop_size=3,
)
