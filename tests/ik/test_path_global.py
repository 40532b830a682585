"""The global stage of solve_path (issue 28): the dynamic program against brute force, paths
with a known continuous solution on which the greedy pass jumps, a start chosen without q0,
a forced reconfiguration reported with its index and joint step, and reproducibility."""

import itertools
import math

import numpy as np
import pytest

from eosma import get_robot, solve_path
from eosma.ik.path_dp import best_chain


def _sine_path(chain, count, rng):
    """FK-able joint curve: sums of three sines, amplitude up to half of each joint's range."""
    half, mid = (chain.upper - chain.lower) / 2, (chain.upper + chain.lower) / 2
    amp = rng.uniform(0.0, 0.98, chain.dof) * half
    w = rng.dirichlet(np.ones(3), chain.dof)
    f = rng.uniform(0.25, 1.5, (chain.dof, 3))
    ph = rng.uniform(0, 2 * math.pi, (chain.dof, 3))
    t = np.linspace(0, 1, count)[:, None, None]
    return mid + amp * (w * np.sin(2 * math.pi * t * f + ph)).sum(-1)


@pytest.mark.parametrize("has_q0", [True, False])
def test_best_chain_is_the_brute_force_optimum(has_q0):
    rng = np.random.default_rng(5)
    for _ in range(20):
        K, M, n = 5, 3, 2
        C = rng.normal(size=(K, M, n))
        valid = rng.random((K, M)) < 0.8
        valid[:, 0] = True
        limit = np.full(n, 1.0)
        q0 = rng.normal(size=n)
        pick = np.zeros(K, dtype=np.int64)
        v, m = best_chain(C, valid, limit, q0, has_q0, pick)
        best = None
        for chain in itertools.product(range(M), repeat=K):
            if not all(valid[k, c] for k, c in enumerate(chain)):
                continue
            P = C[np.arange(K), chain]
            d = np.diff(P, axis=0)
            if has_q0:  # the first step, from q0, counts too
                d = np.vstack([P[:1] - q0, d])
            cost = (int((np.abs(d) > limit).any(axis=1).sum()),
                    float((d ** 2).sum()))
            if best is None or cost < best[0]:
                best = (cost, chain)
        assert (v, pytest.approx(m)) == best[0]
        assert tuple(pick) == best[1]


def _plain_chain(C, valid, limit, q0, has_q0):
    """The dynamic program without pruning: every pair, ties to the lower candidate."""
    K = C.shape[0]
    cost, back, prev = {}, {}, None
    for k in range(K):
        for b in np.flatnonzero(valid[k]):
            if prev is None:
                d = C[k, b] - q0
                cost[k, b] = ((int((np.abs(d) > limit).any()), float(d @ d)) if has_q0
                              else (0, 0.0))
                continue
            options = []
            for a in np.flatnonzero(valid[prev]):
                d = C[k, b] - C[prev, a]
                s = 0.0
                for x in d:
                    s += x * x
                v, m = cost[prev, a]
                options.append((v + int((np.abs(d) > limit).any()), m + s, a))
            v, m, a = min(options)
            cost[k, b], back[k, b] = (v, m), (prev, a)
        if valid[k].any():
            prev = k
    b = min(np.flatnonzero(valid[prev]), key=lambda c: (*cost[prev, c], c))
    pick, node = np.full(K, -1), (prev, b)
    while node is not None:
        pick[node[0]] = node[1]
        node = back.get(node)
    return cost[prev, b], pick


