"""The adaptive hypercube grid of MOPSO (Coello Coello, Pulido, Lechuga 2004, IEEE TEC 8(3),
Section III-B), written once for MOPSO and MOGWO, compiled.

The objective space of the archive is divided per objective by ``n_edges`` boundaries placed by
``linspace(min − α·(max − min), max + α·(max − min), n_edges)`` (α the inflation rate); below
the first and above the last boundary lie two open cells, so each objective has
``n_edges + 1`` cells. A member's sub-index in objective k is the number of boundaries ≤ its
value (MATLAB's ``find(c < Upper, 1, 'first')`` minus one, with ``Upper = [edges, +inf]``); its
cell is the mixed-radix number of its sub-indices, first objective most significant.

The two codes the comparison algorithms come from place the boundaries differently:

* Yarpiz MOPSO (Kalami Heris 2015, ``CreateGrid.m``): ``n_edges = nGrid + 1``, so nGrid inner
  cells;
* Kalami Heris's 2011 MOPSO code that Mirjalili's MOGWO is built on (``CreateHypercubes.m``):
  ``n_edges = nGrid − 1``, so nGrid − 2 inner cells.

Selection works on the occupied cells (sorted, as MATLAB's ``unique``): a cell is drawn by
roulette on a weight of its occupancy n, then one of its members uniformly:

* ``power = False`` (Yarpiz MOPSO): leader weight exp(−β·n), deletion weight exp(γ·n);
* ``power = True`` (MOGWO's ``SelectLeader.m`` / ``DeleteFromRep.m``): n^(−β) and n^γ.

A leader is drawn with ``pressure = β``, a member to delete with ``pressure = −γ``: the weight is
exp(−pressure·n) or n^(−pressure). Exponential weights are computed after subtracting the
largest exponent, which leaves the probabilities unchanged and cannot overflow.

The archive these algorithms keep is merged by :func:`merge_nondominated` (archive ∪ new points,
dominated and duplicate objective vectors dropped) and truncated by :func:`grid_delete`, which
removes one member at a time and recounts the occupancy after each removal, as both codes do.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.optim.pareto import all_finite, compact, nondominated_mask, roulette
from eosma.optim.rng import randint


@njit(cache=True, inner=True)
def grid_create(F, count, n_edges, alpha):
    """Boundaries (M, n_edges) of the grid over the first ``count`` rows of F, inflated by α."""
    M = F.shape[1]
    edges = np.empty((M, n_edges))
    for k in range(M):
        lo = np.inf
        hi = -np.inf
        for i in range(count):
            lo = min(lo, F[i, k])
            hi = max(hi, F[i, k])
        d = alpha * (hi - lo)
        lo -= d
        hi += d
        for e in range(n_edges):
            if n_edges == 1:
                edges[k, e] = hi
            else:  # MATLAB linspace: lo + e·(hi − lo)/(n − 1), last point exactly hi
                edges[k, e] = hi if e == n_edges - 1 else lo + e * (hi - lo) / (n_edges - 1)
    return edges


@njit(cache=True, inner=True)
def grid_subindex(value, edges_k):
    """Cell of ``value`` along one objective: the number of boundaries ≤ value (0 … n_edges)."""
    s = 0
    for e in range(edges_k.shape[0]):
        if value >= edges_k[e]:
            s = e + 1
        else:
            break
    return s


@njit(cache=True, inner=True)
def grid_index(F, count, edges, idx):
    """Cell number of each of the first ``count`` rows of F into ``idx`` (int64)."""
    M, n_edges = edges.shape
    base = n_edges + 1
    for i in range(count):
        c = 0
        for k in range(M):
            c = c * base + grid_subindex(F[i, k], edges[k])
        idx[i] = c


@njit(cache=True, inner=True)
def occupied_cells(idx, count, active):
    """Sorted occupied cells among the active members and their member counts."""
    vals = np.empty(count, dtype=np.int64)
    n = 0
    for i in range(count):
        if active[i]:
            vals[n] = idx[i]
            n += 1
    vals = np.sort(vals[:n])
    cells = np.empty(n, dtype=np.int64)
    counts = np.zeros(n, dtype=np.int64)
    m = 0
    for i in range(n):
        if m == 0 or vals[i] != cells[m - 1]:
            cells[m] = vals[i]
            m += 1
        counts[m - 1] += 1
    return cells[:m], counts[:m]


@njit(cache=True, inner=True)
def cell_weights(counts, pressure, power):
    """Unnormalised roulette weights of cells of occupancy ``counts``: exp(−pressure·n), or
    n^(−pressure) with ``power``."""
    m = counts.shape[0]
    w = np.empty(m)
    if power:
        for c in range(m):
            w[c] = float(counts[c]) ** (-pressure)
        return w
    top = -np.inf
    for c in range(m):
        top = max(top, -pressure * counts[c])
    for c in range(m):
        w[c] = np.exp(-pressure * counts[c] - top)
    return w


@njit(cache=True, inner=True)
def member_probabilities(idx, count, active, pressure, power):
    """Probability that :func:`grid_select` returns each member (0 for inactive ones)."""
    cells, counts = occupied_cells(idx, count, active)
    w = cell_weights(counts, pressure, power)
    total = w.sum()
    p = np.zeros(count)
    for i in range(count):
        if active[i]:
            for c in range(cells.shape[0]):
                if cells[c] == idx[i]:
                    p[i] = w[c] / total / counts[c]
                    break
    return p


@njit(cache=True, inner=True)
def grid_select(idx, count, active, pressure, power, rng):
    """A member drawn by roulette over the occupied cells of the active members (weights of
    :func:`cell_weights`), then uniformly inside the cell. Returns its row."""
    cells, counts = occupied_cells(idx, count, active)
    w = cell_weights(counts, pressure, power)
    cell = cells[roulette(w, cells.shape[0], rng)]
    n = 0
    for i in range(count):
        if active[i] and idx[i] == cell:
            n += 1
    pick = randint(rng, n)
    for i in range(count):
        if active[i] and idx[i] == cell:
            if pick == 0:
                return i
            pick -= 1
    return -1


@njit(cache=True, inner=True)
def grid_delete(AX, AF, idx, count, n_remove, gamma, power, rng):
    """Remove ``n_remove`` members one at a time, each drawn by :func:`grid_select` with
    pressure −γ on the occupancy left by the previous removals; compacts AX, AF, idx in place
    (order kept) and returns the new count. The grid is not rebuilt in between."""
    active = np.ones(count, dtype=np.bool_)
    for _ in range(n_remove):
        i = grid_select(idx, count, active, -gamma, power, rng)
        active[i] = False
    m = 0
    for i in range(count):
        if active[i]:
            if m != i:
                AX[m] = AX[i]
                AF[m] = AF[i]
                idx[m] = idx[i]
            m += 1
    return m


@njit(cache=True, inner=True)
def merge_nondominated(AX, AF, count, X, F):
    """Append the evaluated (finite) rows of (X, F) to the archive's ``count`` members and keep
    the non-dominated, duplicate-free ones (first of identical objective vectors), order kept.
    AX, AF need count + N rows. Returns the new count (it may exceed the capacity)."""
    N = F.shape[0]
    total = count
    for i in range(N):
        if not all_finite(F[i]):
            continue
        AX[total] = X[i]
        AF[total] = F[i]
        total += 1
    return compact(AX, AF, nondominated_mask(AF[:total]), total)
