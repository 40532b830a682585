"""Fidelity of the multi-objective algorithms on ZDT1/ZDT2 (front quality) to its source: each test
checks an equation by hand, or a behaviour that follows from the source's equations (and its
authors' code) and would break if one of them were implemented otherwise."""

import numpy as np
import pytest

from eosma.optim import minimize_multi
from eosma.optim.indicators import igd
from tests.optim.fidelity.common import zdt


@pytest.mark.parametrize("name", ["MOSMA", "MOMPA", "MOMVO", "MSSA"])
@pytest.mark.parametrize("kind", [1, 2])
def test_zdt_front_quality(name, kind):
    """N = 100, archive 100, 200 iterations on 5 variables: IGD below 0.05. A uniform 100-point
    sample of the true front has IGD ≈ 0.004 against 1000 front points, so this is within an
    order of magnitude of the best a 100-member archive can do; a wrong equation or archive
    rule (no convergence, or a collapsed front) lands at 0.1 and above."""
    x = np.linspace(0, 1, 1000)
    front = np.column_stack([x, 1 - np.sqrt(x) if kind == 1 else 1 - x ** 2])
    res = minimize_multi(zdt(kind)[0], name, seed=0, pop_size=100, max_iter=200,
                         archive_size=100)
    assert igd(res.F, front) < 0.05
    assert res.F[:, 0].max() - res.F[:, 0].min() > 0.8  # spread over most of the front
