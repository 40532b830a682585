"""Goals: what a solve must reach beyond a bare pose, and what it should make small.

Constraints (held to ``tol`` or the solve fails): :class:`Pose`, :class:`Position` (with a
tolerance box), :class:`Orientation` (with a cone), :class:`Axis` (one tool axis along a
direction, the roll free), :class:`LookAt`, :class:`Clearance` (distances to a scene and
between links ≥ a margin). Costs (minimised while every constraint holds):
:class:`Posture`, :class:`Displacement`, :class:`LimitMargin`, :class:`Manipulability`. One
module per kind, each with its compiled rows or value; :func:`goal_table` encodes a list of
them for the compiled dispatcher (:mod:`eosma.objectives.goals.table`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from eosma.collision.distance import NO_COLLISION
from eosma.objectives.goals.axis import Axis
from eosma.objectives.goals.base import Goal
from eosma.objectives.goals.clearance import Clearance
from eosma.objectives.goals.layout import CONSTRAINT_ROWS, width
from eosma.objectives.goals.limit_margin import LimitMargin
from eosma.objectives.goals.look_at import LookAt
from eosma.objectives.goals.manipulability import Manipulability
from eosma.objectives.goals.orientation import Orientation
from eosma.objectives.goals.pose import Pose
from eosma.objectives.goals.position import Position
from eosma.objectives.goals.posture import Displacement, Posture

KINDS = (Pose, Position, Orientation, Axis, LookAt, Clearance, Posture, Displacement,
         LimitMargin, Manipulability)

__all__ = ["KINDS", "NO_COLLISION", "Axis", "Clearance", "Displacement", "Goal",
           "LimitMargin", "LookAt", "Manipulability", "Orientation", "Pose", "Position",
           "Posture", "check_goals", "goal_table", "row_count"]


def check_goals(goals) -> tuple[Goal, ...]:
    """``goals`` as a tuple of :class:`Goal` (one goal or a sequence), a TypeError naming the
    kinds for anything else."""
    if isinstance(goals, Goal):
        return (goals,)
    if type(goals) is not list and type(goals) is not tuple and (  # ABC checks are slow
            not isinstance(goals, Sequence) or isinstance(goals, str)):
        raise TypeError(f"goals must be a goal or a list of goals, got {type(goals).__name__}")
    for g in goals:
        if not isinstance(g, Goal):
            raise TypeError(f"not a goal: {g!r}; goals are "
                            f"{', '.join(k.__name__ for k in KINDS)} (eosma.goals)")
    return tuple(goals)


def goal_table(goals: Sequence[Goal], lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """The read-only (G, width(n)) table of ``goals`` for an arm with these limits."""
    n = lower.shape[0]
    table = np.zeros((len(goals), width(n)))
    for row, g in zip(table, goals, strict=True):
        g.encode_into(row, n, lower, upper)
    table.setflags(write=False)
    return table


def row_count(goals: Sequence[Goal]) -> int:
    """The number of stacked constraint rows of ``goals``."""
    return sum(CONSTRAINT_ROWS.get(g.kind, 0) for g in goals)
