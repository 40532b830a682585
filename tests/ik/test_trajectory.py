import numpy as np
import pytest

from eosma.cli import main
from eosma.kinematics import get_robot
from eosma.trajectory import joint_trajectory, quintic


def test_quintic_boundary_conditions_and_derivatives():
    q0, q1 = np.array([0.0, 1.0]), np.array([1.0, -1.0])
    t, q, qd, qdd = quintic(q0, q1, 2.0, 2001)
    np.testing.assert_allclose(q[0], q0)
    np.testing.assert_allclose(q[-1], q1)
    np.testing.assert_allclose(qd[[0, -1]], 0.0, atol=1e-12)
    np.testing.assert_allclose(qdd[[0, -1]], 0.0, atol=1e-12)
    dt = t[1] - t[0]
    np.testing.assert_allclose(np.gradient(q, dt, axis=0)[1:-1], qd[1:-1], atol=1e-5)
    np.testing.assert_allclose(np.gradient(qd, dt, axis=0)[1:-1], qdd[1:-1], atol=1e-4)
    # peak speed of the quintic blend is 15/8 of the mean speed
    assert np.abs(qd[:, 0]).max() == pytest.approx(15 / 8 * 1.0 / 2.0, rel=1e-6)


def test_trajectory_path_is_fk_of_the_samples():
    arm = get_robot("paper7dof")
    q0, q1 = np.zeros(7), np.full(7, 0.3)
    traj = joint_trajectory(arm, q0, q1, duration=1.0, steps=11)
    np.testing.assert_allclose(traj.path, arm.fk(traj.q)[:, :3, 3])
    with pytest.raises(ValueError, match="duration"):
        joint_trajectory(arm, q0, q1, duration=0.0)
    with pytest.raises(ValueError, match="7 joint values"):
        joint_trajectory(arm, q0[:3], q1)


def test_simulate_writes_figures_and_csv(tmp_path, capsys):
    out = tmp_path / "sim"
    code = main(["simulate", "--seed", "1", "--out", str(out), "--steps", "21"])
    text = capsys.readouterr().out
    assert code == 0 and "joint distance" in text
    for name in ("path", "angles", "velocities", "accelerations"):
        assert (out / f"{name}.png").stat().st_size > 5000
    data = np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1)
    assert data.shape == (21, 1 + 3 * 7 + 3)
    np.testing.assert_allclose(data[0, 1:8], np.deg2rad([45, 0, 45, 0, 45, 0, 0]))
