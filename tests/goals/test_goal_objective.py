"""Goals as the metaheuristics' objective (Problem.goals, the dispatcher's goal record): the
fitness is the constraints' weighted errors plus the weighted costs, any algorithm of the
registry minimises it, and EOSMA-LM's EOSMA phase on goals reaches what its random starts
missed."""

from __future__ import annotations

import numpy as np
import pytest

from eosma import get_robot, goals, minimize, solve_ik
from eosma.kinematics._kernels import fk_jacobian
from eosma.objectives import Problem


def _angle(a, b):
    return np.arctan2(np.linalg.norm(np.cross(a, b)), np.dot(a, b))


def test_the_fitness_is_weighted_errors_plus_costs(rng):
    arm = get_robot("iiwa14")
    T = arm.fk(arm.random_q(rng))
    d = rng.normal(size=3)
    d /= np.linalg.norm(d)
    problem = Problem.goals(arm, [goals.Pose(T, weight=2.0), goals.Axis([1, 0, 0], d, weight=0.5),
                                  goals.Manipulability(weight=3.0)])
    X = arm.random_q(rng, 20)
    expected = []
    for q in X:
        F = arm.fk(q)
        pos = np.linalg.norm(F[:3, 3] - T[:3, 3])
        ang = np.arccos(np.clip((np.trace(T[:3, :3].T @ F[:3, :3]) - 1) / 2, -1, 1))
        J = np.empty((6, arm.dof))
        fk_jacobian(arm.frames, arm.joint_types, q, np.empty((3, 4)), J)
        w = np.sqrt(np.linalg.det(J @ J.T))
        expected.append(2.0 * 0.5 * (pos + ang) + 0.5 * _angle(F[:3, 0], d) - 3.0 * w)
    np.testing.assert_allclose(problem(X), expected, rtol=1e-7, atol=1e-9)


@pytest.mark.parametrize("algorithm", ["EOSMA", "DE"])
def test_metaheuristics_minimise_goal_problems(algorithm):
    arm = get_robot("panda")
    rng = np.random.default_rng(4)
    for k in range(2):
        T = arm.fk(arm.random_q(rng))
        problem = Problem.goals(arm, [goals.Position(T[:3, 3]), goals.Axis([0, 0, 1], T[:3, 2])])
        res = minimize(problem, algorithm, seed=k, pop_size=50, max_iter=400)
        assert res.fun < 1e-6
        F = arm.fk(res.x)
        assert np.linalg.norm(F[:3, 3] - T[:3, 3]) < 1e-6
        assert _angle(F[:3, 2], T[:3, 2]) < 1e-6


def test_the_eosma_phase_reaches_what_the_random_starts_missed():
    arm = get_robot("panda")
    rng = np.random.default_rng(6)
    found = []
    for k in range(12):
        T = arm.fk(arm.random_q(rng))
        res = solve_ik(arm, goals=[goals.Position(T[:3, 3]), goals.Axis([0, 0, 1], T[:3, 2])],
                       seed=k, max_failures=1)
        assert res.success, res.reason
        found.append(res.found_from)
    assert "global" in found  # one random start (after the named ones) missed some of them


@pytest.mark.parametrize("method", ["EOSMA", "DE"])
def test_paper_methods_solve_constraint_goals_by_their_rule(method):
    arm = get_robot("iiwa14")
    rng = np.random.default_rng(8)
    T = arm.fk(arm.random_q(rng))
    res = solve_ik(arm, goals=[goals.Position(T[:3, 3]), goals.Axis([0, 0, 1], T[:3, 2])],
                   method=method, seed=1)
    assert res.success and res.mode == "goals" and res.method == method
    F = arm.fk(res.q)
    assert np.linalg.norm(F[:3, 3] - T[:3, 3]) < 1e-6
    assert _angle(F[:3, 2], T[:3, 2]) < 1e-6
    assert [g.goal.label for g in res.goals] == ["Position", "Axis"]
    assert res.position_error == pytest.approx(np.linalg.norm(F[:3, 3] - T[:3, 3]), abs=1e-12)
    with pytest.raises(ValueError, match="constraint goals only"):
        solve_ik(arm, T, goals=[goals.Manipulability()], method=method)
