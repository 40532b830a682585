"""Small dense solves for the goal kernels: Cholesky of a k×k symmetric positive matrix in
place, and the solve with its factor (k ≤ 6 for manipulability, n for the normal equations of
the goal solver)."""

from __future__ import annotations

import numpy as np

from eosma._jit import njit


@njit(cache=True, error_model="numpy", inner=True)
def cholesky(A, k):
    """The lower Cholesky factor of A[:k, :k], in place; False when it is not positive
    definite."""
    for j in range(k):
        s = A[j, j]
        for m in range(j):
            s -= A[j, m] * A[j, m]
        if not s > 0.0:
            return False
        d = np.sqrt(s)
        A[j, j] = d
        for i in range(j + 1, k):
            t = A[i, j]
            for m in range(j):
                t -= A[i, m] * A[j, m]
            A[i, j] = t / d
    return True


@njit(cache=True, error_model="numpy", inner=True)
def cholesky_solve(L, k, b):
    """b = (L·Lᵀ)⁻¹·b in place, L from :func:`cholesky`."""
    for i in range(k):
        t = b[i]
        for m in range(i):
            t -= L[i, m] * b[m]
        b[i] = t / L[i, i]
    for i in range(k - 1, -1, -1):
        t = b[i]
        for m in range(i + 1, k):
            t -= L[m, i] * b[m]
        b[i] = t / L[i, i]
