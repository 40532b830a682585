"""eosma.bench.stats against values worked out by hand on a tiny made-up table."""

from __future__ import annotations

import math

import numpy as np
import pytest

from eosma.bench.stats import compare, friedman, summarize, target_matrix

FITNESS = {
    "EOSMA": [0.0, 1e-17, 3e-17, 2e-17],
    "B": [1e-3, 2e-3, 5e-4, 1e-2],
    "C": [1e-8, 1e-1, 5e-18, 1e-12],
}
TIMES = {"EOSMA": [0.01, 0.02, 0.03, 0.04], "B": [1.0, 3.0, 2.0, 10.0], "C": [0.5] * 4}


def rows():
    return [{"algorithm": a, "target": t, "run": 0, "fitness": f, "time_s": TIMES[a][t],
             "success": f < 1e-6} for a, fs in FITNESS.items() for t, f in enumerate(fs)]


def two_sided_p(rank_sum: float, n1: int, n2: int) -> float:
    """Rank-sum normal approximation, from its textbook formula."""
    mean = n1 * (n1 + n2 + 1) / 2
    sd = math.sqrt(n1 * n2 * (n1 + n2 + 1) / 12)
    return math.erfc(abs(rank_sum - mean) / sd / math.sqrt(2))


def test_table_rows():
    table, _ = compare(rows(), ["EOSMA", "B", "C"])
    e, b, c = table
    assert (e.algorithm, e.runs, e.success_rate) == ("EOSMA", 4, 1.0)
    assert (e.worst, e.best) == (3e-17, 0.0)
    assert e.mean == pytest.approx(1.5e-17, rel=1e-12)
    assert e.median == pytest.approx(1.5e-17, rel=1e-12)
    # deviations (-1.5, -0.5, 1.5, 0.5)e-17: sum of squares 5e-34, / (n - 1) = 3
    assert e.std == pytest.approx(math.sqrt(5 / 3) * 1e-17, rel=1e-12)
    assert (e.mean_time_s, e.median_time_s) == (pytest.approx(0.025), pytest.approx(0.025))
    assert (b.success_rate, c.success_rate) == (0.0, 0.75)
    assert (b.mean_time_s, b.median_time_s) == (pytest.approx(4.0), pytest.approx(2.5))
    assert b.median == pytest.approx(1.5e-3)


def test_rank_sum_p_values():
    table, _ = compare(rows(), ["EOSMA", "B", "C"])
    e, b, c = table
    assert e.wilcoxon_p is None
    # EOSMA holds ranks 1-4 against B; ranks 1, 3, 4, 5 against C (5e-18 is rank 2)
    assert b.wilcoxon_p == pytest.approx(two_sided_p(10, 4, 4), rel=1e-9)
    assert b.wilcoxon_p == pytest.approx(0.020921, abs=1e-6)
    assert c.wilcoxon_p == pytest.approx(two_sided_p(13, 4, 4), rel=1e-9)


def test_friedman_ranks_and_test():
    table, fr = compare(rows(), ["EOSMA", "B", "C"])
    # per-target ranks: t0 E1 C2 B3, t1 E1 B2 C3, t2 C1 E2 B3, t3 E1 C2 B3
    assert fr.mean_ranks == {"EOSMA": 1.25, "B": 2.75, "C": 2.0}
    assert [s.friedman_rank for s in table] == [1.25, 2.75, 2.0]
    # Q = 12 / (n k (k + 1)) Σ R_j² − 3 n (k + 1) = 0.25 · (25 + 121 + 64) − 48
    assert fr.statistic == pytest.approx(4.5)
    assert fr.p_value == pytest.approx(math.exp(-4.5 / 2))  # χ², 2 degrees of freedom
    assert fr.n_targets == 4


def test_friedman_ties_and_small_cases():
    tied = friedman(np.zeros((3, 3)), ["a", "b", "c"])
    assert tied.mean_ranks == {"a": 2.0, "b": 2.0, "c": 2.0} and tied.p_value is None
    two = friedman(np.array([[1.0, 2.0], [0.0, 5.0]]), ["a", "b"])
    assert two.mean_ranks == {"a": 1.0, "b": 2.0} and two.statistic is None


def test_target_matrix_means_runs_and_keeps_complete_targets():
    data = [*rows(),
            {"algorithm": "B", "target": 0, "run": 1, "fitness": 3e-3, "time_s": 1.0,
             "success": False},
            {"algorithm": "B", "target": 9, "run": 0, "fitness": 1.0, "time_s": 1.0,
             "success": False}]
    m, targets = target_matrix(data, ["EOSMA", "B"])
    assert targets == [0, 1, 2, 3]
    assert m[0, 1] == pytest.approx(2e-3)  # mean of 1e-3 and 3e-3
    assert summarize("x", [1.0], [2.0], [False]).std is None
