"""PSOGSA: the hybrid of particle swarm optimization and the gravitational search algorithm of
Mirjalili and Hashim (2010).

Mirjalili S., Mohd Hashim S. Z. "A new hybrid PSOGSA algorithm for function optimization",
Proc. International Conference on Computer and Information Application (ICCIA 2010),
374-377 (2010): the GSA part (Rashedi, Nezamabadi-pour, Saryazdi 2009, Inf. Sci. 179:2232):
gravitational constant G(t) = G0·exp(−α·t/T), masses from the fitness, the acceleration
ac_i = F_i/M_i of the attraction by the other agents; the hybrid step
V_i ← w·V_i + c1'·rand·ac_i + c2'·rand·(gBest − X_i), X_i ← X_i + V_i (the paper's Eq. 9-10).
Parameters of the EOSMA paper's Table 3: c1' = 0.5, c2' = 1.5, G0 = 1, α = 23, w [1, 0].

Choices, each written down:

* Gravity (``gsa_force``): 0 (default) is the rule of the authors' released code
  (``PSOGSA.m``, MATLAB File Exchange 35939), the code the EOSMA study evidently ran (its α = 23
  is the code's value): masses m_i = (f_i − 0.99·worst)/(best − worst), M_i = 5·m_i/Σm, and
  per coordinate ac_i,d = G·Σ_{k: x_k,d ≠ x_i,d} rand·M_k·sign(x_k,d − x_i,d), a fresh rand per
  (i, d, k); ac_i = 0 where M_i = 0. The code normalises the masses in a loop that rescales
  the already rescaled entries; we normalise once (M = 5m/Σm), its evident intent.
  ``gsa_force`` = 1 uses GSA's printed equations instead: m_i = (f_i − worst)/(best − worst),
  M_i = m_i/Σm, ac_i = G·Σ_{j≠i} rand_j·M_j·(x_j − x_i)/(‖x_i − x_j‖ + ε), one rand per pair
  (Rashedi's code). Equal fitness everywhere gives equal masses (GSA's code).
* Inertia weight (``w_linear``): 0 (default) draws w uniformly in [w_min, w_max] = [0, 1] for
  every coordinate of every update: the ICCIA setting (w random in [0, 1]) as the function
  optimisation code writes it (``rand()*velocity``); Table 3 of the EOSMA paper prints "w [1, 0]".
  ``w_linear`` = 1 reads that entry as a linear decrease instead,
  w_t = w_max − t·(w_max − w_min)/T, t = 1 … T. Only the random weight reproduces the EOSMA
  paper's PSOGSA behaviour on its scenario 1 (Table 5: every run below 1e-6, worst 3.1e-13):
  on 30 random targets it succeeds in 30/30 runs (worst 1.1e-11), the linear schedule in
  21/30 (and GSA's printed force law, ``gsa_force`` = 1, in 28/30).
* G(t) = G0·exp(−α·(t − 1)/T) for t = 1 … T (the code computes G before counting the
  iteration); rand is drawn per coordinate in the velocity update (the code).
* Loop order of the code: each iteration clips the agents to the bounds, evaluates all N,
  updates gBest, computes masses and accelerations, then moves every agent. No evaluation
  before the loop; N evaluations per iteration. Initial velocities 0.3·randn (the code).
* Bounds: clipping to [lb, ub] before evaluation (the code's rule); velocities unchanged.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.ops import clip_bounds, evaluate_budget, record_and_stop, update_best
from eosma.optim.rng import rand, randn

_EPS = np.finfo(np.float64).eps


@njit(cache=True, inner=True)
def _masses(f, M, gsa_force):
    """Gravitational masses M from the fitness f (minimisation); ``gsa_force``: GSA's printed
    rule, else the released code's."""
    N = f.shape[0]
    best = f[0]
    worst = f[0]
    for i in range(1, N):
        if f[i] < best:
            best = f[i]
        if f[i] > worst:
            worst = f[i]
    total = 1.0 if gsa_force else 5.0
    s = 0.0
    if best != worst:
        for i in range(N):
            M[i] = ((f[i] - worst) if gsa_force else (f[i] - 0.99 * worst)) / (best - worst)
            s += M[i]
    if s == 0.0 or s != s:  # equal fitness (or a degenerate sum): equal masses
        for i in range(N):
            M[i] = total / N
        return
    scale = total / s
    for i in range(N):
        M[i] *= scale


@njit(cache=True, inner=True)
def _acceleration(rng, X, M, G, gsa_force, acc):
    N, D = X.shape
    for i in range(N):
        for d in range(D):
            acc[i, d] = 0.0
        if gsa_force:
            for k in range(N):
                if k == i:
                    continue
                r2 = 0.0
                for d in range(D):
                    diff = X[k, d] - X[i, d]
                    r2 += diff * diff
                coef = rand(rng) * G * M[k] / (np.sqrt(r2) + _EPS)
                for d in range(D):
                    acc[i, d] += coef * (X[k, d] - X[i, d])
        else:
            if M[i] == 0.0:
                continue
            for d in range(D):
                xi = X[i, d]
                s = 0.0
                for k in range(N):
                    diff = X[k, d] - xi
                    if diff != 0.0:
                        s += rand(rng) * M[k] * (1.0 if diff > 0.0 else -1.0)
                acc[i, d] = G * s


@njit(cache=True)
def psogsa_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    c1, c2, G0, alpha, w_min, w_max = params[0], params[1], params[2], params[3], params[4], \
        params[5]
    w_linear = params[6] != 0.0
    gsa_force = params[7] != 0.0
    N, D = X.shape
    X = X.copy()
    V = np.empty((N, D))
    for i in range(N):
        for j in range(D):
            V[i, j] = 0.3 * randn(rng)
    f = np.empty(N)
    M = np.empty(N)
    acc = np.empty((N, D))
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
        G = G0 * np.exp(-alpha * (t - 1) / max_iter)
        _masses(f, M, gsa_force)
        _acceleration(rng, X, M, G, gsa_force, acc)
        w = w_max - t * (w_max - w_min) / max_iter
        for i in range(N):
            for j in range(D):
                if not w_linear:
                    w = w_min + (w_max - w_min) * rand(rng)
                V[i, j] = (w * V[i, j] + c1 * rand(rng) * acc[i, j]
                           + c2 * rand(rng) * (gbest[j] - X[i, j]))
                X[i, j] += V[i, j]
    return gbest, gfit, nfev, nit, history[:nit]


PSOGSA = AlgorithmSpec(
    name="PSOGSA",
    kernel=psogsa_kernel,
    domains={"c1": Param(0.5, 0, 4), "c2": Param(1.5, 0, 4),
             "G0": Param(1.0, 0, low_open=True), "alpha": Param(23.0, 0),
             "w_min": Param(0.0, 0, 2), "w_max": Param(1.0, 0, 2),
             "w_linear": Param(0.0, 0, 1, integer=True),
             "gsa_force": Param(0.0, 0, 1, integer=True)},
    pop_size=100,
    max_iter=1000,
    citation="Mirjalili, Hashim (2010), Proc. ICCIA 2010, 374-377, Eq. 9-10; GSA: Rashedi, "
             "Nezamabadi-pour, Saryazdi (2009), Inf. Sci. 179:2232-2248",
    min_pop_size=2,
)