def test_best_chain_prunes_nothing_it_needs():
    """The pruned program (predecessors by cost, sums cut short once a step cannot win) picks
    what the plain one picks, ties included (duplicated candidates, empty layers)."""
    rng = np.random.default_rng(9)
    for _ in range(10):
        K, M, n = 40, 12, 3
        C = np.cumsum(rng.normal(0, 0.3, size=(K, M, n)), axis=0)
        C[:, M // 2:] = C[:, :M - M // 2]  # every candidate twice
        valid = rng.random((K, M)) < 0.7
        valid[rng.integers(1, K - 1)] = False
        limit = np.full(n, 0.5)
        q0 = C[0, 0] + rng.normal(0, 0.3, n)
        for has_q0 in (True, False):
            pick = np.zeros(K, dtype=np.int64)
            v, m = best_chain(C, valid, limit, q0, has_q0, pick)
            (v2, m2), pick2 = _plain_chain(C, valid, limit, q0, has_q0)
            assert (v, m) == (v2, m2)
            assert list(pick) == list(pick2)


@pytest.mark.parametrize("robot", ["iiwa14", "panda"])
def test_global_stage_removes_the_greedy_jumps(robot):
    """On random sine paths the greedy pass (smooth=False) jumps; the default keeps every pose
    at 1e-9 and has fewer paths with a step over twice the curve's own largest step (measured
    at 300 poses, seed 11: iiwa14 4 of 4 greedy, 0 global; panda 2 greedy, 0 global)."""
    chain = get_robot(robot)
    rng = np.random.default_rng(11)
    greedy_over = global_over = 0
    for _ in range(4):
        Q = _sine_path(chain, 300, rng)
        own = np.abs(np.diff(Q, axis=0)).max()
        T = chain.fk(Q)
        greedy = solve_path(chain, T, q0=Q[0], seed=0, smooth=False)
        res = solve_path(chain, T, q0=Q[0], seed=0)
        assert res.success.all()
        assert np.all(res.position_error <= 1e-9) and np.all(res.rotation_error <= 1e-9)
        assert np.allclose(chain.fk(res.q)[:, :3, :], T[:, :3, :], atol=1e-8)
        greedy_over += greedy.max_step > 2 * own
        global_over += res.max_step > 2 * own
        if res.stage == "global":
            assert res.reconfigurations == [] or len(res.reconfigurations) <= len(
                [s for s in np.abs(np.diff(np.vstack([Q[0], greedy.q]), axis=0)).max(1)
                 if s > np.deg2rad(7)])
    assert global_over < greedy_over or greedy_over == 0


def test_without_q0_the_start_is_chosen_and_the_seed_reproduces():
    chain = get_robot("iiwa14")
    Q = _sine_path(chain, 200, np.random.default_rng(12))
    T = chain.fk(Q)
    a = solve_path(chain, T, seed=3)
    b = solve_path(chain, T, seed=3)
    assert a.success.all() and np.array_equal(a.q, b.q)
    assert a.steps[0] == 0.0  # no q0: the first step is not counted


def test_a_forced_jump_is_one_reconfiguration_with_its_step():
    chain = get_robot("paper7dof")
    rng = np.random.default_rng(13)
    mid = (chain.lower + chain.upper) / 2
    Q = mid + 0.3 * (_sine_path(chain, 200, rng) - mid)
    Q[100:] = chain.random_q(rng)  # the poses jump half way: no continuous chain
    res = solve_path(chain, chain.fk(Q), q0=Q[0], seed=0, max_step=0.2)
    assert res.success.all()
    assert [r.index for r in res.reconfigurations] == [100]
    r = res.reconfigurations[0]
    assert np.allclose(r.step, res.q[100] - res.q[99]) and np.abs(r.step).max() > 0.2
    assert "max_step" in r.reason and [d.index for d in res.discontinuities] == [100]


def test_dt_gives_time_stamps_velocities_and_accelerations():
    """Central differences inside, second-order one-sided ones at the ends: exact on a
    quadratic in time, checked on a solved path's own q."""
    chain = get_robot("panda")
    Q = _sine_path(chain, 60, np.random.default_rng(14))
    res = solve_path(chain, chain.fk(Q), q0=Q[0], seed=0, dt=0.02)
    assert res.t is not None and res.qd is not None and res.qdd is not None
    np.testing.assert_allclose(res.t, 0.02 * np.arange(60))
    np.testing.assert_allclose(res.qd[1:-1], (res.q[2:] - res.q[:-2]) / 0.04)
    np.testing.assert_allclose(res.qd[0], (-3 * res.q[0] + 4 * res.q[1] - res.q[2]) / 0.04)
    np.testing.assert_allclose(res.qdd[1:-1], (res.qd[2:] - res.qd[:-2]) / 0.04)
    assert solve_path(chain, chain.fk(Q), q0=Q[0], seed=0).t is None
    with pytest.raises(ValueError, match="dt"):
        solve_path(chain, chain.fk(Q), q0=Q[0], dt=-1.0)


def test_dt_and_the_urdf_velocity_limits_give_per_joint_step_limits(tmp_path):
    from eosma.kinematics import Chain
    from eosma.kinematics.urdf import load_urdf

    joint = ('<joint name="{0}" type="revolute"><parent link="{1}"/><child link="{2}"/>'
             '<origin xyz="0 0 0.3"/><axis xyz="{3}"/>'
             '<limit lower="-2" upper="2" effort="1" {4}/></joint>')
    urdf = tmp_path / "arm.urdf"
    urdf.write_text('<robot name="r">' + "".join(f'<link name="l{i}"/>' for i in range(4))
                    + joint.format("j1", "l0", "l1", "0 0 1", 'velocity="2.0"')
                    + joint.format("j2", "l1", "l2", "0 1 0", 'velocity="1.5"')
                    + joint.format("j3", "l2", "l3", "0 1 0", "") + "</robot>")
    assert load_urdf(urdf).velocity.tolist() == [2.0, 1.5, np.inf]
    arm = get_robot("panda")
    v = np.linspace(0.5, 2.0, 7)
    fast = Chain(name="panda-v", frames=arm.frames, joint_types=arm.joint_types,
                 lower=arm.lower, upper=arm.upper, velocity=v)
    Q = _sine_path(arm, 80, np.random.default_rng(15))
    res = solve_path(fast, fast.fk(Q), q0=Q[0], seed=0, dt=0.01)
    assert res.settings["step_limit_rule"].startswith("dt ×")
    moves = np.diff(np.vstack([Q[0], res.q]), axis=0)
    over = np.flatnonzero((np.abs(moves) > 0.01 * v).any(axis=1))
    assert over.size and [r.index for r in res.reconfigurations] == over.tolist()
    for r in res.reconfigurations:
        np.testing.assert_array_equal(r.step, moves[r.index])
    with pytest.raises(ValueError, match="velocity limits"):
        Chain(name="x", frames=arm.frames, joint_types=arm.joint_types, lower=arm.lower,
              upper=arm.upper, velocity=np.zeros(7))


def test_kinks_are_the_largest_steps_over_the_factor_apart_and_capped():
    """_kinks picks the poses after the largest steps over KINK_FACTOR × the median step, at
    most KINK_MAX, none within 2 × KINK_BACK poses of a larger one; poses not reached are
    left out of the steps."""
    from eosma.ik import path_global as pg

    rng = np.random.default_rng(5)
    K, n = 400, 7
    Q = np.cumsum(rng.uniform(-0.01, 0.01, (K, n)), axis=0)
    jumps = {50: 0.5, 53: 0.9, 200: 0.3, 300: 0.2, 350: 0.25, 120: 0.4}
    for k, size in jumps.items():
        Q[k:, 0] += size
    got = np.ones(K, dtype=bool)
    kinks = pg._kinks(Q, got)
    assert kinks.tolist() == [53, 120, 200, 350][:pg.KINK_MAX]  # 50 is within 10 of 53
    assert pg._kinks(Q * 0, got).size == 0  # no step over the factor
    got[200] = False  # the step into pose 201 is then from pose 199: still one kink
    assert pg._kinks(Q, got).tolist() == [53, 120, 201, 350][:pg.KINK_MAX]


@pytest.mark.parametrize("index", [23, 43])
def test_iiwa14_paths_that_jumped_without_the_predictor_and_the_fans(index):
    """bench_pathwise's iiwa14 paths (seed 28) 23 and 43 (from 0): without the tracks'
    predictor and the self-motion fans at the kinks (MOMENTUM = KINK_FAN = 0) path 23 had 8
    steps over 7°; without the fans at the singular poses (SING_FAN = 0) path 43 had steps
    over twice the curve's own (2.2 ×, at its elbow crossing). With them no step is over
    twice the curve's own, every pose at 1e-9."""
    from eosma.ik import path_global as pg

    assert pg.MOMENTUM > 0 and pg.KINK_FAN > 0 and pg.SING_FAN > 0
    chain = get_robot("iiwa14")
    rng = np.random.default_rng(np.random.SeedSequence(28).spawn(4)[1])
    _sine_path(chain, 50, rng)  # the bench's warm-up curve
    for _ in range(index + 1):
        Q = _sine_path(chain, 1000, rng)
    T = chain.fk(Q)
    res = solve_path(chain, T, q0=Q[0], seed=0)
    assert res.stage == "global" and res.success.all()
    assert np.all(res.position_error <= 1e-9) and np.all(res.rotation_error <= 1e-9)
    own = np.abs(np.diff(Q, axis=0)).max()
    assert np.abs(np.diff(np.vstack([Q[0], res.q]), axis=0)).max() <= 2 * own


def test_most_singular_is_the_pose_of_the_smallest_singular_value():
    """_most_singular picks, in [a, b], the chain's pose nearest the iiwa14's elbow
    singularity (q4 = 0: the arm straight), passing over poses not reached."""
    from eosma.ik import path_global as pg

    chain = get_robot("iiwa14")
    K = 41
    Q = np.tile(np.array([0.3, 0.5, -0.2, 0.0, 0.4, -0.6, 0.1]), (K, 1))
    Q[:, 3] = np.linspace(-0.44, 0.36, K)  # 0.02 apart: q4 = 0 at pose 22
    zero = 22
    got = np.ones(K, dtype=bool)
    assert pg._most_singular(chain, Q, got, 0, K - 1, True) == zero
    assert pg._most_singular(chain, Q, got, zero + 5, K - 1, True) == zero + 5
    got[zero] = False
    assert pg._most_singular(chain, Q, got, 0, K - 1, True) in (zero - 1, zero + 1)


def test_a_free_roll_path_starts_at_q0():
    """bench_pathwise's second free-roll iiwa14 path (seed 28): when the dynamic program
    counted the step from q0 in the motion only, the chain began 2.96 rad from q0 (on another
    branch) with no reconfiguration reported. The first step from q0 now counts: the path
    starts at q0, every waypoint reached, no reconfiguration."""
    from eosma import goals

    chain = get_robot("iiwa14")
    rng = np.random.default_rng(np.random.SeedSequence(28).spawn(4)[1])
    _sine_path(chain, 50, rng)
    for _ in range(50):  # the bench's pose paths, then its free-roll warm-up curve
        _sine_path(chain, 1000, rng)
    _sine_path(chain, 50, rng)
    _sine_path(chain, 1000, rng)
    Q = _sine_path(chain, 1000, rng)
    T = chain.fk(Q)
    ax = [[goals.Axis([0, 0, 1], F[:3, 2])] for F in T]
    res = solve_path(chain, T[:, :3, 3], q0=Q[0], goals=ax, seed=0)
    assert res.success.all() and res.reconfigurations == []
    assert np.abs(res.q[0] - Q[0]).max() < np.deg2rad(7)


def test_the_global_stage_walks_no_self_motion_of_every_pose(monkeypatch):
    """The self-motion refinement over every pose (LOCAL_STEPS) is off: on bench_pathwise's
    curves it changed no path's jumps and cost 12 % of the iiwa14 global stage's time. Only
    the fans (a few poses each) walk the self-motion; the path is still solved at 1e-9."""
    from eosma.ik import path_candidates as pc
    from eosma.ik import path_global as pg

    assert pg.LOCAL_STEPS == ()
    walks = []
    plain = pc.self_motion

    def counted(*args):
        walks.append(args[8].shape[0])  # the walks' start poses
        return plain(*args)

    monkeypatch.setattr(pc, "self_motion", counted)
    chain = get_robot("iiwa14")
    Q = _sine_path(chain, 300, np.random.default_rng(11))
    T = chain.fk(Q)
    res = solve_path(chain, T, q0=Q[0], seed=0)
    assert res.stage == "global" and res.success.all()
    assert np.all(res.position_error <= 1e-9) and np.all(res.rotation_error <= 1e-9)
    assert walks and max(walks) < 100


@pytest.mark.parametrize("gap", [11, 12])
def test_a_track_ends_after_max_misses_in_a_row(gap):
    """follow passes over poses it does not reach and goes on from its last answer; MAX_MISSES
    (12) in a row end it in that direction: a gap of 11 poses out of reach is crossed, one of
    12 is not (a miss costs a full run of LM steps, so a lost track stops sooner than with
    the former 20)."""
    from eosma.ik import path_candidates as pc

    assert pc.MAX_MISSES == 12
    chain = get_robot("iiwa14")
    t = np.linspace(0.0, 1.0, 60)[:, None]
    Q = np.array([0.3, 0.5, 0.2, -1.0, 0.3, 0.8, 0.1]) + 0.3 * np.sin(2 * t) * np.ones(7)
    T = chain.fk(Q)
    T[20:20 + gap, :3, 3] += 10.0  # out of reach
    rows = np.ascontiguousarray(T[:, None, :3, :])
    out = np.zeros((1, 60, chain.dof))
    ok = np.zeros((1, 60), dtype=np.bool_)
    pc.follow(chain.frames, chain.joint_types, chain.lower, chain.upper, rows, True, 1e-9,
              np.ascontiguousarray(Q[:1]), np.zeros(1, np.int64), np.zeros(1), 1.0, 1.0, out,
              ok)
    assert ok[0, :20].all() and not ok[0, 20:20 + gap].any()
    assert ok[0, 20 + gap:].all() if gap < pc.MAX_MISSES else not ok[0, 20 + gap:].any()
