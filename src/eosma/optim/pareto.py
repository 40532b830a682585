"""Pareto machinery shared by every multi-objective algorithm, compiled: dominance (Eq. 11),
the bounded archive of non-dominated solutions with duplicate removal, congestion ranking in
boxes of half-width (max − min) / archive size (Eq. 19), roulette removal of crowded members
(Eq. 20), and leader selection by roulette on inverse congestion."""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.optim.rng import rand


@njit(cache=True, inline="always")
def dominates(a, b):
    """Eq. 11: a ≤ b in every objective and a < b in at least one."""
    better = False
    for k in range(a.shape[0]):
        if a[k] > b[k]:
            return False
        if a[k] < b[k]:
            better = True
    return better


@njit(cache=True, inline="always")
def all_finite(v):
    """True when every entry of the objective vector v is finite (a point past the budget has
    +inf objectives and takes no part in archives or selections)."""
    ok = True
    for k in range(v.shape[0]):
        ok = ok and np.isfinite(v[k])
    return ok


@njit(cache=True, inline="always")
def budget_spent(nfev, max_nfev):
    """The stop test of a multi-objective iteration: the evaluation budget is spent."""
    return nfev >= max_nfev


@njit(cache=True, inline="always")
def archive_stop(nfev, max_nfev, count):
    """The stop test of an archive-led multi-objective iteration, after its archive update:
    the budget is spent, or the archive is still empty (no finite point to lead the moves)."""
    return nfev >= max_nfev or count == 0


@njit(cache=True, inner=True)
def compact(AX, AF, keep, n):
    """Move the rows i < n of AX and AF with keep[i] to the front, in order; returns how many."""
    m = 0
    for i in range(n):
        if keep[i]:
            if m != i:
                AX[m] = AX[i]
                AF[m] = AF[i]
            m += 1
    return m


@njit(cache=True, inner=True)
def nondominated_mask(F):
    """True for rows of F (K, M) that no other row dominates; of identical rows, the first."""
    K = F.shape[0]
    keep = np.ones(K, dtype=np.bool_)
    for i in range(K):
        if not keep[i]:
            continue
        for j in range(K):
            if i == j or not keep[j]:
                continue
            if dominates(F[j], F[i]):
                keep[i] = False
                break
            if j > i:
                same = True
                for k in range(F.shape[1]):
                    if F[i, k] != F[j, k]:
                        same = False
                        break
                if same:
                    keep[j] = False
    return keep


@njit(cache=True, inner=True)
def congestion(F, count, divisor, ranks):
    """Congestion level of each of the first ``count`` rows: the members (itself included)
    within (max − min) / divisor of it in every objective (Eq. 19 with divisor = the archive
    size; Mirjalili's MOALO/MODA/MSSA/MOMVO codes divide by 20)."""
    M = F.shape[1]
    lo = np.empty(M)
    hi = np.empty(M)
    for k in range(M):
        lo[k] = np.inf
        hi[k] = -np.inf
        for i in range(count):
            lo[k] = min(lo[k], F[i, k])
            hi[k] = max(hi[k], F[i, k])
    radius = np.empty(M)
    for k in range(M):
        radius[k] = (hi[k] - lo[k]) / divisor
    for i in range(count):
        n = 0
        for j in range(count):
            inside = True
            for k in range(M):
                if abs(F[j, k] - F[i, k]) > radius[k]:
                    inside = False
                    break
            if inside:
                n += 1
        ranks[i] = n


@njit(cache=True, inner=True)
def roulette(weights, count, rng):
    """Index drawn with probability weights[i] / Σ weights (Eq. 20) among the first count."""
    total = 0.0
    for i in range(count):
        total += weights[i]
    x = rand(rng) * total
    acc = 0.0
    for i in range(count):
        acc += weights[i]
        if x < acc:
            return i
    return count - 1


@njit(cache=True, inline="always")
def _same(a, b):
    for k in range(a.shape[0]):  # noqa: SIM110 (numba has no all() over a generator)
        if a[k] != b[k]:
            return False
    return True


@njit(cache=True, inner=True)
def _merge_nondominated(AX, AF, count, X, F):
    """Archive ← the non-dominated, duplicate-free members of archive ∪ population, in that
    order (what ``nondominated_mask`` of the union keeps), in O(N·K + N²) rather than
    O((N + K)²): a new point is first tested against the archive, which rejects most.
    Returns (new count, whether the archive changed)."""
    N = X.shape[0]
    cand = np.zeros(N, dtype=np.bool_)
    for i in range(N):
        ok = all_finite(F[i])  # points the budget did not evaluate are left out
        if ok:
            for a in range(count):
                if dominates(AF[a], F[i]) or _same(AF[a], F[i]):
                    ok = False
                    break
        cand[i] = ok
    for i in range(N):  # among the new points: dominated ones and later duplicates go
        if not cand[i]:
            continue
        for j in range(N):
            if j != i and cand[j] and (dominates(F[j], F[i]) or (j < i and _same(F[j], F[i]))):
                cand[i] = False
                break
    n_new = 0
    for i in range(N):
        if cand[i]:
            n_new += 1
    if n_new == 0:
        return count, False
    n = 0
    for a in range(count):  # archive members a survivor dominates go
        beaten = False
        for i in range(N):
            if cand[i] and dominates(F[i], AF[a]):
                beaten = True
                break
        if not beaten:
            if n != a:
                AX[n] = AX[a]
                AF[n] = AF[a]
            n += 1
    for i in range(N):
        if cand[i]:
            AX[n] = X[i]
            AF[n] = F[i]
            n += 1
    return n, True


@njit(cache=True)
def archive_update(AX, AF, count, X, F, capacity, rng, ranks, divisor=0.0):
    """Merge the population (X, F) into the archive (AX, AF) of ``count`` members.

    Steps (1)–(5) of the paper's archive: keep the non-dominated solutions of archive ∪
    population, drop duplicates, rank by congestion, remove crowded members by roulette while
    over capacity (ranks are not recomputed between removals, as in Mirjalili's MOALO/MSSA
    code), then rank again. AX, AF need capacity + N rows. Returns the new count; ``ranks``
    holds the congestion of each member. The congestion radius divides the objective ranges by
    ``divisor`` (default: the capacity, Eq. 19).
    """
    div = float(capacity) if divisor <= 0.0 else divisor
    n, changed = _merge_nondominated(AX, AF, count, X, F)
    if not changed:  # same members as after the last update: their ranks still hold
        return n
    congestion(AF, n, div, ranks)
    if n > capacity:
        alive = np.ones(n, dtype=np.bool_)
        w = ranks[:n].astype(np.float64)
        for _ in range(n - capacity):
            idx = roulette(w, n, rng)
            alive[idx] = False
            w[idx] = 0.0
        n = compact(AX, AF, alive, n)
        congestion(AF, n, div, ranks)
    return n


@njit(cache=True, inner=True)
def select_leader(count, ranks, rng):
    """An archive member drawn by roulette on 1 / congestion (less crowded, more likely)."""
    w = np.empty(count)
    for i in range(count):
        w[i] = 1.0 / ranks[i]
    return roulette(w, count, rng)
