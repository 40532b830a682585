"""solve_path's whole-path smoothing (eosma.ik.path_smooth): the kernel's linear algebra
against dense NumPy, and its promises on random paths of three arms."""

import math

import numpy as np
import pytest

from eosma import get_robot, solve_ik, solve_path
from eosma.ik import path_smooth
from eosma.kinematics._kernels import fk_jacobian
from tests.ik.test_fast_ik import _check_solutions


def _jacobian(chain, q):
    T, J = np.empty((3, 4)), np.empty((6, chain.dof))
    fk_jacobian(chain.frames, chain.joint_types, q, T, J)
    return J


@pytest.mark.parametrize("m", [6, 3])
def test_null_basis_is_orthonormal_and_in_the_null_space(m):
    for robot in ("panda", "iiwa14", "paper7dof"):
        chain = get_robot(robot)
        for q in chain.random_q(np.random.default_rng(61), 20):
            J = _jacobian(chain, q)
            N = np.empty((chain.dof, chain.dof - m))
            assert path_smooth.null_basis(J, m, N, np.empty((m, m)), np.empty((m, m)),
                                          np.empty((chain.dof, chain.dof)))
            assert np.allclose(N.T @ N, np.eye(chain.dof - m), atol=1e-12)
            assert np.abs(J[:m] @ N).max() < 1e-10


def test_sweep_step_solves_the_damped_least_squares_problem():
    """The block-Thomas step equals the dense least-squares minimiser of
    Σ‖q_k + N_k s_k − q_{k−1} − N_{k−1} s_{k−1}‖² + λ Σ‖s_k‖² (fixed poses: s = 0)."""
    rng = np.random.default_rng(62)
    K, n, r, lam = 9, 7, 2, 0.3
    Q = rng.normal(size=(K, n))
    Nb = np.stack([np.linalg.qr(rng.normal(size=(n, r)))[0] for _ in range(K)])
    fixed = np.zeros(K, dtype=bool)
    fixed[[0, 4, 5]] = True
    X = np.empty((K, n))
    assert path_smooth._sweep_step(Q, Nb, fixed, lam, X)
    free = np.flatnonzero(~fixed)
    rows, rhs = [], []
    for k in range(1, K):
        if fixed[k] and fixed[k - 1]:
            continue
        block = np.zeros((n, r * free.size))
        for kk, sign in ((k, 1.0), (k - 1, -1.0)):
            if not fixed[kk]:
                i = int(np.flatnonzero(free == kk)[0])
                block[:, r * i:r * (i + 1)] = sign * Nb[kk]
        rows.append(block)
        rhs.append(-(Q[k] - Q[k - 1]))
    A = np.vstack([*rows, math.sqrt(lam) * np.eye(r * free.size)])
    b = np.concatenate([*rhs, np.zeros(r * free.size)])
    s = np.linalg.lstsq(A, b, rcond=None)[0].reshape(free.size, r)
    expect = np.zeros((K, n))
    for i, k in enumerate(free):
        expect[k] = Nb[k] @ s[i]
    assert np.allclose(X, expect, atol=1e-12)


def _sine_around_centre(chain, count, rng):
    """The benchmark's path family: 0.4 rad sines around the middle of the limits (near the
    iiwa's stretched singularity, where greedy tracking drifts most)."""
    f, phase = rng.uniform(0.5, 1.5, chain.dof), rng.uniform(0, 2 * math.pi, chain.dof)
    t = np.linspace(0.0, 1.0, count)[:, None]
    return (chain.lower + chain.upper) / 2 + 0.4 * np.sin(2 * math.pi * t * f + phase)


def _energy(q0, Q):
    return float((np.diff(np.vstack([q0, Q]), axis=0) ** 2).sum())


@pytest.mark.parametrize("robot", ["iiwa14", "paper7dof", "panda"])
def test_smoothing_keeps_every_pose_and_never_adds_motion(robot):
    chain = get_robot(robot)
    rng = np.random.default_rng(63)
    better = 0
    for _ in range(4):
        Q = _sine_around_centre(chain, 300, rng)
        T = chain.fk(Q)
        greedy = solve_path(chain, T, q0=Q[0], seed=0, smooth=False)
        res = solve_path(chain, T, q0=Q[0], seed=0)
        assert res.success.all() == greedy.success.all()
        ok = res.success
        _check_solutions(chain, res.q[ok], T[ok])
        if res.stage == "greedy":  # pose 0 stays as solved from q0
            assert np.array_equal(res.q[0], greedy.q[0])
        assert _energy(Q[0], res.q) <= _energy(Q[0], greedy.q) + 1e-15
        assert np.all(res.position_error[ok] <= 1e-9) and np.all(res.rotation_error[ok] <= 1e-9)
        if res.stage == "global" or res.settings["smooth_sweeps"] > 0:
            better += 1
            assert _energy(Q[0], res.q) < _energy(Q[0], greedy.q)
        else:  # not smoothed: the greedy answer, bit for bit
            assert np.array_equal(res.q, greedy.q)
    if robot == "iiwa14":  # these paths pass its stretched singularity: the greedy pass jumps
        assert better >= 2


