"""Generated calls of the Python IK API (``solve_ik``, ``solve_ik_batch``, ``solve_path``,
``straight_line``, ``Pose``) with any mix of good and bad arguments: wrong types, shapes and
lengths, NaN and inf, huge and tiny numbers, degrees for radians, unknown names. Every call
either returns a result that keeps its promises (success means the errors are within ``tol``
by an independent FK and the joints inside the limits; a failed row has a reason) or raises a
TypeError or ValueError with a message, within a time limit, and warns nothing. The default
profile runs a fixed set; HYPOTHESIS_PROFILE=long a longer random search."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import eosma
from eosma import Pose, get_robot, solve_ik, solve_ik_batch, solve_path, straight_line
from tests.cli.harness import HANG_SECONDS, time_limit

ROBOTS = ("panda", "iiwa14", "paper7dof")
SECONDS = HANG_SECONDS


def fuzz(examples: int):
    return settings(max_examples=max(examples, settings.default.max_examples), deadline=None,
                    suppress_health_check=list(HealthCheck))


JUNK = [None, True, "abc", "", b"\xff", 1 + 2j, {}, {"x": 1}, object(), [[]], [None],
        ["1", "2", "3"], np.array(["a"]), np.array([1 + 1j]), np.zeros(0), np.float64("nan")]
REAL = st.one_of(st.floats(-4, 4), st.floats(-720, 720), st.floats(allow_nan=True),
                 st.sampled_from([0.0, -0.0, 1e308, -1e308, 5e-324, math.inf, -math.inf,
                                  math.nan, 90.0, 180.0]),
                 st.integers(-10, 10))


def vectors(n: int | None = None) -> st.SearchStrategy:
    """A list of reals (length n, or any), as a list, a float array or an int array."""
    lengths = st.just(n) if n is not None else st.integers(0, 9)
    lists = lengths.flatmap(lambda k: st.lists(REAL, min_size=k, max_size=k))
    return st.one_of(lists, lists.map(lambda v: np.array(v, dtype=float)),
                     lists.map(lambda v: np.clip(np.nan_to_num(np.array(v, dtype=float)), -9, 9)
                                     .astype(np.int64)))


def _reachable(chain, data) -> np.ndarray:
    return chain.fk(chain.random_q(np.random.default_rng(data.draw(st.integers(0, 2**32)))))


def targets(chain, data) -> object:
    """A target: reachable (4×4, 6 Eq. 26 numbers, 3 numbers, a Pose), perturbed, or junk."""
    T = _reachable(chain, data)
    choice = data.draw(st.integers(0, 9))
    if choice == 0:
        return T
    if choice == 1:
        return list(T[:3, 3])
    if choice == 2:
        return np.r_[T[:3, 3], eosma.kinematics.euler_eq26(T)]
    if choice == 3:
        return Pose.from_matrix(T)
    if choice == 4:  # a matrix with junk in one entry
        bad = T.copy()
        bad[data.draw(st.integers(0, 3)), data.draw(st.integers(0, 3))] = data.draw(REAL)
        return bad
    if choice == 5:  # far out of reach
        far = T.copy()
        far[:3, 3] *= data.draw(st.sampled_from([3.0, 100.0, 1e9]))
        return far
    if choice == 6:
        return data.draw(st.sampled_from(JUNK))
    if choice == 7:  # degrees where radians belong
        return np.r_[T[:3, 3], data.draw(st.lists(st.floats(-180, 180), min_size=3,
                                                   max_size=3))]
    return data.draw(vectors())


def joints(chain, data) -> object:
    """x0 / q_ref / q0: None, a valid q, a q with a junk entry, a wrong length, junk."""
    choice = data.draw(st.integers(0, 5))
    if choice == 0:
        return None
    q = chain.random_q(np.random.default_rng(data.draw(st.integers(0, 2**32))))
    if choice == 1:
        return q
    if choice == 2:
        q[data.draw(st.integers(0, chain.dof - 1))] = data.draw(REAL)
        return q
    if choice == 3:
        return data.draw(vectors(data.draw(st.sampled_from([chain.dof - 1, chain.dof + 1, 0]))))
    if choice == 4:
        return np.rad2deg(q)  # degrees for radians
    return data.draw(st.sampled_from(JUNK))


def keywords(data, chain) -> dict:
    """A random subset of the default method's keywords, each valid or not."""
    pool = {
        "seed": st.one_of(st.integers(0, 2**130), st.integers(-5, -1), st.floats(0, 9),
                          st.sampled_from(["1", None, True, np.int64(7),
                                           np.random.default_rng(1),
                                           np.random.SeedSequence(3)])),
        "tol": st.one_of(st.sampled_from([1e-9, 1e-6, 1e-12, 0.0, -1e-9, math.nan, math.inf,
                                          1.0, 1e-300, "1e-9", None, True]), st.floats()),
        "max_failures": st.sampled_from([1, 2, 5, 0, -1, 1.5, 10**7, "3", None, True]),
        "mode": st.sampled_from([None, "pose", "position", "Pose", "bogus", 3]),
        "null_gain": st.sampled_from([0.0, 0.1, 1.0, -0.1, 2.0, math.nan, "0.1"]),
        "x0": st.just(None), "q_ref": st.just(None),
    }
    chosen = data.draw(st.sets(st.sampled_from(sorted(pool)), max_size=4))
    out = {name: data.draw(pool[name]) for name in chosen}
    for name in ("x0", "q_ref"):
        if name in out:
            out[name] = joints(chain, data)
    return out


