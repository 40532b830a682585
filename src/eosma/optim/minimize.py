"""The Python entry points of the optimizers: :func:`minimize` (single objective) and
:func:`minimize_multi` (a Pareto archive). Both check the settings against the algorithm's
domains, draw the initial population from the run's Generator, load the compiled kernel off
the clock, and time the run alone."""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from eosma.objectives import Problem
from eosma.optim.base import (
    ARCHIVE_SIZE,
    MAX_NFEV,
    TARGET,
    AlgorithmSpec,
    MOResult,
    OptimizeResult,
    as_generator,
    initial_population,
    param_vector,
)
from eosma.optim.ops import INT_MAX
from eosma.optim.registry import get_algorithm
from eosma.optim.rng import stream_state

Seed = int | np.random.SeedSequence | np.random.Generator | None


@dataclass(frozen=True)
class _Run:
    """What both entry points settle before a run: the algorithm, its checked settings,
    population size, iterations, evaluation budget and Generator."""

    spec: Any
    settings: dict[str, Any]
    pop_size: int
    max_iter: int
    budget: int
    rng: np.random.Generator

    def result_settings(self, **extra: Any) -> dict[str, Any]:
        return {**self.settings, "pop_size": self.pop_size, "max_iter": self.max_iter, **extra}


def _prepare(method: str, problem: Problem, multiobjective: bool, seed: Seed,
             preset: str | None, pop_size: int | None, max_iter: int | None,
             max_nfev: int | None, params: dict[str, float]) -> _Run:
    spec = get_algorithm(method)
    if spec.multiobjective != multiobjective:
        other = "minimize" if spec.multiobjective else "minimize_multi"
        kind = "multi-objective" if spec.multiobjective else "single-objective"
        raise ValueError(f"{spec.name} is {kind}; use eosma.optim.{other}")
    if multiobjective and problem.n_obj < 2:
        raise ValueError(f"{spec.name} needs a problem with two or more objectives")
    if not multiobjective and problem.n_obj != 1:
        raise ValueError(f"problem has {problem.n_obj} objectives; {spec.name} needs one")
    settings = spec.resolve(preset, {"pop_size": pop_size, "max_iter": max_iter, **params})
    budget = INT_MAX if max_nfev is None else int(spec.check("max_nfev", max_nfev, MAX_NFEV))
    return _Run(spec, settings, int(settings["pop_size"]), int(settings["max_iter"]), budget,
                as_generator(seed))


def _warm_up(spec: AlgorithmSpec, problem: Problem, stop: float | int) -> None:
    """Load (or compile) the kernel for this problem's types before the clock starts, so that
    ``time_s`` measures the run, not numba's one-off start-up. ``stop``: the kernel's
    seventh argument (the target fitness, or a multi-objective kernel's archive size)."""
    if getattr(spec.kernel, "signatures", True):
        return
    n = max(spec.min_pop_size, 4)
    X = initial_population(np.random.default_rng(0), problem, n, None)
    if problem.callback is not None:  # never call the user's function for a warm-up
        problem = replace(problem, callback=lambda X: np.zeros((X.shape[0], problem.n_obj)))
    with problem.bind() as rec:
        spec.kernel(rec, problem.lower, problem.upper, X, 1, n, stop,
                    stream_state(np.random.default_rng(0)), param_vector(spec, spec.params))


def _message(nfev: int, budget: int, nit: int) -> str:
    return (f"evaluation budget of {budget} spent" if nfev >= budget
            else f"{nit} iterations done")


def minimize(problem: Problem, method: str = "EOSMA", *, seed: Seed = None,
             pop_size: int | None = None, max_iter: int | None = None,
             max_nfev: int | None = None, target_fitness: float | None = None,
             preset: str | None = None, x0: np.ndarray | None = None,
             **params: float) -> OptimizeResult:
    """Minimise a single-objective :class:`~eosma.objectives.Problem` with a registered
    algorithm (a compiled kernel, or a Python ask/tell optimizer: :mod:`eosma.optim.ask_tell`).

    ``preset`` picks a parameter set of the algorithm (for EOSMA: ``"scenario1"``,
    ``"scenario2"``); explicit keywords override it. ``target_fitness`` stops a run early.
    """
    run = _prepare(method, problem, False, seed, preset, pop_size, max_iter, max_nfev, params)
    spec = run.spec
    target = (-np.inf if target_fitness is None
              else spec.check("target_fitness", target_fitness, TARGET))
    if isinstance(spec, AlgorithmSpec):
        values = param_vector(spec, run.settings)
        X0 = initial_population(run.rng, problem, run.pop_size, x0)
        _warm_up(spec, problem, -np.inf)
        t0 = time.perf_counter()
        with problem.bind() as rec:
            x, fun, nfev, nit, history = spec.kernel(
                rec, problem.lower, problem.upper, X0, run.max_iter, run.budget, target,
                stream_state(run.rng), values)
    else:  # a Python ask/tell optimizer (eosma.optim.ask_tell)
        from eosma.optim.ask_tell import run_ask_tell

        if x0 is not None:
            raise ValueError(f"{spec.name} is an ask/tell optimizer, which takes no x0")
        t0 = time.perf_counter()
        x, fun, nfev, nit, history = run_ask_tell(spec, problem, run.rng, run.settings,
                                                  run.budget, target)
    elapsed = time.perf_counter() - t0
    fun = float(fun)
    message = (f"target fitness {target:g} reached" if fun <= target
               else _message(nfev, run.budget, nit))
    return OptimizeResult(
        x=np.asarray(x), fun=fun, nfev=int(nfev), nit=int(nit), history=np.asarray(history),
        success=bool(np.isfinite(fun) and (target_fitness is None or fun <= target)),
        message=message, method=spec.name, time_s=elapsed, settings=run.result_settings(),
        seed=seed if isinstance(seed, int) else None,
    )


def minimize_multi(problem: Problem, method: str = "MOEOSMA", *, seed: Seed = None,
                   pop_size: int | None = None, max_iter: int | None = None,
                   archive_size: int | None = None, max_nfev: int | None = None,
                   preset: str | None = None, x0: np.ndarray | None = None,
                   **params: float) -> MOResult:
    """Approximate the Pareto front of a multi-objective problem with a registered algorithm.

    Multi-objective kernels share one signature::

        kernel(problem, lb, ub, X0, max_iter, max_nfev, archive_size, rng, params)
            -> (archive_X, archive_F, nfev, nit)

    with the budget rules of the single-objective contract. ``archive_size`` defaults to the
    population size (the paper: 100 and 100).
    """
    run = _prepare(method, problem, True, seed, preset, pop_size, max_iter, max_nfev, params)
    spec = run.spec
    capacity = spec.check("archive_size", run.pop_size if archive_size is None
                          else archive_size, ARCHIVE_SIZE)
    values = param_vector(spec, run.settings)
    X0 = initial_population(run.rng, problem, run.pop_size, x0)
    _warm_up(spec, problem, capacity)
    t0 = time.perf_counter()
    with problem.bind() as rec:
        AX, AF, nfev, nit = spec.kernel(rec, problem.lower, problem.upper, X0, run.max_iter,
                                        run.budget, capacity, stream_state(run.rng), values)
    elapsed = time.perf_counter() - t0
    return MOResult(X=np.asarray(AX), F=np.asarray(AF), nfev=int(nfev), nit=int(nit),
                    message=_message(nfev, run.budget, nit), method=spec.name,
                    time_s=elapsed, settings=run.result_settings(archive_size=capacity),
                    seed=seed if isinstance(seed, int) else None)
