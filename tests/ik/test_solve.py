import numpy as np
import pytest

from eosma import get_robot, solve_ik
from eosma.ik import ik_problem


def test_position_targets_are_solved(arm, rng):
    for k in range(3):
        target = arm.fk(arm.random_q(rng))[:3, 3]
        res = solve_ik("paper7dof", target, method="EOSMA", seed=k)
        assert res.success and res.mode == "position"
        assert res.position_error < 1e-6 and res.within_limits
        assert res.orientation_error is None and res.rotation_error is None
        np.testing.assert_allclose(arm.fk(res.q)[:3, 3], target, atol=1e-6)


@pytest.mark.parametrize("metric", ["euler", "geodesic"])
def test_pose_targets_are_solved_by_both_metrics(arm, rng, metric):
    for k in range(2):
        T = arm.fk(arm.random_q(rng))
        res = solve_ik(arm, T, method="EOSMA", metric=metric, seed=100 + k)
        assert res.success and res.mode == "pose"
        assert res.fitness < 1e-6
        assert res.rotation_error < 1e-5 and res.position_error < 1e-5


def test_six_numbers_are_position_and_eq26_angles(arm):
    res = solve_ik(arm, [0.5, -0.75, 0.75, 0, 0, 0], method="EOSMA", metric="euler", seed=1)
    assert res.success and res.orientation_error < 1e-6


def test_restarts_follow_the_paper_rule():
    res = solve_ik("paper7dof", [0.3, 0.4, 0.5], method="EOSMA", seed=1,
                   success_threshold=1e-300, max_failures=3, max_iter=20)
    assert not res.success
    assert res.restarts == 2 and len(res.run_fitness) == 3
    assert res.fitness == min(res.run_fitness)
    assert "after 3 runs" in res.reason


def test_restart_seeds_differ_but_are_reproducible():
    a = solve_ik("paper7dof", [0.3, 0.4, 0.5], method="EOSMA", seed=9,
                 success_threshold=1e-300, max_failures=3, max_iter=20)
    b = solve_ik("paper7dof", [0.3, 0.4, 0.5], method="EOSMA", seed=9,
                 success_threshold=1e-300, max_failures=3, max_iter=20)
    assert a.run_fitness == b.run_fitness
    assert len(set(a.run_fitness)) == 3


def test_unreachable_target_returns_best_with_reason():
    res = solve_ik("paper7dof", [3.0, 0.0, 0.5], method="EOSMA", seed=0, max_failures=1)
    assert not res.success
    assert "beyond the arm's reach" in res.reason
    assert res.position_error == pytest.approx(res.fitness)
    assert res.position_error > 1.0


def test_penalty_eq31_adds_joint_distance(arm):
    q_ref = np.deg2rad([45, 0, 45, 0, 45, 0, 0])
    q = arm.random_q(np.random.default_rng(0))
    target = arm.fk(q)
    plain = ik_problem(arm, target, mode="pose")
    penal = ik_problem(arm, target, mode="pose", penalty=0.1, q_ref=q_ref)
    assert plain(q)[0] < 1e-15
    assert penal(q)[0] == pytest.approx(plain(q)[0] + 0.1 * np.linalg.norm(q - q_ref))


