"""Fidelity of MOALO (Mirjalili et al. 2017) to its source: each test checks an equation by hand,
or a behaviour that follows from the source's equations (and its authors' code) and would break
if one of them were implemented otherwise."""

import numpy as np
import pytest

from eosma.objectives import Problem
from eosma.optim import minimize_multi
from eosma.optim.baselines.moalo import shrink_ratio, walk_state, walk_tables
from eosma.optim.rng import next_u64
from tests.optim.fidelity.common import state, zdt


def test_moalo_walk_matches_bit_by_bit_simulation():
    """Eq. 2.1: the ±1 walk read eight steps at a time through the byte table equals the
    walk rebuilt step by step from the same random words (value after s steps, min, max)."""
    net, lo, hi = walk_tables()
    for T, s in [(1, 0), (7, 3), (8, 8), (100, 0), (100, 37), (1000, 999), (203, 200)]:
        st = state(T + s)
        replay = st.copy()
        xs, mn, mx = walk_state(st, T, s, net, lo, hi)
        words = [int(next_u64(replay)) for _ in range((T + 63) // 64)]
        steps = [1 if (words[k // 64] >> (k % 64)) & 1 else -1 for k in range(T)]
        walk = np.concatenate([[0], np.cumsum(steps)])
        assert (xs, mn, mx) == (walk[s], walk.min(), walk.max())
        np.testing.assert_array_equal(st, replay)  # the same words were used


def test_moalo_shrink_ratio_by_hand():
    """Random_walk_around_antlion.m: I = 1 + 10^w·t/T once t passes 0.1T, 0.5T, 0.75T, 0.9T,
    0.95T (w = 2 … 6), else 1."""
    T = 1000
    for t, want in [(100, 1.0), (101, 1 + 100 * 0.101), (500, 1 + 100 * 0.5),
                    (501, 1 + 1e3 * 0.501), (751, 1 + 1e4 * 0.751), (901, 1 + 1e5 * 0.901),
                    (951, 1 + 1e6 * 0.951), (1000, 1 + 1e6)]:
        assert shrink_ratio(t, T) == pytest.approx(want)


def test_moalo_ants_stay_within_the_shrinking_trap():
    """Eq. 2.8-2.13: with a one-point Pareto front the archive holds the best point A, antlion
    and elite are A, and each ant is the mean of two walks in [A ± lb/I, A ± ub/I]: every ant of
    iteration t lies within max(|lb|, |ub|)/I(t−1) of A in every coordinate, and the walks
    fill that box (some ant beyond a fifth of it)."""
    seen = []

    def f(X):
        seen.append(X.copy())
        r = np.sum((X - 0.3) ** 2, axis=1)
        return np.column_stack([r, r + 1.0])

    problem = Problem.from_callable(f, -np.ones(4), np.ones(4), n_obj=2)
    T = 60
    minimize_multi(problem, "MOALO", seed=4, pop_size=30, max_iter=T)
    best = seen[0][np.argmin(np.sum((seen[0] - 0.3) ** 2, axis=1))]
    for t in range(2, T + 1):
        ants = seen[t - 1]
        dev = np.abs(ants - best).max()
        bound = 1.0 / shrink_ratio(t - 1, T)
        assert dev <= bound * (1 + 1e-9)
        assert dev > 0.2 * bound
        prev = np.vstack([best, ants])
        best = prev[np.argmin(np.sum((prev - 0.3) ** 2, axis=1))]


def test_moalo_evaluates_once_per_iteration():
    """MALO.m evaluates the ants at the start of each iteration, with no separate initial
    evaluation: N points per iteration, N·T in all."""
    problem, seen = zdt(1)
    res = minimize_multi(problem, "MOALO", seed=0, pop_size=25, max_iter=12)
    assert [len(b) for b in seen] == [25] * 12 and res.nfev == 300 and res.nit == 12
