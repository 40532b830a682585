"""Compiled signed distances of a placed robot to a scene and to itself, with gradients.

Robot shapes are segments with radii on the chain's bodies (:mod:`eosma.collision.model`),
placed by FK; each (shape, obstacle) pair is the segment taken into the obstacle's frame and
:func:`~eosma.collision._cylinder.core_distance`; each self pair is two segments. A row of the
gradient is ``n · v(p)`` for the witness point p moving with its body (``v`` the point's
Jacobian: ``z_j × (p − o_j)`` for a revolute joint j below the body, ``z_j`` for a prismatic
one), less the same for the other shape of a self pair (envelope theorem: the closest points'
own motion along the surfaces does not change the distance to first order).
"""

from __future__ import annotations

import math

import numpy as np

from eosma._jit import njit
from eosma.collision._cylinder import core_distance
from eosma.collision._primitives import BOX, _box_gap2, segment_segment
from eosma.kinematics._kernels import REVOLUTE, sincos

# a lower bound's margin below the bound's rounded value (m): far above its rounding, far
# below any band, so a pair kept at its bound is farther than the bound
_BOUND_SLACK = 1e-9


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def _to_local(T, seg, loc):
    """loc (6,) ← the segment ``seg`` (two world points, 6,) in the frame of pose T (3×4)."""
    for e in range(2):
        x = seg[3 * e] - T[0, 3]
        y = seg[3 * e + 1] - T[1, 3]
        z = seg[3 * e + 2] - T[2, 3]
        for c in range(3):
            loc[3 * e + c] = T[0, c] * x + T[1, c] * y + T[2, c] * z


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def _body_frames(frames, jtypes, q, F):
    """F[0] = identity, F[i] = M_0·J_1·…·M_{i−1}·J_i (3×4 each)."""
    n = jtypes.shape[0]
    for r in range(3):
        for c in range(4):
            F[0, r, c] = 1.0 if r == c else 0.0
    T = np.empty((3, 4))
    for r in range(3):
        for c in range(4):
            T[r, c] = frames[0, r, c]
    for i in range(n):
        if jtypes[i] == REVOLUTE:
            s, c = sincos(q[i])
            for r in range(3):
                x0 = T[r, 0]
                x1 = T[r, 1]
                T[r, 0] = c * x0 + s * x1
                T[r, 1] = c * x1 - s * x0
        else:
            for r in range(3):
                T[r, 3] += q[i] * T[r, 2]
        for r in range(3):
            for c in range(4):
                F[i + 1, r, c] = T[r, c]
        M = frames[i + 1]
        for r in range(3):
            t0, t1, t2 = T[r, 0], T[r, 1], T[r, 2]
            T[r, 0] = t0 * M[0, 0] + t1 * M[1, 0] + t2 * M[2, 0]
            T[r, 1] = t0 * M[0, 1] + t1 * M[1, 1] + t2 * M[2, 1]
            T[r, 2] = t0 * M[0, 2] + t1 * M[1, 2] + t2 * M[2, 2]
            T[r, 3] = t0 * M[0, 3] + t1 * M[1, 3] + t2 * M[2, 3] + T[r, 3]


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def _add_row(G, k, sign, body, px, py, pz, nx, ny, nz, F, jtypes):
    """G[k, j] += sign · n · v_j(p) for the joints j that move ``body``."""
    for j in range(body):
        zx, zy, zz = F[j + 1, 0, 2], F[j + 1, 1, 2], F[j + 1, 2, 2]
        if jtypes[j] == REVOLUTE:
            dx, dy, dz = px - F[j + 1, 0, 3], py - F[j + 1, 1, 3], pz - F[j + 1, 2, 3]
            vx, vy, vz = zy * dz - zz * dy, zz * dx - zx * dz, zx * dy - zy * dx
        else:
            vx, vy, vz = zx, zy, zz
        G[k, j] += sign * (nx * vx + ny * vy + nz * vz)


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _far(bound, band, low):
    """Whether a pair whose distance is at least ``bound`` can be left at that bound: with a
    finite ``band`` (the repair's rows), when it is positive, not closer than ``band`` and
    not closer than ``low``, the smallest distance computed before it (so neither a band
    row, nor the first smallest distance, nor a NaN)."""
    return bound > 0.0 and bound >= band and bound >= low and band > -np.inf and band < np.inf


