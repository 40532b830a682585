"""Fidelity of NSGA-II and MOEA/D on ZDT (convergence) to its source: each test checks an equation
by hand, or a behaviour that follows from the source's equations (and its authors' code) and
would break if one of them were implemented otherwise."""

import numpy as np
import pytest

from eosma.optim import minimize_multi
from eosma.optim.indicators import hypervolume
from tests.optim.fidelity.common import zdt


def _upsilon(F, k):
    """Deb et al.'s convergence metric Υ: mean distance to 500 evenly spaced front points."""
    x = np.linspace(0, 1, 500)
    PF = np.column_stack([x, 1 - np.sqrt(x) if k == 1 else 1 - x ** 2])
    return np.sqrt(((F[:, None, :] - PF[None]) ** 2).sum(-1)).min(1).mean()


# Deb et al. (2002), Table II: real-coded NSGA-II, N = 100, 250 generations, n = 30:
# Υ = 0.033482 on ZDT1 and 0.072391 on ZDT2. Zhang & Li (2007) compare MOEA/D with NSGA-II on
# the same problems and budget and report it comparable or better; both must reach NSGA-II's
# published Υ. Largest HV with reference (1.1, 1.1): ZDT1 0.8767, ZDT2 0.5433.
@pytest.mark.parametrize("method", ["NSGA-II", "MOEA/D"])
@pytest.mark.parametrize(("k", "published", "hv_min"), [(1, 0.033482, 0.86), (2, 0.072391, 0.52)])
def test_zdt_convergence(method, k, published, hv_min):
    res = minimize_multi(zdt(k, n=30)[0], method, seed=7, pop_size=100, max_iter=250)
    assert res.nfev == 100 * 251
    assert _upsilon(res.F, k) < published
    assert hypervolume(res.F, [1.1, 1.1]) > hv_min
    assert len(res.F) >= 60  # a spread front, not a few points
