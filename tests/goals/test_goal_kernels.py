"""Each goal kind's compiled rows and costs against finite differences, on random joints of
three arms: where a Jacobian or gradient is exact (positions, costs), to 1e-5 relative; for
cones, the excess's own derivative (the rows' Jacobian along the error's axis); where it is
the Gauss–Newton model of a rotation vector (no cone), its prediction of a small step near
the goal."""

from __future__ import annotations

import numpy as np
import pytest

from eosma import goals
from eosma.kinematics import get_robot
from eosma.kinematics._kernels import fk_jacobian
from eosma.objectives.goals import goal_table, row_count
from eosma.objectives.goals.limit_margin import BETA
from eosma.objectives.goals.table import constraint_rows, cost_terms

ARMS = ["panda", "iiwa14", "paper7dof"]


def _rows(arm, table, m, q):
    T, J = np.empty((3, 4)), np.empty((6, arm.dof))
    fk_jacobian(arm.frames, arm.joint_types, q, T, J)
    e, Je, errors = np.zeros(m), np.zeros((m, arm.dof)), np.zeros((table.shape[0], 2))
    worst = constraint_rows(table, T, J, e, Je, errors)
    return e, Je, worst


def _cost(arm, table, q, sharpness=1.0):
    T, J = np.empty((3, 4)), np.empty((6, arm.dof))
    fk_jacobian(arm.frames, arm.joint_types, q, T, J)
    grad = np.zeros(arm.dof)
    c = cost_terms(table, q, T, J, arm.lower, arm.upper, grad, sharpness)
    return c, grad


def _fd_rows(arm, table, m, q, h=1e-6):
    """−∂e/∂q by central differences (the rows' Jacobian convention: e falls by Je·dq)."""
    D = np.empty((m, arm.dof))
    for j in range(arm.dof):
        dq = np.zeros(arm.dof)
        dq[j] = h
        D[:, j] = -(_rows(arm, table, m, q + dq)[0] - _rows(arm, table, m, q - dq)[0]) / (2 * h)
    return D


def _exact_goals(arm, rng, q):
    """Goals whose rows have exact Jacobians at q: positions (world and tool boxes, some rows
    outside)."""
    T = arm.fk(q)
    p = T[:3, 3] + rng.uniform(-0.2, 0.2, 3)
    return [goals.Position(p), goals.Position(p, box=[0.05, 0.0, 0.3]),
            goals.Position(p, box=[0.01, 0.2, 0.0], frame="tool")]


def _cone_goals(arm, rng):
    """Orientation and axis cones that random joints mostly miss."""
    other = arm.fk(arm.random_q(rng))
    return [goals.Orientation(other[:3, :3], cone=0.05),
            goals.Axis(rng.normal(size=3), rng.normal(size=3), cone=0.1)]


@pytest.mark.parametrize("name", ARMS)
def test_exact_rows_match_finite_differences(name):
    arm = get_robot(name)
    rng = np.random.default_rng(7)
    for _ in range(10):
        q = arm.random_q(rng)
        for g in _exact_goals(arm, rng, q):
            table = goal_table([g], arm.lower, arm.upper)
            m = row_count([g])
            e, Je, _ = _rows(arm, table, m, q)
            active = np.abs(e) > 1e-6  # a hinge row at its kink has no derivative
            np.testing.assert_allclose(Je[active], _fd_rows(arm, table, m, q)[active],
                                       rtol=1e-5, atol=1e-7, err_msg=repr(g))


