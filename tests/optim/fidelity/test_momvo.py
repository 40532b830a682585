"""Fidelity of MOMVO (Mirjalili et al. 2017) to its source: each test checks an equation by hand,
or a behaviour that follows from the source's equations (and its authors' code) and would break
if one of them were implemented otherwise."""

import numpy as np

from eosma.optim import minimize_multi
from eosma.optim.baselines.momvo import sorted_rates, white_hole, white_hole_table
from eosma.optim.rng import rand
from tests.optim.fidelity.common import recording_mo, state


def test_momvo_sort_and_normr_by_hand():
    """MATLAB sort on the N × M matrix sorts each column; universes follow f1; normr on the
    sorted rows, read at linear index i: F = [[3, 1], [1, 4], [2, 2]] → S = [[1, 1], [2, 2],
    [3, 4]], order (1, 2, 0), NI = (1/√2, 2/√8, 3/5)."""
    F = np.array([[3.0, 1.0], [1.0, 4.0], [2.0, 2.0]])
    order = np.empty(3, dtype=np.int64)
    S = np.empty((3, 2))
    NI = np.empty(3)
    sorted_rates(F, order, S, NI)
    np.testing.assert_array_equal(order, [1, 2, 0])
    np.testing.assert_array_equal(S, [[1, 1], [2, 2], [3, 4]])
    np.testing.assert_allclose(NI, [1 / np.sqrt(2), 2 / np.sqrt(8), 3 / 5])


def test_momvo_white_hole_roulette_semantics():
    """RouletteWheelSelection(−sorted rates): first index of cumsum(−S[:, 0]) above
    rand·(−ΣS[:, M]), else the first. Objectives ≥ 0 always give 0; S[:, 0] = (−1, −1, 5),
    S[:, 1] = (−3, −1, 0): cumsums (1, 2, −3), total 4, so p < 1 → 0, 1 ≤ p < 2 → 1, else 0."""
    pm = np.empty(3)
    S = np.array([[0.5, 0.1], [1.0, 0.2], [2.0, 3.0]])
    total = white_hole_table(S, pm)
    st = state(2)
    assert all(white_hole(pm, total, st) == 0 for _ in range(200))
    S = np.array([[-1.0, -3.0], [-1.0, -1.0], [5.0, 0.0]])
    total = white_hole_table(S, pm)
    assert total == 4.0
    np.testing.assert_array_equal(pm, [1, 2, 2])
    st = state(3)
    ref = st.copy()
    seen = set()
    for _ in range(300):
        p = rand(ref) * total
        want = 0 if p < 1 else (1 if p < 2 else 0)
        got = white_hole(pm, total, st)
        assert got == want
        seen.add(got)
    assert seen == {0, 1}


def test_momvo_wormholes_and_elitism():
    """f1 ≡ 0 makes NI = 0 (no white hole), WEP = 1 opens a wormhole in every coordinate: at
    T = 2 the universes 2 … N of iteration 2 lie within TDR = 1 − (1/2)^(1/6) = 0.1091 of the
    archive's best universe (the only non-dominated point) in every coordinate, and universe 1
    is the f1-best of iteration 1 (the first, by the stable sort)."""
    problem, seen = recording_mo(lambda X: np.column_stack([0 * X[:, 0], 1 + X.sum(1)]), 8)
    minimize_multi(problem, "MOMVO", seed=4, pop_size=6, max_iter=2, archive_size=10,
                   WEP_min=1.0, WEP_max=1.0)
    first, second = seen[-2], seen[-1]
    tdr = 1 - 0.5 ** (1 / 6)
    best = first[np.argmin(first.sum(1))]
    np.testing.assert_array_equal(second[0], first[0])
    dev = np.abs(second[1:] - best)
    assert dev.max() <= tdr + 1e-12
    assert dev.max() >= tdr / 2
