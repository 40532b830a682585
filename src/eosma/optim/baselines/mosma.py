"""MOSMA: a multi-objective slime mould algorithm with an external archive, non-dominated
sorting and crowding distance (Houssein, Mahdy, Shebl, Manzoor, Sarkar, Mohamed, "An efficient
slime mould algorithm for solving multi-objective optimization problems", Expert Systems with
Applications 187, 115870, 2022).

The slime mould moves are those of Li et al. (2020), Future Generation Computer Systems 111,
300–323, as :mod:`eosma.optim.baselines.sma` (the authors' SMA.m): Eq. 2.1 (approach food,
r < p: X_b + vb·(W·X_A − X_B), else vc·X), Eq. 2.2 (p = tanh|S(i) − DF|), Eq. 2.3–2.4
(a = atanh(1 − t/T), b = 1 − t/T), Eq. 2.5–2.6 (W by rank, log10), Eq. 2.7 (random relocation
with probability z, one scalar rand: the box diagonal). Table 4 of Yin et al. (2022): z = 0.03.
The moves and the random factor of W are that module's compiled functions
(:func:`~eosma.optim.baselines.sma.approach_food`, :func:`~eosma.optim.baselines.sma.relocate`,
:func:`~eosma.optim.baselines.sma.draw_weights`).

The text of Houssein et al. and any code of theirs could not be read here, so the
multi-objective rules below are this module's reading of "external archive + non-dominated
sorting + crowding distance"; each is a stated choice:

* archive: the population of each iteration is merged into it; the non-dominated,
  duplicate-free members (fast non-dominated sort, :mod:`eosma.optim.baselines._nds`) stay,
  and a larger set keeps its ``archive_size`` members of largest crowding distance, as
  NSGA-II truncates a front (:func:`eosma.optim.baselines._nds.first_front`);
* the food source X_b and its objective vector DF: one archive member per iteration, drawn
  uniformly among the least crowded 10 % of the archive (largest crowding distance, at least
  one member; the MOPSO-CD leader rule of Raquel & Naval 2005), so the boundary members (∞)
  are always candidates but not the only ones;
* p = tanh(‖F_i − DF‖), the Euclidean distance of the objective vectors standing for |S(i) −
  DF|;
* W (Eq. 2.5): the population is ordered by the crowded comparison of NSGA-II (front rank,
  then larger crowding distance); the better half by that order gets 1 + r·log10(…), the rest
  1 − r·log10(…), and the front index plays the fitness in the log term,
  log10(rank_i / (max rank + eps) + 1), so the first front gets W = 1 and the last front
  1 ± r·log10 2.

From SMA's code: one iteration clips every agent to the box, evaluates all N, updates the
archive, then moves every agent in place (vb, vc, r, A, B per dimension, r·p test per
dimension); no separate initial evaluation, N·max_t evaluations in all; t = 1 … T.

``code_variant = 1``: the MOSMA the EOSMA paper cites as its ref. 35 (Premkumar, Jangir,
Sowmya, Alhelou, Heidari, Chen, "MOSMA: Multi-objective slime mould algorithm based on elitist
non-dominated sorting", IEEE Access 9:3229–3248, 2021), as its published MATLAB code
(``MOSMA.m``, ``solutions_sorting.m``, ``cleanup_batspop.m``) does it, quirks included:

* the elite set E (N rows) is the initial population sorted by front (stable), then each
  iteration the best N of E ∪ S by front and crowding distance (NSGA-II's selection; full
  fronts keep their order, the last one is sorted by crowding, descending, stable);
* the food of agent j is the difference E_j − E_1 of two elite positions;
* p = tanh|f_j − food| per dimension, with f_j the first objective of agent j in the
  *initial* population (never updated), and the test r < p holds when it holds in every
  dimension (MATLAB's ``if`` on a vector); then X_j = food + v·(W_j·X_A − X_B) with v = vb
  ∈ [−a, a] if it holds, else vc ∈ [−b, b]; one r, A, B per agent; relocation with
  probability 0.03 (one scalar rand);
* W is ranked on the first *decision variable* of the previous iteration's agents
  (``sort(Sol)`` sorts the matrix by columns and reads column 1), with one rand per agent;
  all W = 1 in the first iteration (S starts as zeros);
* X keeps the unclipped moves, S_j = X_j clipped to the box is evaluated at once, and S_j
  replaces E_1 when it is ≤ E_1 in every objective;
* the result is the non-dominated, duplicate-free part of the final E (the code returns all
  of E; the HV is the same). N·(max_t + 1) evaluations.

Crowding distance of a front with a zero range in one objective: that objective adds
nothing here (:mod:`eosma.optim.baselines._nds`); the code gives the interior members ∞
there, which only reorders ties.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.baselines._nds import (
    crowding_by_front,
    crowding_distance,
    fast_nondominated_sort,
    first_front,
)
from eosma.optim.baselines.sma import approach_food, draw_weights, relocate, sma_coefficients
from eosma.optim.ops import archive_buffers, clip_bounds, evaluate_multi_budget
from eosma.optim.pareto import all_finite, archive_stop, budget_spent
from eosma.optim.rng import rand, randint

_EPS = np.finfo(np.float64).eps
_LEADER_FRACTION = 0.1


@njit(cache=True, inner=True)
def nds_weights(F, W, rng):
    """Eq. 2.5–2.6 on the crowded-comparison order: W[i, j] = 1 ± r·log10(rank_i / (R + eps)
    + 1), + for the better half (1-based position ≤ N/2), R the largest front index."""
    N = W.shape[0]
    rank = fast_nondominated_sort(F)
    crowd = crowding_by_front(F, rank)
    order = np.argsort(-crowd, kind="mergesort")
    order = order[np.argsort(rank[order], kind="mergesort")]
    worst = 0
    for i in range(N):
        worst = max(worst, rank[i])
    den = worst + _EPS
    scale = np.empty(N)
    for k in range(N):
        i = order[k]
        val = np.log10(rank[i] / den + 1.0)
        scale[i] = val if 2 * (k + 1) <= N else -val
    draw_weights(W, order, scale, rng)


@njit(cache=True, inner=True)
def food_index(AF, count, rng):
    """An archive member drawn uniformly among the ⌈10 %⌉ of largest crowding distance."""
    d = crowding_distance(AF[:count])
    order = np.argsort(-d, kind="mergesort")
    k = max(1, int(np.ceil(_LEADER_FRACTION * count)))
    return order[randint(rng, k)]


@njit(cache=True, inner=True)
def archive_merge(AX, AF, count, X, F, capacity):
    """Archive ∪ population → non-dominated, duplicate-free, at most ``capacity`` members by
    crowding distance. AX, AF need capacity + N rows. Returns the new count."""
    N = X.shape[0]
    AX[count:count + N] = X
    AF[count:count + N] = F
    KX, KF = first_front(AX[:count + N], AF[:count + N], capacity)
    n = KX.shape[0]
    AX[:n] = KX
    AF[:n] = KF
    return n


@njit(cache=True, inner=True)
def _elite_order(F):
    """Rows of F (finite first) by front, stable; the last front that fills N is the caller's
    to cut: returns (order, rank, crowding) with each front's members in index order."""
    n = F.shape[0]
    finite = np.ones(n, dtype=np.bool_)
    for i in range(n):
        finite[i] = all_finite(F[i])
    good = np.where(finite)[0]
    rank = np.full(n, np.iinfo(np.int64).max, dtype=np.int64)
    crowd = np.zeros(n)
    r = fast_nondominated_sort(F[good])
    d = crowding_by_front(F[good], r)
    for k in range(good.shape[0]):
        rank[good[k]] = r[k]
        crowd[good[k]] = d[k]
    return np.argsort(rank, kind="mergesort"), rank, crowd


