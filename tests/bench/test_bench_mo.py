"""eosma.bench for the paper's multi-objective experiments (Table 8, Figs. 17/18): specs mo-p1 /
mo-p2 and TOML, (algorithm, run) tasks seeded by their key, store and resume, Table 8
statistics, report files."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

from eosma.bench.catalog import builtin_spec, load_spec
from eosma.bench.errors import SpecError
from eosma.bench.paper_tables import TABLE8
from eosma.bench.report_format import fmt as _fmt
from eosma.bench.runner import all_tasks, run_experiment, settings_of
from eosma.bench.seeds import int_seed, task_seed, task_spawn_key
from eosma.bench.spec import ExperimentSpec
from eosma.bench.stats import compare_hv, reaches_box, reference_front
from eosma.bench.store import TIMING_FIELDS, Store
from eosma.bench.targets import make_targets
from eosma.bench.worker import run_task
from eosma.cli import main
from eosma.ik.pareto import PAPER_POSES
from eosma.optim.indicators import hypervolume, igd
from eosma.optim.pareto import nondominated_mask
from eosma.optim.registry import importable_algorithms
from tests.support.helpers import interrupt_then_resume, table_rows

AVAILABLE, SKIPPED = importable_algorithms(multiobjective=True)
# MOEOSMA, a label variant of it, eosma's hybrid, and NSGA-II when its module imports
ALGORITHMS = ["MOEOSMA", {"name": "MOEOSMA", "label": "MOEOSMA-q0", "params": {"q": 0.0}},
              "MOEOSMA-LM", *(["NSGA-II"] if "NSGA-II" in AVAILABLE else [])]
LABELS = ["MOEOSMA", "MOEOSMA-q0", "MOEOSMA-LM", *(["NSGA-II"] if "NSGA-II" in AVAILABLE else [])]
SMALL = {"name": "mosmall", "mode": "biobjective", "seed": 5, "runs": 3, "pop_size": 20,
         "max_iter": 30, "archive_size": 20, "targets": {"pose": "P2"},
         "algorithms": ALGORITHMS}
N_TASKS = 3 * len(LABELS)
PNG = b"\x89PNG\r\n\x1a\n"


def content(out) -> list[dict]:
    """Stored rows without what a rerun may change, arrays as lists."""
    with Store.open(out) as store:
        rows = store.results()
    for r in rows:
        for key in TIMING_FIELDS:
            del r[key]
        r["F"], r["q"] = r["F"].tolist(), r["q"].tolist()
    return rows


def toml(spec: dict) -> str:
    lines = []
    for key, value in spec.items():
        if key not in ("targets", "algorithms"):
            lines.append(f"{key} = {json.dumps(value)}")
    algos = []
    for a in spec["algorithms"]:
        if isinstance(a, str):
            algos.append(json.dumps(a))
        else:
            params = ", ".join(f"{k} = {v}" for k, v in a["params"].items())
            algos.append(f'{{name = "{a["name"]}", label = "{a["label"]}", '
                         f'params = {{{params}}}}}')
    lines.append(f"algorithms = [{', '.join(algos)}]")
    lines.append("[targets]")
    lines += [f"{k} = {json.dumps(v)}" for k, v in spec["targets"].items()]
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def spec() -> ExperimentSpec:
    return ExperimentSpec.from_dict(SMALL)


@pytest.fixture(scope="module")
def bench_dir(tmp_path_factory):
    """``eosma bench run`` + ``eosma bench report`` on the small spec, from a TOML file."""
    root = tmp_path_factory.mktemp("mo")
    (root / "mosmall.toml").write_text(toml(SMALL))
    out = root / "out"
    assert main(["bench", "run", str(root / "mosmall.toml"), "--out", str(out), "--workers",
                 "2", "--quiet"]) == 0
    assert main(["bench", "report", str(out)]) == 0
    return out


# ---------------------------------------------------------------------- specs
def test_builtin_specs_follow_the_paper():
    for name, pose in (("mo-p1", "P1"), ("mo-p2", "P2")):
        s = builtin_spec(name)
        assert load_spec(name) == s
        assert (s.mode, s.runs, s.pop_size, s.max_iter, s.archive_size, s.metric) == (
            "biobjective", 20, 100, 1000, 100, "euler")
        assert s.ref == PAPER_POSES[pose][1] and s.targets.pose == pose
        codes = [n for n in ("MOSMA", "MOALO") if n in AVAILABLE]  # the published codes
        assert [a.label for a in s.algorithms] == [*AVAILABLE, *(f"{n}-code" for n in codes),
                                                   "MOEOSMA-LM"]  # and eosma's hybrid
        assert [a.method for a in s.algorithms] == [*AVAILABLE, *codes, "MOEOSMA-LM"]
        assert all(dict(a.params) == {"code_variant": 1.0} for a in s.algorithms
                   if a.label.endswith("-code"))
        assert "MOEOSMA" in AVAILABLE
        assert len(s.notes) == len(SKIPPED)
        np.testing.assert_array_equal(make_targets(s), [PAPER_POSES[pose][0]])
    assert builtin_spec("mo-p1").ref == (2.088567, 2.466816)
    assert builtin_spec("mo-p2").ref == (1.695669, 2.524178)
    np.testing.assert_allclose(make_targets(builtin_spec("mo-p1"))[0],
                               [-0.25, 1.0, 0.5, 0, 0, 0])


def test_toml_and_overrides(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text('mode = "biobjective"\nref = [3, 4]\nalgorithms = ["moeosma"]\n'
                    "[targets]\nvalues = [0.5, -0.25, 0.75, 0, 0, 0]\n")
    s = load_spec(path)
    assert (s.name, s.runs, s.archive_size, s.ref) == ("p", 20, 100, (3.0, 4.0))
    assert ExperimentSpec.from_dict(s.to_dict()) == s
    # values equal to P2 get the paper's reference point by default
    same = ExperimentSpec.from_dict({"mode": "biobjective", "algorithms": ["MOEOSMA"],
                                     "targets": {"values": list(PAPER_POSES["P2"][0])}})
    assert same.ref == PAPER_POSES["P2"][1]
    o = builtin_spec("mo-p2").with_overrides(algorithms=["moeosma"], runs=2)
    assert [a.label for a in o.algorithms] == ["MOEOSMA"] and o.runs == 2 and o.notes == ()
    with pytest.raises(SpecError, match="--targets does not apply"):
        builtin_spec("mo-p2").with_overrides(targets=3)


@pytest.mark.parametrize("data, message", [
    ({"targets": {"count": 3}}, "takes one target"),
    ({"targets": {"pose": "P3"}}, "must be one of the paper's poses"),
    ({"targets": {"values": [1, 2, 3]}}, "must be 6 numbers"),
    ({"targets": {"values": [0.1, 0.2, 0.3, 0, 0, 0]}}, "give the HV reference point"),
    ({"metric": "geodesic"}, "give the HV reference point"),
    ({"ref": [1.0]}, "ref must be two numbers"),
    ({"ref": [1.0, -2.0]}, "ref must be positive"),
    ({"max_failures": 3}, "max_failures does not apply"),
    ({"algorithms": ["EOSMA"]}, r"unknown algorithm .EOSMA.; available \(multi-objective\)"),
    ({"mode": "pose", "ref": [1, 2]}, "ref does not apply to mode 'pose'"),
    ({"mode": "pose", "algorithms": ["EOSMA"]}, "are for mode"),
])
def test_bad_specs(data, message):
    base = {"mode": "biobjective", "algorithms": ["MOEOSMA"], "targets": {"pose": "P2"}}
    with pytest.raises(SpecError, match=message):
        ExperimentSpec.from_dict({**base, **data})


# ---------------------------------------------------------------------- runs and store
@pytest.mark.slow
def test_run_stores_every_task_once(spec, bench_dir):
    rows = content(bench_dir)
    tasks = all_tasks(spec, make_targets(spec))
    assert len(tasks) == N_TASKS
    assert sorted((r["algorithm"], r["target"], r["run"]) for r in rows) == sorted(
        t.key for t in tasks)
    ref = PAPER_POSES["P2"][1]
    for r in rows:
        seq = task_seed(5, r["algorithm"], 0, r["run"])
        assert r["seed"] == {"entropy": 5, "spawn_key": list(task_spawn_key(r["algorithm"], 0,
                                                                            r["run"])),
                             "int": int_seed(seq)}
        F, q = np.array(r["F"]), np.array(r["q"])
        assert 1 <= len(F) <= 20 and q.shape == (len(F), 7) and nondominated_mask(F).all()
        assert r["hypervolume"] == pytest.approx(hypervolume(F, ref), rel=1e-12)
        assert (r["params"]["pop_size"], r["params"]["max_iter"]) == (20, 30)
        assert r["params"]["archive_size"] == 20 and r["params"]["preset"] is None
        if r["method"] == "MOEOSMA":
            assert r["params"]["q"] == (0.0 if r["algorithm"] == "MOEOSMA-q0" else 1.0)
    assert len({r["seed"]["int"] for r in rows}) == N_TASKS
    # a task alone gives its stored row
    task = next(t for t in tasks if t.key == ("MOEOSMA-q0", 0, 2))
    alone = run_task(settings_of(spec), task)
    row = next(r for r in rows if (r["algorithm"], r["run"]) == ("MOEOSMA-q0", 2))
    assert alone["F"].tolist() == row["F"] and alone["q"].tolist() == row["q"]
    assert alone["hypervolume"] == row["hypervolume"]
    # a rerun finds everything done
    again = run_experiment(spec, bench_dir, workers=1)
    assert (again.done_before, again.done_now) == (N_TASKS, 0)


@pytest.mark.slow
@pytest.mark.parametrize("error", [KeyboardInterrupt, RuntimeError])
def test_interrupted_run_resumes_to_the_same_store(spec, bench_dir, tmp_path, error):
    interrupt_then_resume(spec, tmp_path, error, N_TASKS)
    assert content(tmp_path) == content(bench_dir)


def test_builtin_mo_p2_through_the_cli(tmp_path, capsys):
    """Two runs of MOEOSMA at the paper's full settings on P2."""
    out = tmp_path / "p2"
    assert main(["bench", "run", "mo-p2", "--algorithms", "MOEOSMA", "--runs", "2", "--out",
                 str(out), "--workers", "1", "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "2 tasks done now, 2 of 2 stored" in printed and "success rule" not in printed
    with Store.open(out) as store:
        rows = store.results()
        assert store.spec().ref == PAPER_POSES["P2"][1]
    assert [r["nfev"] > 100 * 1000 for r in rows] == [True, True]
    assert all(len(r["F"]) <= 100 for r in rows)
    assert main(["bench", "report", str(out)]) == 0
    md = (out / "report.md").read_text()
    assert "Table 8, P2" in md and "This spec differs** (2 runs" in md


# ---------------------------------------------------------------------- Table 8 statistics
def test_table8_statistics_by_hand():
    hv = {"A": [5.0, 4.8, 5.1, 5.0], "B": [4.0, 4.9, 4.2, 4.6], "C": [4.5, 4.1, 4.2, 4.4]}
    rows = [{"algorithm": lab, "target": 0, "run": k, "hypervolume": v, "time_s": 0.5 + k,
             "nfev": 100} for lab, vs in hv.items() for k, v in enumerate(vs)]
    ref = (2.0, 2.55)  # box r1·r2 = 5.1, which A reaches in run 2
    table, fr = compare_hv(rows, ["A", "B", "C"], ref, reference="A")
    a, b, c = table
    assert a.mean == pytest.approx(4.975) and a.std == pytest.approx(math.sqrt(0.0475 / 3))
    assert (a.best, a.worst, a.median) == (5.1, 4.8, 5.0)
    assert a.mean_time_s == pytest.approx(2.0) and a.median_time_s == pytest.approx(2.0)
    assert (a.box_runs, b.box_runs, c.box_runs) == (1, 0, 0)
    # ranks within each run (1 = highest HV): A 1 2 1 1, B 3 1 2.5 2, C 2 3 2.5 3
    assert fr.mean_ranks == pytest.approx({"A": 1.25, "B": 2.125, "C": 2.625})
    assert (a.friedman_rank, b.friedman_rank, c.friedman_rank) == (1.25, 2.125, 2.625)
    assert (a.rank, b.rank, c.rank) == (1, 2, 3) and fr.n_targets == 4
    # Friedman: 12/(n k (k+1)) Σ R² − 3 n (k+1) = 3.875, tie correction 1 − 6/96
    assert fr.statistic == pytest.approx(3.875 / 0.9375)
    assert fr.p_value == pytest.approx(math.exp(-fr.statistic / 2))  # χ², 2 degrees
    # rank sum of A against B: A holds ranks 4, 6.5, 6.5, 8 of 8 → R = 25, mean 18, var 12
    assert a.wilcoxon_p is None
    assert b.wilcoxon_p == pytest.approx(math.erfc(7 / math.sqrt(12) / math.sqrt(2)))
    assert reaches_box(5.0999996, ref) and not reaches_box(5.0999994, ref)


def test_paper_table8_as_printed():
    assert TABLE8["P2"]["MOEOSMA"] == {"mean": 4.28017, "std": 3.17e-13, "friedman_rank": 1.0,
                                       "rank": 1, "time_s": 0.81779}
    assert TABLE8["P1"]["MOEA/D"]["time_s"] == 249.77852
    for pose in ("P1", "P2"):
        assert sorted(r["rank"] for r in TABLE8[pose].values()) == list(range(1, 11))


# ---------------------------------------------------------------------- report
@pytest.mark.slow
def test_report_matches_the_store(bench_dir):
    with Store.open(bench_dir) as store:
        rows = store.results()
    data = json.loads((bench_dir / "report.json").read_text())
    assert data["tasks_stored"] == data["tasks_expected"] == N_TASKS
    assert data["paper_table"] == "Table 8, P2" and data["reference"] == "MOEOSMA"
    assert data["box_hypervolume"] == pytest.approx(1.695669 * 2.524178)
    expected = {"fronts.png", "fronts_all_runs.png", "hv_boxplot.png", "wilcoxon.png"}
    assert set(data["figures"]) == expected
    for name in expected:
        assert (bench_dir / name).read_bytes().startswith(PNG)
    md = (bench_dir / "report.md").read_text()
    ours = table_rows(md, "| Algorithm | Runs |")
    paper = table_rows(md, "| Algorithm | HV mean ours |")
    assert list(ours) == LABELS
    ref_hv = [r["hypervolume"] for r in rows if r["algorithm"] == "MOEOSMA"]
    for label in LABELS:
        hv = np.array([r["hypervolume"] for r in rows if r["algorithm"] == label])
        got = data["algorithms"][label]
        assert got["runs"] == 3 and got["mean"] == pytest.approx(hv.mean(), rel=1e-12)
        assert got["std"] == pytest.approx(hv.std(ddof=1), rel=1e-12)
        assert (got["best"], got["worst"]) == (hv.max(), hv.min())
        assert got["box_runs"] == sum(round(v, 6) == round(1.695669 * 2.524178, 6) for v in hv)
        assert ours[label][:2] == ["3", f"{hv.mean():.6f}"]
        assert ours[label][6] == _fmt(got["friedman_rank"], "r")
        if label == "MOEOSMA":
            assert got["wilcoxon_p"] is None and got["paper"] == TABLE8["P2"]["MOEOSMA"]
            assert paper[label][1] == "4.280170"
        else:
            from scipy.stats import ranksums

            assert got["wilcoxon_p"] == pytest.approx(ranksums(ref_hv, hv).pvalue, rel=1e-12)
    if "NSGA-II" in LABELS:
        assert data["algorithms"]["NSGA-II"]["paper"] is None
        assert "Friedman test" in md and "χ² =" in md
    assert sum(data["friedman"]["mean_ranks"].values()) == pytest.approx(
        sum(range(1, len(LABELS) + 1)))
    with (bench_dir / "results.csv").open() as fh:
        table = list(csv.DictReader(fh))
    assert [float(r["hypervolume"]) for r in table] == [r["hypervolume"] for r in rows]
    assert [int(r["seed_int"]) for r in table] == [r["seed"]["int"] for r in rows]
    with (bench_dir / "fronts.csv").open() as fh:
        points = list(csv.DictReader(fh))
    assert len(points) == sum(len(r["F"]) for r in rows)
    first = rows[0]
    assert [float(points[0][k]) for k in ("position_error", "orientation_error")] == \
        first["F"][0].tolist()
    assert [float(points[0][f"q{i}"]) for i in range(1, 8)] == first["q"][0].tolist()
    assert "This spec differs" in md and "(complete)" in md and "median-HV run" in md
    # IGD of each run against the reference front the report names, in the CSV and the JSON
    front = np.array(data["igd_reference"]["points"])
    assert data["igd_reference"]["kind"] in ("exact", "union") and "(IGD)" in md
    for r, row in zip(rows, table, strict=True):
        assert float(row["igd"]) == pytest.approx(igd(r["F"], front), rel=1e-12)
    for label in LABELS:
        mine = [float(row["igd"]) for row in table if row["algorithm"] == label]
        assert data["algorithms"][label]["igd_mean"] == pytest.approx(np.mean(mine))


def test_reference_front_by_hand():
    fronts = [np.array([[1.0, 2.0], [2.0, 1.0]]), np.array([[0.5, 3.0], [1.5, 2.5]])]
    front, kind = reference_front(fronts)
    assert kind == "union" and front.tolist() == [[1.0, 2.0], [2.0, 1.0], [0.5, 3.0]]
    front, kind = reference_front([*fronts, np.array([[3e-13, 1e-13], [0.0, 0.2]])])
    assert kind == "exact" and front.tolist() == [[0.0, 0.0]]


def test_paper_rows_go_to_the_algorithm_and_its_published_code_only():
    from eosma.bench.mo_report import _paper_context

    spec = ExperimentSpec.from_dict({
        "mode": "biobjective", "targets": {"pose": "P1"},
        "algorithms": ["MOEOSMA", "MOEOSMA-LM",
                       {"name": "MOSMA", "label": "MOSMA-code", "params": {"code_variant": 1}},
                       {"name": "MOEOSMA", "label": "MOEOSMA-q0", "params": {"q": 0.0}}]})
    _, caption, rows, _ = _paper_context(spec)
    assert caption == "Table 8, P1" and set(rows) == {"MOEOSMA", "MOSMA-code"}
    assert rows["MOSMA-code"] == TABLE8["P1"]["MOSMA"]
