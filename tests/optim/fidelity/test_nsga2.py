"""Fidelity of NSGA-II's operators (Deb et al. 2002): sorting, crowding, SBX, polynomial mutation
to its source: each test checks an equation by hand, or a behaviour that follows from the
source's equations (and its authors' code) and would break if one of them were implemented
otherwise."""

import numpy as np
import pytest

from eosma.optim.baselines._nds import (
    crowding_by_front,
    crowding_distance,
    fast_nondominated_sort,
    first_front,
)
from eosma.optim.baselines._sbx import polynomial_mutation, sbx
from eosma.optim.baselines.nsga2 import _survive
from tests.optim.fidelity.common import state

ETA = 20.0




def _ks(samples, cdf):
    """Kolmogorov–Smirnov distance of samples to a CDF."""
    x = np.sort(samples)
    n = len(x)
    c = cdf(x)
    return max(np.max(np.arange(1, n + 1) / n - c), np.max(c - np.arange(n) / n))


def _sbx_many(p1v, p2v, lo, hi, D=400_000, pc=1.0, seed=1):
    p1, p2 = np.full(D, p1v), np.full(D, p2v)
    lb, ub = np.full(D, lo), np.full(D, hi)
    c1, c2 = np.empty(D), np.empty(D)
    sbx(p1, p2, lb, ub, ETA, pc, state(seed), c1, c2)
    crossed = (c1 != p1) | (c2 != p2)
    return c1, c2, crossed


def test_nondominated_sort_by_hand():
    F = np.array([[1, 5], [2, 3], [4, 1], [3, 4], [5, 5], [2, 3], [4, 2], [6, 6]], float)
    # a, b, c and the copy of b are mutually non-dominated; d=(3,4) and g=(4,2) are dominated
    # by b and c only; e=(5,5) by a and d; h=(6,6) by e
    np.testing.assert_array_equal(fast_nondominated_sort(F), [0, 0, 0, 1, 2, 0, 1, 3])


def test_nondominated_sort_equals_peeling():
    rng = np.random.default_rng(0)
    for _ in range(20):
        F = rng.integers(0, 6, size=(30, 3)).astype(float)  # many ties and duplicates
        rank = fast_nondominated_sort(F)
        left = np.arange(len(F))
        level = 0
        while len(left):
            G = F[left]
            dom = np.array([np.any(np.all(g >= G, 1) & np.any(g > G, 1)) for g in G])
            np.testing.assert_array_equal(rank[left[~dom]], level)
            left = left[dom]
            level += 1


def test_crowding_distance_by_hand():
    front = np.array([[0, 10], [1, 6], [2, 5], [5, 1], [10, 0]], float)
    # interior i: Σ_m (f_m[i+1] − f_m[i−1]) / (max − min), both ranges 10
    expected = np.array([np.inf, 0.2 + 0.5, 0.4 + 0.5, 0.8 + 0.5, np.inf])
    perm = np.array([3, 0, 4, 2, 1])
    np.testing.assert_allclose(crowding_distance(front[perm]), expected[perm])
    # a zero-range objective adds nothing; fronts of one or two members are all infinite
    flat = np.array([[0.0, 1.0], [1.0, 1.0], [3.0, 1.0]])
    np.testing.assert_allclose(crowding_distance(flat), [np.inf, 1.0, np.inf])
    assert np.all(np.isinf(crowding_distance(front[:2])))
    # per front: the dominated copy shifted by (1, 1) gets the same distances
    both = np.vstack([front, front + 1.0])
    d = crowding_by_front(both, fast_nondominated_sort(both))
    np.testing.assert_allclose(d, np.concatenate([expected, expected]))


def test_first_front_dedups_and_truncates_by_crowding():
    F = np.array([[0, 10], [1, 6], [2, 5], [5, 1], [10, 0], [2, 5], [6, 6]], float)
    X = np.arange(7.0)[:, None]
    AX, _ = first_front(X, F, 10)
    np.testing.assert_array_equal(AX[:, 0], [0, 1, 2, 3, 4])  # copy of row 2 and row 6 gone
    AX, _ = first_front(X, F, 3)  # keep the two boundaries and the largest distance (1.3)
    np.testing.assert_array_equal(AX[:, 0], [0, 3, 4])


def test_survival_takes_fronts_then_crowding():
    # R = front 0 of 5 (distances inf, .7, .9, 1.3, inf) + a dominated front 1
    front = np.array([[0, 10], [1, 6], [2, 5], [5, 1], [10, 0]], float)
    RF = np.vstack([front + 1.0, front])
    RX = np.arange(10.0)[:, None]
    P, F = np.empty((4, 1)), np.empty((4, 2))
    rank, crowd = np.empty(4, np.int64), np.empty(4)
    _survive(RX, RF, 10, 4, P, F, rank, crowd)
    assert set(P[:, 0]) == {5, 9, 8, 7}  # boundaries, then 1.3, then 0.9
    np.testing.assert_array_equal(rank, 0)
    rank = np.empty(7, np.int64)
    _survive(RX, RF, 10, 7, np.empty((7, 1)), np.empty((7, 2)), rank, np.empty(7))
    np.testing.assert_array_equal(rank, [0, 0, 0, 0, 0, 1, 1])


