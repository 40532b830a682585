"""solve_ik_batch with goals: shared or per row, each row as its own solve would give it
whatever the batch size, bad rows reported, costs per row."""

from __future__ import annotations

import numpy as np
import pytest

from eosma import get_robot, goals, solve_ik_batch


def _angle(a, b):
    return np.arctan2(np.linalg.norm(np.cross(a, b)), np.dot(a, b))


@pytest.fixture(scope="module")
def case():
    arm = get_robot("iiwa14")
    T = arm.fk(arm.random_q(np.random.default_rng(11), 40))
    return arm, T, [[goals.Axis([0, 0, 1], t[:3, 2])] for t in T]


def test_per_row_goals_are_met_and_rows_do_not_depend_on_the_batch(case):
    arm, T, rows = case
    res = solve_ik_batch(arm, T[:, :3, 3], goals=rows, seed=4)
    assert res.success.all()
    for i, q in enumerate(res.q):
        F = arm.fk(q)
        assert np.linalg.norm(F[:3, 3] - T[i, :3, 3]) <= 1e-9
        assert _angle(F[:3, 2], T[i, :3, 2]) <= 1e-9
        assert arm.within_limits(q)
    assert res.goals == ["Position", "Axis"] and res.goal_values.shape == (40, 2)
    part = solve_ik_batch(arm, T[:13, :3, 3], goals=rows[:13], seed=4)
    assert np.array_equal(part.q, res.q[:13])
    again = solve_ik_batch(arm, T[:, :3, 3], goals=rows, seed=4)
    assert np.array_equal(again.q, res.q)


def test_shared_costs_and_a_bad_row(case):
    arm, T, _ = case
    targets = T[:6].copy()
    targets[2, 0, 3] = np.nan
    res = solve_ik_batch(arm, targets, goals=[goals.LimitMargin()], seed=0)
    assert res.success.tolist() == [True, True, False, True, True, True]
    assert np.isnan(res.q[2]).all() and "NaN" in res.reason[2]
    span = arm.upper - arm.lower
    for i in (0, 1, 3):
        q = res.q[i]
        margin = np.min(np.minimum((q - arm.lower) / span, (arm.upper - q) / span))
        assert res.goal_values[i, 1] == pytest.approx(margin, rel=1e-12)
    assert res.rows()[0]["goals"] == ["Pose", "LimitMargin"]


def test_per_row_goals_of_other_kinds_are_refused(case):
    arm, T, _ = case
    with pytest.raises(ValueError, match="same kinds"):
        solve_ik_batch(arm, T[:2, :3, 3], goals=[[goals.Axis([0, 0, 1], [0, 0, 1])],
                                                 [goals.LookAt([1, 0, 0])]])
    with pytest.raises(ValueError, match="2 rows for 3 targets"):
        solve_ik_batch(arm, T[:3, :3, 3], goals=[[goals.LimitMargin()]] * 2)
