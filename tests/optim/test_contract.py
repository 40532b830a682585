"""The optimizer contract, checked for every single-objective algorithm in the registry."""


import numpy as np
import pytest

from eosma.objectives import Problem
from eosma.optim import get_algorithm, minimize
from eosma.optim.registry import importable_algorithms

ALGORITHMS = importable_algorithms(multiobjective=False)[0]


def recording(dim=6, bound=5.0):
    seen = []

    def f(X):
        seen.append(X.copy())
        return np.sum((X - 0.7) ** 2, axis=1)

    return Problem.from_callable(f, np.full(dim, -bound), np.full(dim, bound)), seen


@pytest.mark.parametrize("name", ALGORITHMS)
def test_spec_is_complete(name):
    spec = get_algorithm(name)
    assert spec.name == name
    assert spec.citation and spec.pop_size >= spec.min_pop_size and spec.max_iter >= 1
    assert all(np.isfinite(float(v)) for v in spec.params.values())


@pytest.mark.parametrize("name", ALGORITHMS)
def test_bounds_and_budget_kept(name):
    problem, seen = recording()
    res = minimize(problem, name, seed=1, pop_size=20, max_iter=40, max_nfev=517)
    points = np.vstack(seen)
    assert res.nfev == points.shape[0] <= 517
    assert np.all(points >= problem.lower) and np.all(points <= problem.upper)
    assert np.all(res.x >= problem.lower) and np.all(res.x <= problem.upper)
    assert res.fun == pytest.approx(float(np.sum((res.x - 0.7) ** 2)))
    assert np.all(np.diff(res.history) <= 0) and res.history[-1] == res.fun


@pytest.mark.parametrize("name", ALGORITHMS)
def test_nfev_counts_every_evaluation(name):
    problem, seen = recording()
    res = minimize(problem, name, seed=2, pop_size=20, max_iter=30)
    assert res.nfev == sum(len(x) for x in seen)
    assert res.nit <= 30


@pytest.mark.parametrize("name", ALGORITHMS)
def test_same_seed_same_result(name):
    problem = Problem.test_function("rastrigin", 6)
    a = minimize(problem, name, seed=5, pop_size=20, max_iter=50)
    b = minimize(problem, name, seed=5, pop_size=20, max_iter=50)
    c = minimize(problem, name, seed=6, pop_size=20, max_iter=50)
    np.testing.assert_array_equal(a.x, b.x)
    assert a.nfev == b.nfev
    assert not np.array_equal(a.x, c.x)


@pytest.mark.parametrize("name", ALGORITHMS)
def test_shifted_sphere_is_solved(name):
    """Every algorithm reaches 1e-2 on a shifted 5-D sphere in [−10, 10] within 20,000 evals."""
    problem = Problem.test_function("sphere", 5, bound=10.0, shift=[1.0, -2.0, 3.0, 0.5, -0.5])
    res = minimize(problem, name, seed=3, pop_size=40, max_iter=500, max_nfev=20_000)
    assert res.fun < 1e-2
