"""``Position(p, box=None, frame="world")``: the tool's origin at p, or inside a box of
half-widths ``box`` about p, its axes the world's (``frame="world"``) or the tool's own
(``frame="tool"``: the offset p − p_tool read in the tool's axes).

Rows (3): d = p − p_tool (world), or d = Rᵀ(p − p_tool) in the tool frame; each row is the
excess of d over its half-width, e_i = d_i − clip(d_i, −h_i, h_i) (all of d without a box).
Jacobian rows: J_v in the world frame, Rᵀ(J_v + ω × d) in the tool frame (the tool turns
under the offset), zero where the row is inside the box. Error: ‖e‖, 0 inside the box.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from eosma._jit import njit
from eosma.objectives.goals.base import Goal, vector3
from eosma.objectives.goals.layout import FLAG, P0, POSITION

_FRAMES = {"world": 0.0, "tool": 1.0}


@dataclass(frozen=True)
class Position(Goal):
    """The tool's origin at ``p`` (m), or within ``box`` half-widths (m) of it."""

    p: Any
    box: Any = None
    frame: str = "world"
    weight: float = 1.0
    kind = POSITION
    unit = "m"

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "p", vector3(self.p, "Position p"))
        if self.box is not None:
            box = vector3(self.box, "Position box")
            if (box < 0).any():
                raise ValueError(f"Position box half-widths must be ≥ 0 m, got {box.tolist()}")
            object.__setattr__(self, "box", box)
        if self.frame not in _FRAMES:
            raise ValueError(f"Position frame must be 'world' or 'tool', got {self.frame!r}")

    def _numbers(self) -> list[float]:  # FLAG, then p and the box from P0
        box = [] if self.box is None else self.box.tolist()  # no box: zeros, the point
        return [_FRAMES[self.frame], *self.p.tolist(), *box]


@njit(cache=True, error_model="numpy", inner=True)
def position_rows(g, T, J, e, Je, r):
    """Rows r…r+2 of (e, Je) for a Position goal row g; returns (error, 0)."""
    n = J.shape[1]
    dx, dy, dz = g[P0] - T[0, 3], g[P0 + 1] - T[1, 3], g[P0 + 2] - T[2, 3]
    tool = g[FLAG] != 0.0
    if tool:  # Rᵀ·d
        d0 = T[0, 0] * dx + T[1, 0] * dy + T[2, 0] * dz
        d1 = T[0, 1] * dx + T[1, 1] * dy + T[2, 1] * dz
        d2 = T[0, 2] * dx + T[1, 2] * dy + T[2, 2] * dz
    else:
        d0, d1, d2 = dx, dy, dz
    err = 0.0
    for i in range(3):
        h = g[P0 + 3 + i]
        di = d0 if i == 0 else d1 if i == 1 else d2
        x = di - min(max(di, -h), h)
        e[r + i] = x
        err += x * x
        for j in range(n):
            if x == 0.0:
                Je[r + i, j] = 0.0
            elif tool:  # column i of R · (J_v + ω × d_world)
                vx = J[0, j] + J[4, j] * dz - J[5, j] * dy
                vy = J[1, j] + J[5, j] * dx - J[3, j] * dz
                vz = J[2, j] + J[3, j] * dy - J[4, j] * dx
                Je[r + i, j] = T[0, i] * vx + T[1, i] * vy + T[2, i] * vz
            else:
                Je[r + i, j] = J[i, j]
    return np.sqrt(err), 0.0
