"""MPA: the marine predators algorithm of Faramarzi et al. (2020).

Faramarzi A., Heidarinejad M., Mirjalili S., Gandomi A.H. "Marine Predators Algorithm: A
nature-inspired metaheuristic", Expert Systems with Applications 152, 113377 (2020): Eq. 10
(Elite), Eq. 12 (phase 1, Brownian), Eq. 13–14 (phase 2, Lévy for the first half of the prey,
Brownian for the second), Eq. 15 (phase 3, Lévy), CF = (1 − t/T)^(2t/T), Eq. 16 (FADs effect),
marine memory, the pseudo-code. Table 3 of Yin et al. (2022): P = 0.5, FADs = 0.2.

Choices where the paper is silent or ambiguous, each following the authors' MATLAB code
(MPA.m, Faramarzi & Mirjalili):

* One iteration evaluates 2N points: the prey (clipped to the box) before the phase move and
  again after it; the FADs move at the end of an iteration is evaluated at the start of the
  next. No separate initial evaluation: 2N·max_t evaluations in all.
* The top predator is the best point evaluated so far (updated during each evaluation, the
  first of equal minima); Elite is that point at the phase move.
* Phases by the code's counter Iter = 0 … max_t − 1: phase 1 while Iter < max_t/3, phase 2
  while max_t/3 < Iter < 2max_t/3, else phase 3 (so Iter = max_t/3 exactly, when it is an
  integer, is a phase-3 iteration, as in the code). In phase 2 prey i ≤ N/2 (1-based) take
  the Lévy move, the rest the Brownian one. R_B, R_L (0.05·Lévy, β = 1.5, Mantegna) and R are
  drawn per prey and dimension.
* Marine memory after each evaluation: a prey whose fitness got worse returns to its previous
  position and fitness. As in the code, the first iteration resets the memory after both
  evaluations, so the phase move of iteration 1 is always kept.
* FADs (Eq. 16) with one draw per iteration: with probability FADs, U (per prey and dimension,
  U = rand < FADs) adds CF·(X_min + R⊗(X_max − X_min)); otherwise every prey moves by
  (FADs(1 − r) + r)(X_r1 − X_r2) with one r per iteration and rows from two random
  permutations.
* Bounds: clipping to the box before each evaluation (the code's Flag4ub/Flag4lb).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import AlgorithmSpec
from eosma.optim.baselines._swarm_ops import levy_scalar, mantegna_sigma, permute_into
from eosma.optim.ops import (
    clip_bounds,
    evaluate_budget,
    record_and_stop,
    should_stop,
    update_best,
)
from eosma.optim.rng import rand, randn


@njit(cache=True, inner=True)
def _memory(prey, f, prey_old, f_old):
    """Marine memory: a worse prey returns to its saved state; then the memory is refreshed."""
    N = f.shape[0]
    for i in range(N):
        if f_old[i] < f[i]:
            f[i] = f_old[i]
            prey[i, :] = prey_old[i, :]
    prey_old[:, :] = prey
    f_old[:] = f


@njit(cache=True, inner=True)
def mpa_schedule(it, max_iter):
    """The phase (1, 2 or 3) and CF = (1 − t/T)^(2t/T) at the code's counter Iter = it
    (0 … max_t − 1): phase 1 while Iter < T/3, phase 2 while T/3 < Iter < 2T/3, else 3."""
    third = max_iter / 3.0
    if it < third:
        phase = 1
    elif it > third and it < 2.0 * third:
        phase = 2
    else:
        phase = 3
    ratio = it / max_iter
    return phase, (1.0 - ratio) ** (2.0 * ratio)


@njit(cache=True, inline="always")
def prey_move(prey, i, elite, phase, P, CF, sigma, rng):
    """Eq. 12–15 for prey i with Elite row ``elite``: Brownian (phase 1), Lévy for the first
    half of the prey and Brownian for the second (phase 2), Lévy (phase 3). R, then R_B or
    R_L = 0.05·Lévy(1.5), are drawn per dimension."""
    second_half = 2 * (i + 1) > prey.shape[0]
    for j in range(prey.shape[1]):
        R = rand(rng)
        e = elite[j]
        if phase == 1:  # Eq. 12
            RB = randn(rng)
            prey[i, j] += P * R * (RB * (e - RB * prey[i, j]))
        elif phase == 2 and second_half:  # Eq. 14
            RB = randn(rng)
            prey[i, j] = e + P * CF * (RB * (RB * e - prey[i, j]))
        elif phase == 2:  # Eq. 13
            RL = 0.05 * levy_scalar(rng, 1.5, sigma)
            prey[i, j] += P * R * (RL * (e - RL * prey[i, j]))
        else:  # Eq. 15
            RL = 0.05 * levy_scalar(rng, 1.5, sigma)
            prey[i, j] = e + P * CF * (RL * (RL * e - prey[i, j]))


@njit(cache=True, inner=True)
def fads_effect(prey, lb, ub, CF, fads, step, perm1, perm2, rng):
    """Eq. 16 with one draw per iteration: with probability FADs, U = rand < FADs per prey and
    dimension adds CF·(X_min + R·(X_max − X_min)); otherwise every prey moves by
    (FADs(1 − r) + r)(X_r1 − X_r2), rows from two random permutations. step (N, D), perm1 and
    perm2 (N,) are work buffers."""
    N, D = prey.shape
    if rand(rng) < fads:
        for i in range(N):
            for j in range(D):
                if rand(rng) < fads:
                    prey[i, j] += CF * (lb[j] + rand(rng) * (ub[j] - lb[j]))
    else:
        r = rand(rng)
        c = fads * (1.0 - r) + r
        permute_into(rng, perm1)
        permute_into(rng, perm2)
        for i in range(N):
            for j in range(D):
                step[i, j] = c * (prey[perm1[i], j] - prey[perm2[i], j])
        for i in range(N):
            for j in range(D):
                prey[i, j] += step[i, j]


@njit(cache=True)
def mpa_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    P, FADs = params[0], params[1]
    N, D = X.shape
    prey = X.copy()
    f = np.empty(N)
    prey_old = prey.copy()
    f_old = np.empty(N)
    step = np.empty((N, D))
    perm1 = np.empty(N, dtype=np.int64)
    perm2 = np.empty(N, dtype=np.int64)
    top = prey[0].copy()
    top_f = np.inf
    sigma = mantegna_sigma(1.5)
    history = np.empty(max_iter)
    nfev = 0
    nit = 0
    for it in range(max_iter):
        # detecting the top predator, marine memory
        clip_bounds(prey, lb, ub)
        nfev += evaluate_budget(problem, prey, f, nfev, max_nfev)
        top_f = update_best(top, top_f, prey, f)
        nit = it + 1
        if should_stop(nfev, max_nfev, top_f, target):
            history[it] = top_f
            break
        if it == 0:
            prey_old[:, :] = prey
            f_old[:] = f
        _memory(prey, f, prey_old, f_old)
        phase, CF = mpa_schedule(it, max_iter)
        for i in range(N):
            prey_move(prey, i, top, phase, P, CF, sigma, rng)
        clip_bounds(prey, lb, ub)
        nfev += evaluate_budget(problem, prey, f, nfev, max_nfev)
        top_f = update_best(top, top_f, prey, f)
        if record_and_stop(history, it, top_f, nfev, max_nfev, target):
            break
        if it == 0:
            prey_old[:, :] = prey
            f_old[:] = f
        _memory(prey, f, prey_old, f_old)
        fads_effect(prey, lb, ub, CF, FADs, step, perm1, perm2, rng)  # eddies and FADs, Eq. 16
    return top, top_f, nfev, nit, history[:nit]


def _evals_per_iter(n: int, p) -> float:
    return 2.0 * n


MPA = AlgorithmSpec(
    name="MPA",
    kernel=mpa_kernel,
    domains={"P": Param(0.5, 0, low_open=True), "FADs": Param(0.2, 0, 1)},
    pop_size=100,
    max_iter=1000,
    citation="Faramarzi, Heidarinejad, Mirjalili, Gandomi (2020), Expert Syst. Appl. "
             "152:113377, Eq. 10-16",
    evals_per_iter=_evals_per_iter,
    min_pop_size=2,
)
