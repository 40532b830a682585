"""Fidelity of DE (Storn & Price 1997) to its source: each test checks an equation by hand, or a
behaviour that follows from the source's equations (and its authors' code) and would break if
one of them were implemented otherwise."""


import pytest

import eosma
from eosma.optim import minimize
from tests.optim.fidelity.common import central, is_rand1_mutant, pose_targets, recorder


# ---------------------------------------------------------------- DE
@pytest.mark.parametrize("cr", [1.0, 0.0])
def test_de_rand1_bin_trial_vectors(cr):
    """Storn & Price (1997) §2: mutant v = x_r1 + F·(x_r2 − x_r3), r1, r2, r3 distinct and
    ≠ i (Eq. 2), binomial crossover keeping coordinate rnbr(i) from v (Eqs. 3-4). With Cr = 1
    each first-generation trial is such a mutant; with Cr = 0 it differs from its target in
    exactly one coordinate, a mutant coordinate."""
    N, D = 8, 4
    X0 = central(N, D, 0)
    problem, batches = recorder(D, 10.0)  # |v| ≤ 2: no bound repair
    minimize(problem, "DE", seed=3, pop_size=N, max_iter=1, x0=X0, Cr=cr)
    assert [len(b) for b in batches] == [N, N]
    trials = batches[1]
    for i in range(N):
        if cr == 1.0:
            assert is_rand1_mutant(trials[i], X0, i)
        else:
            changed = trials[i] != X0[i]
            assert changed.sum() == 1
            assert is_rand1_mutant(trials[i], X0, i, mask=changed)


def test_de_pose_accuracy_of_table7():
    """EOSMA paper, Table 7 (scenario 2, pose, N = 100, max_t = 1000): DE mean 1.04e-13,
    worst 1.28e-12 over 100 targets. Three targets must come within 100× that worst."""
    for k, target in enumerate(pose_targets(3, 7)):
        res = eosma.solve_ik("paper7dof", target, method="DE", seed=k, max_failures=1)
        assert res.fitness < 1e-10
