"""Fidelity of CMA-ES and IPOP-CMA-ES to Hansen's tutorial (arXiv:1604.00772), Auger & Hansen
(2005) and pycma, the reference implementation (the tests that need ``cma`` are skipped
without it; it is in the ``test`` extra)."""

import itertools
import math

import numpy as np
import pytest

from eosma.objectives import Problem
from eosma.optim import minimize
from eosma.optim.base import initial_population
from eosma.optim.baselines._cma_ops import from_box, strategy, to_box
from tests.support.helpers import recording


@pytest.mark.parametrize("lam, n", [(4, 2), (9, 7), (10, 10), (50, 7), (100, 7), (13, 30)])
def test_weights_and_rates_are_table_1(lam, n):
    """Table 1: positive weights sum to 1, negative ones to −min(α_μ⁻, α_μeff⁻, α_posdef⁻),
    and the learning rates; pycma's RecombinationWeights, finalised with our c_1 and c_μ,
    gives the same weights (pycma's own c_μ adds 1/4 to the numerator: not compared)."""
    w, mu, mueff, cs, ds, cc, c1, cmu = strategy(lam, n)
    raw = np.log((lam + 1) / 2) - np.log(np.arange(1, lam + 1))
    pos = raw[raw > 0]
    assert mu == lam // 2 and mueff == pytest.approx(pos.sum() ** 2 / (pos**2).sum())
    assert w[:mu].sum() == pytest.approx(1.0) and np.all(np.diff(w) < 0)
    assert c1 == pytest.approx(2 / ((n + 1.3) ** 2 + mueff))
    assert cmu == pytest.approx(min(1 - c1, 2 * (mueff - 2 + 1 / mueff) / ((n + 2) ** 2 + mueff)))
    assert cs == pytest.approx((mueff + 2) / (n + mueff + 5))
    assert cc == pytest.approx((4 + mueff / n) / (n + 4 + 2 * mueff / n))
    assert ds == pytest.approx(1 + 2 * max(0, math.sqrt((mueff - 1) / (n + 1)) - 1) + cs)
    cma = pytest.importorskip("cma")
    ref = cma.recombination_weights.RecombinationWeights(lam)
    ref.finalize_negative_weights(n, c1, cmu)
    np.testing.assert_allclose(w, np.asarray(ref), rtol=1e-12, atol=1e-15)


def test_box_transform_is_pycmas():
    """pycma's default BoundTransform for bounds [0, 1] and its inverse."""
    cma = pytest.importorskip("cma")
    tf = cma.transformations.BoxConstraintsLinQuadTransformation([[0.0, 1.0]])
    y = np.concatenate([np.linspace(-7, 8, 3001), np.random.default_rng(0).normal(0, 3, 500)])
    ours = np.array([to_box(v) for v in y])
    np.testing.assert_allclose(ours, tf(y.copy()), rtol=0, atol=1e-14)
    z = np.linspace(0, 1, 1001)
    back = np.array([from_box(v) for v in z])
    np.testing.assert_allclose([to_box(v) for v in back], z, atol=1e-14)
    np.testing.assert_allclose(back, tf.inverse(z.copy()), atol=1e-12)


def test_cma_es_batches_and_stopping():
    """N initial evaluations (the mean is X0's best), then λ = N per generation; the run ends
    when a stopping rule of Auger & Hansen fires (here TolFun on a converged sphere), before
    max_iter and the budget."""
    problem, seen = recording(lambda X: np.sum((X - 0.3) ** 2, axis=1), 5, 2.0)
    res = minimize(problem, "CMA-ES", seed=0, pop_size=8, max_iter=5000)
    sizes = [len(b) for b in seen]
    assert set(sizes) == {8} and res.nfev == 8 * (res.nit + 1)
    assert res.nit < 5000 and res.fun < 1e-11
    first = seen[0][np.argmin(np.sum((seen[0] - 0.3) ** 2, axis=1))]
    spread = np.abs(seen[1] - first).max()
    assert 0.05 < spread < 3.0  # σ0 = 0.3 of the range 4 around X0's best


