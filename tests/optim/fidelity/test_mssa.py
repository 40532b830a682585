"""Fidelity of MSSA (Mirjalili et al. 2017) to its source: each test checks an equation by hand, or
a behaviour that follows from the source's equations (and its authors' code) and would break if
one of them were implemented otherwise."""

import numpy as np

from eosma.optim import minimize_multi
from eosma.optim.baselines.mssa import salp_chain_move
from eosma.optim.pareto import nondominated_mask
from eosma.optim.rng import rand
from tests.optim.fidelity.common import recording_mo, state


def test_mssa_chain_by_hand():
    """Leaders (first half): F_j ± c1((ub − lb)c2 + lb), + when c3 < 0.5; followers: mean of
    themselves and the moved salp before them; every salp clipped in turn."""
    X = np.array([[0.1, 0.9], [0.4, 0.2], [0.8, 0.7], [0.3, 0.3], [0.5, 0.5]])
    food = np.array([0.5, 0.95])
    lb, ub = np.array([-1.0, 0.0]), np.array([1.0, 1.0])
    st = state(1)
    ref = st.copy()
    c1 = 0.7
    got = X.copy()
    salp_chain_move(got, food, c1, lb, ub, st)
    want = X.copy()
    for i in range(5):
        if i < 2:  # 1-based i <= 5/2
            for j in range(2):
                c2, c3 = rand(ref), rand(ref)
                step = c1 * ((ub[j] - lb[j]) * c2 + lb[j])
                want[i, j] = food[j] + step if c3 < 0.5 else food[j] - step
        else:
            want[i] = (want[i] + want[i - 1]) / 2
        want[i] = np.clip(want[i], lb, ub)
    np.testing.assert_allclose(got, want, rtol=0, atol=0)


def test_mssa_iteration_two_follows_eq_3_1_to_3_4():
    """Run T = 2 with one leader and one follower (N = 2, D = 20): the points evaluated in
    iteration 2 are a leader within c1 = 2·exp(−(4·1/2)²) = 0.0366 of one non-dominated point of
    iteration 1 in every coordinate (and at least c1/2 away in some), and a follower at the
    midpoint of its old position and that leader."""
    problem, seen = recording_mo(lambda X: np.column_stack([X[:, 0], 1 + X[:, 1:].sum(1)
                                                          - np.sqrt(X[:, 0])]), 20)
    minimize_multi(problem, "MSSA", seed=5, pop_size=2, max_iter=2, archive_size=10)
    first, second = seen[-2], seen[-1]
    c1 = 2 * np.exp(-(4 * 1 / 2) ** 2)
    F1 = problem(first)
    archive = first[nondominated_mask(F1)]
    dev = np.abs(second[0] - archive).max(axis=1)
    assert dev.min() <= c1 + 1e-12
    assert dev.min() >= c1 / 2
    np.testing.assert_allclose(second[1], np.clip((first[1] + second[0]) / 2, 0, 1))
