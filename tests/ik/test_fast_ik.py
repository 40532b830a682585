"""EOSMA-LM's promises: exact, closest, seed-first, batches and paths that do not depend on
how they are cut, bad rows reported per row. Poses come from FK of random joints."""

import numpy as np
import pytest

from eosma import get_robot, solve_ik, solve_ik_batch, solve_path, straight_line
from eosma.ik import get_ik_method, hybrid, ik_method_names
from eosma.kinematics import rotation_error

ROBOTS = ["paper7dof", "panda", "iiwa14"]


def _check_solutions(chain, Q, T, tol=1e-9):
    """Every row of Q reaches its pose by the library's FK, inside the limits."""
    F = chain.fk(Q)
    for k in range(len(Q)):
        assert np.linalg.norm(F[k, :3, 3] - T[k, :3, 3]) <= tol
        assert rotation_error(F[k], T[k]) <= 1.5 * tol
        assert chain.within_limits(Q[k])


@pytest.mark.parametrize("robot", ROBOTS)
def test_q_ref_that_reaches_the_pose_is_returned(robot):
    chain = get_robot(robot)
    rng = np.random.default_rng(31)
    for q in chain.random_q(rng, 15):
        res = solve_ik(chain, chain.fk(q), q_ref=q, seed=1)
        assert res.success and res.found_from == "q_ref"
        assert np.max(np.abs(res.q - q)) <= 1e-6


@pytest.mark.parametrize("robot", ROBOTS)
def test_warm_start_is_refined_first(robot):
    chain = get_robot(robot)
    rng = np.random.default_rng(32)
    q = chain.random_q(rng)
    x0 = np.clip(q + 0.02, chain.lower, chain.upper)
    res = solve_ik(chain, chain.fk(q), x0=x0, seed=2)
    assert res.success and res.found_from == "x0"
    assert np.max(np.abs(res.q - q)) < 0.2  # the branch of x0, not some far solution


def test_q_ref_gives_the_closer_of_two_solutions():
    chain = get_robot("panda")
    rng = np.random.default_rng(33)
    closer = 0
    for q in chain.random_q(rng, 10):
        ref = np.clip(q + rng.uniform(-0.1, 0.1, chain.dof), chain.lower, chain.upper)
        free = solve_ik(chain, chain.fk(q), seed=3)
        near = solve_ik(chain, chain.fk(q), q_ref=ref, seed=3)
        assert near.success
        closer += np.linalg.norm(near.q - ref) <= np.linalg.norm(free.q - ref) + 1e-12
        assert np.linalg.norm(near.q - ref) <= np.linalg.norm(q - ref) + 1e-6
    assert closer == 10


def test_time_is_the_whole_call_and_settings_are_reported():
    res = solve_ik("iiwa14", get_robot("iiwa14").fk(np.full(7, 0.3)), seed=0)
    assert res.time_s >= res.kernel_time_s > 0
    assert res.settings["tol"] == 1e-9 and res.settings["method"] == "EOSMA-LM"
    paper = solve_ik("paper7dof", [0.5, -0.75, 0.75], method="EOSMA", seed=0, max_failures=1,
                     max_iter=5)
    assert paper.settings["preset"] == "scenario1" and paper.settings["max_iter"] == 5
    assert paper.settings["pop_size"] == 50 and paper.settings["q"] == 0.0


def test_method_registry():
    names = ik_method_names()
    assert names[0] == "EOSMA-LM" and "EOSMA" in names and "MOEOSMA" not in names
    assert "x0" in get_ik_method("eosma-lm").keywords
    with pytest.raises(ValueError, match="multi-objective"):
        get_ik_method("MOEOSMA")
    with pytest.raises(ValueError, match="not a keyword of EOSMA-LM"):
        solve_ik("panda", [0.4, 0.1, 0.5], pop_size=10)


@pytest.mark.parametrize("robot", ["panda", "iiwa14"])
def test_batch_solves_every_row_and_does_not_depend_on_how_it_is_cut(robot, monkeypatch):
    import numba

    chain = get_robot(robot)
    T = chain.fk(chain.random_q(np.random.default_rng(34), 300))
    full = solve_ik_batch(chain, T, seed=9)
    assert full.success.all()
    _check_solutions(chain, full.q, T)
    prefix = solve_ik_batch(chain, T[:37], seed=9)
    assert np.array_equal(prefix.q, full.q[:37])
    monkeypatch.setattr(hybrid, "BATCH_CHUNK", 16)
    chunked = solve_ik_batch(chain, T, seed=9)
    assert np.array_equal(chunked.q, full.q)
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one_thread = solve_ik_batch(chain, T, seed=9)
    finally:
        numba.set_num_threads(threads)
    assert np.array_equal(one_thread.q, full.q)
    other_seed = solve_ik_batch(chain, T, seed=10)
    assert other_seed.success.all()


def test_batch_takes_per_row_warm_starts_and_positions():
    chain = get_robot("panda")
    Q = chain.random_q(np.random.default_rng(35), 50)
    T = chain.fk(Q)
    res = solve_ik_batch(chain, T, q_ref=Q, seed=1)
    assert np.max(np.abs(res.q - Q)) <= 1e-6 and set(res.found_from) == {"q_ref"}
    pos = solve_ik_batch(chain, T[:, :3, 3], seed=1)
    assert pos.mode == "position" and pos.success.all()
    assert np.all(np.isnan(pos.rotation_error))
    F = chain.fk(pos.q)
    assert np.max(np.linalg.norm(F[:, :3, 3] - T[:, :3, 3], axis=1)) <= 1e-9


