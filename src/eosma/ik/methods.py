"""The registry of IK methods: each is found by name, declares the keywords it takes, and
returns an :class:`~eosma.ik.result.IKResult` whose ``settings`` say what it ran with.

* ``EOSMA-LM`` (the default, eosma's own): :mod:`eosma.ik.hybrid`.
* ``MULTISTART-LM``: its local phase from random starts only, the gradient baseline.
* every single-objective algorithm of :mod:`eosma.optim.registry` (``EOSMA``, ``DE``, …, and
  those added by ``register_algorithm`` or an entry point) run by the paper's rule:
  :mod:`eosma.ik.paper_rule`.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

from eosma.ik import hybrid, paper_rule
from eosma.ik.result import IKResult
from eosma.kinematics import Chain
from eosma.optim import algorithm_names, get_algorithm
from eosma.optim.registry import Algorithm, raise_if_broken

DEFAULT = hybrid.NAME


def _keywords(func: Callable) -> tuple[str, ...]:
    return tuple(name for name, p in inspect.signature(func).parameters.items()
                 if p.kind is inspect.Parameter.KEYWORD_ONLY)


@dataclass(frozen=True)
class IKMethod:
    """An IK method: ``solve(chain, target, **keywords) -> IKResult``."""

    name: str
    summary: str
    solve: Callable[..., IKResult]
    keywords: tuple[str, ...]
    takes_algorithm_params: bool = False
    study_keywords: tuple[str, ...] = ("mode", "seed")  # what a study's spec sets for it

    def study_call(self, spec_settings: dict, params: dict) -> dict:
        """The keywords of one study task: the spec's settings this method takes, then the
        algorithm parameter overrides (a metaheuristic's)."""
        if params and not self.takes_algorithm_params:
            raise ValueError(f"{self.name} takes no algorithm parameters, got "
                             f"{', '.join(sorted(params))}")
        return {**{k: spec_settings[k] for k in self.study_keywords if k in spec_settings},
                **params}

    def check_keywords(self, given: dict) -> None:
        """A ValueError naming what ``self`` takes when ``given`` has anything else."""
        unknown = sorted(k for k, v in given.items() if k not in self.keywords
                         and v is not None and not self.takes_algorithm_params)
        if unknown:
            raise ValueError(f"{', '.join(unknown)}: not a keyword of {self.name}; it takes "
                             f"{', '.join(self.keywords)}")


HYBRID = IKMethod(
    name=hybrid.NAME, summary="seed-first projected LM, random restarts, EOSMA fallback "
                              "(eosma's own; to 1e-9 m / 1e-9 rad)",
    solve=hybrid.solve, keywords=_keywords(hybrid.solve))
MULTISTART = IKMethod(
    name=hybrid.MULTISTART, summary="random restarts of EOSMA-LM's projected LM, no global "
                                    "phase (the gradient baseline)",
    solve=hybrid.solve_multistart, keywords=_keywords(hybrid.solve_multistart))
OWN_METHODS = {m.name: m for m in (HYBRID, MULTISTART)}  # eosma's own: no algorithm params


_paper_methods: dict[str, tuple[Algorithm, IKMethod]] = {}  # name → (its spec, the method)


def _paper_method(algorithm: str) -> IKMethod:
    """The IK method of ``algorithm``, remade when the registry holds another spec under that
    name (``register_algorithm(..., replace=True)``)."""
    spec = get_algorithm(algorithm)
    cached = _paper_methods.get(algorithm)
    if cached is None or cached[0] is not spec:
        _paper_methods[algorithm] = (spec, _make_paper_method(spec))
    return _paper_methods[algorithm][1]


def _make_paper_method(spec: Algorithm) -> IKMethod:
    params = tuple(spec.params)
    return IKMethod(name=spec.name, summary=f"{spec.name} by the paper's rule ({spec.citation})",
                    solve=partial(paper_rule.solve, algorithm=spec.name),
                    keywords=_keywords(paper_rule.solve) + params,
                    takes_algorithm_params=True,
                    study_keywords=("mode", "seed", "max_failures", "success_threshold",
                                    "metric", "pop_size", "max_iter", "max_nfev"))


def get_ik_method(name: str) -> IKMethod:
    """An IK method by name (case-insensitive): ``EOSMA-LM`` or any single-objective algorithm
    of the optimizer registry."""
    if not isinstance(name, str):
        raise TypeError(f"method must be a name, got {type(name).__name__}")
    key = name.upper()
    if key in OWN_METHODS:
        return OWN_METHODS[key]
    if key in {n.upper() for n in algorithm_names(multiobjective=True)}:
        raise ValueError(f"{name} is multi-objective; use eosma.ik.pareto.pareto_ik")
    canonical = {n.upper(): n for n in algorithm_names(multiobjective=False)}.get(key)
    if canonical is None:
        raise_if_broken(name)  # an installed plugin that failed to load says why
        raise ValueError(f"unknown IK method {name!r}; methods: {', '.join(ik_method_names())}")
    return _paper_method(canonical)


def ik_method_names() -> list[str]:
    """eosma's own (``EOSMA-LM``, ``MULTISTART-LM``), then the single-objective algorithms of
    the registry."""
    return [*OWN_METHODS, *algorithm_names(multiobjective=False)]


def solve_with(method: IKMethod, chain: Chain, target, **keywords) -> IKResult:
    """``method.solve`` after checking the keywords (None-valued ones it does not take are
    dropped, so callers can pass one set of settings to every method)."""
    if keywords:
        method.check_keywords(keywords)
        keywords = {k: v for k, v in keywords.items() if v is not None or k in method.keywords}
    return method.solve(chain, target, **keywords)
