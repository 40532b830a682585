"""NSGA-II: the elitist non-dominated sorting genetic algorithm of Deb, Pratap, Agarwal and
Meyarivan (2002), real-coded.

Deb K., Pratap A., Agarwal S., Meyarivan T. "A fast and elitist multiobjective genetic
algorithm: NSGA-II", IEEE Trans. Evol. Comput. 6(2), 182–197 (2002). Section III:

* fast-non-dominated-sort (III-A) and crowding-distance-assignment (III-B), in
  :mod:`eosma.optim.baselines._nds`;
* crowded-comparison operator ≺n (III-B): i ≺n j if rank_i < rank_j, or rank_i = rank_j and
  d_i > d_j;
* main loop (III-C): R_t = P_t ∪ Q_t (2N), sorted into fronts F_1, F_2, …; P_{t+1} takes whole
  fronts while they fit, then the members of largest crowding distance of the next front
  ((μ + λ) survival with μ = λ = N); Q_{t+1} = make-new-pop(P_{t+1}) by binary tournament on
  ≺n, crossover and mutation;
* variation (Section V, real-coded runs): SBX with η_c = 20 applied with p_c = 0.9, polynomial
  mutation with η_m = 20 and p_m = 1/D (D = number of variables; parameter ``pm_dim`` = p_m·D),
  in :mod:`eosma.optim.baselines._sbx` (the bounded forms of Deb's reference code).

Choices where the paper is silent, taken from Deb's reference C code (nsga2-v1.1) unless said:

* P_0 is evaluated before the loop (N evaluations, no iteration), sorted and crowded, and Q_0
  is made from it; each iteration (generation) then evaluates N offspring: N evaluations per
  iteration, N·(max_iter + 1) in all;
* tournament pairs come from random permutations of the population, read in consecutive
  pairs, so each member enters exactly two tournaments per generation (the code's two
  shuffled index arrays); equal rank and equal crowding is decided by a fair coin;
* each pair of tournament winners gives two children (SBX, then mutation of each); an odd N
  drops the last pair's second child;
* ties of crowding distance in the last front are broken by position (stable sort; the code
  uses a randomised quicksort); an objective with zero range adds nothing to the distance;
* offspring the budget did not evaluate (+inf) take no part in survival; the run stops at the
  end of the generation in which the budget is spent;
* SBX and mutation keep children inside [lb, ub], so no repair is needed; a clip to the box
  stays as a guard (it also replaces a NaN coordinate).

Result: the first front of the final population, duplicates (equal objective vectors)
removed, at most ``archive_size`` members, chosen by crowding distance when the front is larger.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.baselines._nds import (
    crowding_by_front,
    fast_nondominated_sort,
    first_front,
)
from eosma.optim.baselines._sbx import polynomial_mutation, sbx
from eosma.optim.ops import clip_bounds, evaluate_multi_budget
from eosma.optim.pareto import all_finite, budget_spent
from eosma.optim.rng import permutation, rand


@njit(cache=True, inner=True)
def _crowded_tournament(a, b, rank, crowd, rng):
    """Winner of a binary tournament on the crowded-comparison operator ≺n."""
    if rank[a] < rank[b]:
        return a
    if rank[b] < rank[a]:
        return b
    if crowd[a] > crowd[b]:
        return a
    if crowd[b] > crowd[a]:
        return b
    return a if rand(rng) <= 0.5 else b


@njit(cache=True, inner=True)
def _make_new_pop(P, rank, crowd, lb, ub, eta_c, pc, eta_m, pm, rng, Q):
    """Q = make-new-pop(P): tournaments, SBX, polynomial mutation."""
    N, D = P.shape
    c1 = np.empty(D)
    c2 = np.empty(D)
    perm = permutation(rng, N)
    pos = 0
    k = 0
    while k < N:
        winners = np.empty(2, dtype=np.int64)
        for w in range(2):
            if pos + 2 > N:  # a fresh permutation for the next tournaments
                perm = permutation(rng, N)
                pos = 0
            winners[w] = _crowded_tournament(perm[pos], perm[pos + 1], rank, crowd, rng)
            pos += 2
        sbx(P[winners[0]], P[winners[1]], lb, ub, eta_c, pc, rng, c1, c2)
        polynomial_mutation(c1, lb, ub, eta_m, pm, rng)
        Q[k] = c1
        k += 1
        if k < N:
            polynomial_mutation(c2, lb, ub, eta_m, pm, rng)
            Q[k] = c2
            k += 1
    clip_bounds(Q, lb, ub)


@njit(cache=True, inner=True)
def _survive(RX, RF, n_r, N, P, F, rank, crowd):
    """P_{t+1}: the best N of the first n_r rows of R by fronts, then crowding distance.
    Writes P, F and the survivors' rank and crowding (as computed in R)."""
    finite = np.ones(n_r, dtype=np.bool_)
    for i in range(n_r):
        finite[i] = all_finite(RF[i])
    good = np.where(finite)[0]
    bad = np.where(~finite)[0]
    r_good = fast_nondominated_sort(RF[good])
    d_good = crowding_by_front(RF[good], r_good)
    # order: rank ascending, then crowding distance descending (stable)
    order = np.argsort(-d_good, kind="mergesort")
    order = order[np.argsort(r_good[order], kind="mergesort")]
    n = 0
    for o in order:
        if n == N:
            break
        i = good[o]
        P[n] = RX[i]
        F[n] = RF[i]
        rank[n] = r_good[o]
        crowd[n] = d_good[o]
        n += 1
    worst = r_good.max() + 1 if good.shape[0] > 0 else 0
    for i in bad:  # only when fewer than N members are finite
        if n == N:
            break
        P[n] = RX[i]
        F[n] = RF[i]
        rank[n] = worst
        crowd[n] = 0.0
        n += 1


