"""Compiled forward-kinematics kernels.

A serial chain is stored as ``n + 1`` fixed 3×4 transforms ``M`` and ``n`` joint types, so that

    T(q) = M_0 · J_1(q_1) · M_1 · J_2(q_2) · … · J_n(q_n) · M_n,

where ``J_i`` is a rotation about (revolute, type 0) or a translation along (prismatic, type 1) the
local z axis. Standard DH, modified DH and URDF chains all fold into this one form (see
:mod:`eosma.kinematics.chain`), so one kernel serves every robot.
"""

from __future__ import annotations

import math
import os
from typing import NamedTuple

import numpy as np

from eosma._jit import njit


class ChainArrays(NamedTuple):
    """A chain as compiled code takes it, one record (a numba named tuple): the fixed frames
    (n + 1, 3, 4) and the joint types (n,) of the form above."""

    frames: np.ndarray
    joint_types: np.ndarray

REVOLUTE = 0
PRISMATIC = 1
# Portable mode (EOSMA_PORTABLE=1 at import, set by `eosma bench run --portable` with a numba
# cache of its own): no FMA contraction in fk_population, so results do not depend on FMA
PORTABLE = os.environ.get("EOSMA_PORTABLE", "") == "1"
_FASTMATH: bool | set[str] = False if PORTABLE else {"contract"}

# Cephes sin.c / cos.c (S. L. Moshier): reduction by π/4 in three parts, minimax polynomials
_FOPI = 1.27323954473516268615  # 4/π
_DP1 = 7.85398125648498535156e-1
_DP2 = 3.77489470793079817668e-8
_DP3 = 2.69515142907905952645e-15
_S0, _S1, _S2 = 1.58962301576546568060e-10, -2.50507477628578072866e-8, 2.75573136213857245213e-6
_S3, _S4, _S5 = -1.98412698295895385996e-4, 8.33333333332211858878e-3, -1.66666666666666307295e-1
_C0, _C1, _C2 = -1.13585365213876817300e-11, 2.08757008419747316778e-9, -2.75573141792967388112e-7
_C3, _C4, _C5 = 2.48015872888517045348e-5, -1.38888888888730564116e-3, 4.16666666666665929218e-2


@njit(inline="always", error_model="numpy")
def sincos(x: float) -> tuple[float, float]:
    """(sin x, cos x) together, after Cephes (|x| < 1e9, within 1–2 ulp of libm).

    The libm calls cost about 23 ns per pair on the development machine, three quarters of an
    FK; one shared range reduction and two short polynomials cost a fraction of that.
    """
    sgn = 1.0 if x >= 0.0 else -1.0
    ax = abs(x)
    j = int(ax * _FOPI)
    j += j & 1  # Cephes: an odd octant moves up one, so j is even
    y = float(j)
    z = ((ax - y * _DP1) - y * _DP2) - y * _DP3
    zz = z * z
    ps = z + z * zz * (((((_S0 * zz + _S1) * zz + _S2) * zz + _S3) * zz + _S4) * zz + _S5)
    pc = 1.0 - 0.5 * zz + zz * zz * (((((_C0 * zz + _C1) * zz + _C2) * zz + _C3) * zz + _C4)
                                     * zz + _C5)
    # quadrant q of z + q·π/2, written without branches (random angles defeat prediction)
    q = (j >> 1) & 3
    flip_s = 1.0 - 2.0 * ((q >> 1) & 1)
    flip_c = 1.0 - 2.0 * (((q >> 1) ^ q) & 1)
    swap = (q & 1) == 1
    s = pc if swap else ps
    c = ps if swap else pc
    return sgn * flip_s * s, flip_c * c


