"""Signed distances from a segment to the core of each obstacle kind, in the obstacle's frame.

A robot shape is the segment ``a``–``b`` (a point for a sphere) swept by a ball; an obstacle is
a core (a point, a z-segment, a box, a z-cylinder, the half-space z ≤ 0) swept by its own
radius (sphere and capsule; 0 otherwise). For convex sets the signed distance of two swept
shapes is the core-to-core signed distance less both radii, inside as outside, so each function
below returns the signed distance of the segment to a core: ``(d, nx, ny, nz, t)``, with ``n``
the unit direction in which moving the segment raises ``d`` fastest and ``t`` the witness point
``a + t (b − a)`` on the segment (its velocity gives d's derivative). Under penetration ``d``
is minus the penetration depth (the shortest translation that separates), from the support
functions: depth = min over unit n of h_core(n) − min(n·a, n·b).
"""

from __future__ import annotations

import math

from eosma._jit import njit

SPHERE, CAPSULE, BOX, CYLINDER, HALFSPACE = 0, 1, 2, 3, 4
_TINY = 1e-24  # a squared length below this is a point


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _clamp01(x: float) -> float:
    return 0.0 if x < 0.0 else (1.0 if x > 1.0 else x)


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def segment_segment(a0, a1, a2, b0, b1, b2, c0, c1, c2, e0, e1, e2):
    """Closest parameters (s, t) of segments a→b and c→e (Ericson §5.1.9), then one pass of
    exact coordinate descent (each step the exact minimiser in one parameter)."""
    d10, d11, d12 = b0 - a0, b1 - a1, b2 - a2
    d20, d21, d22 = e0 - c0, e1 - c1, e2 - c2
    r0, r1, r2 = a0 - c0, a1 - c1, a2 - c2
    A = d10 * d10 + d11 * d11 + d12 * d12
    E = d20 * d20 + d21 * d21 + d22 * d22
    F = d20 * r0 + d21 * r1 + d22 * r2
    if A <= _TINY and E <= _TINY:
        return 0.0, 0.0
    if A <= _TINY:
        return 0.0, _clamp01(F / E)
    C = d10 * r0 + d11 * r1 + d12 * r2
    if E <= _TINY:
        return _clamp01(-C / A), 0.0
    B = d10 * d20 + d11 * d21 + d12 * d22
    den = A * E - B * B
    s = _clamp01((B * F - C * E) / den) if den > 0.0 else 0.0
    t = (B * s + F) / E
    if t < 0.0:
        t = 0.0
        s = _clamp01(-C / A)
    elif t > 1.0:
        t = 1.0
        s = _clamp01((B - C) / A)
    s = _clamp01((B * t - C) / A)
    t = _clamp01((B * s + F) / E)
    return s, t


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _unit_or(x, y, z, ox, oy, oz):
    n = math.sqrt(x * x + y * y + z * z)
    if n > 0.0:
        return x / n, y / n, z / n
    return ox, oy, oz


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def to_segment(a0, a1, a2, b0, b1, b2, h):
    """The segment a–b to the z-segment (0, 0, ±h) (h = 0: the origin)."""
    s, t = segment_segment(a0, a1, a2, b0, b1, b2, 0.0, 0.0, -h, 0.0, 0.0, h)
    px, py, pz = a0 + s * (b0 - a0), a1 + s * (b1 - a1), a2 + s * (b2 - a2)
    dx, dy, dz = px, py, pz - (2.0 * t - 1.0) * h
    d = math.sqrt(dx * dx + dy * dy + dz * dz)
    ox, oy, oz = _unit_or(b1 - a1, a0 - b0, 0.0, 1.0, 0.0, 0.0)  # (b − a) × z: any normal
    nx, ny, nz = _unit_or(dx, dy, dz, ox, oy, oz)
    return d, nx, ny, nz, s


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def _box_gap2(x, y, z, e0, e1, e2):
    gx = max(abs(x) - e0, 0.0)
    gy = max(abs(y) - e1, 0.0)
    gz = max(abs(z) - e2, 0.0)
    return gx * gx + gy * gy + gz * gz


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def _piece(t, a0, a1, a2, d0, d1, d2, e0, e1, e2):
    """The quadratic piece of the squared gap at t: f' = 2·qa·t + qb there, and a code of
    which side of each slab the point lies (equal codes: the same piece)."""
    qa, qb, code = 0.0, 0.0, 0
    for k in range(3):
        dk = (d0, d1, d2)[k]
        ak = (a0, a1, a2)[k]
        ek = (e0, e1, e2)[k]
        x = ak + t * dk
        code *= 3
        if x > ek:
            qa += dk * dk
            qb += 2.0 * dk * (ak - ek)
            code += 2
        elif x < -ek:
            qa += dk * dk
            qb += 2.0 * dk * (ak + ek)
            code += 1
    return qa, qb, code


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def _box_root(a0, a1, a2, d0, d1, d2, e0, e1, e2):
    """The minimiser over [0, 1] of the convex piecewise-quadratic squared gap: Newton steps
    (each the exact minimiser of the piece it was taken from) inside a bracket on the
    derivative, else bisection; exact once a step lands in the piece it was taken from."""
    qa, qb, prev = _piece(0.0, a0, a1, a2, d0, d1, d2, e0, e1, e2)
    if qb >= 0.0:
        return 0.0
    qa1, qb1, _ = _piece(1.0, a0, a1, a2, d0, d1, d2, e0, e1, e2)
    if 2.0 * qa1 + qb1 <= 0.0:
        return 1.0
    lo, hi = 0.0, 1.0
    t = -qb / (2.0 * qa) if qa > 0.0 else 0.5  # the first piece's own minimiser
    if not lo < t < hi:
        t, prev = 0.5, -1
    for _ in range(64):
        qa, qb, code = _piece(t, a0, a1, a2, d0, d1, d2, e0, e1, e2)
        if code == prev:  # t minimises the piece it lies in: the minimum
            return t
        g = 2.0 * qa * t + qb
        if g == 0.0:
            return t
        if g < 0.0:
            lo = t
        else:
            hi = t
        if hi - lo <= 4e-16:
            return t
        tn = -qb / (2.0 * qa) if qa > 0.0 else -1.0
        if lo < tn < hi:  # a piece's minimiser at the bracket's end is a kink: bisect
            t, prev = tn, code
        else:
            t, prev = 0.5 * (lo + hi), -1
    return t


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def _support_gap(nx, ny, nz, hc, a0, a1, a2, b0, b1, b2):
    """h_core(n) − min(n·a, n·b), and the witness t (0, 1, or ½ on a tie)."""
    na = nx * a0 + ny * a1 + nz * a2
    nb = nx * b0 + ny * b1 + nz * b2
    if na < nb:
        return hc - na, 0.0
    if nb < na:
        return hc - nb, 1.0
    return hc - na, 0.5


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def to_box(a0, a1, a2, b0, b1, b2, e0, e1, e2):
    """The segment to the box of half-sizes e: apart (slab clipping says so), the exact minimum
    of the convex piecewise-quadratic squared gap (:func:`_box_root`); meeting it, the depth
    over the normals of the zonotope box ⊕ segment (3 faces, 3 edge crossings, both signs)."""
    d0, d1, d2 = b0 - a0, b1 - a1, b2 - a2
    if _clips_box(a0, a1, a2, d0, d1, d2, e0, e1, e2):
        return _box_depth(a0, a1, a2, b0, b1, b2, e0, e1, e2)
    tb = _box_root(a0, a1, a2, d0, d1, d2, e0, e1, e2)
    best = _box_gap2(a0 + tb * d0, a1 + tb * d1, a2 + tb * d2, e0, e1, e2)
    if best > 0.0:
        x, y, z = a0 + tb * d0, a1 + tb * d1, a2 + tb * d2
        gx = x - min(max(x, -e0), e0)
        gy = y - min(max(y, -e1), e1)
        gz = z - min(max(z, -e2), e2)
        g = math.sqrt(gx * gx + gy * gy + gz * gz)
        return g, gx / g, gy / g, gz / g, tb
    return _box_depth(a0, a1, a2, b0, b1, b2, e0, e1, e2)


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def clip_slab(a, d, e, lo, hi):
    """The part of [lo, hi] where a + t·d lies in the slab |x| ≤ e: (meets, lo, hi)."""
    if d == 0.0:
        return not abs(a) > e, lo, hi  # (NaN meets, as the tests' comparisons had it)
    t1, t2 = (-e - a) / d, (e - a) / d
    if t1 > t2:
        t1, t2 = t2, t1
    lo, hi = max(lo, t1), min(hi, t2)
    return not lo > hi, lo, hi


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def _clips_box(a0, a1, a2, d0, d1, d2, e0, e1, e2):
    """Whether a + t·d, t in [0, 1], meets the box (slab clipping)."""
    lo, hi = 0.0, 1.0
    for k in range(3):
        meets, lo, hi = clip_slab((a0, a1, a2)[k], (d0, d1, d2)[k], (e0, e1, e2)[k], lo, hi)
        if not meets:
            return False
    return True


