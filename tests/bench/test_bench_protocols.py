"""Study protocols beyond the paper's: equal evaluations per run (``budget = "nfev"``) and arms
from URDF files (``urdf``, ``base_link``, ``tip_link``)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from eosma.bench.catalog import BUILTIN, builtin_spec, load_spec
from eosma.bench.compare import build_comparison
from eosma.bench.errors import SpecError
from eosma.bench.report import build_report
from eosma.bench.runner import run_experiment, settings_of
from eosma.bench.spec import ExperimentSpec
from eosma.bench.store import Store
from eosma.bench.worker import study_call
from eosma.ik.paper_rule import equal_nfev_iterations, resolve
from eosma.optim import get_algorithm
from tests.support.paths import DATA

EQUAL_THRESHOLD = 1e-6
N, T = 10, 24
EQUAL = {"name": "equal", "mode": "position", "seed": 5, "pop_size": N, "max_iter": T,
         "max_failures": 2, "targets": {"count": 3}, "budget": "nfev", "success_threshold": 1e-6,
         "algorithms": ["EOSMA", "EO", "L-SHADE", "CMA-ES", "MULTISTART-LM"]}


@pytest.mark.parametrize("name", [n for n in BUILTIN if n.endswith("-equal-nfev")])
def test_builtin_equal_nfev_specs_are_their_scenarios_with_one_budget(name):
    spec, base = builtin_spec(name), builtin_spec(name.removesuffix("-equal-nfev"))
    assert spec.budget == "nfev" and base.budget == "iterations"
    assert spec.max_nfev == base.pop_size * base.max_iter and base.max_nfev is None
    assert {k: v for k, v in spec.to_dict().items() if k not in ("name", "budget")} == {
        k: v for k, v in base.to_dict().items() if k != "name"}
    assert "budget" not in base.to_dict()  # earlier stores keep their identity


@pytest.mark.parametrize("mode", ["position", "pose"])
def test_equal_nfev_iterations_spend_the_budget(mode):
    """Each metaheuristic's iterations × evaluations per iteration covers N·T, by less than
    one iteration's evaluations; EOSMA with q = 1 (its scenario 2 preset) does T/2."""
    spec = builtin_spec("scenario1-equal-nfev" if mode == "position" else
                        "scenario2-equal-nfev")
    settings = settings_of(spec)
    for entry in spec.algorithms:
        call = study_call(settings, entry.method, {}, 0)
        algo = get_algorithm(entry.method)
        ran_with = resolve(entry.method, mode, pop_size=spec.pop_size, max_iter=1)
        per_iter = algo.evaluations_per_iteration(spec.pop_size, ran_with)
        assert call["max_nfev"] == spec.max_nfev
        assert call["max_iter"] * per_iter >= spec.max_nfev > (call["max_iter"] - 1) * per_iter
    if mode == "pose":
        assert study_call(settings, "EOSMA", {}, 0)["max_iter"] == spec.max_iter // 2
    paper = study_call(settings_of(builtin_spec(spec.name.removesuffix("-equal-nfev"))),
                       "EOSMA", {}, 0)
    assert "max_nfev" not in paper and paper["max_iter"] == spec.max_iter