def test_sbx_unbounded_spread_factor():
    c1, c2, crossed = _sbx_many(0.0, 1.0, -np.inf, np.inf)
    assert abs(crossed.mean() - 0.5) < 0.01  # each variable crossed with probability 1/2
    np.testing.assert_allclose(c1 + c2, 1.0, atol=1e-12)  # symmetric about the mean
    beta = np.abs(c1 - c2)[crossed]  # |c1 − c2| / |p1 − p2|

    def cdf(b):
        return np.where(b <= 1, 0.5 * b ** (ETA + 1), 1 - 0.5 * b ** -(ETA + 1))

    assert _ks(beta, cdf) < 0.005
    assert abs(np.mean(beta <= 1) - 0.5) < 0.005
    # on either side of 1, (η + 1)·|ln β| is Exp(1): mean 1 (standard error ≈ 0.003)
    for side in (beta <= 1, beta > 1):
        assert abs(np.mean((ETA + 1) * np.abs(np.log(beta[side]))) - 1) < 0.015


@pytest.mark.parametrize(("y1", "y2"), [(0.1, 0.3), (0.01, 0.3)])
def test_sbx_bounded_distribution_and_bounds(y1, y2):
    c1, c2, crossed = _sbx_many(y1, y2, 0.0, 1.0)
    lo, hi = np.minimum(c1, c2)[crossed], np.maximum(c1, c2)[crossed]
    assert np.all(lo >= 0) and np.all(hi <= 1)
    assert abs(np.mean((c1 < c2)[crossed]) - 0.5) < 0.005  # children exchanged with odds 1/2
    mean, half = (y1 + y2) / 2, (y2 - y1) / 2
    for beta_max, bq in ((1 + 2 * (y1 - 0) / (y2 - y1), (mean - lo) / half),
                         (1 + 2 * (1 - y2) / (y2 - y1), (hi - mean) / half)):
        alpha = 2 - beta_max ** -(ETA + 1)

        def cdf(b, alpha=alpha):
            return np.where(b <= 1, b ** (ETA + 1) / alpha, (2 - b ** -(ETA + 1)) / alpha)

        assert np.all(bq <= beta_max + 1e-9)
        assert _ks(bq, cdf) < 0.005


def test_sbx_bounded_symmetric_parents():
    """Parents placed symmetrically in the box: children symmetric about their mean."""
    c1, c2, _ = _sbx_many(0.4, 0.6, 0.0, 1.0, D=2000)
    np.testing.assert_allclose(c1 + c2, 1.0, atol=1e-12)


def test_sbx_crossover_probability():
    D, n = 4, 4000
    st = state(2)
    c1, c2 = np.empty(D), np.empty(D)
    hits = 0
    for _ in range(n):
        sbx(np.zeros(D), np.ones(D), np.zeros(D), np.ones(D), ETA, 0.9, st, c1, c2)
        hits += not (np.all(c1 == 0) and np.all(c2 == 1))
    # a crossed pair leaves all 4 variables untouched with probability 1/16
    assert abs(hits / n - 0.9 * (1 - 1 / 16)) < 0.02


@pytest.mark.parametrize("x0", [0.3, 0.02, 0.97])
def test_polynomial_mutation_distribution(x0):
    D = 400_000
    x = np.full(D, x0)
    polynomial_mutation(x, np.zeros(D), np.ones(D), ETA, 1.0, state(3))
    assert np.all((x >= 0) & (x <= 1))
    d = x - x0  # δ_q·(ub − lb)
    d1, d2 = x0, 1 - x0
    a, b = (1 - d1) ** (ETA + 1), (1 - d2) ** (ETA + 1)

    def cdf(v):
        lo = ((np.clip(v, -d1, 0) + 1) ** (ETA + 1) - a) / (2 * (1 - a))
        hi = (2 - b - (1 - np.clip(v, 0, d2)) ** (ETA + 1)) / (2 * (1 - b))
        return np.where(v <= 0, lo, hi)

    assert d.min() >= -d1 and d.max() <= d2
    assert _ks(d, cdf) < 0.004
    assert abs(np.mean(d < 0) - 0.5) < 0.004


def test_polynomial_mutation_rate():
    D = 20_000
    x = np.full(D, 0.5)
    polynomial_mutation(x, np.zeros(D), np.ones(D), ETA, 0.1, state(4))
    assert abs(np.mean(x != 0.5) - 0.1) < 0.01
