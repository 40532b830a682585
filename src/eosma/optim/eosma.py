"""EOSMA: the hybrid equilibrium optimizer – slime mould algorithm of Yin et al. (2022).

Yin S., Luo Q., Zhou G., Zhou Y., Zhu B. "An equilibrium optimizer slime mould algorithm for
inverse kinematics of the 7-DOF robotic manipulator", Scientific Reports 12, 9421 (2022):
Eq. 15 (location update), Eq. 16 (random difference mutation), Eq. 17 (boundary check),
Eq. 18 (greedy personal best), Algorithm 1, Table 3 (parameters).

Choices where the paper is silent, each following the original code of its parent algorithm
(EO: Faramarzi et al. 2020; SMA: Li et al. 2020) or, where neither has the piece, the authors'
sibling EOSMA code:

* EO branch (Eq. 6–9 with C → pBest): λ and r are drawn per dimension, r1 and r2 (hence the
  generation-rate control GCP) once per agent, and one pool member per agent, as in EO's code.
  G uses pBest_i in place of C as Eq. 15 does in the first term.
* The equilibrium pool holds the four best points of the first evaluation of each iteration
  (Algorithm 1 line 7) seen so far (kept sorted, a strictly better point shifts the others
  down) and their mean, Eq. 7. It is updated at line 8 only: Algorithm 1 has no pool update
  after the mutation's evaluation (lines 24–25), so with q = 1 the points of line 24 reach
  pBest and gBest but not the pool.
* SMA weight Eq. 4 uses log10 and ``eps`` in the denominator, as SMA's code does
  (W in [0.699, 1.301]); S is the fitness of the points evaluated this iteration, bF/wF their
  best and worst; r is drawn per dimension; the z test and the two random agents A and B of
  Eq. 15's second case once per agent. The source of that choice is Eq. 15 itself, which
  writes whole vectors pBest_A, pBest_B with no dimension index (Algorithm 1 line 14 lists A
  and B without saying how often). It is not SMA's code, which draws A and B per dimension
  (:func:`eosma.optim.baselines.sma.approach_food`).
* t runs 1 … max_t in both t1 (Eq. 8) and a (Eq. 3), so a = atanh(1 − t/max_t) is finite.
* Eq. 16: SF is drawn once per iteration in [0.3, 0.6] (the sibling code draws it once per
  iteration); R1, R2, R3 are drawn per agent. The sibling code's random-restart branch is not
  in the paper and is left out.
* Eq. 17 uses the agent's location before the update as X(t); a NaN coordinate (from a
  degenerate step) returns to that location too.
* Algorithm 1 line 3's initial evaluation and line 7's evaluation of the same, unchanged
  population coincide; the population is evaluated once, so a run costs max_t·N evaluations
  with q = 0 and max_t·2N with q = 1 (scenario 1: 25,000; scenario 2: 200,000). The paper's
  scenario 2 protocol therefore gives EOSMA twice the evaluations of EO, SMA and most others
  at the same N and max_t (100,000); tables under that protocol say so.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma._loops import copy_mat, copy_vec, fill_vec
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.baselines.sma import slime_weight_scale
from eosma.optim.ops import (
    evaluate_budget,
    greedy_select,
    repair_midpoint,
    should_stop,
    update_best,
)
from eosma.optim.rng import rand, randint
from eosma.paper import PRESETS, TABLE3


@njit(cache=True, inner=True)
def _pool_insert(pool, pool_f, x, fx):
    """Insert x into the sorted four-best pool when strictly better than a member."""
    k = 4
    while k > 0 and fx < pool_f[k - 1]:
        k -= 1
    if k == 4:
        return
    for m in range(3, k, -1):
        pool_f[m] = pool_f[m - 1]
        copy_vec(pool[m], pool[m - 1])
    pool_f[k] = fx
    copy_vec(pool[k], x)


@njit(cache=True, inner=True)
def adaptive_t1_a(t, max_iter, a2):
    """t1 of Eq. 8 and a of Eq. 3 at iteration t (1 … max_t)."""
    ratio = t / max_iter
    t1 = (1.0 - ratio) ** (a2 * ratio)
    a = np.arctanh(1.0 - ratio) if ratio < 1.0 else 0.0
    return t1, a


@njit(cache=True, inline="always")
def eo_move(X, i, pbest, eq, a1, t1, GP, V, rng):
    """Eq. 15, first case: EO's concentration update (Eq. 6–9) with C → pBest_i."""
    r1 = rand(rng)
    r2 = rand(rng)
    gcp = 0.5 * r1 if r2 >= GP else 0.0
    for j in range(X.shape[1]):
        lam = rand(rng)
        r = rand(rng)
        sgn = 1.0 if r - 0.5 > 0.0 else (-1.0 if r - 0.5 < 0.0 else 0.0)
        F = a1 * sgn * (np.exp(-lam * t1) - 1.0)
        G = gcp * (eq[j] - lam * pbest[i, j]) * F
        X[i, j] = eq[j] + (pbest[i, j] - eq[j]) * F + G * (1.0 - F) / (lam * V)


