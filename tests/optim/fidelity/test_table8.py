"""Fidelity of the multi-objective algorithms on Table 8's poses (hypervolume) to its source: each
test checks an equation by hand, or a behaviour that follows from the source's equations (and
its authors' code) and would break if one of them were implemented otherwise."""

import pytest


@pytest.mark.parametrize("method, pose, params, mean, std", [
    ("MOPSO", "P2", {}, 4.22408, 0.07739),
    ("MOGWO", "P2", {}, 4.24412, 0.03762),
    ("MOGWO", "P1", {}, 4.94830, 0.08276),
    ("MODA", "P2", {}, 4.16979, 0.09992),
    ("MOALO", "P2", {"code_variant": 1.0}, 4.19377, 0.08250),
    ("MOSMA", "P2", {"code_variant": 1.0}, 4.00487, 0.05168),
    ("MOSMA", "P1", {"code_variant": 1.0}, 4.65143, 0.06950),
])
def test_table8_hypervolume(method, pose, params, mean, std):
    """Yin et al. (2022) Table 8, HV of 20 runs (N = 100, 1000 iterations, archive 100) on the
    7-DOF arm: one full run (seed 0) must lie within three standard deviations of the paper's
    mean (capped by the largest HV possible at P2, the reference box 4.280170). MOALO with its
    authors' selection (``code_variant = 1``) and MOSMA as the MATLAB code of the paper's
    ref. 35 (``code_variant = 1``), which are what match the table."""
    from eosma.ik.pareto import PAPER_POSES, pareto_ik

    res = pareto_ik("paper7dof", PAPER_POSES[pose][0], method=method, seed=0, **params)
    assert mean - 3 * std < res.hypervolume < mean + 3 * std
