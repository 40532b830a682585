"""What runs in a worker process: warm-up and batches of tasks, each one ``solve_ik`` call (or,
in a bi-objective experiment, one ``pareto_ik`` call)."""

from __future__ import annotations

import gc
import os
import signal
import time
import traceback
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from eosma.bench.arm import UrdfSource, experiment_chain
from eosma.bench.seeds import int_seed, task_seed, task_spawn_key
from eosma.ik.methods import get_ik_method
from eosma.ik.paper_rule import equal_nfev_iterations
from eosma.objectives import BIOBJECTIVE as MULTIOBJECTIVE


@dataclass(frozen=True)
class SolveSettings:
    """The settings every task of an experiment shares (``archive_size`` and the HV
    reference point ``ref`` in bi-objective experiments only; ``budget`` in single-objective
    ones: ``"nfev"`` gives each metaheuristic run N·T evaluations); ``urdf``: the arm is that
    URDF chain, named ``robot``."""

    robot: str
    mode: str
    pop_size: int
    max_iter: int
    max_failures: int
    success_threshold: float
    metric: str
    seed: int
    archive_size: int | None = None
    ref: tuple[float, float] | None = None
    budget: str = "iterations"
    urdf: UrdfSource | None = None
    goals: tuple[dict[str, Any], ...] = field(default=(), hash=False)

    def chain(self):
        return _chain(self.robot, self.urdf)

    def goal_objects(self) -> list | None:
        """The spec's goals (:mod:`eosma.goals`) for ``solve_ik``, or None without any."""
        if not self.goals:
            return None
        from eosma.objectives.goals.mapping import goal_from_mapping

        chain = self.chain()
        return [goal_from_mapping(g, f"goals[{i}]", chain.dof, chain.lower, chain.upper)
                for i, g in enumerate(self.goals)]


@dataclass(frozen=True)
class Task:
    """One solve: algorithm ``label`` (registry ``method`` with ``params``), target, run."""

    label: str
    method: str
    params: tuple[tuple[str, float], ...]
    target_index: int
    run: int
    target: np.ndarray

    @property
    def key(self) -> tuple[str, int, int]:
        return (self.label, self.target_index, self.run)


@lru_cache(maxsize=8)
def _chain(robot: str, urdf: UrdfSource | None):
    return experiment_chain(robot, urdf)


def warm_up(settings: SolveSettings, methods: tuple[str, ...]) -> None:
    """Load every algorithm's compiled kernel (one 1-iteration solve each), so that numba's
    one-off load is not part of any task, and no task runs a Python twin (eosma._tiers)."""
    from eosma._tiers import compiled_only
    from eosma.ik import solve_ik

    chain = settings.chain()
    pose = chain.fk(0.5 * (chain.lower + chain.upper))
    with compiled_only():
        if settings.mode == MULTIOBJECTIVE:
            assert settings.archive_size is not None  # bi-objective settings carry one
            for method in methods:
                get_ik_method(method, multiobjective=True).solve(
                    chain, pose, metric=settings.metric, seed=0, ref=settings.ref,
                    pop_size=settings.pop_size, max_iter=1, archive_size=settings.archive_size)
            return
        target = pose[:3, 3] if settings.mode == "position" else pose
        for method in methods:
            ik = get_ik_method(method)
            call = ik.study_call({**_spec_settings(settings, 0), "max_failures": 1,
                                  "max_iter": 1}, {})
            solve_ik(chain, target, method=method, goals=settings.goal_objects(), **call)


def _spec_settings(settings: SolveSettings, seed) -> dict[str, Any]:
    """What a single-objective spec sets for every task (each method takes its share)."""
    return {"mode": settings.mode, "seed": seed, "max_failures": settings.max_failures,
            "success_threshold": settings.success_threshold, "metric": settings.metric,
            "pop_size": settings.pop_size, "max_iter": settings.max_iter}


def study_call(settings: SolveSettings, method: str, params: dict[str, float], seed
               ) -> dict[str, Any]:
    """The ``solve_ik`` keywords of one task of ``method``: the spec's settings it takes and
    its parameter overrides; under ``budget = "nfev"`` a metaheuristic's run gets
    ``max_nfev`` = N·T and the iterations that spend it
    (:func:`~eosma.ik.paper_rule.equal_nfev_iterations`)."""
    ik = get_ik_method(method)
    shared = _spec_settings(settings, seed)
    if settings.budget == "nfev" and "max_nfev" in ik.study_keywords:
        shared["max_nfev"] = settings.pop_size * settings.max_iter
        shared["max_iter"] = equal_nfev_iterations(ik.name, settings.mode, settings.pop_size,
                                                   shared["max_nfev"], **params)
    return ik.study_call(shared, params)


