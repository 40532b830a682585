"""HHO: Harris hawks optimization of Heidari, Mirjalili, Faris, Aljarah, Mafarja and Chen (2019).

Heidari A. A., Mirjalili S., Faris H., Aljarah I., Mafarja M., Chen H. "Harris hawks
optimization: Algorithm and applications", Future Generation Computer Systems 97, 849-872
(2019): Eq. 1 (exploration, perching on a random hawk or on the rabbit and the mean), Eq. 2
(mean position), Eq. 3 (escaping energy E = 2E0(1 − t/T)), Eq. 4-5 (soft besiege, jump
strength J = 2(1 − r5)), Eq. 6 (hard besiege), Eq. 7-10 (soft besiege with progressive rapid
dives: Y, Z = Y + S×LF(D), Lévy flight Eq. 9 with β = 1.5), Eq. 11-13 (hard besiege with
rapid dives around the mean), Algorithm 1.

Choices where the paper is silent or ambiguous, each following the authors' code (``HHO.m``)
unless said otherwise:

* Loop order of the code: each iteration evaluates the hawks, sets the rabbit (the best
  location found so far), then moves every hawk in turn, in place: the mean X_m (Eq. 2) and
  the random hawk of Eq. 1 see the hawks already moved in this iteration. E0, q, r, J are drawn
  once per hawk; r1 … r4 of Eq. 1 are scalars (one per hawk); S of Eq. 10 is drawn per
  dimension. E1 = 2(1 − t/T) with t = 0 … T−1.
* Rapid dives (Eq. 10, 13): Y is evaluated; Z is evaluated only when Y is not strictly better
  than the hawk. Both are compared with the hawk's known fitness; the code evaluates the hawk
  again for each comparison, which we do not (a deterministic objective gives the same number).
  The rabbit stays fixed within an iteration, as in the code.
* A hawk whose position and fitness are known (an accepted Y or Z, or a dive that kept the
  hawk) is not evaluated again at the next iteration's start (the code re-evaluates every hawk;
  same values, fewer evaluations). Evaluations per iteration are therefore random:
  N·(1 + p_dive·p_z), p_dive ≈ 0.42 the run-average share of hawks that dive and p_z the share
  of dives whose Y fails.
* Lévy flight Eq. 9: LF = 0.01·u·σ/|v|^(1/β) as printed in the paper (``levy_scale`` = 0.01);
  the code's ``Levy`` omits the 0.01 (``levy_scale`` = 1 gives the code's step).
* Bounds: clipping to [lb, ub] before every evaluation (the code clips the hawks; Y and Z are
  clipped too, which the code does not do, since every evaluated point must lie in the box).
  Z is built from the unclipped Y, as in the code.
"""

from __future__ import annotations

import math

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.ops import (
    clip_bounds,
    evaluate_budget,
    record_and_stop,
    should_stop,
    update_best,
)
from eosma.optim.rng import rand, randint, randn

# run-average share of hawks in a rapid dive: P(|E| < 1)/2 averaged over t, = (ln 2 + 1)/4
_P_DIVE = (math.log(2.0) + 1.0) / 4.0
# share of dives whose Y fails, so that Z is evaluated too: measured 0.70 on Rastrigin, Ackley,
# Rosenbrock (30-D) and the paper's 7-DOF IK (position and pose), 0.24 on the sphere; an
# estimate, not a law (about 1.30·N evaluations per iteration)
_P_Z = 0.7


@njit(cache=True, inner=True)
def _mantegna_sigma(beta):
    num = math.gamma(1.0 + beta) * math.sin(math.pi * beta / 2.0)
    den = math.gamma((1.0 + beta) / 2.0) * beta * 2.0 ** ((beta - 1.0) / 2.0)
    return (num / den) ** (1.0 / beta)


@njit(cache=True, inner=True)
def _evaluate_point(problem, P, fp, lb, ub, nfev, max_nfev):
    """Clip the one-row array P into the box and evaluate it; returns evaluations made."""
    clip_bounds(P, lb, ub)
    return evaluate_budget(problem, P, fp, nfev, max_nfev)


