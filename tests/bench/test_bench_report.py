"""``eosma bench run`` / ``eosma bench report`` end to end: files, tables, numbers."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from scipy.stats import ranksums

from eosma.bench.paper_tables import TABLE5, TABLE7
from eosma.bench.report_format import fmt as _fmt
from eosma.bench.runner import run_experiment
from eosma.bench.spec import ExperimentSpec
from eosma.bench.store import Store
from eosma.cli import main
from tests.support.helpers import table_rows

SPEC = """
name = "s1small"
mode = "position"
seed = 3
runs = 2
algorithms = ["EOSMA", {name = "EOSMA", label = "EOSMA-q1", params = {q = 1.0}},
              {name = "EOSMA", label = "EOSMA-z0", params = {z = 0.0}}]
[targets]
count = 3
"""
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def bench_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("bench")
    (root / "s1small.toml").write_text(SPEC)
    out = root / "out"
    assert main(["bench", "run", str(root / "s1small.toml"), "--out", str(out), "--workers",
                 "2", "--quiet"]) == 0
    assert main(["bench", "report", str(out)]) == 0
    return out


def test_report_files_exist(bench_dir):
    for name in ("report.md", "results.csv", "report.json"):
        assert (bench_dir / name).stat().st_size > 0
    data = json.loads((bench_dir / "report.json").read_text())
    assert set(data["figures"]) == {"targets.png", "convergence.png", "errors_boxplot.png",
                                    "solve_times.png", "wilcoxon.png"}
    for name in data["figures"]:
        assert (bench_dir / name).read_bytes().startswith(PNG)


def test_report_numbers_match_the_store(bench_dir):
    with Store.open(bench_dir) as store:
        rows = store.results()
    data = json.loads((bench_dir / "report.json").read_text())
    assert data["tasks_stored"] == data["tasks_expected"] == 18
    assert data["paper_table"] == "Table 5"
    ref = [r["fitness"] for r in rows if r["algorithm"] == "EOSMA"]
    for label in ("EOSMA", "EOSMA-q1", "EOSMA-z0"):
        f = np.array([r["fitness"] for r in rows if r["algorithm"] == label])
        t = np.array([r["time_s"] for r in rows if r["algorithm"] == label])
        got = data["algorithms"][label]
        assert got["runs"] == 6
        assert got["success_rate"] == np.mean([r["success"] for r in rows
                                               if r["algorithm"] == label])
        assert (got["best"], got["worst"]) == (f.min(), f.max())
        assert got["mean"] == pytest.approx(f.mean(), rel=1e-12, abs=1e-300)
        assert got["median"] == pytest.approx(np.median(f), rel=1e-12, abs=1e-300)
        assert got["std"] == pytest.approx(f.std(ddof=1), rel=1e-12, abs=1e-300)
        assert got["mean_time_s"] == pytest.approx(t.mean(), rel=1e-12)
        if label == "EOSMA":
            assert got["wilcoxon_p"] is None and got["paper"] == TABLE5["EOSMA"]
        else:
            assert got["wilcoxon_p"] == pytest.approx(ranksums(ref, f).pvalue, rel=1e-12)
            assert got["paper"] is None
    ranks = data["friedman"]["mean_ranks"]
    assert sum(ranks.values()) == pytest.approx(6.0)  # 1 + 2 + 3 on every target
    assert data["friedman"]["n_targets"] == 3


def test_markdown_tables(bench_dir):
    md = (bench_dir / "report.md").read_text()
    data = json.loads((bench_dir / "report.json").read_text())
    results = table_rows(md, "| Algorithm | Tasks |")
    assert list(results) == ["EOSMA", "EOSMA-q1", "EOSMA-z0"]
    for label, cells in results.items():
        s = data["algorithms"][label]
        assert cells[:7] == [str(s["runs"]), _fmt(s["success_rate"], "pct"), _fmt(s["worst"]),
                             _fmt(s["mean"]), _fmt(s["best"]), _fmt(s["std"]),
                             _fmt(s["median"])]
        assert cells[7] == f"{s['nfev_per_run']:,.0f}"  # the protocol's evaluations per run
        assert cells[10] == _fmt(s["wilcoxon_p"])
    paper = table_rows(md, "| Algorithm | Worst ours |")
    assert paper["EOSMA"][1::2] == ["7.85e-16", "2.64e-17", "0", "9.93e-17", "0.0567"]
    assert paper["EOSMA-q1"][1::2] == ["—"] * 5
    assert "set to 1e-18" in md and "numba" in md and "one task at a time" in md
    assert "This spec differs" not in md and "(complete)" in md
    assert "Protocol: the paper's" in md and "2N points per iteration" in md
    per_run = {lab: data["algorithms"][lab]["nfev_per_run"] for lab in results}
    assert per_run["EOSMA"] == 25_000 and per_run["EOSMA-q1"] == 2 * per_run["EOSMA"]


def test_results_csv(bench_dir):
    with (bench_dir / "results.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    with Store.open(bench_dir) as store:
        stored = store.results()
    assert len(rows) == 18
    assert [float(r["fitness"]) for r in rows] == [r["fitness"] for r in stored]
    assert [float(rows[0][f"q{i}"]) for i in range(1, 8)] == stored[0]["q"]


def test_incomplete_pose_report_says_so(tmp_path):
    spec = ExperimentSpec.from_dict({"name": "p", "mode": "pose", "pop_size": 10,
                                     "max_iter": 10, "max_failures": 1,
                                     "targets": {"count": 3}, "algorithms": ["EOSMA"]})

    def stop(n: int) -> None:
        if n >= 1:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_experiment(spec, tmp_path, workers=1, on_batch=stop)
    assert main(["bench", "report", str(tmp_path)]) == 0
    md = (tmp_path / "report.md").read_text()
    assert "**incomplete**" in md and "This spec differs" in md and "Table 7" in md
    data = json.loads((tmp_path / "report.json").read_text())
    assert data["algorithms"]["EOSMA"]["paper"] == TABLE7["EOSMA"]
    assert "wilcoxon.png" not in data["figures"]


@pytest.mark.parametrize("argv, message", [
    (["bench", "run", "nope"], "no built-in spec or file 'nope'"),
    (["bench", "run", "scenario1", "--targets", "0"], "--targets must be at least 1"),
    (["bench", "run", "scenario1", "--algorithms", "EOSMA,XYZ"], "unknown algorithm 'XYZ'"),
    (["bench", "report", "/nonexistent/dir"], "no results in /nonexistent/dir"),
])
def test_bad_input_exits_2_with_one_line(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("eosma bench: error:") and message in err
