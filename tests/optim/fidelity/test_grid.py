"""Fidelity of the hypercube grid of MOPSO and MOGWO (Coello Coello et al. 2004) to its source:
each test checks an equation by hand, or a behaviour that follows from the source's equations
(and its authors' code) and would break if one of them were implemented otherwise."""

import numpy as np

from eosma.optim.baselines._grid import (
    grid_create,
    grid_delete,
    grid_index,
    grid_select,
    member_probabilities,
)
from tests.optim.fidelity.common import state

F4 = np.array([[0.0, 4.0], [1.0, 3.0], [2.0, 2.0], [4.0, 0.0]])




def test_grid_cells_by_hand():
    """Yarpiz CreateGrid/FindGridIndex with nGrid = 2 (3 boundaries), α = 0.25: range [0, 4]
    inflated to [−1, 5], boundaries −1, 2, 5; sub-index = boundaries ≤ value (MATLAB's
    find(c < UB, 1) − 1), cell = s1·4 + s2."""
    edges = grid_create(F4, 4, 3, 0.25)
    np.testing.assert_allclose(edges, [[-1, 2, 5], [-1, 2, 5]])
    idx = np.zeros(4, dtype=np.int64)
    grid_index(F4, 4, edges, idx)
    np.testing.assert_array_equal(idx, [1 * 4 + 2, 1 * 4 + 2, 2 * 4 + 2, 2 * 4 + 1])
    # MOGWO's CreateHypercubes: nGrid − 1 boundaries, here nGrid = 4 → linspace(−1, 5, 3)
    np.testing.assert_allclose(grid_create(F4, 4, 4 - 1, 0.25)[0], [-1, 2, 5])
    # one member, zero range: every boundary equals it, it falls into the last cell
    one = np.array([[1.0, 1.0]])
    grid_index(one, 1, grid_create(one, 1, 8, 0.1), idx)
    assert idx[0] == 8 * 9 + 8


def test_leader_probabilities_by_hand():
    """Cells 6 (2 members), 9 and 10 (1 each): Yarpiz SelectLeader P(cell) ∝ exp(−β·n), MOGWO
    SelectLeader ∝ n^(−β); a member gets its cell's share divided by the cell's count. The
    sampler must follow it."""
    idx = np.array([6, 6, 10, 9], dtype=np.int64)
    act = np.ones(4, dtype=np.bool_)
    w = np.array([np.exp(-4.0), np.exp(-2.0), np.exp(-2.0)])  # β = 2, cells 6, 9, 10
    p_exp = np.array([w[0] / 2, w[0] / 2, w[2], w[1]]) / w.sum()
    np.testing.assert_allclose(member_probabilities(idx, 4, act, 2.0, False), p_exp)
    w = np.array([2.0**-4, 1.0, 1.0])  # β = 4, power
    p_pow = np.array([w[0] / 2, w[0] / 2, 1.0, 1.0]) / w.sum()
    np.testing.assert_allclose(member_probabilities(idx, 4, act, 4.0, True), p_pow)
    rng = state(0)
    n = 40_000
    counts = np.bincount([grid_select(idx, 4, act, 2.0, False, rng) for _ in range(n)],
                         minlength=4)
    np.testing.assert_allclose(counts / n, p_exp, atol=4 * np.sqrt(0.25 / n))
    act[2] = False  # an excluded member is never drawn and leaves its cell
    assert member_probabilities(idx, 4, act, 2.0, False)[2] == 0.0


def test_deletion_recounts_occupancy():
    """DeleteOneRepMemebr / DeleteFromRep delete one member at a time and recount. Cells with
    4, 2, 1 members, three deletions at a steep γ = 30: the first two hit cell 0 (4, then 3
    members), the third hits cell 0 or 1 (2 members each) about equally. Weights computed once
    would take all three from cell 0."""
    rng = state(1)
    outcomes = set()
    for _ in range(60):
        AX = np.zeros((7, 1))
        AF = np.arange(7.0).reshape(7, 1).repeat(2, axis=1)
        idx = np.array([0, 0, 0, 0, 1, 1, 2], dtype=np.int64)
        m = grid_delete(AX, AF, idx, 7, 3, 30.0, False, rng)
        assert m == 4
        outcomes.add(tuple(np.bincount(idx[:m], minlength=3)))
    assert outcomes == {(1, 2, 1), (2, 1, 1)}
