"""Poses mean what the user means: a 6-number paper pose names the four rotations of its
Eq. 26 triple (any of them is reached), other forms one rotation; unit mistakes are refused."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from eosma import Pose, get_robot, solve_ik, solve_ik_batch
from eosma.kinematics import euler_eq26, matrix_to_quaternion, rotation_error
from eosma.kinematics.orientation import eq26_rotations

ROBOTS = ["paper7dof", "panda", "iiwa14"]


def test_the_four_rotations_of_a_triple_give_it_back():
    rng = np.random.default_rng(0)
    angles = rng.uniform(-1.5, 1.5, (200, 3))
    R = eq26_rotations(angles)
    assert R.shape == (200, 4, 3, 3)
    assert np.abs(euler_eq26(R) - angles[:, None, :]).max() < 1e-12
    for k in range(200):  # four distinct rotations
        gaps = [rotation_error(R[k, i], R[k, j]) for i in range(4) for j in range(i)]
        assert min(gaps) > 1e-3


@pytest.mark.parametrize("robot", ROBOTS)
def test_paper_poses_from_fk_solve_under_the_default(robot):
    """FK + Eq. 26 on random joints, as the paper makes its poses: solved, with the Eq. 26
    angles and position of the answer those of the target, and the reached rotation one of
    the four and the answer's own."""
    chain = get_robot(robot)
    T = chain.fk(chain.random_q(np.random.default_rng(7), 300))
    six = np.column_stack([T[:, :3, 3], euler_eq26(T)])
    batch = solve_ik_batch(chain, six, seed=3)
    assert batch.success.mean() >= 0.99
    ok = batch.success
    F = chain.fk(batch.q[ok])
    assert np.abs(F[:, :3, 3] - six[ok, :3]).max() < 1e-8
    assert np.abs(euler_eq26(F) - six[ok, 3:]).max() < 1e-7
    assert set(np.unique(batch.rotation_index[ok])) <= {0, 1, 2, 3}
    for i in np.flatnonzero(ok)[:20]:
        res = solve_ik(chain, six[i], seed=int(i))
        assert res.success
        assert rotation_error(chain.fk(res.q), res.reached_rotation) < 1e-8
        assert any(np.allclose(res.reached_rotation, R) for R in eq26_rotations(six[i, 3:]))


def test_the_fk_example_reaches_the_flange_down_rotation():
    chain = get_robot("panda")
    T = chain.fk([0, 0, 0, -1, 0, 1, 0])
    res = solve_ik(chain, np.r_[T[:3, 3], euler_eq26(T)], seed=0)
    assert res.success and rotation_error(chain.fk(res.q), T) < 1e-8


@pytest.mark.parametrize("robot", ROBOTS)
def test_quaternion_rpy_euler_and_rotation_poses_reach_their_one_rotation(robot):
    chain = get_robot(robot)
    rng = np.random.default_rng(11)
    for T in chain.fk(chain.random_q(rng, 5)):
        p, R = T[:3, 3], Rotation.from_matrix(T[:3, :3])
        for pose in (Pose.from_quaternion(p, matrix_to_quaternion(T)), Pose.from_rotation(p, R),
                     Pose.from_rpy(p, R.as_euler("xyz", degrees=True), degrees=True),
                     Pose.from_euler(p, "ZYX", R.as_euler("ZYX")), Pose.from_matrix(T)):
            assert pose.rotations.shape == (1, 3, 3)
            res = solve_ik(chain, pose, seed=1)
            assert res.success, pose.convention
            assert rotation_error(chain.fk(res.q), T) < 1e-8


def test_rpy_is_roll_pitch_yaw_about_fixed_axes():
    r, p, y = 0.3, -0.2, 1.1
    pose = Pose.from_rpy([0, 0, 0], [r, p, y])
    Rz = Rotation.from_euler("z", y).as_matrix()
    Ry = Rotation.from_euler("y", p).as_matrix()
    Rx = Rotation.from_euler("x", r).as_matrix()
    assert np.allclose(pose.rotations[0], Rz @ Ry @ Rx)


@pytest.mark.parametrize("target", [[0.4, 0.1, 0.5, 90, 0, 0], [0.4, 0.1, 0.5, 0.1, 2.0, 0],
                                    [0.4, 0.1, 0.5, 10, 5, 0]])
def test_degrees_given_as_radians_are_refused(target):
    chain = get_robot("panda")
    for method in ("EOSMA-LM", "EOSMA"):
        with pytest.raises(ValueError, match="angle_unit='deg'"):
            solve_ik(chain, target, method=method)
    with pytest.raises(ValueError, match="row 1"):
        solve_ik_batch(chain, [[0.4, 0.1, 0.5, 0, 0, 0], target])


@pytest.mark.parametrize("bad", [
    lambda: Pose.from_quaternion([0, 0, 0], [1, 1, 0, 0]),
    lambda: Pose.from_euler([0, 0, 0], "xyq", [0, 0, 0]),
    lambda: Pose.from_matrix(np.ones((4, 4))),
    lambda: Pose.from_rotation([0, 0, 0], np.diag([1.0, 1.0, -1.0])),
    lambda: Pose.from_eq26([0, 0, 0], [2.0, 0, 0]),
    lambda: Pose.position_only([0, np.nan, 0]),
])
def test_bad_poses_are_refused(bad):
    with pytest.raises(ValueError):
        bad()


def test_paper_methods_take_a_paper_pose_by_eq30():
    chain = get_robot("paper7dof")
    T = chain.fk(chain.random_q(np.random.default_rng(5)))
    six = np.r_[T[:3, 3], euler_eq26(T)]
    res = solve_ik(chain, six, method="EOSMA", seed=0, max_failures=3)
    assert res.settings["metric"] == "euler"
    assert res.reached_rotation is not None
    assert res.rotation_error == pytest.approx(rotation_error(chain.fk(res.q),
                                                              res.reached_rotation))


def test_rotation_error_is_the_angle_and_leaves_its_arguments_writeable():
    """It reads the target through a read-only view (one compile with the IK objective's
    types), not by changing the caller's arrays; 3×3 and 4×4 forms agree."""
    rots = Rotation.random(6, random_state=4)
    for a, b in zip(rots[:3], rots[3:], strict=True):
        R, R0 = a.as_matrix(), b.as_matrix()
        T0 = np.eye(4)
        T0[:3, :3] = R0
        expected = (b.inv() * a).magnitude()
        assert abs(rotation_error(R, R0) - expected) < 1e-12
        assert abs(rotation_error(R, T0) - expected) < 1e-12
        assert R.flags.writeable and R0.flags.writeable and T0.flags.writeable
