"""Fidelity of GBO (Ahmadianfar et al. 2020) to its source: each test checks an equation by hand,
or a behaviour that follows from the source's equations (and its authors' code) and would break
if one of them were implemented otherwise."""


from tests.optim.fidelity.common import ik_fitness


def test_gbo_solves_every_table5_target(ik_targets):
    """EOSMA paper, Table 5: GBO mean 2.54e-13, worst 1.10e-11 over 100 targets. Every run must
    end below 1e-9. (Without the local escaping operator, pr = 0, runs stall near 1e-3.)"""
    assert ik_fitness(ik_targets, "GBO").max() < 1e-9
