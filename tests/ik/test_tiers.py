"""The Python twins of the solver's kernels (eosma._tiers) give the compiled kernels' bits, and
the switch from twin to compiled happens where the module says. Poses come from FK of random
joints, on three built-in arms and a URDF arm."""

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numba import njit

from eosma import _tiers, get_robot, solve_ik, solve_ik_batch
from eosma.ik import hybrid
from eosma.ik.target import pose_matrix_problem
from eosma.kinematics import euler_eq26
from eosma.kinematics._kernels import rotation_defect
from eosma.kinematics.urdf import load_urdf

URDF = Path(__file__).parents[1] / "data" / "lbr_iiwa.urdf"
TIMES = ("time_s", "kernel_time_s", "compiled")


def _arm(name):
    return load_urdf(URDF) if name == "urdf" else get_robot(name)


def _fields(res):
    """Every field of a result but its times and tier, NaN-aware."""
    out = {k: v for k, v in vars(res).items() if k not in TIMES}
    out["q"] = out["q"].tobytes()
    out["history"] = out["history"].tobytes()
    if out["reached_rotation"] is not None:
        out["reached_rotation"] = out["reached_rotation"].tobytes()
    return out


def _both(chain, target, **kw):
    with _tiers.twins_only():
        as_twin = solve_ik(chain, target, **kw)
    with _tiers.compiled_only():
        compiled = solve_ik(chain, target, **kw)
    return as_twin, compiled


def _targets(chain, rng):
    """A pose, a position, a 6-number Eq. 26 pose (four rotations count), and an unreachable
    pose, each from random joints."""
    q = chain.random_q(rng)
    T = chain.fk(q)
    angles = euler_eq26(T)
    far = T.copy()
    far[:3, 3] *= 10.0
    return q, [T, T[:3, 3].copy(), np.r_[T[:3, 3], angles], far]


@pytest.mark.parametrize("robot", ["panda", "iiwa14", "paper7dof", "urdf"])
def test_twin_gives_the_compiled_bits(robot):
    chain = _arm(robot)
    rng = np.random.default_rng(abs(hash(robot)) % 2**32)
    for i in range(6):
        q, targets = _targets(chain, rng)
        near = np.clip(q + rng.uniform(-0.2, 0.2, chain.dof), chain.lower, chain.upper)
        for j, target in enumerate(targets):
            for kw in ({}, {"x0": near}, {"q_ref": near}, {"q_ref": q}):
                if j == 3 and kw:
                    continue  # the unreachable pose runs the (compiled) EOSMA phase: once
                as_twin, compiled = _both(chain, target, seed=10 * i + j, **kw)
                assert not as_twin.compiled and compiled.compiled
                assert _fields(as_twin) == _fields(compiled), (i, j, kw)


def test_twin_reports_a_bad_row_as_the_kernel_does():
    chain = get_robot("panda")
    rows = chain.fk(chain.random_q(np.random.default_rng(3)))[None, :3, 3].copy()
    rows[0, 0] = np.nan  # a batch of one row runs the tiered local phase
    with _tiers.twins_only():
        as_twin = solve_ik_batch(chain, rows, seed=0)
    with _tiers.compiled_only():
        compiled = solve_ik_batch(chain, rows, seed=0)
    assert not as_twin.success[0] and as_twin.reason == compiled.reason
    for name in ("q", "position_error", "nfev", "attempts"):
        assert getattr(as_twin, name).tobytes() == getattr(compiled, name).tobytes()


def test_quick_kernels_agree_with_the_compiled_ones():
    """The target checks and the Eq. 26 angles of one matrix, as twins and compiled, on
    random rotations (some scaled off being one) and on axis-aligned ones (zero divisors)."""
    rng = np.random.default_rng(5)
    axis_aligned = [np.diag(d) for d in ([1, 1, 1], [1, -1, -1], [-1, 1, -1])]
    for k in range(200):
        M = np.eye(4)
        R = np.linalg.qr(rng.standard_normal((3, 3)))[0] * rng.choice([1.0, 1 + 1e-5])
        M[:3, :3] = axis_aligned[k % 3] if k < 30 else R
        with _tiers.twins_only():
            checks = pose_matrix_problem(M), _tiers.quick(rotation_defect)(M)
            angles = euler_eq26(M)
        with _tiers.compiled_only():
            assert checks == (pose_matrix_problem(M), rotation_defect(M))
            assert angles.tobytes() == euler_eq26(M).tobytes()
    for r, c, value in ((1, 2, np.nan), (3, 3, np.inf), (3, 0, 1e-3), (3, 3, 2.0)):
        M = np.eye(4)
        M[r, c] = value
        with _tiers.twins_only():
            problem = pose_matrix_problem(M)
        with _tiers.compiled_only():
            assert problem == pose_matrix_problem(M)
        assert problem == ("contains NaN or inf" if not np.isfinite(value)
                           else "last row must be (0, 0, 0, 1)")


