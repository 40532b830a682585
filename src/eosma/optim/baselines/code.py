"""CODE: centroid opposition-based differential evolution of Rahnamayan et al. (2014).

Rahnamayan S., Jesuthasan J., Bourennani F., Salehinejad H., Naterer G. F. "Computing
opposition by involving entire population", IEEE CEC 2014, 1800–1807, and "Centroid
Opposition-Based Differential Evolution", International Journal of Applied Metaheuristic
Computing 5(4), 1–25 (2014): the centroid opposite X̆_i = 2·M − X_i of every member, M the
population's centroid, inside the population's own box [a_j, b_j] (min and max of coordinate
j); used, as in opposition-based DE (ODE, Rahnamayan, Tizhoosh & Salama, IEEE TEVC 12(1),
2008, Algorithm 1), for the initialisation and for generation jumping with rate Jr, the N
fittest of P ∪ OP surviving; between jumps DE/rand/1/bin. Parameters from the EOSMA paper's
Table 3: F = 0.5, Cr = 0.9, Jr = 0.3. (Not "composite DE", CoDE, of Wang et al. 2011.)

Choices where the source is silent or ambiguous:

* an opposite coordinate outside [a_j, b_j] is redrawn between the centroid and the bound it
  passed: a_j + (M_j − a_j)·rand below a_j, M_j + (b_j − M_j)·rand above b_j. This is the
  rule of the centroid opposition papers as implemented in Tapas Si's PCOBL codes; since
  [a_j, b_j] lies inside the search box, opposites never need another repair.
* initialisation as ODE's: P0 uniform (the given X0), OP0 its centroid opposites, the N
  fittest of both (2N evaluations before the first iteration, none of them an iteration).
* each iteration: one DE/rand/1/bin generation (N evaluations), then with probability Jr a
  generation jump (N more), so N·(1 + Jr) evaluations per iteration on average; a jump is
  skipped when the budget ends in the DE step.
* DE part as in :mod:`eosma.optim.baselines.de`: distinct r1, r2, r3 ≠ i, j_rand crossover,
  strictly-better one-to-one selection, trial coordinates outside the box redrawn uniformly
  (ODE does not state its repair; Price, Storn & Lampinen 2005's random reinitialisation).
* "N fittest of P ∪ OP": a stable sort of the 2N values, members of P before their opposites
  on ties.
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
    should_stop,
    update_best,
)
from eosma.optim.rng import rand


@njit(cache=True, inner=True)
def centroid_opposition(rng, X, OP):
    """Centroid opposites of every row of X into OP: 2·M − x, redrawn between M and the
    population's bound [min_j, max_j] where it falls outside it."""
    N, D = X.shape
    for j in range(D):
        m = 0.0
        a = X[0, j]
        b = X[0, j]
        for i in range(N):
            v = X[i, j]
            m += v
            if v < a:
                a = v
            if v > b:
                b = v
        m /= N
        for i in range(N):
            v = 2.0 * m - X[i, j]
            if v > b:
                v = m + (b - m) * rand(rng)
            elif v < a:
                v = a + (m - a) * rand(rng)
            OP[i, j] = v


@njit(cache=True, inner=True)
def _fittest_of_union(X, f, PU, fpu):
    """X, f ← the N fittest rows of PU (rows 0…N−1 the population, N…2N−1 its opposites)."""
    N = X.shape[0]
    PU[:N] = X
    fpu[:N] = f
    order = np.argsort(fpu, kind="mergesort")  # stable: population first on ties
    for k in range(N):
        X[k] = PU[order[k]]
        f[k] = fpu[order[k]]


@njit(cache=True)
def code_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    F, Cr, Jr = params[0], params[1], params[2]
    N, D = X.shape
    X = X.copy()
    f = np.empty(N)
    U = np.empty((N, D))
    fu = np.empty(N)
    PU = np.empty((2 * N, D))  # P ∪ OP; the opposites are built and evaluated in PU[N:]
    fpu = np.empty(2 * N)
    OP = PU[N:]
    fo = fpu[N:]
    idx = np.empty(3, dtype=np.int64)
    history = np.empty(max(max_iter, 1))
    # opposition-based initialisation (ODE Algorithm 1, lines 1-8, with centroid opposition)
    gbest, gfit, nfev, done = initial_evaluation(problem, X, f, max_nfev, target, history)
    if not done:
        centroid_opposition(rng, X, OP)
        nfev += evaluate_budget(problem, OP, fo, nfev, max_nfev)
        gfit = update_best(gbest, gfit, OP, fo)
        _fittest_of_union(X, f, PU, fpu)
    if should_stop(nfev, max_nfev, gfit, target):
        history[0] = gfit
        return gbest, gfit, nfev, 0, history[:1]
    nit = 0
    for t in range(1, max_iter + 1):
        nit = t
        rand1_bin(rng, X, F, Cr, U, idx)
        reinit_out_of_bounds(U, lb, ub, rng)
        nfev += evaluate_budget(problem, U, fu, nfev, max_nfev)
        greedy_select(X, f, U, fu)
        gfit = update_best(gbest, gfit, U, fu)
        if should_stop(nfev, max_nfev, gfit, target):
            history[t - 1] = gfit
            break
        if rand(rng) < Jr:  # generation jumping
            centroid_opposition(rng, X, OP)
            nfev += evaluate_budget(problem, OP, fo, nfev, max_nfev)
            gfit = update_best(gbest, gfit, OP, fo)
            _fittest_of_union(X, f, PU, fpu)
        # without the jump nfev and gfit are those of the test above: no stop here then
        if record_and_stop(history, t - 1, gfit, nfev, max_nfev, target):
            break
    return gbest, gfit, nfev, nit, history[:nit]


def _evals_per_iter(n: int, p) -> float:
    return n * (1.0 + min(max(p["Jr"], 0.0), 1.0))


CODE = AlgorithmSpec(
    name="CODE",
    kernel=code_kernel,
    domains={"F": Param(0.5, 0, 2), "Cr": Param(0.9, 0, 1), "Jr": Param(0.3, 0, 1)},
    pop_size=100,
    max_iter=1000,
    citation="Rahnamayan, Jesuthasan, Bourennani, Salehinejad, Naterer (2014), Int. J. Appl. "
             "Metaheuristic Comput. 5(4):1-25, centroid opposition X' = 2M - X with "
             "generation jumping (ODE, Rahnamayan et al. 2008, Algorithm 1)",
    evals_per_iter=_evals_per_iter,
    min_pop_size=4,
)