def spoiled(data, good: dict, bad: dict) -> dict:
    """The ``good`` value of every argument but up to two, which take a ``bad`` one."""
    spoil = data.draw(st.sets(st.sampled_from(sorted(bad)), max_size=2))
    return {k: data.draw(bad[k] if k in spoil else good[k]) for k in good}


def _within(chain, q, T, tol) -> None:
    """q reaches T within tol (by FK) inside the limits."""
    assert np.all(q >= chain.lower) and np.all(q <= chain.upper)
    got = chain.fk(q)
    assert np.linalg.norm(got[:3, 3] - T[:3, 3]) <= tol * 1.01 + 1e-15


def _call(fn, *args, **kw):
    """fn(*args, **kw) under the contract: a result, or TypeError / ValueError with a message;
    no warning; within the time limit. Returns the result or None."""
    with warnings.catch_warnings(record=True) as caught, time_limit(SECONDS):
        warnings.simplefilter("always")
        try:
            result = fn(*args, **kw)
            event(f"{fn.__name__}: returned")
        except (TypeError, ValueError) as exc:
            assert str(exc).strip(), f"{type(exc).__name__} without a message"
            event(f"{fn.__name__}: {type(exc).__name__}")
            result = None
    assert not caught, [f"{w.category.__name__}: {w.message}" for w in caught]
    return result


@fuzz(150)
@given(data=st.data())
def test_fuzz_solve_ik(data):
    chain = get_robot(data.draw(st.sampled_from(ROBOTS)))
    target = targets(chain, data)
    kw = keywords(data, chain)
    res = _call(solve_ik, chain, target, **kw)
    if res is None:
        return
    assert res.q.shape == (chain.dof,) and res.reason
    assert res.time_s >= res.kernel_time_s >= 0
    if res.success:
        tol = kw.get("tol") or 1e-9
        assert res.position_error <= tol and res.within_limits
        T = np.asarray(target.matrix() if isinstance(target, Pose) else target, dtype=float)
        if T.shape == (4, 4):
            _within(chain, res.q, T, tol)


