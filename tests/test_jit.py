"""numba on demand (eosma._jit): importing eosma loads no numba; the first compiled call makes
every kernel a numba dispatcher, in every module that names it, with numba's own prange,
uint64 and objmode; a kernel held from before still works, also inside a user's kernel; an
inner helper compiles without Python entries yet is safe to call from Python."""

import os
import subprocess
import sys

import pytest


def _run(code: str, env: dict[str, str] | None = None) -> str:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True, env=env).stdout.strip()


def test_import_loads_no_numba_and_kernels_wait():
    out = _run("import sys, eosma\nfrom eosma.ik import _solver\n"
               "print('numba' in sys.modules, type(_solver.solve_local).__name__, "
               "_solver.solve_local.signatures)")
    assert out == "False Kernel []"


def test_first_compiled_call_swaps_every_name():
    code = """if True:
        import numpy as np
        from eosma.ik import _solver, hybrid, lm_kernels, path_smooth
        from eosma.kinematics import _kernels
        from eosma.objectives import dispatch
        from eosma.optim import rng
        held = lm_kernels.fk_jacobian  # a Kernel, held from before the load
        _kernels.rotation_defect(np.eye(3))  # the first compiled call
        import numba
        from numba.core.dispatcher import Dispatcher
        print(isinstance(_solver.solve_local, Dispatcher),
              lm_kernels.fk_jacobian is _kernels.fk_jacobian is held.compiled(),
              _solver.prange is numba.prange, path_smooth.prange is numba.prange,
              _solver.uint64 is numba.uint64, rng.uint64 is numba.uint64,
              dispatch.objmode is numba.objmode, held.signatures == held.compiled().signatures)
    """
    assert _run(code) == " ".join(["True"] * 8)


def test_a_users_kernel_may_call_a_kernel_held_from_before():
    code = """if True:
        import numpy as np
        from numba import njit
        from eosma.optim.rng import rand, stream_state  # Kernels: numba is not loaded yet

        @njit
        def draws(st, k):
            out = np.empty(k)
            for i in range(k):
                out[i] = rand(st)
            return out

        a = draws(stream_state(np.random.default_rng(1)), 3)
        b = [rand(s) for s in [stream_state(np.random.default_rng(1))] for _ in range(3)]
        print(np.array_equal(a, b), type(rand).__name__)
    """
    assert _run(code) == "True Kernel"


def test_kernels_declared_after_the_load_are_dispatchers():
    code = """if True:
        import eosma._jit as jit
        jit.load_numba()
        from numba.core.dispatcher import Dispatcher

        @jit.njit(cache=False)
        def twice(x):
            return 2 * x

        print(isinstance(twice, Dispatcher), twice(21))
    """
    assert _run(code) == "True 42"


def test_inner_helpers_compile_without_python_entries_and_python_may_still_call_them():
    """Kernels compile against the wrapper-less dispatcher (numba's would crash the interpreter
    if Python called it); a Python call goes to an uncached one with the wrappers, on random
    inputs the same result as the compiled kernel's."""
    code = """if True:
        import numpy as np
        from numba import njit
        import eosma._jit as jit
        from eosma._loops import stable_argsort
        from eosma.optim import ops, rng
        from eosma.optim.eosma import eosma_kernel  # noqa: F401, a kernel that calls them

        @njit
        def sorted_and_drawn(f, st):
            return stable_argsort(f), rng.rand(st)

        f = np.random.default_rng(5).integers(0, 4, 40).astype(float)
        st = rng.stream_state(np.random.default_rng(6))
        order, u = sorted_and_drawn(f, st.copy())
        options = stable_argsort.dispatcher.targetoptions
        print(type(stable_argsort).__name__, type(ops.greedy_select).__name__,
              options["no_cpython_wrapper"], options["no_cfunc_wrapper"],
              np.array_equal(stable_argsort(f), order), rng.rand(st.copy()) == u,
              np.array_equal(order, np.argsort(f, kind="stable")),
              "no_cpython_wrapper" in stable_argsort.compiled().targetoptions)

        @jit.njit(cache=False, inner=True)
        def late(x):  # declared after the load: inner too
            return x + 1

        @njit
        def calls_late(x):
            return late(x)

        print(type(late).__name__, late(1), calls_late(2))
    """
    assert _run(code).split("\n") == ["Kernel Kernel True True True True True False",
                                       "Kernel 2 3"]


