"""Optimizers: the shared contract (``base``), the registry, the entry points ``minimize`` /
``minimize_multi`` and the algorithms."""

from typing import Any

from eosma.checks import Param
from eosma.optim.ask_tell import AskTellAlgorithm
from eosma.optim.base import AlgorithmSpec, MOResult, OptimizeResult
from eosma.optim.minimize import minimize, minimize_multi
from eosma.optim.registry import (
    algorithm_names,
    get_algorithm,
    parameter_table,
    register_algorithm,
)

__all__ = ["AlgorithmSpec", "AskTellAlgorithm", "MOResult", "OptimizeResult", "Param",
           "algorithm_names", "get_algorithm", "minimize", "minimize_multi", "parameter_table",
           "register_algorithm"]


def __getattr__(name: str) -> Any:
    """A submodule by attribute (``eosma.optim.indicators`` after a bare ``import eosma``): it is
    imported on first use, as ``import eosma.optim.indicators`` would."""
    import importlib
    import importlib.util

    if not name.startswith("_") and importlib.util.find_spec(f"{__name__}.{name}"):
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
