"""``Posture(q, weights=None)`` and ``Displacement(q_from)``: costs of distance in joint space.

Value c = Σ_j w_j·(q_j − q̄_j)² (rad²; w_j = 1 by default), gradient 2·w_j·(q_j − q̄_j).
Posture is a preferred posture (BioIK's CenterJoints with a centre of your own, PyRoki's rest
cost); Displacement the motion from the current joints q_from (BioIK's MinimalDisplacement):
the same kernel.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from eosma._jit import njit
from eosma.checks import real_array
from eosma.objectives.goals.base import Goal
from eosma.objectives.goals.layout import POSTURE, VEC, WEIGHT


@dataclass(frozen=True)
class Posture(Goal):
    """Stay near joints ``q`` (rad), each joint's squared offset weighted by ``weights``."""

    q: Any
    weights: Any = None
    weight: float = 1.0
    is_cost = True
    kind = POSTURE
    sense = "min"
    unit = "rad²"

    def __post_init__(self) -> None:
        super().__post_init__()
        name = type(self).__name__
        object.__setattr__(self, "q", real_array(self.q, f"{name} q", ndim=1))
        if self.weights is not None:
            w = real_array(self.weights, f"{name} weights", ndim=1)
            if (w < 0).any() or w.shape != self.q.shape:
                raise ValueError(f"{name} weights must be {self.q.size} numbers ≥ 0, got "
                                 f"{w.tolist()}")
            object.__setattr__(self, "weights", w)

    def _fill_vectors(self, row, n, lower, upper) -> None:
        q = np.asarray(self.q)
        if q.shape != (n,):
            raise ValueError(f"{type(self).__name__} q must have {n} joint angles for this "
                             f"arm, got {q.size}")
        span = upper - lower
        if ((q < lower - span) | (q > upper + span)).any():
            raise ValueError(f"{type(self).__name__} q is far outside the joint limits; give "
                             "radians (np.deg2rad for degrees)")
        row[VEC:VEC + n] = q
        row[VEC + n:VEC + 2 * n] = 1.0 if self.weights is None else self.weights


class Displacement(Posture):
    """Move little from the current joints ``q_from`` (rad)."""

    def __init__(self, q_from, weights=None, weight: float = 1.0) -> None:
        super().__init__(q_from, weights, weight)

    def weighted(self, weight: float) -> Displacement:
        return Displacement(self.q, self.weights, weight)

    @property
    def q_from(self) -> np.ndarray:
        return np.asarray(self.q)


@njit(cache=True, error_model="numpy", inner=True)
def posture_cost(g, q, grad):
    """c = Σ w_j (q_j − q̄_j)²; adds g's weight × its gradient to grad; returns c."""
    n = q.shape[0]
    c = 0.0
    for j in range(n):
        d = q[j] - g[VEC + j]
        w = g[VEC + n + j]
        c += w * d * d
        grad[j] += g[WEIGHT] * 2.0 * w * d
    return c
