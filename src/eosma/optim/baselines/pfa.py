"""PFA: the pathfinder algorithm of Yapici and Cetinkaya (2019).

Yapici H., Cetinkaya N. "A new meta-heuristic optimizer: Pathfinder algorithm", Applied Soft
Computing 78, 545–568 (2019), numbered as J. Too's jPFA.m cites them: Eq. 2.3 (followers:
x_i + R1(x_j − x_i) + R2(x_p − x_i) + ε, R1 = α r1, R2 = β r2), Eq. 2.4 (pathfinder:
x_p + 2 r3 (x_p − x_p^{K−1}) + A), Eq. 2.5 (ε = (1 − K/K_max)·u1·D_ij, D_ij the distance of
members i and j), Eq. 2.6 (A = u2·e^{−2K/K_max}), α, β random in [1, 2] and u1, u2 in
[−1, 1], and the pseudo-code (pathfinder move and greedy acceptance, then the followers,
greedy selection, the pathfinder taken over by a better member). The algorithm has no tuned
parameter (Table 3 of Yin et al. 2022 lists none we can attribute to PFA; its garbled rows
"Scale factor a 2" and "Constant b 0.5" match neither PFA nor FPA).

The MATLAB code published with the paper was not available to us. The authors' later "PFA V2"
benchmark script (H. Yapici) departs from the paper's equations (ε = 0.05(1 − K/K_max)·u·
√(x_i,d² + x_j,d²), the neighbour taken from the unsorted memory, greedy selection across
sorted and unsorted rows, the pathfinder's move not clipped), so we implement the paper's
equations, and where the paper leaves a detail open we follow the structure of its
pseudo-code as the widely used re-implementation by J. Too (Wrapper-Feature-Selection-
Toolbox, jPFA.m) reads it:

* The initial population is evaluated before the loop (N evaluations, no iteration); the
  pathfinder is its best member. Each iteration evaluates the pathfinder's move (1 point) and
  the N − 1 followers: N evaluations per iteration.
* α, β are drawn once per iteration; r3, u2 (so A) per dimension; r1, r2, u1 per follower and
  dimension. K runs 1 … max_t, so ε vanishes at the last iteration.
* x_p^{K−1} is the pathfinder before its last move (x_p^0 = x_p^1: the first move is A alone).
* D_ij in Eq. 2.5 is taken per dimension, |x_i,d − x_j,d|. The paper calls it the distance
  between the two members (secondary sources print |x_i − x_j|); the V2 script also scales ε
  per dimension, while Too's jPFA.m uses the Euclidean norm ‖x_i − x_j‖ in every dimension.
  (With the norm, the noise is √D times the population's spread: sphere 30-D, N = 30, 500
  iterations ends near 1e3, against about 1e-4 with the per-dimension reading.)
* The members are sorted by fitness each iteration; a new pathfinder point better than the
  best member takes the first row, and follower i (i ≥ 2, 1-based) takes its neighbour
  j = i − 1 in that order, both for x_j and for D_ij. All followers move from the positions
  at the start of their batch (x_p is the pathfinder after its own move).
* Every new point is clipped to the box; followers and the pathfinder are kept greedily
  (strictly better replaces), and a follower better than the pathfinder becomes it.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.optim.base import AlgorithmSpec
from eosma.optim.baselines._swarm_ops import first_min
from eosma.optim.ops import clip_bounds, evaluate_budget, record_and_stop, should_stop
from eosma.optim.rng import rand


@njit(cache=True)
def pfa_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    N, D = X.shape
    X = X.copy()
    f = np.empty(N)
    Xs = np.empty((N, D))
    fs = np.empty(N)
    Xn = np.empty((N, D))
    fn = np.empty(N)
    pf_new = np.empty((1, D))
    f_new = np.empty(1)
    history = np.empty(max_iter)
    nfev = evaluate_budget(problem, X, f, 0, max_nfev)
    b = first_min(f, nfev)
    xp = X[max(b, 0)].copy()
    fp = f[b] if b >= 0 else np.inf
    xp_old = xp.copy()
    if should_stop(nfev, max_nfev, fp, target):
        history[0] = fp
        return xp, fp, nfev, 0, history[:1]
    nit = 0
    for K in range(1, max_iter + 1):
        alpha = 1.0 + rand(rng)
        beta = 1.0 + rand(rng)
        decay = np.exp(-2.0 * K / max_iter)
        # pathfinder, Eq. 2.4 and 2.6
        for j in range(D):
            A = (2.0 * rand(rng) - 1.0) * decay
            pf_new[0, j] = xp[j] + 2.0 * rand(rng) * (xp[j] - xp_old[j]) + A
        clip_bounds(pf_new, lb, ub)
        xp_old[:] = xp
        nfev += evaluate_budget(problem, pf_new, f_new, nfev, max_nfev)
        if f_new[0] < fp:
            fp = f_new[0]
            xp[:] = pf_new[0]
        nit = K
        if should_stop(nfev, max_nfev, fp, target):
            history[K - 1] = fp
            break
        # members sorted by fitness; a better pathfinder point takes the first row
        order = np.argsort(f, kind="mergesort")
        for k in range(N):
            fs[k] = f[order[k]]
            Xs[k, :] = X[order[k], :]
        X, Xs = Xs, X
        f, fs = fs, f
        if f_new[0] < f[0]:
            f[0] = f_new[0]
            X[0, :] = pf_new[0]
        # followers, Eq. 2.3 and 2.5
        shrink = 1.0 - K / max_iter
        for i in range(1, N):
            for j in range(D):
                eps = shrink * (2.0 * rand(rng) - 1.0) * abs(X[i, j] - X[i - 1, j])  # Eq. 2.5
                R1 = alpha * rand(rng)
                R2 = beta * rand(rng)
                Xn[i, j] = (X[i, j] + R1 * (X[i - 1, j] - X[i, j]) + R2 * (xp[j] - X[i, j])
                            + eps)
        followers = Xn[1:]
        clip_bounds(followers, lb, ub)
        n = evaluate_budget(problem, followers, fn[1:], nfev, max_nfev)
        nfev += n
        for i in range(1, n + 1):
            if fn[i] < f[i]:
                f[i] = fn[i]
                X[i, :] = Xn[i, :]
            if f[i] < fp:
                fp = f[i]
                xp[:] = X[i]
        if record_and_stop(history, K - 1, fp, nfev, max_nfev, target):
            break
    return xp, fp, nfev, nit, history[:nit]


PFA = AlgorithmSpec(
    name="PFA",
    kernel=pfa_kernel,
    domains={},
    pop_size=100,
    max_iter=1000,
    citation="Yapici, Cetinkaya (2019), Appl. Soft Comput. 78:545-568, Eq. 2.3-2.6",
    min_pop_size=2,
)
