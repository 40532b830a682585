"""The obstacles of an :class:`eosma.Scene` in a viser scene, and the closest pair at the
shown q: a line between the two nearest points and a label with the clearance.

The clearance is the collision model's signed distance (compiled, exact for the shapes);
the line's ends are found here in NumPy, on the robot shape's axis sampled at
``AXIS_SAMPLES`` points, for drawing only.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from eosma.collision.place import world_shapes
from eosma.collision.scene import BOX, CAPSULE, CYLINDER, HALFSPACE, SPHERE
from eosma.view.arm import add_segment, wxyz_of

OBSTACLE = (150, 150, 150)
CLOSE = (255, 0, 200)  # the closest pair's line
HALFSPACE_SIZE = 3.0  # m: a half-space is drawn as a square slab this wide
AXIS_SAMPLES = 65


def draw_scene(scene_api: Any, scene, root: str = "/scene") -> list:
    """Draw every obstacle of ``scene`` under ``root``; returns the handles."""
    arrays = scene.arrays()
    out = []
    for i, (kind, pose, dims) in enumerate(zip(arrays.kind, arrays.pose, arrays.dims,
                                               strict=True)):
        name = f"{root}/o{i}"
        out.append(scene_api.add_frame(name, show_axes=False, position=pose[:, 3],
                                       wxyz=wxyz_of(pose[:, :3])))
        if kind == SPHERE:
            out.append(scene_api.add_icosphere(f"{name}/s", radius=float(dims[0]),
                                               color=OBSTACLE, cast_shadow=False))
        elif kind == BOX:
            out.append(scene_api.add_box(f"{name}/s", color=OBSTACLE, dimensions=2 * dims,
                                         cast_shadow=False))
        elif kind == CAPSULE:
            h = float(dims[1])
            out += add_segment(scene_api, f"{name}/s", (0, 0, -h), (0, 0, h),
                               float(dims[0]), OBSTACLE)
        elif kind == CYLINDER:
            out.append(scene_api.add_cylinder(f"{name}/s", radius=float(dims[0]),
                                              height=2 * float(dims[1]), color=OBSTACLE,
                                              cast_shadow=False))
        elif kind == HALFSPACE:
            out.append(scene_api.add_box(f"{name}/s", color=OBSTACLE, opacity=0.5,
                                         dimensions=(HALFSPACE_SIZE, HALFSPACE_SIZE, 0.01),
                                         position=(0.0, 0.0, -0.005), cast_shadow=False))
    return out


def _nearest_on(kind: int, pose: np.ndarray, dims: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The nearest point of an obstacle's surface to each of the points ``p`` (S, 3) outside
    it (inside: a point of its surface nearby)."""
    R, t = pose[:, :3], pose[:, 3]
    x = (p - t) @ R  # local coordinates
    if kind == SPHERE:
        d = x / np.maximum(np.linalg.norm(x, axis=1, keepdims=True), 1e-12)
        y = d * dims[0]
    elif kind == BOX:
        y = np.clip(x, -dims, dims)
    elif kind == CAPSULE:
        c = np.zeros_like(x)
        c[:, 2] = np.clip(x[:, 2], -dims[1], dims[1])
        d = x - c
        y = c + d / np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-12) * dims[0]
    elif kind == CYLINDER:
        r = np.linalg.norm(x[:, :2], axis=1, keepdims=True)
        y = x.copy()
        y[:, :2] = x[:, :2] / np.maximum(r, 1e-12) * np.minimum(r, dims[0])
        y[:, 2] = np.clip(x[:, 2], -dims[1], dims[1])
    else:  # half-space: the plane z = 0
        y = x.copy()
        y[:, 2] = 0.0
    return y @ R.T + t


def _axis(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    s = np.linspace(0.0, 1.0, AXIS_SAMPLES)[:, None]
    return a + s * (b - a)


def closest_points(model, q: np.ndarray, index: int) -> tuple[np.ndarray, np.ndarray]:
    """The two points (robot, other) of pair ``index`` of a CollisionModel at ``q``."""
    geo = model.geometry
    a, b = world_shapes(model.chain, geo, q)
    W = model.kind.shape[0]
    n_world = model.checked.shape[0] * W
    if index < n_world:
        s, w = int(model.checked[index // W]), index % W
        axis = _axis(a[s], b[s])
        near = _nearest_on(int(model.kind[w]), model.pose[w], model.dims[w], axis)
        k = int(np.argmin(np.linalg.norm(axis - near, axis=1)))
        other, centre = near[k], axis[k]
    else:
        i, j = (int(v) for v in model.pairs_self[index - n_world])
        A, B = _axis(a[i], b[i]), _axis(a[j], b[j])
        D = np.linalg.norm(A[:, None] - B[None], axis=2)
        ka, kb = np.unravel_index(int(np.argmin(D)), D.shape)
        s, centre, c2 = i, A[ka], B[kb]
        u = centre - c2
        other = c2 + u / max(float(np.linalg.norm(u)), 1e-12) * geo.radius[j]
    u = other - centre
    mine = centre + u / max(float(np.linalg.norm(u)), 1e-12) * geo.radius[s]
    return mine, other


class ClosestPair:
    """The closest pair's line and label, moved by :meth:`update`."""

    def __init__(self, scene_api: Any, root: str = "/closest") -> None:
        self.scene_api, self.root = scene_api, root
        self.line: Any = None
        self.label = scene_api.add_label(f"{root}/label", "", font_screen_scale=0.8)

    def update(self, model, q: np.ndarray, clearance) -> None:
        if self.line is not None:
            self.line.remove()
            self.line = None
        if clearance is None or clearance.pair is None:
            self.label.visible = False
            return
        p, r = closest_points(model, q, clearance.index)
        self.line = self.scene_api.add_line_segments(
            f"{self.root}/line", np.array([[p, r]]), CLOSE, thickness=0.006)
        self.label.position = 0.5 * (p + r)
        self.label.text = f"{clearance.distance:.3f} m: {clearance.pair[0]} – {clearance.pair[1]}"
        self.label.visible = True
