"""Signed distances of a robot at joint values q to a scene and to itself: the one entry point.

    model = CollisionModel(chain, scene)          # packs the arrays once
    report = model.distances(q, gradient=True)    # one compiled call
    report.min_distance, report.closest           # e.g. -0.012, ('panda_link5', 'table')

Pairs come in a fixed order: every (robot shape, obstacle) pair, shape-major (shapes of the
``ignore_world`` links left out), then the active
self pairs (:attr:`RobotGeometry.pairs`). Distances are signed (negative: penetration depth),
in metres; ``gradient`` rows are d(distance)/dq.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from eosma.collision import _kernels
from eosma.collision.model import RobotGeometry
from eosma.collision.scene import Scene
from eosma.kinematics.chain import Chain


class CollisionArrays(NamedTuple):
    """A :class:`CollisionModel` as compiled code takes it, one record (read-only arrays):
    the shapes' bodies (S,), ends (S, 6) and radii (S,), the shapes checked against the
    world (C,), the self pairs (K, 2) and the obstacles' kinds (W,), poses (W, 3, 4) and
    sizes (W, 3). Its pairs are :meth:`CollisionModel.distances`' (C·W + K)."""

    body: np.ndarray
    ends: np.ndarray
    radius: np.ndarray
    checked: np.ndarray
    pairs: np.ndarray
    kind: np.ndarray
    pose: np.ndarray
    dims: np.ndarray


def _frozen(a: np.ndarray, dtype) -> np.ndarray:
    out = np.array(a, dtype=dtype, order="C", copy=True)
    out.setflags(write=False)
    return out


def pack(body, ends, radius, checked, pairs, kind, pose, dims) -> CollisionArrays:
    """A :class:`CollisionArrays` of read-only copies (the one type every goal kernel
    compiles for)."""
    return CollisionArrays(_frozen(body, np.int64), _frozen(ends, float).reshape(-1, 6),
                           _frozen(radius, float), _frozen(checked, np.int64),
                           _frozen(pairs, np.int64).reshape(-1, 2),
                           _frozen(kind, np.int64), _frozen(pose, float).reshape(-1, 3, 4),
                           _frozen(dims, float).reshape(-1, 3))


NO_COLLISION = pack(np.zeros(0), np.zeros((0, 6)), np.zeros(0), np.zeros(0),
                    np.zeros((0, 2)), np.zeros(0), np.zeros((0, 3, 4)), np.zeros((0, 3)))
"""No shapes and no pairs: what the goal kernels take without a Clearance goal."""


@dataclass(frozen=True, eq=False)
class DistanceReport:
    """The signed distances at one q: ``values`` (P,), ``gradient`` (P, n) or None, and each
    pair's names (robot link, obstacle or other link)."""

    values: np.ndarray
    gradient: np.ndarray | None
    pairs: tuple[tuple[str, str], ...]

    @property
    def min_distance(self) -> float:
        """The smallest signed distance (inf with no pairs)."""
        return float(self.values.min(initial=np.inf))

    @property
    def closest(self) -> tuple[str, str] | None:
        """The pair at the smallest distance (None with no pairs)."""
        return self.pairs[int(np.argmin(self.values))] if self.values.size else None

    def colliding(self, margin: float = 0.0) -> list[tuple[str, str, float]]:
        """The pairs closer than ``margin``, nearest first, with their distances."""
        idx = np.flatnonzero(self.values < margin)
        idx = idx[np.argsort(self.values[idx], kind="stable")]
        return [(*self.pairs[i], float(self.values[i])) for i in idx]


class CollisionModel:
    """A chain's shapes, a scene and the self pairs, packed for :mod:`._kernels`."""

    def __init__(self, chain: Chain, scene: Scene | None = None, *,
                 self_collision: bool = True, geometry: RobotGeometry | None = None,
                 ignore_world: tuple[str, ...] | list[str] = ()) -> None:
        """``ignore_world``: links never checked against the scene (a base that stands on the
        table)."""
        if not isinstance(chain, Chain):
            raise TypeError(f"chain must be an eosma Chain, got {type(chain).__name__}")
        if scene is not None and not isinstance(scene, Scene):
            raise TypeError(f"scene must be an eosma.Scene (or None), got "
                            f"{type(scene).__name__}; read a file with Scene.from_yaml(path)")
        from eosma.collision.urdf import geometry_of  # the URDF readers on first need

        geo = geometry if geometry is not None else geometry_of(chain)
        if int(geo.body.max(initial=0)) > chain.dof:
            raise ValueError(f"the geometry has shapes on body {int(geo.body.max())}, but "
                             f"{chain.name} has {chain.dof} joints")
        self.chain, self.geometry, self.scene = chain, geo, scene
        self.ends = np.ascontiguousarray(np.hstack([geo.a, geo.b]))
        self.pairs_self = (np.ascontiguousarray(geo.pairs) if self_collision
                           else np.zeros((0, 2), dtype=np.int64))
        world = (scene if scene is not None else Scene()).arrays()
        self.kind, self.pose, self.dims = (np.ascontiguousarray(world.kind),
                                           np.ascontiguousarray(world.pose),
                                           np.ascontiguousarray(world.dims))
        unknown = sorted(set(ignore_world) - set(geo.links))
        if unknown:
            raise ValueError(f"ignore_world names links without shapes: {', '.join(unknown)} "
                             f"(links: {', '.join(geo.link_names())})")
        self.checked = np.array([s for s, link in enumerate(geo.links)
                                 if link not in set(ignore_world)], dtype=np.int64)
        names = scene.names if scene is not None else []
        labels = [(geo.links[s], obstacle) for s in self.checked for obstacle in names]
        labels += [(geo.links[i], geo.links[j]) for i, j in self.pairs_self]
        self.labels = tuple(labels)

    @property
    def n_pairs(self) -> int:
        return len(self.labels)

    def arrays(self) -> CollisionArrays:
        """This model as one record for compiled code."""
        return pack(self.geometry.body, self.ends, self.geometry.radius, self.checked,
                    self.pairs_self, self.kind, self.pose, self.dims)

    def distances(self, q: np.ndarray, *, gradient: bool = False) -> DistanceReport:
        """The signed distances at ``q`` (n,), and their gradient rows when asked."""
        qv = np.ascontiguousarray(self.chain.check_q(q, ndim=1), dtype=float)
        d = np.empty(self.n_pairs)
        G = np.empty((self.n_pairs if gradient else 0, self.chain.dof))
        _kernels.scene_distances(self.chain.frames, self.chain.joint_types, qv,
                                 self.geometry.body, self.ends, self.geometry.radius,
                                 self.checked, self.pairs_self, self.kind, self.pose,
                                 self.dims, d, G, gradient)
        return DistanceReport(d, G if gradient else None, self.labels)


def distances(chain: Chain, q: np.ndarray, scene: Scene | None = None, *,
              self_collision: bool = True, gradient: bool = False,
              ignore_world: tuple[str, ...] | list[str] = ()) -> DistanceReport:
    """:meth:`CollisionModel.distances` for one call (build a :class:`CollisionModel` to call
    it often)."""
    return CollisionModel(chain, scene, self_collision=self_collision,
                          ignore_world=ignore_world).distances(
        q, gradient=gradient)
