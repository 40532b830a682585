"""Fidelity of MOSMA (Premkumar et al. 2021) to its source: each test checks an equation by hand,
or a behaviour that follows from the source's equations (and its authors' code) and would break
if one of them were implemented otherwise."""

import numpy as np

from eosma.optim.baselines.mosma import archive_merge, food_index, nds_weights
from eosma.optim.rng import rand
from tests.optim.fidelity.common import state


def test_premkumar_elite_selection_by_hand():
    """cleanup_batspop: whole fronts keep their order, the front that overflows N is cut by
    crowding distance (descending, ties by position)."""
    from eosma.optim.baselines.mosma import _elite_select

    RF = np.array([[3.0, 3.0],               # front 2
                   [0.0, 4.0], [1.0, 2.0],   # front 1
                   [4.0, 4.0],               # front 3
                   [2.0, 1.0], [4.0, 0.0],   # front 1
                   [3.5, 2.5], [2.5, 3.5], [5.0, 1.0]])  # front 2
    RX = np.arange(9.0)[:, None]
    EX, EF = np.empty((6, 1)), np.empty((6, 2))
    _elite_select(RX, RF, 6, EX, EF)
    # front 1 (rows 1, 2, 4, 5) whole, in order; front 2 (0, 6, 7, 8) gives its two of
    # infinite crowding, the extremes in f1 / f2 (rows 7: f1 = 2.5, and 8: f1 = 5.0)
    assert EX[:4, 0].tolist() == [1.0, 2.0, 4.0, 5.0]
    assert sorted(EX[4:, 0].tolist()) == [7.0, 8.0]


def test_mosma_weights_follow_fronts():
    """Fronts {(0, 1), (1, 0)} and {(1, 2), (2, 1)}: the first front is the better half and has
    log10(0/1 + 1) = 0, W = 1; the second gets 1 − r·log10(1/1 + 1), r per coordinate."""
    F = np.array([[1.0, 2.0], [0.0, 1.0], [2.0, 1.0], [1.0, 0.0]])
    W = np.empty((4, 3))
    st = state(6)
    ref = st.copy()
    nds_weights(F, W, st)
    want = np.empty((4, 3))
    eps = np.finfo(float).eps
    for i in (1, 3, 0, 2):  # rank, then crowding distance (all ∞), then index
        for j in range(3):
            r = rand(ref)
            want[i, j] = 1.0 if i in (1, 3) else 1 - r * np.log10(1 / (1 + eps) + 1)
    np.testing.assert_allclose(W, want, rtol=1e-15)
    assert np.all(W[[1, 3]] == 1.0)


def test_mosma_archive_truncates_by_crowding_distance():
    """Five non-dominated points plus a dominated one and a duplicate, capacity 4: crowding
    distances (∞, 0.55, 1.0, 1.45, ∞) by hand, so (1, 3) goes; the dominated point and the
    duplicate never enter."""
    F = np.array([[0, 4], [1, 3], [1.1, 2.9], [3, 1], [4, 0], [3, 3], [3, 1]], dtype=float)
    X = F.copy()
    AX = np.empty((4 + 7, 2))
    AF = np.empty((4 + 7, 2))
    n = archive_merge(AX, AF, 0, X, F, 4)
    assert n == 4
    np.testing.assert_array_equal(AF[:n], [[0, 4], [1.1, 2.9], [3, 1], [4, 0]])


def test_mosma_food_from_least_crowded_tenth():
    """With 20 members the least crowded 10 % are the two extremes (crowding ∞)."""
    x = np.sort(np.random.default_rng(0).random(20))
    AF = np.column_stack([x, 1 - x])
    st = state(7)
    picks = {int(food_index(AF, 20, st)) for _ in range(200)}
    assert picks == {0, 19}