@fuzz(60)
@given(data=st.data())
def test_fuzz_solve_ik_batch(data):
    chain = get_robot(data.draw(st.sampled_from(ROBOTS)))
    m = data.draw(st.integers(0, 6))
    kind = data.draw(st.sampled_from(["matrix", "six", "three", "junk"]))
    rows = []
    for _ in range(m):
        T = _reachable(chain, data)
        row = {"matrix": T, "six": np.r_[T[:3, 3], eosma.kinematics.euler_eq26(T)],
               "three": T[:3, 3], "junk": None}[kind]
        if kind != "junk" and data.draw(st.integers(0, 3)) == 0:  # one bad row
            row = row.copy()
            row.flat[data.draw(st.integers(0, row.size - 1))] = data.draw(REAL)
        rows.append(row)
    batch = np.array(rows) if kind != "junk" else data.draw(st.one_of(
        st.sampled_from(JUNK), vectors(), st.just(np.zeros((m, 5)))))
    kw = keywords(data, chain)
    for name in ("x0", "q_ref"):  # per-row forms too
        if kw.get(name) is not None and data.draw(st.booleans()):
            kw[name] = np.tile(np.asarray(kw[name], dtype=object), (max(m, 1), 1))
    res = _call(solve_ik_batch, chain, batch, **kw)
    if res is None:
        return
    assert res.q.shape == (len(batch), chain.dof)
    for i in range(len(batch)):
        if res.success[i]:
            assert res.position_error[i] <= (kw.get("tol") or 1e-9)
            assert np.all(res.q[i] >= chain.lower) and np.all(res.q[i] <= chain.upper)
        else:
            assert res.reason[i]


@fuzz(40)
@given(data=st.data())
def test_fuzz_solve_path_and_straight_line(data):
    chain = get_robot(data.draw(st.sampled_from(ROBOTS)))
    a, b = targets(chain, data), targets(chain, data)
    steps = data.draw(st.sampled_from([2, 3, 10, 1, 0, -3, 2.5, "5", True, 10**8]))
    poses = _call(straight_line, a, b, steps)
    if poses is None:  # a short joint-space line's poses (some rows spoiled), or junk
        k = data.draw(st.integers(1, 12))
        q = chain.random_q(np.random.default_rng(data.draw(st.integers(0, 2**32))))
        poses = chain.fk(q + np.linspace(0.0, 0.2, k)[:, None])
        for _ in range(data.draw(st.integers(0, 2))):
            poses[data.draw(st.integers(0, k - 1)), data.draw(st.integers(0, 3)),
                  data.draw(st.integers(0, 3))] = data.draw(REAL)
        poses = data.draw(st.sampled_from([poses, poses[:, :3, 3], np.zeros((3, 4, 4)),
                                           *JUNK[:4]]))
    q0 = joints(chain, data)
    max_step = data.draw(st.sampled_from([None, 0.1, 0.0, -1.0, math.nan, "0.1"]))
    res = _call(solve_path, chain, poses, q0=q0, max_step=max_step,
                smooth=data.draw(st.sampled_from([True, False, "yes"])))
    if res is None:
        return
    assert res.q.shape == (len(poses), chain.dof)
    flagged = {d.index for d in res.discontinuities}
    assert all(i in flagged for i in np.flatnonzero(~res.success))


@fuzz(60)
@given(data=st.data())
def test_fuzz_pose_constructors(data):
    position = data.draw(st.one_of(vectors(3), vectors(), st.sampled_from(JUNK)))
    which = data.draw(st.sampled_from(["quaternion", "rpy", "euler", "matrix"]))
    if which == "quaternion":
        pose = _call(Pose.from_quaternion, position, data.draw(st.one_of(vectors(4),
                                                                          vectors())))
    elif which == "rpy":
        pose = _call(Pose.from_rpy, position, data.draw(vectors(3)),
                     degrees=data.draw(st.booleans()))
    elif which == "euler":
        seq = data.draw(st.sampled_from(["xyz", "ZYX", "zxz", "abc", "", "XYZX", 5]))
        pose = _call(Pose.from_euler, position, seq, data.draw(vectors(3)),
                     degrees=data.draw(st.booleans()))
    else:
        pose = _call(Pose.from_matrix, data.draw(st.one_of(
            st.sampled_from(JUNK), st.just(np.eye(4)), vectors(16).map(
                lambda v: np.reshape(np.asarray(v, dtype=float), (4, 4))))))
    if pose is not None:
        T = pose.matrix()
        assert T.shape == (4, 4) and np.isfinite(T).all()
        assert np.allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-9)


