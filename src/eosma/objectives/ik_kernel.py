"""The compiled IK objective kinds of the paper (Eqs. 28–31): position and orientation errors of
a whole population, by the forward kinematics kernels."""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.kinematics._kernels import euler_eq26, fk_population, rotation_angle

IK_POSITION = 1  # Eq. 29
IK_POSE_EULER = 2  # Eq. 28 with Eq. 29, Eq. 30
IK_POSE_GEODESIC = 3  # Eq. 28 with the geodesic rotation angle in place of Eq. 30
IK_BI_EULER = 4  # (f1, f2) of Eq. 29, Eq. 30
IK_BI_GEODESIC = 5  # (f1, geodesic angle)
SINGLE_KINDS = (IK_POSITION, IK_POSE_EULER, IK_POSE_GEODESIC)
BI_KINDS = (IK_BI_EULER, IK_BI_GEODESIC)

# params layout of the IK kinds
P_W1, P_W2, P_PENALTY, P_EULER = 0, 1, 2, 3


# Inlined into evaluate and evaluate_multi, its callers: one compiled library fewer under every
# algorithm (about 1 s less CPU for a first EOSMA compile, no slower to run; issue 11).
@njit(cache=True, error_model="numpy", inline="always")
def ik_batch(kind, chain, target, params, ref, X, F):
    """IK errors of every row of X: F[:, 0] = Eq. 29 position error, and F[:, 1] the Eq. 30
    Euler error or the geodesic angle (kinds ``*_EULER`` / ``*_GEODESIC``). With ``F`` of one
    column, the single-objective value w1·f1 + w2·f2 (Eq. 28) or f1 alone, plus Eq. 31's
    w·‖x − ref‖ when the penalty weight is not zero."""
    P = X.shape[0]
    D = X.shape[1]
    A = np.empty((12, P))
    fk_population(chain.frames, chain.joint_types, X, A)
    T = np.empty((3, 4))
    e = np.empty(3)
    w1 = params[P_W1]
    w2 = params[P_W2]
    w = params[P_PENALTY]
    euler = kind == IK_POSE_EULER or kind == IK_BI_EULER
    geodesic = kind == IK_POSE_GEODESIC or kind == IK_BI_GEODESIC
    single = F.shape[1] == 1
    px, py, pz = target[0, 3], target[1, 3], target[2, 3]
    for i in range(P):
        dx = A[3, i] - px
        dy = A[7, i] - py
        dz = A[11, i] - pz
        f1 = np.sqrt(dx * dx + dy * dy + dz * dz)
        f2 = 0.0
        if euler or geodesic:
            for r in range(3):
                for c in range(3):
                    T[r, c] = A[4 * r + c, i]
        if euler:
            euler_eq26(T, e)
            da = e[0] - params[P_EULER]
            db = e[1] - params[P_EULER + 1]
            dg = e[2] - params[P_EULER + 2]
            f2 = np.sqrt(da * da + db * db + dg * dg)
        elif geodesic:
            f2 = rotation_angle(T, target)
        if not single:
            F[i, 0] = f1
            F[i, 1] = f2
            continue
        val = f1 if kind == IK_POSITION else w1 * f1 + w2 * f2
        if w != 0.0:
            s = 0.0
            for j in range(D):
                d = X[i, j] - ref[j]
                s += d * d
            val += w * np.sqrt(s)
        F[i, 0] = val
