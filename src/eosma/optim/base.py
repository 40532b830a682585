"""The optimizer contract shared by every algorithm of eosma.

Each algorithm is an :class:`AlgorithmSpec`: a compiled kernel plus its parameters (with the
defaults of its source paper), presets and citation. Every single-objective kernel has one
signature::

    kernel(problem, lb, ub, X0, max_iter, max_nfev, target, rng, params)
        -> (best_x, best_f, nfev, nit, history)

``X0`` (N, D) is the initial population (its row count is the population size), ``params`` a
float64 vector in the order of ``AlgorithmSpec.params``, ``rng`` the xoshiro256++ state of
:mod:`eosma.optim.rng` (drawn from the run's ``numpy.random.Generator``) for every random
draw. Rules every kernel keeps:

* every objective evaluation goes through ``ops.evaluate_budget`` (or the multi-objective
  form) and is counted in ``nfev``, which never passes ``max_nfev``;
* the run stops at the end of the iteration in which the budget is spent or the best fitness
  reaches ``target``;
* ``history[k]`` is the best fitness found after iteration k + 1 (non-increasing), and
  ``nit`` the iterations done. An initial evaluation of X0 that the source algorithm does
  before its main loop is counted in ``nfev`` but is no iteration; should the budget end there,
  ``nit`` is 0 and ``history`` holds that one best value;
* points are repaired into [lb, ub] before they are evaluated, by the source algorithm's own
  rule (clipping, midpoint, redraw: see ``ops``).

:func:`minimize` is the one Python entry point around them; it also runs the plain-Python
ask/tell optimizers of :mod:`eosma.optim.ask_tell` under the same rules (not compiled, so
their times are not comparable). ``docs/extending.md`` shows how to add either kind.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any

import numpy as np

from eosma.checks import Param, real_array
from eosma.objectives import Problem
from eosma.optim.ops import INT_MAX

MAX_POP = 10**6  # population and archive rows: memory stays bounded
MAX_ITER = 10**7  # a run keeps one best value per iteration (80 MB at most)
MAX_ITER_PARAM = Param(None, 1, MAX_ITER, integer=True)
MAX_NFEV = Param(None, 1, INT_MAX, integer=True, note="default: no limit")
ARCHIVE_SIZE = Param(None, 1, MAX_POP, integer=True, note="default: pop_size")
TARGET = Param(None, -np.inf, np.inf, low_open=False, note="default: -∞, no target")


class AlgorithmParameters:
    """The parameter handling that :class:`AlgorithmSpec` and
    :class:`~eosma.optim.ask_tell.AskTellAlgorithm` share: it reads only the attributes
    declared here (the fields of both)."""

    name: str
    domains: Mapping[str, Param]
    pop_size: int
    max_iter: int
    presets: Mapping[str, Mapping[str, Any]]
    evals_per_iter: Callable[[int, Mapping[str, float]], float] | None
    min_pop_size: int
    params: Mapping[str, float]

    def _init_parameters(self) -> None:
        """Check the domains and presets; freeze ``domains`` and set ``params``."""
        for key, domain in dict(self.domains).items():
            if not isinstance(domain, Param):
                raise TypeError(f"{self.name}: parameter {key!r} needs an eosma.checks.Param "
                                f"(default and domain), got {domain!r}")
        object.__setattr__(self, "domains", MappingProxyType(dict(self.domains)))
        object.__setattr__(self, "params", MappingProxyType(
            {k: p.default for k, p in self.domains.items()}))
        for preset in self.presets:
            self.resolve(preset, {})

    @property
    def pop_domain(self) -> Param:
        """pop_size: at least ``min_pop_size``, at most ``MAX_POP``."""
        return Param(self.pop_size, self.min_pop_size, MAX_POP, integer=True)

    def all_domains(self) -> dict[str, Param]:
        """pop_size, max_iter and the algorithm's parameters, with their domains."""
        return {"pop_size": self.pop_domain,
                "max_iter": replace(MAX_ITER_PARAM, default=self.max_iter), **self.domains}

    def check(self, name: str, value: Any, domain: Param | None = None) -> int | float:
        """``value`` checked against the domain of parameter ``name`` (or ``domain``)."""
        domain = self.all_domains()[name] if domain is None else domain
        return domain.check(value, f"{self.name} parameter {name}")

    def resolve(self, preset: str | None, overrides: Mapping[str, Any]) -> dict[str, Any]:
        """Parameters, population size and iterations after a preset and explicit overrides,
        each checked against its domain (the values themselves are returned as given)."""
        domains = self.all_domains()
        settings: dict[str, Any] = {k: p.default for k, p in domains.items()}
        if preset is not None:
            if preset not in self.presets:
                raise ValueError(f"{self.name} has no preset {preset!r}; presets: "
                                 f"{', '.join(self.presets) or 'none'}")
            settings.update(self.presets[preset])
        for key, value in overrides.items():
            if value is None:
                continue
            if key not in settings:
                raise ValueError(f"{self.name} has no parameter {key!r}; parameters: "
                                 f"{', '.join(sorted(settings))}")
            settings[key] = value
        for key, domain in domains.items():
            self.check(key, settings[key], domain)
        return settings

    def evaluations_per_iteration(self, pop_size: int, params: Mapping[str, float]) -> float:
        """Evaluations of one iteration (their mean over a run where they vary, an upper bound
        where they are random): ``pop_size`` unless the algorithm says otherwise."""
        return (float(pop_size) if self.evals_per_iter is None
                else float(self.evals_per_iter(pop_size, params)))

    def budget(self, pop_size: int, max_iter: int, params: Mapping[str, float]) -> int:
        """Evaluations of a full run (an estimate where an algorithm's cost is random)."""
        return round(self.evaluations_per_iteration(pop_size, params) * max_iter)


