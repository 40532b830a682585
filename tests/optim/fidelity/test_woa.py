"""Fidelity of WOA (Mirjalili & Lewis 2016) to its source: each test checks an equation by hand, or
a behaviour that follows from the source's equations (and its authors' code) and would break if
one of them were implemented otherwise."""


from eosma.objectives import Problem
from tests.optim.fidelity.common import F5, mean_best


def test_woa_rosenbrock_matches_published_mean():
    """WOA paper (Mirjalili & Lewis 2016), unimodal results: F5, 30 whales, 500 iterations,
    27.86558 ± 0.763626. The 5-run mean must lie within 1.0 of it. (Drawing one random whale
    per whale in Eq. 2.8 instead of the code's one per coordinate gives means of 7 to 12.)"""
    m = mean_best(F5, "WOA", pop_size=30, max_iter=500)
    assert abs(m - 27.86558) < 1.0


def test_woa_rastrigin_reaches_zero():
    """WOA paper, multimodal results: F9 (Rastrigin, 30-D), 30 whales, 500 iterations: 0 ± 0."""
    assert mean_best(Problem.test_function("rastrigin", 30), "WOA", pop_size=30,
                     max_iter=500) < 1e-10
