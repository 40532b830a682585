"""The goal table: one float64 row per goal, the layout every goal kernel reads.

A row holds its kind code, its weight, one flag (a cone angle, a frame, …), the kind's numbers
from column :data:`P0` and, from column :data:`VEC`, two per-joint vectors (a posture and its
weights). So a table of G goals for an n-joint arm is a (G, :func:`width` (n)) array that one
compiled dispatcher (:mod:`eosma.objectives.goals.table`) walks.
"""

from __future__ import annotations

KIND, WEIGHT, FLAG, P0 = 0, 1, 2, 3
VEC = 16  # first column of the per-joint vectors

# constraints: residual rows and their Jacobian rows, held to tol
POSE, POSITION, ORIENTATION, AXIS, LOOK_AT = 1, 2, 3, 4, 5
# a constraint without equality rows: distances ≥ a margin (inequalities of the local phase)
CLEARANCE = 6
# costs: a value and its gradient, minimised while every constraint holds
POSTURE, LIMIT_MARGIN, MANIPULABILITY = 11, 12, 13
CONSTRAINT_ROWS = {POSE: 6, POSITION: 3, ORIENTATION: 3, AXIS: 3, LOOK_AT: 3}
COSTS = (POSTURE, LIMIT_MARGIN, MANIPULABILITY)
PLACING = (POSE, POSITION)  # constraints with a position error (m)
TURNING = (POSE, ORIENTATION, AXIS, LOOK_AT)  # constraints with an angle error (rad)


def width(n: int) -> int:
    """Columns of a goal table for an n-joint arm."""
    return VEC + 2 * n