def test_batch_reports_bad_rows_and_solves_the_rest():
    chain = get_robot("iiwa14")
    T = chain.fk(chain.random_q(np.random.default_rng(36), 6))
    T[1, 0, 3] = np.nan
    T[3, :3, :3] = np.diag([1.0, 1.0, -1.0])
    T[4, :3, 3] = (3.0, 0.0, 0.5)  # far out of reach
    res = solve_ik_batch(chain, T, seed=0, max_failures=5)
    assert list(res.success) == [True, False, True, False, False, True]
    assert "NaN" in res.reason[1] and "not a rotation" in res.reason[3]
    assert "beyond the arm's reach" in res.reason[4] and np.isnan(res.q[4]).all()  # refused
    _check_solutions(chain, res.q[[0, 2, 5]], T[[0, 2, 5]])
    assert all(len(row["q"]) == 7 for row in res.rows())


@pytest.mark.parametrize("bad", [
    {"targets": np.zeros((3, 5))}, {"targets": np.zeros((0, 3))},
    {"targets": np.zeros((2, 3)), "x0": np.zeros((3, 7))},
    {"targets": np.zeros((2, 3)), "q_ref": np.zeros(6)},
    {"targets": np.zeros((2, 3)), "tol": -1.0}, {"targets": np.zeros((2, 3)), "seed": -3},
    {"targets": np.zeros((2, 3)), "x0": [np.nan] * 7},
])
def test_batch_bad_input_gives_clear_errors(bad):
    with pytest.raises((ValueError, TypeError)):
        solve_ik_batch("iiwa14", **bad)


def _sine_path(chain, count, rng):
    """A smooth joint path of amplitude 0.3 rad around a random centre inside the limits."""
    centre = chain.lower + 0.3 + rng.random(chain.dof) * (chain.upper - chain.lower - 0.6)
    f = rng.uniform(0.5, 1.5, chain.dof)
    phase = rng.uniform(0, 2 * np.pi, chain.dof)
    t = np.linspace(0.0, 1.0, count)[:, None]
    return centre + 0.3 * np.sin(2 * np.pi * f * t + phase)


@pytest.mark.parametrize("robot", ROBOTS)
def test_path_reaches_every_pose_with_steps_like_the_paths_own(robot):
    """Each answer is the closest to the previous one that the local search finds, so its
    steps are those of the poses; the answers may drift along the self-motion away from the
    joints that made the path (and then, near a limit or a singularity, a step can be larger:
    every such place over ``max_step`` is reported, see the next test)."""
    chain = get_robot(robot)
    Q = _sine_path(chain, 400, np.random.default_rng(37))
    T = chain.fk(Q)
    res = solve_path(chain, T, q0=Q[0], seed=0)
    assert res.success.all()
    _check_solutions(chain, res.q, T)
    own = np.linalg.norm(np.diff(Q, axis=0), axis=1)
    ours = np.linalg.norm(np.diff(res.q, axis=0), axis=1)
    assert np.median(ours / own) <= 1.5
    assert np.array_equal(res.steps, np.abs(np.diff(np.vstack([Q[0], res.q]), axis=0)).max(1))


def test_path_reports_a_jump_with_its_index():
    chain = get_robot("panda")
    rng = np.random.default_rng(38)
    Q = _sine_path(chain, 400, rng)
    Q[200:] = chain.random_q(rng)  # the poses jump to another place half way
    res = solve_path(chain, chain.fk(Q), q0=Q[0], max_step=0.05, seed=0)
    assert [d.index for d in res.discontinuities] == [200]
    assert res.success.all() and res.steps[200] > 0.05


def test_straight_line_interpolates_position_and_rotation():
    chain = get_robot("panda")
    rng = np.random.default_rng(39)
    a, b = chain.fk(chain.random_q(rng, 2))
    P = straight_line(a, b, 11)
    assert np.allclose(P[0], a) and np.allclose(P[-1], b)
    assert np.allclose(P[5, :3, 3], 0.5 * (a[:3, 3] + b[:3, 3]))
    angles = [rotation_error(P[k], P[k + 1]) for k in range(10)]
    assert np.allclose(angles, angles[0], rtol=1e-6)
    assert np.isclose(sum(angles), rotation_error(a, b), rtol=1e-6)
    res = solve_path(chain, P, q0=solve_ik(chain, a, seed=0).q, seed=0)
    assert res.success.all()


def test_same_seed_same_answer_for_seed_free_solves():
    chain = get_robot("iiwa14")
    T = chain.fk(chain.random_q(np.random.default_rng(40), 5))
    for pose in T:
        a, b = solve_ik(chain, pose, seed=77), solve_ik(chain, pose, seed=77)
        assert np.array_equal(a.q, b.q)
    runs = {solve_ik(chain, T[0], seed=s).q.tobytes() for s in range(6)}
    assert len(runs) > 1  # the seed is used
