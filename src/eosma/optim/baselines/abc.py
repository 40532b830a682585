"""ABC: the artificial bee colony algorithm of Karaboga and Basturk (2007).

Karaboga D., Basturk B. "A powerful and efficient algorithm for numerical function
optimization: artificial bee colony (ABC) algorithm", Journal of Global Optimization 39,
459-471 (2007), §3: SN food sources (one employed bee each, as many onlookers), and

    fit_i = 1/(1 + f_i) if f_i ≥ 0, else 1 + |f_i|              (fitness, "nectar amount")
    p_i   = fit_i / Σ_n fit_n                                     (onlooker choice, Eq. 1)
    v_ij  = x_ij + φ_ij·(x_ij − x_kj),  φ_ij ~ U[−1, 1]           (neighbour source, Eq. 2)
    x_i^j = lb_j + rand·(ub_j − lb_j)                              (scout, Eq. 3)

with one random coordinate j and one random other source k ≠ i per trial, greedy selection
between x_i and v_i, and a source abandoned for a scout once it has failed ``limit`` trials.
This is the ABC of Table 6 of the EOSMA paper (its ref. 9, colony size 100).

Choices where the paper is silent, following Karaboga's reference code (abc.c / ABC.m of the
ABC home page) unless stated:

* Colony: the population size N is the colony (employed + onlooker bees); SN = N // 2 food
  sources (``FoodNumber = NP/2``); the first SN rows of X0 are the initial sources, evaluated
  before the loop (SN evaluations, no iteration). An odd N leaves one bee idle.
* limit = SN·D, the value of Karaboga and Akay, "A comparative study of Artificial Bee Colony
  algorithm", Applied Mathematics and Computation 214, 108-132 (2009), and the usual
  recommendation since (Veček et al. 2017, ITC 46(4):566-604, discuss it). The parameter
  ``limit`` = 0 means SN·D; a positive value is used as it is.
* Employed phase: sources i = 0 … SN−1 in turn, each trial evaluated at once and selected
  greedily, so later bees see the updated sources. k is uniform over the other sources (the
  code rejects k = i and redraws, the same distribution), j uniform over the coordinates,
  φ = 2·rand − 1. A trial coordinate past a bound is clipped onto it.
* Onlooker phase: SN onlookers, each choosing a source by roulette with Eq. 1's p_i computed
  once after the employed phase (the paper's rule; the reference code instead sweeps the
  sources with acceptance probability 0.9·fit_i/max fit + 0.1), then the same trial.
* Greedy selection keeps the trial when its objective is strictly smaller. Karaboga's code
  compares fit values, which order the points the same way, but in floating point
  1/(1 + f) = 1 for every f below about 1.1e-16, so it stops accepting improvements there;
  comparing f keeps the same rule without that rounding floor. A failed trial adds one to the
  source's counter, a success resets it to 0.
* Scout phase: at most one scout per cycle (the code: "In Basic ABC, only one scout is
  allowed to occur in each cycle"): the source with the largest counter (the first among
  ties, as abc.c; ABC.m takes the last) is replaced by a uniform random point, evaluated at
  once, when its counter is ≥ limit (abc.c; ABC.m tests > limit); its counter restarts at 0.
  The global best is kept apart, so abandoning the best source loses nothing.
* Evaluations per cycle: SN employed + SN onlooker + 0 or 1 scout, i.e. N or N + 1 for even N
  (``evals_per_iter`` gives the upper bound 2·SN + 1).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.ops import evaluate_budget, record_and_stop, should_stop, update_best
from eosma.optim.rng import rand, randint


@njit(cache=True, inner=True)
def _fitness(fx):
    """Karaboga's fitness: 1/(1 + f) for f ≥ 0, 1 + |f| otherwise (+inf → 0)."""
    if fx >= 0.0:
        return 1.0 / (1.0 + fx)
    return 1.0 + abs(fx)


