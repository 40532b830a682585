"""PSO: particle swarm optimization with a linearly decreasing inertia weight.

Kennedy J., Eberhart R. "Particle swarm optimization", Proc. IEEE International Conference on
Neural Networks (ICNN'95), vol. 4, 1942-1948 (1995): the velocity update with the cognitive
(pBest) and social (gBest) terms, c1 = c2 = 2, a velocity limit Vmax.
Shi Y., Eberhart R. "A modified particle swarm optimizer", Proc. IEEE International Conference
on Evolutionary Computation (ICEC'98), 69-73 (1998): the inertia weight,
v ← w·v + c1·r1·(pBest − x) + c2·r2·(gBest − x), x ← x + v; the linear schedule w = 0.9 → 0.4
over the run is Shi and Eberhart's "Empirical study of particle swarm optimization" (CEC'99).

Choices where the sources leave room, written down:

* Loop order of Mirjalili's ``PSO.m`` (shipped with the GWO code, used for the PSO columns of
  the GWO paper): each iteration clips the particles to the bounds, evaluates all N, updates
  pBest and gBest, then moves every particle. No evaluation before the loop; N evaluations per
  iteration. Velocities start at zero.
* w_t = w_max − t·(w_max − w_min)/T for t = 1 … T (that code's schedule), r1 and r2 drawn per
  coordinate.
* Velocity clamp |v_j| ≤ v_max·(ub_j − lb_j) with v_max = 0.2 (Vmax = 0.2·(ub − lb), a common
  convention of MATLAB comparison codes). Shi and Eberhart clamp at Vmax = Xmax (v_max = 0.5 on
  a symmetric box); ``PSO.m`` uses an absolute Vmax = 6 with w 0.9 → 0.2 (v_max = 6/(ub − lb),
  w_min = 0.2 reproduce it). ``v_max`` = 0 turns the clamp off. The EOSMA paper's Table 3
  gives no PSO settings.
* Bounds: clipping positions to [lb, ub] before evaluation, the rule ``PSO.m`` intends (its
  clip statement sits outside the particle loop and so reaches one particle only); the
  velocity is left as it is.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.ops import (
    clip_bounds,
    evaluate_budget,
    greedy_select,
    record_and_stop,
    update_best,
)
from eosma.optim.rng import rand


@njit(cache=True)
def pso_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    w_max, w_min, c1, c2, v_max = params[0], params[1], params[2], params[3], params[4]
    N, D = X.shape
    X = X.copy()
    V = np.zeros((N, D))
    f = np.empty(N)
    pbest = X.copy()
    pfit = np.full(N, np.inf)
    gbest = X[0].copy()
    gfit = np.inf
    vlim = np.empty(D)
    for j in range(D):
        vlim[j] = v_max * (ub[j] - lb[j])
    history = np.empty(max_iter)
    nfev = 0
    nit = 0
    for t in range(1, max_iter + 1):
        clip_bounds(X, lb, ub)
        nfev += evaluate_budget(problem, X, f, nfev, max_nfev)
        greedy_select(pbest, pfit, X, f)
        gfit = update_best(gbest, gfit, X, f)
        nit = t
        if record_and_stop(history, t - 1, gfit, nfev, max_nfev, target):
            break
        w = w_max - t * (w_max - w_min) / max_iter
        for i in range(N):
            for j in range(D):
                v = (w * V[i, j] + c1 * rand(rng) * (pbest[i, j] - X[i, j])
                     + c2 * rand(rng) * (gbest[j] - X[i, j]))
                if v_max > 0.0:
                    if v > vlim[j]:
                        v = vlim[j]
                    elif v < -vlim[j]:
                        v = -vlim[j]
                V[i, j] = v
                X[i, j] += v
    return gbest, gfit, nfev, nit, history[:nit]


PSO = AlgorithmSpec(
    name="PSO",
    kernel=pso_kernel,
    domains={"w_max": Param(0.9, 0, 2), "w_min": Param(0.4, 0, 2),
             "c1": Param(2.0, 0, 4), "c2": Param(2.0, 0, 4),
             "v_max": Param(0.2, 0, note="0: no velocity clamp")},
    pop_size=100,
    max_iter=1000,
    citation="Kennedy, Eberhart (1995), Proc. ICNN'95 4:1942-1948; inertia weight: Shi, "
             "Eberhart (1998), Proc. ICEC'98 69-73",
    min_pop_size=2,
)
