"""Plain-loop forms of the NumPy array idioms that the kernels need.

numba compiles a slice assignment (``a[:] = b``), an array expression reduced by ``np.sum``
or ``np.argsort(kind="mergesort")`` through generic library code: each such site costs about
0.3 s of compile time, and the first one in a process about 2 s more (its shape-error message
machinery). These loops compile in a few milliseconds and give the same bits: the same
element-wise operations in the same order, and for :func:`stable_argsort` the same
permutation as a stable sort.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit


@njit(cache=True, inline="always")
def copy_vec(dst, src):
    """dst[:] = src for 1-D arrays of one length."""
    for j in range(dst.shape[0]):
        dst[j] = src[j]


@njit(cache=True, inline="always")
def copy_mat(dst, src):
    """dst[:, :] = src for 2-D arrays of one shape."""
    for i in range(dst.shape[0]):
        for j in range(dst.shape[1]):
            dst[i, j] = src[i, j]


@njit(cache=True, inline="always")
def fill_vec(dst, value):
    """dst[:] = value."""
    for j in range(dst.shape[0]):
        dst[j] = value


@njit(cache=True, inline="always")
def clip_vec(x, lb, ub):
    """x[:] = min(max(x, lb), ub), in place."""
    for j in range(x.shape[0]):
        x[j] = min(max(x[j], lb[j]), ub[j])


@njit(cache=True, inline="always")
def distance(a, b):
    """‖a − b‖₂, summed in index order."""
    s = 0.0
    for j in range(a.shape[0]):
        d = a[j] - b[j]
        s += d * d
    return np.sqrt(s)


@njit(cache=True, inline="always")
def _before(a, b):
    """a sorts before b: ascending, NaN last (NumPy's order)."""
    return a < b or (b != b and a == a)


@njit(cache=True, inner=True)
def stable_argsort(f):
    """The indices that sort f ascending, equal values in index order: NumPy's
    ``argsort(kind="mergesort")``. A bottom-up merge sort, O(N log N), with one merge loop
    per pair of runs (a third less compile time than a loop per run and one for the rest)."""
    n = f.shape[0]
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        order[i] = i
    buf = np.empty(n, dtype=np.int64)
    width = 1
    while width < n:
        for lo in range(0, n, 2 * width):
            mid = lo + width if lo + width < n else n
            hi = lo + 2 * width if lo + 2 * width < n else n
            i, j = lo, mid
            for k in range(lo, hi):  # take the right only when it strictly sorts first
                if j < hi and (i == mid or _before(f[order[j]], f[order[i]])):
                    buf[k] = order[j]
                    j += 1
                else:
                    buf[k] = order[i]
                    i += 1
        for k in range(n):
            order[k] = buf[k]
        width *= 2
    return order
