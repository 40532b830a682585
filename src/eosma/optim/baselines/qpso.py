"""QPSO: quantum-behaved particle swarm optimization with the mean best position.

Sun J., Feng B., Xu W. "Particle swarm optimization with particles having quantum behavior",
Proc. 2004 Congress on Evolutionary Computation (CEC 2004), vol. 1, 325-331: particles in a
delta potential well centred on the local attractor p, sampled as x = p ± (L/2)·ln(1/u).
Sun J., Xu W., Feng B. "A global search strategy of quantum-behaved particle swarm
optimization", Proc. 2004 IEEE Conference on Cybernetics and Intelligent Systems (CIS 2004),
vol. 1, 111-116: the characteristic length taken from the mean best position,

    mbest = (1/M)·Σ_i P_i                                   (mean of the personal bests)
    p_id  = φ·P_id + (1 − φ)·G_d,          φ ~ U(0, 1)      (local attractor)
    x_id  = p_id ± β·|mbest_d − x_id|·ln(1/u),   u ~ U(0, 1), each sign with probability 1/2

with the contraction–expansion coefficient β decreasing linearly from 1.0 to 0.5 over the run.
This is the QPSO of Table 6 of the EOSMA paper (its ref. 9, swarm size 150).

Choices where the sources leave room, written down:

* Attractor: one φ ~ U(0, 1) per coordinate, p = φ·P + (1 − φ)·G. The 2004 papers write it
  with two uniform numbers, (φ1·P + φ2·G)/(φ1 + φ2) (Clerc and Kennedy's attractor); the
  one-φ form is the one of the later QPSO literature and of the common QPSO reference code
  (MATLAB, ``alpha``/``mbest``/``MAXITER``), and the one used here.
* Per coordinate, in the order of that code: φ, then u, then the sign (``rand > 0.5`` → +).
  u is drawn in (0, 1] (1 − U[0, 1)), so ln(1/u) is finite.
* β_t = (β_max − β_min)·(T − t)/T + β_min for iteration t = 1 … T (that code's schedule:
  1 − 0.5/T in the first iteration, exactly 0.5 in the last), with β_max = 1.0, β_min = 0.5.
* mbest is computed once per iteration, from the personal bests at its start.
* Loop order of that code: the initial swarm is evaluated before the loop (N evaluations, no
  iteration; P = X, G the first best); each iteration moves the particles one at a time and
  evaluates each at once, updating its personal best and the global best immediately (the
  later particles of an iteration already see the new G). N evaluations per iteration.
* Bounds: the 2004 papers do not bound the positions; a coordinate that leaves [lb, ub] is
  clipped onto the bound, as that code does (``x(i,d) > xmax → xmax``). The position itself
  is clipped, so the next |mbest − x| uses the clipped value.
* Selection of P and G is strict (a tie keeps the old best).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.ops import evaluate_budget, record_and_stop, should_stop
from eosma.optim.rng import rand


@njit(cache=True)
def qpso_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    beta_max, beta_min = params[0], params[1]
    N, D = X.shape
    X = X.copy()
    f = np.empty(N)
    history = np.empty(max(max_iter, 1))
    nfev = evaluate_budget(problem, X, f, 0, max_nfev)
    P = X.copy()
    pf = f.copy()
    g = 0
    for i in range(1, N):
        if pf[i] < pf[g]:
            g = i
    G = P[g].copy()
    gfit = pf[g]
    if should_stop(nfev, max_nfev, gfit, target):
        history[0] = gfit
        return G, gfit, nfev, 0, history[:1]
    mbest = np.empty(D)
    xb = np.empty((1, D))
    fb = np.empty(1)
    nit = 0
    for t in range(1, max_iter + 1):
        beta = (beta_max - beta_min) * (max_iter - t) / max_iter + beta_min
        for d in range(D):
            s = 0.0
            for i in range(N):
                s += P[i, d]
            mbest[d] = s / N
        for i in range(N):
            for d in range(D):
                phi = rand(rng)
                p = phi * P[i, d] + (1.0 - phi) * G[d]
                u = 1.0 - rand(rng)
                b = beta * abs(mbest[d] - X[i, d]) * np.log(1.0 / u)
                x = p + b if rand(rng) > 0.5 else p - b
                if x > ub[d]:
                    x = ub[d]
                elif x < lb[d]:
                    x = lb[d]
                elif x != x:
                    x = X[i, d]
                X[i, d] = x
                xb[0, d] = x
            nfev += evaluate_budget(problem, xb, fb, nfev, max_nfev)
            if fb[0] < pf[i]:
                pf[i] = fb[0]
                P[i, :] = xb[0]
                if fb[0] < gfit:
                    gfit = fb[0]
                    G[:] = xb[0]
            if should_stop(nfev, max_nfev, gfit, target):
                break
        nit = t
        if record_and_stop(history, t - 1, gfit, nfev, max_nfev, target):
            break
    return G, gfit, nfev, nit, history[:nit]


QPSO = AlgorithmSpec(
    name="QPSO",
    kernel=qpso_kernel,
    domains={"beta_max": Param(1.0, 0, 2, low_open=True),
             "beta_min": Param(0.5, 0, 2, low_open=True)},
    pop_size=100,
    max_iter=1000,
    citation="Sun, Feng, Xu (2004), Proc. CEC 2004 1:325-331; mean best position: Sun, Xu, "
             "Feng (2004), Proc. IEEE CIS 2004 1:111-116 (x = p ± β·|mbest − x|·ln(1/u), "
             "β 1.0 → 0.5)",
    min_pop_size=2,
)
