"""Goals for :func:`eosma.solve_ik`: constraints (:class:`Pose`, :class:`Position`,
:class:`Orientation`, :class:`Axis`, :class:`LookAt`, :class:`Clearance`) held to ``tol``,
and costs (:class:`Posture`, :class:`Displacement`, :class:`LimitMargin`,
:class:`Manipulability`) minimised while they hold. Defined in :mod:`eosma.objectives.goals`."""

from eosma.objectives.goals import (
    Axis,
    Clearance,
    Displacement,
    Goal,
    LimitMargin,
    LookAt,
    Manipulability,
    Orientation,
    Pose,
    Position,
    Posture,
)

__all__ = ["Axis", "Clearance", "Displacement", "Goal", "LimitMargin", "LookAt",
           "Manipulability", "Orientation", "Pose", "Position", "Posture"]
