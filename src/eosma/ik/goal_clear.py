"""The active set of :class:`~eosma.goals.Clearance` in the local phase: a Levenberg–Marquardt
step dq₀ = H⁻¹·J_fᵀ·e (H = J_fᵀJ_f + λ²I over the free joints, :mod:`eosma.ik.goal_lm`) is
moved onto the linearised distance rows it would break, d_p + ∇d_p·dq ≥ t_p (the rows of the
pairs within margin + BAND; t_p = t = margin + BAND/2 for a pair at least t apart, else
t_p = d_p + (t − d_p)/(1 + λ): a violated pair is moved part of the way, less as λ grows, so
that a rejected trial shortens the correction as it shortens the LM step), the most broken
row joining the active set A each round: dq = dq₀ + H⁻¹G_Aᵀ·(G_A·H⁻¹·G_Aᵀ)⁻¹·(t_A − d_A −
G_A·dq₀), the step of least H-weighted change that meets A's rows as equalities (so that it
still lowers the LM model of the pose rows most). The prototype
``benchmarks/proto_clearance_local.py`` measured the active set against an exact penalty and
rejection sampling: 96 %, 92 %, 59 % of Panda targets in a shelf scene, 8 starts each.

:func:`~eosma.ik.goal_lm.converge_goals` runs it only as a repair: the rows converge first
without distances, and only an exact start closer than the margin goes on with the active
set (``benchmarks/bench_clearance.py``, 100 targets per scene, Panda and iiwa 14 in cuRobo's
collision_table and collision_test and a shelf slot: the active set from the first step
succeeded on 99–100 % at medians of 0.35–14 ms a call; converging first, then repairing,
on 100 % at 0.28–0.56 ms).
"""

from __future__ import annotations

from eosma._jit import njit
from eosma.objectives.goals.linalg import cholesky, cholesky_solve

MAX_ACTIVE = 6  # rows in the active set at most (rounds of the projection)
_SLACK = 1e-12


@njit(cache=True, error_model="numpy", inline="always")
def _target(d, t, share):
    """t_p of a pair at distance d (the module text; ``share`` = 1/(1 + λ))."""
    return t if d >= t else d + share * (t - d)


@njit(cache=True, error_model="numpy", inner=True)
def project(dq, L, free, G, d, idx, count, t, share, Hg, M, y, act):
    """Move the LM step dq (in place) onto the rows of the ``count`` packed gradient rows G
    (pair ``idx[r]``, distance ``d[idx[r]]``) it breaks, as the module text says (``share``:
    1/(1 + λ)). ``L``: the
    Cholesky factor of H; Hg (MAX_ACTIVE, n), M (MAX_ACTIVE, MAX_ACTIVE), y (MAX_ACTIVE,),
    act (MAX_ACTIVE,) int64 are scratch. Returns the size of the active set."""
    n = dq.shape[0]
    dq0 = dq.copy()
    na = 0
    for _ in range(MAX_ACTIVE):
        worst = -1
        low = -_SLACK
        for r in range(count):
            s = d[idx[r]] - _target(d[idx[r]], t, share)
            for j in range(n):
                s += G[r, j] * dq[j]
            if s < low:
                low = s
                worst = r
        if worst < 0:
            break
        for a in range(na):
            if act[a] == worst:
                return na
        act[na] = worst
        for j in range(n):
            Hg[na, j] = G[worst, j] if free[j] else 0.0
        cholesky_solve(L, n, Hg[na])
        na += 1
        for a in range(na):  # M = G_A·H⁻¹·G_Aᵀ, y = t − d_A − G_A·dq₀
            ra = act[a]
            s = _target(d[idx[ra]], t, share) - d[idx[ra]]
            for j in range(n):
                s -= G[ra, j] * dq0[j]
            y[a] = s
            for b in range(na):
                s = 0.0
                for j in range(n):
                    s += G[ra, j] * Hg[b, j]
                M[a, b] = s
        top = 0.0
        for a in range(na):
            top = max(top, M[a, a])
        for a in range(na):
            M[a, a] += 1e-12 * top + 1e-300
        if not cholesky(M, na):
            break
        cholesky_solve(M, na, y)
        for j in range(n):
            s = dq0[j]
            for a in range(na):
                s += y[a] * Hg[a, j]
            dq[j] = s
    return na
