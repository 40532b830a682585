"""A fast in-kernel random stream: xoshiro256++ (Blackman & Vigna 2019), seeded from a
``numpy.random.Generator``.

Inside numba, a NumPy Generator draw costs about 6 ns (an indirect call per number); this
generator costs about 1 ns, and a solve draws half a million numbers. Its functions are small
kernels that LLVM inlines where they are called; numba's own inlining (``inline="always"``) ran
no faster (the paper's scenario 2: 52.6–53.4 ms a run either way) and made a first EOSMA
compile about 2 s of CPU longer (a first ``eosma demo`` compiled in 10.3 s of CPU against 12.3,
medians of three alternated runs; issue 11). Every kernel gets its state from the run's
Generator (:func:`stream_state`), so one seed still fixes everything, and the same seed gives
the same numbers in any process. Public: a kernel of your own (docs/extending.md) draws from it
too.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit, uint64

_TO_UNIT = 1.0 / 9007199254740992.0  # 2**-53


def stream_state(rng: np.random.Generator) -> np.ndarray:
    """Four 64-bit words of xoshiro256++ state drawn from ``rng`` (never all zero)."""
    state = rng.integers(0, np.iinfo(np.uint64).max, size=4, dtype=np.uint64, endpoint=True)
    if not state.any():
        state[0] = np.uint64(0x9E3779B97F4A7C15)
    return state


@njit(cache=True, inner=True)
def next_u64(st):
    # the two rotations are written out: a helper called with the constants 23 and 45 would be
    # compiled twice, once per literal (0.1 s of a first compile; issue 11)
    s0, s1, s2, s3 = st[0], st[1], st[2], st[3]
    x = s0 + s3
    result = ((x << uint64(23)) | (x >> uint64(41))) + s0
    t = s1 << uint64(17)
    s2 ^= s0
    s3 ^= s1
    s1 ^= s2
    s0 ^= s3
    s2 ^= t
    s3 = (s3 << uint64(45)) | (s3 >> uint64(19))
    st[0], st[1], st[2], st[3] = s0, s1, s2, s3
    return result


@njit(cache=True, inner=True)
def rand(st):
    """Uniform in [0, 1)."""
    return float(next_u64(st) >> uint64(11)) * _TO_UNIT


@njit(cache=True, inner=True)
def uniform(st, lo, hi):
    """Uniform in [lo, hi)."""
    return lo + (hi - lo) * rand(st)


@njit(cache=True, inner=True)
def randint(st, n):
    """Uniform integer in [0, n) (n < 2**53)."""
    k = int(rand(st) * n)
    return k if k < n else n - 1


@njit(cache=True, inner=True)
def randn(st):
    """Standard normal (Marsaglia's polar method)."""
    while True:
        u = 2.0 * rand(st) - 1.0
        v = 2.0 * rand(st) - 1.0
        s = u * u + v * v
        if 0.0 < s < 1.0:
            return u * np.sqrt(-2.0 * np.log(s) / s)


@njit(cache=True, inner=True)
def permutation(st, n):
    """A random permutation of 0 … n−1 (Fisher–Yates)."""
    p = np.arange(n)
    for i in range(n - 1, 0, -1):
        j = randint(st, i + 1)
        p[i], p[j] = p[j], p[i]
    return p