@pytest.mark.parametrize("name", ARMS)
def test_cone_rows_follow_the_excess(name):
    """A cone's rows are the turn by the excess, (θ − cone)·û, and zero inside; their Jacobian
    along û is the excess's derivative: −∂(θ − cone)/∂q = ûᵀ·Je, by central differences."""
    arm = get_robot(name)
    rng = np.random.default_rng(9)
    outside = 0
    for _ in range(10):
        q = arm.random_q(rng)
        for g in _cone_goals(arm, rng):
            table = goal_table([g], arm.lower, arm.upper)
            e, Je, worst = _rows(arm, table, 3, q)
            assert np.linalg.norm(e) == pytest.approx(worst, rel=1e-12, abs=1e-15), g
            if worst < 1e-3:
                assert not Je.any(), g  # inside the cone: no rows
                continue
            outside += 1
            u = e / worst
            fd = np.empty(arm.dof)
            for j in range(arm.dof):
                dq = np.zeros(arm.dof)
                dq[j] = 1e-6
                fd[j] = -(_rows(arm, table, 3, q + dq)[2] - _rows(arm, table, 3, q - dq)[2]) / 2e-6
            np.testing.assert_allclose(u @ Je, fd, rtol=1e-5, atol=1e-7, err_msg=repr(g))
    assert outside >= 15


@pytest.mark.parametrize("name", ARMS)
def test_rotation_rows_predict_a_small_step_near_the_goal(name):
    """Pose, Orientation, Axis and LookAt rows (no cone) near their goal: e(q + dq) ≈ e − Je·dq
    to second order, and ‖e‖ is the angle reported."""
    arm = get_robot(name)
    rng = np.random.default_rng(8)
    for _ in range(10):
        q = arm.random_q(rng)
        T = arm.fk(q + rng.normal(scale=1e-3, size=arm.dof))
        a = rng.normal(size=3)
        a /= np.linalg.norm(a)
        for g in [goals.Pose(T), goals.Orientation(T[:3, :3]), goals.Axis(a, T[:3, :3] @ a),
                  goals.LookAt(T[:3, 3] + 0.5 * (T[:3, :3] @ a), a)]:
            table = goal_table([g], arm.lower, arm.upper)
            m = row_count([g])
            e, Je, worst = _rows(arm, table, m, q)
            assert np.linalg.norm(e[-3:]) == pytest.approx(worst if m == 3 else
                                                           np.linalg.norm(e[3:]), rel=1e-12)
            dq = rng.normal(scale=1e-4, size=arm.dof)
            predicted = e - Je @ dq
            actual = _rows(arm, table, m, q + dq)[0]
            assert np.linalg.norm(actual - predicted) < 0.05 * np.linalg.norm(e - actual), g


def test_axis_rows_never_vanish_off_the_goal():
    """An axis opposite its direction (θ = π) still has rows that point somewhere."""
    arm = get_robot("panda")
    q = arm.named_configurations["ready"]
    a = arm.fk(q)[:3, 2]
    table = goal_table([goals.Axis([0, 0, 1], -a)], arm.lower, arm.upper)
    e, Je, worst = _rows(arm, table, 3, q)
    assert worst == pytest.approx(np.pi)
    assert np.linalg.norm(Je.T @ e) > 0.1


@pytest.mark.parametrize("name", ARMS)
def test_cost_gradients_match_finite_differences(name):
    arm = get_robot(name)
    rng = np.random.default_rng(9)
    for _ in range(10):
        q = arm.random_q(rng)
        for g in [goals.Manipulability(weight=2.0), goals.LimitMargin(weight=0.5),
                  goals.Posture(arm.random_q(rng), weights=rng.uniform(0, 2, arm.dof)),
                  goals.Displacement(arm.random_q(rng))]:
            table = goal_table([g], arm.lower, arm.upper)
            _, grad = _cost(arm, table, q)
            fd = np.empty(arm.dof)
            for j in range(arm.dof):
                dq = np.zeros(arm.dof)
                dq[j] = 1e-6
                fd[j] = (_cost(arm, table, q + dq)[0] - _cost(arm, table, q - dq)[0]) / 2e-6
            np.testing.assert_allclose(grad, fd, rtol=1e-5, atol=1e-7, err_msg=repr(g))


