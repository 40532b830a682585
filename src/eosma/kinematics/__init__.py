"""Kinematic models: chains, forward kinematics, orientation metrics, built-in robots."""

from typing import Any

from eosma.kinematics.chain import Chain
from eosma.kinematics.orientation import (
    euler_eq26,
    euler_to_matrix,
    matrix_to_quaternion,
    quaternion_to_matrix,
    rotation_error,
)
from eosma.kinematics.pose import Pose
from eosma.kinematics.robots import get_robot, register_robot, robot_names

__all__ = [
    "Chain",
    "Pose",
    "euler_eq26",
    "euler_to_matrix",
    "get_robot",
    "matrix_to_quaternion",
    "quaternion_to_matrix",
    "register_robot",
    "robot_names",
    "rotation_error",
]


def __getattr__(name: str) -> Any:
    """A submodule by attribute (``eosma.kinematics.urdf`` after a bare ``import eosma``): it is
    imported on first use, as ``import eosma.kinematics.urdf`` would."""
    import importlib
    import importlib.util

    if not name.startswith("_") and importlib.util.find_spec(f"{__name__}.{name}"):
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
