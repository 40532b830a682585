"""Optimizers: the shared contract, the registry and the algorithms."""

from eosma.checks import Param
from eosma.optim.ask_tell import AskTellAlgorithm
from eosma.optim.base import AlgorithmSpec, OptimizeResult, minimize, minimize_multi
from eosma.optim.registry import (
    algorithm_names,
    get_algorithm,
    parameter_table,
    register_algorithm,
)

__all__ = ["AlgorithmSpec", "AskTellAlgorithm", "OptimizeResult", "Param", "algorithm_names",
           "get_algorithm", "minimize", "minimize_multi", "parameter_table",
           "register_algorithm"]
