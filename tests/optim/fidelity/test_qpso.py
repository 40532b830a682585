"""Fidelity of QPSO (Sun et al. 2004) to its source: each test checks an equation by hand, or a
behaviour that follows from the source's equations (and its authors' code) and would break if
one of them were implemented otherwise."""

import numpy as np

from eosma.optim import minimize
from tests.support.helpers import recording


def _worse_every_call():
    """An objective whose value grows with every call: nothing after the first batch is ever
    an improvement, so personal bests / food sources stay where they started."""
    calls = [0]

    def f(X):
        value = float(calls[0])
        calls[0] += 1
        return np.full(X.shape[0], value)

    return f


def test_qpso_samples_the_double_exponential_with_the_linear_beta_schedule():
    """Sun, Xu, Feng (2004, CIS): x = p ± β·|mbest − x|·ln(1/u), β falling linearly from 1.0
    to 0.5 (β_t = 0.5·(T − t)/T + 0.5). With pBest frozen at X0 and gBest = X0[0], particle 0's
    attractor is p = gBest, so r = |x_t − gBest| / |mbest − x_{t−1}| is β_t·ln(1/u): its median
    is β_t·ln 2 in every iteration (u uniform), and the sign is + or − with probability 1/2."""
    D, T = 4000, 8
    problem, seen = recording(_worse_every_call(), D, 1e6)
    x0 = np.random.default_rng(0).uniform(-1.0, 1.0, (2, D))
    res = minimize(problem, "QPSO", seed=1, pop_size=2, max_iter=T, x0=x0)
    assert [len(b) for b in seen] == [2] + [1] * (2 * T)  # X0, then one particle at a time
    assert res.nfev == 2 + 2 * T
    g, mbest = x0[0], x0.mean(axis=0)
    prev = x0[0]
    for t in range(1, T + 1):
        x = seen[1 + 2 * (t - 1)][0]  # particle 0 in iteration t
        r = np.abs(x - g) / np.abs(mbest - prev)
        beta = 0.5 * (T - t) / T + 0.5
        assert abs(np.median(r) / (beta * np.log(2.0)) - 1.0) < 0.1, t
        assert 0.45 < np.mean(x > g) < 0.55
        prev = x


def test_qpso_particles_contract_onto_gbest_when_pbest_agree():
    """With every pBest equal to gBest (here: all rows of X0 equal), mbest = p = gBest and a
    particle at that point cannot move (|mbest − x| = 0): QPSO evaluates the same point again
    and again (up to the rounding of φ·x + (1 − φ)·x). A velocity-based PSO would keep moving
    through its inertia."""
    D = 5
    problem, seen = recording(lambda X: np.sum(X**2, axis=1), D, 5.0)
    x0 = np.tile(np.array([0.3, -1.2, 2.0, 0.0, 4.5]), (4, 1))
    minimize(problem, "QPSO", seed=0, pop_size=4, max_iter=5, x0=x0)
    np.testing.assert_allclose(np.vstack(seen), np.tile(x0[0], (4 + 4 * 5, 1)), atol=1e-14)