def test_smoothing_spreads_the_iiwa_jumps():
    """Over 12 random iiwa paths around its stretched singularity the greedy pass jumps (a
    step over twice the path's own largest step) on most; smoothing removes a good share of
    those jumps (measured here: 12 greedy paths over 2×, 7 smoothed; the rest change
    branch, which a local method cannot undo)."""
    chain = get_robot("iiwa14")
    rng = np.random.default_rng(64)
    greedy_over = smooth_over = 0
    for _ in range(12):
        Q = _sine_around_centre(chain, 400, rng)
        own = np.abs(np.diff(Q, axis=0)).max()
        T = chain.fk(Q)
        greedy_over += solve_path(chain, T, q0=Q[0], seed=0, smooth=False).max_step > 2 * own
        smooth_over += solve_path(chain, T, q0=Q[0], seed=0).max_step > 2 * own
    assert greedy_over >= 9
    assert smooth_over <= greedy_over - 4


def test_fixed_poses_stay_and_the_energy_falls():
    """The kernel on a greedy iiwa path that jumps, with pose 0 and a pose mid-way held."""
    from eosma.ik.hybrid import _read_only
    from eosma.ik.target import as_pose_rows

    chain = get_robot("iiwa14")
    rng = np.random.default_rng(65)
    while True:
        Q = _sine_around_centre(chain, 200, rng)
        T = chain.fk(Q)
        greedy = solve_path(chain, T, q0=Q[0], seed=0, smooth=False)
        if greedy.success.all() and greedy.max_step > 2 * np.abs(np.diff(Q, axis=0)).max():
            break
    fixed = np.zeros(len(Q), dtype=bool)
    fixed[[0, 100]] = True
    P = greedy.q.copy()
    errors = np.full((len(Q), 2), np.nan)
    kept, e0, e1 = path_smooth.smooth_path(
        chain.frames, chain.joint_types, chain.lower, chain.upper,
        _read_only(as_pose_rows(T)[0]), True, 1e-9, P, fixed, 50, errors)
    assert kept > 0 and e1 < e0
    assert np.isclose(e0, path_smooth.path_energy(greedy.q, fixed))
    assert np.isclose(e1, path_smooth.path_energy(P, fixed))
    assert np.array_equal(P[fixed], greedy.q[fixed])
    assert np.isnan(errors[fixed]).all() and (errors[~fixed] <= 1e-9).all()
    _check_solutions(chain, P, T)


def test_a_pose_out_of_reach_splits_the_path():
    chain = get_robot("iiwa14")
    rng = np.random.default_rng(66)
    Q = _sine_around_centre(chain, 200, rng)
    T = chain.fk(Q)
    T[80, :3, 3] = [5.0, 0.0, 0.0]  # out of reach
    res = solve_path(chain, T, q0=Q[0], seed=0, max_failures=5)
    assert not res.success[80] and res.success[:80].all() and res.success[81:].all()
    assert 80 in [d.index for d in res.discontinuities]
    _check_solutions(chain, res.q[res.success], T[res.success])


def test_smooth_must_be_a_bool():
    chain = get_robot("panda")
    T = chain.fk(chain.random_q(np.random.default_rng(66), 3))
    with pytest.raises(TypeError, match="smooth must be True or False"):
        solve_path(chain, T, q0=chain.random_q(np.random.default_rng(0)), smooth="yes")
    with pytest.raises(TypeError, match="smooth must be True or False"):
        solve_path(chain, T, q0=chain.random_q(np.random.default_rng(0)), smooth=None)


def test_a_slow_refinement_from_a_near_q_ref_stays_on_its_branch():
    """Tracking a random joint walk with q_ref = the previous answer: wherever plain LM from
    q_ref converges, but needs more than the short budget of steps, the answer still comes
    from q_ref (not from a fallback start), as near as that LM run's."""
    from eosma.ik import hybrid
    from eosma.ik.lm_kernels import converge

    chain = get_robot("panda")
    rng = np.random.default_rng(np.random.SeedSequence(2022).spawn(8)[4].spawn(4)[0])
    lo, hi = chain.lower, chain.upper
    slow = 0
    for _ in range(2):
        q = chain.random_q(rng)
        d = rng.uniform(-1.0, 1.0, chain.dof)
        d /= np.abs(d).max()
        prev, walk = q, []
        for _ in range(100):
            d[(q + 0.01 * d < lo) | (q + 0.01 * d > hi)] *= -1.0
            q = q + 0.01 * d
            walk.append(q)
        for T in chain.fk(np.array(walk)):
            lm = prev.copy()
            pos, ang, steps = converge(chain.frames, chain.joint_types, lm, lo, hi,
                                       np.ascontiguousarray(T[None, :3]), np.int64(-1), True,
                                       1e-9, np.int64(hybrid.LONG_LM_STEPS))
            res = solve_ik(chain, T, q_ref=prev, seed=0)
            if pos <= 1e-9 and ang <= 1e-9 and steps > hybrid.LM_STEPS:
                slow += 1
                assert res.found_from == "q_ref"
                assert np.linalg.norm(res.q - prev) <= np.linalg.norm(lm - prev) + 1e-9
            prev = res.q
    assert slow >= 1  # the walk has such a pose (the first case has one at step 64)


def test_smoothing_gives_the_same_path_on_any_number_of_threads():
    """The sweeps' per-pose parts run over numba's threads; each pose's bases and projection
    depend on that pose alone, so one thread and all threads give identical paths."""
    import numba

    chain = get_robot("iiwa14")
    rng = np.random.default_rng(65)
    Q = _sine_around_centre(chain, 300, rng)
    T = chain.fk(Q)
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = solve_path(chain, T, q0=Q[0], seed=0)
    finally:
        numba.set_num_threads(threads)
    every = solve_path(chain, T, q0=Q[0], seed=0)
    assert one.settings["smooth_sweeps"] > 0
    assert np.array_equal(one.q, every.q)
    assert np.array_equal(one.position_error, every.position_error)
