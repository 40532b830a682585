"""Fidelity of SMA (Li et al. 2020) to its source: each test checks an equation by hand, or a
behaviour that follows from the source's equations (and its authors' code) and would break if
one of them were implemented otherwise."""

import numpy as np

from eosma.objectives import Problem
from eosma.optim import minimize
from tests.optim.fidelity.common import runs
from tests.support.helpers import recording


def test_sma_relocates_on_the_box_diagonal():
    """Li et al. (2020) Eq. 2.7, X* = rand·(UB − LB) + LB with one scalar rand, as in the
    authors' SMA.m (``(ub-lb)*rand+lb``): every relocated agent lies on the box diagonal, so
    with z = 0.5 about half of the points evaluated after the first iteration have all
    coordinates equal (here lb = −ub). Any other move puts a point there with probability 0."""
    N, T, D = 20, 12, 6
    problem, seen = recording(lambda X: np.sum((X - 0.7) ** 2, axis=1), D, 5.0)
    minimize(problem, "SMA", seed=4, pop_size=N, max_iter=T, z=0.5)
    later = np.vstack(seen[1:])
    corner = np.all(np.abs(later) == 5.0, axis=1)
    diagonal = (np.ptp(later, axis=1) < 1e-12) & ~corner
    assert 0.35 < diagonal.mean() < 0.65
    assert not np.any(np.ptp(seen[0], axis=1) < 1e-12)  # the uniform initial population


def test_sma_contracts_towards_the_origin():
    """Eq. 2.1's second branch, X ← vc·X with vc ∈ [−b, b], b = 1 − t/T (SMA.m), shrinks
    coordinates multiplicatively towards 0: on the unshifted sphere (30-D, 30 agents, 500
    iterations) SMA ends at the exact optimum, on the same sphere shifted by 20 it does not."""
    plain = Problem.test_function("sphere", 30)
    shifted = Problem.test_function("sphere", 30, shift=np.full(30, 20.0))
    assert np.all(runs(plain, "SMA", range(3), pop_size=30, max_iter=500) < 1e-250)
    assert np.all(runs(shifted, "SMA", range(3), pop_size=30, max_iter=500) > 1e-6)