@njit(cache=True, nogil=True, error_model="numpy")
def band_distances(frames, jtypes, q, body, ends, radius, checked, pairs, wkind, wpose,
                   wdims, d, G, idx, band):
    """Signed distances at ``q`` into ``d``: first every (shape ``checked[i]``, obstacle w)
    pair at ``i·W + w``, then the self ``pairs`` (K, 2). The gradient rows of the pairs
    closer than ``band`` go, packed in pair order, into ``G`` and their pair indices into
    ``idx``; returns how many (``band`` = −inf: none, +inf: every pair, ``G``'s rows in pair
    order). ``ends`` (S, 6) holds each shape's two ends in its body frame.

    With a finite ``band`` a pair whose cheap lower bound (the shapes' bounding spheres,
    :data:`_BOUND_SLACK` below the distance of their centres; a box obstacle's exact
    distance from the segment's midpoint, less its half length) is positive, at least
    ``band`` and at least the smallest distance before it keeps that bound in ``d``: the
    rows, their indices and distances, the smallest distance and its first pair are those
    of the exact distances (every pair exact with ``band`` ±inf)."""
    n = jtypes.shape[0]
    S = body.shape[0]
    W = wkind.shape[0]
    F = np.empty((n + 1, 3, 4))
    _body_frames(frames, jtypes, q, F)
    P = np.empty((S, 6))  # the shapes' ends in the world
    half = np.empty(S)  # their half lengths
    for s in range(S):
        Fb = F[body[s]]
        for e in range(2):
            x, y, z = ends[s, 3 * e], ends[s, 3 * e + 1], ends[s, 3 * e + 2]
            for r in range(3):
                P[s, 3 * e + r] = Fb[r, 0] * x + Fb[r, 1] * y + Fb[r, 2] * z + Fb[r, 3]
        hx, hy, hz = P[s, 3] - P[s, 0], P[s, 4] - P[s, 1], P[s, 5] - P[s, 2]
        half[s] = 0.5 * math.sqrt(hx * hx + hy * hy + hz * hz)
    count = 0
    low = np.inf  # the smallest distance computed so far
    C = checked.shape[0]
    loc = np.empty(6)
    for i in range(C):
        s = checked[i]
        for w in range(W):
            T = wpose[w]
            _to_local(T, P[s], loc)
            k = i * W + w
            if wkind[w] == BOX:
                gap = math.sqrt(_box_gap2(0.5 * (loc[0] + loc[3]), 0.5 * (loc[1] + loc[4]),
                                          0.5 * (loc[2] + loc[5]), wdims[w, 0], wdims[w, 1],
                                          wdims[w, 2]))
                bound = gap - half[s] - radius[s] - _BOUND_SLACK
                if _far(bound, band, low):
                    d[k] = bound
                    continue
            dist, l0, l1, l2, t = core_distance(wkind[w], loc[0], loc[1], loc[2], loc[3],
                                                loc[4], loc[5], wdims[w, 0], wdims[w, 1],
                                                wdims[w, 2])
            d[k] = dist - radius[s]
            low = min(low, d[k])
            if d[k] < band or band == np.inf:
                idx[count] = k
                G[count, :] = 0.0
                nx = T[0, 0] * l0 + T[0, 1] * l1 + T[0, 2] * l2
                ny = T[1, 0] * l0 + T[1, 1] * l1 + T[1, 2] * l2
                nz = T[2, 0] * l0 + T[2, 1] * l1 + T[2, 2] * l2
                px = P[s, 0] + t * (P[s, 3] - P[s, 0])
                py = P[s, 1] + t * (P[s, 4] - P[s, 1])
                pz = P[s, 2] + t * (P[s, 5] - P[s, 2])
                _add_row(G, count, 1.0, body[s], px, py, pz, nx, ny, nz, F, jtypes)
                count += 1
    for m in range(pairs.shape[0]):
        i, j = pairs[m, 0], pairs[m, 1]
        k = C * W + m
        cx = 0.5 * (P[i, 0] + P[i, 3] - P[j, 0] - P[j, 3])
        cy = 0.5 * (P[i, 1] + P[i, 4] - P[j, 1] - P[j, 4])
        cz = 0.5 * (P[i, 2] + P[i, 5] - P[j, 2] - P[j, 5])
        bound = (math.sqrt(cx * cx + cy * cy + cz * cz) - half[i] - half[j] - radius[i]
                 - radius[j] - _BOUND_SLACK)
        if _far(bound, band, low):
            d[k] = bound
            continue
        u, v = segment_segment(P[i, 0], P[i, 1], P[i, 2], P[i, 3], P[i, 4], P[i, 5],
                               P[j, 0], P[j, 1], P[j, 2], P[j, 3], P[j, 4], P[j, 5])
        pix = P[i, 0] + u * (P[i, 3] - P[i, 0])
        piy = P[i, 1] + u * (P[i, 4] - P[i, 1])
        piz = P[i, 2] + u * (P[i, 5] - P[i, 2])
        pjx = P[j, 0] + v * (P[j, 3] - P[j, 0])
        pjy = P[j, 1] + v * (P[j, 4] - P[j, 1])
        pjz = P[j, 2] + v * (P[j, 5] - P[j, 2])
        dx, dy, dz = pix - pjx, piy - pjy, piz - pjz
        g = math.sqrt(dx * dx + dy * dy + dz * dz)
        d[k] = g - radius[i] - radius[j]
        low = min(low, d[k])
        if d[k] < band or band == np.inf:
            idx[count] = k
            G[count, :] = 0.0
            if g > 0.0:
                nx, ny, nz = dx / g, dy / g, dz / g
                _add_row(G, count, 1.0, body[i], pix, piy, piz, nx, ny, nz, F, jtypes)
                _add_row(G, count, -1.0, body[j], pjx, pjy, pjz, nx, ny, nz, F, jtypes)
            count += 1
    return count


