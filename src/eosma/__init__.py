"""eosma: inverse kinematics of redundant robot arms with EOSMA and other metaheuristics."""

__version__ = "0.1.0"

from eosma._cache import configure as _configure_cache  # before any kernel module

CACHE_FOLDER = _configure_cache(__version__)

from eosma.ik import (  # noqa: E402
    IKBatchResult,
    IKResult,
    PathResult,
    solve_ik,
    solve_ik_batch,
    solve_path,
    straight_line,
)
from eosma.kinematics import Chain, Pose, get_robot, robot_names  # noqa: E402
from eosma.objectives import Problem  # noqa: E402
from eosma.optim import algorithm_names, minimize, register_algorithm  # noqa: E402

__all__ = ["Chain", "IKBatchResult", "IKResult", "PathResult", "Pose", "Problem",
           "algorithm_names",
           "get_robot", "minimize", "register_algorithm", "robot_names", "solve_ik",
           "solve_ik_batch", "solve_path", "straight_line"]
