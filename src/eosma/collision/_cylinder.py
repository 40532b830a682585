"""Signed distance of a segment to the cylinder of radius R and half-height h along z, and the
dispatcher over every obstacle kind (see :mod:`eosma.collision._primitives`).

Outside: the squared distance to a convex set is convex along the segment, so its derivative
``φ(t) = (s(t) − P(s(t)))·(b − a)`` (P: the projection onto the cylinder) is non-decreasing;
Newton steps safeguarded by Illinois regula falsi on a bracket find its root until the squared
distance can be off by 1e-26 m² at most, so the distance is exact to rounding. Inside: the
depth is the smallest support gap
over the cylinder's face normals (±z, radial at either end) and the great circle of normals
perpendicular to the segment (sampled, then golden-section refined), the normals that can
minimise the support function of cylinder ⊕ segment.
"""

from __future__ import annotations

import math

from eosma._jit import njit
from eosma.collision._primitives import (
    BOX,
    CAPSULE,
    CYLINDER,
    SPHERE,
    _support_gap,
    _unit_or,
    clip_slab,
    segment_segment,
    to_box,
    to_segment,
)

_CIRCLE = 24  # samples of the great circle of normals ⊥ the segment
_REFINE = 40  # golden-section steps: the bracket shrinks to 1e-9 rad, the value's error ~θ²
_GOLD = 0.6180339887498949


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def _point(x, y, z, R, h):
    """Signed distance of a point, the unit normal, and φ's two parts (gap vector, slope)."""
    rho = math.sqrt(x * x + y * y)
    dr = rho - R
    sz = 1.0 if z >= 0.0 else -1.0
    dz = abs(z) - h
    rx, ry = (x / rho, y / rho) if rho > 0.0 else (1.0, 0.0)
    if dr <= 0.0 and dz <= 0.0:
        if dr > dz:
            return dr, rx, ry, 0.0
        return dz, 0.0, 0.0, sz
    if dr > 0.0 and dz > 0.0:
        g = math.sqrt(dr * dr + dz * dz)
        return g, dr / g * rx, dr / g * ry, dz / g * sz
    if dr > 0.0:
        return dr, rx, ry, 0.0
    return dz, 0.0, 0.0, sz


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def _phi(t, a0, a1, a2, d0, d1, d2, R, h):
    """φ(t) and φ'(t) (zero inside)."""
    x, y, z = a0 + t * d0, a1 + t * d1, a2 + t * d2
    rho = math.sqrt(x * x + y * y)
    f, fp = 0.0, 0.0
    if rho > R:
        w = 1.0 - R / rho
        xd = x * d0 + y * d1
        f += w * xd
        fp += w * (d0 * d0 + d1 * d1) + R / (rho * rho * rho) * xd * xd
    if abs(z) > h:
        f += (z - (h if z > 0.0 else -h)) * d2
        fp += d2 * d2
    return f, fp


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def _circle_gap(theta, e0, e1, e2, f0, f1, f2, R, h, a0, a1, a2, b0, b1, b2):
    c, s = math.cos(theta), math.sin(theta)
    n0, n1, n2 = c * e0 + s * f0, c * e1 + s * f1, c * e2 + s * f2
    hc = h * abs(n2) + R * math.sqrt(n0 * n0 + n1 * n1)
    g, t = _support_gap(n0, n1, n2, hc, a0, a1, a2, b0, b1, b2)
    return g, n0, n1, n2, t


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def _depth(a0, a1, a2, b0, b1, b2, R, h):
    """Penetration depth of the segment in the cylinder, its normal and witness."""
    best, bn0, bn1, bn2, bt = math.inf, 0.0, 0.0, 0.0, 0.0
    for c in range(4):
        if c < 2:
            n0, n1, n2, hc = 0.0, 0.0, 1.0 - 2.0 * c, h
        else:
            px, py = (a0, a1) if c == 2 else (b0, b1)
            rho = math.sqrt(px * px + py * py)
            if rho == 0.0:
                continue
            n0, n1, n2, hc = px / rho, py / rho, 0.0, R
        g, t = _support_gap(n0, n1, n2, hc, a0, a1, a2, b0, b1, b2)
        if g < best:
            best, bn0, bn1, bn2, bt = g, n0, n1, n2, t
    d0, d1, d2 = b0 - a0, b1 - a1, b2 - a2
    dd = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
    if dd * dd <= 1e-24:
        return -best, bn0, bn1, bn2, bt
    u0, u1, u2 = d0 / dd, d1 / dd, d2 / dd
    e0, e1, e2 = _unit_or(-u1, u0, 0.0, 0.0, 0.0, 0.0)  # z × u, horizontal
    if e0 == 0.0 and e1 == 0.0:
        e0, e1, e2 = 1.0, 0.0, 0.0  # u along z: any normal of the plane
    f0, f1, f2 = u1 * e2 - u2 * e1, u2 * e0 - u0 * e2, u0 * e1 - u1 * e0
    step = 2.0 * math.pi / _CIRCLE
    k_best, g_best = 0, math.inf
    for k in range(_CIRCLE):
        g = _circle_gap(k * step, e0, e1, e2, f0, f1, f2, R, h, a0, a1, a2, b0, b1, b2)[0]
        if g < g_best:
            k_best, g_best = k, g
    lo, hi = (k_best - 1) * step, (k_best + 1) * step
    x1, x2 = hi - _GOLD * (hi - lo), lo + _GOLD * (hi - lo)
    g1 = _circle_gap(x1, e0, e1, e2, f0, f1, f2, R, h, a0, a1, a2, b0, b1, b2)[0]
    g2 = _circle_gap(x2, e0, e1, e2, f0, f1, f2, R, h, a0, a1, a2, b0, b1, b2)[0]
    for _ in range(_REFINE):
        if g1 <= g2:
            hi, x2, g2 = x2, x1, g1
            x1 = hi - _GOLD * (hi - lo)
            g1 = _circle_gap(x1, e0, e1, e2, f0, f1, f2, R, h, a0, a1, a2, b0, b1, b2)[0]
        else:
            lo, x1, g1 = x1, x2, g2
            x2 = lo + _GOLD * (hi - lo)
            g2 = _circle_gap(x2, e0, e1, e2, f0, f1, f2, R, h, a0, a1, a2, b0, b1, b2)[0]
    for theta in (0.0, math.pi, x1 if g1 <= g2 else x2):  # the kinks (n ⊥ z), the refined
        g, n0, n1, n2, t = _circle_gap(theta, e0, e1, e2, f0, f1, f2, R, h,
                                       a0, a1, a2, b0, b1, b2)
        if g < best:
            best, bn0, bn1, bn2, bt = g, n0, n1, n2, t
    return -best, bn0, bn1, bn2, bt


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def _meets(a0, a1, a2, d0, d1, d2, R, h):
    """Whether a + t·d, t in [0, 1], meets the cylinder: the slab |z| ≤ h clips t, then the
    quadratic ρ(t)² ≤ R² is tested on that interval (at its minimiser, clamped)."""
    meets, lo, hi = clip_slab(a2, d2, h, 0.0, 1.0)
    if not meets:
        return False
    qa = d0 * d0 + d1 * d1
    t = lo if qa == 0.0 else min(max(-(a0 * d0 + a1 * d1) / qa, lo), hi)
    x, y = a0 + t * d0, a1 + t * d1
    return x * x + y * y <= R * R


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def _root(f0, f1, a0, a1, a2, d0, d1, d2, R, h):
    """The root of φ on [0, 1] (φ(0) < 0 < φ(1)), from the segment's point nearest the axis:
    Newton steps inside the bracket, else Illinois regula falsi; done when the squared
    distance can be off by 1e-26 m² at most (|φ|·bracket), or the bracket is a few ulps
    wide."""
    lo, hi, flo, fhi = 0.0, 1.0, f0, f1
    t = segment_segment(a0, a1, a2, a0 + d0, a1 + d1, a2 + d2, 0.0, 0.0, -h, 0.0, 0.0, h)[0]
    if not 0.0 < t < 1.0:
        t = -f0 / (f1 - f0)
    side = 0
    for _ in range(100):
        f, fp = _phi(t, a0, a1, a2, d0, d1, d2, R, h)
        if f == 0.0:
            break
        if f < 0.0:
            lo, flo = t, f
            if side == -1:
                fhi *= 0.5
            side = -1
        else:
            hi, fhi = t, f
            if side == 1:
                flo *= 0.5
            side = 1
        if abs(f) * (hi - lo) <= 1e-26 or hi - lo <= 4e-16:
            break
        tn = t - f / fp if fp > 0.0 else -1.0
        if not lo < tn < hi:
            tn = (lo * fhi - hi * flo) / (fhi - flo)
            if not lo < tn < hi:
                tn = 0.5 * (lo + hi)
        if tn == t:
            break
        t = tn
    return t


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def to_cylinder(a0, a1, a2, b0, b1, b2, R, h):
    """The segment to the cylinder (see the module text)."""
    d0, d1, d2 = b0 - a0, b1 - a1, b2 - a2
    if _meets(a0, a1, a2, d0, d1, d2, R, h):
        return _depth(a0, a1, a2, b0, b1, b2, R, h)
    f0 = _phi(0.0, a0, a1, a2, d0, d1, d2, R, h)[0]
    f1 = _phi(1.0, a0, a1, a2, d0, d1, d2, R, h)[0]
    if f0 >= 0.0:
        t = 0.0
    elif f1 <= 0.0:
        t = 1.0
    else:
        t = _root(f0, f1, a0, a1, a2, d0, d1, d2, R, h)
    d, n0, n1, n2 = _point(a0 + t * d0, a1 + t * d1, a2 + t * d2, R, h)
    if d > 0.0:
        return d, n0, n1, n2, t
    return _depth(a0, a1, a2, b0, b1, b2, R, h)


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def core_distance(kind, a0, a1, a2, b0, b1, b2, s0, s1, s2):
    """Signed distance of the segment to the obstacle of ``kind`` and sizes ``s`` (its radius
    included for spheres and capsules), in the obstacle's frame: (d, nx, ny, nz, t)."""
    if kind == SPHERE or kind == CAPSULE:
        d, n0, n1, n2, t = to_segment(a0, a1, a2, b0, b1, b2, s1 if kind == CAPSULE else 0.0)
        return d - s0, n0, n1, n2, t
    if kind == BOX:
        return to_box(a0, a1, a2, b0, b1, b2, s0, s1, s2)
    if kind == CYLINDER:
        return to_cylinder(a0, a1, a2, b0, b1, b2, s0, s1)
    if a2 < b2:  # HALFSPACE: z ≤ 0
        return a2, 0.0, 0.0, 1.0, 0.0
    if b2 < a2:
        return b2, 0.0, 0.0, 1.0, 1.0
    return a2, 0.0, 0.0, 1.0, 0.5
