"""Plain-Python optimizers for prototyping: the ask/tell protocol.

An :class:`AskTellAlgorithm` names a factory::

    make(dim, lower, upper, rng, pop_size, max_iter, **params) -> optimizer

whose optimizer has two methods:

* ``ask() -> X``: a (k, dim) array of points to evaluate next (k ≥ 1, any k per call);
* ``tell(X, f)``: those points, as evaluated, and their fitness (k,).

``rng`` is a ``numpy.random.Generator`` drawn from the run's Generator (the same seed gives
the same run); it is the optimizer's only source of randomness. ``params`` are the
algorithm's parameters after presets and overrides, each checked against its domain.

:func:`run_ask_tell` (what :func:`eosma.minimize` calls for such an algorithm) keeps the
budget rules of the compiled kernels (:mod:`eosma.optim.base`): one ``ask`` and one ``tell``
per iteration; asked points are clipped into [lower, upper] (a NaN coordinate goes to the
middle of its range) and the clipped points are what is evaluated and told; every evaluation
is counted and ``nfev`` never passes ``max_nfev`` (points beyond it are not evaluated and are
told +inf); the run stops at the end of the iteration in which the budget is spent or the best
fitness reaches the target; ``history[k]`` is the best fitness after iteration k + 1.

Such an algorithm runs the objective through :meth:`eosma.objectives.Problem.__call__` from a
Python loop: its times are not comparable with the compiled kernels' (``compiled`` is False),
and it is single-objective only.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from eosma.checks import Param
from eosma.objectives import Problem
from eosma.optim.base import AlgorithmParameters


class AskTellOptimizer(Protocol):
    """What ``AskTellAlgorithm.make`` returns."""

    def ask(self) -> np.ndarray: ...

    def tell(self, X: np.ndarray, f: np.ndarray) -> None: ...


@dataclass(frozen=True)
class AskTellAlgorithm(AlgorithmParameters):
    """A Python ask/tell optimizer with the parameters, presets and citation of an
    :class:`~eosma.optim.base.AlgorithmSpec` (and its checks): ``make`` builds the optimizer
    of one run (see the module text), ``domains`` its parameters (name →
    :class:`~eosma.checks.Param`), ``pop_size`` / ``max_iter`` the defaults it gets."""

    name: str
    make: Callable[..., AskTellOptimizer]
    domains: Mapping[str, Param]
    pop_size: int
    max_iter: int
    citation: str
    presets: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    evals_per_iter: Callable[[int, Mapping[str, float]], float] | None = None
    min_pop_size: int = 1
    multiobjective: bool = field(default=False, init=False)
    params: Mapping[str, float] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise ValueError(f"an algorithm's name must be a non-empty string, got {self.name!r}")
        if not callable(self.make):
            raise TypeError(f"{self.name}: make must be a callable "
                            "make(dim, lower, upper, rng, pop_size, max_iter, **params) that "
                            f"returns an optimizer with ask() and tell(X, f), got {self.make!r}")
        self._init_parameters()

    @property
    def compiled(self) -> bool:
        """False: a Python loop, not a compiled kernel (times not comparable)."""
        return False


def _asked(spec: AskTellAlgorithm, X: Any, lb: np.ndarray, ub: np.ndarray) -> np.ndarray:
    """The points of one ``ask``, checked and clipped into the box (NaN to the middle)."""
    try:
        X = np.array(X, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"{spec.name}: ask() must return a (k, {lb.size}) array of real "
                        f"numbers, got {type(X).__name__}") from None
    if X.ndim == 1 and X.size == lb.size:
        X = X.reshape(1, -1)
    if X.ndim != 2 or X.shape[1] != lb.size or X.shape[0] == 0:
        raise ValueError(f"{spec.name}: ask() must return a (k, {lb.size}) array with k ≥ 1, "
                         f"got shape {X.shape}")
    X = np.where(np.isnan(X), 0.5 * (lb + ub), X)
    return np.ascontiguousarray(np.clip(X, lb, ub))


def run_ask_tell(spec: AskTellAlgorithm, problem: Problem, rng: np.random.Generator,
                 settings: Mapping[str, Any], max_nfev: int, target: float
                 ) -> tuple[np.ndarray, float, int, int, np.ndarray]:
    """One run of ``spec`` on ``problem`` under the kernels' budget rules (module text):
    (best x, best f, nfev, nit, history). ``settings`` are resolved ones
    (:meth:`AlgorithmSpec.resolve`), ``rng`` the run's Generator."""
    lb, ub = problem.lower, problem.upper
    params = {key: spec.check(key, settings[key]) for key in spec.params}
    opt = spec.make(problem.dim, lb.copy(), ub.copy(), rng.spawn(1)[0],
                    int(settings["pop_size"]), int(settings["max_iter"]), **params)
    if not (callable(getattr(opt, "ask", None)) and callable(getattr(opt, "tell", None))):
        raise TypeError(f"{spec.name}: make(...) must return an optimizer with ask() and "
                        f"tell(X, f), got {type(opt).__name__}")
    best_x: np.ndarray | None = None
    best_f = np.inf
    nfev = nit = 0
    history: list[float] = []
    for _ in range(int(settings["max_iter"])):
        X = _asked(spec, opt.ask(), lb, ub)
        f = np.full(X.shape[0], np.inf)
        n = min(X.shape[0], max_nfev - nfev)
        if n > 0:
            f[:n] = problem(X[:n])
        nfev += n
        i = int(np.argmin(np.where(np.isnan(f), np.inf, f)))
        if f[i] < best_f:  # the first of equal minima, as the kernels' update_best
            best_x, best_f = X[i].copy(), float(f[i])
        elif best_x is None:  # nothing finite yet: the first point, as initial_evaluation
            best_x = X[0].copy()
        opt.tell(X.copy(), f.copy())
        nit += 1
        history.append(best_f)
        if nfev >= max_nfev or best_f <= target:
            break
    assert best_x is not None  # max_iter ≥ 1
    return best_x, best_f, nfev, nit, np.array(history)