def test_ipop_doubles_the_population_within_the_budget():
    """IPOP: each restart doubles λ (Auger & Hansen 2005) and all runs together spend
    N·(max_iter + 1) evaluations, a CMA-ES run's budget; rastrigin makes it restart."""
    problem, seen = recording(
        lambda X: 10 * X.shape[1] + np.sum(X**2 - 10 * np.cos(2 * np.pi * X), axis=1), 4, 5.12)
    res = minimize(problem, "IPOP-CMA-ES", seed=1, pop_size=6, max_iter=3000)
    sizes = [len(b) for b in seen]
    assert res.nfev == sum(sizes) == 6 * 3001
    grown = sorted(set(sizes[1:-1]))
    assert grown[:4] == [6, 12, 24, 48]
    assert all(a <= b for a, b in itertools.pairwise(sizes[1:-1]))
    assert res.fun < 1e-8  # the global optimum after a few restarts


def test_an_optimum_on_the_bound_is_reached():
    """The quadratic ends of the transformation let the search converge onto a bound, as the
    IK optimum at a joint limit needs: the sphere centred on the corner lb."""
    problem = Problem.test_function("sphere", 6, bound=1.0, shift=np.full(6, -1.0))
    res = minimize(problem, "CMA-ES", seed=3, pop_size=10, max_iter=3000)
    assert res.fun < 1e-12 and np.all(res.x >= -1.0)


def _pycma_run(cma, problem, lam, sigma0, budget, rng):
    """pycma under the same protocol as ours: X0's best is x0 (normalised box, its default
    BoundTransform on [0, 1]), the λ evaluations of X0 counted in the budget."""
    lb, ub = problem.lower, problem.upper
    X0 = initial_population(rng, problem, lam, None)
    f0 = problem(X0)
    best = float(f0.min())
    es = cma.CMAEvolutionStrategy((X0[np.argmin(f0)] - lb) / (ub - lb), sigma0, {
        "popsize": lam, "bounds": [0, 1], "maxfevals": budget - lam, "verbose": -9,
        "verb_log": 0, "seed": int(rng.integers(1, 2**31 - 1))})
    while not es.stop():
        U = es.ask()
        f = problem(lb + np.array(U) * (ub - lb))
        best = min(best, float(f.min()))
        es.tell(U, f.tolist())
    return best


@pytest.mark.slow
@pytest.mark.parametrize("name, budget", [("sphere", 6000), ("rosenbrock", 10_000),
                                          ("rastrigin", 6000)])
def test_final_fitness_agrees_with_pycma(name, budget):
    """30 runs each, 7-D, λ = 4 + ⌊3 ln 7⌋ = 9, σ0 = 0.3 of the range, equal budgets: the
    median final fitness in the same class (both below 1e-8, or within a factor 3) and the
    success rate (< 1e-6) within 20 points. (benchmarks/bench_cmaes_vs_pycma.py: 100+
    runs.)"""
    cma = pytest.importorskip("cma")
    problem = Problem.test_function(name, 7)
    seeds = np.random.SeedSequence(7).spawn(60)
    ours = np.array([minimize(problem, "CMA-ES", seed=np.random.default_rng(seeds[k]),
                              pop_size=9, max_iter=budget, max_nfev=budget).fun
                     for k in range(30)])
    ref = np.array([_pycma_run(cma, problem, 9, 0.3, budget,
                               np.random.default_rng(seeds[30 + k])) for k in range(30)])
    a, b = np.median(ours), np.median(ref)
    assert (a < 1e-8 and b < 1e-8) or 1 / 3 < a / b < 3, (a, b)
    assert abs(np.mean(ours < 1e-6) - np.mean(ref < 1e-6)) <= 0.2
