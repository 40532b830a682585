"""TLBO: teaching-learning-based optimization of Rao, Savsani & Vakharia (2011).

Rao R. V., Savsani V. J., Vakharia D. P. "Teaching–learning-based optimization: A novel
method for constrained mechanical design optimization problems", Computer-Aided Design 43(3),
303–315 (2011): §3.1 teacher phase, Difference_Mean_i = r_i·(M_new − T_F·M_i) with the best
learner as teacher M_new, the mean M_i and the teaching factor T_F = round[1 + rand(0, 1)]
(Eqs. 1–3); §3.2 learner phase, X_new = X_i + r_i·(X_i − X_j) when X_i is better than the
random partner X_j, X_i + r_i·(X_j − X_i) otherwise (Eqs. 4–5); a new solution is accepted
only when it is better. TLBO has no algorithm-specific parameter (Table 3 of the EOSMA
paper: T_F random in {1, 2}).

Choices where the source is silent or ambiguous:

* r_i is drawn per learner and per design variable, T_F once per learner, as in Rao's
  published MATLAB code; teacher and mean are those of the population at the start of the
  teacher phase.
* both phases are evaluated as whole populations: the teacher phase evaluates its N new
  points, then the learner phase evaluates N more, each learner's partner j ≠ i taken from
  the population as it stands after the teacher phase (the original updates learners one by
  one; evaluating a phase as a batch makes the learner phase synchronous). So one iteration
  costs exactly 2N evaluations; the initial population adds N before the first iteration.
* acceptance is strict (a tie keeps the old learner); the comparison f(X_i) < f(X_j) picks
  the direction of the learner step, a tie stepping towards X_j.
* bounds: coordinates past a bound are set to it, as in Rao's code.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.optim.base import AlgorithmSpec
from eosma.optim.ops import (
    clip_bounds,
    evaluate_budget,
    greedy_select,
    initial_evaluation,
    record_and_stop,
    should_stop,
    update_best,
)
from eosma.optim.rng import rand, randint


@njit(cache=True)
def tlbo_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    N, D = X.shape
    X = X.copy()
    f = np.empty(N)
    Xn = np.empty((N, D))
    fn = np.empty(N)
    mean = np.empty(D)
    teacher = np.empty(D)
    history = np.empty(max(max_iter, 1))
    gbest, gfit, nfev, done = initial_evaluation(problem, X, f, max_nfev, target, history)
    if done:
        return gbest, gfit, nfev, 0, history[:1]
    nit = 0
    for t in range(1, max_iter + 1):
        nit = t
        # teacher phase (Eqs. 1-3)
        b = 0
        for i in range(1, N):
            if f[i] < f[b]:
                b = i
        for j in range(D):
            teacher[j] = X[b, j]
            s = 0.0
            for i in range(N):
                s += X[i, j]
            mean[j] = s / N
        for i in range(N):
            tf = 1.0 + randint(rng, 2)  # round(1 + rand) is 1 or 2, equally likely
            for j in range(D):
                Xn[i, j] = X[i, j] + rand(rng) * (teacher[j] - tf * mean[j])
        clip_bounds(Xn, lb, ub)
        nfev += evaluate_budget(problem, Xn, fn, nfev, max_nfev)
        greedy_select(X, f, Xn, fn)
        gfit = update_best(gbest, gfit, Xn, fn)
        if should_stop(nfev, max_nfev, gfit, target):
            history[t - 1] = gfit
            break
        # learner phase (Eqs. 4-5)
        for i in range(N):
            k = randint(rng, N - 1)
            if k >= i:
                k += 1
            if f[i] < f[k]:
                for j in range(D):
                    Xn[i, j] = X[i, j] + rand(rng) * (X[i, j] - X[k, j])
            else:
                for j in range(D):
                    Xn[i, j] = X[i, j] + rand(rng) * (X[k, j] - X[i, j])
        clip_bounds(Xn, lb, ub)
        nfev += evaluate_budget(problem, Xn, fn, nfev, max_nfev)
        greedy_select(X, f, Xn, fn)
        gfit = update_best(gbest, gfit, Xn, fn)
        if record_and_stop(history, t - 1, gfit, nfev, max_nfev, target):
            break
    return gbest, gfit, nfev, nit, history[:nit]


def _evals_per_iter(n: int, p) -> float:
    return 2.0 * n


TLBO = AlgorithmSpec(
    name="TLBO",
    kernel=tlbo_kernel,
    domains={},
    pop_size=100,
    max_iter=1000,
    citation="Rao, Savsani, Vakharia (2011), Computer-Aided Design 43(3):303-315, teacher "
             "phase Eqs. 1-3, learner phase Eqs. 4-5",
    evals_per_iter=_evals_per_iter,
    min_pop_size=2,
)
