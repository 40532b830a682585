"""Simulated binary crossover (SBX) and polynomial mutation, compiled, as in Deb's NSGA-II
reference code (nsga2-v1.1, files crossover.c and mutation.c), the variation operators of
NSGA-II (Deb et al. 2002) and of MOEA/D for continuous problems (Zhang & Li 2007).

SBX (Deb & Agrawal 1995, Complex Systems 9:115-148). For each variable, with probability 1/2
and when the parents differ by more than 1e-14, with y1 < y2 the parent values, u ~ U[0, 1)
and η = η_c:

    β = 1 + 2 (y1 − lb) / (y2 − y1)          (for the child below; 1 + 2 (ub − y2) / (y2 − y1)
    α = 2 − β^−(η+1)                          for the child above, with the same u)
    β_q = (u α)^(1/(η+1))                     if u ≤ 1/α
        = (1 / (2 − u α))^(1/(η+1))           otherwise
    c1 = ½ [(y1 + y2) − β_q (y2 − y1)],  c2 = ½ [(y1 + y2) + β_q (y2 − y1)]

then both are clipped to [lb, ub] and exchanged with probability 1/2. With unbounded variables
(β = ∞, α = 2) this is Deb & Agrawal's spread-factor distribution P(β) = ½(η+1)β^η for β ≤ 1
and ½(η+1)/β^(η+2) for β > 1, and c1 + c2 = y1 + y2 (children symmetric about the parents'
mean); the bounded form scales the distribution so that children stay inside the box. Otherwise
(probability 1 − p_c per pair, or the variable not chosen) the children copy the parents.

Polynomial mutation (Deb & Goyal 1996, Computer Science and Informatics 26:30-45), the bounded
form of the same code. Each variable mutates with probability p_m; with δ1 = (y − lb)/(ub − lb),
δ2 = (ub − y)/(ub − lb), u ~ U[0, 1) and η = η_m:

    δ_q = [2u + (1 − 2u)(1 − δ1)^(η+1)]^(1/(η+1)) − 1              if u ≤ ½
        = 1 − [2(1 − u) + 2(u − ½)(1 − δ2)^(η+1)]^(1/(η+1))       otherwise
    y' = y + δ_q (ub − lb), clipped to [lb, ub]

δ_q lies in [−δ1, δ2], so y' never leaves the box. A variable with lb = ub is not mutated.
"""

from __future__ import annotations

from eosma._jit import njit
from eosma.optim.rng import rand

_EPS = 1.0e-14  # Deb's code: parents closer than this are copied


@njit(cache=True, inner=True)
def _betaq(u, beta, eta):
    alpha = 2.0 - beta ** (-(eta + 1.0))
    if u <= 1.0 / alpha:
        return (u * alpha) ** (1.0 / (eta + 1.0))
    return (1.0 / (2.0 - u * alpha)) ** (1.0 / (eta + 1.0))


@njit(cache=True, inner=True)
def sbx(p1, p2, lb, ub, eta, pc, rng, c1, c2):
    """Write into c1, c2 the SBX children of parents p1, p2 (index η_c = ``eta``, applied to
    the pair with probability ``pc``)."""
    D = p1.shape[0]
    c1[:] = p1
    c2[:] = p2
    if not rand(rng) <= pc:
        return
    for j in range(D):
        if not rand(rng) <= 0.5:
            continue
        if abs(p1[j] - p2[j]) <= _EPS:
            continue
        y1 = min(p1[j], p2[j])
        y2 = max(p1[j], p2[j])
        yl = lb[j]
        yu = ub[j]
        u = rand(rng)
        bq = _betaq(u, 1.0 + 2.0 * (y1 - yl) / (y2 - y1), eta)
        a = 0.5 * ((y1 + y2) - bq * (y2 - y1))
        bq = _betaq(u, 1.0 + 2.0 * (yu - y2) / (y2 - y1), eta)
        b = 0.5 * ((y1 + y2) + bq * (y2 - y1))
        a = min(max(a, yl), yu)
        b = min(max(b, yl), yu)
        if rand(rng) <= 0.5:
            c1[j] = b
            c2[j] = a
        else:
            c1[j] = a
            c2[j] = b


@njit(cache=True, inner=True)
def polynomial_mutation(x, lb, ub, eta, pm, rng):
    """Mutate x in place: each variable with probability ``pm``, index η_m = ``eta``."""
    D = x.shape[0]
    mut_pow = 1.0 / (eta + 1.0)
    for j in range(D):
        if not rand(rng) <= pm:
            continue
        yl = lb[j]
        yu = ub[j]
        span = yu - yl
        if not span > 0.0:
            continue
        y = x[j]
        d1 = (y - yl) / span
        d2 = (yu - y) / span
        u = rand(rng)
        if u <= 0.5:
            xy = 1.0 - d1
            val = 2.0 * u + (1.0 - 2.0 * u) * xy ** (eta + 1.0)
            dq = val ** mut_pow - 1.0
        else:
            xy = 1.0 - d2
            val = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * xy ** (eta + 1.0)
            dq = 1.0 - val ** mut_pow
        y = y + dq * span
        x[j] = min(max(y, yl), yu)