@pytest.mark.parametrize("name", ["bogus", "", "PANDA ", None, 3])
def test_unknown_robots_and_methods_are_clear_errors(name):
    with pytest.raises((TypeError, ValueError), match=r"."):
        solve_ik(name, [0.4, 0.1, 0.5])
    with pytest.raises((TypeError, ValueError), match=r"."):
        solve_ik("panda", [0.4, 0.1, 0.5], method=name)


def test_a_path_without_q0_and_a_target_1e200_m_away_are_clear():
    """Two cases the fuzzing found: q0=None raised IndexError from inside solve_path (it now
    chooses the start: every pose solved), and a distance whose squares overflow warned and
    was reported as inf (such a target is now refused, by its distance, without a warning)."""
    chain = get_robot("panda")
    poses = chain.fk(chain.random_q(np.random.default_rng(0), 3))
    path = solve_path(chain, poses, q0=None)
    assert path.q.shape == (3, 7) and path.success.all()
    assert np.allclose(chain.fk(path.q)[:, :3, 3], poses[:, :3, 3], atol=1e-9)
    far = poses[0].copy()
    far[0, 3] = 1e200
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match=r"the target is 1e\+200 m from the base, more"):
            solve_ik(chain, far, max_failures=2)


PAPER_METHODS = ("EOSMA", "DE", "PSO", "CMA-ES", "L-SHADE", "SMA", "EO", "eosma", "BOGUS")


@fuzz(60)
@given(data=st.data())
def test_fuzz_paper_methods(data):
    """The paper's rule with any algorithm and its keywords (small budgets always: the
    iterations and the runs are drawn from small or bad values)."""
    chain = get_robot(data.draw(st.sampled_from(ROBOTS)))
    target = targets(chain, data)
    kw = {"method": data.draw(st.sampled_from(PAPER_METHODS)),
          "max_iter": data.draw(st.sampled_from([2, 5, 3, 4, 0, -1, 1.5, "3", True])),
          "max_failures": data.draw(st.sampled_from([1, 2, 3, 1, 0, -1, 11, 2.5]))}
    pool = {"pop_size": st.sampled_from([10, 20, 30, 12, 3, 1, 0, -5, 2.5, "10", 10**7]),
            "metric": st.sampled_from([None, "euler", "geodesic", "bogus"]),
            "w1": REAL, "w2": REAL, "penalty": st.sampled_from([1e-15, 0.0, -1.0, math.nan]),
            "success_threshold": st.sampled_from([1e-6, 0.0, -1.0, math.nan, 1e9]),
            "target_fitness": st.sampled_from([None, 0.0, -math.inf, math.nan, "x"]),
            "max_nfev": st.sampled_from([50, 1, 0, -1, 10**12]),
            "seed": st.sampled_from([0, 7, -1, 2**70, "s", None]),
            "mode": st.sampled_from(["pose", "position", "bogus"]),
            "z": REAL, "q_ref": st.just(None), "x0": st.just(None)}
    for name in data.draw(st.sets(st.sampled_from(sorted(pool)), max_size=2)):
        kw[name] = joints(chain, data) if name in ("q_ref", "x0") else data.draw(pool[name])
    res = _call(solve_ik, chain, target, **kw)
    if res is None:
        return
    assert res.q.shape == (chain.dof,) and res.reason
    assert np.all(res.q >= chain.lower) and np.all(res.q <= chain.upper)
    assert 1 <= len(res.run_fitness) <= max(kw["max_failures"], 1)


OBJECTIVES = {  # the good ones never overflow, even inside huge bounds
    "max-norm": lambda X: np.abs(X).max(axis=1),
    "list": lambda X: [float(np.abs(x).max()) for x in X],
    "ints": lambda X: np.arange(len(X)),
    "nan": lambda X: np.full(len(X), np.nan),
    "-inf": lambda X: np.full(len(X), -np.inf),
    "2-D": lambda X: np.abs(X).max(axis=1)[:, None],
    "wrong count": lambda X: np.zeros(len(X) + 1),
    "strings": lambda X: ["a"] * len(X),
    "complex": lambda X: X[:, 0] * 1j,
    "bool": lambda X: X[:, 0] > 0,
    "None": lambda X: None,
}


