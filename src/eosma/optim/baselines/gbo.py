"""GBO: the gradient-based optimizer of Ahmadianfar, Bozorg-Haddad and Chu (2020).

Ahmadianfar I., Bozorg-Haddad O., Chu X. "Gradient-based optimizer: A new metaheuristic
optimization algorithm", Information Sciences 540, 131-159 (2020): Eq. 14 (β and α, the
sine-shaped step control), Eq. 15-16 (gradient search rule GSR, Δx from the mean of four random
vectors), Eq. 18 (direction of movement DM), Eq. 21-23 (the Newton-like refinement through
yp, yq), Eq. 25-27 (X1, X2, X3 and the new vector), Eq. 28 (local escaping operator LEO, with
probability pr = 0.5), Algorithm 1.

The equations are taken as the authors' reference implementation (``GBO.m``, 2020) writes
them; its comments carry the paper's equation numbers. The printed equations leave the
bracketing of Eq. 28 and which random numbers are scalars open; the code settles both:

* Individuals are updated one after another, in place: a new vector replaces X_i at once when
  it is strictly better (greedy, Eq. 27-28), and the best vector is updated at once, so the
  later individuals of the same iteration see it. Each new vector is evaluated on its own:
  one evaluation per individual, N per iteration, plus N for the initial population before
  the loop (counted, no iteration).
* x_worst: the code updates it only when an individual becomes worse than it, which greedy
  selection never allows, so it stays the worst vector of the initial population.
* r1 … r4: four indices drawn uniformly with replacement (``fix(rand(1,nP)*nP)+1``); they may
  coincide with each other or with the individual.
* DM of X1 uses (x_best − x_r1) (the code); ρ (for DM) and ρ1 (for GSR) are drawn once per
  individual, ε = 5e-3·rand once per individual; δ and the factors of yp, yq and randn in GSR
  are scalars, Δx's rand is drawn per dimension; Eq. 27's ρ, ra, rb are drawn per dimension.
* LEO (Eq. 28): f1, f2 ∈ U(−1, 1), a fresh ρ; u1 = 2·rand, u2 = rand, u3 = rand when
  L1 = 1 (rand < 0.5), else 1; x_k is a random individual or, when L2 = 1, a random point of
  the box; the branch around X_new is taken when u1 < 0.5 (so with probability 1/8), else
  around x_best; the whole f2-term is halved.
* Bounds: clipping to [lb, ub] before evaluation (the code's rule).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.ops import clip_bounds, evaluate_budget, record_and_stop, should_stop, update_best
from eosma.optim.rng import rand, randint, randn


@njit(cache=True, inner=True)
def _gsr(rng, ro1, best, worst, x, xr1, dm, eps, xm, flag, delx, out):
    """The code's ``GradientSearchRule`` (Eq. 15-16, 21-23) into ``out``; Δx into ``delx``."""
    D = x.shape[0]
    r_delta = 2.0 * rand(rng)
    for j in range(D):
        step = ((best[j] - xr1[j]) + r_delta * abs(xm[j] - x[j])) / 2.0
        delx[j] = rand(rng) * abs(step)
    g1 = randn(rng) * ro1
    ryp = rand(rng)
    ryp2 = rand(rng)
    ryq = rand(rng)
    ryq2 = rand(rng)
    g2 = randn(rng) * ro1
    for j in range(D):
        gsr = g1 * (2.0 * delx[j] * x[j]) / (best[j] - worst[j] + eps)
        xs = (x[j] if flag == 1 else best[j]) - gsr + dm[j]
        mid = 0.5 * (xs + x[j])
        yp = ryp * (mid + ryp2 * delx[j])
        yq = ryq * (mid - ryq2 * delx[j])
        out[j] = g2 * (2.0 * delx[j] * x[j]) / (yp - yq + eps)


