"""Fast non-dominated sorting and crowding distance of NSGA-II, compiled.

Deb, Pratap, Agarwal, Meyarivan (2002), "A fast and elitist multiobjective genetic algorithm:
NSGA-II", IEEE Trans. Evol. Comput. 6(2):182-197, Section III-A (fast-non-dominated-sort) and
Section III-B (crowding-distance-assignment). Shared by every algorithm that ranks by fronts
(NSGA-II, MOSMA); one implementation, no copies.

* ``fast_nondominated_sort``: for each p, n_p = the number of solutions dominating p and S_p =
  the solutions p dominates (Eq. 11 dominance, :func:`eosma.optim.pareto.dominates`); front 1
  = {p : n_p = 0}; each member p of front i decrements n_q for q ∈ S_p, and q with n_q = 0
  joins front i + 1. O(M N²) comparisons. Ranks count from 0 (front 1 → rank 0). Identical
  objective vectors do not dominate each other and share a rank.
* ``crowding_distance``: for each objective m, sort the front on f_m; the two boundary members
  get ∞; member i of the sorted order gets Σ_m (f_m[i+1] − f_m[i−1]) / (f_m^max − f_m^min).
  The paper is silent on a zero range f_m^max = f_m^min (0 / 0); that objective then adds
  nothing (pymoo does the same). Fronts of one or two members are all ∞. Sorting is stable, so
  ties keep their input order and the result is deterministic.

Objective values must be finite (callers leave unevaluated, +inf rows out).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.optim.pareto import all_finite, dominates, nondominated_mask


@njit(cache=True, inner=True)
def fast_nondominated_sort(F):
    """Front index (0 = non-dominated) of every row of F (N, M), by Deb et al.'s O(MN²) sort."""
    N = F.shape[0]
    n_dom = np.zeros(N, dtype=np.int64)  # n_p
    S = np.empty((N, N), dtype=np.int64)  # S_p as rows of indices
    s_len = np.zeros(N, dtype=np.int64)
    for p in range(N):
        for q in range(p + 1, N):
            if dominates(F[p], F[q]):
                S[p, s_len[p]] = q
                s_len[p] += 1
                n_dom[q] += 1
            elif dominates(F[q], F[p]):
                S[q, s_len[q]] = p
                s_len[q] += 1
                n_dom[p] += 1
    rank = np.full(N, -1, dtype=np.int64)
    current = np.empty(N, dtype=np.int64)
    nxt = np.empty(N, dtype=np.int64)
    n_cur = 0
    for p in range(N):
        if n_dom[p] == 0:
            rank[p] = 0
            current[n_cur] = p
            n_cur += 1
    i = 0
    while n_cur > 0:
        n_nxt = 0
        for a in range(n_cur):
            p = current[a]
            for b in range(s_len[p]):
                q = S[p, b]
                n_dom[q] -= 1
                if n_dom[q] == 0:
                    rank[q] = i + 1
                    nxt[n_nxt] = q
                    n_nxt += 1
        i += 1
        current[:n_nxt] = nxt[:n_nxt]
        n_cur = n_nxt
    return rank


@njit(cache=True, inner=True)
def crowding_distance(F):
    """Crowding distance of every row of F (L, M), all rows taken as one front."""
    L, M = F.shape
    d = np.zeros(L)
    if L <= 2:
        d[:] = np.inf
        return d
    for m in range(M):
        order = np.argsort(F[:, m], kind="mergesort")
        lo = F[order[0], m]
        hi = F[order[L - 1], m]
        d[order[0]] = np.inf
        d[order[L - 1]] = np.inf
        span = hi - lo
        if span <= 0.0:
            continue
        for k in range(1, L - 1):
            d[order[k]] += (F[order[k + 1], m] - F[order[k - 1], m]) / span
    return d


@njit(cache=True, inner=True)
def crowding_by_front(F, rank):
    """Crowding distance of every row of F (N, M) within its own front (``rank`` from
    :func:`fast_nondominated_sort`)."""
    N = F.shape[0]
    d = np.zeros(N)
    n_fronts = 0
    for i in range(N):
        n_fronts = max(n_fronts, rank[i] + 1)
    for r in range(n_fronts):
        idx = np.where(rank == r)[0]
        dr = crowding_distance(F[idx])
        for k in range(idx.shape[0]):
            d[idx[k]] = dr[k]
    return d


@njit(cache=True, inner=True)
def first_front(X, F, capacity):
    """The non-dominated, duplicate-free rows of (X, F) with finite objectives (of identical
    objective vectors, the first), at most ``capacity`` of them: a larger front keeps its
    ``capacity`` members of largest crowding distance (NSGA-II's truncation of a front; ties
    by position). Returns copies (X_front, F_front)."""
    N = F.shape[0]
    finite = np.ones(N, dtype=np.bool_)
    for i in range(N):
        finite[i] = all_finite(F[i])
    idx = np.where(finite)[0]
    keep = idx[nondominated_mask(F[idx])]
    if keep.shape[0] > capacity:
        d = crowding_distance(F[keep])
        order = np.argsort(-d, kind="mergesort")
        keep = np.sort(keep[order[:capacity]])
    return X[keep].copy(), F[keep].copy()
