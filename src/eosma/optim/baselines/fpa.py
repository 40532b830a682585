"""FPA: the flower pollination algorithm of Yang (2012).

Yang X.-S. "Flower pollination algorithm for global optimization", Unconventional Computation
and Natural Computation (UCNC 2012), Lecture Notes in Computer Science 7445, 240–249:
Eq. 1 (global pollination x_i + L(x_i − g*), L a Lévy step), Eq. 2 (Lévy distribution,
β = 1.5), Eq. 3 (local pollination x_i + ε(x_j − x_k), ε uniform in [0, 1]), the switch
probability p and the pseudo-code.

The switch probability. Yang's paper says global pollination happens when rand < p and that
p = 0.8 works better; his MATLAB code (fpa_demo.m, May 2012) does it when ``rand > p`` with
p = 0.8, i.e. with probability 0.2. Table 3 of Yin et al. (2022) lists "Proximity probability
p 0.2", which is that same probability of a global move. We keep the code's convention and its
default: parameter ``p`` = 0.8, global pollination when rand > p (probability 1 − p = 0.2 =
Table 3's value), local pollination otherwise. Pass p = 0.2 for the paper text's reading
(global moves 80 % of the time).

Other choices where the paper is silent or ambiguous, following the code:

* The initial population is evaluated before the loop (N evaluations, no iteration); N
  evaluations per iteration after that.
* L = 0.01·u/|v|^(1/β) per dimension (Mantegna, β = 1.5, the code's factor 0.01: parameter
  ``scale``); ε is one number per flower; j ≠ k are the first two entries of a random
  permutation of the population (so either may be i itself).
* Each trial is clipped to the box (``simplebounds``) and replaces its flower when not worse
  (the code's ``Fnew <= Fitness(i)``); the best flower is updated the same way (``<=``).

Where we depart from the code:

* Eq. 3 moves from x_i^t, the flower's current (accepted) position, as the paper writes; the
  code adds the local step to ``S(i,:)``, the flower's previous trial, which may have been
  rejected.
* All N trials of an iteration are made from the population and g* at its start and then
  evaluated together (the whole-population form every kernel here uses); the code updates
  flowers and g* one by one within an iteration.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.baselines._swarm_ops import first_min, levy_scalar, mantegna_sigma
from eosma.optim.ops import clip_bounds, evaluate_budget, record_and_stop, should_stop
from eosma.optim.rng import rand, randint


@njit(cache=True)
def fpa_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    p, beta, scale = params[0], params[1], params[2]
    N, D = X.shape
    sol = X.copy()
    f = np.empty(N)
    trial = np.empty((N, D))
    ft = np.empty(N)
    history = np.empty(max_iter)
    sigma = mantegna_sigma(beta)
    nfev = evaluate_budget(problem, sol, f, 0, max_nfev)
    b = first_min(f, nfev)
    best = sol[max(b, 0)].copy()
    fmin = f[b] if b >= 0 else np.inf
    if should_stop(nfev, max_nfev, fmin, target):
        history[0] = fmin
        return best, fmin, nfev, 0, history[:1]
    nit = 0
    for t in range(1, max_iter + 1):
        for i in range(N):
            if rand(rng) > p:  # global pollination, Eq. 1-2
                for j in range(D):
                    L = scale * levy_scalar(rng, beta, sigma)
                    trial[i, j] = sol[i, j] + L * (sol[i, j] - best[j])
            else:  # local pollination, Eq. 3
                eps = rand(rng)
                jj = randint(rng, N)
                kk = randint(rng, N - 1)
                if kk >= jj:
                    kk += 1
                for j in range(D):
                    trial[i, j] = sol[i, j] + eps * (sol[jj, j] - sol[kk, j])
        clip_bounds(trial, lb, ub)
        n = evaluate_budget(problem, trial, ft, nfev, max_nfev)
        nfev += n
        for i in range(n):
            if ft[i] <= f[i]:
                f[i] = ft[i]
                sol[i, :] = trial[i, :]
            if ft[i] <= fmin:
                fmin = ft[i]
                best[:] = trial[i]
        nit = t
        if record_and_stop(history, t - 1, fmin, nfev, max_nfev, target):
            break
    return best, fmin, nfev, nit, history[:nit]


FPA = AlgorithmSpec(
    name="FPA",
    kernel=fpa_kernel,
    domains={"p": Param(0.8, 0, 1),
             "beta": Param(1.5, 0.3, 1.99, note="Lévy index, Mantegna's range"),
             "scale": Param(0.01, 0, low_open=True)},
    pop_size=100,
    max_iter=1000,
    citation="Yang (2012), Unconventional Computation and Natural Computation, LNCS 7445:240-249, "
             "Eq. 1-3",
    min_pop_size=2,
)
