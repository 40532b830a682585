"""Whole-path smoothing of a solved joint path, compiled: the least total squared joint motion
that keeps every pose.

A path tracked pose by pose (:func:`eosma.ik._solver.track`) takes, at each pose, the joints
closest to the previous answer. That greedy choice drops the self-motion that the path's own
joints may have: over many poses the answer drifts along the self-motion manifolds, towards a
joint limit or a singularity, where the next pose then needs a large joint step. Knowing the
whole path, :func:`smooth_path` minimises

    E(q_1, …, q_{K−1}) = Σ_k ‖q_k − q_{k−1}‖²   subject to FK(q_k) = T_k (within tol),

with q_0 fixed, by Levenberg–Marquardt steps in the null spaces: each q_k moves by N_k·s_k,
N_k an orthonormal basis of the Jacobian's null space at q_k (n − 6 columns for a pose, n − 3
for a position), and the s_k solve the block-tridiagonal normal equations of the linearised E
with damping λ·‖s‖² (block Thomas elimination, r×r blocks, r = n − m). Every moved q_k is then
projected back onto its pose by :func:`~eosma.ik.lm_kernels.converge`; a sweep is kept when
every pose is still reached and E fell (λ ÷ 3), else λ × 4. The per-pose parts of a sweep
(the null bases, the projections) run over numba's threads; each depends on its pose alone,
so the path is the same on any number of threads. This is a local method: it spreads
a jump of the greedy path over the poses before and after it, but it cannot move the path to
another branch.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit, prange
from eosma._loops import copy_mat, copy_vec
from eosma.ik.lm_kernels import converge, residual_set
from eosma.kinematics._kernels import fk_jacobian

_LAMBDA0 = 1e-2
_LAMBDA_MAX = 1e6
_CONVERGE_STEPS = 30
_REL_GAIN = 1e-4  # a kept sweep that lowers the energy by less ends the smoothing


@njit(cache=True, error_model="numpy")
def null_basis(J, m, N, A, L, P):
    """N (n, n − m) ← an orthonormal basis of the null space of J[:m] (A, L: (m, m)
    workspace, P: (n, n)): modified Gram–Schmidt on the columns of P = I − J⁺J (J⁺ =
    Jᵀ(JJᵀ)⁻¹, one Cholesky factor of JJᵀ), the largest remaining column first. Returns False
    when JJᵀ is singular to working precision."""
    n = J.shape[1]
    r = n - m
    for i in range(m):
        for c in range(i + 1):
            s = 0.0
            for j in range(n):
                s += J[i, j] * J[c, j]
            A[i, c] = s
            A[c, i] = s
    B = np.empty((m, n))
    for i in range(m):
        for j in range(n):
            B[i, j] = J[i, j]
    Y = np.empty((m, n))
    if not _cholesky_solve(A, B, L, Y):  # Y = (JJᵀ)⁻¹·J
        return False
    for i in range(n):
        for j in range(n):
            s = 0.0
            for c in range(m):
                s += J[c, i] * Y[c, j]
            P[i, j] = (1.0 if i == j else 0.0) - s
    used = np.zeros(n, dtype=np.bool_)
    for c in range(r):
        best, jb = -1.0, -1
        for j in range(n):
            if not used[j]:
                s = 0.0
                for i in range(n):
                    s += P[i, j] * P[i, j]
                if s > best:
                    best, jb = s, j
        if best <= 1e-24:
            return False
        used[jb] = True
        norm = np.sqrt(best)
        for i in range(n):
            N[i, c] = P[i, jb] / norm
        for j in range(n):  # remove the new direction from the remaining columns
            if not used[j]:
                d = 0.0
                for i in range(n):
                    d += N[i, c] * P[i, j]
                for i in range(n):
                    P[i, j] -= d * N[i, c]
    return True


@njit(cache=True, error_model="numpy")
def _cholesky_solve(D, B, L, X):
    """X (r, c) ← D⁻¹·B for a symmetric positive definite D (r, r); L is workspace."""
    r = D.shape[0]
    for j in range(r):
        s = D[j, j]
        for k in range(j):
            s -= L[j, k] * L[j, k]
        if s <= 0.0:
            return False
        L[j, j] = np.sqrt(s)
        for i in range(j + 1, r):
            t = D[i, j]
            for k in range(j):
                t -= L[i, k] * L[j, k]
            L[i, j] = t / L[j, j]
    for c in range(B.shape[1]):
        for i in range(r):
            t = B[i, c]
            for k in range(i):
                t -= L[i, k] * X[k, c]
            X[i, c] = t / L[i, i]
        for i in range(r - 1, -1, -1):
            t = X[i, c]
            for k in range(i + 1, r):
                t -= L[k, i] * X[k, c]
            X[i, c] = t / L[i, i]
    return True


@njit(cache=True, error_model="numpy")
def path_energy(Q, fixed):
    """Σ ‖q_k − q_{k−1}‖² over the consecutive pairs of poses that are not both fixed."""
    E = 0.0
    for k in range(1, Q.shape[0]):
        if fixed[k] and fixed[k - 1]:
            continue
        for j in range(Q.shape[1]):
            d = Q[k, j] - Q[k - 1, j]
            E += d * d
    return E


@njit(cache=True, error_model="numpy")
def _sweep_step(Q, Nb, fixed, lam, X):
    """X (K, n) ← the damped Gauss–Newton step N_k·s_k of the linearised energy (fixed poses:
    zero). Returns False when an elimination pivot is not positive."""
    K, n, r = Nb.shape
    Dp = np.zeros((K, r, r))
    Lk = np.zeros((K, r, r))  # block (k, k−1) of the normal matrix
    b = np.zeros((K, r))
    for k in range(K):
        if fixed[k]:
            continue
        c = (1.0 if k > 0 else 0.0) + (1.0 if k + 1 < K else 0.0)  # terms touching k
        for i in range(r):
            Dp[k, i, i] = c + lam
    for k in range(1, K):
        if fixed[k] and fixed[k - 1]:
            continue
        for i in range(r):  # the term ‖q_k + N_k s_k − q_{k−1} − N_{k−1} s_{k−1}‖²
            gk = 0.0
            gp = 0.0
            for j in range(n):
                d = Q[k, j] - Q[k - 1, j]
                gk += Nb[k, j, i] * d
                gp += Nb[k - 1, j, i] * d
            if not fixed[k]:
                b[k, i] -= gk
            if not fixed[k - 1]:
                b[k - 1, i] += gp
        if not fixed[k] and not fixed[k - 1]:
            for i in range(r):
                for c in range(r):
                    s = 0.0
                    for j in range(n):
                        s += Nb[k, j, i] * Nb[k - 1, j, c]
                    Lk[k, i, c] = -s
    C = np.zeros((K, r, r))  # Dp_k⁻¹·L_{k+1}ᵀ
    z = np.zeros((K, r))  # Dp_k⁻¹·bp_k
    W = np.empty((r, r))
    B = np.empty((r, r + 1))
    Xs = np.empty((r, r + 1))
    for k in range(K):  # block Thomas, forward
        if fixed[k]:
            continue
        if k > 0 and not fixed[k - 1]:
            for i in range(r):
                for c in range(r):
                    s = 0.0
                    for t in range(r):
                        s += Lk[k, i, t] * C[k - 1, t, c]
                    Dp[k, i, c] -= s
                s = 0.0
                for t in range(r):
                    s += Lk[k, i, t] * z[k - 1, t]
                b[k, i] -= s
        for i in range(r):
            B[i, r] = b[k, i]
            for c in range(r):
                B[i, c] = Lk[k + 1, c, i] if k + 1 < K else 0.0  # 0 where k + 1 is fixed
        if not _cholesky_solve(Dp[k], B, W, Xs):
            return False
        for i in range(r):
            z[k, i] = Xs[i, r]
            for c in range(r):
                C[k, i, c] = Xs[i, c]
    s_next = np.zeros(r)
    s_k = np.zeros(r)
    for k in range(K - 1, -1, -1):  # back substitution: s_k = z_k − C_k·s_{k+1}
        if fixed[k]:
            for j in range(n):
                X[k, j] = 0.0
            for i in range(r):
                s_next[i] = 0.0
            continue
        for i in range(r):
            s = z[k, i]
            for c in range(r):
                s -= C[k, i, c] * s_next[c]
            s_k[i] = s
        for j in range(n):
            s = 0.0
            for i in range(r):
                s += Nb[k, j, i] * s_k[i]
            X[k, j] = s
        copy_vec(s_next, s_k)
    return True


@njit(cache=True, error_model="numpy")
def smooth_path(frames, jtypes, lb, ub, targets, use_rot, tol, Q, fixed, max_sweeps, errors):
    """Lower the path energy of Q (K, n) in place, poses ``fixed`` (K,) held; see the module
    text. ``targets`` (K, R, 3, 4) as for :func:`~eosma.ik._solver.track`; ``errors`` (K, 2)
    receives the position error and angle of every free pose's final q. Returns (sweeps kept,
    energy before, energy after)."""
    kept, E0, E = _smooth(frames, jtypes, lb, ub, targets, use_rot, tol, Q, fixed, max_sweeps)
    T = np.empty((3, 4))
    J = np.empty((6, Q.shape[1]))
    e = np.zeros(6)
    for k in range(Q.shape[0]):
        if not fixed[k]:
            fk_jacobian(frames, jtypes, Q[k], T, J)
            errors[k, 0], errors[k, 1] = residual_set(T, targets[k], np.int64(-1), use_rot, e)
    return kept, E0, E


@njit(cache=True, error_model="numpy", parallel=True)
def _bases(frames, jtypes, Q, fixed, m, Nb):
    """Nb[k] ← the null basis at every free pose of Q, over all threads; False when one pose
    is singular."""
    K, n = Q.shape
    good = np.ones(K, dtype=np.bool_)
    for k in prange(K):
        if not fixed[k]:
            T = np.empty((3, 4))
            J = np.empty((6, n))
            A = np.empty((m, m))
            L = np.empty((m, m))
            P = np.empty((n, n))
            fk_jacobian(frames, jtypes, Q[k], T, J)
            good[k] = null_basis(J, m, Nb[k], A, L, P)
    return good.all()


@njit(cache=True, error_model="numpy", parallel=True)
def _project(frames, jtypes, lb, ub, targets, use_rot, tol, Q, X, fixed, trial):
    """trial ← Q + X clipped into the limits, every free pose projected back onto its target
    by :func:`~eosma.ik.lm_kernels.converge`, over all threads; whether all reached tol."""
    K, n = Q.shape
    reached = np.ones(K, dtype=np.bool_)
    for k in prange(K):
        for j in range(n):
            trial[k, j] = min(max(Q[k, j] + X[k, j], lb[j]), ub[j])
        if not fixed[k]:
            pos, ang, _ = converge(frames, jtypes, trial[k], lb, ub, targets[k], np.int64(-1),
                                   use_rot, tol, np.int64(_CONVERGE_STEPS))
            reached[k] = pos <= tol and ang <= tol
    return reached.all()


@njit(cache=True, error_model="numpy")
def _smooth(frames, jtypes, lb, ub, targets, use_rot, tol, Q, fixed, max_sweeps):
    """The sweeps of :func:`smooth_path`."""
    K, n = Q.shape
    m = 6 if use_rot else 3
    r = n - m
    E0 = path_energy(Q, fixed)
    if r <= 0 or K < 2:
        return 0, E0, E0
    Nb = np.zeros((K, n, r))
    X = np.zeros((K, n))
    trial = np.empty((K, n))
    E = E0
    lam = _LAMBDA0
    kept = 0
    bases = False
    for _ in range(max_sweeps):
        if not bases:
            if not _bases(frames, jtypes, Q, fixed, m, Nb):
                return kept, E0, E  # a singular pose: leave the path as it is
            bases = True
        ok = _sweep_step(Q, Nb, fixed, lam, X) and _project(
            frames, jtypes, lb, ub, targets, use_rot, tol, Q, X, fixed, trial)
        E_new = path_energy(trial, fixed) if ok else np.inf
        if E_new < E:
            copy_mat(Q, trial)
            done = E - E_new <= _REL_GAIN * E
            E = E_new
            kept += 1
            bases = False
            lam = max(lam / 3.0, 1e-9)
            if done:
                break
        else:
            lam *= 4.0
            if lam > _LAMBDA_MAX:
                break
    return kept, E0, E
