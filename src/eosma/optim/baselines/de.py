"""DE: differential evolution, DE/rand/1/bin, of Storn & Price (1997).

Storn R., Price K. "Differential Evolution – A Simple and Efficient Heuristic for Global
Optimization over Continuous Spaces", Journal of Global Optimization 11, 341–359 (1997):
§2, mutation v = x_r1 + F·(x_r2 − x_r3) (Eq. 2), binomial crossover with rnbr(i) (Eqs. 3–4),
one-to-one greedy selection; the scheme DE1 = DE/rand/1/bin. Parameters from the EOSMA
paper's Table 3: F = 0.5, Cr = 0.9.

Choices where the source is silent or ambiguous:

* r1, r2, r3 are distinct and different from i, drawn by rejection as in Storn's C code.
* crossover: u_j = v_j when rand ≤ Cr or j = j_rand, j_rand uniform per trial vector.
* selection: the trial replaces its target only when strictly better ("yields a smaller cost
  function value", §2); Storn's C code uses ≤, the paper's text is followed.
* bounds: the 1997 paper only initialises inside the box. Coordinates of a trial that leave
  the box are redrawn uniformly inside it, the random reinitialisation of Price, Storn &
  Lampinen, "Differential Evolution: A Practical Approach" (Springer 2005), §4.6.
* the initial population is evaluated before the loop (counted, no iteration); each
  iteration then evaluates N trial vectors (N evaluations per iteration).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.baselines._de_ops import rand1_bin
from eosma.optim.ops import (
    evaluate_budget,
    greedy_select,
    initial_evaluation,
    record_and_stop,
    reinit_out_of_bounds,
    update_best,
)


@njit(cache=True)
def de_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    F, Cr = params[0], params[1]
    N, D = X.shape
    X = X.copy()
    f = np.empty(N)
    U = np.empty((N, D))
    fu = np.empty(N)
    idx = np.empty(3, dtype=np.int64)
    history = np.empty(max(max_iter, 1))
    gbest, gfit, nfev, done = initial_evaluation(problem, X, f, max_nfev, target, history)
    if done:
        return gbest, gfit, nfev, 0, history[:1]
    nit = 0
    for t in range(1, max_iter + 1):
        rand1_bin(rng, X, F, Cr, U, idx)
        reinit_out_of_bounds(U, lb, ub, rng)
        nfev += evaluate_budget(problem, U, fu, nfev, max_nfev)
        greedy_select(X, f, U, fu)
        gfit = update_best(gbest, gfit, U, fu)
        nit = t
        if record_and_stop(history, t - 1, gfit, nfev, max_nfev, target):
            break
    return gbest, gfit, nfev, nit, history[:nit]


DE = AlgorithmSpec(
    name="DE",
    kernel=de_kernel,
    domains={"F": Param(0.5, 0, 2), "Cr": Param(0.9, 0, 1)},
    pop_size=100,
    max_iter=1000,
    citation="Storn, Price (1997), J. Global Optim. 11:341-359, DE/rand/1/bin, Sect. 2 "
             "(mutation Eq. 2, crossover Eqs. 3-4, greedy selection)",
    min_pop_size=4,
)
