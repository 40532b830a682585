"""The arm's drawing in a viser scene: one frame node per body of the chain (body 0 the base,
body i moved by joint i, as :func:`eosma.collision.place.body_frames`), and under them

* the links as cylinders between joint origins, with a sphere at each joint (a chain without
  visual meshes, and the ghost arms of other IK branches);
* or the URDF's visual meshes (:class:`viser.extras.ViserUrdf`) where a URDF file is given;
* the collision shapes (spheres, capsules of ``chain.geometry``), shown on a toggle.

Only the body frames move when q changes (a prismatic joint's link is redrawn too).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from eosma.collision.place import body_frames
from eosma.kinematics import Chain
from eosma.kinematics._kernels import PRISMATIC

ARM = (235, 140, 30)  # the arm's orange: the browser test looks for it
RED = (220, 30, 30)  # the arm's tint while the target is out of reach
GHOST = (90, 120, 255)
SHAPES = (60, 170, 255)
LINK_RADIUS = 0.035


def wxyz_of(R: np.ndarray) -> np.ndarray:
    """A rotation matrix's unit quaternion (w, x, y, z), w ≥ 0."""
    from scipy.spatial.transform import Rotation

    x, y, z, w = Rotation.from_matrix(R).as_quat()
    q = np.array([w, x, y, z])
    return -q if w < 0 else q


def z_to(d: np.ndarray) -> np.ndarray:
    """The quaternion (w, x, y, z) turning the z axis onto the direction of ``d``."""
    n = float(np.linalg.norm(d))
    if n == 0.0:
        return np.array([1.0, 0.0, 0.0, 0.0])
    u = d / n
    w = 1.0 + u[2]
    if w < 1e-12:  # d along −z: half a turn about x
        return np.array([0.0, 1.0, 0.0, 0.0])
    q = np.array([w, -u[1], u[0], 0.0])
    return q / np.linalg.norm(q)


