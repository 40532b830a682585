"""What several fidelity files share: recording problems, classic test problems, random targets,
the ZDT problems and fronts, and a stream state from a seed."""

from __future__ import annotations

import itertools

import numpy as np

import eosma
from eosma.objectives import Problem
from eosma.optim import minimize
from eosma.optim.rng import stream_state

F1 = Problem.test_function("sphere", 30)
F5 = Problem.test_function("rosenbrock", 30, shift=np.ones(30))


def state(seed=0):
    """The kernels' random stream state from ``seed``."""
    return stream_state(np.random.default_rng(seed))


def recorder(dim, bound, f=lambda X: np.sum(X * X, axis=1)):
    """A problem on [−bound, bound]^dim that keeps every batch it is asked to evaluate."""
    batches = []

    def g(X):
        batches.append(X.copy())
        return f(X)

    return Problem.from_callable(g, np.full(dim, -bound), np.full(dim, bound)), batches


def recording_mo(f, n, lb=0.0, ub=1.0):
    """A bi-objective problem on [lb, ub]^n that keeps every batch it is asked to evaluate."""
    seen = []

    def g(X):
        seen.append(X.copy())
        return f(X)

    return Problem.from_callable(g, np.full(n, lb), np.full(n, ub), n_obj=2), seen


def central(n, dim, seed, scale=1.0):
    return np.random.default_rng(seed).uniform(-scale, scale, (n, dim))


def is_rand1_mutant(u, P, exclude, F=0.5, mask=None):
    """u (on ``mask``) equals P[r1] + F·(P[r2] − P[r3]) for distinct r1, r2, r3 ≠ exclude."""
    mask = np.ones(u.shape, bool) if mask is None else mask
    others = [k for k in range(len(P)) if k != exclude]
    for r1, r2, r3 in itertools.permutations(others, 3):
        v = P[r1] + F * (P[r2] - P[r3])
        if np.allclose(u[mask], v[mask], rtol=0, atol=1e-12):
            return True
    return False


def runs(problem, method, seeds, **kw):
    """Final fitness of one run per seed."""
    return np.array([minimize(problem, method, seed=s, **kw).fun for s in seeds])


def mean_best(problem, method, seeds=5, **kw):
    return float(np.mean([minimize(problem, method, seed=s, **kw).fun for s in range(seeds)]))


def pose_targets(n, seed):
    arm = eosma.get_robot("paper7dof")
    rng = np.random.default_rng(seed)
    return [arm.fk(arm.random_q(rng)) for _ in range(n)]


def ik_fitness(targets, method, **params):
    return np.array([eosma.solve_ik("paper7dof", t, method=method, seed=k, max_failures=1,
                                    **params).fitness for k, t in enumerate(targets)])


def zdt(kind, n=5):
    """ZDT1 (kind 1) or ZDT2 on [0, 1]^n, and the list of batches it has evaluated."""
    seen = []

    def f(X):
        seen.append(X.copy())
        g = 1 + 9 * X[:, 1:].mean(axis=1)
        h = 1 - np.sqrt(X[:, 0] / g) if kind == 1 else 1 - (X[:, 0] / g) ** 2
        return np.column_stack([X[:, 0], g * h])

    return Problem.from_callable(f, np.zeros(n), np.ones(n), n_obj=2), seen


def zdt_front(kind):
    """500 points of the true front of ZDT1 / ZDT2."""
    x = np.linspace(0, 1, 500)
    return np.column_stack([x, 1 - np.sqrt(x) if kind == 1 else 1 - x**2])
