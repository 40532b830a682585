"""Test algorithms for the plugin tests: a compiled kernel and a recording ask/tell optimizer."""

from __future__ import annotations

import numpy as np
from numba import njit

from eosma.objectives import Problem
from eosma.optim import (
    AlgorithmSpec,
    AskTellAlgorithm,
    Param,
)
from eosma.optim.ops import evaluate_budget, initial_evaluation, should_stop, update_best
from eosma.optim.rng import rand

SPHERE = Problem.test_function("sphere", 4)
POSITION = [0.5, -0.75, 0.75]


@njit(cache=True)
def uniform_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    """Uniform random search in a box of relative size params[0] around the best point."""
    N, D = X.shape
    X, f, history = X.copy(), np.empty(N), np.empty(max(max_iter, 1))
    best, best_f, nfev, done = initial_evaluation(problem, X, f, max_nfev, target, history)
    if done:
        return best, best_f, nfev, 0, history[:1]
    nit = 0
    for t in range(max_iter):
        for i in range(N):
            for j in range(D):
                v = best[j] + params[0] * (ub[j] - lb[j]) * (2.0 * rand(rng) - 1.0)
                X[i, j] = min(max(v, lb[j]), ub[j])
        nfev += evaluate_budget(problem, X, f, nfev, max_nfev)
        best_f = update_best(best, best_f, X, f)
        history[t] = best_f
        nit = t + 1
        if should_stop(nfev, max_nfev, best_f, target):
            break
    return best, best_f, nfev, nit, history[:nit]


def compiled_spec(name: str = "Uniform-RS") -> AlgorithmSpec:
    return AlgorithmSpec(name=name, kernel=uniform_kernel,
                         domains={"width": Param(0.2, 0, 1, low_open=True)}, pop_size=8,
                         max_iter=50, citation="a test kernel", min_pop_size=1)


class Recorder:
    """Gaussian steps around the best point, ``pop_size`` per ask, some outside the box (so
    the clipping shows); it records what it was told."""

    def __init__(self, dim, lower, upper, rng, pop_size, max_iter, radius):
        self.rng, self.k, self.span = rng, pop_size, upper - lower
        self.x, self.fx = lower + rng.random(dim) * self.span, np.inf
        self.radius = radius
        self.told: list[tuple[np.ndarray, np.ndarray]] = []

    def ask(self) -> np.ndarray:
        return self.x + self.radius * self.span * self.rng.standard_normal((self.k, self.x.size))

    def tell(self, X: np.ndarray, f: np.ndarray) -> None:
        self.told.append((X, f))
        i = int(np.argmin(f))
        if f[i] < self.fx:
            self.x, self.fx = X[i], f[i]


RECORDERS: list[Recorder] = []


def make_recorder(dim, lower, upper, rng, pop_size, max_iter, radius=0.3, spread=0.0
                  ) -> Recorder:
    RECORDERS.append(Recorder(dim, lower, upper, rng, pop_size, max_iter, radius))
    return RECORDERS[-1]


def ask_tell_spec(name: str = "Gauss-AT", **domains: Param) -> AskTellAlgorithm:
    return AskTellAlgorithm(name=name, make=make_recorder,
                            domains=domains or {"radius": Param(0.3, 0, 10, low_open=True)},
                            pop_size=7, max_iter=40, citation="a test optimizer")
