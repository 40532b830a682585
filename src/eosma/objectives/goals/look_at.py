"""``LookAt(point, local_axis=(0, 0, 1))``: a tool axis pointing at a world point (a camera's
gaze, Drake's GazeTargetConstraint with a zero cone).

With p the tool's origin, d = (point − p)/L, L = ‖point − p‖, and a = R·local_axis, the error
is the angle θ between a and d (:func:`~eosma.objectives.goals.axis.align`). Rows as Axis's
with no cone, the turn rate of a against d being J_ω + d × J_v / L (d turns as the tool
moves). A point at the tool's origin has no direction: the error is then π.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from eosma._jit import njit
from eosma.objectives.goals.axis import align, alignment_rows, tool_axis
from eosma.objectives.goals.base import Goal, unit3, vector3
from eosma.objectives.goals.layout import LOOK_AT, P0


@dataclass(frozen=True)
class LookAt(Goal):
    """Tool axis ``local_axis`` (default z) pointing at world ``point`` (m)."""

    point: Any
    local_axis: Any = (0.0, 0.0, 1.0)
    weight: float = 1.0
    kind = LOOK_AT
    unit = "rad"

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "point", vector3(self.point, "LookAt point"))
        object.__setattr__(self, "local_axis", unit3(self.local_axis, "LookAt local_axis"))

    def _numbers(self) -> list[float]:  # FLAG unused, then P0…P0+5
        return [0.0, *self.point.tolist(), *self.local_axis.tolist()]


@njit(cache=True, error_model="numpy", inner=True)
def look_at_rows(g, T, J, e, Je, r):
    """Rows r…r+2 of (e, Je) for a LookAt goal row g; returns (error, 0)."""
    n = J.shape[1]
    a = np.empty(3)
    d = np.empty(3)
    w = np.empty(3)
    tool_axis(T, g, P0 + 3, a)
    for i in range(3):
        d[i] = g[P0 + i] - T[i, 3]
    length = np.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
    if not length > 1e-12:
        for k in range(3):
            e[r + k] = 0.0
            for j in range(n):
                Je[r + k, j] = 0.0
        return math.pi, 0.0
    for i in range(3):
        d[i] /= length
    theta = align(a, d, w)
    V = np.empty((3, n))
    for j in range(n):  # J_ω + d × J_v / L
        V[0, j] = J[3, j] + (d[1] * J[2, j] - d[2] * J[1, j]) / length
        V[1, j] = J[4, j] + (d[2] * J[0, j] - d[0] * J[2, j]) / length
        V[2, j] = J[5, j] + (d[0] * J[1, j] - d[1] * J[0, j]) / length
    return alignment_rows(a, theta, w, 0.0, V, e, Je, r), 0.0