@njit(cache=True)
def gbo_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    pr = params[0]
    N, D = X.shape
    X = X.copy()
    cost = np.empty(N)
    nfev = evaluate_budget(problem, X, cost, 0, max_nfev)
    b = 0
    w = 0
    for i in range(1, N):
        if cost[i] < cost[b]:
            b = i
        if cost[i] > cost[w]:
            w = i
    best = X[b].copy()
    best_f = cost[b]
    worst = X[w].copy()
    worst_f = cost[w]
    history = np.empty(max_iter)
    nit = 0
    if should_stop(nfev, max_nfev, best_f, target):
        history[0] = best_f
        return best, best_f, nfev, nit, history[:1]
    xm = np.empty(D)
    dm = np.empty(D)
    delx = np.empty(D)
    gsr = np.empty(D)
    x1 = np.empty(D)
    x2 = np.empty(D)
    xnew = np.empty((1, D))
    fnew = np.empty(1)
    for it in range(1, max_iter + 1):
        beta = 0.2 + (1.2 - 0.2) * (1.0 - (it / max_iter) ** 3) ** 2  # Eq. 14.2
        alpha = abs(beta * np.sin(3.0 * np.pi / 2.0 + np.sin(3.0 * np.pi / 2.0 * beta)))
        for i in range(N):
            r1 = randint(rng, N)
            r2 = randint(rng, N)
            r3 = randint(rng, N)
            r4 = randint(rng, N)
            for j in range(D):
                xm[j] = 0.25 * (X[r1, j] + X[r2, j] + X[r3, j] + X[r4, j])
            ro = alpha * (2.0 * rand(rng) - 1.0)
            ro1 = alpha * (2.0 * rand(rng) - 1.0)
            eps = 5e-3 * rand(rng)
            # X1, Eq. 25
            rd = rand(rng)
            for j in range(D):
                dm[j] = rd * ro * (best[j] - X[r1, j])
            _gsr(rng, ro1, best, worst, X[i], X[r1], dm, eps, xm, 1, delx, gsr)
            rd = rand(rng)
            for j in range(D):
                x1[j] = X[i, j] - gsr[j] + rd * ro * (best[j] - X[r1, j])
            # X2, Eq. 26
            rd = rand(rng)
            for j in range(D):
                dm[j] = rd * ro * (X[r1, j] - X[r2, j])
            _gsr(rng, ro1, best, worst, X[i], X[r1], dm, eps, xm, 2, delx, gsr)
            rd = rand(rng)
            for j in range(D):
                x2[j] = best[j] - gsr[j] + rd * ro * (X[r1, j] - X[r2, j])
            # Eq. 27
            for j in range(D):
                roj = alpha * (2.0 * rand(rng) - 1.0)
                x3 = X[i, j] - roj * (x2[j] - x1[j])
                ra = rand(rng)
                rb = rand(rng)
                xnew[0, j] = ra * (rb * x1[j] + (1.0 - rb) * x2[j]) + (1.0 - ra) * x3
            # local escaping operator, Eq. 28
            if rand(rng) < pr:
                k = randint(rng, N)
                f1 = -1.0 + 2.0 * rand(rng)
                f2 = -1.0 + 2.0 * rand(rng)
                rol = alpha * (2.0 * rand(rng) - 1.0)
                L1 = rand(rng) < 0.5
                u1 = 2.0 * rand(rng) if L1 else 1.0
                u2 = rand(rng) if L1 else 1.0
                u3 = rand(rng) if L1 else 1.0
                L2 = rand(rng) < 0.5
                around_new = u1 < 0.5
                for j in range(D):
                    xk = lb[j] + (ub[j] - lb[j]) * rand(rng)
                    xp = xk if L2 else X[k, j]
                    base = xnew[0, j] if around_new else best[j]
                    xnew[0, j] = (base + f1 * (u1 * best[j] - u2 * xp)
                                  + f2 * rol * (u3 * (x2[j] - x1[j])
                                                + u2 * (X[r1, j] - X[r2, j])) / 2.0)
            clip_bounds(xnew, lb, ub)
            nfev += evaluate_budget(problem, xnew, fnew, nfev, max_nfev)
            if fnew[0] < cost[i]:
                cost[i] = fnew[0]
                X[i, :] = xnew[0]
                best_f = update_best(best, best_f, xnew, fnew)
            if cost[i] > worst_f:
                worst_f = cost[i]
                worst[:] = X[i]
            if should_stop(nfev, max_nfev, best_f, target):
                break
        nit = it
        if record_and_stop(history, it - 1, best_f, nfev, max_nfev, target):
            break
    return best, best_f, nfev, nit, history[:nit]


GBO = AlgorithmSpec(
    name="GBO",
    kernel=gbo_kernel,
    domains={"pr": Param(0.5, 0, 1)},
    pop_size=100,
    max_iter=1000,
    citation="Ahmadianfar, Bozorg-Haddad, Chu (2020), Inf. Sci. 540:131-159, Eq. 14-28, "
             "Algorithm 1",
    min_pop_size=2,
)
