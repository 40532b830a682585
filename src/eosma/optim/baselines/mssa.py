"""MSSA: the multi-objective salp swarm algorithm of Mirjalili et al. (2017).

Mirjalili S., Gandomi A.H., Mirjalili S.Z., Saremi S., Faris H., Mirjalili S.M. "Salp Swarm
Algorithm: A bio-inspired optimizer for engineering design problems", Advances in Engineering
Software 114, 163–191 (2017), Section 4 (MSSA): Eq. 3.1 (leaders move around the food
source F), Eq. 3.2 (c1 = 2·exp(−(4l/L)²)), Eq. 3.4 (follower x_i = (x_i + x_{i−1}) / 2), the
archive of non-dominated solutions with a maximum size, the food source drawn from the archive
by roulette wheel on the inverse of each member's neighbourhood count, and removal of crowded
members by roulette on that count when the archive is full. Parameter-less (Table 4 of Yin et
al. 2022); archive 100, N = 100, 1000 iterations there.

Choices where the paper is silent or ambiguous, each following the authors' MATLAB code
(MSSA.m, UpdateArchive.m, RankingProcess.m, HandleFullArchive.m, S. Mirjalili):

* One iteration: evaluate all N salps, update the archive, draw the food source, move every
  salp and clip it to the box. No separate initial evaluation: N·max_t evaluations in all (the
  move of the last iteration is never evaluated, as in the code).
* c1 uses the code's iteration counter l = 1 … L.
* Leaders are the first half of the chain (1-based i ≤ N/2, the code's ``i<=N/2``), the rest
  followers; so half the salps lead (the paper's text speaks of one leader). Each leader
  coordinate draws c2 then c3 and moves to F_j ± c1·((ub_j − lb_j)·c2 + lb_j), + when
  c3 < 0.5 (the paper's "c3 ≥ 0" holds for every c3 in [0, 1]; the code's 0.5 is used).
* Followers are updated in chain order, in place: salp i averages its own position with the
  already moved (and clipped) salp i − 1, so the first follower follows the last leader.
* Archive (:func:`eosma.optim.pareto.archive_update`): merge, drop dominated members and
  duplicate objective vectors, neighbourhood count in a box of half-width (max − min) / 20 per
  objective (the code's RankingProcess divides by 20; parameter ``divisor``, 0 = the archive
  size as in Eq. 19 of Yin et al.), roulette removal of crowded members while over capacity
  without recounting between removals (HandleFullArchive), then a recount.
* One food source per iteration, drawn after the archive update by roulette on 1 / count
  (:func:`eosma.optim.pareto.select_leader`); the code's dominance test of each salp against
  the previous food is overwritten by that draw, so it is left out.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.ops import archive_buffers, clip_row, evaluate_multi_budget
from eosma.optim.pareto import archive_stop, archive_update, select_leader
from eosma.optim.rng import rand


@njit(cache=True, inner=True)
def salp_chain_move(X, food, c1, lb, ub, rng):
    """Eq. 3.1 for the leaders (first half), Eq. 3.4 for the followers, in chain order."""
    N, D = X.shape
    for i in range(N):
        if 2 * (i + 1) <= N:  # leader: the code's i <= N/2 over 1-based indices
            for j in range(D):
                c2 = rand(rng)
                c3 = rand(rng)
                step = c1 * ((ub[j] - lb[j]) * c2 + lb[j])
                X[i, j] = food[j] + step if c3 < 0.5 else food[j] - step
        else:  # follower: Newton's law of motion with v0 = 0
            for j in range(D):
                X[i, j] = 0.5 * (X[i, j] + X[i - 1, j])
        clip_row(X, i, lb, ub)


@njit(cache=True)
def mssa_kernel(problem, lb, ub, X, max_iter, max_nfev, capacity, rng, params):
    divisor = params[0]
    N, D = X.shape
    M = problem[1]
    X = X.copy()
    F = np.empty((N, M))
    AX, AF = archive_buffers(capacity, N, D, M)
    ranks = np.zeros(capacity + N, dtype=np.int64)
    count = np.int64(0)  # not a literal 0: numba would compile the archive update for it too
    nfev = 0
    nit = 0
    for t in range(1, max_iter + 1):
        c1 = 2.0 * np.exp(-((4.0 * t / max_iter) ** 2))  # Eq. 3.2
        nfev += evaluate_multi_budget(problem, X, F, nfev, max_nfev)
        count = archive_update(AX, AF, count, X, F, capacity, rng, ranks, divisor)
        nit = t
        if archive_stop(nfev, max_nfev, count):
            break
        food = select_leader(count, ranks, rng)
        salp_chain_move(X, AX[food].copy(), c1, lb, ub, rng)
    return AX[:count].copy(), AF[:count].copy(), nfev, nit


MSSA = AlgorithmSpec(
    name="MSSA",
    kernel=mssa_kernel,
    domains={"divisor": Param(20.0, 0, note="0: archive size")},
    pop_size=100,
    max_iter=1000,
    citation="Mirjalili, Gandomi, Mirjalili, Saremi, Faris, Mirjalili (2017), Adv. Eng. Softw. "
             "114:163-191, Sect. 4 (MSSA), Eq. 3.1-3.4",
    multiobjective=True,
    evals_per_iter=lambda n, p: float(n),
    min_pop_size=2,
)