def add_segment(scene: Any, name: str, a, b, radius: float, color, opacity=None) -> list:
    """A capsule (a cylinder and two spheres) from ``a`` to ``b`` under node ``name``; a
    sphere where they meet."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    out = [scene.add_icosphere(f"{name}/a", radius=radius, color=color, position=a,
                               opacity=opacity, subdivisions=2, cast_shadow=False)]
    length = float(np.linalg.norm(b - a))
    if length > 1e-9:
        out.append(scene.add_cylinder(f"{name}/c", radius=radius, height=length, color=color,
                                      position=0.5 * (a + b), wxyz=z_to(b - a),
                                      opacity=opacity, cast_shadow=False))
        out.append(scene.add_icosphere(f"{name}/b", radius=radius, color=color, position=b,
                                       opacity=opacity, subdivisions=2, cast_shadow=False))
    return out


class ArmDrawing:
    """The drawing of ``chain`` under node ``root`` of ``server`` (a viser server):
    ``update(q)`` moves it; ``color`` tints the link cylinders; ``urdf``: a URDF file whose
    visual meshes stand in for them (``base_link``: the chain's base, placed at the origin);
    ``geometry``: collision shapes to draw (hidden until :meth:`show_collision`)."""

    def __init__(self, server: Any, chain: Chain, root: str, *, color=ARM,
                 opacity: float | None = None, urdf: str | Path | None = None,
                 base_link: str | None = None, geometry: Any = None) -> None:
        self.server, self.scene, self.chain, self.root = server, server.scene, chain, root
        scene = self.scene
        self.color, self.opacity = color, opacity
        self.q = np.zeros(chain.dof)
        frames = body_frames(chain, self.q)
        self.bodies = [scene.add_frame(f"{root}/body{i}", show_axes=False,
                                       position=F[:3, 3], wxyz=wxyz_of(F[:3, :3]))
                       for i, F in enumerate(frames)]
        self.tool = scene.add_frame(f"{root}/body{chain.dof}/tool", axes_length=0.08,
                                    axes_radius=0.006, position=chain.frames[-1][:, 3],
                                    wxyz=wxyz_of(chain.frames[-1][:, :3]))
        self.urdf = None if urdf is None else self._urdf(urdf, base_link)
        self.links: list[list] = []
        if self.urdf is None:
            self._draw_links()
        self.shapes = [] if geometry is None else self._draw_shapes(geometry)

    # ------------------------------------------------------------------ building
    def _urdf(self, file: str | Path, base_link: str | None):
        """ViserUrdf of the file under a frame that puts the chain's base at the origin, or
        None when the file draws nothing (no visual elements, or their meshes not found)."""
        import warnings

        from viser.extras import ViserUrdf

        node = f"{self.root}/urdf"
        frame = self.scene.add_frame(node, show_axes=False)
        with warnings.catch_warnings():  # meshes not found: yourdfpy warns, we fall back
            warnings.simplefilter("ignore")
            drawn = ViserUrdf(self.server, Path(file), root_node_name=node)
        model = drawn._urdf
        if model.scene is None or not model.scene.geometry:  # nothing to see: cylinders
            drawn.remove()
            frame.remove()
            return None
        if base_link is not None and base_link != model.base_link:
            T = np.linalg.inv(model.get_transform(base_link, model.base_link))
            frame.position, frame.wxyz = T[:3, 3], wxyz_of(T[:3, :3])
        names = list(drawn.get_actuated_joint_names())
        self._urdf_index = [names.index(j) if j in names else -1
                            for j in self.chain.joint_names]
        self._urdf_cfg = np.zeros(len(names))
        return drawn

    def _segment_ends(self, i: int, q: np.ndarray) -> np.ndarray:
        """Body i+1's origin (or the tool's, i = n) in body i's frame."""
        M = self.chain.frames[i]
        p = M[:, 3].copy()
        if i < self.chain.dof and self.chain.joint_types[i] == PRISMATIC:
            p += M[:, 2] * q[i]
        return p

    def _draw_links(self) -> None:
        for h in (h for seg in self.links for h in seg):
            h.remove()
        self.links = [add_segment(self.scene, f"{self.root}/body{i}/link", np.zeros(3),
                                  self._segment_ends(i, self.q), LINK_RADIUS, self.color,
                                  self.opacity)
                      for i in range(self.chain.dof + 1)]

    def _draw_shapes(self, geometry) -> list:
        out = []
        for s in range(geometry.n_shapes):
            out += add_segment(self.scene, f"{self.root}/body{int(geometry.body[s])}/shape{s}",
                               geometry.a[s], geometry.b[s], float(geometry.radius[s]), SHAPES,
                               0.35)
        for h in out:
            h.visible = False
        return out

    # ------------------------------------------------------------------ changes
    def update(self, q: np.ndarray) -> None:
        """Show joint vector ``q``."""
        q = np.asarray(q, dtype=float)
        redraw = self.urdf is None and bool(np.any(
            (self.chain.joint_types == PRISMATIC) & (q != self.q)))
        self.q = q.copy()
        F = body_frames(self.chain, q)
        for handle, T in zip(self.bodies, F, strict=True):
            handle.position = T[:3, 3]
            handle.wxyz = wxyz_of(T[:3, :3])
        if self.urdf is not None:
            self._urdf_cfg[:] = 0.0
            for j, k in enumerate(self._urdf_index):
                if k >= 0:
                    self._urdf_cfg[k] = q[j]
            self.urdf.update_cfg(self._urdf_cfg)
        if redraw:
            self._draw_links()

    def set_color(self, color) -> None:
        """Tint the link cylinders (no effect on URDF meshes)."""
        if color != self.color:
            self.color = color
            if self.urdf is None:
                self._draw_links()

    def show_collision(self, on: bool) -> None:
        for h in self.shapes:
            h.visible = on

    def set_visible(self, on: bool) -> None:
        for h in self.bodies:
            h.visible = on

    def remove(self) -> None:
        if self.urdf is not None:
            self.urdf.remove()
        for h in self.bodies:
            h.remove()
