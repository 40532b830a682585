"""SMA: the slime mould algorithm of Li et al. (2020).

Li S., Chen H., Wang M., Heidari A.A., Mirjalili S. "Slime mould algorithm: A new method for
stochastic optimization", Future Generation Computer Systems 111, 300–323 (2020):
Eq. 2.1 (approach food, with the r < p rule), Eq. 2.2 (p = tanh|S(i) − DF|), Eq. 2.3–2.4
(vb ∈ [−a, a], a = atanh(1 − t/max_t); vc ∈ [−b, b], b = 1 − t/max_t), Eq. 2.5–2.6 (weight
W by fitness rank, log10), Eq. 2.7 (random relocation with probability z), Algorithm 1.
Table 3 of Yin et al. (2022): z = 0.03.

Choices where the paper is silent or ambiguous, each following the authors' MATLAB code
(SMA.m, alimirjalili.com/SMA.html):

* One iteration: clip every agent to the box (the code's Flag4ub/Flag4lb), evaluate all N,
  rank, weights, best, then move every agent. There is no separate initial evaluation, so a
  run costs N·max_t evaluations (N per iteration).
* W (Eq. 2.5) uses log10 and draws its random factor per agent and dimension; the better half
  by rank (rank ≤ N/2, 1-based, as the code's ``i <= N/2``) gets 1 + r·log10(…), the rest
  1 − r·log10(…). The code adds ``eps`` to bF − wF (a non-positive number); we subtract it,
  which is the same for any real fitness spread and keeps the ratio in [0, 1] when the spread
  is below 2.2e-16 (where the code's +eps gives log10 of a negative number).
* Eq. 2.7 uses one scalar rand for all dimensions, X = rand·(UB − LB) + LB, as the paper's
  notation and the code (``(ub-lb)*rand+lb``) both have: the new point lies on the box
  diagonal.
* p uses the agent's fitness of this iteration and the best fitness found so far (DF);
  vb, vc, r and the two random agents A, B are drawn per dimension, and the move is made in
  place, agent after agent, dimension after dimension, exactly as the code's loops: an agent
  reads the already moved rows (and coordinates) of this iteration through X_A and X_B.
* t runs 1 … max_t, so a = atanh(1 − t/max_t) is finite (0 at the last iteration).
* A non-finite fitness (a Python objective that returns inf) is ranked as the worst finite
  value in W.

W's log term is :func:`slime_weight_scale`, the same function as EOSMA's
(EOSMA draws r where W is used, SMA per agent and dimension in rank order).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma._loops import stable_argsort
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.ops import clip_bounds, evaluate_budget, record_and_stop, update_best
from eosma.optim.rng import rand, randint

_EPS = np.finfo(np.float64).eps


@njit(cache=True, inner=True)
def slime_weight_scale(f, scale):
    """Eq. 4–5 without the random factor: W_i = 1 + scale_i·r, with scale_i = ±log10(…).

    scale_i = ±log10((bF − S_i) / (bF − wF − eps) + 1); the sign is + for the better half by
    rank (SIdx = sort(S), stable; 1-based rank ≤ N/2 as SMA's code has it), − for the rest;
    log10 and ``eps`` as in SMA's code (subtracted, see the module text). A
    non-finite S_i counts as the worst finite value. Returns the rank order (indices, best
    first). r is drawn where W is used: per dimension in EOSMA's move, per agent and dimension
    in rank order in SMA's (:func:`eosma.optim.baselines.sma.draw_weights`).
    """
    N = f.shape[0]
    order = stable_argsort(f)  # ties keep index order
    bF = f[order[0]]
    wF = f[order[N - 1]]
    if not np.isfinite(wF):  # budget cut: rank among the finite values only
        wF = bF
        for i in range(N):
            if np.isfinite(f[i]) and f[i] > wF:
                wF = f[i]
    den = bF - wF - _EPS
    for k in range(N):
        i = order[k]
        fi = f[i] if np.isfinite(f[i]) else wF
        val = np.log10((bF - fi) / den + 1.0)
        scale[i] = val if k + 1 <= N / 2 else -val  # SMA's code: i <= N/2, 1-based
    return order


@njit(cache=True, inline="always")
def draw_weights(W, order, scale, rng):
    """Eq. 2.5 with its random factor: W[i, j] = 1 + r·scale_i (scale_i = ±log10(…), from
    :func:`slime_weight_scale`), r drawn per agent and dimension with the
    agents taken in ``order`` (by rank, as the code's loop over SmellIndex)."""
    N, D = W.shape
    for k in range(N):
        i = order[k]
        for j in range(D):
            W[i, j] = 1.0 + rand(rng) * scale[i]


@njit(cache=True, inline="always")
def sma_coefficients(t, max_iter):
    """a = atanh(1 − t/T) of Eq. 2.3 (0 at t = T) and b = 1 − t/T of Eq. 2.4, t = 1 … T."""
    ratio = t / max_iter
    a = np.arctanh(1.0 - ratio) if ratio < 1.0 else 0.0
    return a, 1.0 - ratio


@njit(cache=True, inline="always")
def relocate(X, i, lb, ub, rng):
    """Eq. 2.7: X_i = rand·(UB − LB) + LB with one scalar rand (a point on the box diagonal)."""
    r = rand(rng)
    for j in range(X.shape[1]):
        X[i, j] = (ub[j] - lb[j]) * r + lb[j]


@njit(cache=True, inline="always")
def approach_food(X, i, food, W, p, a, b, rng):
    """Eq. 2.1 for agent i, in place: per dimension vb ∈ [−a, a], vc ∈ [−b, b], r and two
    random agents A, B; X_b + vb·(W·X_A − X_B) where r < p, else vc·X. X_A and X_B are read
    from X as it stands (rows already moved this iteration included), as in SMA's code."""
    N = X.shape[0]
    for j in range(X.shape[1]):
        vb = a * (2.0 * rand(rng) - 1.0)
        vc = b * (2.0 * rand(rng) - 1.0)
        r = rand(rng)
        A = randint(rng, N)
        B = randint(rng, N)
        if r < p:  # Eq. 2.1, first line
            X[i, j] = food[j] + vb * (W[i, j] * X[A, j] - X[B, j])
        else:  # Eq. 2.1, second line
            X[i, j] = vc * X[i, j]


@njit(cache=True)
def sma_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    z = params[0]
    N, D = X.shape
    X = X.copy()
    f = np.empty(N)
    W = np.ones((N, D))
    w_scale = np.empty(N)
    gbest = X[0].copy()
    gfit = np.inf
    history = np.empty(max_iter)
    nfev = 0
    nit = 0
    for t in range(1, max_iter + 1):
        clip_bounds(X, lb, ub)
        nfev += evaluate_budget(problem, X, f, nfev, max_nfev)
        gfit = update_best(gbest, gfit, X, f)
        nit = t
        if record_and_stop(history, t - 1, gfit, nfev, max_nfev, target):
            break
        draw_weights(W, slime_weight_scale(f, w_scale), w_scale, rng)  # Eq. 2.5-2.6
        a, b = sma_coefficients(t, max_iter)
        for i in range(N):
            if rand(rng) < z:  # Eq. 2.7
                relocate(X, i, lb, ub, rng)
            else:  # Eq. 2.1 with p of Eq. 2.2
                approach_food(X, i, gbest, W, np.tanh(abs(f[i] - gfit)), a, b, rng)
    return gbest, gfit, nfev, nit, history[:nit]


SMA = AlgorithmSpec(
    name="SMA",
    kernel=sma_kernel,
    domains={"z": Param(0.03, 0, 1)},
    pop_size=100,
    max_iter=1000,
    citation="Li, Chen, Wang, Heidari, Mirjalili (2020), Future Gener. Comput. Syst. 111:300-323, "
             "Eq. 2.1-2.7, Algorithm 1",
    min_pop_size=2,
)