def test_cost_values_follow_their_formulas(rng):
    arm = get_robot("iiwa14")
    q = arm.random_q(rng)
    J = np.empty((6, arm.dof))
    fk_jacobian(arm.frames, arm.joint_types, q, np.empty((3, 4)), J)
    w = np.sqrt(np.linalg.det(J @ J.T))
    table = goal_table([goals.Manipulability()], arm.lower, arm.upper)
    assert _cost(arm, table, q, sharpness=0.0)[0] == pytest.approx(-w, rel=1e-12)
    span = arm.upper - arm.lower
    m = np.minimum((q - arm.lower) / span, (arm.upper - q) / span).min()
    table = goal_table([goals.LimitMargin()], arm.lower, arm.upper)
    assert _cost(arm, table, q, sharpness=0.0)[0] == pytest.approx(-m, rel=1e-12)
    smooth = _cost(arm, table, q)[0]
    assert -m <= smooth <= -m + np.log(2 * arm.dof) / BETA
    ref, weights = arm.random_q(rng), rng.uniform(0, 1, arm.dof)
    table = goal_table([goals.Posture(ref, weights, weight=3.0)], arm.lower, arm.upper)
    assert _cost(arm, table, q)[0] == pytest.approx(3.0 * np.sum(weights * (q - ref) ** 2))


def test_a_start_gives_up_only_by_stopping_early():
    """``give_up`` cuts a start short and changes nothing else: where the run that gives up
    reaches the goals it ends on the very q of the full run, and of the random starts that
    fail within 30 steps some stop before them (local minima at the limits)."""
    from eosma.collision.distance import NO_COLLISION
    from eosma.ik.goal_lm import converge_goals

    arm = get_robot("iiwa14")
    rng = np.random.default_rng(11)
    stopped = 0
    for _ in range(40):
        T = arm.fk(arm.random_q(rng))
        listed = [goals.Position(T[:3, 3], box=[0.01] * 3), goals.Orientation(T[:3, :3], 0.1)]
        table, m = goal_table(listed, arm.lower, arm.upper), row_count(listed)
        start = arm.random_q(rng)
        runs = []
        for give_up in (False, True):
            q, errors = start.copy(), np.zeros((2, 2))
            worst, it = converge_goals(arm.frames, arm.joint_types, q, arm.lower, arm.upper,
                                       table, NO_COLLISION, m, 1e-9, 30, errors, give_up)
            runs.append((q, worst, it))
        (q_full, worst_full, it_full), (q_cut, worst_cut, it_cut) = runs
        assert it_cut <= it_full
        if worst_cut <= 1e-9:
            assert np.array_equal(q_cut, q_full)
        stopped += worst_full > 1e-9 and it_cut < it_full
    assert stopped > 0


def test_a_start_that_may_give_up_repairs_for_a_few_steps_only():
    """With ``give_up`` a start whose rows converged but whose clearance is violated repairs
    for at most REPAIR_STEPS steps; without it (an x0 start) for up to max_iter. The rows
    converge alike either way (no distances before they do)."""
    from pathlib import Path

    from eosma import Scene
    from eosma.collision.distance import NO_COLLISION
    from eosma.ik.goal_lm import REPAIR_STEPS, converge_goals

    arm = get_robot("panda")
    scene = Scene.from_yaml(Path(__file__).parents[1] / "data" / "motion_bench_maker" /
                            "cage.yml")
    clear = goals.Clearance(scene, margin=0.01)
    coll = clear.arrays(arm)
    rng = np.random.default_rng(3)
    longer = 0
    for _ in range(60):
        T = arm.fk(arm.random_q(rng))
        bare = [goals.Pose(T)]
        table0, table = goal_table(bare, arm.lower, arm.upper), goal_table(
            [*bare, clear], arm.lower, arm.upper)
        start = arm.random_q(rng)
        q0 = start.copy()
        worst0, rows = converge_goals(arm.frames, arm.joint_types, q0, arm.lower, arm.upper,
                                      table0, NO_COLLISION, 6, 1e-9, 30, np.zeros((1, 2)),
                                      True)
        if not worst0 <= 1e-9:
            continue
        steps = {}
        for give_up in (False, True):
            _, it = converge_goals(arm.frames, arm.joint_types, start.copy(), arm.lower,
                                   arm.upper, table, coll, 6, 1e-9, 30, np.zeros((2, 2)),
                                   give_up)
            steps[give_up] = it - rows
        assert steps[True] <= REPAIR_STEPS and steps[False] <= 30
        longer += steps[False] > REPAIR_STEPS
    assert longer > 0  # some repairs would have run longer
