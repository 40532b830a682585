"""What the optimizers minimise: the :class:`Problem` contract (``problem``), the compiled
dispatcher every kernel evaluates through (``dispatch``), the IK objectives of the paper
(``ik``, ``ik_kernel``) and classic test functions (``test_functions``). Imports only
:mod:`eosma.kinematics` (and the shared checks)."""

from eosma.objectives.ik import BIOBJECTIVE, METRICS, MODES, ik_objective
from eosma.objectives.problem import Problem, check_bounds
from eosma.objectives.test_functions import TEST_FUNCTIONS

__all__ = ["BIOBJECTIVE", "METRICS", "MODES", "TEST_FUNCTIONS", "Problem", "check_bounds",
           "ik_objective"]
