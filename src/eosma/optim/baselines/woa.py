"""WOA: the whale optimization algorithm of Mirjalili and Lewis (2016).

Mirjalili S., Lewis A. "The Whale Optimization Algorithm", Advances in Engineering Software 95,
51-67 (2016): Eq. 2.1-2.2 (encircling prey), Eq. 2.3-2.4 (A = 2a·r − a, C = 2·r), Eq. 2.5
(spiral, D'·e^(bl)·cos(2πl) + X*), Eq. 2.6 (p < 0.5 chooses shrinking encircling, else the
spiral), Eq. 2.7-2.8 (search for prey around a random whale when |A| ≥ 1), the pseudocode;
a decreases linearly from 2 to 0, b = 1.

Choices where the paper is silent or ambiguous, each following the authors' code (``WOA.m``)
unless said otherwise:

* Loop order of the code: each iteration clips the whales to the bounds, evaluates all N,
  updates the leader X* (the best found so far), then moves every whale in turn, in place (a
  random whale drawn for Eq. 2.8 may already have moved this iteration). No evaluation before
  the loop; N evaluations per iteration.
* A, C, l and p are drawn once per whale (the paper calls A and C vectors; the code's scalars
  make the |A| ≥ 1 test well defined).
* l = (a2 − 1)·rand + 1 with a2 decreasing linearly from −1 to −2 (the code; the paper says
  l ∈ [−1, 1]); a = 2 − 2t/T and a2 = −1 − t/T with t = 0 … T−1.
* Eq. 2.8 (``rand_per_dim``): 1 (default) draws the random whale afresh for every coordinate,
  as the code does; 0 draws one random whale per whale, the literal reading of the paper's
  vector equation ("a random whale chosen from the current population"). The reading matters:
  on a shifted 5-D sphere in [−10, 10] (40 whales, 500 iterations, 20 seeds) the code's rule
  reaches a median 1.7e-4 and the literal one 0.11.
* Bounds: clipping to [lb, ub] before evaluation (the code's rule).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.ops import clip_bounds, evaluate_budget, record_and_stop, update_best
from eosma.optim.rng import rand, randint


@njit(cache=True)
def woa_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    b, a_max = params[0], params[1]
    rand_per_dim = params[2] != 0.0
    N, D = X.shape
    X = X.copy()
    f = np.empty(N)
    leader = X[0].copy()
    lfit = np.inf
    history = np.empty(max_iter)
    nfev = 0
    nit = 0
    for t in range(max_iter):
        clip_bounds(X, lb, ub)
        nfev += evaluate_budget(problem, X, f, nfev, max_nfev)
        lfit = update_best(leader, lfit, X, f)
        nit = t + 1
        if record_and_stop(history, t, lfit, nfev, max_nfev, target):
            break
        a = a_max - t * (a_max / max_iter)
        a2 = -1.0 - t / max_iter
        for i in range(N):
            A = 2.0 * a * rand(rng) - a
            C = 2.0 * rand(rng)
            el = (a2 - 1.0) * rand(rng) + 1.0
            p = rand(rng)
            if p < 0.5:
                if abs(A) >= 1.0:  # search for prey, Eq. 2.7-2.8
                    k = randint(rng, N)
                    for j in range(D):
                        if rand_per_dim and j > 0:
                            k = randint(rng, N)
                        xr = X[k, j]
                        X[i, j] = xr - A * abs(C * xr - X[i, j])
                else:  # shrinking encircling, Eq. 2.1-2.2
                    for j in range(D):
                        X[i, j] = leader[j] - A * abs(C * leader[j] - X[i, j])
            else:  # spiral bubble-net, Eq. 2.5
                spiral = np.exp(b * el) * np.cos(2.0 * np.pi * el)
                for j in range(D):
                    X[i, j] = abs(leader[j] - X[i, j]) * spiral + leader[j]
    return leader, lfit, nfev, nit, history[:nit]


WOA = AlgorithmSpec(
    name="WOA",
    kernel=woa_kernel,
    domains={"b": Param(1.0, 0, low_open=True), "a_max": Param(2.0, 0, low_open=True),
             "rand_per_dim": Param(1.0, 0, 1, integer=True)},
    pop_size=100,
    max_iter=1000,
    citation="Mirjalili, Lewis (2016), Adv. Eng. Softw. 95:51-67, Eq. 2.1-2.8",
    min_pop_size=2,
)