@njit(cache=True, inline="always")
def slime_move(X, i, gbest, pbest, w_scale_i, a, rng):
    """Eq. 15, second case: gBest + vb·(W·pBest_A − pBest_B), vb ∈ [−a, a]."""
    N = pbest.shape[0]
    A = randint(rng, N)
    B = randint(rng, N)
    for j in range(X.shape[1]):
        vb = a * (2.0 * rand(rng) - 1.0)
        W = 1.0 + w_scale_i * rand(rng)
        X[i, j] = gbest[j] + vb * (W * pbest[A, j] - pbest[B, j])


@njit(cache=True, inner=True)
def difference_mutation(X, pbest, sf_lo, sf_hi, rng):
    """Eq. 16: X_i = pBest_R1 + SF·(pBest_R2 − pBest_R3), SF ∈ [sf_lo, sf_hi] per iteration."""
    N, D = X.shape
    sf = sf_lo + (sf_hi - sf_lo) * rand(rng)
    for i in range(N):
        r_1 = randint(rng, N)
        r_2 = randint(rng, N)
        r_3 = randint(rng, N)
        for j in range(D):
            X[i, j] = pbest[r_1, j] + sf * (pbest[r_2, j] - pbest[r_3, j])


@njit(cache=True)
def eosma_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    z, q, a1, a2, V, GP, sf_min, sf_max = params[0], params[1], params[2], params[3], params[4], \
        params[5], params[6], params[7]
    N, D = X.shape
    X = X.copy()
    X_old = X.copy()
    f = np.empty(N)
    pbest = X.copy()
    # np.empty and fill_vec, not np.full / np.zeros: five library compiles fewer (issue 11)
    pfit = np.empty(N)
    fill_vec(pfit, np.inf)
    gbest = X[0].copy()
    gfit = np.inf
    pool = np.empty((5, D))  # the four best points and their mean (Eq. 7)
    for k in range(5):
        fill_vec(pool[k], 0.0)
    pool_f = np.empty(4)
    fill_vec(pool_f, np.inf)
    w_scale = np.empty(N)  # set by slime_weight_scale before its first use
    history = np.empty(max_iter)
    nfev = 0
    nit = 0
    for t in range(1, max_iter + 1):
        # lines 6–9: boundary check, fitness, equilibrium pool, personal and global best
        repair_midpoint(X, X_old, lb, ub)
        nfev += evaluate_budget(problem, X, f, nfev, max_nfev)
        for i in range(N):
            if f[i] < pool_f[3]:
                _pool_insert(pool, pool_f, X[i], f[i])
        for j in range(D):
            pool[4, j] = 0.25 * (pool[0, j] + pool[1, j] + pool[2, j] + pool[3, j])
        greedy_select(pbest, pfit, X, f)
        gfit = update_best(gbest, gfit, X, f)
        nit = t
        if should_stop(nfev, max_nfev, gfit, target):
            history[t - 1] = gfit
            break
        # lines 10–14: weights (Eq. 4) and adaptive variables t1 (Eq. 8), a (Eq. 3)
        slime_weight_scale(f, w_scale)
        t1, a = adaptive_t1_a(t, max_iter, a2)
        copy_mat(X_old, X)
        # lines 15–21: Eq. 15
        for i in range(N):
            if rand(rng) < z:
                eo_move(X, i, pbest, pool[randint(rng, pool.shape[0])], a1, t1, GP, V, rng)
            else:
                slime_move(X, i, gbest, pbest, w_scale[i], a, rng)
        # lines 22–27: evaluate, then the random difference mutation Eq. 16
        if rand(rng) < q:
            repair_midpoint(X, X_old, lb, ub)
            nfev += evaluate_budget(problem, X, f, nfev, max_nfev)
            greedy_select(pbest, pfit, X, f)
            gfit = update_best(gbest, gfit, X, f)
            if should_stop(nfev, max_nfev, gfit, target):
                history[t - 1] = gfit
                break
            copy_mat(X_old, X)
            difference_mutation(X, pbest, sf_min, sf_max, rng)
        history[t - 1] = gfit
    return gbest, gfit, nfev, nit, history[:nit]


def _evals_per_iter(n: int, p) -> float:
    return n * (1.0 + min(max(p["q"], 0.0), 1.0))


EOSMA = AlgorithmSpec(
    name="EOSMA",
    kernel=eosma_kernel,
    domains={
        "z": Param(0.5, 0, 1, note="probability of the EO move"),
        "q": Param(1.0, 0, 1, note="probability of the difference mutation"),
        "a1": Param(2.0, 0, low_open=True), "a2": Param(2.0, 0, low_open=True),
        "V": Param(1.0, 1e-6, 1e6, note="unit volume"), "GP": Param(0.5, 0, 1),
        "sf_min": Param(0.3, 0, 2), "sf_max": Param(0.6, 0, 2)},
    pop_size=100,
    max_iter=1000,
    citation="Yin, Luo, Zhou, Zhou, Zhu (2022), Sci. Rep. 12:9421, Eq. 15-18, Algorithm 1",
    presets={
        # Table 3 and the parameter settings text: scenario 1 position only, scenario 2 pose
        PRESETS["position"]: {"pop_size": TABLE3["position"][0],
                              "max_iter": TABLE3["position"][1], "q": 0.0, "a1": 1.0, "a2": 2.0},
        PRESETS["pose"]: {"pop_size": TABLE3["pose"][0], "max_iter": TABLE3["pose"][1],
                          "q": 1.0, "a1": 2.0, "a2": 2.0},
    },
    evals_per_iter=_evals_per_iter,
    min_pop_size=3,
)