def test_the_rules_twins_keep_are_needed():
    """NumPy's own arctan2 differs from libm's, which numba and math call: a kernel with
    np.arctan2 would have a twin of other bits, so the kernels use math.atan2."""
    x = np.random.default_rng(0).standard_normal((2, 2000))
    numpy_ = np.arctan2(x[0], x[1])
    libm = np.array([math.atan2(a, b) for a, b in x.T])
    kernel = njit(lambda a, b: np.arctan2(a, b))
    compiled = np.array([kernel(a, b) for a, b in x.T])
    assert np.array_equal(compiled, libm)
    if np.array_equal(numpy_, libm):
        pytest.skip("this NumPy's arctan2 is libm's")


def _counter():
    @njit
    def bump(x):
        x[0] += 1.0
    return bump


def test_tiered_runs_the_twin_until_its_time_is_spent(monkeypatch):
    monkeypatch.setattr(_tiers, "COMPILE_AFTER_S", 0.005)
    bump = _counter()
    thens = []
    tiered = _tiers.Tiered(bump, then=lambda: thens.append(1))
    x = np.zeros(1)
    ran = []
    while len(ran) < 10**6 and ran[-10:] != [True] * 10:
        ran.append(tiered(x))
    assert x[0] == len(ran)  # every call did the work, whichever way it ran
    switch = ran.index(True)
    assert switch > 0 and not any(ran[:switch]) and all(ran[switch:])
    assert tiered.twin_seconds >= 0.005 and thens == [1]
    assert bump.signatures  # compiled once it switched


def test_tiered_runs_compiled_when_compiled_or_forced():
    bump = _counter()
    bump(np.zeros(1))
    assert _tiers.Tiered(bump)(np.zeros(1))  # compiled in this process already
    fresh = _counter()
    with _tiers.compiled_only():
        assert _tiers.Tiered(fresh)(np.zeros(1))
    with _tiers.twins_only():
        assert not _tiers.Tiered(_counter())(np.zeros(1))


def test_twins_call_twins_across_modules():
    from eosma.ik import lm_kernels
    from eosma.kinematics import _kernels

    local = _tiers.twin(hybrid._solver.solve_local)
    converge = local.__globals__["converge"]
    assert converge is _tiers.twin(lm_kernels.converge)
    assert converge.__globals__["fk_jacobian"] is _tiers.twin(_kernels.fk_jacobian)
    assert not isinstance(converge.__globals__["fk_jacobian"], type(_kernels.fk_jacobian))


def test_first_solves_of_a_process_dispatch_no_kernel(tmp_path):
    """A new process's first solves (a position, an Eq. 26 pose, a matrix, a Pose, with x0
    and q_ref, and ``eosma solve``) run as twins: numba is not even imported (eosma._jit), so
    they take milliseconds, not numba's compile (about 12 s) or its import and first dispatch
    (about 1 s)."""
    code = """if True:
        import sys, numpy as np, eosma
        from eosma.cli import main
        arm = eosma.get_robot("panda")
        T = np.eye(4); T[:3, 3] = (0.4, 0.1, 0.5); T[:3, :3] = np.diag([1.0, -1.0, -1.0])
        results = [eosma.solve_ik(arm, [0.4, 0.1, 0.5], seed=0),
                   eosma.solve_ik(arm, [0.4, 0.1, 0.5, 0.1, 0.2, 0.1], seed=1),
                   eosma.solve_ik(arm, T, seed=2, q_ref=arm.random_q(np.random.default_rng(0))),
                   eosma.solve_ik(arm, eosma.Pose.from_matrix(T), seed=3, x0=np.zeros(7))]
        assert main(["solve", "--robot", "iiwa14", "--target", "0.4", "0.1", "0.5"]) == 0
        print([(r.success, r.compiled) for r in results], "numba" in sys.modules)
    """
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    env.pop("EOSMA_TWINS", None)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env=env).stdout.strip().splitlines()[-1]
    assert out == str([(True, False)] * 4) + " False"


