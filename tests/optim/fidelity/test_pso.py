"""Fidelity of PSO (Kennedy & Eberhart 1995; Shi & Eberhart 1998) to its source: each test checks
an equation by hand, or a behaviour that follows from the source's equations (and its authors'
code) and would break if one of them were implemented otherwise."""


from tests.optim.fidelity.common import F1, mean_best


def test_pso_matches_gwo_paper_pso():
    """GWO paper, Table 5: PSO on F1 (30 particles, 500 iterations) 1.36e-4 ± 2.02e-4, run with
    the authors' PSO.m (Vmax = 6, w 0.9 → 0.2, c1 = c2 = 2); v_max = 6/200 of the range here.
    The 5-run mean must lie within one order of magnitude."""
    m = mean_best(F1, "PSO", pop_size=30, max_iter=500, w_min=0.2, v_max=6 / 200)
    assert 1.36e-5 < m < 1.36e-3
