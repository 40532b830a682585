"""I-GWO: the improved grey wolf optimizer of Nadimi-Shahraki, Taghian and Mirjalili (2021).

Nadimi-Shahraki M. H., Taghian S., Mirjalili S. "An improved grey wolf optimizer for solving
engineering problems", Expert Systems with Applications 166, 113917 (2021): the GWO
candidate X_i-GWO (GWO's equations, a decreasing linearly from 2 to 0), Eq. 10 (radius
R_i = ‖X_i(t) − X_i-GWO(t+1)‖), Eq. 11 (neighbourhood N_i = {X_j : ‖X_i(t) − X_j(t)‖ ≤ R_i}),
Eq. 12 (dimension learning-based hunting, X_i-DLH,d = X_i,d + rand·(X_n,d − X_r,d)), Eq. 13
(the better candidate, then greedy selection against X_i(t)), Algorithm 1. Not Kaveh's IGWO.

Choices where the paper is silent, each following the authors' code (``I-GWO.m``, 2020):

* The initial population is evaluated once before the loop (counted, no iteration); then
  every iteration evaluates the N GWO candidates and the N DLH candidates: exactly 2N
  evaluations per iteration.
* Leaders come from the current population (each wolf's best so far) by the GWO code's rule
  (see :mod:`._wolf_ops`), updated at the start of each iteration; a = 2 − 2t/T, t = 0 … T−1.
* Both candidates are repaired before evaluation by the code's ``boundConstraint`` (L-SHADE's
  rule): a coordinate past a bound moves halfway from the wolf's current coordinate to it.
* R_i uses the repaired GWO candidate. The neighbourhood includes the wolf itself (distance 0).
  X_n is drawn per dimension from the neighbourhood, X_r is the wolf at position i of a random
  permutation (it may be the wolf itself), rand is drawn per dimension (the code's draws).
* Eq. 13: the GWO candidate is kept when strictly better than the DLH one; the wolf moves to
  the kept candidate only when it is strictly better than its current position.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.baselines._wolf_ops import gwo_move, update_leaders
from eosma.optim.ops import (
    evaluate_budget,
    initial_evaluation,
    record_and_stop,
    repair_midpoint,
    should_stop,
    update_best,
)
from eosma.optim.rng import permutation, rand, randint


@njit(cache=True)
def igwo_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    a_max = params[0]
    N, D = X.shape
    X = X.copy()
    f = np.empty(N)
    X_gwo = np.empty((N, D))
    f_gwo = np.empty(N)
    X_dlh = np.empty((N, D))
    f_dlh = np.empty(N)
    neigh = np.empty(N, dtype=np.int64)
    leaders = np.zeros((3, D))
    leader_f = np.full(3, np.inf)
    history = np.empty(max_iter)
    gbest, gfit, nfev, done = initial_evaluation(problem, X, f, max_nfev, target, history)
    nit = 0
    if done:
        return gbest, gfit, nfev, nit, history[:1]
    for t in range(max_iter):
        update_leaders(X, f, leaders, leader_f)
        a = a_max - t * (a_max / max_iter)
        # GWO candidates (GWO's Eq. 3.1-3.7)
        gwo_move(rng, X, leaders, a, X_gwo)
        repair_midpoint(X_gwo, X, lb, ub)
        nfev += evaluate_budget(problem, X_gwo, f_gwo, nfev, max_nfev)
        gfit = update_best(gbest, gfit, X_gwo, f_gwo)
        if should_stop(nfev, max_nfev, gfit, target):
            nit = t + 1
            history[t] = gfit
            break
        # DLH candidates (Eq. 10-12)
        perm = permutation(rng, N)
        for i in range(N):
            r2 = 0.0
            for j in range(D):
                d = X[i, j] - X_gwo[i, j]
                r2 += d * d
            m = 0
            for k in range(N):
                s = 0.0
                for j in range(D):
                    d = X[i, j] - X[k, j]
                    s += d * d
                if s <= r2:
                    neigh[m] = k
                    m += 1
            r = perm[i]
            for j in range(D):
                n = neigh[randint(rng, m)]
                X_dlh[i, j] = X[i, j] + rand(rng) * (X[n, j] - X[r, j])
        repair_midpoint(X_dlh, X, lb, ub)
        nfev += evaluate_budget(problem, X_dlh, f_dlh, nfev, max_nfev)
        gfit = update_best(gbest, gfit, X_dlh, f_dlh)
        # selection and updating (Eq. 13)
        for i in range(N):
            if f_gwo[i] < f_dlh[i]:
                if f_gwo[i] < f[i]:
                    f[i] = f_gwo[i]
                    X[i, :] = X_gwo[i]
            elif f_dlh[i] < f[i]:
                f[i] = f_dlh[i]
                X[i, :] = X_dlh[i]
        nit = t + 1
        if record_and_stop(history, t, gfit, nfev, max_nfev, target):
            break
    return gbest, gfit, nfev, nit, history[:nit]


def _evals_per_iter(n: int, p) -> float:
    return 2.0 * n


IGWO = AlgorithmSpec(
    name="IGWO",
    kernel=igwo_kernel,
    domains={"a_max": Param(2.0, 0, low_open=True)},
    pop_size=100,
    max_iter=1000,
    citation="Nadimi-Shahraki, Taghian, Mirjalili (2021), Expert Syst. Appl. 166:113917, "
             "Eq. 10-13, Algorithm 1",
    evals_per_iter=_evals_per_iter,
    min_pop_size=3,
)