@njit(cache=True, inner=True)
def _trial(problem, lb, ub, S, f, trial, i, v, fv, nfev, max_nfev, rng):
    """One employed/onlooker trial on source i (Eq. 2, greedy selection); returns evaluations."""
    SN, D = S.shape
    j = randint(rng, D)
    k = randint(rng, SN - 1)
    if k >= i:
        k += 1
    for d in range(D):
        v[0, d] = S[i, d]
    phi = 2.0 * rand(rng) - 1.0
    x = S[i, j] + phi * (S[i, j] - S[k, j])
    if x < lb[j]:
        x = lb[j]
    elif x > ub[j]:
        x = ub[j]
    v[0, j] = x
    n = evaluate_budget(problem, v, fv, nfev, max_nfev)
    if fv[0] < f[i]:
        f[i] = fv[0]
        S[i, :] = v[0]
        trial[i] = 0
    else:
        trial[i] += 1
    return n


@njit(cache=True)
def abc_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    N, D = X.shape
    SN = N // 2
    limit = params[0] if params[0] > 0.0 else float(SN * D)
    S = X[:SN].copy()
    f = np.empty(SN)
    trial = np.zeros(SN)
    prob = np.empty(SN)
    v = np.empty((1, D))
    fv = np.empty(1)
    history = np.empty(max(max_iter, 1))
    nfev = evaluate_budget(problem, S, f, 0, max_nfev)
    b = 0
    for i in range(1, SN):
        if f[i] < f[b]:
            b = i
    gbest = S[b].copy()
    gfit = f[b]
    if should_stop(nfev, max_nfev, gfit, target):
        history[0] = gfit
        return gbest, gfit, nfev, 0, history[:1]
    nit = 0
    for t in range(1, max_iter + 1):
        nit = t
        stop = False
        # employed bees
        for i in range(SN):
            nfev += _trial(problem, lb, ub, S, f, trial, i, v, fv, nfev, max_nfev, rng)
            gfit = update_best(gbest, gfit, v, fv)
            if should_stop(nfev, max_nfev, gfit, target):
                stop = True
                break
        # onlooker bees: roulette on p_i = fit_i / Σ fit (Eq. 1)
        if not stop:
            total = 0.0
            for i in range(SN):
                prob[i] = _fitness(f[i])
                total += prob[i]
            for _ in range(SN):
                r = rand(rng) * total
                i = 0
                acc = prob[0]
                while acc <= r and i < SN - 1:
                    i += 1
                    acc += prob[i]
                nfev += _trial(problem, lb, ub, S, f, trial, i, v, fv, nfev, max_nfev, rng)
                gfit = update_best(gbest, gfit, v, fv)
                if should_stop(nfev, max_nfev, gfit, target):
                    stop = True
                    break
        # scout bee: at most one per cycle
        if not stop:
            m = 0
            for i in range(1, SN):
                if trial[i] > trial[m]:
                    m = i
            if trial[m] >= limit:
                for d in range(D):
                    v[0, d] = lb[d] + rand(rng) * (ub[d] - lb[d])
                nfev += evaluate_budget(problem, v, fv, nfev, max_nfev)
                S[m, :] = v[0]
                f[m] = fv[0]
                trial[m] = 0
                gfit = update_best(gbest, gfit, v, fv)
        if record_and_stop(history, t - 1, gfit, nfev, max_nfev, target):
            break  # a mid-iteration stop (nfev, gfit unchanged since) holds here too
    return gbest, gfit, nfev, nit, history[:nit]


def _evals_per_iter(n: int, p) -> float:
    return 2.0 * (n // 2) + 1.0  # employed + onlooker bees, and at most one scout


ABC = AlgorithmSpec(
    name="ABC",
    kernel=abc_kernel,
    domains={"limit": Param(0.0, 0, note="0: SN·D")},
    pop_size=100,
    max_iter=1000,
    citation="Karaboga, Basturk (2007), J. Global Optim. 39:459-471 (employed, onlooker and "
             "scout phases, Eqs. 1-3); limit = SN·D: Karaboga, Akay (2009), Appl. Math. "
             "Comput. 214:108-132",
    evals_per_iter=_evals_per_iter,
    min_pop_size=4,
)
