"""Compiled pieces of the SHADE family (L-SHADE, SASS), written once.

Tanabe R., Fukunaga A. "Success-history based parameter adaptation for differential
evolution", IEEE CEC 2013, 71–78 (SHADE), and "Improving the search performance of SHADE
using linear population size reduction", IEEE CEC 2014, 1658–1665 (L-SHADE):

* success-history memories M_a, M_b of H slots: individual i takes a random slot k and
  a_i = Cauchy(M_a[k], 0.1) redrawn while ≤ 0, truncated to 1; b_i = N(M_b[k], 0.1) clipped
  to [0, 1], or 0 while M_b[k] holds the terminal value ⊥ (stored as −1);
* after a generation with successes S (trials strictly better than their parents), the slot
  at a cyclic pointer takes the weighted Lehmer means
  mean_WL(S) = Σ w_k s_k² / Σ w_k s_k, w_k = Δf_k / Σ Δf (Δf_k = |f(u_k) − f(x_k)|); M_b
  becomes ⊥ when max S_b = 0 or it already is ⊥; the pointer advances only then;
* linear population size reduction (LPSR): after each generation the population shrinks to
  N_{G+1} = round(N_min·r + N_init·(1 − r)), r = NFE / MAX_NFE, by removing its worst
  members (the MATLAB code's repeated removal of the last of the sorted worst: the survivors
  are the first N_{G+1} of a stable ascending sort, in their old order).

For SHADE's (F, CR) a is F and b is CR; SASS adapts its (c, rd) the same way.
"""

from __future__ import annotations

import math

import numpy as np

from eosma._jit import njit
from eosma._loops import stable_argsort
from eosma.optim.baselines._de_ops import cauchy_positive, normal_clipped, weighted_lehmer_mean
from eosma.optim.rng import randint

TERMINAL = -1.0  # ⊥ of an M_CR slot


@njit(cache=True, inner=True)
def round_half_up(x):
    """round(x) for x ≥ 0 as C's and MATLAB's round do (halves away from zero)."""
    return int(np.floor(x + 0.5))


@njit(cache=True, inner=True)
def sample_memory(rng, mem_a, mem_b, a, b, n):
    """a[:n], b[:n] from random slots of the memories (the module text); per individual the
    slot, then a (Cauchy), then b (normal)."""
    H = mem_a.shape[0]
    for i in range(n):
        k = randint(rng, H)
        a[i] = cauchy_positive(rng, mem_a[k], 0.1)
        b[i] = 0.0 if mem_b[k] == TERMINAL else normal_clipped(rng, mem_b[k], 0.1)


@njit(cache=True, inner=True)
def record_successes(f, fu, a, b, n, improved, good_a, good_b, good_w):
    """improved[i] = fu[i] < f[i] for i < n; the a, b and improvements f − fu of those into
    good_a, good_b, good_w. Returns their count."""
    n_good = 0
    for i in range(n):
        improved[i] = fu[i] < f[i]
        if improved[i]:
            good_a[n_good] = a[i]
            good_b[n_good] = b[i]
            good_w[n_good] = f[i] - fu[i]
            n_good += 1
    return n_good


@njit(cache=True, inner=True)
def update_memories(mem_a, mem_b, pos, good_a, good_b, good_w, n_good):
    """The memory update of the module text at slot ``pos``; returns the next pointer (``pos``
    unchanged without successes). A mean that is undefined (NaN) keeps the old value."""
    if n_good == 0:
        return pos
    ma = weighted_lehmer_mean(good_a, good_w, n_good)
    if np.isfinite(ma):
        mem_a[pos] = ma
    max_b = 0.0
    for k in range(n_good):
        max_b = max(max_b, good_b[k])
    if max_b == 0.0 or mem_b[pos] == TERMINAL:
        mem_b[pos] = TERMINAL
    else:
        mb = weighted_lehmer_mean(good_b, good_w, n_good)
        if np.isfinite(mb):
            mem_b[pos] = mb
    return (pos + 1) % mem_a.shape[0]


@njit(cache=True, inner=True)
def pbest_count(p, n):
    """How many of the best are p-best candidates: max(round(p·n), 2), at most n."""
    return min(max(round_half_up(p * n), 2), n)


@njit(cache=True, inner=True)
def lpsr_size(n_init, n_min, ratio):
    """LPSR's planned size round(N_min·r + N_init·(1 − r)), at least N_min (r ∈ [0, 1])."""
    return max(round_half_up(n_min * ratio + n_init * (1.0 - ratio)), n_min)


@njit(cache=True)
def log_mean(n_init, n_min):
    """(N_init − N_min) / ln(N_init / N_min), the evaluations per generation of a run whose
    LPSR, linear in evaluations, goes from N_init to N_min (N_init when they are equal)."""
    if n_init <= n_min:
        return float(n_init)
    return (n_init - n_min) / math.log(n_init / n_min)


@njit(cache=True, inner=True)
def shrink_population(f, X, keep, n, plan):
    """Keep the ``plan`` best of the first n rows of X (f their fitness; ties: the earlier row),
    moved to the front in their old order; ``keep[:n]`` tells which rows stayed, for other
    per-row arrays (:func:`compact_rows`)."""
    order = stable_argsort(f[:n])
    for a in range(n):
        keep[order[a]] = a < plan
    m = 0
    for i in range(n):
        if keep[i]:
            f[m] = f[i]
            m += 1
    compact_rows(X, keep, n)


@njit(cache=True, inner=True)
def compact_rows(X, keep, n):
    """Move the rows i < n with keep[i] to the front of X, in order."""
    m = 0
    for i in range(n):
        if keep[i]:
            if m != i:
                for j in range(X.shape[1]):
                    X[m, j] = X[i, j]
            m += 1
