"""Fidelity of GWO (Mirjalili et al. 2014) to its source: each test checks an equation by hand, or
a behaviour that follows from the source's equations (and its authors' code) and would break if
one of them were implemented otherwise."""


from tests.optim.fidelity.common import F1, mean_best


def test_gwo_sphere_matches_published_mean():
    """GWO paper (Mirjalili et al. 2014), Table 5: F1, 30 wolves, 500 iterations, mean 6.59e-28.
    The 5-run mean must lie within two orders of magnitude of it."""
    m = mean_best(F1, "GWO", pop_size=30, max_iter=500)
    assert 6.59e-30 < m < 6.59e-26
