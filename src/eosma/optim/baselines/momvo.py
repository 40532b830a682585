"""MOMVO: the multi-objective multi-verse optimizer of Mirjalili et al. (2017).

Mirjalili S., Jangir P., Mirjalili S.Z., Saremi S., Trivedi I.N. "Optimization of problems
with multiple objectives using the multi-verse optimization algorithm", Knowledge-Based
Systems 134, 50–71 (2017), on the operators of MVO (Mirjalili, Mirjalili, Hatamlou, Neural
Comput. Appl. 27, 495–513, 2016): Eq. 3.1 (white/black hole tunnels: with probability
NI(U_i) a coordinate of universe i is replaced by that of a white hole chosen by roulette
wheel), Eq. 3.2 (wormholes around the best universe: x = X_j ± TDR·((ub_j − lb_j)·r4 + lb_j)
with probability WEP), Eq. 3.3 (WEP = min + l·(max − min)/L), Eq. 3.4 (TDR = 1 − l^(1/p) /
L^(1/p), p = 6), plus MOMVO's archive of non-dominated solutions, the best universe drawn from
it by roulette on the inverse neighbourhood count, and roulette removal of crowded members.
Table 4 of Yin et al. (2022): WEP_min = 0.2, WEP_max = 1.

MVO's inflation rate is a scalar; the paper does not say how a vector of objectives becomes
one. The authors' MATLAB code (MOMVO.m, S. Mirjalili) decides it through MATLAB semantics, and
this kernel reproduces what that code computes:

* ``sort(Inflation_rates)`` on the N × M matrix sorts every objective column on its own; the
  sorted universes are indexed by the first column of the sort indices, i.e. ordered by f1
  (stable, as MATLAB's sort). The first universe is replaced by the f1-best one (elitism).
* ``normr`` normalises each row of that column-sorted matrix S to unit length, and NI(i) is
  read at linear index i, i.e. NI(i) = S[i, 1] / ‖S[i, :]‖ (i-th smallest f1 over the norm of
  the i-th smallest value of every objective). A zero row gives 1/√M (MATLAB's normr).
* The black hole loop runs over universes 2 … N in their own (unsorted) order with NI of the
  i-th rank, as in the code (and in MVO's code).
* The white hole is ``RouletteWheelSelection(-sorted_Inflation_rates)``: the cumulative sums of
  −S run down each column, the threshold is rand · (the last entry, −Σ f_M), and the first
  linear index (first column) whose cumulative sum exceeds it is chosen, else the first
  universe. With objectives ≥ 0 the cumulative sums never rise, so this is always the f1-best
  universe; the kernel computes the general rule (first index of the prefix maximum above the
  threshold, by bisection).
* Wormholes: r2 < WEP opens one; r3 < 0.5 adds, r3 > 0.5 subtracts TDR·((ub − lb)·rand + lb)
  (r3 = 0.5 does nothing), all draws per universe and coordinate, in the code's order.

Other choices, from the same code:

* One iteration: clip every universe to the box, evaluate all N, update the archive, sort,
  replace universe 1, draw the best universe, move universes 2 … N. N·max_t evaluations in all
  (universe 1, a copy, is evaluated again every iteration, as in the code).
* The code hands the archive the universes after universe 1 was replaced but the objective
  vectors from before; this kernel archives the evaluated pairs, so every archived objective
  vector belongs to its point.
* Archive (:func:`eosma.optim.pareto.archive_update`): boxes of half-width (max − min) / 20
  (RankingProcess; parameter ``divisor``, 0 = the archive size), roulette removal while over
  capacity, then a recount. One best universe per iteration (roulette on 1 / count).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.ops import archive_buffers, clip_bounds, evaluate_multi_budget
from eosma.optim.pareto import archive_stop, archive_update, select_leader
from eosma.optim.rng import rand


@njit(cache=True, inner=True)
def sorted_rates(F, order, S, NI):
    """The code's sort and normr: ``order`` (f1 order, stable), S the column-wise sorted F,
    NI[i] = S[i, 0] / ‖S[i, :]‖ (1/√M for a zero row)."""
    N, M = F.shape
    order[:] = np.argsort(F[:, 0], kind="mergesort")
    for k in range(M):
        S[:, k] = np.sort(F[:, k])
    for i in range(N):
        s = 0.0
        for k in range(M):
            s += S[i, k] * S[i, k]
        NI[i] = S[i, 0] / np.sqrt(s) if s > 0.0 else 1.0 / np.sqrt(M)


@njit(cache=True, inner=True)
def white_hole_table(S, prefix_max):
    """Prefix maxima of the first column's cumulative sums of −S, and the roulette's total
    (the last entry of the column-wise cumsum, −Σ S[:, M−1]). Returns the total."""
    N, M = S.shape
    acc = 0.0
    best = -np.inf
    for i in range(N):
        acc -= S[i, 0]
        best = max(best, acc)
        prefix_max[i] = best
    total = 0.0
    for i in range(N):
        total -= S[i, M - 1]
    return total


@njit(cache=True, inner=True)
def white_hole(prefix_max, total, rng):
    """``RouletteWheelSelection(-sorted_Inflation_rates)``: the first index whose cumulative
    sum exceeds rand·total (found on the prefix maxima by bisection), else 0."""
    p = rand(rng) * total
    N = prefix_max.shape[0]
    if not prefix_max[N - 1] > p:
        return 0  # the code's −1, mapped to the first universe
    lo = 0
    hi = N - 1
    while lo < hi:
        mid = (lo + hi) // 2
        if prefix_max[mid] > p:
            hi = mid
        else:
            lo = mid + 1
    return lo


@njit(cache=True)
def momvo_kernel(problem, lb, ub, X, max_iter, max_nfev, capacity, rng, params):
    WEP_min, WEP_max, p, divisor = params[0], params[1], params[2], params[3]
    N, D = X.shape
    M = problem[1]
    U = X.copy()
    F = np.empty((N, M))
    S = np.empty((N, M))
    NI = np.empty(N)
    order = np.empty(N, dtype=np.int64)
    sorted_U = np.empty((N, D))
    prefix_max = np.empty(N)
    AX, AF = archive_buffers(capacity, N, D, M)
    ranks = np.zeros(capacity + N, dtype=np.int64)
    count = np.int64(0)  # not a literal 0: numba would compile the archive update for it too
    nfev = 0
    nit = 0
    for t in range(1, max_iter + 1):
        wep = WEP_min + t * ((WEP_max - WEP_min) / max_iter)  # Eq. 3.3
        tdr = 1.0 - t ** (1.0 / p) / max_iter ** (1.0 / p)  # Eq. 3.4
        clip_bounds(U, lb, ub)
        nfev += evaluate_multi_budget(problem, U, F, nfev, max_nfev)
        count = archive_update(AX, AF, count, U, F, capacity, rng, ranks, divisor)
        nit = t
        if archive_stop(nfev, max_nfev, count):
            break
        sorted_rates(F, order, S, NI)
        for i in range(N):
            sorted_U[i] = U[order[i]]
        U[0] = sorted_U[0]
        total = white_hole_table(S, prefix_max)
        best = AX[select_leader(count, ranks, rng)].copy()
        for i in range(1, N):
            for j in range(D):
                if rand(rng) < NI[i]:  # Eq. 3.1
                    U[i, j] = sorted_U[white_hole(prefix_max, total, rng), j]
                if rand(rng) < wep:  # Eq. 3.2
                    r3 = rand(rng)
                    if r3 < 0.5:
                        U[i, j] = best[j] + tdr * ((ub[j] - lb[j]) * rand(rng) + lb[j])
                    elif r3 > 0.5:
                        U[i, j] = best[j] - tdr * ((ub[j] - lb[j]) * rand(rng) + lb[j])
    return AX[:count].copy(), AF[:count].copy(), nfev, nit


MOMVO = AlgorithmSpec(
    name="MOMVO",
    kernel=momvo_kernel,
    domains={"WEP_min": Param(0.2, 0, 1), "WEP_max": Param(1.0, 0, 1),
             "p": Param(6.0, 0, low_open=True), "divisor": Param(20.0, 0, note="0: archive size")},
    pop_size=100,
    max_iter=1000,
    citation="Mirjalili, Jangir, Mirjalili, Saremi, Trivedi (2017), Knowl.-Based Syst. 134:50-71 "
             "(MOMVO); MVO operators of Mirjalili, Mirjalili, Hatamlou (2016), Neural Comput. "
             "Appl. 27:495-513, Eq. 3.1-3.4",
    multiobjective=True,
    evals_per_iter=lambda n, p: float(n),
    min_pop_size=2,
)