@dataclass(frozen=True)
class AlgorithmSpec(AlgorithmParameters):
    """An algorithm: its compiled kernel, parameters (name → :class:`~eosma.checks.Param`,
    the default and domain of its source paper) and citation. ``params`` is name → default,
    in the kernel's order."""

    name: str
    kernel: Callable
    domains: Mapping[str, Param]
    pop_size: int
    max_iter: int
    citation: str
    multiobjective: bool = False
    presets: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    evals_per_iter: Callable[[int, Mapping[str, float]], float] | None = None
    min_pop_size: int = 2
    params: Mapping[str, float] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._init_parameters()

    @property
    def compiled(self) -> bool:
        """Whether the kernel is numba-compiled (its times compare with the built-ins'); an
        ask/tell optimizer (:mod:`eosma.optim.ask_tell`) is not."""
        return hasattr(self.kernel, "signatures")


@dataclass
class OptimizeResult:
    """Outcome of one optimizer run; field names follow ``scipy.optimize``."""

    x: np.ndarray
    fun: float
    nfev: int
    nit: int
    history: np.ndarray
    success: bool
    message: str
    method: str
    time_s: float
    settings: dict[str, Any]
    seed: int | None = None


def param_vector(spec: AlgorithmSpec, settings: Mapping[str, Any]) -> np.ndarray:
    """The kernel's parameter vector (in ``spec.params`` order), read-only: the type the
    default IK method's built-in EOSMA call has, so one compiled kernel serves both."""
    values = np.array([float(settings[key]) for key in spec.params])
    values.setflags(write=False)
    return values


def as_generator(seed: int | np.random.SeedSequence | np.random.Generator | None
                 ) -> np.random.Generator:
    """A Generator from a seed, a SeedSequence or a Generator (used as is)."""
    if isinstance(seed, np.random.Generator):
        return seed
    if isinstance(seed, bool) or not (seed is None or isinstance(seed, int | np.integer |
                                                                   np.random.SeedSequence)):
        raise TypeError(f"seed must be an int, a SeedSequence or a Generator, got {seed!r}")
    return np.random.default_rng(seed)


def initial_population(rng: np.random.Generator, problem: Problem, pop_size: int,
                       x0: np.ndarray | None) -> np.ndarray:
    """Uniform random population in the box; rows of ``x0`` (clipped to it) come first."""
    lb, ub = problem.lower, problem.upper
    X = lb + rng.random((pop_size, problem.dim)) * (ub - lb)
    if x0 is not None:
        seeds = np.atleast_2d(real_array(x0, "x0", ndim=(1, 2)))
        if seeds.shape[1] != problem.dim:
            raise ValueError(f"x0 must have {problem.dim} coordinates, got {seeds.shape[1]}")
        k = min(len(seeds), pop_size)
        X[:k] = np.clip(seeds[:k], lb, ub)
    return np.ascontiguousarray(X)


@dataclass
class MOResult:
    """Outcome of one multi-objective run: the final archive (Pareto set and front)."""

    X: np.ndarray  # (K, D) non-dominated solutions
    F: np.ndarray  # (K, M) their objective vectors
    nfev: int
    nit: int
    message: str
    method: str
    time_s: float
    settings: dict[str, Any]
    seed: int | None = None