class UserError(Exception):
    """What a user's objective raises: it must reach the caller unchanged."""


def _raises(X):
    raise UserError("the user's own error")


@fuzz(60)
@given(data=st.data())
def test_fuzz_minimize_with_python_objectives(data):
    """minimize on a Python callable that returns anything, with any bounds: a result whose
    x lies within the bounds, or a TypeError / ValueError, or the callable's own exception."""
    from eosma import Problem, minimize

    name = data.draw(st.sampled_from([*OBJECTIVES, "raises"]))
    func = _raises if name == "raises" else OBJECTIVES[name]
    dim = data.draw(st.integers(1, 4))
    lower, upper = np.full(dim, -1.0), np.full(dim, 2.0)
    spoil = data.draw(st.integers(0, 7))  # 0-4: good bounds
    if spoil == 5:
        lower = data.draw(st.one_of(vectors(dim), vectors()))
    elif spoil == 6:
        upper = data.draw(st.one_of(vectors(dim), vectors()))
    elif spoil == 7:
        lower = data.draw(st.sampled_from(JUNK[:6]))
    method = data.draw(st.sampled_from(["EOSMA", "DE", "CMA-ES", "L-SHADE", "PSO", "SMA", "nope"]))
    try:
        problem = _call(Problem.from_callable, func, lower, upper)
        if problem is None:
            return
        res = _call(minimize, problem, method, seed=0,
                    pop_size=data.draw(st.sampled_from([10, 20, 12, 0, "x"])),
                    max_iter=data.draw(st.sampled_from([3, 1, 2, 0])))
    except UserError:
        assert name == "raises"
        return
    if res is None:
        return
    assert name not in ("strings", "complex", "bool", "None", "wrong count", "raises")
    assert np.all(res.x >= problem.lower) and np.all(res.x <= problem.upper)


@fuzz(40)
@given(data=st.data())
def test_fuzz_pareto_ik(data):
    """pareto_ik with any multi-objective method and keywords (small budgets): a front of
    non-dominated members inside the limits with a finite hypervolume, or a clear error."""
    from eosma.ik.pareto import pareto_ik

    chain = get_robot(data.draw(st.sampled_from(ROBOTS)))
    T = _reachable(chain, data)
    target = data.draw(st.sampled_from([T, np.r_[T[:3, 3], eosma.kinematics.euler_eq26(T)]]))
    good = {"method": st.sampled_from(["MOEOSMA-LM", "MOEOSMA", "MOPSO", "NSGA-II",
                                       "MOEA/D"]),
            "pop_size": st.sampled_from([10, 12, 20]), "max_iter": st.sampled_from([2, 3]),
            "archive_size": st.sampled_from([10, 20, 5]),
            "metric": st.sampled_from(["euler", "geodesic"]), "seed": st.sampled_from([0, 3]),
            "ref": st.sampled_from([(1.0, 1.0), (10.0, 5.0)])}
    bad = {"method": st.sampled_from(["EOSMA", "bogus", None]),
           "pop_size": st.sampled_from([3, 0, -1, "10"]), "max_iter": st.sampled_from([0, 1.5]),
           "archive_size": st.sampled_from([0, -3]), "metric": st.just("bogus"),
           "seed": st.sampled_from([-1, "x"]),
           "ref": st.sampled_from([(0.0, 0.0), (-1, 2), (math.nan, 1.0), (1.0,), "ref"])}
    kw = spoiled(data, good, bad)
    if data.draw(st.integers(0, 3)) == 0:
        target = targets(chain, data)
    res = _call(pareto_ik, chain, target, **kw)
    if res is None:
        return
    errors = res.F
    assert len(errors) >= 1 and res.q.shape == (len(errors), chain.dof)
    assert 0 <= res.knee < len(errors)
    assert res.hypervolume is None or (math.isfinite(res.hypervolume)
                                       and res.hypervolume >= 0)
    for f in errors:  # no member dominates another
        assert not np.any(np.all(errors <= f, axis=1) & np.any(errors < f, axis=1))
    assert np.all(res.q >= chain.lower) and np.all(res.q <= chain.upper)