def test_a_kernel_in_the_disk_cache_gets_the_short_rent(tmp_path):
    """Tiered switches after LOAD_AFTER_S of twin time when numba's disk cache holds the
    kernel (numba's import and a load, about 0.7 s), after COMPILE_AFTER_S when it must be
    compiled (about 12 s for the local phase)."""
    (tmp_path / "tiny_kernel.py").write_text(
        "from eosma._jit import njit\n\n\n@njit(cache=True)\ndef bump(x):\n    x[0] += 1.0\n")
    code = """if True:
        import sys, numpy as np
        import eosma
        from eosma import _tiers
        import tiny_kernel
        tiered = _tiers.Tiered(tiny_kernel.bump)
        assert not tiered(np.zeros(1))  # the first call runs the twin and sets the rent
        print(tiered._rent == _tiers.LOAD_AFTER_S < _tiers.COMPILE_AFTER_S)
        if sys.argv[1] == "compile":
            tiny_kernel.bump(np.zeros(1))
    """
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache"), "PYTHONPATH": str(tmp_path)}
    env.pop("EOSMA_TWINS", None)

    def short_rent(then: str) -> str:
        return subprocess.run([sys.executable, "-c", code, then], capture_output=True,
                              text=True, check=True, env=env).stdout.strip()

    assert short_rent("compile") == "False"  # an empty cache; this run compiles it
    assert short_rent("") == "True"


def test_switching_to_compiled_compiles_the_target_checks():
    """Once the local phase runs compiled, so do the checks quick() ran as twins."""
    code = """if True:
        import numpy as np
        import eosma
        from eosma import _tiers
        from eosma.kinematics import _kernels
        arm = eosma.get_robot("panda")
        T = np.eye(4); T[:3, 3] = (0.4, 0.1, 0.5)
        checks = (_kernels.rotation_defect, _kernels.pose_fault, _kernels.euler_eq26)
        before = [_tiers.quick(k).__name__ for k in checks]
        _tiers.COMPILE_AFTER_S = _tiers.LOAD_AFTER_S = 0.0
        assert eosma.solve_ik(arm, T, seed=0).compiled
        after = [_tiers.is_kernel(_tiers.quick(k)) for k in checks]
        print(before, after)
    """
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "['run', 'run', 'run'] [True, True, True]"


# NumPy routines whose Python result can differ from numba's compiled one in the last bit
_NOT_IN_TWINS = {"sin", "cos", "tan", "arcsin", "arccos", "arctan", "arctan2", "exp", "log",
                 "log1p", "expm1", "power", "hypot", "sum", "dot", "mean", "prod", "cumsum",
                 "linalg", "matmul", "einsum", "norm"}


def _reachable(kernel):
    """The Python functions of every kernel that ``kernel`` calls, transitively."""
    import ast
    import inspect
    import textwrap

    seen, todo = {}, [kernel]
    while todo:
        func = todo.pop().py_func
        if func in seen:
            continue
        seen[func] = tree = ast.parse(textwrap.dedent(inspect.getsource(func)))
        for node in ast.walk(tree):
            if isinstance(node, ast.Name) and _tiers.is_kernel(func.__globals__.get(node.id)):
                todo.append(func.__globals__[node.id])
    return seen


def test_the_twinned_kernels_keep_the_rules():
    """Every kernel the local phase reaches keeps to the rules of eosma._tiers that a random
    test catches only rarely: no NumPy routine that Python evaluates otherwise, no power but
    of 2.0 (x ** 2 is x·x compiled and pow(x, 2) as Python: 162 of 200,000 squares differ)."""
    import ast

    found = _reachable(hybrid._solver.solve_local)
    assert {"converge", "fk_jacobian", "residual", "euler_eq26", "rand"} <= \
        {f.__name__ for f in found}
    for func, tree in found.items():
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) \
                    and node.value.id == "np":
                assert node.attr not in _NOT_IN_TWINS, (func.__qualname__, node.attr)
            if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Pow):
                base = node.left
                assert isinstance(base, ast.Constant) and base.value == 2.0, (
                    func.__qualname__, ast.unparse(node))


@given(st.data())
@settings(suppress_health_check=[HealthCheck.too_slow])
def test_twin_equals_compiled_on_drawn_solves(data):
    """Random settings as well as random poses (HYPOTHESIS_PROFILE=long for a longer search):
    an arm, a target kind, tol, max_failures, q_ref, x0 and null_gain."""
    chain = get_robot(data.draw(st.sampled_from(["panda", "iiwa14", "paper7dof"])))
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    q, targets = _targets(chain, rng)
    target = targets[data.draw(st.integers(0, 2))]
    kw = {"seed": data.draw(st.integers(0, 2**62)),
          "tol": data.draw(st.floats(1e-12, 1e-3)),
          "max_failures": data.draw(st.integers(1, 30))}
    if data.draw(st.booleans()):
        kw["q_ref"] = np.clip(q + rng.normal(0, 0.5, chain.dof), chain.lower, chain.upper)
    if data.draw(st.booleans()):
        kw["x0"] = chain.random_q(rng)
    if data.draw(st.booleans()):
        kw["null_gain"] = data.draw(st.floats(0.0, 1.0))
    as_twin, compiled = _both(chain, target, **kw)
    assert _fields(as_twin) == _fields(compiled)
