import subprocess
import sys

import numpy as np
import pytest

from eosma.objectives import Problem
from eosma.optim import algorithm_names, get_algorithm, minimize


def recording_sphere(dim=5, bound=10.0):
    seen = []

    def f(X):
        seen.append(X.copy())
        return np.sum((X - 1.5) ** 2, axis=1)

    return Problem.from_callable(f, np.full(dim, -bound), np.full(dim, bound)), seen


def test_every_evaluated_point_is_inside_the_box():
    problem, seen = recording_sphere()
    res = minimize(problem, seed=3, pop_size=20, max_iter=60, a1=2.0, q=1.0)
    points = np.vstack(seen)
    assert points.shape[0] == res.nfev
    assert np.all(points >= problem.lower) and np.all(points <= problem.upper)


@pytest.mark.parametrize(("preset", "expected"), [("scenario1", 25_000), ("scenario2", 200_000)])
def test_budget_of_the_paper_scenarios(preset, expected):
    problem = Problem.test_function("sphere", 7)
    res = minimize(problem, seed=1, preset=preset)
    assert res.nfev == expected
    spec = get_algorithm("EOSMA")
    settings = spec.resolve(preset, {})
    assert spec.budget(settings["pop_size"], settings["max_iter"], settings) == expected


@pytest.mark.parametrize("max_nfev", [1, 37, 1234])
def test_max_nfev_is_never_exceeded(max_nfev):
    problem, seen = recording_sphere()
    res = minimize(problem, seed=2, pop_size=10, max_iter=500, max_nfev=max_nfev)
    assert res.nfev == max_nfev == sum(len(x) for x in seen)


def test_same_seed_same_result_and_other_seed_differs():
    problem = Problem.test_function("rastrigin", 7)
    a = minimize(problem, seed=7, pop_size=30, max_iter=100)
    b = minimize(problem, seed=7, pop_size=30, max_iter=100)
    c = minimize(problem, seed=8, pop_size=30, max_iter=100)
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.history, b.history)
    assert not np.array_equal(a.x, c.x)


def test_same_seed_same_result_across_processes():
    code = ("from eosma.optim import minimize; from eosma.objectives import Problem;"
            "r = minimize(Problem.test_function('rastrigin', 7), seed=7, pop_size=30, "
            "max_iter=100); print(repr(r.x.tolist()))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    here = minimize(Problem.test_function("rastrigin", 7), seed=7, pop_size=30, max_iter=100)
    assert out == repr(here.x.tolist())


def test_history_is_best_so_far_and_ends_at_fun():
    res = minimize(Problem.test_function("ackley", 7), seed=4, pop_size=30, max_iter=200)
    assert len(res.history) == res.nit == 200
    assert np.all(np.diff(res.history) <= 0)
    assert res.history[-1] == res.fun


def test_early_stop_at_target_fitness():
    res = minimize(Problem.test_function("sphere", 7), seed=5, preset="scenario1",
                   target_fitness=1e-8)
    assert res.fun <= 1e-8
    assert res.nit < 500 and res.nfev == res.nit * 50
    assert "target" in res.message


@pytest.mark.parametrize(("name", "dim", "tol"), [("sphere", 10, 1e-30), ("rastrigin", 3, 1e-12)])
def test_solves_classic_functions(name, dim, tol):
    shift = np.linspace(-1.0, 1.3, dim)
    problem = Problem.test_function(name, dim, shift=shift)
    res = minimize(problem, seed=11, pop_size=50, max_iter=1000, q=1.0, a1=2.0)
    assert res.fun < tol
    np.testing.assert_allclose(res.x, shift, atol=1e-6)


def test_nan_from_a_python_objective_is_never_chosen():
    def f(X):
        out = np.sum(X**2, axis=1)
        out[X[:, 0] < 0] = np.nan
        return out

    res = minimize(Problem.from_callable(f, [-1, -1], [1, 1]), seed=0, pop_size=10,
                   max_iter=50)
    assert np.isfinite(res.fun) and res.x[0] >= 0


def test_errors_are_clear():
    problem = Problem.test_function("sphere", 3)
    with pytest.raises(ValueError, match="unknown algorithm"):
        minimize(problem, method="NOPE")
    with pytest.raises(ValueError, match="no parameter"):
        minimize(problem, zz=1.0)
    with pytest.raises(ValueError, match="no preset"):
        minimize(problem, preset="scenario9")
    with pytest.raises(ValueError, match=r"pop_size must be an integer in \[3, "):
        minimize(problem, pop_size=1)
    with pytest.raises(ValueError, match="lower"):
        Problem.from_callable(lambda X: X[:, 0], [1.0], [0.0])
    with pytest.raises(ValueError, match="finite"):
        Problem.from_callable(lambda X: X[:, 0], [np.nan], [0.0])
    with pytest.raises(ValueError, match="returned 1 values"):
        minimize(Problem.from_callable(lambda X: np.zeros(1), [0, 0], [1, 1]), pop_size=5,
                 max_iter=2)


def test_registry_has_eosma():
    assert "EOSMA" in algorithm_names()
    assert get_algorithm("eosma").name == "EOSMA"