def test_equal_nfev_study_keeps_every_run_within_the_budget(tmp_path):
    spec = ExperimentSpec.from_dict(EQUAL)
    run_experiment(spec, tmp_path, workers=1)
    with Store.open(tmp_path) as store:
        rows = store.results()
    assert len(rows) == 3 * len(EQUAL["algorithms"])
    for r in rows:
        if r["algorithm"] == "MULTISTART-LM":  # stops at its tolerance, not budgeted
            assert "max_nfev" not in r["params"]
            continue
        assert r["params"]["max_nfev"] == N * T
        assert r["nfev"] <= (r["restarts"] + 1) * N * T
        assert r["params"]["max_iter"] == equal_nfev_iterations(r["algorithm"], "position", N,
                                                                N * T)
    eosma = [r for r in rows if r["algorithm"] == "EOSMA"]
    q = eosma[0]["params"]["q"]
    assert eosma[0]["params"]["max_iter"] == (T // 2 if q == 1 else T)
    report = build_report(tmp_path)["markdown"].read_text()
    assert "Protocol: equal evaluations" in report and f"{N * T:,} evaluations" in report
    assert json.loads((tmp_path / "report.json").read_text())["protocol"].startswith("equal")


def test_paper_protocol_reports_say_so(tmp_path):
    spec = ExperimentSpec.from_dict({**EQUAL, "budget": "iterations",
                                     "algorithms": ["EO", "DE"], "targets": {"count": 2}})
    run_experiment(spec, tmp_path, workers=1)
    with Store.open(tmp_path) as store:
        assert all(r["params"]["max_iter"] == T and r["params"]["max_nfev"] is None
                   for r in store.results())
    assert "Protocol: the paper's" in build_report(tmp_path)["markdown"].read_text()


@pytest.mark.parametrize("data, message", [
    ({"budget": "evaluations"}, "budget must be one of iterations, nfev"),
    ({"budget": 3}, "budget must be one of"),
    ({"mode": "biobjective", "targets": {"pose": "P1"}, "algorithms": ["MOEOSMA"]},
     "do not apply to mode 'biobjective'"),
    ({"base_link": "a"}, "base_link need a urdf file"),
    ({"urdf": 3}, "urdf must be the path"),
    ({"urdf": "missing.urdf"}, "cannot read the URDF file"),
])
def test_bad_budget_and_urdf_keys_are_clear_errors(data, message, tmp_path):
    with pytest.raises(SpecError, match=message):
        ExperimentSpec.from_dict({**EQUAL, **data}, base_dir=tmp_path)


def _urdf_spec(tmp_path: Path, **extra) -> Path:
    arm = tmp_path / "arms" / "panda_arm.urdf"
    arm.parent.mkdir(exist_ok=True)
    shutil.copy(DATA / "panda_arm.urdf", arm)
    lines = ['mode = "pose"', 'metric = "geodesic"', "pop_size = 10", "max_iter = 20",
             "max_failures = 1", 'urdf = "arms/panda_arm.urdf"', 'base_link = "panda_link0"',
             'tip_link = "panda_link8"', 'algorithms = ["DE", "EOSMA-LM"]', "[targets]",
             "count = 2", *(f"{k} = {json.dumps(v)}" for k, v in extra.items())]
    path = tmp_path / "urdf-study.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def test_a_urdf_arm_runs_reports_and_refuses_a_changed_file(tmp_path):
    pytest.importorskip("yourdfpy")
    spec = load_spec(_urdf_spec(tmp_path))
    assert spec.robot == "panda_arm" and spec.urdf.tip_link == "panda_link8"
    chain = spec.chain()
    assert chain.dof == 7 and chain.name == "panda_arm"
    out = tmp_path / "out"
    run_experiment(spec, out, workers=1)
    with Store.open(out) as store:
        stored = store.spec()
        rows = store.results()
    assert stored == spec and len(rows) == 4
    assert all(chain.within_limits(r["q"]) for r in rows)
    assert all(r["success"] for r in rows if r["algorithm"] == "EOSMA-LM")
    arm = Path(spec.urdf.path)
    arm.write_text(arm.read_text() + "<!-- edited -->\n")
    report = build_report(out)["markdown"].read_text()  # the report needs no URDF file
    assert "URDF" in report and "panda_link0 → panda_link8" in report
    with pytest.raises(SpecError, match="has changed since this experiment was made"):
        run_experiment(spec, out, workers=1)


def test_urdf_links_are_checked_when_the_spec_is_read(tmp_path):
    pytest.importorskip("yourdfpy")
    path = _urdf_spec(tmp_path)
    text = path.read_text().replace('tip_link = "panda_link8"', 'tip_link = "no_such_link"')
    path.write_text(text)
    with pytest.raises(SpecError, match="no_such_link"):
        load_spec(path)


@pytest.fixture(scope="module")
def two_studies(tmp_path_factory):
    """Two small position studies on two arms, one per protocol."""
    folders = []
    for robot, budget in (("paper7dof", "iterations"), ("panda", "nfev")):
        spec = ExperimentSpec.from_dict({**EQUAL, "name": f"s-{robot}", "robot": robot,
                                         "budget": budget, "targets": {"count": 4},
                                         "algorithms": ["EOSMA", "EO", "DE", "SMA"]})
        out = tmp_path_factory.mktemp(robot)
        run_experiment(spec, out, workers=1)
        folders.append(out)
    return folders


def test_compare_pools_friedman_over_every_study_target_block(two_studies, tmp_path):
    from scipy.stats import friedmanchisquare, rankdata

    paths = build_comparison(two_studies, tmp_path / "cmp")
    data = json.loads(paths["json"].read_text())
    labels = ["EOSMA", "EO", "DE", "SMA"]
    blocks = []
    for folder in two_studies:  # the pooled matrix, built independently
        with Store.open(folder) as store:
            fit = {(r["target"], r["algorithm"]): r["fitness"] for r in store.results()}
        blocks += [[fit[t, lab] for lab in labels] for t in range(4)]
    ranks = rankdata(np.array(blocks), axis=1).mean(axis=0)
    pooled = data["pooled_friedman"]
    assert pooled["blocks"] == 8 and pooled["algorithms"] == labels
    assert [pooled["mean_ranks"][lab] for lab in labels] == pytest.approx(ranks)
    assert pooled["p_value"] == pytest.approx(friedmanchisquare(*np.array(blocks).T).pvalue)
    solved = np.where(np.array(blocks) < EQUAL_THRESHOLD, 0.0, np.array(blocks))
    tied = data["pooled_friedman_solved_tied"]["mean_ranks"]
    assert [tied[lab] for lab in labels] == pytest.approx(rankdata(solved, axis=1).mean(0))

    md = paths["markdown"].read_text()
    assert "## Robot paper7dof" in md and "## Robot panda" in md
    assert md.index("## Robot paper7dof") < md.index("## Robot panda")
    assert "paper protocol" in md and "equal nfev" in md
    assert paths["ranks"].stat().st_size > 0


def test_solved_tied_ranking_ties_only_what_is_below_the_threshold():
    from eosma.bench.compare import Study, pooled_friedman

    spec = ExperimentSpec.from_dict({**EQUAL, "algorithms": ["EOSMA", "EO", "DE"]})
    fitness = {"EOSMA": [1e-17, 1e-3], "EO": [1e-9, 1e-4], "DE": [1e-2, 1e-5]}
    rows = [{"algorithm": a, "target": t, "fitness": f}
            for a, values in fitness.items() for t, f in enumerate(values)]
    study = Study(Path("."), spec, rows, [], None)
    raw, labels = pooled_friedman([study])
    tied, _ = pooled_friedman([study], tie_solved=True)
    assert labels == ["EOSMA", "EO", "DE"]
    assert raw.mean_ranks == {"EOSMA": 2.0, "EO": 2.0, "DE": 2.0}
    assert tied.mean_ranks == {"EOSMA": 2.25, "EO": 1.75, "DE": 2.0}


def test_compare_cli_and_its_errors(two_studies, tmp_path, capsys):
    from eosma.cli import main

    out = tmp_path / "cmp"
    assert main(["bench", "compare", *map(str, two_studies), "--out", str(out)]) == 0
    assert (out / "comparison.md").is_file()
    assert main(["bench", "compare", str(two_studies[0]), "--out", str(out)]) == 2
    assert "at least two study folders" in capsys.readouterr().err
    assert main(["bench", "compare", str(two_studies[0]), str(two_studies[0]),
                 "--out", str(out)]) == 2
    assert "give each spec its own name" in capsys.readouterr().err