@njit(cache=True, inner=True)
def _elite_select(RX, RF, N, EX, EF):
    """cleanup_batspop: the best N rows of (RX, RF) into (EX, EF), full fronts in order, the
    front that overflows by crowding distance, descending (stable)."""
    order, rank, crowd = _elite_order(RF)
    n = 0
    k = 0
    while n < N and k < order.shape[0]:
        r = rank[order[k]]
        end = k
        while end < order.shape[0] and rank[order[end]] == r:
            end += 1
        front = order[k:end]
        if n + front.shape[0] > N:
            front = front[np.argsort(-crowd[front], kind="mergesort")][:N - n]
        for i in front:
            EX[n] = RX[i]
            EF[n] = RF[i]
            n += 1
        k = end


@njit(cache=True)
def _premkumar_kernel(problem, lb, ub, X0, max_iter, max_nfev, capacity, rng, z):
    N, D = X0.shape
    M = problem[1]
    f0 = np.empty((N, M))
    nfev = evaluate_multi_budget(problem, X0, f0, 0, max_nfev)
    EX = np.empty((N, D))
    EF = np.empty((N, M))
    _elite_select(X0, f0, N, EX, EF)
    X = np.zeros((N, D))
    S = np.zeros((N, D))
    SF = np.full((N, M), np.inf)
    W = np.ones(N)
    RX = np.empty((2 * N, D))
    RF = np.empty((2 * N, M))
    food = np.empty(D)
    nit = 0
    for t in range(1, max_iter + 1):
        if budget_spent(nfev, max_nfev):
            break
        nit = t
        # weights: ranked on S[:, 0] (sort(Sol) reads its first column), one rand per agent
        order = np.argsort(S[:, 0], kind="mergesort")
        best_v = S[order[0], 0]
        den = best_v - S[order[N - 1], 0] + _EPS
        for k in range(N):
            i = order[k]
            val = np.log10((best_v - S[i, 0]) / den + 1.0)
            W[i] = 1.0 + rand(rng) * val if k + 1 <= N / 2 else 1.0 - rand(rng) * val
        a, b = sma_coefficients(t, max_iter)
        for j in range(N):
            for d in range(D):
                food[d] = EX[j, d] - EX[0, d]
            if rand(rng) < z:
                relocate(X, j, lb, ub, rng)
            else:
                r = rand(rng)
                A = randint(rng, N)
                B = randint(rng, N)
                all_below = True
                for d in range(D):
                    if not r < np.tanh(abs(f0[j, 0] - food[d])):
                        all_below = False
                        break
                lim = a if all_below else b
                for d in range(D):
                    v = lim * (2.0 * rand(rng) - 1.0)
                    X[j, d] = food[d] + v * (W[j] * X[A, d] - X[B, d])
            for d in range(D):
                S[j, d] = min(max(X[j, d], lb[d]), ub[d])
            nfev += evaluate_multi_budget(problem, S[j:j + 1], SF[j:j + 1], nfev, max_nfev)
            if all_finite(SF[j]):
                le = True
                for k in range(M):
                    if not SF[j, k] <= EF[0, k]:
                        le = False
                if le:
                    EX[0] = S[j]
                    EF[0] = SF[j]
        RX[:N] = EX
        RF[:N] = EF
        RX[N:] = S
        RF[N:] = SF
        _elite_select(RX, RF, N, EX, EF)
    KX, KF = first_front(EX, EF, capacity)
    return KX, KF, nfev, nit


