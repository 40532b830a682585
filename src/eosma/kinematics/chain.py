"""`Chain`: a serial manipulator as fixed transforms, joint types and joint limits."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from eosma._tiers import quick
from eosma.checks import Param, real_array
from eosma.kinematics import _kernels

MAX_EXTENT = 1e4  # m or rad: no real arm has a link offset or a joint limit beyond this
_LIMIT_TOL = Param(0.0, 0)  # within_limits' slack (rad or m)


def check_limits(lower: Iterable[float], upper: Iterable[float], joints: Iterable[str]) -> None:
    """Joint limits a solver can sample: finite, lower ≤ upper, each within ±MAX_EXTENT (a
    span like ±1e308 overflows to inf); each message names its joint by ``joints``."""
    for joint, lo, hi in zip(joints, lower, upper, strict=True):
        if not (np.isfinite(lo) and np.isfinite(hi)):
            raise ValueError(f"{joint}: joint limits must be finite, got [{lo}, {hi}] (give "
                             "continuous joints a range, e.g. [-pi, pi])")
        if lo > hi:
            raise ValueError(f"{joint}: lower limit {lo} is above upper limit {hi}")
        if max(abs(lo), abs(hi)) > MAX_EXTENT:
            raise ValueError(f"{joint}: limits [{lo:.6g}, {hi:.6g}] are beyond ±{MAX_EXTENT:g} "
                             "(m or rad), no real joint's; for an unlimited revolute joint use "
                             "a continuous joint")


def _transform(T, what: str) -> np.ndarray:
    """``T`` as a 4×4 rigid transform, or a clear error naming ``what``."""
    from eosma.kinematics.pose import ROTATION_TOL

    arr = real_array(T, what)
    if arr.shape != (4, 4):
        raise ValueError(f"{what} must be a 4×4 transform, got shape {arr.shape}")
    # as a twin until compiled: a robot built at import time dispatches no kernel
    if quick(_kernels.pose_fault)(arr, ROTATION_TOL) != _kernels.POSE_OK:
        raise ValueError(f"{what} must be a rigid transform: a rotation block and the last "
                         "row 0 0 0 1")
    return arr


def _rot_x(alpha: float) -> np.ndarray:
    c, s = np.cos(alpha), np.sin(alpha)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _rot_z(theta: float) -> np.ndarray:
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _trans(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


@dataclass(frozen=True, eq=False)
class Chain:
    """A serial chain ``T(q) = M_0 · J_1(q_1) · M_1 · … · J_n(q_n) · M_n`` with joint limits.

    ``frames`` holds the ``n + 1`` fixed transforms ``M_i`` as (n + 1, 3, 4); ``joint_types``
    is 0 for a revolute joint (rotation about local z) and 1 for a prismatic one.
    Build one with :meth:`from_dh` (standard or modified DH) or from a URDF file.
    ``geometry`` optionally carries the links' collision shapes (:mod:`eosma.collision`).
    """

    name: str
    frames: np.ndarray
    joint_types: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    joint_names: tuple[str, ...] = ()
    description: str = ""
    named_configurations: Mapping[str, np.ndarray] = field(default_factory=dict)  # read-only
    # collision shapes (an eosma.collision.RobotGeometry) or None; kinematics never reads it
    geometry: Any = None
    # per-joint velocity limits (rad/s; m/s for a prismatic joint), as a URDF gives them; inf
    # where a joint has none; None: the chain has none (solve_path's dt needs them)
    velocity: np.ndarray | None = None

    def __post_init__(self) -> None:
        frames = np.ascontiguousarray(real_array(self.frames, "chain transforms", finite=False))
        jt = np.ascontiguousarray(self.joint_types, dtype=np.int64)
        lower = real_array(self.lower, "lower joint limits", finite=False).reshape(-1)
        upper = real_array(self.upper, "upper joint limits", finite=False).reshape(-1)
        n = jt.shape[0]
        if jt.ndim != 1 or n == 0:
            raise ValueError(f"a chain needs one or more joints, got joint types of shape "
                             f"{jt.shape}")
        if frames.shape != (n + 1, 3, 4):
            raise ValueError(f"frames must have shape ({n + 1}, 3, 4) for {n} joints, "
                             f"got {frames.shape}")
        if not np.all(np.isfinite(frames)):
            raise ValueError("chain transforms contain NaN or inf")
        if np.abs(frames[:, :, 3]).max(initial=0.0) > MAX_EXTENT:
            raise ValueError(f"chain transforms move more than {MAX_EXTENT:g} m in one step: "
                             "not a real arm (check the length unit)")
        if not np.all(np.isin(jt, (_kernels.REVOLUTE, _kernels.PRISMATIC))):
            raise ValueError("joint types must be 0 (revolute) or 1 (prismatic)")
        if lower.shape != (n,) or upper.shape != (n,):
            raise ValueError(f"joint limits must have {n} entries each, "
                             f"got {lower.shape[0]} lower and {upper.shape[0]} upper")
        names = tuple(self.joint_names) or tuple(f"joint{i + 1}" for i in range(n))
        if len(names) != n:
            raise ValueError(f"{len(names)} joint names for {n} joints")
        check_limits(lower, upper, [f"joint {j + 1} ({name})" for j, name in enumerate(names)])
        configs = {}
        for key, value in dict(self.named_configurations).items():
            q = np.array(value, dtype=np.float64).reshape(-1)
            if q.shape != (n,):
                raise ValueError(f"named configuration {key!r} has {q.shape[0]} values for "
                                 f"{n} joints")
            q.setflags(write=False)
            configs[key] = q
        object.__setattr__(self, "named_configurations", MappingProxyType(configs))
        for attr, array in (("frames", frames), ("joint_types", jt), ("lower", lower),
                            ("upper", upper)):
            array.setflags(write=False)
            object.__setattr__(self, attr, array)
        object.__setattr__(self, "joint_names", names)
        if self.velocity is not None:
            v = np.array(real_array(self.velocity, "velocity limits", finite=False),
                         dtype=np.float64).reshape(-1)
            if v.shape != (n,) or not np.all(v > 0):  # NaN fails too
                raise ValueError(f"velocity limits must be {n} positive numbers (inf: none), "
                                 f"got {v.tolist()}")
            v.setflags(write=False)
            object.__setattr__(self, "velocity", v)

    # ----------------------------------------------------------------- construction
    @classmethod
    def from_dh(
        cls,
        name: str,
        a: ArrayLike,
        alpha: ArrayLike,
        d: ArrayLike,
        lower: ArrayLike,
        upper: ArrayLike,
        *,
        offset: ArrayLike | None = None,
        convention: str = "standard",
        base: np.ndarray | None = None,
        tool: np.ndarray | None = None,
        **kwargs,
    ) -> Chain:
        """Revolute chain from a DH table (lengths in m, angles in rad).

        ``convention="standard"``: A_i = Rz(θ_i + offset_i)·Tz(d_i)·Tx(a_i)·Rx(α_i) (the
        paper's Eq. 22). ``convention="modified"`` (Craig): A_i = Rx(α_{i-1})·Tx(a_{i-1})·
        Rz(θ_i + offset_i)·Tz(d_i), with row i holding α_{i-1} and a_{i-1}.
        """
        rows = [real_array(v, f"DH column {name}").reshape(-1)
                for v, name in ((a, "a"), (alpha, "alpha"), (d, "d"))]
        n = rows[0].shape[0]
        if any(r.shape[0] != n for r in rows):
            raise ValueError("DH columns a, alpha and d must have the same length")
        off = np.zeros(n) if offset is None else real_array(offset, "offset").reshape(-1)
        if off.shape[0] != n:
            raise ValueError(f"offset must have {n} entries")
        a_, al_, d_ = rows
        mats = [np.eye(4) if base is None else _transform(base, "base")]
        for i in range(n):
            if convention == "standard":
                pre = _rot_z(off[i])
                post = _trans(z=d_[i]) @ _trans(x=a_[i]) @ _rot_x(al_[i])
            elif convention == "modified":
                pre = _rot_x(al_[i]) @ _trans(x=a_[i]) @ _rot_z(off[i])
                post = _trans(z=d_[i])
            else:
                raise ValueError(f"unknown DH convention {convention!r}: use 'standard' or "
                                 "'modified'")
            mats[-1] = mats[-1] @ pre
            mats.append(post)
        if tool is not None:
            mats[-1] = mats[-1] @ _transform(tool, "tool")
        frames = np.stack([m[:3, :] for m in mats])
        return cls(name=name, frames=frames, joint_types=np.zeros(n, dtype=np.int64),
                   lower=np.asarray(lower), upper=np.asarray(upper), **kwargs)  # checked there

    # ----------------------------------------------------------------- queries
    @property
    def dof(self) -> int:
        return int(self.joint_types.shape[0])

    @property
    def reach(self) -> float:
        """An upper bound (m) on the distance from the base to the end effector."""
        length = float(np.linalg.norm(self.frames[:, :, 3], axis=1).sum())
        prismatic = self.joint_types == _kernels.PRISMATIC
        if prismatic.any():
            length += float(np.maximum(np.abs(self.lower), np.abs(self.upper))[prismatic].sum())
        return length

    def check_q(self, q: np.ndarray | Sequence[float], *, name: str = "q",
                ndim: int | tuple[int, ...] = (1, 2)) -> np.ndarray:
        """``q`` as a float array of shape (n,) or (P, n) (``ndim`` says which); a TypeError
        unless it holds real numbers, a clear ``ValueError`` for a wrong shape, NaN, inf or a
        value beyond ``MAX_EXTENT`` (where no joint limit can lie; FK's sine and cosine hold to
        1–2 ulp up to 1e9 rad only)."""
        arr = real_array(q, name, finite=False)
        dims = (ndim,) if isinstance(ndim, int) else ndim
        if arr.ndim not in dims or arr.shape[-1] != self.dof:
            what = "be one vector of" if 2 not in dims else "have"
            raise ValueError(f"{name} must {what} {self.dof} joint values for {self.name}, "
                             f"got shape {arr.shape}")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{name} contains NaN or inf")
        if np.abs(arr).max(initial=0.0) > MAX_EXTENT:  # no joint limit lies out there
            raise ValueError(f"{name} has values beyond {MAX_EXTENT:g} (rad or m): not joint "
                             "values of a real arm (degrees? convert with numpy.deg2rad)")
        return arr

    def within_limits(self, q: np.ndarray, tol: float = 0.0) -> bool:
        tol = _LIMIT_TOL.check(tol, "tol")
        q = self.check_q(q)
        return bool(np.all(q >= self.lower - tol) and np.all(q <= self.upper + tol))

    def fk(self, q: np.ndarray | Sequence[float]) -> np.ndarray:
        """Pose(s) of the end effector: (n,) → (4, 4), (P, n) → (P, 4, 4).

        By :func:`~eosma.kinematics._kernels.fk_population`, the kernel the objectives use,
        so that reported errors and fitness agree to the last bit (and a first call compiles
        nothing an IK objective does not need)."""
        arr = self.check_q(q)
        Q = np.ascontiguousarray(np.atleast_2d(arr))
        A = np.empty((12, Q.shape[0]))
        _kernels.fk_population(self.frames, self.joint_types, Q, A)
        out = np.zeros((Q.shape[0], 4, 4))
        out[:, :3, :] = A.reshape(3, 4, -1).transpose(2, 0, 1)
        out[:, 3, 3] = 1.0
        return out[0] if arr.ndim == 1 else out

    def random_q(self, rng: np.random.Generator, size: int | None = None) -> np.ndarray:
        """Joint vectors drawn uniformly inside the limits."""
        shape = (self.dof,) if size is None else (size, self.dof)
        return self.lower + rng.random(shape) * (self.upper - self.lower)

    def __repr__(self) -> str:
        return f"Chain({self.name!r}, dof={self.dof})"
