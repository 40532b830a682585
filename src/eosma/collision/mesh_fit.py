"""A capsule around a mesh: every vertex inside, and the largest inflation measured.

The axis is the vertices' principal direction; the radius is the largest distance of a vertex
from that axis, and the ends are pulled in as far as the vertices allow (a vertex beyond an end
must lie within the radius of it). A convex capsule that holds every vertex holds the mesh.
The inflation is the largest distance from the capsule's surface to the mesh, over a fixed
grid of surface points (trimesh's closest points), so it is measured, not bounded.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from eosma.collision.scene_values import segment_frame


class CapsuleFit(NamedTuple):
    """A fitted capsule in the mesh's frame: ends ``a``, ``b`` (3,), ``radius``, and the largest
    distance from its surface to the mesh (``inflation``)."""

    a: np.ndarray
    b: np.ndarray
    radius: float
    inflation: float


def _directions(m: int = 400) -> np.ndarray:
    """m directions spread over a half-sphere (a Fibonacci lattice; a capsule's axis has no
    sign)."""
    k = np.arange(m) + 0.5
    z = k / m
    r = np.sqrt(1.0 - z * z)
    theta = np.pi * (1 + 5 ** 0.5) * k
    return np.stack([r * np.cos(theta), r * np.sin(theta), z], axis=1)


def capsule_around(vertices: np.ndarray, search: bool = True
                   ) -> tuple[np.ndarray, np.ndarray, float]:
    """Ends and radius of a capsule that holds every point of ``vertices`` (V, 3): along the
    principal axes, and with ``search`` along 400 more directions, the one of least volume."""
    V = np.asarray(vertices, dtype=float).reshape(-1, 3)
    if V.shape[0] == 0 or not np.all(np.isfinite(V)):
        raise ValueError("a mesh to fit needs one or more finite vertices")
    centre = V.mean(axis=0)
    axes = np.linalg.svd(V - centre, full_matrices=False)[2] if V.shape[0] > 1 else np.eye(3)
    if search:
        axes = np.concatenate([axes, _directions()])
    best = None
    for axis in axes:
        a, b, r = _along(V, centre, axis / np.linalg.norm(axis))
        volume = np.pi * r * r * (np.linalg.norm(b - a) + 4.0 * r / 3.0)
        if best is None or volume < best[0]:
            best = (volume, a, b, r)
    assert best is not None
    return best[1], best[2], best[3]


def _along(V: np.ndarray, centre: np.ndarray, axis: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray, float]:
    """The capsule with this axis through ``centre`` that holds V, its ends pulled in."""
    X = V - centre
    s = X @ axis
    radial = np.linalg.norm(X - np.outer(s, axis), axis=1)
    r = float(radial.max())
    reach = np.sqrt(np.maximum(r * r - radial * radial, 0.0))
    hi = float(np.max(s - reach))
    lo = float(np.min(s + reach))
    if lo > hi:  # a short mesh: one sphere on the axis
        lo = hi = 0.5 * (lo + hi)
    a, b = centre + lo * axis, centre + hi * axis
    r = max(r, float(_segment_distance(V, a, b).max()))  # rounding: every vertex inside
    return a, b, r


def _segment_distance(P: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = b - a
    dd = float(d @ d)
    t = np.zeros(P.shape[0]) if dd == 0.0 else np.clip((P - a) @ d / dd, 0.0, 1.0)
    return np.linalg.norm(P - (a + np.outer(t, d)), axis=1)


def _surface_points(a: np.ndarray, b: np.ndarray, r: float, n: int = 24) -> np.ndarray:
    """A grid over the capsule's surface: its cylinder and its two half-spheres."""
    d = b - a
    x, y, z = segment_frame(a, b)[0].T
    phi = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    ring = np.outer(np.cos(phi), x) + np.outer(np.sin(phi), y)
    pts = [a + t * d + r * ring for t in np.linspace(0.0, 1.0, n // 2)]
    for theta in np.linspace(0.0, 0.5 * np.pi, n // 4 + 1):
        pts.append(a + r * (np.cos(theta) * ring - np.sin(theta) * z))
        pts.append(b + r * (np.cos(theta) * ring + np.sin(theta) * z))
    return np.concatenate(pts)


def fit_capsule(mesh) -> CapsuleFit:
    """The capsule of :func:`capsule_around` for a ``trimesh.Trimesh``, with its inflation."""
    import trimesh

    a, b, r = capsule_around(mesh.vertices)
    pts = _surface_points(a, b, r)
    _, dist, _ = trimesh.proximity.closest_point(mesh, pts)
    return CapsuleFit(a, b, r, float(np.max(dist)))
