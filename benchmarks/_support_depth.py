"""Independent references for segment–cylinder signed distances (NumPy, brute force plus
zooming refinement), for pairs where coal's answer is not the penetration depth.

Separated: the smallest exact point–cylinder distance along the segment (a grid of t, then a
zooming grid around the best). Penetrating: the smallest support gap h_C(n) − min(n·a, n·b)
over unit normals n (a Fibonacci sphere, then a pattern search on a tangent grid around five
far-apart starts; apart, dense searches on the great circles ⊥ the segment and ⊥ the axis,
where the gap has ridges, and at ±z, the tips of its cone), which is the depth of the origin
in cylinder ⊕ (−segment), the definition of the penetration depth. Vectorised over pairs.
"""

from __future__ import annotations

import numpy as np


def point_cylinder(p: np.ndarray, R: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Signed distance of points p (..., 3) to cylinders (radius R, half-height h, along z)."""
    dr = np.hypot(p[..., 0], p[..., 1]) - R
    dz = np.abs(p[..., 2]) - h
    outside = np.hypot(np.maximum(dr, 0.0), np.maximum(dz, 0.0))
    return np.where((dr <= 0) & (dz <= 0), np.maximum(dr, dz), outside)


def separated(a: np.ndarray, b: np.ndarray, R: np.ndarray, h: np.ndarray) -> np.ndarray:
    """min over t of the point–cylinder distance of a + t (b − a); a, b (N, 3) local."""
    d = b - a
    t = np.linspace(0.0, 1.0, 2001)
    f = point_cylinder(a[:, None] + t[None, :, None] * d[:, None], R[:, None], h[:, None])
    best = t[np.argmin(f, axis=1)]
    step = np.full(len(a), 1.0 / 2000)
    offsets = np.linspace(-1.0, 1.0, 21)
    for _ in range(60):
        tt = np.clip(best[:, None] + step[:, None] * offsets[None], 0.0, 1.0)
        f = point_cylinder(a[:, None] + tt[..., None] * d[:, None], R[:, None], h[:, None])
        best = tt[np.arange(len(a)), np.argmin(f, axis=1)]
        step *= 0.25
    return point_cylinder(a + best[:, None] * d, R, h)


def _gap(n: np.ndarray, a: np.ndarray, b: np.ndarray, R: np.ndarray, h: np.ndarray):
    hc = h[:, None] * np.abs(n[..., 2]) + R[:, None] * np.hypot(n[..., 0], n[..., 1])
    lo = np.minimum(np.einsum("nkc,nc->nk", n, a), np.einsum("nkc,nc->nk", n, b))
    return hc - lo


def depth(a: np.ndarray, b: np.ndarray, R: np.ndarray, h: np.ndarray) -> np.ndarray:
    """min over unit n of h_C(n) − min(n·a, n·b) (a, b (N, 3) local)."""
    m = 4000
    k = np.arange(m) + 0.5
    phi = np.arccos(1 - 2 * k / m)
    theta = np.pi * (1 + 5 ** 0.5) * k
    fib = np.stack([np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi), np.cos(phi)], 1)
    N = len(a)
    g = _gap(np.broadcast_to(fib, (N, m, 3)), a, b, R, h)
    starts = np.empty((N, 5), dtype=int)  # the best, then the best 0.5 rad from those chosen
    for s in range(5):
        starts[:, s] = np.argmin(g, axis=1)
        near = fib[starts[:, s]] @ fib.T > np.cos(0.5)
        g = np.where(near, np.inf, g)
    u = np.linspace(-1.0, 1.0, 9)
    grid = np.stack(np.meshgrid(u, u), -1).reshape(-1, 2)
    result = np.full(N, np.inf)
    for s in range(5):
        n = fib[starts[:, s]]
        step = np.full(N, 0.05)
        for _ in range(150):  # pattern search: the step halves when the centre stays best
            helper = np.where(np.abs(n[:, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]])
            e1 = np.cross(helper, n)
            e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
            e2 = np.cross(n, e1)
            cand = (n[:, None] + step[:, None, None] * (grid[None, :, :1] * e1[:, None]
                                                        + grid[None, :, 1:] * e2[:, None]))
            cand /= np.linalg.norm(cand, axis=2, keepdims=True)
            gg = _gap(cand, a, b, R, h)
            pick = np.argmin(gg, axis=1)
            stay = gg[np.arange(N), pick] >= gg[:, len(grid) // 2]
            n = np.where(stay[:, None], n, cand[np.arange(N), pick])
            step = np.where(stay, 0.5 * step, step)
        result = np.minimum(result, _gap(n[:, None], a, b, R, h)[:, 0])
    horizontal = np.broadcast_to([[0.0, 0.0, 1.0]], a.shape)  # the ridge n_z = 0 of h_C
    poles = np.broadcast_to([[[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]]], (N, 2, 3))  # its cone tips
    result = np.minimum(result, _gap(poles, a, b, R, h).min(axis=1))
    return np.minimum(np.minimum(result, _circle(a, b, R, h, b - a)),
                      _circle(a, b, R, h, horizontal))


def _circle(a: np.ndarray, b: np.ndarray, R: np.ndarray, h: np.ndarray,
            d: np.ndarray) -> np.ndarray:
    """The gap's minimum on the great circle n·d = 0: for d = b − a where max(g_a, g_b) has
    its ridge (g_a − g_b = n·(b − a)), for d = z where h_C has its own (the |n_z| term); a
    dense grid of angles, then a zooming one."""
    N = len(a)
    length = np.linalg.norm(d, axis=1, keepdims=True)
    u = np.where(length > 1e-12, d / np.maximum(length, 1e-300), [[0.0, 0.0, 1.0]])
    helper = np.where(np.abs(u[:, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]])
    e1 = np.cross(helper, u)
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    e2 = np.cross(u, e1)

    def gaps(theta: np.ndarray) -> np.ndarray:
        n = (np.cos(theta)[..., None] * e1[:, None] + np.sin(theta)[..., None] * e2[:, None])
        return _gap(n, a, b, R, h)

    theta = np.broadcast_to(np.linspace(0.0, 2 * np.pi, 20000, endpoint=False), (N, 20000))
    best = theta[np.arange(N), np.argmin(gaps(theta), axis=1)]
    step = np.full(N, 2 * np.pi / 20000)
    offsets = np.linspace(-1.0, 1.0, 21)
    for _ in range(40):
        tt = best[:, None] + step[:, None] * offsets[None]
        best = tt[np.arange(N), np.argmin(gaps(tt), axis=1)]
        step *= 0.25
    return gaps(best[:, None])[:, 0]
