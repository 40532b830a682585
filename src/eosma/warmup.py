"""Compile ahead of time (``eosma warmup``): each task runs one tiny call through a compiled
path, so numba compiles it once into the disk cache (:mod:`eosma._cache`) and later
processes load it. By default the default IK method's kernels (one target and a batch, each
with its EOSMA phase, a path, and goals with their EOSMA phase); with ``everything`` also
every registered algorithm and the Pareto front polish."""

from __future__ import annotations

import time
from collections.abc import Callable
from functools import partial

import numpy as np


def _searching(solve: Callable[..., object], *args: object, **kwargs: object) -> object:
    """``solve`` with the whole search for targets beyond reach (they are answered at once
    otherwise, and only they are sure to run the EOSMA phase)."""
    from eosma.ik.target import searching_beyond_reach

    with searching_beyond_reach():
        return solve(*args, **kwargs)


def _default_method_tasks() -> list[tuple[str, Callable[[], object]]]:
    from eosma.ik import solve_ik, solve_ik_batch, solve_path
    from eosma.kinematics import get_robot
    from eosma.objectives import goals

    arm = get_robot("panda")
    T = arm.fk(arm.random_q(np.random.default_rng(0), 2))
    far = T.copy()  # out of reach: the local phase fails, so the EOSMA phase runs (2 starts)
    far[:, :3, 3] = 3.0
    return [("EOSMA-LM: one target", lambda: solve_ik(arm, T[0], seed=0)),
            ("EOSMA-LM: a batch", lambda: solve_ik_batch(arm, T, seed=0)),
            ("EOSMA-LM: its EOSMA phase, one target", lambda: _searching(
                solve_ik, arm, far[0], seed=0, max_failures=60)),
            ("EOSMA-LM: its EOSMA phase, a batch", lambda: _searching(
                solve_ik_batch, arm, far, seed=0, max_failures=60)),
            ("EOSMA-LM: a path", lambda: solve_path(  # with a jump, so it is smoothed too
                arm, T[[0, 0, 0, 1]], q0=arm.random_q(np.random.default_rng(1)), seed=0)),
            ("EOSMA-LM: goals, with costs", lambda: solve_ik(
                arm, T[0], goals=[goals.Manipulability(), goals.LimitMargin()], seed=0)),
            ("EOSMA-LM: goals, their EOSMA phase", lambda: solve_ik(
                arm, goals=[goals.Position(far[0, :3, 3]), goals.Axis([0, 0, 1], [0, 0, 1])],
                seed=0, max_failures=2))]


def _algorithm_tasks() -> list[tuple[str, Callable[[], object]]]:
    from eosma.ik import solve_ik
    from eosma.ik.pareto import pareto_ik
    from eosma.objectives import Problem
    from eosma.optim import algorithm_names, get_algorithm, minimize

    sphere = Problem.test_function("sphere", 3)
    tasks: list[tuple[str, Callable[[], object]]] = []
    for name in algorithm_names(builtin=True):
        spec = get_algorithm(name)
        pop = max(spec.min_pop_size, 10)
        if spec.multiobjective:
            tasks.append((name, partial(
                pareto_ik, "paper7dof", [0.5, -0.25, 0.75, 0, 0, 0], method=name, seed=0,
                pop_size=pop, max_iter=2)))
        else:
            def task(n: str = name, p: int = pop) -> object:
                return (minimize(sphere, n, seed=0, pop_size=p, max_iter=2),
                        solve_ik("paper7dof", [0.5, -0.75, 0.75], method=n, seed=0, pop_size=p,
                                 max_iter=2, max_failures=1))

            tasks.append((name, task))
    tasks.append(("MOEOSMA-LM front polish", lambda: pareto_ik(
        "paper7dof", [0.5, -0.25, 0.75, 0, 0, 0], seed=0, pop_size=10, max_iter=2)))
    return tasks


def warmup(*, everything: bool = False,
           on_task: Callable[[str, int, int], None] | None = None) -> list[tuple[str, float]]:
    """Run every warm-up task; returns (task, seconds) in order. ``on_task(name, done,
    total)`` is called after each."""
    from eosma._tiers import compiled_only

    tasks = _default_method_tasks() + (_algorithm_tasks() if everything else [])
    times = []
    with compiled_only():  # the compiled kernels, not their Python twins
        for k, (name, task) in enumerate(tasks):
            t0 = time.perf_counter()
            task()
            times.append((name, time.perf_counter() - t0))
            if on_task is not None:
                on_task(name, k + 1, len(tasks))
    return times
