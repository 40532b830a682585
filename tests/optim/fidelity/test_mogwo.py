"""Fidelity of MOGWO (Mirjalili et al. 2016) to its source: each test checks an equation by hand,
or a behaviour that follows from the source's equations (and its authors' code) and would break
if one of them were implemented otherwise."""

import numpy as np

from eosma.optim import minimize_multi
from eosma.optim.baselines._grid import (
    member_probabilities,
)
from eosma.optim.baselines.mogwo import select_leaders
from eosma.optim.indicators import igd
from tests.optim.fidelity.common import state, zdt, zdt_front


def test_mogwo_leaders_exclude_each_other():
    """MOGWO.m: delta from the archive, beta from the archive without delta, alpha from the
    archive without both (rep2, rep3), each by n^(−β) roulette on its reduced archive; with two
    members alpha comes from the whole archive, with one all three coincide."""
    idx = np.array([0, 0, 0, 5, 7], dtype=np.int64)
    act = np.ones(5, dtype=np.bool_)
    rng = state(2)
    n = 30_000
    joint = np.zeros((5, 5))
    for _ in range(n):
        d, b, a = select_leaders(idx, 5, act, 4.0, rng)
        assert d != b and a != d and a != b
        joint[d, b] += 1
    p_d = member_probabilities(idx, 5, np.ones(5, dtype=np.bool_), 4.0, True)
    expected = np.zeros((5, 5))
    for d in range(5):
        mask = np.ones(5, dtype=np.bool_)
        mask[d] = False
        expected[d] = p_d[d] * member_probabilities(idx, 5, mask, 4.0, True)
    np.testing.assert_allclose(joint / n, expected, atol=0.012)
    pairs = {select_leaders(idx, 2, act, 4.0, rng) for _ in range(200)}
    assert all(d != b for d, b, _ in pairs) and any(a in (d, b) for d, b, a in pairs)
    assert select_leaders(idx, 1, act, 4.0, rng) == (0, 0, 0)


def test_mogwo_demo_zdt1_and_budget():
    """MOGWO.m evaluates the pack once before the loop and once per iteration. Settings of
    the MOGWO/MODA/MOALO demos (100 agents, 100 iterations, archive 100) on ZDT1 and ZDT2,
    5 variables: IGD < 0.03 (measured here 0.010-0.015)."""
    for kind in (1, 2):
        problem, seen = zdt(kind)
        res = minimize_multi(problem, "MOGWO", seed=1, pop_size=100, max_iter=100)
        assert [len(b) for b in seen] == [100] * 101 and res.nfev == 10_100
        assert igd(res.F, zdt_front(kind)) < 0.03
