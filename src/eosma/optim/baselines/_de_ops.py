"""Compiled pieces shared by the differential-evolution family (DE, CODE, MTDE, SASS,
L-SHADE), written once: distinct mutation indices, DE/rand/1 with binomial crossover, external
archives,
success-history parameter memories and the bound rule of the MTV codes.

Each function works on whole populations or one row at a time without allocating, so the
kernels can call them inside their per-individual loops.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.optim.rng import rand, randint, randn


# ---------------------------------------------------------------- index drawing
@njit(cache=True, inner=True)
def draw_distinct(rng, n, exclude, k, out):
    """k distinct indices of [0, n) into ``out[:k]``, none equal to ``exclude`` (< 0: none).

    Rejection sampling, as the DE codes do (Storn & Price's ``do … while`` loops); needs
    n − 1 ≥ k when ``exclude`` lies in [0, n).
    """
    for a in range(k):
        while True:
            r = randint(rng, n)
            if r == exclude:
                continue
            dup = False
            for b in range(a):
                if out[b] == r:
                    dup = True
                    break
            if not dup:
                break
        out[a] = r


@njit(cache=True, inner=True)
def index_excluding(rng, n, a, b, c):
    """One index of [0, n) different from a, b and c (pass −1 for an unused one)."""
    while True:
        r = randint(rng, n)
        if r != a and r != b and r != c:
            return r


@njit(cache=True, inner=True)
def shuffle(rng, p, n):
    """Fisher–Yates shuffle of ``p[:n]`` in place."""
    for i in range(n - 1, 0, -1):
        j = randint(rng, i + 1)
        p[i], p[j] = p[j], p[i]


@njit(cache=True, inner=True)
def derangement(rng, p, n):
    """A random permutation of 0 … n−1 without fixed points into ``p[:n]`` (redrawn until it
    has none, as the ``randperm`` loop of the L-SHADE family codes does). Needs n ≥ 2."""
    while True:
        for i in range(n):
            p[i] = i
        shuffle(rng, p, n)
        ok = True
        for i in range(n):
            if p[i] == i:
                ok = False
                break
        if ok:
            return


@njit(cache=True, inner=True)
def shuffle_rows(rng, X, n):
    """Random permutation of the rows ``X[:n]`` in place."""
    D = X.shape[1]
    for i in range(n - 1, 0, -1):
        j = randint(rng, i + 1)
        if j != i:
            for d in range(D):
                X[i, d], X[j, d] = X[j, d], X[i, d]


# ---------------------------------------------------------------- DE/rand/1/bin
@njit(cache=True, inner=True)
def rand1_bin(rng, X, F, cr, U, idx):
    """Storn & Price's DE/rand/1/bin trial vectors of every row of X into U.

    Mutant v = x_r1 + F·(x_r2 − x_r3) with r1, r2, r3 distinct and ≠ i; binomial crossover
    takes v_j where rand ≤ Cr or j = j_rand (one coordinate always from the mutant).
    ``idx`` is an int buffer of length ≥ 3. Needs at least 4 rows.
    """
    N, D = X.shape
    for i in range(N):
        draw_distinct(rng, N, i, 3, idx)
        r1, r2, r3 = idx[0], idx[1], idx[2]
        jrand = randint(rng, D)
        for j in range(D):
            if j == jrand or rand(rng) <= cr:
                U[i, j] = X[r1, j] + F * (X[r2, j] - X[r3, j])
            else:
                U[i, j] = X[i, j]


# ---------------------------------------------------------------- archives
@njit(cache=True, inner=True)
def archive_update(rng, A, n_arch, cap, X, mask):
    """JADE's external archive: append the rows ``X[i]`` with ``mask[i]``, then, past ``cap``
    members, keep a random subset of ``cap`` (Zhang & Sanderson's ``updateArchive``, which the
    MATLAB ports of the SHADE family and SASS use; L-SHADE's C++ code: :func:`archive_insert`).

    ``A`` needs room for ``cap`` plus the rows added. Returns the new member count.
    """
    D = X.shape[1]
    for i in range(mask.shape[0]):
        if mask[i]:
            for d in range(D):
                A[n_arch, d] = X[i, d]
            n_arch += 1
    return archive_trim(rng, A, n_arch, cap)


@njit(cache=True, inner=True)
def archive_insert(rng, A, n_arch, cap, X, mask):
    """SHADE / L-SHADE external archive (Tanabe & Fukunaga's C++ code): each row ``X[i]`` with
    ``mask[i]`` enters; once ``cap`` members are held it overwrites a random one ("randomly
    selected elements are deleted to make space for the newly inserted elements"). Returns
    the new member count (``A`` needs ``cap`` rows; nothing enters when ``cap`` is 0)."""
    if cap <= 0:
        return 0
    D = X.shape[1]
    for i in range(mask.shape[0]):
        if mask[i]:
            if n_arch < cap:
                k = n_arch
                n_arch += 1
            else:
                k = randint(rng, cap)
            for d in range(D):
                A[k, d] = X[i, d]
    return n_arch


@njit(cache=True, inner=True)
def archive_trim(rng, A, n_arch, cap):
    """Keep a uniformly random subset of ``cap`` of the ``n_arch`` rows (partial Fisher–Yates,
    survivors first). Returns the new member count."""
    if n_arch <= cap:
        return n_arch
    D = A.shape[1]
    for k in range(cap):
        r = k + randint(rng, n_arch - k)
        if r != k:
            for d in range(D):
                A[k, d], A[r, d] = A[r, d], A[k, d]
    return cap


@njit(cache=True, inner=True)
def fifo_archive_update(A, n_arch, head, X, mask):
    """A life-time archive of ``A.shape[0]`` rows that forgets its oldest members first: append
    the rows ``X[i]`` with ``mask[i]``; once full, each new row replaces the oldest one (a ring
    buffer whose oldest row sits at ``head``). Returns (count, head)."""
    cap = A.shape[0]
    D = X.shape[1]
    for i in range(mask.shape[0]):
        if not mask[i]:
            continue
        if n_arch < cap:
            k = n_arch
            n_arch += 1
        else:
            k = head
            head = (head + 1) % cap
        for d in range(D):
            A[k, d] = X[i, d]
    return n_arch, head


# ---------------------------------------------------------------- success-history memories
@njit(cache=True, inner=True)
def cauchy_positive(rng, mu, scale):
    """JADE / SHADE scale factor: Cauchy(mu, scale) drawn again while ≤ 0, truncated to 1."""
    if mu != mu:  # NaN location: never loop forever
        mu = 0.5
    while True:
        v = mu + scale * np.tan(np.pi * (rand(rng) - 0.5))
        if v > 0.0:
            return v if v < 1.0 else 1.0


@njit(cache=True, inner=True)
def normal_clipped(rng, mu, sd):
    """N(mu, sd) clipped to [0, 1] (the SHADE crossover-rate rule)."""
    v = mu + sd * randn(rng)
    if v < 0.0:
        return 0.0
    if v > 1.0:
        return 1.0
    return v


@njit(cache=True, inner=True)
def weighted_lehmer_mean(values, weights, n):
    """Σ w·v² / Σ w·v over the first n entries (SHADE's memory update, weights = fitness
    improvements). NaN when undefined, so that callers keep the old memory value."""
    num = 0.0
    den = 0.0
    for k in range(n):
        w = weights[k]
        if not np.isfinite(w):  # an improvement from +inf: count it as the largest finite one
            w = 1e300
        num += w * values[k] * values[k]
        den += w * values[k]
    if den == 0.0 or not np.isfinite(num) or not np.isfinite(den):
        return np.nan
    return num / den


# ---------------------------------------------------------------- bounds
@njit(cache=True, inner=True)
def reinit_near_bounds(X, lb, ub, rng):
    """The bound rule of the MTV codes (Nadimi-Shahraki et al.'s ``boundConstraint2(vi, lu)``):
    a coordinate below lb is redrawn in [lb, lb + ¼(ub − lb)), one above ub in
    (ub − ¼(ub − lb), ub]; NaN is redrawn near the lower bound."""
    N, D = X.shape
    for i in range(N):
        for j in range(D):
            v = X[i, j]
            w = 0.25 * (ub[j] - lb[j])
            if v > ub[j]:
                X[i, j] = ub[j] - w * rand(rng)
            elif v < lb[j] or v != v:
                X[i, j] = lb[j] + w * rand(rng)
