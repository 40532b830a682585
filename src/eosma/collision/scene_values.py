"""Checked values of a scene: vectors, sizes, poses (cuRobo's quaternion order)."""

from __future__ import annotations

from typing import Any

import numpy as np

from eosma.checks import is_rotation

_UNIT_TOL = 1e-6  # a quaternion's norm may differ from 1 by this (it is then normalised)


class SceneError(ValueError):
    """A scene (file or call) that does not describe obstacles."""


def _vector(value: Any, n: int, what: str) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise SceneError(f"{what} must be {n} numbers, got {value!r}") from None
    if arr.shape != (n,):
        raise SceneError(f"{what} must be {n} numbers, got {arr.shape[0]}")
    if not np.all(np.isfinite(arr)):
        raise SceneError(f"{what} contains NaN or inf: {value!r}")
    return arr


def _positive(value: Any, what: str, *, zero: bool = False) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise SceneError(f"{what} must be a number, got {value!r}") from None
    if not np.isfinite(x) or x < 0.0 or (x == 0.0 and not zero):
        raise SceneError(f"{what} must be a finite number {'≥' if zero else '>'} 0, got {value!r}")
    return x


def quaternion_pose(pose: Any, what: str) -> np.ndarray:
    """``[x, y, z, qw, qx, qy, qz]`` (cuRobo's order) or a 4×4 / 3×4 transform, as 3×4."""
    try:
        arr = None if isinstance(pose, str) else np.asarray(pose, dtype=float)
    except (TypeError, ValueError):
        arr = None  # not numbers: _vector below says so
    if arr is not None and arr.shape in ((4, 4), (3, 4)):
        if not np.all(np.isfinite(arr)):
            raise SceneError(f"{what} contains NaN or inf")
        R = arr[:3, :3]
        if not is_rotation(R, 1e-9):
            raise SceneError(f"{what}: the rotation block is not a rotation")
        return np.ascontiguousarray(arr[:3])
    p = _vector(pose, 7, f"{what} ([x, y, z, qw, qx, qy, qz])")
    q = p[3:]
    norm = float(np.linalg.norm(q))
    if abs(norm - 1.0) > _UNIT_TOL:
        raise SceneError(f"{what}: the quaternion (qw, qx, qy, qz) = {tuple(q)} has norm "
                         f"{norm:.6g}, not 1")
    w, x, y, z = q / norm
    out = np.empty((3, 4))
    out[:, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                  [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                  [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    out[:, 3] = p[:3]
    return out


def segment_frame(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """A rotation whose z axis runs from ``a`` to ``b`` (z itself when they meet), the
    segment's centre and its half-length: the frame of a capsule, a cylinder or a plane's
    normal."""
    d = b - a
    length = float(np.linalg.norm(d))
    z = d / length if length > 0.0 else np.array([0.0, 0.0, 1.0])
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z]), 0.5 * (a + b), 0.5 * length
