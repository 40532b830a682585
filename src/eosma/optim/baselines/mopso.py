"""MOPSO: multi-objective particle swarm optimisation of Coello Coello, Pulido and Lechuga (2004),
as in the Yarpiz MOPSO code whose parameters the paper's Table 4 lists.

Coello Coello C. A., Pulido G. T., Lechuga M. S. "Handling multiple objectives with particle
swarm optimization", IEEE Trans. Evol. Comput. 8(3), 256-279 (2004): an external repository of
non-dominated solutions, an adaptive hypercube grid over it, a leader drawn per particle from a
lightly occupied hypercube, a mutation whose probability and range shrink over the run. The
EOSMA paper's Table 4 (w 0.5, damping 0.99, c1 1, c2 2, 7 grids, α 0.1, β 2, γ 2, mutation rate
0.1) is exactly the default set of Kalami Heris's Yarpiz MOPSO (YPEA121, 2015, ``mopso.m``), so
this follows that code:

* velocity v ← w·v + c1·r1·(pbest − x) + c2·r2·(leader − x), r1, r2 per coordinate, v starts at
  0, no velocity limit; x ← x + v, clipped to the bounds; w ← w·damping after every iteration;
* grid (:mod:`._grid`): nGrid + 1 boundaries per objective over the inflated range, rebuilt
  from the repository every iteration; leader: roulette on exp(−β·n) over occupied cells, then
  a uniform member of the cell; when the repository is over capacity, members are deleted one at
  a time by roulette on exp(γ·n), occupancy recounted after each deletion;
* mutation: pm = (1 − (t − 1)/(T − 1))^(1/μ); with probability pm a particle's copy gets one
  random coordinate redrawn uniformly in x_j ± pm·(ub_j − lb_j) (cut to the bounds) and is
  evaluated; it replaces the particle if it dominates it, is dropped if dominated, else replaces
  it with probability 1/2. For T = 1, pm = 1;
* personal best: replaced when the particle dominates it, kept when it dominates the particle,
  otherwise replaced with probability 1/2.

Choices where the code and the paper part:

* Yarpiz's ``mopso.m`` adds ``pop(~[pop.IsDominated])`` to the repository, but never recomputes
  ``IsDominated`` inside the loop, so it keeps adding (the current positions of) the particles
  that were non-dominated in the *initial* swarm. Coello's paper adds the non-dominated
  particles of the current swarm; the default does that (merging the whole swarm and filtering
  gives the same repository), ``code_variant = 1`` reproduces the code;
* identical objective vectors are kept once (the code keeps duplicates);
* the initial repository is cut to capacity by the deletion rule when it is too large (the
  code only cuts after the first iteration);
* the swarm is evaluated as a batch after all particles moved (the leaders only change at the
  repository update at the end of an iteration, so this equals the code's loop); mutants are
  evaluated as a second batch.

Evaluations: N before the loop, then N plus the mutants (on average about N·μ/(1 + μ) per
iteration) each iteration; the run stops after the repository update of the iteration in which
the budget is spent.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.baselines._grid import (
    grid_create,
    grid_delete,
    grid_index,
    grid_select,
    merge_nondominated,
)
from eosma.optim.ops import archive_buffers, clip_bounds, evaluate_multi_budget
from eosma.optim.pareto import (
    all_finite,
    archive_stop,
    budget_spent,
    dominates,
    nondominated_mask,
)
from eosma.optim.rng import rand, randint


@njit(cache=True, inline="always")
def _replaces(F_new, F_old, rng):
    """Yarpiz's rule for a mutant and for the personal best: the new vector replaces the old
    one when it dominates it, not when it is dominated, otherwise with probability 1/2."""
    if dominates(F_new, F_old):
        return True
    if dominates(F_old, F_new):
        return False
    return rand(rng) < 0.5


@njit(cache=True, inner=True)
def _regrid(AX, AF, idx, count, capacity, n_edges, alpha, gamma, rng):
    """Yarpiz ``mopso.m``: rebuild the grid, index the members, delete the extra ones."""
    edges = grid_create(AF, count, n_edges, alpha)
    grid_index(AF, count, edges, idx)
    if count > capacity:
        count = grid_delete(AX, AF, idx, count, count - capacity, gamma, False, rng)
    return count


@njit(cache=True)
def mopso_kernel(problem, lb, ub, X, max_iter, max_nfev, capacity, rng, params):
    w, wdamp, c1, c2 = params[0], params[1], params[2], params[3]
    n_grid, alpha, beta, gamma, mu = params[4], params[5], params[6], params[7], params[8]
    code_variant = params[9] != 0.0
    n_edges = max(int(n_grid) + 1, 1)
    N, D = X.shape
    M = problem[1]
    X = X.copy()
    V = np.zeros((N, D))
    F = np.empty((N, M))
    AX, AF = archive_buffers(capacity, N, D, M)
    idx = np.zeros(capacity + N, dtype=np.int64)
    active = np.ones(capacity + N, dtype=np.bool_)
    Xm = np.empty((N, D))
    Fm = np.empty((N, M))
    rows = np.empty(N, dtype=np.int64)
    nfev = evaluate_multi_budget(problem, X, F, 0, max_nfev)
    pbest = X.copy()
    pF = F.copy()
    # code_variant: Yarpiz adds pop(~IsDominated) with the flags of the initial swarm
    frozen = np.flatnonzero(nondominated_mask(F))
    count = merge_nondominated(AX, AF, 0, X, F)
    count = _regrid(AX, AF, idx, count, capacity, n_edges, alpha, gamma, rng)
    nit = 0
    if archive_stop(nfev, max_nfev, count):
        return AX[:count].copy(), AF[:count].copy(), nfev, nit
    for t in range(1, max_iter + 1):
        for i in range(N):
            L = grid_select(idx, count, active, beta, False, rng)
            for j in range(D):
                V[i, j] = (w * V[i, j] + c1 * rand(rng) * (pbest[i, j] - X[i, j])
                           + c2 * rand(rng) * (AX[L, j] - X[i, j]))
                X[i, j] += V[i, j]
        clip_bounds(X, lb, ub)
        nfev += evaluate_multi_budget(problem, X, F, nfev, max_nfev)
        if mu <= 0.0:
            pm = 0.0
        elif max_iter == 1:
            pm = 1.0
        else:
            pm = (1.0 - (t - 1) / (max_iter - 1)) ** (1.0 / mu)
        k = 0
        for i in range(N):
            if not all_finite(F[i]):
                continue
            if rand(rng) < pm:
                for j in range(D):
                    Xm[k, j] = X[i, j]
                j = randint(rng, D)
                dx = pm * (ub[j] - lb[j])
                lo = max(X[i, j] - dx, lb[j])
                hi = min(X[i, j] + dx, ub[j])
                Xm[k, j] = lo + (hi - lo) * rand(rng)
                rows[k] = i
                k += 1
        if k > 0:
            nfev += evaluate_multi_budget(problem, Xm[:k], Fm[:k], nfev, max_nfev)
            for m in range(k):
                i = rows[m]
                if all_finite(Fm[m]) and _replaces(Fm[m], F[i], rng):
                    X[i] = Xm[m]
                    F[i] = Fm[m]
        for i in range(N):
            if all_finite(F[i]) and _replaces(F[i], pF[i], rng):
                pbest[i] = X[i]
                pF[i] = F[i]
        if code_variant:
            count = merge_nondominated(AX, AF, count, X[frozen], F[frozen])
        else:
            count = merge_nondominated(AX, AF, count, X, F)
        count = _regrid(AX, AF, idx, count, capacity, n_edges, alpha, gamma, rng)
        nit = t
        if budget_spent(nfev, max_nfev):
            break
        w *= wdamp
    return AX[:count].copy(), AF[:count].copy(), nfev, nit


MOPSO = AlgorithmSpec(
    name="MOPSO",
    kernel=mopso_kernel,
    domains={"w": Param(0.5, 0, 2), "wdamp": Param(0.99, 0, 1),
             "c1": Param(1.0, 0, 4), "c2": Param(2.0, 0, 4),
             "n_grid": Param(7.0, 1, 1000, integer=True), "alpha": Param(0.1, 0),
             "beta": Param(2.0, 0), "gamma": Param(2.0, 0),
             "mu": Param(0.1, 0, note="0: no mutation"),
             "code_variant": Param(0.0, 0, 1, integer=True)},
    pop_size=100,
    max_iter=1000,
    citation="Coello Coello, Pulido, Lechuga (2004), IEEE Trans. Evol. Comput. 8(3):256-279; "
             "code: Kalami Heris, Yarpiz MOPSO YPEA121 (2015)",
    multiobjective=True,
    evals_per_iter=lambda n, p: n * (1.0 + p["mu"] / (1.0 + p["mu"])),
    min_pop_size=2,
)
