"""`Scene`: the obstacles around a robot (spheres, boxes, capsules, cylinders, half-spaces).

Each obstacle is a kind, a pose ``[R | t]`` (3×4) and up to three sizes, as compiled code takes
them: a sphere (radius) centred at ``t``; a box (half-sizes along its local axes); a capsule
(radius, half-length along local z, centred at ``t``); a cylinder (radius, half-height along
local z); a half-space, the solid side ``{x : z·(x − t) ≤ 0}`` of the plane through ``t`` with
normal ``z`` (the local z axis). Read cuRobo's world YAML with :meth:`Scene.from_yaml`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from eosma.collision.scene_values import (
    SceneError,
    _positive,
    _vector,
    quaternion_pose,
    segment_frame,
)

SPHERE, CAPSULE, BOX, CYLINDER, HALFSPACE = 0, 1, 2, 3, 4
KIND_NAMES = ("sphere", "capsule", "box", "cylinder", "halfspace")
__all__ = ["BOX", "CAPSULE", "CYLINDER", "HALFSPACE", "SPHERE", "Scene", "SceneArrays",
           "SceneError", "quaternion_pose"]


class SceneArrays(NamedTuple):
    """A scene as compiled code takes it: kinds (W,), poses (W, 3, 4), sizes (W, 3)."""

    kind: np.ndarray
    pose: np.ndarray
    dims: np.ndarray


_IDENTITY = (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)


class Scene:
    """Named obstacles; ``add_*`` return the scene, so calls chain."""

    def __init__(self) -> None:
        self.source: str | None = None  # the world file it was read from, where one names it
        self.names: list[str] = []
        self._kind: list[int] = []
        self._pose: list[np.ndarray] = []
        self._dims: list[tuple[float, float, float]] = []

    def __len__(self) -> int:
        return len(self.names)

    def __repr__(self) -> str:
        counts = {KIND_NAMES[k]: self._kind.count(k) for k in sorted(set(self._kind))}
        return f"Scene({', '.join(f'{v} {k}' for k, v in counts.items()) or 'empty'})"

    def _add(self, name: str, kind: int, pose: np.ndarray, dims: Sequence[float]) -> Scene:
        if not isinstance(name, str) or not name:
            raise SceneError(f"an obstacle's name must be a non-empty string, got {name!r}")
        if name in self.names:
            raise SceneError(f"the scene has two obstacles named {name!r}")
        self.names.append(name)
        self._kind.append(kind)
        self._pose.append(pose)
        self._dims.append((float(dims[0]), float(dims[1]), float(dims[2])))
        return self

    def add_sphere(self, name: str, center: Sequence[float], radius: float) -> Scene:
        pose = np.zeros((3, 4))
        pose[:, :3] = np.eye(3)
        pose[:, 3] = _vector(center, 3, f"sphere {name!r}: center")
        return self._add(name, SPHERE, pose, (_positive(radius, f"sphere {name!r}: radius"),
                                              0.0, 0.0))

    def add_box(self, name: str, dims: Sequence[float], pose: Any = _IDENTITY) -> Scene:
        """A box of full sizes ``dims`` (x, y, z) centred at ``pose``."""
        size = _vector(dims, 3, f"box {name!r}: dims")
        for v in size:
            _positive(v, f"box {name!r}: dims")
        return self._add(name, BOX, quaternion_pose(pose, f"box {name!r}: pose"), 0.5 * size)

    def add_capsule(self, name: str, radius: float, base: Sequence[float],
                    tip: Sequence[float], pose: Any = _IDENTITY) -> Scene:
        """A capsule of ``radius`` around the segment ``base``–``tip`` (in ``pose``'s frame)."""
        r = _positive(radius, f"capsule {name!r}: radius")
        a = _vector(base, 3, f"capsule {name!r}: base")
        b = _vector(tip, 3, f"capsule {name!r}: tip")
        T = quaternion_pose(pose, f"capsule {name!r}: pose")
        R, centre, half = segment_frame(T[:, :3] @ a + T[:, 3], T[:, :3] @ b + T[:, 3])
        out = np.zeros((3, 4))
        out[:, :3], out[:, 3] = R, centre
        return self._add(name, CAPSULE, out, (r, half, 0.0))

    def add_cylinder(self, name: str, radius: float, height: float,
                     pose: Any = _IDENTITY) -> Scene:
        """A cylinder along ``pose``'s z axis, centred at its origin."""
        r = _positive(radius, f"cylinder {name!r}: radius")
        h = _positive(height, f"cylinder {name!r}: height")
        return self._add(name, CYLINDER, quaternion_pose(pose, f"cylinder {name!r}: pose"),
                         (r, 0.5 * h, 0.0))

    def add_halfspace(self, name: str, normal: Sequence[float],
                      point: Sequence[float] = (0.0, 0.0, 0.0)) -> Scene:
        """The solid side of the plane through ``point``: ``{x : normal·(x − point) ≤ 0}`` (a
        floor is ``normal=(0, 0, 1)``)."""
        n = _vector(normal, 3, f"halfspace {name!r}: normal")
        norm = float(np.linalg.norm(n))
        if not norm > 0.0:
            raise SceneError(f"halfspace {name!r}: the normal must not be zero")
        pose = np.empty((3, 4))
        pose[:, :3] = segment_frame(np.zeros(3), n)[0]
        pose[:, 3] = _vector(point, 3, f"halfspace {name!r}: point")
        return self._add(name, HALFSPACE, pose, (0.0, 0.0, 0.0))

    def arrays(self) -> SceneArrays:
        """The obstacles as :class:`SceneArrays` (new arrays each call)."""
        W = len(self.names)
        return SceneArrays(np.array(self._kind, dtype=np.int64),
                           np.array(self._pose, dtype=float).reshape(W, 3, 4),
                           np.array(self._dims, dtype=float).reshape(W, 3))

    def kind_of(self, i: int) -> str:
        return KIND_NAMES[self._kind[i]]

    @classmethod
    def from_yaml(cls, source: str | Path) -> Scene:
        """A scene from a cuRobo world file (or its text), see :mod:`.scene_yaml`."""
        from eosma.collision.scene_yaml import read_scene

        return read_scene(cls(), source)

    @classmethod
    def from_dict(cls, data: Any, where: str = "scene") -> Scene:
        from eosma.collision.scene_yaml import scene_from_dict

        return scene_from_dict(cls(), data, where)
