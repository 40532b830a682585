"""Fidelity of GBO (Ahmadianfar et al. 2020) to its source: each test checks an equation by hand,
or a behaviour that follows from the source's equations (and its authors' code) and would break
if one of them were implemented otherwise."""

import numpy as np
import pytest

import eosma


@pytest.fixture(scope="module")
def ik_targets():
    arm = eosma.get_robot("paper7dof")
    rng = np.random.default_rng(7)
    return [arm.fk(arm.random_q(rng))[:3, 3] for _ in range(6)]


def ik_fitness(targets, method, **params):
    return np.array([eosma.solve_ik("paper7dof", t, method=method, seed=k, max_failures=1,
                                    **params).fitness for k, t in enumerate(targets)])


def test_gbo_solves_every_table5_target(ik_targets):
    """EOSMA paper, Table 5: GBO mean 2.54e-13, worst 1.10e-11 over 100 targets. Every run must
    end below 1e-9. (Without the local escaping operator, pr = 0, runs stall near 1e-3.)"""
    assert ik_fitness(ik_targets, "GBO").max() < 1e-9
