"""Fidelity of PSOGSA (Mirjalili & Hashim 2010) to its source: each test checks an equation by
hand, or a behaviour that follows from the source's equations (and its authors' code) and would
break if one of them were implemented otherwise."""


from tests.optim.fidelity.common import ik_fitness


def test_psogsa_solves_every_table5_target(ik_targets):
    """EOSMA paper, Table 5: PSOGSA mean 1.57e-13, worst 3.13e-13 over 100 targets. Every run
    must end below 1e-9 with the original random inertia weight; reading Table 3's "w [1, 0]"
    as a linear decrease instead loses targets to premature convergence (and so does GSA's
    printed force law, ``gsa_force=1``, in place of the released code's)."""
    assert ik_fitness(ik_targets, "PSOGSA").max() < 1e-9
    assert ik_fitness(ik_targets, "PSOGSA", w_linear=1.0).max() > 1e-6
