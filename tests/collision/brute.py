"""Independent references for the distance tests (NumPy and SciPy, no eosma kernels)."""

from __future__ import annotations

import numpy as np
from scipy.optimize import lsq_linear


def segment_segment(a, b, c, e) -> float:
    """min |a + s(b − a) − c − t(e − c)| over the unit square, by bounded least squares."""
    A = np.column_stack([b - a, -(e - c)])
    res = lsq_linear(A, c - a, bounds=([0, 0], [1, 1]), method="bvls", tol=1e-15)
    return float(np.linalg.norm(A @ res.x - (c - a)))


def segment_box(a, b, half) -> float:
    """min |a + t(b − a) − x| over t in [0, 1] and x in the box, by bounded least squares."""
    A = np.column_stack([b - a, -np.eye(3)])
    res = lsq_linear(A, -a, bounds=(np.r_[0.0, -half], np.r_[1.0, half]), method="bvls",
                     tol=1e-15)
    return float(np.linalg.norm(A @ res.x + a))


def point_cylinder(p, R, h):
    dr = np.hypot(p[..., 0], p[..., 1]) - R
    dz = np.abs(p[..., 2]) - h
    out = np.hypot(np.maximum(dr, 0.0), np.maximum(dz, 0.0))
    return np.where((dr <= 0) & (dz <= 0), np.maximum(dr, dz), out)


def segment_cylinder(a, b, R, h) -> float:
    """min over t of the point–cylinder distance, by a dense grid and a zooming one."""
    t = np.linspace(0.0, 1.0, 4001)
    best = t[np.argmin(point_cylinder(a + t[:, None] * (b - a), R, h))]
    step = 1.0 / 4000
    for _ in range(40):
        tt = np.clip(best + step * np.linspace(-1, 1, 21), 0.0, 1.0)
        best = tt[np.argmin(point_cylinder(a + tt[:, None] * (b - a), R, h))]
        step *= 0.25
    return float(point_cylinder(a + best * (b - a), R, h))


def depth(a, b, support, n_dirs: int = 20000) -> float:
    """Penetration depth: min over unit n of support(n) − min(n·a, n·b), by a Fibonacci grid
    refined on the ridge circle n·(b − a) = 0 and around the best directions (an upper bound
    that converges to the depth; the tests allow for its last digits)."""
    k = np.arange(n_dirs) + 0.5
    phi = np.arccos(1 - 2 * k / n_dirs)
    theta = np.pi * (1 + 5 ** 0.5) * k
    n = np.stack([np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi), np.cos(phi)], 1)

    def gap(n):
        return support(n) - np.minimum(n @ a, n @ b)

    g = gap(n)
    best = float(g.min())
    for start in n[np.argsort(g)[:4]]:
        x, step = start, 0.02
        for _ in range(200):
            u = np.cross(x, [1.0, 0, 0] if abs(x[0]) < 0.9 else [0, 1.0, 0])
            u /= np.linalg.norm(u)
            v = np.cross(x, u)
            ang = np.linspace(0, 2 * np.pi, 16, endpoint=False)
            cand = x + step * (np.outer(np.cos(ang), u) + np.outer(np.sin(ang), v))
            cand /= np.linalg.norm(cand, axis=1, keepdims=True)
            gc = gap(cand)
            if gc.min() < gap(x[None])[0]:
                x = cand[np.argmin(gc)]
            else:
                step *= 0.5
        best = min(best, float(gap(x[None])[0]))
    d = b - a
    if np.linalg.norm(d) > 1e-12:
        u = d / np.linalg.norm(d)
        e1 = np.cross(u, [1.0, 0, 0] if abs(u[0]) < 0.9 else [0, 1.0, 0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(u, e1)
        th = np.linspace(0, 2 * np.pi, 20000, endpoint=False)
        for _ in range(30):
            cand = np.outer(np.cos(th), e1) + np.outer(np.sin(th), e2)
            gc = gap(cand)
            c = th[np.argmin(gc)]
            best = min(best, float(gc.min()))
            th = c + (th[1] - th[0]) * np.linspace(-2, 2, 41)
    return best