@njit(cache=True, nogil=True, error_model="numpy", inner=True)
def _box_depth(a0, a1, a2, b0, b1, b2, e0, e1, e2):
    """Minus the depth of a segment that meets the box, its normal and witness."""
    d0, d1, d2 = b0 - a0, b1 - a1, b2 - a2
    depth, bn0, bn1, bn2, bt = math.inf, 0.0, 0.0, 0.0, 0.0
    for c in range(6):
        if c < 3:
            n0, n1, n2 = 1.0 if c == 0 else 0.0, 1.0 if c == 1 else 0.0, 1.0 if c == 2 else 0.0
        else:  # axis × d
            k = c - 3
            n0, n1, n2 = (0.0, -d2, d1) if k == 0 else ((d2, 0.0, -d0) if k == 1 else
                                                         (-d1, d0, 0.0))
            nn = math.sqrt(n0 * n0 + n1 * n1 + n2 * n2)
            if nn <= 1e-300:
                continue
            n0, n1, n2 = n0 / nn, n1 / nn, n2 / nn
        hc = e0 * abs(n0) + e1 * abs(n1) + e2 * abs(n2)
        for sgn in (1.0, -1.0):
            g, t = _support_gap(sgn * n0, sgn * n1, sgn * n2, hc, a0, a1, a2, b0, b1, b2)
            if g < depth:
                depth, bn0, bn1, bn2, bt = g, sgn * n0, sgn * n1, sgn * n2, t
    return -depth, bn0, bn1, bn2, bt