def test_a_helper_given_constants_and_variables_compiles_once():
    """numba specializes a function on each constant argument; eosma's kernels do not, so
    ``n = 0`` before a loop and a count after it, or a flag given as True and as False, share
    one compile, with the same results as the constants give."""
    code = """if True:
        import pickle
        from numba import njit
        import eosma._jit as jit

        @jit.njit(cache=False, inner=True)
        def scaled(x, k, negate):
            return -x * k if negate else x * k

        @jit.njit(cache=False)
        def shifted(x, k, negate):  # a kernel Python may call: the same for calls from kernels
            return -x - k if negate else x + k

        @njit
        def calls(x, n):
            count = 0
            total = scaled(x, count, False) + shifted(x, count, False)
            for i in range(n):
                count += 1
            return (total + scaled(x, 3, True) + scaled(x, count, False) + scaled(x, n, True)
                    + shifted(x, 3, True) + shifted(x, n, True))

        print(calls(2.0, 4), len(scaled.signatures), scaled.signatures[0],
              type(pickle.loads(pickle.dumps(scaled.dispatcher))).__name__,
              len(shifted.signatures))
    """
    assert _run(code) == "-15.0 1 (float64, int64, bool) HelperDispatcher 1"


@pytest.mark.slow
def test_eosmas_own_python_code_never_calls_an_inner_helper():
    """A call from Python would compile an uncached copy in each process: EOSMA, L-SHADE (whose
    ``log_mean`` Python calls, so it is not inner), a Pareto front (``archive_update``, the
    same) and the default solver leave every inner helper's Python entry unbuilt."""
    code = """if True:
        import eosma
        from eosma import _jit
        from eosma.ik.pareto import pareto_ik
        from eosma.objectives import Problem
        from eosma.optim import minimize

        pose = [0.5, -0.25, 0.75, 0, 0, 0]
        for name in ("EOSMA", "L-SHADE"):
            minimize(Problem.test_function("sphere", 3), name, seed=0, pop_size=10, max_iter=2)
            eosma.solve_ik("paper7dof", pose, method=name, seed=0, pop_size=10, max_iter=2,
                           max_failures=1)
        pareto_ik("paper7dof", pose, seed=0, pop_size=10, max_iter=2)
        arm = eosma.get_robot("panda")
        eosma.solve_ik(arm, arm.fk(arm.random_q(__import__("numpy").random.default_rng(0))))
        inner = [k for k in _jit._kernels if k.inner]
        print(len(inner) > 20, [k.__qualname__ for k in inner if k._python_entry is not None])
    """
    assert _run(code) == "True []"


@pytest.mark.slow
def test_the_goal_solver_compiles_once_for_single_solves_batches_and_paths(tmp_path):
    """A single goal solve, a batch and a path share one compile of each goal kernel: every
    goal table reaches them read-only (a path's too, its Displacement rows written through a
    second view), and constants do not specialize them. In an empty cache folder of its own:
    a kernel loaded from the disk cache never compiles the kernels it calls, so their
    signatures would not be counted."""
    code = """if True:
        import numpy as np
        from eosma import get_robot, goals, solve_ik, solve_ik_batch, solve_path
        from eosma._tiers import compiled_only
        from eosma.ik import goal_lm, goal_solver
        from eosma.objectives.goals import table

        arm = get_robot("panda")
        rng = np.random.default_rng(0)
        P = np.array([arm.fk(arm.random_q(rng))[:3, 3] for _ in range(3)])
        down = [goals.Axis([0, 0, 1], [0, 0, -1], cone=0.5)]
        with compiled_only():
            solve_ik(arm, P[0], goals=down, seed=0)
            solve_ik(arm, arm.fk(arm.random_q(rng)), goals=[goals.Manipulability()], seed=0)
            solve_ik_batch(arm, P, goals=down, seed=0)
            solve_path(arm, P, q0=arm.random_q(rng), goals=down, seed=0)
        kernels = (goal_solver.solve_one, goal_solver.solve_goals, goal_solver.solve_goals_global,
                   goal_lm.descend, goal_lm.converge_goals, table.constraint_rows,
                   table.cost_terms)
        print(*(len(k.signatures) for k in kernels))
    """
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    assert _run(code, env) == "1 1 1 1 1 1 1"
