"""Orientation helpers: the paper's Eq. 26 Euler angles, their inverse, the geodesic error.

Eq. 26 is the X-Y-Z (roll-pitch-yaw, R = Rx(α)·Ry(β)·Rz(γ)) decomposition written with the
one-argument arctan, so each angle lies in (−π/2, π/2) and distinct rotations can share a triple.
It is kept exactly for reproducing the paper; :func:`rotation_error` is the honest metric.
"""

from __future__ import annotations

import numpy as np

from eosma._tiers import quick
from eosma.kinematics import _kernels


def _as_rotations(R: np.ndarray) -> np.ndarray:
    R = np.asarray(R, dtype=float)
    if R.shape[-2:] not in ((3, 3), (4, 4), (3, 4)):
        raise ValueError(f"expected rotation or pose matrices (…, 3, 3) or (…, 4, 4), "
                         f"got {R.shape}")
    return R


def euler_eq26(R: np.ndarray) -> np.ndarray:
    """Eq. 26 angles (α, β, γ) in radians of one matrix (3×3 or 4×4) or a stack of them."""
    R = _as_rotations(R)
    flat = R.reshape(-1, *R.shape[-2:])
    out = np.empty((flat.shape[0], 3))
    # one matrix, as a target of one solve: the kernel's twin until it is compiled (_tiers)
    kernel = quick(_kernels.euler_eq26) if flat.shape[0] == 1 else _kernels.euler_eq26
    for k in range(flat.shape[0]):
        kernel(np.ascontiguousarray(flat[k]), out[k])
    return out.reshape(*R.shape[:-2], 3)


def euler_to_matrix(angles: np.ndarray) -> np.ndarray:
    """Rotation Rx(α)·Ry(β)·Rz(γ) of an (α, β, γ) triple, or (…, 3, 3) of (…, 3) triples: the
    rotation Eq. 26 decomposes.

    For triples inside (−π/2, π/2)³ that come from Eq. 26, this is the rotation with
    a_z > 0 and n_x > 0 that gives the same triple; Eq. 26 cannot tell the others apart.
    """
    ang = np.asarray(angles, dtype=float)
    if ang.shape[-1:] != (3,):
        raise ValueError(f"expected (α, β, γ) triples, got shape {ang.shape}")
    if ang.ndim == 1:  # one triple: the product itself (the paper methods' targets, unchanged)
        ca, sa, cb, sb, cg, sg = (np.cos(ang[0]), np.sin(ang[0]), np.cos(ang[1]),
                                  np.sin(ang[1]), np.cos(ang[2]), np.sin(ang[2]))
        Rx = np.array([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
        Ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
        Rz = np.array([[cg, -sg, 0], [sg, cg, 0], [0, 0, 1]])
        return Rx @ Ry @ Rz
    ca, cb, cg = np.cos(ang[..., 0]), np.cos(ang[..., 1]), np.cos(ang[..., 2])
    sa, sb, sg = np.sin(ang[..., 0]), np.sin(ang[..., 1]), np.sin(ang[..., 2])
    R = np.empty((*ang.shape[:-1], 3, 3))
    R[..., 0, 0] = cb * cg
    R[..., 0, 1] = -cb * sg
    R[..., 0, 2] = sb
    R[..., 1, 0] = ca * sg + sa * sb * cg
    R[..., 1, 1] = ca * cg - sa * sb * sg
    R[..., 1, 2] = -sa * cb
    R[..., 2, 0] = sa * sg - ca * sb * cg
    R[..., 2, 1] = sa * cg + ca * sb * sg
    R[..., 2, 2] = ca * cb
    return R


def rotation_error(R: np.ndarray, R_target: np.ndarray) -> float:
    """Geodesic rotation error (rad): the angle of R_targetᵀ·R, in [0, π]."""
    R = np.ascontiguousarray(_as_rotations(R)[:3, :3])
    R0 = np.ascontiguousarray(_as_rotations(R_target)[:3, :3]).view()
    R0.flags.writeable = False  # the IK objective's types: one compile serves both (issue 11)
    return float(_kernels.rotation_angle(R, R0))


def quaternion_to_matrix(wxyz: np.ndarray) -> np.ndarray:
    """Rotation matrix of a unit quaternion (w, x, y, z); the quaternion is normalised first."""
    q = np.asarray(wxyz, dtype=float).reshape(4)
    norm = np.linalg.norm(q)
    if not np.isfinite(norm) or norm < 1e-12:
        raise ValueError("quaternion must be finite and non-zero")
    w, x, y, z = q / norm
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def matrix_to_quaternion(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) with w ≥ 0 of a rotation matrix (Shepperd's method)."""
    m = np.asarray(R, dtype=float)[:3, :3]
    tr = np.trace(m)
    if tr > 0:
        s = 2.0 * np.sqrt(tr + 1.0)
        q = np.array([0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s,
                      (m[1, 0] - m[0, 1]) / s])
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = np.array([(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s,
                      (m[0, 2] + m[2, 0]) / s])
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = np.array([(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s,
                      (m[1, 2] + m[2, 1]) / s])
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = np.array([(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s,
                      (m[1, 2] + m[2, 1]) / s, 0.25 * s])
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


EQ26_BOUND = 0.5 * np.pi  # the one-argument arctan of Eq. 26: every angle in [−π/2, π/2]


def check_eq26(angles: np.ndarray, what: str = "Eq. 26 angles") -> np.ndarray:
    """``angles`` (…, 3) unchanged when every one could come from Eq. 26 (|angle| ≤ π/2 rad);
    otherwise a ValueError that names the likely mistake (degrees given as radians, or
    roll-pitch-yaw angles meant)."""
    ang = np.asarray(angles, dtype=float)
    bad = np.abs(ang) > EQ26_BOUND + 1e-12
    if np.any(bad):
        value = float(ang[bad].flat[0])
        raise ValueError(
            f"{what}: {value:g} rad is outside Eq. 26's range [−π/2, π/2], so it cannot be an "
            f"Eq. 26 angle; if it is in degrees, give angle_unit='deg' (CLI: --angle-unit deg), "
            f"and for roll-pitch-yaw angles use Pose.from_rpy (CLI: --rpy)")
    return ang


def eq26_rotations(angles: np.ndarray) -> np.ndarray:
    """The four rotations that share an Eq. 26 triple, (…, 4, 3, 3): Rx(α + iπ)·Ry(β)·Rz(γ + jπ)
    for (i, j) = (0, 0), (0, 1), (1, 0), (1, 1); the first is :func:`euler_to_matrix`'s.

    Eq. 26 fixes cos β > 0 but α and γ only up to π (one-argument arctan), so all four give
    the same triple back (except on the set where an arctan's denominator is exactly 0).
    """
    ang = np.asarray(angles, dtype=float)
    shifted = np.repeat(ang[..., None, :], 4, axis=-2)
    shifted[..., 2, 0] += np.pi
    shifted[..., 3, 0] += np.pi
    shifted[..., 1, 2] += np.pi
    shifted[..., 3, 2] += np.pi
    R = euler_to_matrix(shifted)
    R[..., 0, :, :] = euler_to_matrix(ang)  # bit for bit the rotation the paper methods use
    return R
