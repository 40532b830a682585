"""Compiled building blocks shared by every algorithm: budgeted evaluation, bound repair,
greedy selection, best tracking, Lévy flights and opposition. Written once, used by all, and
public: a kernel of your own (docs/extending.md) builds on them too."""

from __future__ import annotations

import math

import numpy as np

from eosma._jit import njit
from eosma.objectives.dispatch import evaluate, evaluate_multi
from eosma.optim.rng import rand, randn

INT_MAX = np.iinfo(np.int64).max


@njit(cache=True, inline="always")
def budget_rows(P, nfev, max_nfev):
    """How many of ``P`` rows the evaluation budget still allows (0 … P)."""
    return min(max(max_nfev - nfev, 0), P)


@njit(cache=True, inline="always")
def evaluate_budget(problem, X, f, nfev, max_nfev):
    """Evaluate as many rows of X as the budget allows; the rest get +inf.

    Returns the number of evaluations made, so that ``nfev`` never passes ``max_nfev``.
    """
    P = X.shape[0]
    n = budget_rows(P, nfev, max_nfev)
    if n == P:
        evaluate(problem, X, f)
        return P
    if n > 0:
        evaluate(problem, X[:n], f[:n])
    for i in range(n, P):
        f[i] = np.inf
    return n


@njit(cache=True, inline="always")
def evaluate_multi_budget(problem, X, F, nfev, max_nfev):
    """Multi-objective form of :func:`evaluate_budget` (rows past the budget get +inf)."""
    P = X.shape[0]
    n = budget_rows(P, nfev, max_nfev)
    if n == P:
        evaluate_multi(problem, X, F)
        return P
    if n > 0:
        evaluate_multi(problem, X[:n], F[:n])
    for i in range(n, P):
        for k in range(F.shape[1]):
            F[i, k] = np.inf
    return n


@njit(cache=True, inner=True)
def uniform_population(rng, lb, ub, N):
    """N points drawn uniformly in the box [lb, ub]."""
    D = lb.shape[0]
    X = np.empty((N, D))
    for i in range(N):
        for j in range(D):
            X[i, j] = lb[j] + rand(rng) * (ub[j] - lb[j])
    return X


@njit(cache=True, inner=True)
def repair_midpoint(X, X_old, lb, ub):
    """EOSMA's Eq. 17: a coordinate past a bound moves halfway from its old value to it."""
    N, D = X.shape
    for i in range(N):
        for j in range(D):
            v = X[i, j]
            if v > ub[j]:
                X[i, j] = 0.5 * (X_old[i, j] + ub[j])
            elif v < lb[j]:
                X[i, j] = 0.5 * (X_old[i, j] + lb[j])
            elif v != v:  # NaN from a degenerate step: back to the old point
                X[i, j] = X_old[i, j]


@njit(cache=True, inline="always")
def clip_row(X, i, lb, ub):
    """:func:`clip_bounds` for row i only (for algorithms that repair agent by agent)."""
    for j in range(X.shape[1]):
        v = X[i, j]
        if v > ub[j]:
            X[i, j] = ub[j]
        elif v < lb[j]:
            X[i, j] = lb[j]
        elif v != v:
            X[i, j] = lb[j] + 0.5 * (ub[j] - lb[j])


@njit(cache=True, inner=True)
def clip_bounds(X, lb, ub):
    """Pull coordinates past a bound back onto it (the usual repair of most algorithms); a NaN
    coordinate goes to the middle of its range."""
    for i in range(X.shape[0]):
        clip_row(X, i, lb, ub)


@njit(cache=True, inner=True)
def reinit_out_of_bounds(X, lb, ub, rng):
    """Redraw coordinates past a bound uniformly inside the box."""
    N, D = X.shape
    for i in range(N):
        for j in range(D):
            v = X[i, j]
            if v > ub[j] or v < lb[j] or v != v:
                X[i, j] = lb[j] + rand(rng) * (ub[j] - lb[j])


@njit(cache=True, inner=True)
def greedy_select(best_X, best_f, X, f):
    """Keep each row's better point (strictly smaller fitness replaces). Returns improvements."""
    N, D = X.shape
    k = 0
    for i in range(N):
        if f[i] < best_f[i]:
            best_f[i] = f[i]
            for j in range(D):
                best_X[i, j] = X[i, j]
            k += 1
    return k


@njit(cache=True, inner=True)
def update_best(g_x, g_f, X, f):
    """Update the global best (g_x in place) from a batch; returns the new best fitness."""
    b = -1
    for i in range(f.shape[0]):
        if f[i] < g_f:
            g_f = f[i]
            b = i
    if b >= 0:
        for j in range(X.shape[1]):
            g_x[j] = X[b, j]
    return g_f


@njit(cache=True, inner=True)
def levy_flight(rng, D, beta):
    """A Lévy-distributed step of length D by Mantegna's algorithm (index ``beta``)."""
    num = math.gamma(1.0 + beta) * math.sin(math.pi * beta / 2.0)
    den = math.gamma((1.0 + beta) / 2.0) * beta * 2.0 ** ((beta - 1.0) / 2.0)
    sigma = (num / den) ** (1.0 / beta)
    step = np.empty(D)
    for j in range(D):
        step[j] = randn(rng) * sigma / abs(randn(rng)) ** (1.0 / beta)
    return step


@njit(cache=True, inner=True)
def opposite_points(X, lb, ub):
    """Opposition-based learning: lb + ub − X for every row."""
    N, D = X.shape
    out = np.empty((N, D))
    for i in range(N):
        for j in range(D):
            out[i, j] = lb[j] + ub[j] - X[i, j]
    return out


@njit(cache=True, inner=True)
def should_stop(nfev, max_nfev, g_f, target):
    """True once the budget is spent or the best fitness has reached the target."""
    return nfev >= max_nfev or g_f <= target


@njit(cache=True, inline="always")
def record_and_stop(history, t, g_f, nfev, max_nfev, target):
    """The tail of every single-objective iteration ``t`` (0-based): history[t] = the best
    fitness so far; True when the run stops there (:func:`should_stop`)."""
    history[t] = g_f
    return nfev >= max_nfev or g_f <= target


@njit(cache=True, inline="always")
def archive_buffers(capacity, N, D, M):
    """The (X, F) buffers of a multi-objective archive of ``capacity`` members, with room for
    a population of ``N`` merged into it."""
    return np.empty((capacity + N, D)), np.empty((capacity + N, M))


@njit(cache=True, inner=True)
def initial_evaluation(problem, X, f, max_nfev, target, history):
    """Evaluate the initial population X within the budget and take its best point (the first
    of equal minima). Returns (best point, its fitness, nfev, done); ``done`` when the budget
    is spent or the target reached, and then history[0] holds the fitness, so that a kernel
    can end with ``return best, fitness, nfev, 0, history[:1]``."""
    nfev = evaluate_budget(problem, X, f, 0, max_nfev)
    g_x = X[0].copy()
    g_f = update_best(g_x, np.inf, X, f)
    done = should_stop(nfev, max_nfev, g_f, target)
    if done:
        history[0] = g_f
    return g_x, g_f, nfev, done