def test_penalty_prefers_the_closer_solution(arm):
    start = np.deg2rad([45, 0, 45, 0, 45, 0, 0])
    target = [0.5, -0.75, 0.75]
    far = solve_ik(arm, target, method="EOSMA", seed=3)
    near = solve_ik(arm, target, method="EOSMA", seed=3, penalty=1e-3, q_ref=start,
                    success_threshold=1.0)
    assert near.position_error < 1e-3
    assert np.linalg.norm(near.q - start) < np.linalg.norm(far.q - start)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"target": [0.1, 0.2]}, "3 numbers"),
        ({"target": [0.1, np.nan, 0.3]}, "NaN"),
        ({"target": [0.1, 0.2, 0.3], "mode": "pose"}, "orientation"),
        ({"target": [0.1, 0.2, 0.3], "mode": "dance"}, "unknown mode"),
        ({"target": [0.1, 0.2, 0.3], "method": "NOPE"}, "unknown IK method"),
        ({"target": [0.1, 0.2, 0.3], "max_failures": 0}, "max_failures"),
        ({"target": [0.1, 0.2, 0.3, 0, 0, 0], "penalty": 1e-3, "method": "EOSMA"}, "q_ref"),
        ({"target": [0.1, 0.2, 0.3], "max_iter": 5}, "not a keyword of EOSMA-LM"),
        ({"target": [0.1, 0.2, 0.3, 0, 0, 0], "metric": "euler"}, "geodesic"),
        ({"target": np.diag([1.0, 1.0, -1.0, 1.0])}, "not a rotation"),
        ({"target": [0.1, 0.2, 0.3], "robot": "nope"}, "unknown robot"),
    ],
)
def test_bad_input_gives_clear_errors(kwargs, message):
    robot = kwargs.pop("robot", "paper7dof")
    with pytest.raises(ValueError, match=message):
        solve_ik(robot, **kwargs)


@pytest.mark.parametrize("robot", ["paper7dof", "panda", "iiwa14"])
def test_hybrid_reaches_machine_precision_inside_limits(robot):
    chain = get_robot(robot)
    rng = np.random.default_rng(7)
    for k in range(8):
        T = chain.fk(chain.random_q(rng))
        res = solve_ik(chain, T, seed=k)
        assert res.method == "EOSMA-LM" and res.success and res.within_limits
        assert res.position_error < 1e-9 and res.rotation_error < 1e-9


def test_hybrid_unreachable_pose_fails_with_reason():
    res = solve_ik("panda", [2.0, 0.0, 0.5, 0, 0, 0], seed=0, max_failures=3)
    # beyond reach (issue 29): the named configuration, then one fallback start, not three
    assert not res.success and res.restarts == 1 and "beyond the arm's reach" in res.reason


def test_hybrid_q_ref_gives_a_closer_solution():
    chain = get_robot("paper7dof")
    start = np.deg2rad([45, 0, 45, 0, 45, 0, 0])
    target = np.eye(4)  # the demo's P2 with the one rotation Rx(0)·Ry(0)·Rz(0)
    target[:3, 3] = [0.5, -0.75, 0.75]
    free = [solve_ik(chain, target, seed=s) for s in range(4)]
    near = [solve_ik(chain, target, seed=s, q_ref=start) for s in range(4)]
    assert all(r.success for r in free + near)
    d_free = np.median([np.linalg.norm(r.q - start) for r in free])
    d_near = np.median([np.linalg.norm(r.q - start) for r in near])
    assert d_near < d_free


def test_jacobian_matches_finite_differences(rng):
    from eosma.kinematics._kernels import fk_jacobian
    from eosma.kinematics.orientation import rotation_error

    for robot in ("paper7dof", "panda"):
        chain = get_robot(robot)
        q = chain.random_q(rng)
        T = np.empty((3, 4))
        J = np.empty((6, 7))
        fk_jacobian(chain.frames, chain.joint_types, q, T, J)
        np.testing.assert_allclose(T, chain.fk(q)[:3], atol=1e-14)
        h = 1e-6
        for i in range(7):
            dq = np.zeros(7)
            dq[i] = h
            Tp, Tm = chain.fk(q + dq), chain.fk(q - dq)
            np.testing.assert_allclose((Tp[:3, 3] - Tm[:3, 3]) / (2 * h), J[:3, i], atol=1e-8)
            # angular velocity: Ṙ·Rᵀ = [ω]×
            W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ T[:3, :3].T
            np.testing.assert_allclose([W[2, 1], W[0, 2], W[1, 0]], J[3:, i], atol=1e-8)
        assert rotation_error(T, T) == 0.0
