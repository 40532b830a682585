"""Small compiled helpers shared by the SMA, EO, MRFO, MPA, PFA and FPA kernels.

Everything here draws from the kernel's xoshiro state and allocates nothing, so that the
kernels can call it inside their per-individual loops.
"""

from __future__ import annotations

import math

import numpy as np

from eosma._jit import njit
from eosma.optim.rng import randint, randn


@njit(cache=True, inner=True)
def mantegna_sigma(beta):
    """σ_u of Mantegna's algorithm for a Lévy step of index ``beta`` (as ``ops.levy_flight``)."""
    num = math.gamma(1.0 + beta) * math.sin(math.pi * beta / 2.0)
    den = math.gamma((1.0 + beta) / 2.0) * beta * 2.0 ** ((beta - 1.0) / 2.0)
    return (num / den) ** (1.0 / beta)


@njit(cache=True, inner=True)
def levy_scalar(rng, beta, sigma):
    """One Lévy-distributed number u / |v|^(1/β), u ~ N(0, σ²), v ~ N(0, 1) (Mantegna)."""
    u = randn(rng) * sigma
    v = randn(rng)
    return u / abs(v) ** (1.0 / beta)


@njit(cache=True, inner=True)
def permute_into(rng, p):
    """Fill the int array ``p`` with a random permutation of 0 … len(p)−1 (Fisher–Yates)."""
    n = p.shape[0]
    for k in range(n):
        p[k] = k
    for k in range(n - 1, 0, -1):
        j = randint(rng, k + 1)
        p[k], p[j] = p[j], p[k]


@njit(cache=True, inner=True)
def first_min(f, n):
    """Index of the first smallest of f[:n] (MATLAB's ``min``); −1 when none is below +inf."""
    b = -1
    fb = np.inf
    for i in range(n):
        if f[i] < fb:
            fb = f[i]
            b = i
    return b
