"""What an IK solve starts from, checked: the seed's root words, the robot's named
configurations, and the joint vectors ``x0``, ``q_ref`` and ``q0``, refused (with what to do)
when a value lies more than a full turn outside its joint's limits, as degrees given for
radians do; a start slightly outside the limits is clipped by the solver."""

from __future__ import annotations

import os
from functools import lru_cache

import numpy as np

from eosma.checks import real_array
from eosma.kinematics import Chain

FULL_TURN = 2 * np.pi  # a joint value this far past its limits is a unit mistake
_MASK64 = (1 << 64) - 1


def root_words(seed) -> tuple[np.ndarray, int | None]:
    """The four 64-bit root words of ``seed`` (an int ≥ 0, a SeedSequence, a Generator or
    None for fresh entropy) and the int to report (the drawn one when ``seed`` is None)."""
    if type(seed) is int and 0 <= seed <= _MASK64:  # the common case: one word
        return np.array([seed, 0, 0, 0], dtype=np.uint64), seed
    if seed is None:
        seed = int.from_bytes(os.urandom(8), "little")  # (secrets would cost 3 ms of import)
    if isinstance(seed, np.random.SeedSequence):
        return seed.generate_state(4, np.uint64), None
    if isinstance(seed, np.random.Generator):
        return seed.integers(0, _MASK64, size=4, dtype=np.uint64, endpoint=True), None
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer):
        raise TypeError(f"seed must be a non-negative integer, a SeedSequence or a Generator, "
                        f"got {seed!r}")
    value = int(seed)
    if value < 0:
        raise ValueError(f"seed must be a non-negative integer, got {value}")
    words = [0, 0, 0, 0]
    k = 0
    while True:  # fold the integer's 64-bit words into four
        words[k % 4] ^= (value >> (64 * k)) & _MASK64
        k += 1
        if value >> (64 * k) == 0:
            break
    return np.array(words, dtype=np.uint64), value


@lru_cache(maxsize=64)
def named(chain: Chain) -> np.ndarray:
    """The robot's named configurations (C, n), clipped into its limits."""
    values = list(chain.named_configurations.values())
    if not values:
        return np.zeros((0, chain.dof))
    return np.ascontiguousarray(np.clip(np.array(values, dtype=float), chain.lower, chain.upper))


def check_turns(chain: Chain, q: np.ndarray, name: str) -> None:
    """A ValueError when a joint value of ``q`` ((n,) or (P, n), rad) lies more than a full
    turn outside its joint's limits (degrees passed as radians, or junk), naming the row, the
    joint (from 1), the value and the limits. NaN passes (the caller's check names it)."""
    rows = q.reshape(-1, chain.dof)
    if rows.shape[0] == 1 and all(  # one vector: Python floats beat NumPy's calls here
            not (v < lo - FULL_TURN or v > hi + FULL_TURN) for v, lo, hi
            in zip(rows[0].tolist(), chain.lower.tolist(), chain.upper.tolist(), strict=True)):
        return
    wild = (rows < chain.lower - FULL_TURN) | (rows > chain.upper + FULL_TURN)  # NaN: False
    if not wild.any():
        return
    i, j = (int(k) for k in np.argwhere(wild)[0])
    where = f"{name} row {i}" if q.ndim > 1 else name
    raise ValueError(f"{where}: joint {j + 1} = {rows[i, j]:.4g} rad is more than a full turn "
                     f"outside its limits [{chain.lower[j]:.4g}, {chain.upper[j]:.4g}]; give "
                     "radians (np.deg2rad for degrees)")


def joint_rows(chain: Chain, q, name: str, count: int | None = None) -> np.ndarray:
    """``q`` as (1, n) (one joint vector) or, for a batch of ``count``, (count, n); an empty
    (0, n) for None. A TypeError for anything but real numbers, a clear ValueError for a wrong
    shape, NaN, inf or a value more than a full turn outside its limits (:func:`check_turns`)."""
    n = chain.dof
    if q is None:
        return _no_rows(n)
    arr = np.array(real_array(q, name), order="C", ndmin=1)
    shapes = f"({n},)" if count is None else f"({n},) or ({count}, {n})"
    if arr.shape == (n,):
        check_turns(chain, arr, name)
        return arr.reshape(1, n)
    if count is None or arr.shape != (count, n):
        raise ValueError(f"{name} must have shape {shapes} for {chain.name}, got {arr.shape}")
    check_turns(chain, arr, name)
    return arr


@lru_cache(maxsize=64)
def _no_rows(n: int) -> np.ndarray:
    """The (0, n) rows of an absent x0 or q_ref (shared: nothing can be written into them)."""
    return np.zeros((0, n))
