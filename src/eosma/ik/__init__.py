"""IK: targets, the registry of IK methods, and the solvers (one target, batches, paths)."""

from typing import Any

from eosma.ik.methods import IKMethod, get_ik_method, ik_method_names, register_ik_method
from eosma.ik.path import straight_line
from eosma.ik.result import (
    Discontinuity,
    IKBatchResult,
    IKResult,
    PathResult,
    Reconfiguration,
)
from eosma.ik.solve import solve_ik, solve_ik_batch, solve_path
from eosma.ik.target import Target, as_target, ik_problem

__all__ = ["Discontinuity", "IKBatchResult", "IKMethod", "IKResult", "PathResult",
           "Reconfiguration", "Target",
           "as_target", "get_ik_method", "ik_method_names", "ik_problem", "register_ik_method",
           "solve_ik", "solve_ik_batch", "solve_path", "straight_line"]


def __getattr__(name: str) -> Any:
    """A submodule by attribute (``eosma.ik.pareto`` after a bare ``import eosma``): it is
    imported on first use, as ``import eosma.ik.pareto`` would."""
    import importlib
    import importlib.util

    if not name.startswith("_") and importlib.util.find_spec(f"{__name__}.{name}"):
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
