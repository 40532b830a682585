"""MRFO: manta ray foraging optimization of Zhao, Zhang and Wang (2020).

Zhao W., Zhang Z., Wang L. "Manta ray foraging optimization: An effective bio-inspired
optimizer for engineering applications", Engineering Applications of Artificial Intelligence
87, 103300 (2020): Eq. 1–2 (chain foraging, α = 2r·√|log r|), Eq. 4–5 (cyclone foraging around
the best, β = 2·e^{r1(T−t+1)/T}·sin(2π r1)), Eq. 6–7 (cyclone foraging around a random point),
Eq. 8 (somersault foraging, S = 2), the pseudo-code. Table 3 of Yin et al. (2022):
S = 2.

Choices where the paper is silent or ambiguous, each following the authors' MATLAB code
(MRFO.m, v1.0, with SpaceBound.m):

* The initial population is evaluated before the loop (N evaluations, no iteration). Each
  iteration then evaluates 2N points: the N chain/cyclone moves, then the N somersaults, so a
  run costs N + 2N·max_t evaluations (``evals_per_iter`` = 2N).
* Chain or cyclone is chosen per ray with probability ½; cyclone foraging goes around the best
  when t/T > rand, else around a random point drawn per ray in the box. r1 (hence β) is one
  number per ray, the other random factors are drawn per dimension; α uses a fresh pair of
  random vectors per ray. Ray i ≥ 2 follows ray i − 1's current position (not its new one);
  ray 1 follows the best (or the random point).
* SpaceBound: a coordinate outside the box is redrawn uniformly inside it
  (``ops.reinit_out_of_bounds``), for both batches.
* Each batch is kept by greedy selection (strictly better replaces). The best ray is updated
  once, at the end of the iteration, so the somersault of Eq. 8 pivots on the best of the
  previous iteration; in Eq. 8, r2 and r3 are one number each per ray (``rand*BestX -
  rand*PopPos(i,:)``).
* The initial best takes the last of equal minima (the code's ``<=``); later updates need a
  strictly better fitness. When the budget or the target stops the run after the first
  batch, the best is taken from it before returning.
* r in α = 2r·√|log r| is drawn in (0, 1] so that the logarithm is finite.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.ops import (
    evaluate_budget,
    greedy_select,
    record_and_stop,
    reinit_out_of_bounds,
    should_stop,
    update_best,
)
from eosma.optim.rng import rand


@njit(cache=True)
def mrfo_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    S = params[0]
    N, D = X.shape
    P = X.copy()
    f = np.empty(N)
    newP = np.empty((N, D))
    fnew = np.empty(N)
    history = np.empty(max_iter)
    nfev = evaluate_budget(problem, P, f, 0, max_nfev)
    best = P[0].copy()
    bestF = np.inf
    for i in range(nfev):
        if f[i] <= bestF:
            bestF = f[i]
            best[:] = P[i]
    if should_stop(nfev, max_nfev, bestF, target):
        history[0] = bestF
        return best, bestF, nfev, 0, history[:1]
    nit = 0
    two_pi = 2.0 * np.pi
    for it in range(1, max_iter + 1):
        coef = it / max_iter
        for i in range(N):
            if rand(rng) < 0.5:  # cyclone foraging
                r1 = rand(rng)
                beta = 2.0 * np.exp(r1 * (max_iter - it + 1) / max_iter) * np.sin(two_pi * r1)
                if coef > rand(rng):  # Eq. 4, around the best
                    for j in range(D):
                        ref = best[j] if i == 0 else P[i - 1, j]
                        newP[i, j] = (best[j] + rand(rng) * (ref - P[i, j])
                                      + beta * (best[j] - P[i, j]))
                else:  # Eq. 7, around a random point
                    for j in range(D):
                        xr = lb[j] + rand(rng) * (ub[j] - lb[j])
                        ref = xr if i == 0 else P[i - 1, j]
                        newP[i, j] = xr + rand(rng) * (ref - P[i, j]) + beta * (xr - P[i, j])
            else:  # chain foraging, Eq. 1-2
                for j in range(D):
                    alpha = 2.0 * rand(rng) * np.sqrt(-np.log(1.0 - rand(rng)))
                    ref = best[j] if i == 0 else P[i - 1, j]
                    newP[i, j] = (P[i, j] + rand(rng) * (ref - P[i, j])
                                  + alpha * (best[j] - P[i, j]))
        reinit_out_of_bounds(newP, lb, ub, rng)
        nfev += evaluate_budget(problem, newP, fnew, nfev, max_nfev)
        greedy_select(P, f, newP, fnew)
        nit = it
        if should_stop(nfev, max_nfev, fnew.min(), target):
            bestF = update_best(best, bestF, P, f)
            history[it - 1] = bestF
            break
        # somersault foraging, Eq. 8
        for i in range(N):
            r2 = rand(rng)
            r3 = rand(rng)
            for j in range(D):
                newP[i, j] = P[i, j] + S * (r2 * best[j] - r3 * P[i, j])
        reinit_out_of_bounds(newP, lb, ub, rng)
        nfev += evaluate_budget(problem, newP, fnew, nfev, max_nfev)
        greedy_select(P, f, newP, fnew)
        bestF = update_best(best, bestF, P, f)
        if record_and_stop(history, it - 1, bestF, nfev, max_nfev, target):
            break
    return best, bestF, nfev, nit, history[:nit]


def _evals_per_iter(n: int, p) -> float:
    return 2.0 * n  # plus N once, for the initial population


MRFO = AlgorithmSpec(
    name="MRFO",
    kernel=mrfo_kernel,
    domains={"S": Param(2.0, 0, low_open=True)},
    pop_size=100,
    max_iter=1000,
    citation="Zhao, Zhang, Wang (2020), Eng. Appl. Artif. Intell. 87:103300, Eq. 1-8",
    evals_per_iter=_evals_per_iter,
    min_pop_size=2,
)
