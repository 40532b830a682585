"""What a spec's algorithm entries resolve to before any worker starts: each loaded, each
parameter override named and in its domain, the population large enough."""

from __future__ import annotations

from typing import Any

from eosma.bench.errors import SpecError
from eosma.bench.spec import ExperimentSpec
from eosma.ik.method_record import IKMethod


def resolve_algorithms(spec: ExperimentSpec) -> dict[str, Any]:
    """Label → loaded :class:`~eosma.optim.base.AlgorithmSpec` of the algorithm each entry's IK
    method runs (or, for a method that runs none, such as eosma's EOSMA-LM and MULTISTART-LM,
    the :class:`~eosma.ik.methods.IKMethod`), after checking that each module loads, each
    parameter override names a parameter of its algorithm and lies in its domain, and the
    population is large enough for it."""
    from eosma.ik.methods import get_ik_method
    from eosma.optim import get_algorithm
    from eosma.optim.base import ARCHIVE_SIZE

    loaded: dict[str, Any] = {}
    for entry in spec.algorithms:
        try:
            method = get_ik_method(entry.method, multiobjective=spec.multiobjective)
            algo = None if method.algorithm is None else get_algorithm(method.algorithm)
        except ImportError as exc:
            raise SpecError(f"algorithm {entry.method} is registered but cannot be loaded "
                            f"({exc}); leave it out with --algorithms") from None
        except ValueError as exc:
            raise SpecError(f"{entry.label}: {exc}") from None
        if algo is None:  # no algorithm parameters
            if entry.params:
                raise SpecError(f"{entry.label}: {method.name} takes no parameter overrides")
            if spec.mode == "pose" and spec.metric not in method.metrics:
                raise SpecError(f"{entry.label}: {method.name} refines the "
                                f"{' or '.join(method.metrics)} rotation error; give the spec "
                                f"metric = \"{method.metrics[0]}\"")
            loaded[entry.label] = method
            continue
        unknown = sorted(set(entry.params) - set(algo.params))
        if unknown:
            raise SpecError(f"{entry.label}: {algo.name} has no parameter "
                            f"{', '.join(unknown)}; parameters: {', '.join(algo.params)}")
        if spec.population < algo.min_pop_size:
            raise SpecError(f"{entry.label}: {algo.name} needs pop_size ≥ {algo.min_pop_size}, "
                            f"the spec has {spec.pop_size}")
        try:  # every value in its domain before any worker starts
            max_iter = spec.max_iter
            if spec.max_nfev is not None:
                from eosma.ik.paper_rule import equal_nfev_iterations

                max_iter = equal_nfev_iterations(algo.name, spec.mode, spec.population,
                                                 spec.max_nfev, **entry.params)
            algo.resolve(None, {"pop_size": spec.pop_size, "max_iter": max_iter,
                                **entry.params})
            if spec.multiobjective:
                algo.check("archive_size", spec.archive_size, ARCHIVE_SIZE)
        except (TypeError, ValueError) as exc:
            raise SpecError(f"{entry.label}: {exc}") from None
        loaded[entry.label] = algo
    return loaded


def resolved_params(spec: ExperimentSpec) -> dict[str, dict[str, Any]]:
    """Label → every setting its runs use, for a multi-objective spec (pareto_ik: no preset,
    the spec's budget and archive). Single-objective rows carry the settings their IK method
    reports it ran with (``IKResult.settings``), so nothing is derived here for them."""
    out: dict[str, dict[str, Any]] = {}
    if not spec.multiobjective:
        return out
    for entry, algo in zip(spec.algorithms, resolve_algorithms(spec).values(), strict=True):
        if isinstance(algo, IKMethod):  # a method that runs no algorithm: its own settings
            continue
        settings = algo.resolve(None, {"pop_size": spec.pop_size, "max_iter": spec.max_iter,
                                       **entry.params})
        out[entry.label] = {"preset": None, **settings, "archive_size": spec.archive_size}
    return out