@njit(cache=True, nogil=True, error_model="numpy")
def fk34(frames: np.ndarray, jtypes: np.ndarray, q: np.ndarray, T: np.ndarray) -> None:
    """Write the end-effector pose ``[R | p]`` (3×4) of joint vector ``q`` into ``T``.

    The running product lives in twelve scalars so that it stays in registers.
    """
    n = jtypes.shape[0]
    M = frames[0]
    a00, a01, a02, a03 = M[0, 0], M[0, 1], M[0, 2], M[0, 3]
    a10, a11, a12, a13 = M[1, 0], M[1, 1], M[1, 2], M[1, 3]
    a20, a21, a22, a23 = M[2, 0], M[2, 1], M[2, 2], M[2, 3]
    for i in range(n):
        qi = q[i]
        if jtypes[i] == REVOLUTE:
            s, c = sincos(qi)
            a00, a01 = c * a00 + s * a01, c * a01 - s * a00
            a10, a11 = c * a10 + s * a11, c * a11 - s * a10
            a20, a21 = c * a20 + s * a21, c * a21 - s * a20
        else:
            a03 += qi * a02
            a13 += qi * a12
            a23 += qi * a22
        M = frames[i + 1]
        if (M[0, 0] == 1.0 and M[0, 1] == 0.0 and M[0, 2] == 0.0 and M[1, 0] == 0.0
                and M[2, 0] == 0.0 and M[1, 3] == 0.0):
            # DH-shaped Tz(d)·Tx(a)·Rx(α) = [[1,0,0,a],[0,c,−s,0],[0,s,c,d]]: half the work
            m11, m12, m21, m22, m03, m23 = M[1, 1], M[1, 2], M[2, 1], M[2, 2], M[0, 3], M[2, 3]
            a01, a02, a03 = a01 * m11 + a02 * m21, a01 * m12 + a02 * m22, \
                a00 * m03 + a02 * m23 + a03
            a11, a12, a13 = a11 * m11 + a12 * m21, a11 * m12 + a12 * m22, \
                a10 * m03 + a12 * m23 + a13
            a21, a22, a23 = a21 * m11 + a22 * m21, a21 * m12 + a22 * m22, \
                a20 * m03 + a22 * m23 + a23
            continue
        m00, m01, m02, m03 = M[0, 0], M[0, 1], M[0, 2], M[0, 3]
        m10, m11, m12, m13 = M[1, 0], M[1, 1], M[1, 2], M[1, 3]
        m20, m21, m22, m23 = M[2, 0], M[2, 1], M[2, 2], M[2, 3]
        a00, a01, a02, a03 = (a00 * m00 + a01 * m10 + a02 * m20,
                              a00 * m01 + a01 * m11 + a02 * m21,
                              a00 * m02 + a01 * m12 + a02 * m22,
                              a00 * m03 + a01 * m13 + a02 * m23 + a03)
        a10, a11, a12, a13 = (a10 * m00 + a11 * m10 + a12 * m20,
                              a10 * m01 + a11 * m11 + a12 * m21,
                              a10 * m02 + a11 * m12 + a12 * m22,
                              a10 * m03 + a11 * m13 + a12 * m23 + a13)
        a20, a21, a22, a23 = (a20 * m00 + a21 * m10 + a22 * m20,
                              a20 * m01 + a21 * m11 + a22 * m21,
                              a20 * m02 + a21 * m12 + a22 * m22,
                              a20 * m03 + a21 * m13 + a22 * m23 + a23)
    T[0, 0], T[0, 1], T[0, 2], T[0, 3] = a00, a01, a02, a03
    T[1, 0], T[1, 1], T[1, 2], T[1, 3] = a10, a11, a12, a13
    T[2, 0], T[2, 1], T[2, 2], T[2, 3] = a20, a21, a22, a23


