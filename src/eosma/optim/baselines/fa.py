"""FA: the firefly algorithm of Yang (2009, 2010).

Yang X.-S. "Firefly algorithms for multimodal optimization", Stochastic Algorithms:
Foundations and Applications (SAGA 2009), LNCS 5792, 169-178 (2009), §3: the attractiveness
and the move of firefly i towards every brighter firefly j,

    β(r) = β0·exp(−γ·r²),   r_ij = ‖x_i − x_j‖
    x_i ← x_i + β(r_ij)·(x_j − x_i) + α·(rand − 1/2)

with β0 = 1, γ = 1, α = 0.2 here (and a floor β_min, below). Yang X.-S. "Nature-Inspired
Metaheuristic Algorithms", 2nd ed., Luniver Press (2010), the firefly chapter, and the
MATLAB codes of that book: the random term scaled by the box width,
α·(rand − 1/2)·|ub − lb| per coordinate, and the advice to reduce α geometrically,
α_t = α0·θ^t with θ between 0.9 and 0.99 (``firefly_simple.m``). θ = 0.97 is the value of
Yang's MATLAB FA code as revised in October 2010 (``fa_ndim`` with ``theta=0.97``,
"randomness reduction factor theta=10^(-5/tMax)"). This is the FA of Table 6 of the EOSMA
paper (its ref. 9, 50 fireflies).

Choices where the sources leave room, written down:

* Evaluation scheme of Yang's book code ``fa_ndim.m`` (``ffa_mincon``): each iteration
  evaluates the whole population once, ranks it (a stable sort, brightest = smallest
  objective first), then moves every firefly; the moves are evaluated at the start of the
  next iteration. N evaluations per iteration, none before the loop (the first iteration
  evaluates X0); the moves of the last iteration are never evaluated. The SAGA paper's
  pseudocode instead evaluates after every single move (up to N² evaluations an iteration);
  ``fa_ndim_new.m`` re-evaluates firefly i for every j (N² an iteration). With N per
  iteration, FA at population N costs what PSO at N costs.
* The moves use the ranked population of the iteration start: firefly i moves towards every
  j that was strictly brighter (``Lightn(i) > Lighto(j)``), j in rank order, each move
  starting from i's position after the previous one (the sequential sweep of the code), and
  both the attraction and r_ij use j's position at the iteration start. (``fa_ndim.m``
  attracts towards that old position but measures r to j's already moved one, an
  inconsistency not kept.) The brightest firefly has no brighter one and stays where it is,
  and is evaluated again with the others, as in the code. With γ = 0 and β0 = 1 each move
  lands exactly on x_j, so a firefly ends on the one ranked just above it.
* A move is computed as x_i·(1 − β) + x_j·β + α_t·(rand − 1/2)·(ub − lb), one rand per
  coordinate, with β = (β0 − β_min)·exp(−γ·r²) + β_min, as ``fa_ndim.m`` writes it.
* β_min = 0.2 by default, the value of ``fa_ndim.m`` (the n-dimensional code of the 2010
  book); β_min = 0 is the SAGA paper's pure β0·exp(−γ·r²). The floor matters with γ = 1 on
  wide boxes: fireflies a few units apart have exp(−r²) ≈ 0, so without it FA degenerates
  into a random walk whose steps decay with α_t (on a shifted 5-D sphere in [−10, 10] it stalls
  near f ≈ 8, against 1e-13 with the floor). Yang's own note (``firefly_simple.m``): "Gamma
  should be linked with scales. Otherwise ... the beta term may be too small."
* α_t = α0·θ^t for the moves of iteration t = 1 … T (the code reduces α at the top of each
  iteration, before its moves).
* Bounds: after all moves, coordinates past a bound are clipped onto it (``findlimits``).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.ops import clip_bounds, evaluate_budget, record_and_stop, update_best
from eosma.optim.rng import rand


@njit(cache=True)
def fa_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    alpha, beta0, gamma, theta, beta_min = params[0], params[1], params[2], params[3], params[4]
    N, D = X.shape
    X = X.copy()
    f = np.empty(N)
    Xo = np.empty((N, D))
    fo = np.empty(N)
    scale = np.empty(D)
    for d in range(D):
        scale[d] = abs(ub[d] - lb[d])
    gbest = X[0].copy()
    gfit = np.inf
    history = np.empty(max_iter)
    nfev = 0
    nit = 0
    alpha_t = alpha  # the step scale, α_t = α·θ^t
    for t in range(1, max_iter + 1):
        nfev += evaluate_budget(problem, X, f, nfev, max_nfev)
        gfit = update_best(gbest, gfit, X, f)
        nit = t
        if record_and_stop(history, t - 1, gfit, nfev, max_nfev, target):
            break
        alpha_t *= theta
        order = np.argsort(f, kind="mergesort")
        for k in range(N):
            fo[k] = f[order[k]]
            for d in range(D):
                Xo[k, d] = X[order[k], d]
        X[:, :] = Xo
        for i in range(N):
            for j in range(i):  # ranked: only j < i can be strictly brighter
                if fo[i] > fo[j]:
                    r2 = 0.0
                    for d in range(D):
                        diff = X[i, d] - Xo[j, d]
                        r2 += diff * diff
                    beta = (beta0 - beta_min) * np.exp(-gamma * r2) + beta_min
                    for d in range(D):
                        X[i, d] = (X[i, d] * (1.0 - beta) + Xo[j, d] * beta
                                   + alpha_t * (rand(rng) - 0.5) * scale[d])
        clip_bounds(X, lb, ub)
    return gbest, gfit, nfev, nit, history[:nit]


FA = AlgorithmSpec(
    name="FA",
    kernel=fa_kernel,
    domains={"alpha": Param(0.2, 0), "beta0": Param(1.0, 0, 1),
             "gamma": Param(1.0, 0), "theta": Param(0.97, 0, 1, low_open=True),
             "beta_min": Param(0.2, 0, 1)},
    pop_size=100,
    max_iter=1000,
    citation="Yang (2009), SAGA 2009, LNCS 5792:169-178 (β0·exp(−γr²) attraction, random "
             "move); Yang (2010), Nature-Inspired Metaheuristic Algorithms, 2nd ed., Luniver "
             "Press, and its MATLAB code (β_min = 0.2, box-scaled random term, "
             "α_t = α0·θ^t, θ = 0.97)",
    min_pop_size=2,
)
