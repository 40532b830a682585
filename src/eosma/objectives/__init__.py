"""What the optimizers minimise: the :class:`Problem` contract (``problem``), the compiled
dispatcher every kernel evaluates through (``dispatch``), the IK objectives of the paper
(``ik``, ``ik_kernel``) and classic test functions (``test_functions``). Imports only
:mod:`eosma.kinematics` (and the shared checks)."""

from typing import Any

from eosma.objectives.ik import BIOBJECTIVE, METRICS, MODES, ik_objective
from eosma.objectives.problem import Problem, check_bounds
from eosma.objectives.test_functions import TEST_FUNCTIONS

__all__ = ["BIOBJECTIVE", "METRICS", "MODES", "TEST_FUNCTIONS", "Problem", "check_bounds",
           "ik_objective"]


def __getattr__(name: str) -> Any:
    """A submodule by attribute (``eosma.objectives.goals`` after a bare ``import eosma``): it is
    imported on first use, as ``import eosma.objectives.goals`` would."""
    import importlib
    import importlib.util

    if not name.startswith("_") and importlib.util.find_spec(f"{__name__}.{name}"):
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