@njit(cache=True)
def mosma_kernel(problem, lb, ub, X, max_iter, max_nfev, capacity, rng, params):
    z, code_variant = params[0], params[1] != 0.0
    if code_variant:
        return _premkumar_kernel(problem, lb, ub, X, max_iter, max_nfev, capacity, rng, z)
    N, D = X.shape
    M = problem[1]
    X = X.copy()
    F = np.empty((N, M))
    W = np.ones((N, D))
    AX, AF = archive_buffers(capacity, N, D, M)
    count = np.int64(0)  # not a literal 0: numba would compile the archive update for it too
    nfev = 0
    nit = 0
    for t in range(1, max_iter + 1):
        clip_bounds(X, lb, ub)
        nfev += evaluate_multi_budget(problem, X, F, nfev, max_nfev)
        count = archive_merge(AX, AF, count, X, F, capacity)
        nit = t
        if archive_stop(nfev, max_nfev, count):
            break
        nds_weights(F, W, rng)
        b_idx = food_index(AF, count, rng)
        food = AX[b_idx].copy()
        DF = AF[b_idx].copy()
        a, b = sma_coefficients(t, max_iter)
        for i in range(N):
            if rand(rng) < z:  # Eq. 2.7
                relocate(X, i, lb, ub, rng)
            else:  # Eq. 2.1 with p of Eq. 2.2: tanh of ‖F_i − DF‖
                dist = 0.0
                for k in range(M):
                    dist += (F[i, k] - DF[k]) ** 2
                approach_food(X, i, food, W, np.tanh(np.sqrt(dist)), a, b, rng)
    return AX[:count].copy(), AF[:count].copy(), nfev, nit


MOSMA = AlgorithmSpec(
    name="MOSMA",
    kernel=mosma_kernel,
    domains={"z": Param(0.03, 0, 1), "code_variant": Param(0.0, 0, 1, integer=True)},
    pop_size=100,
    max_iter=1000,
    citation="Houssein, Mahdy, Shebl, Manzoor, Sarkar, Mohamed (2022), Expert Syst. Appl. "
             "187:115870 (MOSMA); code_variant=1: Premkumar, Jangir, Sowmya, Alhelou, Heidari, "
             "Chen (2021), IEEE Access 9:3229-3248, as its MATLAB code; SMA moves of Li, Chen, "
             "Wang, Heidari, Mirjalili (2020), "
             "Future Gener. Comput. Syst. 111:300-323, Eq. 2.1-2.7",
    multiobjective=True,
    evals_per_iter=lambda n, p: float(n),  # code_variant: N more, the initial evaluation
    min_pop_size=2,
)