@njit(cache=True, nogil=True, error_model="numpy", fastmath=_FASTMATH)
def fk_population(frames: np.ndarray, jtypes: np.ndarray, X: np.ndarray, A: np.ndarray) -> None:
    """Poses of all P rows of X (P, n) at once, into A (12, P): row 4·r + c holds [R | p][r, c].

    Structure of arrays, joint by joint over the whole population: the sine/cosine loop and the
    matrix loops run in SIMD lanes (about 4× faster per pose than :func:`fk34` here). FMA
    contraction is allowed (not in portable mode), so values may differ from :func:`fk34` in
    the last bit.
    """
    P = X.shape[0]
    n = jtypes.shape[0]
    q = np.empty((X.shape[1], P))  # X.T in C order; a loop, not np.ascontiguousarray(X.T),
    for j in range(X.shape[1]):  # whose generic copy is 2–3× this kernel's code in every
        for k in range(P):  # caller's module
            q[j, k] = X[k, j]
    S = np.empty(P)
    C = np.empty(P)
    M = frames[0]
    for r in range(3):
        for c in range(4):
            v = M[r, c]
            for k in range(P):
                A[4 * r + c, k] = v
    for i in range(n):
        qi = q[i]
        if jtypes[i] == REVOLUTE:
            for k in range(P):
                S[k], C[k] = sincos(qi[k])
            for r in range(3):
                c0 = A[4 * r]
                c1 = A[4 * r + 1]
                for k in range(P):
                    x0 = c0[k]
                    x1 = c1[k]
                    c0[k] = C[k] * x0 + S[k] * x1
                    c1[k] = C[k] * x1 - S[k] * x0
        else:
            for r in range(3):
                c2 = A[4 * r + 2]
                c3 = A[4 * r + 3]
                for k in range(P):
                    c3[k] += qi[k] * c2[k]
        M = frames[i + 1]
        m00, m01, m02, m03 = M[0, 0], M[0, 1], M[0, 2], M[0, 3]
        m10, m11, m12, m13 = M[1, 0], M[1, 1], M[1, 2], M[1, 3]
        m20, m21, m22, m23 = M[2, 0], M[2, 1], M[2, 2], M[2, 3]
        for r in range(3):
            c0 = A[4 * r]
            c1 = A[4 * r + 1]
            c2 = A[4 * r + 2]
            c3 = A[4 * r + 3]
            for k in range(P):
                t0 = c0[k]
                t1 = c1[k]
                t2 = c2[k]
                c0[k] = t0 * m00 + t1 * m10 + t2 * m20
                c1[k] = t0 * m01 + t1 * m11 + t2 * m21
                c2[k] = t0 * m02 + t1 * m12 + t2 * m22
                c3[k] = t0 * m03 + t1 * m13 + t2 * m23 + c3[k]


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def _atan_ratio(num: float, den: float) -> float:
    """One-argument ``arctan(num / den)`` as the paper writes it, defined where ``den == 0``."""
    if den != 0.0:
        return math.atan(num / den)
    if num > 0.0:
        return 0.5 * np.pi
    if num < 0.0:
        return -0.5 * np.pi
    return 0.0


@njit(cache=True, nogil=True, error_model="numpy")
def euler_eq26(T: np.ndarray, out: np.ndarray) -> None:
    """The paper's Eq. 26 angles (α, β, γ) of rotation ``T[:3, :3]`` into ``out``.

    With n, s, a the columns of R:  α = atan(−a_y / a_z),  β = atan(a_x / √(n_x² + s_x²)),
    γ = atan(−s_x / n_x), each with the one-argument arctan, exactly as printed.
    """
    nx = T[0, 0]
    sx = T[0, 1]
    out[0] = _atan_ratio(-T[1, 2], T[2, 2])
    out[1] = _atan_ratio(T[0, 2], np.sqrt(nx * nx + sx * sx))
    out[2] = _atan_ratio(-sx, nx)


@njit(cache=True, nogil=True, error_model="numpy")
def rotation_angle(T: np.ndarray, R0: np.ndarray) -> float:
    """Geodesic angle (rad) between rotations ``T[:3, :3]`` and ``R0[:3, :3]``.

    Uses ‖R − R0‖_F = 2√2 · sin(θ/2), which keeps full precision for small angles
    (the trace formula loses half the digits near zero).
    """
    s = 0.0
    for r in range(3):
        for c in range(3):
            d = T[r, c] - R0[r, c]
            s += d * d
    h = np.sqrt(s) / (2.0 * np.sqrt(2.0))
    if h > 1.0:
        h = 1.0
    return 2.0 * math.asin(h)


