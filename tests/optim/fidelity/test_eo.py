"""Fidelity of EO (Faramarzi et al. 2020) to its source: each test checks an equation by hand, or a
behaviour that follows from the source's equations (and its authors' code) and would break if
one of them were implemented otherwise."""


from eosma.objectives import Problem
from tests.optim.fidelity.common import runs


def test_eo_sphere_f1_matches_the_paper():
    """Faramarzi et al. (2020), KBS 191:105190, results on F1 (sphere, 30-D, [−100, 100]^30,
    30 particles, 500 iterations, defaults a1 = 2, a2 = 1, GP = 0.5): mean 3.32e-40. Our mean
    of four runs must be of that order (within a factor 100 either way)."""
    problem = Problem.test_function("sphere", 30)
    vals = runs(problem, "EO", range(4), pop_size=30, max_iter=500)
    assert 3.32e-42 < vals.mean() < 3.32e-38
