"""Optimizers: the shared contract (``base``), the registry, the entry points ``minimize`` /
``minimize_multi`` and the algorithms."""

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
