"""Fidelity of FA (Yang 2009) to its source: each test checks an equation by hand, or a behaviour
that follows from the source's equations (and its authors' code) and would break if one of them
were implemented otherwise."""

import numpy as np

from eosma.optim import minimize
from tests.support.helpers import recording


def test_fa_move_is_the_attractiveness_equation():
    """Yang (2009), SAGA: x_i ← x_i + β0·exp(−γ·r_ij²)·(x_j − x_i) + α·(rand − 1/2), toward
    the brighter firefly only. With α = 0 the second batch is exact: the brighter firefly
    stays, the other moves by β = exp(−r²) (and by (β0 − β_min)·exp(−r²) + β_min with
    ``fa_ndim.m``'s β_min). The population comes back ranked, brightest first."""
    sphere = lambda X: np.sum(X**2, axis=1)  # noqa: E731
    x0 = np.array([[1.0, 0.5], [0.3, -0.2]])  # the second row is brighter
    r2 = np.sum((x0[0] - x0[1]) ** 2)
    for beta_min, beta in ((0.0, np.exp(-r2)), (0.2, 0.8 * np.exp(-r2) + 0.2)):
        problem, seen = recording(sphere, 2, 5.0)
        minimize(problem, "FA", seed=0, pop_size=2, max_iter=2, x0=x0, alpha=0.0,
                 beta_min=beta_min)
        assert [len(b) for b in seen] == [2, 2]  # N evaluations per iteration
        np.testing.assert_array_equal(seen[1][0], x0[1])
        np.testing.assert_allclose(seen[1][1], x0[0] * (1 - beta) + x0[1] * beta, rtol=1e-14)


def test_fa_with_gamma_zero_lands_on_the_next_brighter_firefly():
    """γ = 0, β0 = 1, α = 0: every attraction is a jump onto x_j. Firefly i moves toward every
    brighter j in rank order (Yang's ``fa_ndim.m`` loop), so it ends on the firefly ranked just
    above it: the next population is the ranked one shifted down by one place, the brightest
    twice. (A move toward the brightest only would put them all on the best.)"""
    N, D = 7, 3
    problem, seen = recording(lambda X: np.sum(X**2, axis=1), D, 5.0)
    minimize(problem, "FA", seed=2, pop_size=N, max_iter=2, alpha=0.0, gamma=0.0)
    ranked = seen[0][np.argsort(np.sum(seen[0] ** 2, axis=1), kind="stable")]
    np.testing.assert_array_equal(seen[1], np.vstack([ranked[:1], ranked[:-1]]))


def test_fa_random_step_is_box_scaled_and_decays_geometrically():
    """Yang's code: the random term is α_t·(rand − 1/2)·(ub − lb), α_t = α0·θ^t (α0 = 0.2,
    θ = 0.97). With the attraction switched off (γ huge and β_min = 0, so β = 0) the fainter
    of two fireflies takes one uniform step per iteration whose half-width is
    α_t·(ub − lb)/2; its largest coordinate over 4000 dimensions recovers α_t to 0.5 %.
    The brightest does not move."""
    D, T, bound = 4000, 5, 100.0
    problem, seen = recording(lambda X: np.sum(X**2, axis=1), D, bound)
    x0 = np.random.default_rng(1).uniform(-1.0, 1.0, (2, D))
    minimize(problem, "FA", seed=4, pop_size=2, max_iter=T + 1, x0=x0, gamma=1e300,
             beta_min=0.0)
    for t in range(1, T + 1):
        prev, new = seen[t - 1], seen[t]
        f = np.sum(prev**2, axis=1)
        best, other = (0, 1) if f[0] <= f[1] else (1, 0)
        np.testing.assert_array_equal(new[0], prev[best])
        step = new[1] - prev[other]
        alpha_t = np.max(np.abs(step)) / bound  # half-width α_t·(2·bound)/2
        assert abs(alpha_t / (0.2 * 0.97**t) - 1.0) < 5e-3, t
