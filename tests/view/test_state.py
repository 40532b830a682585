"""The viewer's state without a browser (no viser needed): moving the target solves from the
shown joints and follows their branch, a target out of reach leaves the arm, the goal
toggles, forward kinematics, the other IK branches and path playback."""

from __future__ import annotations

import zlib

import numpy as np
import pytest

from eosma.cli import main
from eosma.collision.place import body_frames
from eosma.goals import Axis
from eosma.kinematics import get_robot
from eosma.view.path_data import as_path, read_path_csv
from eosma.view.state import BRANCH_GAP, Goals, ViewerState

TOL = 1e-9


def _rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _inside(chain, rng):
    """A joint vector well inside the limits (away from them, so a drag has room)."""
    return chain.lower + (0.25 + 0.5 * rng.random(chain.dof)) * (chain.upper - chain.lower)


def _reached(chain, q, T):
    F = chain.fk(q)
    return (np.abs(F[:3, 3] - T[:3, 3]).max() < 10 * TOL
            and np.abs(F[:3, :3] - T[:3, :3]).max() < 10 * TOL)


@pytest.mark.parametrize("robot", ["panda", "iiwa14", "paper7dof"])
def test_a_smooth_drag_is_followed_on_one_branch(robot):
    """50 small moves of the target, along the tool poses of a random joint curve (so each is
    reachable): each is reached exactly, and the joints move by little each time (the shown
    q's branch, never a jump to another)."""
    rng = np.random.default_rng(zlib.crc32(robot.encode()))
    chain = get_robot(robot)
    q0 = _inside(chain, rng)
    st = ViewerState(chain, q=q0)
    velocity = rng.uniform(-1.0, 1.0, chain.dof) * 0.006  # rad a move
    for k in range(1, 51):
        T = chain.fk(q0 + k * velocity)
        before = st.q.copy()
        status = st.move_target(T)
        assert status.success, status.text()
        assert _reached(chain, st.q, T)
        assert status.position_error < TOL and status.rotation_error < TOL
        assert np.abs(st.q - before).max() < 0.1  # rad: no branch jump
    np.testing.assert_array_equal(st.target, T)


def test_a_target_out_of_reach_leaves_the_arm_and_says_so(rng):
    chain = get_robot("panda")
    st = ViewerState(chain, q=_inside(chain, rng))
    q = st.q.copy()
    T = st.tool().copy()
    direction = rng.normal(size=3)
    T[:3, 3] = 2.0 * chain.reach * direction / np.linalg.norm(direction)
    status = st.move_target(T)
    assert not status.success
    np.testing.assert_array_equal(st.q, q)
    assert "NOT REACHED" in status.text() and "reach" in status.text()
    np.testing.assert_array_equal(st.target, T)  # the target stays where it was put


def test_joint_values_show_forward_kinematics_clipped_into_the_limits(rng):
    chain = get_robot("iiwa14")
    st = ViewerState(chain)
    q = chain.random_q(rng)
    q[2] = chain.upper[2] + 0.5
    st.set_joints(q)
    q[2] = chain.upper[2]
    np.testing.assert_array_equal(st.q, q)
    np.testing.assert_allclose(st.target, chain.fk(q), atol=1e-15)
    F = st.frames()
    np.testing.assert_allclose(F, body_frames(chain, q))
    assert st.status.success and st.status.source == "joints"


def test_free_roll_reaches_the_position_and_axis_whatever_the_roll(rng):
    """A target turned about its own z axis: with free roll the position and the tool's z
    axis are reached exactly; the roll is left free (the joints need not turn the wrist)."""
    chain = get_robot("panda")
    st = ViewerState(chain, q=_inside(chain, rng), goals=Goals(free_roll=True))
    T = st.tool().copy()
    T[:3, 3] += 0.01 * rng.normal(size=3)
    T[:3, :3] = T[:3, :3] @ _rot_z(rng.uniform(0.5, 2.5))
    status = st.move_target(T)
    assert status.success, status.text()
    F = chain.fk(st.q)
    assert np.abs(F[:3, 3] - T[:3, 3]).max() < 10 * TOL
    assert np.abs(F[:3, 2] - T[:3, 2]).max() < 1e-8
    assert status.rotation_error < 1e-8  # the axis's angle, as the panel shows it
    arg, goals = st.goal_list(T)
    assert np.shape(arg) == (3,) and isinstance(goals[0], Axis)


