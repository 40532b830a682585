"""eosma: inverse kinematics of redundant robot arms with EOSMA and other metaheuristics."""

__version__ = "0.2.0"

from eosma._cache import cache_folder as _cache_folder

# numba's disk cache for eosma's kernels, set when numba is first loaded (eosma._jit)
CACHE_FOLDER = _cache_folder(__version__)

from eosma.ik import (  # noqa: E402
    IKBatchResult,
    IKResult,
    PathResult,
    register_ik_method,
    solve_ik,
    solve_ik_batch,
    solve_path,
    straight_line,
)
from eosma.kinematics import Chain, Pose, get_robot, robot_names  # noqa: E402
from eosma.objectives import Problem  # noqa: E402
from eosma.optim import (  # noqa: E402
    MOResult,
    OptimizeResult,
    algorithm_names,
    minimize,
    minimize_multi,
    register_algorithm,
)

__all__ = ["Chain", "IKBatchResult", "IKResult", "MOResult", "OptimizeResult", "PathResult",
           "Pose", "Problem", "Scene", "algorithm_names", "get_robot", "goals", "load_urdf",
           "minimize", "minimize_multi", "pareto_ik", "register_algorithm", "register_ik_method",
           "robot_names", "solve_ik", "solve_ik_batch", "solve_path", "straight_line"]


def __getattr__(name: str):
    """``eosma.pareto_ik`` loads its module (and moocore's hypervolume) on first use,
    ``eosma.load_urdf`` and ``eosma.Scene`` eosma.collision, and a submodule by attribute
    (``eosma.goals``, ``eosma.bench``) is imported on first use, so that ``import eosma`` stays
    light."""
    import importlib
    import importlib.util

    if name == "pareto_ik":
        from eosma.ik.pareto import pareto_ik

        return pareto_ik
    if name == "load_urdf":  # with the links' collision shapes (eosma.collision)
        from eosma.collision.urdf import load_urdf

        return load_urdf
    if name == "Scene":
        from eosma.collision.scene import Scene

        return Scene
    if not name.startswith("_") and importlib.util.find_spec(f"eosma.{name}"):
        return importlib.import_module(f"eosma.{name}")
    raise AttributeError(f"module 'eosma' has no attribute {name!r}")
