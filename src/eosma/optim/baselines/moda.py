"""MODA: the multi-objective dragonfly algorithm of Mirjalili (2016), with the paper's Table 4
inertia weight w from 0.9 to 0.7.

Mirjalili S. "Dragonfly algorithm: a new meta-heuristic optimization technique for solving
single-objective, discrete, and multi-objective problems", Neural Computing and Applications
27, 1053-1073 (2016), Section 2.4 (MODA), Eq. 3.1-3.10:

* separation, alignment A = Σ_j ΔX_j / n, cohesion C = Σ_j X_j / n − X, food F = X⁺ − X,
  enemy E = X⁻ + X (Eq. 3.1-3.5, E with the paper's plus sign), over the n neighbours X_j of
  X. Separation is S = Σ_j (X − X_j), away from the neighbours, as ``MODA.m`` computes it
  (``S=S+(Neighbours_X(:,k)-X(:,i)); S=-S``); the printed Eq. 3.1, −Σ_j (X − X_j), has the
  opposite sign, which would pull towards the neighbours like cohesion;
* ΔX ← s·S + a·A + c·C + f·F + e·E + w·ΔX, X ← X + ΔX (Eq. 3.6-3.7); with no neighbours a Lévy
  flight X ← X + Lévy(d)·X, Lévy = 0.01·u·σ/|v|^(1/β), β = 3/2 (Eq. 3.8-3.10);
* food: an archive member drawn by roulette on 1/rank (least crowded), enemy by roulette on
  rank (most crowded), once per iteration; ranks = members within (max − min)/20 in every
  objective (``RankingProcess.m``); archive by :func:`eosma.optim.pareto.archive_update`.

Where the paper is short this follows the author's ``MODA.m``:

* neighbours of X_i: the X_j with |X_i − X_j| ≤ r in *every* coordinate and ≠ 0 in every
  coordinate, r = (ub − lb)/4 + 2·(ub − lb)·t/T; S, A, C use the neighbours only when there are
  more than one (with one or none: S = 0, A = ΔX_i, C = 0);
* food within r in every coordinate: the full Eq. 3.6 step; otherwise, with more than one
  neighbour, ΔX ← w·ΔX + r1·A + r2·C + r3·S (r per coordinate, no s, a, c weights, no food or
  enemy), and with at most one a Lévy flight and ΔX ← 0. The enemy term counts only when the
  enemy lies within r in every coordinate (else E = 0);
* weights: c' = 0.1 − 0.2·t/T cut at 0, s = a = c = e = c' (divided by t once t ≥ 3T/4),
  f = 2·rand, t = 1 … T;
* the dragonflies move one after another, each seeing the already-moved earlier ones
  (in-place update as in the code), each clipped to the bounds right after its move;
  ΔX clipped to ±V_max with V_max = (ub − lb)/10 per coordinate (the code uses the first
  coordinate's range for all, the same when all ranges are equal); ΔX starts uniform in
  [lb, ub] (``DeltaX=initialization(N,dim,ub,lb)``);
* w decreases linearly, w = w_max − t·(w_max − w_min)/T. Table 4's 0.9–0.7 is the default; the
  author's ``MODA.m`` goes from 0.9 to 0.2 (``w_min = 0.2``);
* congestion counts members at distance ≤ the radius (the code: strictly less), so no rank is
  0; identical objective vectors are kept once (the code drops both copies).

Evaluations: N per iteration at its start, no evaluation before the loop, the last move not
evaluated (as ``MODA.m``).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.ops import (
    archive_buffers,
    evaluate_multi_budget,
    levy_flight,
    uniform_population,
)
from eosma.optim.pareto import archive_stop, archive_update, roulette, select_leader
from eosma.optim.rng import rand

RANK_DIVISOR = 20.0  # RankingProcess.m: r = (max - min) / 20


@njit(cache=True, inner=True)
def dragonfly_move(rng, X, DX, i, food, enemy, r, vmax, lb, ub, w, s, a, c, f, e):
    """Move dragonfly i in place (``MODA.m``'s loop body); returns its neighbour count."""
    N, D = X.shape
    S = np.zeros(D)
    A = np.zeros(D)
    C = np.zeros(D)
    nn = 0
    for k in range(N):
        inside = True
        for j in range(D):
            dist = abs(X[i, j] - X[k, j])
            if dist > r[j] or dist == 0.0:
                inside = False
                break
        if inside:
            nn += 1
            for j in range(D):
                S[j] += X[k, j] - X[i, j]
                A[j] += DX[k, j]
                C[j] += X[k, j]
    for j in range(D):
        if nn > 1:
            S[j] = -S[j]
            A[j] = A[j] / nn
            C[j] = C[j] / nn - X[i, j]
        else:
            S[j] = 0.0
            A[j] = DX[i, j]
            C[j] = 0.0
    food_near = True
    enemy_near = True
    for j in range(D):
        if abs(X[i, j] - food[j]) > r[j]:
            food_near = False
        if abs(X[i, j] - enemy[j]) > r[j]:
            enemy_near = False
    if not food_near and nn <= 1:
        step = levy_flight(rng, D, 1.5)
        for j in range(D):
            X[i, j] = X[i, j] + 0.01 * step[j] * X[i, j]
            DX[i, j] = 0.0
    else:
        for j in range(D):
            if food_near:
                Fj = food[j] - X[i, j]
                Ej = enemy[j] + X[i, j] if enemy_near else 0.0
                v = s * S[j] + a * A[j] + c * C[j] + f * Fj + e * Ej + w * DX[i, j]
            else:
                v = w * DX[i, j] + rand(rng) * A[j] + rand(rng) * C[j] + rand(rng) * S[j]
            v = min(max(v, -vmax[j]), vmax[j])
            DX[i, j] = v
            X[i, j] += v
    for j in range(D):
        X[i, j] = min(max(X[i, j], lb[j]), ub[j])
    return nn


@njit(cache=True, inner=True)
def swarm_weights(t, T, w_max, w_min):
    """Inertia w and the common weight s = a = c = e of iteration t (``MODA.m``)."""
    w = w_max - t * ((w_max - w_min) / T)
    my_c = max(0.1 - t * (0.1 / (T / 2.0)), 0.0)
    return w, (my_c if t < 3.0 * T / 4.0 else my_c / t)


@njit(cache=True)
def moda_kernel(problem, lb, ub, X, max_iter, max_nfev, capacity, rng, params):
    w_max, w_min = params[0], params[1]
    N, D = X.shape
    M = problem[1]
    X = X.copy()
    DX = uniform_population(rng, lb, ub, N)
    F = np.empty((N, M))
    AX, AF = archive_buffers(capacity, N, D, M)
    ranks = np.zeros(capacity + N, dtype=np.int64)
    r = np.empty(D)
    vmax = np.empty(D)
    for j in range(D):
        vmax[j] = (ub[j] - lb[j]) / 10.0
    count = np.int64(0)  # not a literal 0: numba would compile the archive update for it too
    nfev = 0
    nit = 0
    for t in range(1, max_iter + 1):
        for j in range(D):
            r[j] = (ub[j] - lb[j]) / 4.0 + (ub[j] - lb[j]) * (t / max_iter) * 2.0
        w, wc = swarm_weights(t, max_iter, w_max, w_min)
        f = 2.0 * rand(rng)
        nfev += evaluate_multi_budget(problem, X, F, nfev, max_nfev)
        count = archive_update(AX, AF, count, X, F, capacity, rng, ranks, RANK_DIVISOR)
        nit = t
        if archive_stop(nfev, max_nfev, count):
            break
        food = AX[select_leader(count, ranks, rng)].copy()
        enemy = AX[roulette(ranks[:count].astype(np.float64), count, rng)].copy()
        for i in range(N):
            dragonfly_move(rng, X, DX, i, food, enemy, r, vmax, lb, ub, w, wc, wc, wc, f, wc)
    return AX[:count].copy(), AF[:count].copy(), nfev, nit


MODA = AlgorithmSpec(
    name="MODA",
    kernel=moda_kernel,
    domains={"w_max": Param(0.9, 0, 2), "w_min": Param(0.7, 0, 2)},
    pop_size=100,
    max_iter=1000,
    citation="Mirjalili (2016), Neural Comput. Appl. 27:1053-1073, Eq. 3.1-3.10 (MODA); "
             "code: Mirjalili, MODA.m v1.0",
    multiobjective=True,
    min_pop_size=2,
)
