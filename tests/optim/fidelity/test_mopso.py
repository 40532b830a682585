"""Fidelity of MOPSO (Coello Coello et al. 2004) to its source: each test checks an equation by
hand, or a behaviour that follows from the source's equations (and its authors' code) and would
break if one of them were implemented otherwise."""

import numpy as np

from eosma.optim import minimize_multi
from eosma.optim.indicators import igd
from tests.optim.fidelity.common import zdt, zdt_front


def test_mopso_mutation_schedule():
    """Yarpiz mopso.m: pm = (1 − (t − 1)/(T − 1))^(1/μ); each particle is mutated with
    probability pm, the mutant differs in one coordinate, by at most pm·(ub − lb), and is
    evaluated as an extra point. μ = 0.5, T = 5: pm = 1, 0.5625, 0.25, 0.0625, 0."""
    N, T = 400, 5
    problem, seen = zdt(1)
    minimize_multi(problem, "MOPSO", seed=3, pop_size=N, max_iter=T, mu=0.5)
    pm = (1 - np.arange(T) / (T - 1)) ** 2
    assert len(seen[0]) == N  # the initial swarm
    batches = seen[1:]
    k = 0
    for t in range(T):
        moved = batches[k]
        k += 1
        if pm[t] == 0:
            continue
        mutants = batches[k]
        k += 1
        assert abs(len(mutants) - N * pm[t]) < 4 * np.sqrt(N * pm[t] * (1 - pm[t])) + 1
        for m in mutants:  # one coordinate off some moved particle, within the range
            diff = np.abs(moved - m)
            ok = ((diff > 0).sum(axis=1) <= 1) & (diff.max(axis=1) <= pm[t] + 1e-12)
            assert ok.any()
    assert k == len(batches)


def test_mopso_yarpiz_demo_zdt1():
    """Yarpiz mopso.m demo: ZDT1 with 5 variables, 200 particles, 200 iterations, repository
    100. The front must be reached and covered (IGD < 0.02 to 500 points of the true front;
    measured here 0.008-0.01)."""
    problem, _ = zdt(1)
    res = minimize_multi(problem, "MOPSO", seed=0, pop_size=200, max_iter=200,
                         archive_size=100)
    assert igd(res.F, zdt_front(1)) < 0.02
    assert res.F[:, 0].max() > 0.9 and res.F[:, 0].min() < 0.05
