"""Fidelity of MRFO (Zhao et al. 2020) to its source: each test checks an equation by hand, or a
behaviour that follows from the source's equations (and its authors' code) and would break if
one of them were implemented otherwise."""

import numpy as np

from eosma.objectives import Problem
from eosma.optim import minimize
from tests.optim.fidelity.common import runs
from tests.support.helpers import recording


def test_mrfo_batches_and_somersault_contraction():
    """MRFO.m: N initial evaluations, then per iteration the N chain/cyclone moves and the N
    somersaults (Eq. 8, x + S(r2·x_best − r3·x)). With x_best near 0 the somersault scales x
    by (1 − S·r3), so on the unshifted sphere (30-D, 30 rays, 500 iterations) MRFO reaches the
    exact optimum 0."""
    problem, seen = recording(lambda X: np.sum(X**2, axis=1), 4, 5.0)
    res = minimize(problem, "MRFO", seed=0, pop_size=10, max_iter=7)
    assert [len(b) for b in seen] == [10] * 15
    assert res.nfev == 150 and res.nit == 7
    plain = Problem.test_function("sphere", 30)
    assert np.all(runs(plain, "MRFO", range(3), pop_size=30, max_iter=500) == 0.0)
