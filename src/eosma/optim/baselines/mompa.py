"""MOMPA: a multi-objective marine predators algorithm with an external archive, as the EOSMA
paper cites it (ref. 54: Zhong, Zhou, Deng, Zhou, Luo, "MOMPA: Multi-objective marine predator
algorithm", Computer Methods in Applied Mechanics and Engineering 385, 114029, 2021).

The marine predators moves are those of Faramarzi et al. (2020), Expert Systems with
Applications 152, 113377, exactly as :mod:`eosma.optim.baselines.mpa` (Faramarzi's MATLAB
code): Eq. 12 (phase 1, Brownian), Eq. 13–14 (phase 2, Lévy for the first half, Brownian for
the second), Eq. 15 (phase 3, Lévy), CF = (1 − t/T)^(2t/T), Eq. 16 (FADs / eddies), marine
memory. Table 4 of Yin et al. (2022): P = 0.5, FADs = 0.2. The phase moves and the FADs effect
are that module's compiled :func:`~eosma.optim.baselines.mpa.prey_move` and
:func:`~eosma.optim.baselines.mpa.fads_effect`.

Neither the MOMPA paper nor its code could be read here (the search tool holds only two other
algorithms of that name: Jangir et al.'s NSGA-II-style MOMPA, Evol. Intell. 2021, and Chen et
al.'s NSGA-III-style one, GECCO'21 companion). The multi-objective part below is therefore the
archive the EOSMA paper attributes to ref. 54 (its Eq. 19 radius, (max − min) / archive size,
is cited to it) together with the way the same group's MOEOSMA code draws its leaders; each
piece is a stated choice, not a transcription:

* archive (:func:`eosma.optim.pareto.archive_update`): merge, drop dominated members and
  duplicate objective vectors, congestion = members within (max − min) / archive size of a
  member in every objective (Eq. 19; parameter ``divisor``, 0 = the archive size), roulette
  removal of crowded members while over capacity (Eq. 20), then a recount. The archive takes
  both evaluations of an iteration;
* Elite (Eq. 10) is the matrix of N top predators; with an archive each of its rows is an
  archive member drawn by roulette on 1 / congestion (less crowded, more likely), drawn afresh
  for every prey at every phase move (MOEOSMA's code draws its leader per agent the same way);
* marine memory: a prey returns to its saved position when the saved objective vector
  dominates the new one (Pareto dominance replacing MPA's ``fit_old < fitness``); otherwise the
  new position stays. Both positions have been offered to the archive already.

Everything else follows Faramarzi's code, as in :mod:`eosma.optim.baselines.mpa`: 2N
evaluations per iteration (before and after the phase move; the FADs move is evaluated at the
start of the next iteration), phases by the counter Iter = 0 … T − 1 (phase 2 while
T/3 < Iter < 2T/3), R_B, R_L (0.05·Lévy, β = 1.5) and R per prey and dimension, FADs with one
draw per iteration, and clipping to the box before each evaluation.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.baselines._swarm_ops import mantegna_sigma
from eosma.optim.baselines.mpa import fads_effect, mpa_schedule, prey_move
from eosma.optim.ops import archive_buffers, clip_bounds, evaluate_multi_budget
from eosma.optim.pareto import archive_stop, archive_update, dominates, select_leader


@njit(cache=True, inner=True)
def pareto_memory(prey, F, prey_old, F_old):
    """Marine memory with dominance: a prey whose saved vector dominates its new one returns
    to the saved state; then the memory is refreshed."""
    N = F.shape[0]
    for i in range(N):
        if dominates(F_old[i], F[i]):
            F[i, :] = F_old[i, :]
            prey[i, :] = prey_old[i, :]
    prey_old[:, :] = prey
    F_old[:, :] = F


@njit(cache=True, inner=True)
def elite_from_archive(AX, count, ranks, rng, elite):
    """Eq. 10 with an archive: each row of Elite is a member drawn by roulette on 1/congestion."""
    for i in range(elite.shape[0]):
        elite[i, :] = AX[select_leader(count, ranks, rng)]


@njit(cache=True)
def mompa_kernel(problem, lb, ub, X, max_iter, max_nfev, capacity, rng, params):
    P, FADs, divisor = params[0], params[1], params[2]
    N, D = X.shape
    M = problem[1]
    prey = X.copy()
    F = np.empty((N, M))
    prey_old = prey.copy()
    F_old = np.empty((N, M))
    elite = np.empty((N, D))
    step = np.empty((N, D))
    perm1 = np.empty(N, dtype=np.int64)
    perm2 = np.empty(N, dtype=np.int64)
    AX, AF = archive_buffers(capacity, N, D, M)
    ranks = np.zeros(capacity + N, dtype=np.int64)
    count = np.int64(0)  # not a literal 0: numba would compile the archive update for it too
    sigma = mantegna_sigma(1.5)
    nfev = 0
    nit = 0
    for it in range(max_iter):
        clip_bounds(prey, lb, ub)
        nfev += evaluate_multi_budget(problem, prey, F, nfev, max_nfev)
        count = archive_update(AX, AF, count, prey, F, capacity, rng, ranks, divisor)
        nit = it + 1
        if archive_stop(nfev, max_nfev, count):
            break
        if it == 0:
            prey_old[:, :] = prey
            F_old[:, :] = F
        pareto_memory(prey, F, prey_old, F_old)
        elite_from_archive(AX, count, ranks, rng, elite)
        phase, CF = mpa_schedule(it, max_iter)
        for i in range(N):
            prey_move(prey, i, elite[i], phase, P, CF, sigma, rng)
        clip_bounds(prey, lb, ub)
        nfev += evaluate_multi_budget(problem, prey, F, nfev, max_nfev)
        count = archive_update(AX, AF, count, prey, F, capacity, rng, ranks, divisor)
        if archive_stop(nfev, max_nfev, count):
            break
        if it == 0:
            prey_old[:, :] = prey
            F_old[:, :] = F
        pareto_memory(prey, F, prey_old, F_old)
        fads_effect(prey, lb, ub, CF, FADs, step, perm1, perm2, rng)  # eddies and FADs, Eq. 16
    return AX[:count].copy(), AF[:count].copy(), nfev, nit


MOMPA = AlgorithmSpec(
    name="MOMPA",
    kernel=mompa_kernel,
    domains={"P": Param(0.5, 0, low_open=True), "FADs": Param(0.2, 0, 1),
             "divisor": Param(0.0, 0, note="0: archive size")},
    pop_size=100,
    max_iter=1000,
    citation="Zhong, Zhou, Deng, Zhou, Luo (2021), Comput. Methods Appl. Mech. Eng. 385:114029 "
             "(MOMPA, archive as Eq. 19-20 of Yin et al. 2022); MPA moves of Faramarzi, "
             "Heidarinejad, Mirjalili, Gandomi (2020), Expert Syst. Appl. 152:113377, Eq. 10-16",
    multiobjective=True,
    evals_per_iter=lambda n, p: 2.0 * n,
    min_pop_size=2,
)
