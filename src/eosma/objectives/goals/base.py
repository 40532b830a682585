"""The goal contract, Python side: a goal is a *constraint*, held to ``tol`` or the solve
fails, or a *cost*, minimised while every constraint holds. Each kind is one module with its
class here-on-top and its compiled kernels (residual rows and their Jacobian rows, or a value
and its gradient); :mod:`eosma.objectives.goals.table` walks a table of them."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np

from eosma.checks import Param, real_array
from eosma.objectives.goals.layout import FLAG, KIND, P0, WEIGHT, width

_WEIGHT = Param(1.0, 0, low_open=True)
assert (KIND, WEIGHT, FLAG, P0) == (0, 1, 2, 3)  # the head encode_into writes in one slice
_CONE = Param(0.0, 0, math.pi)


def vector3(value, what: str) -> np.ndarray:
    """Three finite numbers."""
    v = real_array(value, what).reshape(-1)
    if v.shape != (3,):
        raise ValueError(f"{what} must be 3 numbers, got {v.size}")
    return v


def unit3(value, what: str) -> np.ndarray:
    """A direction: three finite numbers, not all zero, scaled to length 1."""
    v = vector3(value, what)
    norm = math.hypot(*v)
    if not norm > 0 or not math.isfinite(norm):
        raise ValueError(f"{what} must be a non-zero direction, got {v.tolist()}")
    return v / norm


def cone(value, what: str = "cone") -> float:
    """A cone's half-angle (rad) in [0, π]."""
    return float(_CONE.check(value, what))


@dataclass(frozen=True)
class Goal:
    """What a solve must reach (``is_cost`` False) or should make small (True)."""

    is_cost: ClassVar[bool] = False
    kind: ClassVar[int] = 0
    sense: ClassVar[str] = ""  # a cost's: "min" or "max" of the value reported
    unit: ClassVar[str] = ""

    def __post_init__(self) -> None:
        _WEIGHT.check(getattr(self, "weight", 1.0), f"{type(self).__name__} weight")

    def encode(self, n: int, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
        """This goal's table row for an n-joint arm with those limits."""
        row = np.zeros(width(n))
        self.encode_into(row, n, lower, upper)
        return row

    def encode_into(self, row: np.ndarray, n: int, lower: np.ndarray,
                    upper: np.ndarray) -> None:
        """Write this goal's table row into ``row`` (zeros, width(n)): its head (kind,
        weight, :meth:`_numbers`) as one slice of Python floats, then its vectors."""
        head = [float(self.kind), getattr(self, "weight", 1.0), *self._numbers()]
        row[:len(head)] = head
        self._fill_vectors(row, n, lower, upper)

    def _numbers(self) -> list[float]:
        """The kind's numbers from column FLAG on (FLAG, then P0, P0 + 1, …)."""
        return []

    def _fill_vectors(self, row: np.ndarray, n: int, lower: np.ndarray,
                      upper: np.ndarray) -> None:
        """Write the kind's per-joint vectors into ``row`` from column VEC (none here)."""

    def weighted(self, weight: float) -> Goal:
        """This goal with another weight."""
        return replace(self, weight=weight)  # type: ignore[call-arg]

    @property
    def label(self) -> str:
        return type(self).__name__
