"""``Clearance(scene, margin=0.0, self_collision=True)``: every robot shape at least ``margin``
from every obstacle of ``scene`` and, with ``self_collision``, from the other links of its
active self pairs (:mod:`eosma.collision`).

Error v = max(0, margin − d_min), d_min the smallest signed distance over the pairs; the goal
holds when v ≤ tol. It stacks no equality rows: the local phase converges the other rows
first, then repairs an exact start closer than the margin with the pairs within margin +
:data:`BAND` as linearised inequalities, an active set (:mod:`eosma.ik.goal_clear`); the
metaheuristics' fitness adds weight × Σ_p max(0, margin − d_p), the summed violation over the
pairs, in the spirit of Eq. 28. The robot's shapes and the obstacles travel beside the goal
table, one :class:`~eosma.collision.distance.CollisionArrays` record (empty without a
Clearance).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.collision._kernels import band_distances
from eosma.collision.distance import NO_COLLISION, CollisionArrays, CollisionModel
from eosma.collision.scene import Scene
from eosma.objectives.goals.base import Goal
from eosma.objectives.goals.layout import CLEARANCE, KIND

BAND = 0.005  # m: pairs closer than margin + BAND enter the local phase as inequalities
# clearance_state's band when only the smallest distance and its pair are wanted: far pairs
# keep their cheap bounds (the same d_min and pair; 10.4 against 19.4 µs a call for the
# Panda's 516 pairs in the cage) and no gradient rows are packed
ONLY_CLOSEST = -np.finfo(np.float64).max
_MARGIN = Param(0.0, 0.0)


@dataclass(frozen=True, eq=False)
class Clearance(Goal):
    """Keep every pair (robot–obstacle, and robot–robot with ``self_collision``) at least
    ``margin`` (m) apart; ``ignore_world`` names links never checked against the scene (a
    base standing on the table). The scene is copied: later changes to it do not reach the
    goal."""

    scene: Any
    margin: float = 0.0
    self_collision: bool = True
    ignore_world: tuple[str, ...] = ()
    weight: float = 1.0
    kind = CLEARANCE
    unit = "m"
    _models: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.scene is not None and not isinstance(self.scene, Scene):
            raise TypeError(f"Clearance scene must be an eosma.Scene (or None for self "
                            f"collisions only), got {type(self.scene).__name__}; read a file "
                            "with eosma.Scene.from_yaml(path)")
        object.__setattr__(self, "margin", float(_MARGIN.check(self.margin,
                                                                "Clearance margin (m)")))
        if not isinstance(self.self_collision, bool | np.bool_):
            raise TypeError(f"Clearance self_collision must be True or False, got "
                            f"{self.self_collision!r}")
        ignore = (self.ignore_world,) if isinstance(self.ignore_world, str) else \
            tuple(self.ignore_world)
        if not all(isinstance(link, str) for link in ignore):
            raise TypeError(f"Clearance ignore_world must be link names, got {ignore!r}")
        object.__setattr__(self, "ignore_world", ignore)
        object.__setattr__(self, "self_collision", bool(self.self_collision))
        object.__setattr__(self, "scene", copy.deepcopy(self.scene))
        if self.scene is None and not self.self_collision:
            raise ValueError("Clearance without a scene checks self collisions only: give a "
                             "scene, or self_collision=True")

    def _numbers(self) -> list[float]:  # FLAG, then the margin at P0
        return [1.0 if self.self_collision else 0.0, self.margin]

    def model(self, chain) -> CollisionModel:
        """The :class:`~eosma.collision.CollisionModel` of this goal for ``chain`` (built once
        per chain)."""
        hit = self._models.get(id(chain))
        if hit is None or hit[0] is not chain:
            model = CollisionModel(chain, self.scene, self_collision=self.self_collision,
                                   ignore_world=self.ignore_world)
            hit = (chain, model, model.arrays())
            self._models[id(chain)] = hit
        return hit[1]

    def arrays(self, chain) -> CollisionArrays:
        """:meth:`model`'s record for compiled code."""
        self.model(chain)
        return self._models[id(chain)][2]

    @property
    def label(self) -> str:
        return "Clearance"


def clearance_of(goals) -> Clearance | None:
    """The one Clearance among ``goals`` (None without one); two are an error."""
    found = [g for g in goals if isinstance(g, Clearance)]
    if len(found) > 1:
        raise ValueError(f"give one Clearance goal, got {len(found)}: put every obstacle "
                         "into one Scene")
    return found[0] if found else None


def collision_arrays(chain, goals) -> CollisionArrays:
    """The record the goal kernels take beside the table of ``goals`` for ``chain``."""
    goal = clearance_of(goals)
    return NO_COLLISION if goal is None else goal.arrays(chain)


def n_pairs(coll) -> int:
    """The pairs of a collision record."""
    return int(coll.checked.shape[0] * coll.kind.shape[0] + coll.pairs.shape[0])


@njit(cache=True, error_model="numpy", inner=True)
def clearance_index(table):
    """The row of the table's Clearance goal, −1 without one."""
    for k in range(table.shape[0]):
        if int(table[k, KIND]) == CLEARANCE:
            return k
    return -1


@njit(cache=True, error_model="numpy", inner=True)
def clearance_state(frames, jtypes, q, coll, band, d, G, idx):
    """The distances at q into d (P,) and the gradient rows of the pairs closer than
    ``band`` packed into G, their pair indices into idx; returns (d_min, its pair, the rows
    packed); d_min is inf without pairs, −inf when any distance is NaN."""
    count = band_distances(frames, jtypes, q, coll.body, coll.ends, coll.radius, coll.checked,
                           coll.pairs, coll.kind, coll.pose, coll.dims, d, G, idx, band)
    dmin = np.inf
    at = -1
    for p in range(d.shape[0]):
        if d[p] != d[p]:
            return -np.inf, p, count
        if d[p] < dmin:
            dmin = d[p]
            at = p
    return dmin, at, count


@njit(cache=True, error_model="numpy", inner=True)
def summed_violation(d, margin):
    """Σ_p max(0, margin − d_p) (inf when any d_p is NaN)."""
    s = 0.0
    for p in range(d.shape[0]):
        if d[p] != d[p]:
            return np.inf
        if d[p] < margin:
            s += margin - d[p]
    return s


def violation(margin: float, dmin: float) -> float:
    """max(0, margin − d_min), in Python."""
    return max(0.0, margin - dmin) if not math.isnan(dmin) else math.inf
