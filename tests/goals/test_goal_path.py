"""solve_path with goals: a gluing path (positions and tool axes from the FK of a random joint
curve, so a solution exists; the roll free) met at every waypoint to 1e-9 and continuous; a
waypoint out of reach reported, the path going on after it."""

from __future__ import annotations

import numpy as np
import pytest

from eosma import get_robot, goals, solve_path


def _angle(a, b):
    return np.arctan2(np.linalg.norm(np.cross(a, b)), np.dot(a, b))


@pytest.mark.parametrize("name", ["panda", "iiwa14"])
def test_a_free_roll_path_is_met_and_continuous(name):
    arm = get_robot(name)
    rng = np.random.default_rng(3)
    for _ in range(3):
        q0 = arm.random_q(rng)
        t = np.linspace(0, 1, 100)[:, None]
        Q = np.clip(q0 + 0.3 * np.sin(np.pi * t) * rng.uniform(-1, 1, arm.dof), arm.lower,
                    arm.upper)
        T = arm.fk(Q)
        axes = [[goals.Axis([0, 0, 1], F[:3, 2])] for F in T]
        res = solve_path(arm, T[:, :3, 3], q0=Q[0], goals=axes, seed=1, max_step=0.1)
        assert res.success.all() and res.continuous, res.discontinuities[:3]
        for F, q in zip(T, res.q, strict=True):
            G = arm.fk(q)
            assert np.linalg.norm(G[:3, 3] - F[:3, 3]) <= 1e-9
            assert _angle(G[:3, 2], F[:3, 2]) <= 1e-9
        assert res.goals == ["Position", "Axis"]


def test_a_waypoint_out_of_reach_is_reported_and_the_path_goes_on():
    arm = get_robot("panda")
    q0 = arm.named_configurations["ready"]
    T0 = arm.fk(q0)
    line = T0[:3, 3] + np.linspace(0, 1, 20)[:, None] * np.array([0.0, 0.1, 0.0])
    line[7] = [3.0, 0.0, 0.0]
    res = solve_path(arm, line, q0=q0, goals=[goals.Axis([0, 0, 1], T0[:3, 2])], seed=0,
                     max_failures=3)
    assert not res.success[7] and res.success[np.arange(20) != 7].all()
    assert [d.index for d in res.discontinuities] == [7]
    assert "not reached" in res.discontinuities[0].reason
    with pytest.raises(ValueError, match="q0"):
        solve_path(arm, line, q0=np.zeros(3), goals=[goals.LimitMargin()])
