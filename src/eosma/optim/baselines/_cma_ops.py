"""Compiled pieces of CMA-ES (:mod:`eosma.optim.baselines.cmaes`): Table 1's strategy
parameters of Hansen's tutorial, pycma's box transformation and the termination tests of
Auger & Hansen (2005).

Hansen N. "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772 (2016), Table 1 and
Appendix B; pycma 4.x ``cma.transformations.BoxConstraintsLinQuadTransformation``.
"""

from __future__ import annotations

import math

import numpy as np

from eosma._jit import njit

MARGIN = 0.05  # pycma's margin width max(1, |b|)/20 for the bounds 0 and 1 (margin_width2)
TOL_FUN = 1e-12  # Auger & Hansen (2005): TolFun
TOL_X = 1e-12  # TolX = 1e-12·σ0
MAX_CONDITION = 1e14  # conditioncov


@njit(cache=True, inner=True)
def strategy(lam, n):
    """Table 1 of the tutorial for λ offspring in n dimensions.

    Returns (w, μ, μ_eff, c_σ, d_σ, c_c, c_1, c_μ): w'_i = ln((λ+1)/2) − ln i; the positive
    weights sum to one, the negative ones (active CMA) to −min(α_μ⁻, α_μeff⁻, α_posdef⁻) with
    α_μ⁻ = 1 + c_1/c_μ, α_μeff⁻ = 1 + 2μ_eff⁻/(μ_eff + 2), α_posdef⁻ = (1 − c_1 − c_μ)/(n c_μ);
    c_σ = (μ_eff + 2)/(n + μ_eff + 5), d_σ = 1 + 2 max(0, √((μ_eff − 1)/(n + 1)) − 1) + c_σ,
    c_c = (4 + μ_eff/n)/(n + 4 + 2μ_eff/n), c_1 = 2/((n + 1.3)² + μ_eff),
    c_μ = min(1 − c_1, 2(μ_eff − 2 + 1/μ_eff)/((n + 2)² + μ_eff)) (α_cov = 2).
    """
    mu = lam // 2
    w = np.empty(lam)
    pos = pos2 = neg = neg2 = 0.0
    for i in range(lam):
        v = math.log((lam + 1) / 2.0) - math.log(i + 1.0)
        w[i] = v
        if v > 0.0:
            pos += v
            pos2 += v * v
        elif v < 0.0:
            neg -= v
            neg2 += v * v
    mueff = pos * pos / pos2
    mueff_neg = neg * neg / neg2 if neg2 > 0.0 else 0.0
    cs = (mueff + 2.0) / (n + mueff + 5.0)
    ds = 1.0 + 2.0 * max(0.0, math.sqrt((mueff - 1.0) / (n + 1.0)) - 1.0) + cs
    cc = (4.0 + mueff / n) / (n + 4.0 + 2.0 * mueff / n)
    c1 = 2.0 / ((n + 1.3) ** 2 + mueff)
    cmu = min(1.0 - c1, 2.0 * (mueff - 2.0 + 1.0 / mueff) / ((n + 2.0) ** 2 + mueff))
    neg_sum = min(1.0 + c1 / cmu, 1.0 + 2.0 * mueff_neg / (mueff + 2.0),
                  (1.0 - c1 - cmu) / (n * cmu))
    for i in range(lam):
        w[i] = w[i] / pos if w[i] >= 0.0 else neg_sum * w[i] / neg
    return w, mu, mueff, cs, ds, cc, c1, cmu


@njit(cache=True, inline="always")
def to_box(y):
    """pycma's ``BoxConstraintsLinQuadTransformation`` for the bounds [0, 1]: periodic (period
    2(1 + 2a)), the identity on [a, 1 − a] and quadratic within a of a bound, a = MARGIN."""
    a = MARGIN
    if y < -2.0 * a - 0.5 or y > 1.0 + 2.0 * a + 0.5:
        r = 2.0 * (1.0 + 2.0 * a)
        s = -2.0 * a - 0.5
        y -= r * math.floor((y - s) / r)
    if y > 1.0 + a:
        y -= 2.0 * (y - 1.0 - a)
    if y < -a:
        y += 2.0 * (-a - y)
    if y < a:
        y = (y + a) ** 2 / (4.0 * a)
    elif y > 1.0 - a:
        y = 1.0 - (y - 1.0 - a) ** 2 / (4.0 * a)
    return min(max(y, 0.0), 1.0)


@njit(cache=True, inline="always")
def from_box(z):
    """The inverse of :func:`to_box` on [−a, 1 + a] (pycma maps x0 into its genotype so)."""
    a = MARGIN
    if z < a:
        return -a + 2.0 * math.sqrt(a * max(z, 0.0))
    if z > 1.0 - a:
        return 1.0 + a - 2.0 * math.sqrt(a * max(1.0 - z, 0.0))
    return z


@njit(cache=True, inner=True)
def decompose(C, B, Dg):
    """C = B diag(Dg²) Bᵀ (symmetrised first). False when C is not finite or not positive
    definite: the run must stop or restart."""
    n = C.shape[0]
    for a in range(n):
        for b in range(a + 1, n):
            C[b, a] = C[a, b]
    for a in range(n):
        for b in range(n):
            if not np.isfinite(C[a, b]):
                return False
    vals, vecs = np.linalg.eigh(C)
    for j in range(n):
        if not vals[j] > 0.0:
            return False
        Dg[j] = math.sqrt(vals[j])
        for a in range(n):
            B[a, j] = vecs[a, j]
    return True


@njit(cache=True, inner=True)
def should_restart(g, hist, f, m, sigma, C, B, Dg, pc, sigma0):
    """The stopping rules of Auger & Hansen (2005), Sect. 2, after generation g (1-based) of a
    run; ``hist`` holds the best fitness of the last len(hist) generations (a ring).

    equalfunvals / TolFun: once the ring is full, the range of its values is 0, or the range
    of them and of this generation's ``f`` is below 1e-12; TolX: σ√C_jj and σ|p_c,j| below
    1e-12·σ0 for every j; noeffectaxis: m + 0.1σ·D_ii·b_i = m, i = g mod n;
    noeffectcoord: m_j + 0.2σ√C_jj = m_j for some j; conditioncov: cond(C) > 1e14.
    """
    n = m.shape[0]
    if not (np.isfinite(sigma) and sigma > 0.0):
        return True
    L = hist.shape[0]
    if g >= L:
        lo = hi = hist[0]
        for v in hist:
            lo = min(lo, v)
            hi = max(hi, v)
        if hi - lo == 0.0:
            return True
        for v in f:
            lo = min(lo, v)
            hi = max(hi, v)
        if hi - lo < TOL_FUN:
            return True
    small = True
    for j in range(n):
        if sigma * math.sqrt(C[j, j]) >= TOL_X * sigma0 or sigma * abs(pc[j]) >= TOL_X * sigma0:
            small = False
            break
    if small:
        return True
    i = g % n
    moved = False
    for j in range(n):
        if m[j] + 0.1 * sigma * Dg[i] * B[j, i] != m[j]:
            moved = True
            break
    if not moved:
        return True
    for j in range(n):
        if m[j] + 0.2 * sigma * math.sqrt(C[j, j]) == m[j]:
            return True
    lo = hi = Dg[0]
    for v in Dg:
        lo = min(lo, v)
        hi = max(hi, v)
    return (hi / lo) ** 2 > MAX_CONDITION
