"""pareto_ik with two costs: a front of exact solutions (every point meets the constraints to
1e-9, checked by FK), non-dominated, sorted by the first cost; bad calls refused."""

from __future__ import annotations

import numpy as np
import pytest

from eosma import get_robot, goals, pareto_ik
from eosma.kinematics._kernels import fk_jacobian
from eosma.optim.indicators import hypervolume


def _angle(a, b):
    return np.arctan2(np.linalg.norm(np.cross(a, b)), np.dot(a, b))


@pytest.mark.parametrize("name", ["panda", "iiwa14"])
def test_a_front_of_exact_solutions(name):
    arm = get_robot(name)
    rng = np.random.default_rng(21)
    for k in range(2):
        q_from = arm.random_q(rng)
        T = arm.fk(arm.random_q(rng))
        front = pareto_ik(arm, T[:3, 3], goals=[goals.Axis([0, 0, 1], T[:3, 2])],
                          costs=[goals.Manipulability(), goals.Displacement(q_from)], seed=k)
        assert len(front.q) >= 10
        assert front.costs == ["Manipulability", "Displacement"]
        assert front.senses == ["max", "min"]
        for q, (w, d) in zip(front.q, front.F, strict=True):
            F = arm.fk(q)
            assert np.linalg.norm(F[:3, 3] - T[:3, 3]) <= 1e-9
            assert _angle(F[:3, 2], T[:3, 2]) <= 1e-9
            assert arm.within_limits(q)
            J = np.empty((6, arm.dof))
            fk_jacobian(arm.frames, arm.joint_types, q, np.empty((3, 4)), J)
            assert w == pytest.approx(np.sqrt(np.linalg.det(J @ J.T)), rel=1e-9)
            assert d == pytest.approx(np.sum((q - q_from) ** 2), rel=1e-9)
        M = front.F * [-1, 1]  # both minimised
        assert np.all(np.diff(front.F[:, 0]) >= 0)
        for i in range(len(M)):
            assert not np.any(np.all(M[i] >= M, axis=1) & np.any(M[i] > M, axis=1))


def test_bad_fronts_are_refused():
    arm = get_robot("panda")
    with pytest.raises(ValueError, match="two cost goals"):
        pareto_ik(arm, [0.4, 0, 0.5], costs=[goals.Manipulability()])
    with pytest.raises(ValueError, match="its constraints"):
        pareto_ik(arm, [0.4, 0, 0.5], costs=[goals.Manipulability(), goals.LimitMargin()],
                  goals=[goals.LimitMargin()])
    with pytest.raises(ValueError, match="method"):
        pareto_ik(arm, [0.4, 0, 0.5], costs=[goals.Manipulability(), goals.LimitMargin()],
                  method="MOEOSMA")


def test_the_fill_adds_exact_members_and_loses_none(monkeypatch):
    """The fill (joints between members and random joints, taken onto the constraints)
    adds exact members the weighted solves miss, and the front with it is better than the
    front without it: every member of that one is matched or dominated, and it bounds more
    hypervolume."""
    from eosma.ik import goal_front

    arm = get_robot("panda")
    rng = np.random.default_rng(5)
    q_from, T = arm.random_q(rng), arm.fk(arm.random_q(rng))
    costs = [goals.Manipulability(), goals.Displacement(q_from)]
    front = pareto_ik(arm, T, costs=costs, seed=3)
    monkeypatch.setattr(goal_front, "_fill", lambda chain, *args: (
        np.zeros((0, chain.dof)), np.zeros((0, 2))))
    bare = pareto_ik(arm, T, costs=costs, seed=3)
    assert np.isnan(front.weights).any() and not np.isnan(bare.weights).any()
    for q in front.q[np.isnan(front.weights)]:
        F = arm.fk(q)
        assert np.linalg.norm(F[:3, 3] - T[:3, 3]) <= 1e-9 and arm.within_limits(q)
    A, B = front.F * [-1, 1], bare.F * [-1, 1]  # both minimised
    eps = 1e-6 * np.abs(np.vstack([A, B])).max(axis=0)  # near-equal: 1e-9 ones chain
    for b in B:
        assert np.any(np.all(b + eps >= A, axis=1))
    ref = np.vstack([A, B]).max(axis=0) + 1e-6
    assert hypervolume(A, ref) > hypervolume(B, ref)


def test_a_front_is_reproducible_from_its_seed():
    """The same seed (an int, or a Generator in the same state) gives the same front; with
    seed=None the reported seed gives it again."""
    arm = get_robot("iiwa14")
    rng = np.random.default_rng(8)
    q_from, T = arm.random_q(rng), arm.fk(arm.random_q(rng))
    costs = [goals.Manipulability(), goals.Displacement(q_from)]
    fresh = pareto_ik(arm, T, costs=costs, seed=None)
    again = pareto_ik(arm, T, costs=costs, seed=fresh.seed)
    assert np.array_equal(fresh.q, again.q) and np.array_equal(fresh.F, again.F)
    a = pareto_ik(arm, T, costs=costs, seed=np.random.default_rng(4))
    b = pareto_ik(arm, T, costs=costs, seed=np.random.default_rng(4))
    assert np.array_equal(a.q, b.q)
