"""`RobotGeometry`: a chain's collision shapes (spheres and capsules), each fixed to one body,
and the self pairs that are checked.

Body 0 is the chain's base frame; body ``i`` (1 … n) moves with joint ``i``: its frame is
``F_i = M_0 · J_1(q_1) · M_1 · … · M_{i−1} · J_i(q_i)`` in the form of
:class:`~eosma.kinematics.Chain`. A shape's ends ``a``, ``b`` are points of its body frame
(``a == b`` for a sphere); the shape is every point within ``radius`` of the segment ``ab``.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Shape:
    """One robot shape in its body frame (``inflation``: how far it reaches beyond the link's
    own geometry at most, 0 for an exact sphere or capsule)."""

    link: str
    body: int
    a: tuple[float, float, float]
    b: tuple[float, float, float]
    radius: float
    inflation: float = 0.0


@dataclass(frozen=True, eq=False)
class RobotGeometry:
    """The shapes of a chain's links as arrays for compiled code, and the active self pairs."""

    body: np.ndarray  # (S,) int64
    a: np.ndarray  # (S, 3)
    b: np.ndarray  # (S, 3)
    radius: np.ndarray  # (S,)
    inflation: np.ndarray  # (S,)
    links: tuple[str, ...]  # the link of each shape
    pairs: np.ndarray  # (K, 2) int64: shape indices i < j of the self pairs checked

    @property
    def n_shapes(self) -> int:
        return int(self.body.shape[0])

    @property
    def max_inflation(self) -> float:
        """The largest inflation of any shape (m)."""
        return float(self.inflation.max(initial=0.0))

    def link_names(self) -> list[str]:
        """The links that carry shapes, in order of first appearance."""
        return list(dict.fromkeys(self.links))

    def __repr__(self) -> str:
        return (f"RobotGeometry({self.n_shapes} shapes on {len(self.link_names())} links, "
                f"{self.pairs.shape[0]} self pairs)")


def build_geometry(shapes: Sequence[Shape], n_joints: int, *,
                   disabled: Iterable[tuple[str, str]] = (),
                   skip_adjacent: bool = True) -> RobotGeometry:
    """Arrays from ``shapes`` and the self pairs: every two shapes on different bodies, less
    those on bodies one joint apart (``skip_adjacent``: links joined by a joint, fixed joints
    folded in, as MoveIt's "Adjacent") and the link pairs in ``disabled`` (an SRDF's)."""
    if not shapes:
        raise ValueError("a robot geometry needs one or more shapes")
    for s in shapes:
        if not 0 <= s.body <= n_joints:
            raise ValueError(f"shape of link {s.link!r} is on body {s.body}, not 0 … {n_joints}")
        if not (np.isfinite(s.radius) and s.radius >= 0.0):
            raise ValueError(f"shape of link {s.link!r} has radius {s.radius}: give a finite "
                             "radius ≥ 0")
        if not np.all(np.isfinite(np.r_[s.a, s.b])):
            raise ValueError(f"shape of link {s.link!r} has NaN or inf ends")
    off = {frozenset(p) for p in disabled}
    pairs = []
    for i, si in enumerate(shapes):
        for j in range(i + 1, len(shapes)):
            sj = shapes[j]
            gap = abs(si.body - sj.body)
            if gap == 0 or (skip_adjacent and gap == 1) or frozenset((si.link, sj.link)) in off:
                continue
            pairs.append((i, j))
    arrays = {"body": np.array([s.body for s in shapes], dtype=np.int64),
              "a": np.array([s.a for s in shapes], dtype=float).reshape(-1, 3),
              "b": np.array([s.b for s in shapes], dtype=float).reshape(-1, 3),
              "radius": np.array([s.radius for s in shapes], dtype=float),
              "inflation": np.array([s.inflation for s in shapes], dtype=float),
              "pairs": np.array(pairs, dtype=np.int64).reshape(-1, 2)}
    for value in arrays.values():
        value.setflags(write=False)
    return RobotGeometry(links=tuple(s.link for s in shapes), **arrays)


def rpy_matrix(rpy: Sequence[float]) -> np.ndarray:
    """URDF's roll-pitch-yaw as a 3×3 rotation, Rz(yaw)·Ry(pitch)·Rx(roll)."""
    r, p, y = (float(v) for v in rpy)
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def transform(xyz: Sequence[float] = (0.0, 0.0, 0.0),
              rpy: Sequence[float] = (0.0, 0.0, 0.0)) -> np.ndarray:
    """A 4×4 transform from a URDF origin."""
    T = np.eye(4)
    T[:3, :3] = rpy_matrix(rpy)
    T[:3, 3] = xyz
    return T


def primitive_shape(link: str, body: int, T: np.ndarray, kind: str,
                    dims: Sequence[float]) -> Shape:
    """A URDF primitive placed by ``T`` (4×4, in the body frame) as a sphere or capsule:
    ``sphere`` (radius) exactly, ``cylinder`` (radius, length; along local z) as its enclosing
    capsule, ``box`` (sizes x, y, z) as the capsule along its longest side that holds it. The
    inflation is how far the capsule's tip reaches beyond the primitive."""
    def at(z: np.ndarray) -> tuple[float, float, float]:
        p = T[:3, :3] @ z + T[:3, 3]
        return (float(p[0]), float(p[1]), float(p[2]))

    if kind == "sphere":
        c = at(np.zeros(3))
        return Shape(link, body, c, c, float(dims[0]))
    if kind == "cylinder":
        r, length = float(dims[0]), float(dims[1])
        e = np.array([0.0, 0.0, 0.5 * length])
        return Shape(link, body, at(-e), at(e), r, r)
    if kind == "box":
        half = 0.5 * np.asarray(dims, dtype=float)
        k = int(np.argmax(half))
        r = float(np.hypot(*np.delete(half, k)))
        e = np.zeros(3)
        e[k] = half[k]
        return Shape(link, body, at(-e), at(e), r, r)
    raise ValueError(f"link {link!r}: no collision primitive {kind!r} (sphere, cylinder, box)")
