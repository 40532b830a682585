"""Exact candidates for the global path solver (:mod:`eosma.ik.path_global`), compiled.

Two generators, each parallel over its items (every item depends on its own inputs alone, so
the candidates are the same on any number of threads):

* :func:`follow` tracks a seed configuration along the poses, forwards to the last pose and
  backwards to the first from the pose it is placed at, each pose refined from the previous
  answer by :func:`~eosma.ik.lm_kernels.converge` (Gauss–Newton steps are least-norm steps,
  so a track follows the branch of its seed). A pose a track does not reach is passed over
  (the next starts from the last answer); ``MAX_MISSES`` (12) in a row end it in that
  direction. A miss costs its full ``TRACK_STEPS`` LM steps: with 20, the misses were 21 % of
  the iiwa14 tracks' FK evaluations on benchmarks/bench_pathwise.py's curves; 20 → 12
  (seed 28, one thread, the self-motion refinement off): the tracks' FK evaluations iiwa14
  20.7 → 18.2 M on 50 paths (those in misses 4.4 → 2.9 M), xArm7 9.2 → 8.6 M, paths with no
  step over twice the curve's own the same (iiwa14 48, xArm7 48 of 50, the same failures;
  Panda and paper7dof 50; free roll iiwa14 12 → 13, xArm7 and paper7dof 20 of 20), steps
  over 7° the same; 8 lost an iiwa14 path (47 of 50, the refinement on), as did 15 LM
  steps a pose (45).
  Seeds drawn at random reach their first pose with a longer run. With ``momentum`` > 0 a
  track predicts: the next pose starts from the last answer + momentum × the last step
  (clipped to the limits; not after a miss nor after a step over ``cap`` in any joint), and
  from the last answer when that start does not reach, so a track keeps its direction
  through a singular crossing, where the least-norm step alone may turn onto the other
  branch.
* :func:`self_motion` walks a solution along its self-motion manifold: a step of ``step`` rad
  along the Jacobian's null space (the direction carried from step to step, so a walk does not
  turn back), then the projection back onto the pose to ``tol``; a walk ends at a pose it does
  not reach again.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit, prange
from eosma._loops import distance
from eosma.ik.lm_kernels import closest, converge
from eosma.ik.path_smooth import null_basis
from eosma.kinematics._kernels import fk_jacobian

TRACK_STEPS = 30  # LM steps of a track from the previous pose
SEED_STEPS = 200  # LM steps of a random seed at its first pose
MAX_MISSES = 12  # poses in a row a track may miss (out of reach) before it ends


@njit(cache=True, error_model="numpy", parallel=True)
def follow(frames, jtypes, lb, ub, targets, use_rot, tol, seeds, first, pull, momentum, cap,
           Q, ok):
    """Q[s] (K, n) ← the track of ``seeds[s]`` placed at pose ``first[s]`` and ``ok[s]`` (K,)
    where it reached; see the module text. With ``pull[s]`` > 0 each answer then walks in
    the null space (:func:`~eosma.ik.lm_kernels.closest`) away from the joint limits, by at
    most ``pull[s]`` rad a pose: towards q + pull·d, d_j = −u_j³, u_j = the joint's place in
    its range from −1 (lower) to 1 (upper). ``momentum`` and ``cap`` (rad): the predictor
    of the module text (0: none). ``targets`` (K, R, 3, 4) as for
    :func:`~eosma.ik._solver.track`."""
    S, n = seeds.shape
    K = targets.shape[0]
    for s in prange(S):
        goal = np.empty(n)
        for k in range(K):
            ok[s, k] = False
        a = first[s]
        q = seeds[s].copy()
        pos, ang, _ = converge(frames, jtypes, q, lb, ub, targets[a], np.int64(-1), use_rot,
                               tol, np.int64(SEED_STEPS))
        if not (pos <= tol and ang <= tol):
            continue
        for j in range(n):
            Q[s, a, j] = q[j]
        ok[s, a] = True
        last = np.empty(n)
        for direction in (1, -1):
            for j in range(n):
                q[j] = Q[s, a, j]
            k = a + direction
            misses = 0
            moving = False  # whether `last` holds the answer one pose before q's
            while 0 <= k < K and misses < MAX_MISSES:
                for j in range(n):
                    goal[j] = q[j]  # the last answer, to go on from after a miss
                predicted = False
                if moving and momentum > 0.0:  # predictor: on along the last step
                    big = 0.0
                    for j in range(n):
                        big = max(big, abs(q[j] - last[j]))
                    if big <= cap:
                        for j in range(n):
                            q[j] = min(max(q[j] + momentum * (q[j] - last[j]), lb[j]), ub[j])
                        predicted = True
                pos, ang, _ = converge(frames, jtypes, q, lb, ub, targets[k], np.int64(-1),
                                       use_rot, tol, np.int64(TRACK_STEPS))
                if predicted and not (pos <= tol and ang <= tol):
                    for j in range(n):
                        q[j] = goal[j]
                    pos, ang, _ = converge(frames, jtypes, q, lb, ub, targets[k],
                                           np.int64(-1), use_rot, tol, np.int64(TRACK_STEPS))
                if not (pos <= tol and ang <= tol):
                    misses += 1
                    moving = False
                    for j in range(n):
                        q[j] = goal[j]
                    k += direction
                    continue
                misses = 0
                moving = True
                for j in range(n):
                    last[j] = goal[j]
                if pull[s] > 0.0:
                    for j in range(n):
                        u = (2.0 * q[j] - lb[j] - ub[j]) / (ub[j] - lb[j])
                        goal[j] = q[j] - pull[s] * u * u * u
                    closest(frames, jtypes, q, lb, ub, targets[k], use_rot, tol, goal, 1.0,
                            np.int64(TRACK_STEPS))
                for j in range(n):
                    Q[s, k, j] = q[j]
                ok[s, k] = True
                k += direction


@njit(cache=True, error_model="numpy", parallel=True)
def self_motion(frames, jtypes, lb, ub, targets, use_rot, tol, layer, starts, dirs, step,
                out, ok):
    """out[p, c] (P, count, n) ← the c-th point of the self-motion walk from ``starts[p]``
    (a solution of pose ``layer[p]``), first direction N·dirs[p] (dirs (P, r), r = n − m the
    null-space dimension), ``step`` rad apart; ``ok[p, c]`` where it reached. See the module
    text."""
    P, count, n = out.shape
    m = 6 if use_rot else 3
    r = n - m
    for p in prange(P):
        for c in range(count):
            ok[p, c] = False
        if r <= 0:
            continue
        k = layer[p]
        q = starts[p].copy()
        d = np.zeros(n)
        N = np.empty((n, r))
        T = np.empty((3, 4))
        J = np.empty((6, n))
        A = np.empty((m, m))
        L = np.empty((m, m))
        Pm = np.empty((n, n))
        for c in range(count):
            fk_jacobian(frames, jtypes, q, T, J)
            if not null_basis(J, m, N, A, L, Pm):
                break
            u = np.zeros(r)  # the direction in the basis: dirs[p] first, then the last one's
            for i in range(r):
                if c == 0:
                    u[i] = dirs[p, i]
                else:
                    s = 0.0
                    for j in range(n):
                        s += N[j, i] * d[j]
                    u[i] = s
            norm = 0.0
            for j in range(n):
                s = 0.0
                for i in range(r):
                    s += N[j, i] * u[i]
                d[j] = s
                norm += s * s
            norm = np.sqrt(norm)
            if norm < 1e-12:
                break
            for j in range(n):
                d[j] /= norm
                q[j] = min(max(q[j] + step * d[j], lb[j]), ub[j])
            pos, ang, _ = converge(frames, jtypes, q, lb, ub, targets[k], np.int64(-1),
                                   use_rot, tol, np.int64(TRACK_STEPS))
            if not (pos <= tol and ang <= tol):
                break
            for j in range(n):
                out[p, c, j] = q[j]
            ok[p, c] = True


@njit(cache=True, error_model="numpy")
def merge(frames, jtypes, lb, ub, targets, use_rot, tol, q0, ref, cap, Q, ok):
    """Q (K, n) ← a track from q0 that joins the chain ``ref`` (K, n): each pose refined from
    the previous answer, then walked in the null space (:func:`~eosma.ik.lm_kernels.closest`)
    towards ``ref[k]``, at most ``cap`` rad of the way per pose, so the start's offset along
    the self-motion is taken in steps of at most ``cap``. Returns the first pose from which
    the track stays within 1e-6 rad of ``ref`` (K when it never joins); ``ok`` (K,) where it
    reached."""
    K, n = Q.shape
    q = q0.copy()
    goal = np.empty(n)
    joined = K
    for k in range(K):
        ok[k] = False
    for k in range(K):
        pos, ang, _ = converge(frames, jtypes, q, lb, ub, targets[k], np.int64(-1), use_rot,
                               tol, np.int64(TRACK_STEPS))
        if not (pos <= tol and ang <= tol):
            return joined
        d = distance(q, ref[k])
        a = 1.0 if d <= cap else cap / d
        for j in range(n):
            goal[j] = q[j] + a * (ref[k, j] - q[j])
        closest(frames, jtypes, q, lb, ub, targets[k], use_rot, tol, goal, 1.0,
                np.int64(TRACK_STEPS))
        for j in range(n):
            Q[k, j] = q[j]
        ok[k] = True
        if distance(q, ref[k]) <= 1e-6:
            if joined == K:
                joined = k
        else:
            joined = K
    return joined