@njit(cache=True)
def nsga2_kernel(problem, lb, ub, X, max_iter, max_nfev, capacity, rng, params):
    pc, eta_c, eta_m, pm_dim = params[0], params[1], params[2], params[3]
    N, D = X.shape
    M = problem[1]
    pm = pm_dim / D
    P = X.copy()
    F = np.empty((N, M))
    nfev = evaluate_multi_budget(problem, P, F, 0, max_nfev)
    if budget_spent(nfev, max_nfev):
        AX, AF = first_front(P, F, capacity)
        return AX, AF, nfev, 0
    RX = np.empty((2 * N, D))
    RF = np.empty((2 * N, M))
    rank = np.empty(N, dtype=np.int64)
    crowd = np.empty(N)
    _survive(P, F, N, N, RX[:N], RF[:N], rank, crowd)  # sort and crowd P_0
    P[:, :] = RX[:N]
    F[:, :] = RF[:N]
    Q = np.empty((N, D))
    FQ = np.empty((N, M))
    nit = 0
    for t in range(1, max_iter + 1):
        _make_new_pop(P, rank, crowd, lb, ub, eta_c, pc, eta_m, pm, rng, Q)
        nfev += evaluate_multi_budget(problem, Q, FQ, nfev, max_nfev)
        RX[:N] = P
        RF[:N] = F
        RX[N:] = Q
        RF[N:] = FQ
        _survive(RX, RF, 2 * N, N, P, F, rank, crowd)
        nit = t
        if budget_spent(nfev, max_nfev):
            break
    AX, AF = first_front(P, F, capacity)
    return AX, AF, nfev, nit


NSGA2 = AlgorithmSpec(
    name="NSGA-II",
    kernel=nsga2_kernel,
    domains={"pc": Param(0.9, 0, 1), "eta_c": Param(20.0, 0), "eta_m": Param(20.0, 0),
             "pm_dim": Param(1.0, 0, note="mutation rate · D")},
    pop_size=100,
    max_iter=1000,
    citation="Deb, Pratap, Agarwal, Meyarivan (2002), IEEE Trans. Evol. Comput. 6(2):182-197, "
             "Sect. III (fast non-dominated sort, crowding distance, crowded tournament, "
             "(mu+lambda) elitism), SBX eta_c = 20, p_c = 0.9, polynomial mutation eta_m = 20, "
             "p_m = 1/D",
    multiobjective=True,
    evals_per_iter=lambda n, p: float(n),
    min_pop_size=4,
)
