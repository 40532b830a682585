"""Fidelity of MOMPA (Zhong et al. 2022) to its source: each test checks an equation by hand, or a
behaviour that follows from the source's equations (and its authors' code) and would break if
one of them were implemented otherwise."""

import numpy as np

from eosma.optim import minimize_multi
from eosma.optim.baselines.mompa import elite_from_archive, pareto_memory
from tests.optim.fidelity.common import recording_mo, state


def test_mompa_memory_by_dominance():
    """The saved prey comes back only when its objective vector dominates the new one."""
    prey = np.array([[1.0], [2.0], [3.0]])
    old = np.array([[10.0], [20.0], [30.0]])
    F = np.array([[1.0, 1.0], [1.0, 2.0], [2.0, 2.0]])
    F_old = np.array([[0.5, 1.0], [2.0, 1.0], [3.0, 3.0]])  # dominates, incomparable, dominated
    pareto_memory(prey, F, old, F_old)
    np.testing.assert_array_equal(prey[:, 0], [10.0, 2.0, 3.0])
    np.testing.assert_array_equal(F, [[0.5, 1.0], [1.0, 2.0], [2.0, 2.0]])
    np.testing.assert_array_equal(old, prey)


def test_mompa_elite_rows_by_inverse_congestion():
    """Each Elite row is an archive member drawn with probability (1/N_i) / Σ(1/N_k): for
    congestion (1, 1, 2) that is (0.4, 0.4, 0.2)."""
    AX = np.array([[0.0], [1.0], [2.0], [9.0]])
    ranks = np.array([1, 1, 2, 7])
    elite = np.empty((40_000, 1))
    elite_from_archive(AX, 3, ranks, state(5), elite)
    freq = np.bincount(elite[:, 0].astype(int), minlength=3)[:3] / len(elite)
    np.testing.assert_allclose(freq, [0.4, 0.4, 0.2], atol=0.01)
    assert set(np.unique(elite)) <= {0.0, 1.0, 2.0}


def test_mompa_two_evaluations_per_iteration():
    """Faramarzi's loop evaluates the prey before and after the phase move: 2N per iteration."""
    problem, seen = recording_mo(lambda X: np.column_stack([X[:, 0], 1 - X[:, 0] + X[:, 1]]), 3)
    res = minimize_multi(problem, "MOMPA", seed=0, pop_size=7, max_iter=3, archive_size=5)
    assert res.nfev == 42 and res.nit == 3 and len(seen) == 6
