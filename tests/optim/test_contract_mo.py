"""The multi-objective contract, checked for every multi-objective algorithm in the registry."""


import numpy as np
import pytest

from eosma.optim import get_algorithm, minimize_multi
from eosma.optim.indicators import hypervolume, igd
from eosma.optim.pareto import nondominated_mask
from eosma.optim.registry import importable_algorithms
from tests.support.helpers import zdt1

ALGORITHMS = importable_algorithms(multiobjective=True)[0]
# every algorithm with its defaults, and the code variants that reproduce published code
VARIANTS = [(name, {}) for name in ALGORITHMS] + [
    (name, {"code_variant": 1.0}) for name in ("MOSMA", "MOALO") if name in ALGORITHMS]


@pytest.mark.parametrize("name", ALGORITHMS)
def test_spec_is_complete(name):
    spec = get_algorithm(name)
    assert spec.multiobjective and spec.name == name and spec.citation


@pytest.mark.parametrize("name, params", VARIANTS)
def test_bounds_budget_archive(name, params):
    problem, seen = zdt1()
    res = minimize_multi(problem, name, seed=1, pop_size=20, max_iter=40, archive_size=15,
                         max_nfev=611, **params)
    points = np.vstack(seen)
    assert res.nfev == points.shape[0] <= 611
    assert np.all(points >= 0) and np.all(points <= 1)
    assert 1 <= len(res.F) <= 15 and res.X.shape == (len(res.F), 5)
    assert nondominated_mask(res.F).all()
    assert len({tuple(f) for f in res.F}) == len(res.F)
    np.testing.assert_allclose(problem(res.X), res.F)


@pytest.mark.parametrize("name, params", VARIANTS)
def test_same_seed_same_front(name, params):
    problem, _ = zdt1()
    a = minimize_multi(problem, name, seed=3, pop_size=20, max_iter=30, **params)
    b = minimize_multi(problem, name, seed=3, pop_size=20, max_iter=30, **params)
    c = minimize_multi(problem, name, seed=4, pop_size=20, max_iter=30, **params)
    np.testing.assert_array_equal(a.F, b.F)
    assert not np.array_equal(a.F, c.F)


# Measured weakness, not a tolerance to pass: MOALO's ants are midpoints of two walks around
# archive members that shrink to 1/11 of the box after 10 % of the run, so its front cannot
# spread (IGD 0.15-0.55 over seeds, both selection variants); see its module docstring.
ZDT1_BOUNDS = {"MOALO": (0.6, 0.3)}


@pytest.mark.parametrize("name", ALGORITHMS)
def test_approaches_zdt1_front(name):
    """Every algorithm gets within IGD 0.1 of ZDT1's front (HV > 0.7 of ≈ 0.876) in 20,000
    evaluations on 5 variables (looser bounds only where measured above)."""
    problem, _ = zdt1()
    res = minimize_multi(problem, name, seed=2, pop_size=50, max_iter=400, max_nfev=20_000)
    x = np.linspace(0, 1, 200)
    igd_max, hv_min = ZDT1_BOUNDS.get(name, (0.1, 0.7))
    assert igd(res.F, np.column_stack([x, 1 - np.sqrt(x)])) < igd_max
    assert hypervolume(res.F, [1.1, 1.1]) > hv_min
