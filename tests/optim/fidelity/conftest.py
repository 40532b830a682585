"""Fixtures of the fidelity tests."""

import numpy as np
import pytest

import eosma


@pytest.fixture(scope="module")
def ik_targets():
    """Six reachable positions of the paper's arm (Table 5's kind of target)."""
    arm = eosma.get_robot("paper7dof")
    rng = np.random.default_rng(7)
    return [arm.fk(arm.random_q(rng))[:3, 3] for _ in range(6)]
