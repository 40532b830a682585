"""Fidelity of CoDE (Wang et al. 2011) to its source: each test checks an equation by hand, or a
behaviour that follows from the source's equations (and its authors' code) and would break if
one of them were implemented otherwise."""


import numpy as np

from eosma.objectives import Problem
from eosma.optim import minimize
from tests.optim.fidelity.common import central, is_rand1_mutant, recorder


# ---------------------------------------------------------------- CODE
def test_code_centroid_opposition_and_selection():
    """Rahnamayan et al. (2014): centroid opposite X̆_i = 2M − X_i (M the population mean),
    redrawn in [a_j, M_j] below a_j = min_i x_ij and in [M_j, b_j] above b_j = max_i x_ij;
    ODE's initialisation (Rahnamayan et al. 2008, Algorithm 1) evaluates P0 and OP0 and keeps
    the N fittest, from which the first DE/rand/1 trials are built."""
    N, D = 10, 3
    X0 = central(N, D, 1) ** 3  # skewed: some opposites leave the population's box
    problem, batches = recorder(D, 10.0)
    minimize(problem, "CODE", seed=4, pop_size=N, max_iter=1, x0=X0, Jr=0.0, Cr=1.0)
    assert [len(b) for b in batches] == [N, N, N]
    opp = batches[1]
    M, a, b = X0.mean(axis=0), X0.min(axis=0), X0.max(axis=0)
    raw = 2.0 * M - X0
    inside = (raw >= a) & (raw <= b)
    above, below = raw > b, raw < a
    assert inside.any() and above.any() and below.any()
    np.testing.assert_allclose(opp[inside], raw[inside], rtol=0, atol=1e-14)
    assert np.all((opp >= M) & (opp <= b) | ~above)
    assert np.all((opp >= a) & (opp <= M) | ~below)
    # the N fittest of P0 ∪ OP0, sorted (stable), are the parents of the first trials
    union = np.vstack([X0, opp])
    S = union[np.argsort(np.sum(union**2, axis=1), kind="stable")[:N]]
    for i in range(N):
        assert is_rand1_mutant(batches[2][i], S, i)


def test_code_generation_jumping_rate():
    """ODE Algorithm 1 with jumping rate Jr: after the 2N evaluations of the opposition-based
    initialisation, Jr = 0 never jumps (N per iteration) and Jr = 1 jumps every iteration
    (2N per iteration); Table 3's Jr = 0.3 lies between."""
    p = Problem.test_function("rastrigin", 5)
    N, T = 20, 30
    counts = [minimize(p, "CODE", seed=1, pop_size=N, max_iter=T, Jr=jr).nfev
              for jr in (0.0, 0.3, 1.0)]
    assert counts[0] == 2 * N + N * T
    assert counts[2] == 2 * N + 2 * N * T
    assert counts[0] < counts[1] < counts[2]