def init_worker(settings: SolveSettings, methods: tuple[str, ...], parent_pid: int) -> None:
    """Process-pool initializer: die with the parent ``parent_pid``, ignore Ctrl-C (the
    parent stops the run) and take SIGTERM's default (a forked worker may inherit the
    parent's handler), warm up, and freeze the heap (numba's many objects) so that a full
    garbage collection, which would otherwise take a few hundred ms in the middle of some
    task, stays cheap."""
    from eosma.bench.lifetime import tie_to_parent

    tie_to_parent(parent_pid)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    warm_up(settings, methods)
    gc.freeze()


def ping() -> dict[str, Any]:
    """A no-op task that makes a pool start its workers: the worker's pid and the CPU
    target its numba compiles for (:func:`eosma.bench.fingerprint.cpu_target`)."""
    from eosma.bench.fingerprint import cpu_target

    return {"pid": os.getpid(), **cpu_target()}


def run_task(settings: SolveSettings, task: Task) -> dict[str, Any]:
    """Solve one task; the row for the store (arrays as numpy, converted by the parent)."""
    if settings.mode == MULTIOBJECTIVE:
        return run_pareto_task(settings, task)
    from eosma.ik import solve_ik

    seed = task_seed(settings.seed, task.label, task.target_index, task.run)
    call = study_call(settings, task.method, dict(task.params), seed)
    t0 = time.perf_counter()
    res = solve_ik(settings.chain(), task.target, method=task.method,
                   goals=settings.goal_objects(), **call)
    task_time = time.perf_counter() - t0
    return {
        "algorithm": task.label, "target": task.target_index, "run": task.run,
        "method": res.method, "params": _jsonable(res.settings),
        "seed": {"entropy": settings.seed,
                 "spawn_key": list(task_spawn_key(task.label, task.target_index, task.run))},
        "fitness": res.fitness, "success": res.success,
        "position_error": res.position_error, "orientation_error": res.orientation_error,
        "rotation_error": res.rotation_error, "q": np.asarray(res.q, dtype=float),
        "within_limits": res.within_limits, "nfev": res.nfev, "nit": res.nit,
        "restarts": res.restarts, "time_s": res.kernel_time_s, "task_time_s": task_time,
        "run_fitness": [float(v) for v in res.run_fitness],
        "history": np.asarray(res.history, dtype=float),
    }


def _jsonable(settings: dict[str, Any]) -> dict[str, Any]:
    return {k: v.item() if isinstance(v, np.generic) else v for k, v in settings.items()}


def run_pareto_task(settings: SolveSettings, task: Task) -> dict[str, Any]:
    """One bi-objective task: a ``pareto_ik`` run (the method's solve) seeded with the int of
    the task's stream; its final archive (front ``F``: position error m, orientation error
    rad; joints ``q``), hypervolume at the spec's reference point, evaluations and kernel
    time."""
    seed = int_seed(task_seed(settings.seed, task.label, task.target_index, task.run))
    assert settings.archive_size is not None  # bi-objective settings carry one
    solve = get_ik_method(task.method, multiobjective=True).solve
    t0 = time.perf_counter()
    res = solve(settings.chain(), task.target, metric=settings.metric, seed=seed,
                ref=settings.ref, pop_size=settings.pop_size, max_iter=settings.max_iter,
                archive_size=settings.archive_size, **dict(task.params))
    task_time = time.perf_counter() - t0
    assert res.hypervolume is not None  # bi-objective settings carry the reference point
    return {
        "algorithm": task.label, "target": task.target_index, "run": task.run,
        "method": res.method,
        "seed": {"entropy": settings.seed,
                 "spawn_key": list(task_spawn_key(task.label, task.target_index, task.run)),
                 "int": seed},
        "hypervolume": float(res.hypervolume), "knee": int(res.knee),
        "F": np.asarray(res.F, dtype=float), "q": np.asarray(res.q, dtype=float),
        "nfev": int(res.nfev), "time_s": float(res.time_s), "task_time_s": task_time,
    }


def run_batch(settings: SolveSettings, tasks: list[Task]) -> list[dict[str, Any]]:
    """Solve a batch; a task that raises gives ``{"key", "error"}`` instead of a row."""
    rows = []
    for task in tasks:
        try:
            rows.append(run_task(settings, task))
        except Exception as exc:
            rows.append({"key": task.key, "error": f"{type(exc).__name__}: {exc}",
                         "traceback": traceback.format_exc()})
    return rows
