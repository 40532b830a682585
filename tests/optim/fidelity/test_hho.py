"""Fidelity of HHO (Heidari et al. 2019) to its source: each test checks an equation by hand, or a
behaviour that follows from the source's equations (and its authors' code) and would break if
one of them were implemented otherwise."""


from eosma.optim import minimize
from tests.optim.fidelity.common import F1, F5, mean_best


def test_hho_matches_published_sphere_and_rosenbrock():
    """HHO paper (Heidari et al. 2019), results on 30-D F1-F13 (30 hawks, 500 iterations): F1
    3.95e-97 ± 1.72e-96, F5 1.32e-2 ± 1.87e-2. The 5-run means must lie within four (F1) and
    one (F5) orders of magnitude; the rapid dives' extra points are counted."""
    m1 = mean_best(F1, "HHO", pop_size=30, max_iter=500)
    assert 3.95e-101 < m1 < 3.95e-93
    m5 = mean_best(F5, "HHO", pop_size=30, max_iter=500)
    assert 1.32e-3 < m5 < 1.32e-1
    res = minimize(F5, "HHO", seed=0, pop_size=30, max_iter=500)
    assert 30 * 500 < res.nfev < 1.6 * 30 * 500