@pytest.mark.parametrize("toggle", ["manipulability", "limit_margin"])
def test_a_cost_toggle_changes_the_answer_and_keeps_the_pose(rng, toggle):
    chain = get_robot("iiwa14")
    q0 = _inside(chain, rng)
    T = chain.fk(chain.random_q(rng))
    plain = ViewerState(chain, q=q0)
    assert plain.move_target(T).success
    st = ViewerState(chain, q=q0, goals=Goals(**{toggle: True}))
    status = st.move_target(T)
    assert status.success, status.text()
    assert _reached(chain, st.q, T)
    assert np.abs(st.q - plain.q).max() > 1e-6  # the cost moved it along the self-motion
    assert st.goals.labels() == [toggle.replace("_", " ")]


@pytest.mark.parametrize("robot", ["panda", "iiwa14"])
def test_branches_are_distinct_exact_solutions_and_one_can_be_picked(robot, rng):
    chain = get_robot(robot)
    st = ViewerState(chain, q=_inside(chain, rng))
    T = chain.fk(chain.random_q(rng))
    assert st.move_target(T).success
    shown = st.q.copy()
    found = st.find_branches(seed=int(rng.integers(1000)))
    assert len(found) >= 2
    for k, q in enumerate(found):
        assert _reached(chain, q, T) and chain.within_limits(q)
        assert np.abs(q - shown).max() > BRANCH_GAP
        for other in found[:k]:
            assert np.abs(q - other).max() > BRANCH_GAP
    gaps = [np.abs(q - shown).max() for q in found]
    assert gaps == sorted(gaps)  # nearest first
    pick = found[1].copy()
    status = st.pick_branch(1)
    assert status.success and status.source == "branch"
    np.testing.assert_array_equal(st.q, pick)
    np.testing.assert_array_equal(st.branches[1], shown)  # the old one takes its place
    with pytest.raises(IndexError):
        st.pick_branch(len(st.branches))
    T2 = st.tool().copy()
    T2[2, 3] += 0.001
    st.move_target(T2)
    assert st.branches == []  # a new target: its branches are not known yet


def test_a_path_csv_of_eosma_path_plays_back(tmp_path, capsys):
    out = tmp_path / "p"
    argv = ["path", "--robot", "panda", "--start", "0.4", "-0.2", "0.5", "0", "0", "0",
            "--end", "0.4", "0.2", "0.5", "0", "0", "0", "--steps", "12", "--seed", "3",
            "--out", str(out), "--angle-unit", "deg", "--dt", "0.1"]
    assert main(argv) == 0
    capsys.readouterr()
    chain = get_robot("panda")
    data = read_path_csv(out / "path.csv", chain)
    assert data.length == 12 and data.dt == pytest.approx(0.1)
    st = ViewerState(chain, path=out / "path.csv")
    assert st.path_index == 0
    for i in (5, 11, 40, -3):
        status = st.set_path_index(i)
        k = min(max(i, 0), 11)
        assert st.path_index == k and status.success
        assert status.text() == f"path pose {k}"  # a recorded answer: no NaN errors shown
        np.testing.assert_allclose(st.q, data.q[k])
        np.testing.assert_allclose(st.target, chain.fk(data.q[k]))
    assert read_path_csv(out / "path.csv", get_robot("panda")).reconfigurations == ()


def test_reconfigurations_are_the_steps_over_the_limit(rng):
    """Random smooth joint paths with jumps put in at random poses: exactly those poses are
    marked (steps over 7°, the rule of solve_path without dt or max_step)."""
    chain = get_robot("iiwa14")
    for _ in range(5):
        q = chain.random_q(rng) + np.cumsum(rng.uniform(-0.01, 0.01, (30, chain.dof)), axis=0)
        jumps = sorted(rng.choice(np.arange(1, 30), size=3, replace=False).tolist())
        for i in jumps:
            q[i:, int(rng.integers(chain.dof))] += rng.choice([-1, 1]) * rng.uniform(0.2, 1.0)
        data = as_path(q, chain)
        assert list(data.reconfigurations) == jumps


def test_bad_inputs_are_clear_errors(tmp_path):
    chain = get_robot("panda")
    with pytest.raises(ValueError, match="7 joints"):
        ViewerState(chain, path=np.zeros((4, 6)))
    bad = tmp_path / "bad.csv"
    bad.write_text("index,success,q1_rad,q2_rad\n0,true,0,0\n")
    with pytest.raises(ValueError, match="2 joints, panda has 7"):
        read_path_csv(bad, chain)
    with pytest.raises(TypeError, match="Scene"):
        ViewerState(chain, scene="table.yml")
    with pytest.raises(ValueError, match="4×4"):
        ViewerState(chain).move_target(np.eye(3))
