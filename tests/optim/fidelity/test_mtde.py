"""Fidelity of MTDE (Nadimi-Shahraki et al. 2020) to its source: each test checks an equation by
hand, or a behaviour that follows from the source's equations (and its authors' code) and would
break if one of them were implemented otherwise."""

import itertools
import math

import numpy as np

from eosma.objectives import Problem
from eosma.optim import minimize
from tests.optim.fidelity.common import central, recorder


# ---------------------------------------------------------------- MTDE
def test_mtde_first_generation_producers():
    """Nadimi-Shahraki et al. (2020): R-TVP wins at the start, so L-TVP and G-TVP get
    floor(0.2·N) individuals (Eqs. 3-4); L-TVP has no crossover; R-TVP and G-TVP keep
    (perm(i) mod D) + 1 parent coordinates (the code's matrix M); G-TVP's other coordinates
    are X̂_gbest + ca2·(x_r1 − x_r2) with ca2 = initial − (initial − final)·((T − 1)/T)^ln D
    (Eq. 11) and X̂_gbest the best initial point (the gbest history holds only it)."""
    N, D, T = 15, 20, 10  # D > N: no row keeps all coordinates
    X0 = central(N, D, 2)
    problem, batches = recorder(D, 100.0)
    minimize(problem, "MTDE", seed=5, pop_size=N, max_iter=T, x0=X0, max_nfev=2 * N)
    trials = batches[1]
    kept = (trials == X0).sum(axis=1)
    portion = math.floor(0.2 * N)
    assert (kept == 0).sum() == portion  # the L-TVP rows
    counts = kept[kept > 0]
    assert len(set(counts)) == len(counts) and counts.min() >= 1 and counts.max() <= N
    ca2 = 0.001 - (0.001 - 2.0) * ((T - 1) / T) ** math.log(D)
    g = X0[np.argmin(np.sum(X0**2, axis=1))]
    n_g = 0
    for i in np.flatnonzero(kept > 0):
        free = trials[i] != X0[i]
        n_g += any(np.allclose(trials[i][free], (g + ca2 * (X0[r1] - X0[r2]))[free],
                               rtol=0, atol=1e-12)
                   for r1, r2 in itertools.permutations(range(N), 2))
    assert n_g == portion


def test_mtde_evaluations_per_iteration():
    """MTDE.m: N initial evaluations, then FES = FES + N per generation."""
    p = Problem.test_function("ackley", 6)
    res = minimize(p, "MTDE", seed=2, pop_size=30, max_iter=45)
    assert res.nfev == 30 * 46 and res.nit == 45