@njit(cache=True, nogil=True, error_model="numpy")
def fk_jacobian(frames: np.ndarray, jtypes: np.ndarray, q: np.ndarray, T: np.ndarray,
                J: np.ndarray) -> None:
    """Pose ``T`` (3×4) and geometric Jacobian ``J`` (6×n, rows v then ω, base frame) at q.

    Joint i turns about (or slides along) the z axis of the frame M_0·J_1·…·M_{i−1}; its
    column is (z_i × (p − o_i), z_i) for a revolute joint and (z_i, 0) for a prismatic one.
    """
    n = jtypes.shape[0]
    for r in range(3):
        for c in range(4):
            T[r, c] = frames[0, r, c]
    for i in range(n):  # J's column i holds o_i (rows 0–2) and z_i (rows 3–5) until the end
        for r in range(3):
            J[3 + r, i] = T[r, 2]
            J[r, i] = T[r, 3]
        qi = q[i]
        if jtypes[i] == REVOLUTE:
            s, c = sincos(qi)
            for r in range(3):
                x0 = T[r, 0]
                x1 = T[r, 1]
                T[r, 0] = c * x0 + s * x1
                T[r, 1] = c * x1 - s * x0
        else:
            for r in range(3):
                T[r, 3] += qi * T[r, 2]
        M = frames[i + 1]
        for r in range(3):
            t0 = T[r, 0]
            t1 = T[r, 1]
            t2 = T[r, 2]
            T[r, 0] = t0 * M[0, 0] + t1 * M[1, 0] + t2 * M[2, 0]
            T[r, 1] = t0 * M[0, 1] + t1 * M[1, 1] + t2 * M[2, 1]
            T[r, 2] = t0 * M[0, 2] + t1 * M[1, 2] + t2 * M[2, 2]
            T[r, 3] = t0 * M[0, 3] + t1 * M[1, 3] + t2 * M[2, 3] + T[r, 3]
    for i in range(n):
        zx, zy, zz = J[3, i], J[4, i], J[5, i]
        if jtypes[i] == REVOLUTE:
            dx = T[0, 3] - J[0, i]
            dy = T[1, 3] - J[1, i]
            dz = T[2, 3] - J[2, i]
            J[0, i] = zy * dz - zz * dy
            J[1, i] = zz * dx - zx * dz
            J[2, i] = zx * dy - zy * dx
        else:
            J[0, i] = zx
            J[1, i] = zy
            J[2, i] = zz
            J[3, i] = 0.0
            J[4, i] = 0.0
            J[5, i] = 0.0


@njit(cache=True, nogil=True, error_model="numpy")
def rotation_defect(R: np.ndarray) -> float:
    """How far R[:3, :3] is from a rotation: max |RᵀR − I| entry, or inf if det ≤ 0 or NaN."""
    worst = 0.0
    for r in range(3):
        for c in range(3):
            s = R[0, r] * R[0, c] + R[1, r] * R[1, c] + R[2, r] * R[2, c]
            d = abs(s - (1.0 if r == c else 0.0))
            if not d <= worst:
                worst = d
    det = (R[0, 0] * (R[1, 1] * R[2, 2] - R[1, 2] * R[2, 1])
           - R[0, 1] * (R[1, 0] * R[2, 2] - R[1, 2] * R[2, 0])
           + R[0, 2] * (R[1, 0] * R[2, 1] - R[1, 1] * R[2, 0]))
    if not det > 0.0:
        return np.inf
    return worst


# The codes of pose_fault, in the order it checks
POSE_OK, POSE_NOT_FINITE, POSE_NOT_ROTATION, POSE_LAST_ROW = 0, 1, 2, 3


@njit(cache=True, nogil=True, error_model="numpy")
def pose_fault(T: np.ndarray, tol: float) -> int:
    """What keeps a 4×4 array from being a homogeneous pose, as one code: POSE_NOT_FINITE
    (NaN or inf), POSE_NOT_ROTATION (:func:`rotation_defect` above ``tol``), POSE_LAST_ROW
    (not 0 0 0 1), else POSE_OK. One compiled call where NumPy took four (1 µs of a solve's
    checks instead of 4.6)."""
    for r in range(4):
        for c in range(4):
            if not math.isfinite(T[r, c]):
                return POSE_NOT_FINITE
    if not rotation_defect(T) <= tol:
        return POSE_NOT_ROTATION
    if T[3, 0] != 0.0 or T[3, 1] != 0.0 or T[3, 2] != 0.0 or T[3, 3] != 1.0:
        return POSE_LAST_ROW
    return POSE_OK
