"""Fidelity of MPA (Faramarzi et al. 2020) to its source: each test checks an equation by hand, or
a behaviour that follows from the source's equations (and its authors' code) and would break if
one of them were implemented otherwise."""

import numpy as np

from eosma.objectives import Problem
from eosma.optim import minimize
from tests.optim.fidelity.common import runs
from tests.support.helpers import recording


def test_mpa_sphere_f1_matches_the_paper():
    """Faramarzi et al. (2020), ESWA 152:113377, results on F1 (sphere, 50-D, [−100, 100]^50,
    25 prey, 500 iterations, P = 0.5, FADs = 0.2): mean 3.2715e-21. Our mean of three runs
    must be of that order (within a factor 100 either way)."""
    problem = Problem.test_function("sphere", 50)
    vals = runs(problem, "MPA", range(3), pop_size=25, max_iter=500)
    assert 3.27e-23 < vals.mean() < 3.27e-19


def test_mpa_evaluates_twice_per_iteration():
    """MPA.m evaluates the prey before and after the phase move: 2N points per iteration,
    no separate initial evaluation."""
    problem, seen = recording(lambda X: np.sum(X**2, axis=1), 4, 5.0)
    res = minimize(problem, "MPA", seed=0, pop_size=12, max_iter=9)
    assert [len(b) for b in seen] == [12] * 18
    assert res.nfev == 216 and res.nit == 9
