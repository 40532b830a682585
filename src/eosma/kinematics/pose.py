"""Target poses that mean what the user means: a position with one rotation, however it is
written (matrix, quaternion, SciPy ``Rotation``, named Euler angles), or with the four
rotations that a paper pose (position + Eq. 26 triple) names.

The solvers accept a :class:`Pose` wherever they take a target. A plain 6-number target is
read as ``Pose.from_eq26``: any of its four rotations counts as reached, and the result says
which one it reached (``IKResult.reached_rotation``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eosma._tiers import quick
from eosma.checks import flag, real_array
from eosma.kinematics._kernels import rotation_defect
from eosma.kinematics.orientation import (
    check_eq26,
    eq26_rotations,
    quaternion_to_matrix,
)

ROTATION_TOL = 1e-5  # largest |RᵀR − I| entry accepted as a rotation


def _rotation(R, what: str) -> np.ndarray:
    R = np.ascontiguousarray(real_array(R, what))
    if R.shape != (3, 3):
        raise ValueError(f"{what} must be a 3×3 rotation matrix, got shape {R.shape}")
    if not quick(rotation_defect)(R) <= ROTATION_TOL:
        raise ValueError(f"{what} is not a rotation matrix (RᵀR ≠ I or det ≤ 0)")
    return R


def _position(p) -> np.ndarray:
    p = real_array(p, "position").reshape(-1)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ValueError(f"position must be 3 finite numbers (x, y, z in m), got {p.tolist()}")
    return p.astype(np.float64)


def _angles(angles, count: int, degrees: bool, what: str) -> np.ndarray:
    degrees = flag(degrees, "degrees")  # not degrees='no', which Python reads as true
    a = real_array(angles, what).reshape(-1).astype(np.float64)
    if a.shape != (count,) or not np.all(np.isfinite(a)):
        raise ValueError(f"{what} must be {count} finite numbers, got {a.tolist()}")
    return np.deg2rad(a) if degrees else a


@dataclass(frozen=True, eq=False)
class Pose:
    """A position (m) and the rotations (K, 3, 3) any of which counts as reached: K = 0 for a
    position alone, 1 for a rotation, 4 for an Eq. 26 triple. ``convention`` says how it was
    given."""

    position: np.ndarray
    rotations: np.ndarray
    convention: str

    @classmethod
    def position_only(cls, position) -> Pose:
        return cls(_position(position), np.zeros((0, 3, 3)), "position")

    @classmethod
    def from_matrix(cls, T) -> Pose:
        """A 4×4 homogeneous matrix."""
        T = real_array(T, "pose matrix")
        if T.shape != (4, 4):
            raise ValueError(f"pose matrix must be 4×4, got shape {T.shape}")
        if not np.array_equal(T[3], [0.0, 0.0, 0.0, 1.0]):
            raise ValueError("pose matrix: last row must be (0, 0, 0, 1)")
        return cls(_position(T[:3, 3]), _rotation(T[:3, :3], "pose matrix rotation")[None],
                   "matrix")

    @classmethod
    def from_rotation(cls, position, rotation) -> Pose:
        """A 3×3 rotation matrix or a SciPy ``Rotation``."""
        if hasattr(rotation, "as_matrix"):
            rotation = rotation.as_matrix()
        return cls(_position(position), _rotation(rotation, "rotation")[None], "rotation")

    @classmethod
    def from_quaternion(cls, position, wxyz) -> Pose:
        """A unit quaternion, scalar first (w, x, y, z), as ``eosma fk`` prints it."""
        q = _angles(wxyz, 4, False, "quaternion (w, x, y, z)")
        norm = float(np.hypot.reduce(q))  # no overflow for huge components
        if abs(norm - 1.0) > 1e-3:
            raise ValueError(f"quaternion must have norm 1, got {norm:.6g}")
        return cls(_position(position), quaternion_to_matrix(q)[None], "quaternion")

    @classmethod
    def from_euler(cls, position, seq: str, angles, *, degrees: bool = False) -> Pose:
        """Euler angles in SciPy's ``Rotation.from_euler`` convention: ``seq`` of three axes,
        lower case extrinsic (fixed axes, "xyz"), upper case intrinsic (moving axes, "ZYX")."""
        from scipy.spatial.transform import Rotation

        if not isinstance(seq, str) or len(seq) != 3:
            error = ValueError if isinstance(seq, str) else TypeError
            raise error(f"Euler sequence must be three axes as a string, such as 'xyz' (fixed "
                        f"axes) or 'ZYX' (moving axes), got {seq!r}")
        a = _angles(angles, 3, degrees, f"Euler angles ({seq})")
        try:
            R = Rotation.from_euler(seq, a).as_matrix()
        except ValueError as exc:
            raise ValueError(f"Euler sequence {seq!r}: {exc}") from None
        return cls(_position(position), R[None], f"euler {seq}")

    @classmethod
    def from_rpy(cls, position, rpy, *, degrees: bool = False) -> Pose:
        """Roll, pitch, yaw about the fixed x, y, z axes (R = Rz(yaw)·Ry(pitch)·Rx(roll)), as in
        URDF and ROS; SciPy's extrinsic "xyz"."""
        return cls.from_euler(position, "xyz", rpy, degrees=degrees)._named("rpy")

    @classmethod
    def from_eq26(cls, position, angles, *, degrees: bool = False) -> Pose:
        """A paper pose: the Eq. 26 triple (α, β, γ), each in [−π/2, π/2]; its four rotations
        (:func:`~eosma.kinematics.orientation.eq26_rotations`) all count."""
        a = check_eq26(_angles(angles, 3, degrees, "Eq. 26 angles"))
        return cls(_position(position), eq26_rotations(a), "eq26")

    def _named(self, convention: str) -> Pose:
        return Pose(self.position, self.rotations, convention)

    @property
    def has_rotation(self) -> bool:
        return self.rotations.shape[0] > 0

    def matrix(self, k: int = 0) -> np.ndarray:
        """The 4×4 matrix with rotation k (the identity for a position alone)."""
        T = np.eye(4)
        T[:3, 3] = self.position
        if self.has_rotation:
            T[:3, :3] = self.rotations[k]
        return T
