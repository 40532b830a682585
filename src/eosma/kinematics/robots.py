"""Built-in robot models as plain data, and the name registry."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from eosma.kinematics.chain import Chain

PI = np.pi


def paper7dof() -> Chain:
    """The 7-DOF arm of the EOSMA paper, Table 1 (standard DH, Eq. 22), limits as printed.

    Table 1 prints open intervals; the closed box is used, as any optimizer's bounds are.
    """
    return Chain.from_dh(
        "paper7dof",
        a=[0.0, 0.2, 0.25, 0.3, 0.2, 0.2, 0.1],
        alpha=[-PI / 2, PI / 2, -PI / 2, PI / 2, -PI / 2, 0.0, 0.0],
        d=[0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.05],
        lower=[-PI, -PI / 2, -PI / 2, -PI / 2, -PI / 2, -PI / 2, -PI / 6],
        upper=[PI, PI / 6, 2 * PI / 3, PI / 2, PI / 2, PI / 2, PI / 2],
        description="7-DOF arm of Yin et al. 2022 (Sci. Rep.), Table 1, standard DH",
        named_configurations={"theta1": np.deg2rad([45.0, 0, 45, 0, 45, 0, 0])},
    )


def panda() -> Chain:
    """Franka Emika Panda to its flange: Franka's published modified-DH table (Craig) and joint
    limits, flange Tz(0.107). Agrees with the URDF of franka_description to 2e-11 m
    (the URDF rounds π/2 to 11 digits)."""
    flange = np.eye(4)
    flange[2, 3] = 0.107
    return Chain.from_dh(
        "panda",
        a=[0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088],
        alpha=[0.0, -PI / 2, PI / 2, PI / 2, -PI / 2, PI / 2, PI / 2],
        d=[0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0],
        lower=[-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973],
        upper=[2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973],
        convention="modified",
        tool=flange,
        description="Franka Emika Panda (flange), Franka's modified DH parameters",
        named_configurations={"ready": np.array([0.0, -PI / 4, 0.0, -3 * PI / 4, 0.0, PI / 2,
                                                 PI / 4])},
    )


def iiwa14() -> Chain:
    """KUKA LBR iiwa 14 R820 to its media flange: standard DH (d = 0.36, 0.42, 0.40, 0.126 m),
    limits ±170°, ±120°, ±170°, ±120°, ±170°, ±120°, ±175°. Agrees with the LBR iiwa URDF
    (link 7 plus the 0.045 m flange) to 2e-11 m."""
    deg = PI / 180
    limits = np.array([170, 120, 170, 120, 170, 120, 175]) * deg
    return Chain.from_dh(
        "iiwa14",
        a=[0.0] * 7,
        alpha=[-PI / 2, PI / 2, PI / 2, -PI / 2, -PI / 2, PI / 2, 0.0],
        d=[0.36, 0.0, 0.42, 0.0, 0.40, 0.0, 0.126],
        lower=-limits,
        upper=limits,
        description="KUKA LBR iiwa 14 R820 (media flange), standard DH parameters",
    )


_ROBOTS: dict[str, Callable[[], Chain]] = {"paper7dof": paper7dof, "panda": panda,
                                           "iiwa14": iiwa14}


def robot_names() -> list[str]:
    return sorted(_ROBOTS)


_BUILT: dict[str, Chain] = {}


def get_robot(robot: str | Chain) -> Chain:
    """A built-in robot by name (built once, then shared: a Chain is immutable), or ``robot``
    itself when it is already a :class:`Chain`."""
    if isinstance(robot, Chain):
        return robot
    if not isinstance(robot, str):
        raise TypeError(f"robot must be a name or a Chain, got {type(robot).__name__}")
    if robot not in _BUILT:
        try:
            factory = _ROBOTS[robot]
        except KeyError:
            raise ValueError(f"unknown robot {robot!r}; built-in robots: "
                             f"{', '.join(robot_names())}") from None
        _BUILT[robot] = factory()
    return _BUILT[robot]


def register_robot(name: str, factory: Callable[[], Chain]) -> None:
    """Add a robot factory under ``name`` (for plug-ins and tests)."""
    if name in _ROBOTS:
        raise ValueError(f"robot {name!r} is already registered")
    _ROBOTS[name] = factory
