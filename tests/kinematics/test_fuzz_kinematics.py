"""Generated calls of the kinematics layer and the joint trajectory (``Chain.from_dh``,
``Chain.fk``, ``check_q``, ``within_limits``, ``joint_trajectory``) with good and bad
arguments: a result that keeps its promises (FK poses are rigid transforms; a trajectory starts
and ends where asked) or a TypeError / ValueError with a message, no warning, within a time
limit."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from eosma.kinematics import Chain, get_robot
from eosma.trajectory import joint_trajectory
from tests.ik.test_fuzz_api import JUNK, REAL, ROBOTS, _call, fuzz, joints, spoiled, vectors


def _rigid(T: np.ndarray) -> bool:
    R = T[..., :3, :3]
    return bool(np.isfinite(T).all() and np.allclose(R @ np.swapaxes(R, -1, -2), np.eye(3),
                                                     atol=1e-9))


@fuzz(80)
@given(data=st.data())
def test_fuzz_fk_and_limits(data):
    chain = get_robot(data.draw(st.sampled_from(ROBOTS)))
    k = data.draw(st.integers(0, 3))
    q = joints(chain, data) if k < 3 else data.draw(st.one_of(
        st.just(chain.random_q(np.random.default_rng(0), 4)), st.just(np.zeros((2, 3))),
        st.just(np.zeros((2, 2, chain.dof)))))
    T = _call(chain.fk, q)
    if T is not None:
        assert T.shape[-2:] == (4, 4) and _rigid(T)
    inside = _call(chain.within_limits, q)
    assert inside is None or isinstance(inside, bool)


@fuzz(80)
@given(data=st.data())
def test_fuzz_from_dh(data):
    n = data.draw(st.integers(1, 8))
    col = st.lists(st.floats(-1, 1), min_size=n, max_size=n)
    good = {"a": col, "alpha": col, "d": col, "lower": st.just(np.full(n, -2.0)),
            "upper": st.just(np.full(n, 2.0)), "offset": st.one_of(st.none(), col),
            "convention": st.sampled_from(["standard", "modified"]),
            "tool": st.sampled_from([None, np.eye(4)]), "base": st.sampled_from([None, np.eye(4)])}
    junk = st.one_of(vectors(), st.sampled_from(JUNK), st.just([]))
    bad = {"a": junk, "alpha": junk, "d": junk, "lower": junk, "upper": st.one_of(
        junk, st.just(np.full(n, -3.0))), "offset": junk,
        "convention": st.sampled_from(["craig", 3, None]),
        "tool": st.sampled_from([np.zeros((4, 4)), np.eye(3), np.full((4, 4), np.nan), "tool",
                                 2 * np.eye(4)]),
        "base": st.sampled_from([np.zeros((4, 4)), np.eye(5), [[1.0]]])}
    kw = spoiled(data, good, bad)
    args = [kw.pop(k) for k in ("a", "alpha", "d", "lower", "upper")]
    kw = {k: v for k, v in kw.items() if v is not None or k == "convention"}
    chain = _call(Chain.from_dh, "fuzzed", *args, **kw)
    if chain is None:
        return
    assert chain.dof == n
    assert np.all(chain.lower <= chain.upper) and np.isfinite(chain.frames).all()
    T = chain.fk(chain.random_q(np.random.default_rng(1)))
    assert _rigid(T) and math.isfinite(chain.reach)


@fuzz(60)
@given(data=st.data())
def test_fuzz_joint_trajectory(data):
    chain = get_robot(data.draw(st.sampled_from(ROBOTS)))
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32)))
    good = {"q0": st.just(chain.random_q(rng)), "q1": st.just(chain.random_q(rng)),
            "duration": st.sampled_from([2.0, 0.5, 10, 1e-3]),
            "steps": st.sampled_from([2, 3, 101, 50])}
    bad = {"q0": st.just("joints"), "q1": st.just("joints"),
           "duration": st.one_of(REAL, st.sampled_from(["2", None, True, 1e7])),
           "steps": st.sampled_from([1, 0, -1, 2.5, "10", True, 10**12])}
    kw = spoiled(data, good, bad)
    for name in ("q0", "q1"):
        if isinstance(kw[name], str):  # any joints() value: None, junk, wrong length, …
            kw[name] = joints(chain, data)
    q0, q1, duration, steps = kw["q0"], kw["q1"], kw["duration"], kw["steps"]
    traj = _call(joint_trajectory, chain, q0, q1, duration=duration, steps=steps)
    if traj is None:
        return
    assert traj.q.shape == (steps, chain.dof) and traj.path.shape == (steps, 3)
    assert np.allclose(traj.q[0], q0) and np.allclose(traj.q[-1], q1)
    assert np.allclose(traj.qd[[0, -1]], 0.0) and np.isfinite(traj.qdd).all()
