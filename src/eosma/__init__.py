"""eosma: inverse kinematics of redundant robot arms with EOSMA and other metaheuristics."""

from eosma.ik import (
    IKBatchResult,
    IKResult,
    PathResult,
    solve_ik,
    solve_ik_batch,
    solve_path,
    straight_line,
)
from eosma.kinematics import Chain, get_robot, robot_names
from eosma.optim import algorithm_names, minimize
from eosma.problems import Problem

__version__ = "0.1.0"

__all__ = ["Chain", "IKBatchResult", "IKResult", "PathResult", "Problem", "algorithm_names",
           "get_robot", "minimize", "robot_names", "solve_ik", "solve_ik_batch", "solve_path",
           "straight_line"]