@njit(cache=True, nogil=True, error_model="numpy")
def scene_distances(frames, jtypes, q, body, ends, radius, checked, pairs, wkind, wpose,
                    wdims, d, G, grad):
    """Signed distances at ``q`` into ``d`` in :func:`band_distances`' order, and every
    pair's gradient row into ``G`` when ``grad``."""
    idx = np.empty(d.shape[0] if grad else 0, dtype=np.int64)
    band_distances(frames, jtypes, q, body, ends, radius, checked, pairs, wkind, wpose, wdims,
                   d, G, idx, np.inf if grad else -np.inf)


@njit(cache=True, nogil=True, error_model="numpy")
def pair_distances(kind, ends, pose, dims, out):
    """For checks: segment ``ends[i]`` (6,) in the world to obstacle i (``kind[i]``,
    ``pose[i]`` 3×4, ``dims[i]``) → ``out[i] = (d, nx, ny, nz, t)``, n in the world."""
    loc = np.empty(6)
    for i in range(kind.shape[0]):
        T = pose[i]
        _to_local(T, ends[i], loc)
        dist, l0, l1, l2, t = core_distance(kind[i], loc[0], loc[1], loc[2], loc[3], loc[4],
                                            loc[5], dims[i, 0], dims[i, 1], dims[i, 2])
        out[i, 0] = dist
        for r in range(3):
            out[i, 1 + r] = T[r, 0] * l0 + T[r, 1] * l1 + T[r, 2] * l2
        out[i, 4] = t


@njit(cache=True, nogil=True, error_model="numpy")
def scene_distances_batch(frames, jtypes, Q, body, ends, radius, checked, pairs, wkind, wpose,
                          wdims, D):
    """:func:`scene_distances` for every row of ``Q`` (M, n) into the rows of ``D`` (M, P),
    without gradients (a population's clearances in one call)."""
    G = np.empty((0, jtypes.shape[0]))
    for m in range(Q.shape[0]):
        scene_distances(frames, jtypes, Q[m], body, ends, radius, checked, pairs, wkind, wpose,
                        wdims, D[m], G, False)
