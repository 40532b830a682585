"""Fidelity of I-GWO (Nadimi-Shahraki et al. 2021) to its source: each test checks an equation by
hand, or a behaviour that follows from the source's equations (and its authors' code) and would
break if one of them were implemented otherwise."""


from eosma.objectives import Problem
from eosma.optim import minimize
from tests.optim.fidelity.common import ik_fitness


def test_igwo_evaluates_2n_per_iteration_and_matches_table5(ik_targets):
    """I-GWO (Nadimi-Shahraki et al. 2021), Algorithm 1: N initial evaluations, then the GWO
    and the DLH candidate of every wolf, 2N per iteration. EOSMA paper, Table 5: IGWO mean
    2.84e-3 (best 3.86e-5, worst 1.35e-2); the mean over the targets must lie within one order
    of magnitude."""
    res = minimize(Problem.test_function("sphere", 5), "IGWO", seed=0, pop_size=12,
                   max_iter=37)
    assert res.nfev == 12 + 2 * 12 * 37 and res.nit == 37
    m = ik_fitness(ik_targets, "IGWO").mean()
    assert 2.84e-4 < m < 2.84e-2