@njit(cache=True)
def hho_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    beta, levy_scale = params[0], params[1]
    N, D = X.shape
    X = X.copy()
    f = np.full(N, np.inf)
    stale = np.ones(N, dtype=np.bool_)
    idx = np.empty(N, dtype=np.int64)
    Xs = np.empty((N, D))
    fs = np.empty(N)
    Y = np.empty((1, D))
    Z = np.empty((1, D))
    y_raw = np.empty(D)
    fp = np.empty(1)
    col_sum = np.empty(D)
    rabbit = np.zeros(D)
    gbest = X[0].copy()
    gfit = np.inf
    sigma = _mantegna_sigma(beta)
    inv_beta = 1.0 / beta
    history = np.empty(max_iter)
    nfev = 0
    nit = 0
    for t in range(max_iter):
        # evaluate the hawks that moved without an evaluation (all of them at t = 0)
        m = 0
        for i in range(N):
            if stale[i]:
                Xs[m, :] = X[i]
                idx[m] = i
                m += 1
        clip_bounds(Xs[:m], lb, ub)
        nfev += evaluate_budget(problem, Xs[:m], fs[:m], nfev, max_nfev)
        for k in range(m):
            i = idx[k]
            X[i, :] = Xs[k]
            f[i] = fs[k]
            stale[i] = False
        gfit = update_best(gbest, gfit, X, f)
        nit = t + 1
        if should_stop(nfev, max_nfev, gfit, target):
            history[t] = gfit
            break
        rabbit[:] = gbest
        E1 = 2.0 * (1.0 - t / max_iter)
        for j in range(D):
            s = 0.0
            for i in range(N):
                s += X[i, j]
            col_sum[j] = s
        for i in range(N):
            E = E1 * (2.0 * rand(rng) - 1.0)
            absE = abs(E)
            if absE >= 1.0:  # exploration, Eq. 1
                q = rand(rng)
                k = randint(rng, N)
                if q < 0.5:
                    r1 = rand(rng)
                    r2 = rand(rng)
                    for j in range(D):
                        new = X[k, j] - r1 * abs(X[k, j] - 2.0 * r2 * X[i, j])
                        col_sum[j] += new - X[i, j]
                        X[i, j] = new
                else:
                    r3 = rand(rng)
                    r4 = rand(rng)
                    for j in range(D):
                        new = (rabbit[j] - col_sum[j] / N) - r3 * ((ub[j] - lb[j]) * r4 + lb[j])
                        col_sum[j] += new - X[i, j]
                        X[i, j] = new
                stale[i] = True
                continue
            r = rand(rng)
            if r >= 0.5:
                if absE < 0.5:  # hard besiege, Eq. 6
                    for j in range(D):
                        new = rabbit[j] - E * abs(rabbit[j] - X[i, j])
                        col_sum[j] += new - X[i, j]
                        X[i, j] = new
                else:  # soft besiege, Eq. 4-5
                    J = 2.0 * (1.0 - rand(rng))
                    for j in range(D):
                        new = (rabbit[j] - X[i, j]) - E * abs(J * rabbit[j] - X[i, j])
                        col_sum[j] += new - X[i, j]
                        X[i, j] = new
                stale[i] = True
                continue
            # progressive rapid dives: soft (Eq. 7-10) around X_i, hard (Eq. 11-13) around X_m
            J = 2.0 * (1.0 - rand(rng))
            for j in range(D):
                ref = X[i, j] if absE >= 0.5 else col_sum[j] / N
                y_raw[j] = rabbit[j] - E * abs(J * rabbit[j] - ref)
                Y[0, j] = y_raw[j]
            nfev += _evaluate_point(problem, Y, fp, lb, ub, nfev, max_nfev)
            fy = fp[0]
            gfit = update_best(gbest, gfit, Y, fp)
            if fy < f[i]:
                f[i] = fy
                P = Y
            else:
                for j in range(D):
                    step = levy_scale * randn(rng) * sigma / abs(randn(rng)) ** inv_beta
                    Z[0, j] = y_raw[j] + rand(rng) * step
                nfev += _evaluate_point(problem, Z, fp, lb, ub, nfev, max_nfev)
                gfit = update_best(gbest, gfit, Z, fp)
                if not fp[0] < f[i]:
                    if should_stop(nfev, max_nfev, gfit, target):
                        break
                    continue  # the hawk stays where it is, its fitness known
                f[i] = fp[0]
                P = Z
            for j in range(D):
                col_sum[j] += P[0, j] - X[i, j]
                X[i, j] = P[0, j]
            if should_stop(nfev, max_nfev, gfit, target):
                break
        if record_and_stop(history, t, gfit, nfev, max_nfev, target):
            break
    return gbest, gfit, nfev, nit, history[:nit]


def _evals_per_iter(n: int, p) -> float:
    return n * (1.0 + _P_DIVE * _P_Z)


HHO = AlgorithmSpec(
    name="HHO",
    kernel=hho_kernel,
    domains={"beta": Param(1.5, 0.3, 1.99, note="Lévy index, Mantegna's range"),
             "levy_scale": Param(0.01, 0, low_open=True)},
    pop_size=100,
    max_iter=1000,
    citation="Heidari, Mirjalili, Faris, Aljarah, Mafarja, Chen (2019), Future Gener. Comput. "
             "Syst. 97:849-872, Eq. 1-13, Algorithm 1",
    evals_per_iter=_evals_per_iter,
    min_pop_size=2,
)
