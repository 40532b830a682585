"""EO: the equilibrium optimizer of Faramarzi et al. (2020).

Faramarzi A., Heidarinejad M., Stephens B., Mirjalili S. "Equilibrium optimizer: A novel
optimization algorithm", Knowledge-Based Systems 191, 105190 (2020): Eq. 7 (equilibrium pool
of four candidates and their mean), Eq. 9 (t), Eq. 11 (F), Eq. 13–15 (G, G0, GCP), Eq. 16
(concentration update), memory saving, and the pseudo-code. Defaults a1 = 2,
a2 = 1, GP = 0.5, V = 1 (the paper's and Table 3 of Yin et al. 2022).

Choices where the paper is silent or ambiguous, each following the authors' MATLAB code
(EO.m, github.com/afshinfaramarzi/Equilibrium-Optimizer):

* One iteration: clip to the box, evaluate all N particles, update the pool, memory saving,
  then move every particle; no separate initial evaluation, so N evaluations per iteration.
* The pool is updated while the particles are scanned, as the code does: a fitness strictly
  below Ceq1's replaces Ceq1; else one strictly between Ceq1's and Ceq2's replaces Ceq2, and
  so on. A replaced candidate is dropped, not shifted down, so the pool holds four good
  points found so far but not always the four best; equal fitness values never enter. Slots
  never filled stay zero vectors (fitness +inf) and count in the mean, as in the code. Ceq1
  is always the best point evaluated (returned as the result).
* Memory saving (code): a particle whose new fitness is worse than its previous one returns
  to its previous position and fitness; in the first iteration there is nothing to compare.
* λ and r (Eq. 11) are drawn per dimension, r1, r2 (hence GCP, Eq. 15) once per particle, and
  one pool member per particle, uniformly among the five.
* t = (1 − Iter/max_t)^(a2·Iter/max_t) with Iter = 0 … max_t − 1, the code's counter.
* Eq. 16's last term is G/(λV) (the paper); the code writes ``G./lambda*V``, the same for the
  default V = 1.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.ops import clip_bounds, evaluate_budget, record_and_stop
from eosma.optim.rng import rand, randint


@njit(cache=True, inner=True)
def _pool_scan(pool, pool_f, X, f, n):
    """The code's if/elseif chain over the evaluated rows (no shifting of the pool)."""
    D = X.shape[1]
    for i in range(n):
        fi = f[i]
        k = -1
        if fi < pool_f[0]:
            k = 0
        elif fi > pool_f[0] and fi < pool_f[1]:
            k = 1
        elif fi > pool_f[0] and fi > pool_f[1] and fi < pool_f[2]:
            k = 2
        elif fi > pool_f[0] and fi > pool_f[1] and fi > pool_f[2] and fi < pool_f[3]:
            k = 3
        if k >= 0:
            pool_f[k] = fi
            for j in range(D):
                pool[k, j] = X[i, j]


@njit(cache=True)
def eo_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    a1, a2, GP, V = params[0], params[1], params[2], params[3]
    N, D = X.shape
    C = X.copy()
    f = np.empty(N)
    C_old = C.copy()
    f_old = np.empty(N)
    pool = np.zeros((5, D))
    pool_f = np.full(4, np.inf)
    history = np.empty(max_iter)
    nfev = 0
    nit = 0
    for it in range(max_iter):
        clip_bounds(C, lb, ub)
        n = evaluate_budget(problem, C, f, nfev, max_nfev)
        nfev += n
        _pool_scan(pool, pool_f, C, f, n)
        nit = it + 1
        if record_and_stop(history, it, pool_f[0], nfev, max_nfev, target):
            break
        # memory saving
        if it == 0:
            f_old[:] = f
            C_old[:, :] = C
        for i in range(N):
            if f_old[i] < f[i]:
                f[i] = f_old[i]
                C[i, :] = C_old[i, :]
        C_old[:, :] = C
        f_old[:] = f
        for j in range(D):  # Eq. 7: the averaged candidate
            pool[4, j] = 0.25 * (pool[0, j] + pool[1, j] + pool[2, j] + pool[3, j])
        ratio = it / max_iter
        tt = (1.0 - ratio) ** (a2 * ratio)  # Eq. 9
        for i in range(N):
            ceq = pool[randint(rng, pool.shape[0])]  # one of five (a literal 5: one compile more)
            r1 = rand(rng)
            r2 = rand(rng)
            gcp = 0.5 * r1 if r2 >= GP else 0.0  # Eq. 15
            for j in range(D):
                lam = rand(rng)
                r = rand(rng)
                s = r - 0.5
                sgn = 1.0 if s > 0.0 else (-1.0 if s < 0.0 else 0.0)
                F = a1 * sgn * (np.exp(-lam * tt) - 1.0)  # Eq. 11
                G = gcp * (ceq[j] - lam * C[i, j]) * F  # Eq. 13-14
                C[i, j] = ceq[j] + (C[i, j] - ceq[j]) * F + G / (lam * V) * (1.0 - F)  # Eq. 16
    best = pool[0].copy() if pool_f[0] < np.inf else C[0].copy()  # never the zero slot
    return best, pool_f[0], nfev, nit, history[:nit]


EO = AlgorithmSpec(
    name="EO",
    kernel=eo_kernel,
    domains={"a1": Param(2.0, 0, low_open=True), "a2": Param(1.0, 0, low_open=True),
             "GP": Param(0.5, 0, 1), "V": Param(1.0, 1e-6, 1e6, note="unit volume")},
    pop_size=100,
    max_iter=1000,
    citation="Faramarzi, Heidarinejad, Stephens, Mirjalili (2020), Knowl.-Based Syst. 191:105190, "
             "Eq. 7-16",
    min_pop_size=2,
)
