"""MOALO: the multi-objective ant lion optimizer of Mirjalili, Jangir and Saremi (2017),
parameter-less (the paper's Table 4).

Mirjalili S., Jangir P., Saremi S. "Multi-objective ant lion optimizer: a multi-objective
optimization algorithm for solving engineering problems", Applied Intelligence 46, 79-95
(2017), with ALO's operators (Mirjalili, Adv. Eng. Softw. 83, 80-98, 2015):

* random walk X(t) = [0, cumsum(2·r(t_1) − 1), …, cumsum(2·r(t_T) − 1)], r(t) = 1 when
  rand > 0.5 (Eq. 2.1), T = max_iter steps per walk, one walk per coordinate;
* normalised to [c_i, d_i]: X ← (X − a)(d − c)/(b − a) + c with a, b the walk's minimum and
  maximum (Eq. 2.7); the value used at iteration t is the walk's entry t (t − 1 steps);
* c = lb/I, d = ub/I (Eq. 2.10-2.11) with I = 1 + 10^w·t/T, w = 2, 3, 4, 5, 6 once t passes
  0.1T, 0.5T, 0.75T, 0.9T, 0.95T (I = 1 before); then shifted around the antlion, c ← ±c +
  antlion and d ← ±d + antlion, each sign + with probability 1/2, one pair of signs per walk,
  shared by its coordinates (Eq. 2.8-2.9, ``Random_walk_around_antlion.m``);
* ant ← (R_A + R_E)/2 (Eq. 2.13), R_A the walk around an antlion and R_E around the elite,
  clipped to the bounds;
* archive (:func:`eosma.optim.pareto.archive_update`): merge, non-dominated filter, duplicates
  dropped, ranks = members within (max − min)/20 of a member in every objective (Mirjalili's
  ``RankingProcess.m`` divides by 20), crowded members removed by roulette on their rank while
  over capacity;
* elite: roulette on 1/rank (the paper's P_i = c/N_i).

Choices where the paper and the code part:

* the paper's pseudo-code, per ant, "selects a random antlion from the archive" and "the elite
  using the roulette wheel from the archive"; this default does that (antlion uniform over the
  archive, elite by roulette, both per ant). The authors' ``MALO.m`` draws the elite once per
  iteration and always walks around the *first* archive member as the "random antlion"
  (``Archive_X(1,:)``); ``code_variant = 1`` reproduces that. On the paper's IK poses the
  code's selection gives HV close to the paper's Table 8 (P1 4.84, P2 4.19 over five seeds,
  Table 8: 4.863, 4.194); the pseudo-code's gives P1 4.30, P2 4.04;
* a walk is simulated in full (its minimum and maximum need all T steps). Its ±1 steps are
  taken from the bits of the 64-bit random words, eight at a time through a table of each
  byte's sum, minimum and maximum prefix: the same distribution as one uniform draw per step,
  about 64 times fewer draws;
* congestion counts members at distance ≤ the radius (the code: strictly less), so a member
  always counts itself and a rank is never 0;
* identical objective vectors are kept once (the code drops both copies).

Behaviour to expect: every ant is the midpoint of two walks around archive members and the
walks shrink to 1/I of the box (I ≥ 11 after 0.1T, ≥ 501 after 0.5T), so the front cannot grow
beyond the archive's extent while the roulette removals keep thinning its ends: on ZDT1 the
front covers only part of f1 (IGD about 0.1 with the demo's 100 ants, 100 iterations, 5
variables, and worse with more iterations), in both selection variants.

Evaluations: N per iteration, no evaluation before the loop (as ``MALO.m``: the ants are
evaluated at the start of each iteration; the last move is not evaluated).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit, uint64
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.ops import archive_buffers, clip_bounds, evaluate_multi_budget
from eosma.optim.pareto import archive_stop, archive_update, select_leader
from eosma.optim.rng import next_u64, rand, randint

RANK_DIVISOR = 20.0  # RankingProcess.m: r = (max - min) / 20


@njit(cache=True, inner=True)
def walk_tables():
    """Per byte (bits read low to high, 1 = +1 step, 0 = −1): net sum, minimum and maximum
    of its 8 prefix sums."""
    net = np.empty(256, dtype=np.int64)
    lo = np.empty(256, dtype=np.int64)
    hi = np.empty(256, dtype=np.int64)
    for b in range(256):
        pos = 0
        mn = 1 << 20
        mx = -(1 << 20)
        for q in range(8):
            pos += 1 if (b >> q) & 1 else -1
            mn = min(mn, pos)
            mx = max(mx, pos)
        net[b] = pos
        lo[b] = mn
        hi[b] = mx
    return net, lo, hi


@njit(cache=True, inner=True)
def walk_state(rng, T, s, net, lo, hi):
    """One ±1 random walk of T steps from 0: (value after s steps, minimum, maximum)."""
    pos = 0
    mn = 0
    mx = 0
    xs = 0
    done = 0
    while done < T:
        u = next_u64(rng)
        for byte in range(8):
            if done >= T:
                break
            b = int((u >> uint64(8 * byte)) & uint64(255))
            if T - done >= 8 and not (done < s < done + 8):
                mn = min(mn, pos + lo[b])
                mx = max(mx, pos + hi[b])
                pos += net[b]
                done += 8
                if done == s:
                    xs = pos
            else:
                for q in range(min(8, T - done)):
                    pos += 1 if (b >> q) & 1 else -1
                    mn = min(mn, pos)
                    mx = max(mx, pos)
                    done += 1
                    if done == s:
                        xs = pos
    return xs, mn, mx


@njit(cache=True, inner=True)
def shrink_ratio(t, T):
    """I of Eq. 2.10-2.11 as in ``Random_walk_around_antlion.m``."""
    ratio = 1.0
    if t > T / 10:
        ratio = 1.0 + 100.0 * (t / T)
    if t > T / 2:
        ratio = 1.0 + 1000.0 * (t / T)
    if t > T * (3.0 / 4.0):
        ratio = 1.0 + 10000.0 * (t / T)
    if t > T * 0.9:
        ratio = 1.0 + 100000.0 * (t / T)
    if t > T * 0.95:
        ratio = 1.0 + 1000000.0 * (t / T)
    return ratio


@njit(cache=True, inner=True)
def walk_around(rng, center, lb, ub, t, T, out, net, lo, hi):
    """Entry t of ``Random_walk_around_antlion(dim, T, lb, ub, center, t)`` into ``out``."""
    ratio = shrink_ratio(t, T)
    flip_c = rand(rng) < 0.5
    flip_d = rand(rng) >= 0.5
    for j in range(center.shape[0]):
        c = lb[j] / ratio
        d = ub[j] / ratio
        c = c + center[j] if flip_c else -c + center[j]
        d = d + center[j] if flip_d else -d + center[j]
        xs, a, b = walk_state(rng, T, t - 1, net, lo, hi)
        out[j] = (xs - a) * (d - c) / (b - a) + c


@njit(cache=True)
def moalo_kernel(problem, lb, ub, X, max_iter, max_nfev, capacity, rng, params):
    code_variant = params[0] != 0.0
    N, D = X.shape
    M = problem[1]
    X = X.copy()
    F = np.empty((N, M))
    AX, AF = archive_buffers(capacity, N, D, M)
    ranks = np.zeros(capacity + N, dtype=np.int64)
    RA = np.empty(D)
    RE = np.empty(D)
    net, lo, hi = walk_tables()
    count = np.int64(0)  # not a literal 0: numba would compile the archive update for it too
    nfev = 0
    nit = 0
    for t in range(1, max_iter + 1):
        nfev += evaluate_multi_budget(problem, X, F, nfev, max_nfev)
        count = archive_update(AX, AF, count, X, F, capacity, rng, ranks, RANK_DIVISOR)
        nit = t
        if archive_stop(nfev, max_nfev, count):
            break
        antlion = 0
        elite = select_leader(count, ranks, rng) if code_variant else 0
        for i in range(N):
            if not code_variant:
                antlion = randint(rng, count)
                elite = select_leader(count, ranks, rng)
            walk_around(rng, AX[antlion], lb, ub, t, max_iter, RA, net, lo, hi)
            walk_around(rng, AX[elite], lb, ub, t, max_iter, RE, net, lo, hi)
            for j in range(D):
                X[i, j] = 0.5 * (RA[j] + RE[j])
        clip_bounds(X, lb, ub)
    return AX[:count].copy(), AF[:count].copy(), nfev, nit


MOALO = AlgorithmSpec(
    name="MOALO",
    kernel=moalo_kernel,
    domains={"code_variant": Param(0.0, 0, 1, integer=True)},
    pop_size=100,
    max_iter=1000,
    citation="Mirjalili, Jangir, Saremi (2017), Appl. Intell. 46:79-95; ALO: Mirjalili (2015), "
             "Adv. Eng. Softw. 83:80-98, Eq. 2.1-2.13",
    multiobjective=True,
    min_pop_size=1,
)
