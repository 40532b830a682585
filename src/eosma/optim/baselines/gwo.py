"""GWO: the grey wolf optimizer of Mirjalili, Mirjalili and Lewis (2014).

Mirjalili S., Mirjalili S. M., Lewis A. "Grey Wolf Optimizer", Advances in Engineering Software
69, 46-61 (2014): Eq. 3.1-3.2 (encircling), Eq. 3.3-3.4 (A = 2a·r1 − a, C = 2·r2), Eq. 3.5-3.7
(hunting by alpha, beta and delta), Fig. 6 (pseudocode); a decreases linearly from 2 to 0.

Choices where the paper is silent, each following the authors' code (``GWO.m``, MATLAB File
Exchange 44974):

* Loop order of the code: each iteration clips the wolves to the bounds, evaluates all N,
  updates the leaders, then moves every wolf. No evaluation before the loop; N evaluations per
  iteration, and the move of the last iteration is not evaluated (as in the code).
* Leaders: "the three best solutions obtained so far" kept by the code's rule (see
  :mod:`._wolf_ops`): persistent across iterations, alpha is not demoted when beaten.
* A and C are drawn per coordinate and per leader; a = 2 − 2t/T with t = 0 … T−1.
* Bounds: clipping to [lb, ub] before evaluation (the code's rule).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.baselines._wolf_ops import gwo_move, update_leaders
from eosma.optim.ops import clip_bounds, evaluate_budget, record_and_stop


@njit(cache=True)
def gwo_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    a_max = params[0]
    N, D = X.shape
    X = X.copy()
    f = np.empty(N)
    leaders = np.zeros((3, D))
    leader_f = np.full(3, np.inf)
    history = np.empty(max_iter)
    nfev = 0
    nit = 0
    for t in range(max_iter):
        clip_bounds(X, lb, ub)
        nfev += evaluate_budget(problem, X, f, nfev, max_nfev)
        update_leaders(X, f, leaders, leader_f)
        nit = t + 1
        if record_and_stop(history, t, leader_f[0], nfev, max_nfev, target):
            break
        a = a_max - t * (a_max / max_iter)
        gwo_move(rng, X, leaders, a, X)
    return leaders[0].copy(), leader_f[0], nfev, nit, history[:nit]


GWO = AlgorithmSpec(
    name="GWO",
    kernel=gwo_kernel,
    domains={"a_max": Param(2.0, 0, low_open=True)},
    pop_size=100,
    max_iter=1000,
    citation="Mirjalili, Mirjalili, Lewis (2014), Adv. Eng. Softw. 69:46-61, Eq. 3.1-3.7, Fig. 6",
    min_pop_size=3,
)
