"""``Axis(local_axis, direction, cone=0.0)``: one tool axis along a world direction, the roll
about it free (BioIK's Direction, Drake's orientation cone about an axis).

With a = R·local_axis and d the direction, the error is θ = atan2(‖a × d‖, a·d). Rows: with
no cone, the rotation vector θ·û (û = a × d / ‖a × d‖) that turns a onto d (3 rows), Jacobian
P_a·J_ω, P_a = I − a·aᵀ: a turn about a itself moves nothing, so the roll stays in the null
space; with a cone, the turn by the excess only, (θ − cone)·û (zero rows inside), with the
same Jacobian (three rows reach the goal from more starts than one scalar row θ − cone: see
:mod:`~eosma.objectives.goals.orientation`). Opposite axes (θ = π) take û normal to a, so the
rows never vanish away from the goal.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from eosma._jit import njit
from eosma.objectives.goals.base import Goal, cone, unit3
from eosma.objectives.goals.layout import AXIS, FLAG, P0


@dataclass(frozen=True)
class Axis(Goal):
    """Tool axis ``local_axis`` (in the tool frame) along world ``direction``, within
    ``cone`` rad; the roll about it free."""

    local_axis: Any
    direction: Any
    cone: float = 0.0
    weight: float = 1.0
    kind = AXIS
    unit = "rad"

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "local_axis", unit3(self.local_axis, "Axis local_axis"))
        object.__setattr__(self, "direction", unit3(self.direction, "Axis direction"))
        object.__setattr__(self, "cone", cone(self.cone))

    def _numbers(self) -> list[float]:  # FLAG, then P0…P0+5
        return [self.cone, *self.local_axis.tolist(), *self.direction.tolist()]


@njit(cache=True, error_model="numpy", inner=True)
def tool_axis(T, g, c0, a):
    """a = R·(g[c0], g[c0+1], g[c0+2]), a tool axis in the world frame."""
    for i in range(3):
        a[i] = T[i, 0] * g[c0] + T[i, 1] * g[c0 + 1] + T[i, 2] * g[c0 + 2]


@njit(cache=True, error_model="numpy", inner=True)
def align(a, d, w):
    """w = the rotation vector θ·û that turns unit a onto unit d; returns θ."""
    sx = a[1] * d[2] - a[2] * d[1]
    sy = a[2] * d[0] - a[0] * d[2]
    sz = a[0] * d[1] - a[1] * d[0]
    s = np.sqrt(sx * sx + sy * sy + sz * sz)
    c = a[0] * d[0] + a[1] * d[1] + a[2] * d[2]
    theta = math.atan2(s, c)
    if s > 1e-12:
        k = theta / s
    elif c > 0.0:
        k = 1.0  # θ ≈ s
    else:  # opposite: a unit normal of a, from the axis a has least of
        k_min = 0
        for i in range(1, 3):
            if abs(a[i]) < abs(a[k_min]):
                k_min = i
        ex, ey, ez = (1.0 if k_min == 0 else 0.0), (1.0 if k_min == 1 else 0.0), \
            (1.0 if k_min == 2 else 0.0)
        sx = a[1] * ez - a[2] * ey
        sy = a[2] * ex - a[0] * ez
        sz = a[0] * ey - a[1] * ex
        k = theta / np.sqrt(sx * sx + sy * sy + sz * sz)
    w[0], w[1], w[2] = k * sx, k * sy, k * sz
    return theta


@njit(cache=True, error_model="numpy", inner=True)
def alignment_rows(a, theta, w, half, V, e, Je, r):
    """Rows r…r+2 of (e, Je) from the alignment rotation w (angle θ) of tool axis a and the
    relative turn rate V (3×n) of a against its goal direction; returns the error."""
    n = V.shape[1]
    if half == 0.0:
        for k in range(3):
            e[r + k] = w[k]
        for j in range(n):
            av = a[0] * V[0, j] + a[1] * V[1, j] + a[2] * V[2, j]
            for k in range(3):
                Je[r + k, j] = V[k, j] - a[k] * av
        return theta
    excess = max(theta - half, 0.0)
    scale = excess / theta if excess > 0.0 else 0.0
    for k in range(3):  # the turn by the excess towards d, as with no cone
        e[r + k] = scale * w[k]
    for j in range(n):
        av = a[0] * V[0, j] + a[1] * V[1, j] + a[2] * V[2, j]
        for k in range(3):
            Je[r + k, j] = V[k, j] - a[k] * av if excess > 0.0 else 0.0
    return excess


@njit(cache=True, error_model="numpy", inner=True)
def axis_rows(g, T, J, e, Je, r):
    """Rows r…r+2 of (e, Je) for an Axis goal row g; returns (error, 0)."""
    a = np.empty(3)
    d = np.empty(3)
    w = np.empty(3)
    tool_axis(T, g, P0, a)
    for i in range(3):
        d[i] = g[P0 + 3 + i]
    theta = align(a, d, w)
    return alignment_rows(a, theta, w, g[FLAG], J[3:, :], e, Je, r), 0.0
