"""eosma.bench runner and store: local processes, a Dask LocalCluster, interruption and resume,
all giving the same stored results (timings aside)."""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
import sqlite3
import subprocess
import sys
import time

import numpy as np
import pytest

from eosma.bench.catalog import load_spec
from eosma.bench.errors import BenchError, SpecError
from eosma.bench.runner import all_tasks, run_experiment, settings_of
from eosma.bench.seeds import task_spawn_key
from eosma.bench.spec import ExperimentSpec
from eosma.bench.store import FILENAME, Store
from eosma.bench.targets import make_targets
from eosma.bench.worker import run_task
from tests.support.helpers import interrupt_then_resume, stored_content

SMALL = {
    "name": "small", "mode": "pose", "seed": 11, "runs": 2, "pop_size": 12, "max_iter": 40,
    "max_failures": 2, "targets": {"count": 4},
    "algorithms": ["EOSMA", {"name": "EOSMA", "label": "EOSMA-q0", "params": {"q": 0.0}}],
}
N_TASKS = 2 * 4 * 2
needs_fork = pytest.mark.skipif("fork" not in mp.get_all_start_methods(),
                                reason="patching the workers needs the fork start method")




@pytest.fixture(scope="module")
def spec() -> ExperimentSpec:
    return ExperimentSpec.from_dict(SMALL)


@pytest.fixture(scope="module")
def reference(spec, tmp_path_factory):
    out = tmp_path_factory.mktemp("reference")
    summary = run_experiment(spec, out, workers=2)
    return out, summary, stored_content(out)


def test_local_run_stores_every_task_once(spec, reference):
    out, summary, rows = reference
    assert (summary.total, summary.done_before, summary.done_now) == (N_TASKS, 0, N_TASKS)
    assert summary.errors == [] and summary.slots == 2 and summary.task_time_s > 0
    keys = [(r["algorithm"], r["target"], r["run"]) for r in rows]
    assert sorted(keys) == sorted(t.key for t in all_tasks(spec, make_targets(spec)))
    for r in rows:
        assert r["seed"] == {"entropy": 11,
                             "spawn_key": list(task_spawn_key(r["algorithm"], r["target"],
                                                              r["run"]))}
        assert len(r["history"]) == 8 * r["nit"] and len(r["q"]) == 7
        assert r["fitness"] == min(r["run_fitness"]) and len(r["run_fitness"]) == r["restarts"] + 1
        # every setting of the run: the mode's preset, the spec's budget, the overrides
        assert r["params"]["preset"] == "scenario2"
        assert (r["params"]["pop_size"], r["params"]["max_iter"]) == (12, 40)
        assert r["params"]["q"] == (0.0 if r["algorithm"] == "EOSMA-q0" else 1.0)
    # the two algorithms differ, and the runs of one target differ
    assert rows[0]["q"] != rows[1]["q"]
    again = run_experiment(spec, out, workers=2)
    assert (again.done_before, again.done_now) == (N_TASKS, 0)
    with Store.open(out) as store:
        assert store.count() == N_TASKS
        assert [s["status"] for s in store.sessions()] == ["finished"]


def test_rows_are_what_the_task_alone_gives(spec, reference):
    _, _, rows = reference
    targets = make_targets(spec)
    task = next(t for t in all_tasks(spec, targets) if t.key == ("EOSMA-q0", 2, 1))
    alone = run_task(settings_of(spec), task)
    row = next(r for r in rows if (r["algorithm"], r["target"], r["run"]) == task.key)
    assert alone["fitness"] == row["fitness"] and alone["q"].tolist() == row["q"]
    assert alone["history"].tobytes() == row["history"]


def test_results_do_not_depend_on_the_other_algorithms(spec, reference, tmp_path, capsys):
    only = [r for r in reference[2] if r["algorithm"] == "EOSMA-q0"]
    run_experiment(spec.with_overrides(algorithms=["EOSMA-q0"]), tmp_path, workers=1,
                   progress=True)
    assert stored_content(tmp_path) == only
    failed = sum(not r["success"] for r in only)
    assert f"8/8 failures {failed}  errors 0" in capsys.readouterr().err  # the progress bar


@pytest.mark.parametrize("error", [KeyboardInterrupt, RuntimeError])
def test_interrupted_run_resumes_to_the_same_store(spec, reference, tmp_path, error):
    interrupt_then_resume(spec, tmp_path, error, N_TASKS)
    assert stored_content(tmp_path) == reference[2]


def test_store_refuses_another_spec(spec, reference):
    other = spec.with_overrides(runs=1)
    with pytest.raises(BenchError, match=r"different experiment spec \(differs in runs\)"):
        run_experiment(other, reference[0], workers=1)


def test_bad_population_is_caught_before_running(spec, tmp_path):
    small = ExperimentSpec.from_dict({**SMALL, "pop_size": 2})
    with pytest.raises(SpecError, match="needs pop_size"):
        run_experiment(small, tmp_path, workers=1)
    assert not (tmp_path / FILENAME).exists()


@needs_fork
def test_task_errors_are_reported_and_not_stored(spec, tmp_path, monkeypatch):
    import eosma.ik

    real = eosma.ik.solve_ik

    def flaky(robot, target, **kw):
        if kw["method"] == "EOSMA" and "q" not in kw and np.allclose(target, targets[1]):
            raise ArithmeticError("boom")
        return real(robot, target, **kw)

    targets = make_targets(spec)
    monkeypatch.setattr(eosma.ik, "solve_ik", flaky)  # forked workers inherit the patch
    summary = run_experiment(spec, tmp_path, workers=2)
    assert len(summary.errors) == 2 and "ArithmeticError: boom" in summary.errors[0]
    with Store.open(tmp_path) as store:
        assert store.count() == N_TASKS - 2
        assert ("EOSMA", 1, 0) not in store.done_keys()


def start_cli_and_wait(tmp_path, min_rows: int = 2):
    """Start ``eosma bench run`` on 300 position targets in its own session; return the
    process, the spec, the output folder once ``min_rows`` tasks are stored."""
    spec_file = tmp_path / "sig.toml"
    spec_file.write_text('mode = "position"\nseed = 5\nalgorithms = ["EOSMA"]\n'
                         '[targets]\ncount = 300\n')
    out = tmp_path / "out"
    db = out / FILENAME
    proc = subprocess.Popen([sys.executable, "-m", "eosma.cli", "bench", "run", str(spec_file),
                             "--out", str(out), "--workers", "2", "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    deadline = time.monotonic() + 60
    stored = 0
    while stored < min_rows and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.02)
        if db.exists():
            with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as conn:
                try:
                    stored = conn.execute("SELECT COUNT(*) FROM results").fetchone()[0]
                except sqlite3.OperationalError:
                    stored = 0
    return proc, load_spec(spec_file), out


def resume_and_check(spec, out, kept: int) -> None:
    """Rerun to the end: every task once, and rows from before and after the stop equal to
    what the task alone gives."""
    summary = run_experiment(spec, out, workers=2)
    assert summary.done_now == 300 - kept
    rows = {(r["algorithm"], r["target"], r["run"]): r for r in stored_content(out)}
    assert len(rows) == 300
    tasks = {t.key: t for t in all_tasks(spec, make_targets(spec))}
    for key in [("EOSMA", 0, 0), ("EOSMA", 1, 0), ("EOSMA", 299, 0)]:
        alone = run_task(settings_of(spec), tasks[key])
        assert alone["fitness"] == rows[key]["fitness"]
        assert alone["q"].tolist() == rows[key]["q"]


@pytest.mark.slow
def test_ctrl_c_stops_the_cli_and_a_rerun_resumes(tmp_path):
    proc, spec, out = start_cli_and_wait(tmp_path)
    os.kill(proc.pid, signal.SIGINT)  # the parent only; its workers ignore SIGINT anyway
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "resume" in err
    with Store.open(out) as store:
        kept = store.count()
        assert [s["status"] for s in store.sessions()] == ["interrupted"]
    assert 2 <= kept < 300
    resume_and_check(spec, out, kept)


@pytest.mark.slow
def test_killed_run_loses_nothing_stored(tmp_path):
    proc, spec, out = start_cli_and_wait(tmp_path)
    os.killpg(proc.pid, signal.SIGKILL)  # parent and workers, no clean-up at all
    proc.communicate(timeout=60)
    with Store.open(out) as store:
        kept = store.count()
        assert [s["status"] for s in store.sessions()] == ["killed"]
    assert 2 <= kept < 300
    resume_and_check(spec, out, kept)


# Last in this file: a cluster leaves threads behind, and the other tests fork workers.
def test_dask_local_cluster_gives_the_same_results(spec, reference, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        summary = run_experiment(spec, tmp_path, scheduler=cluster.scheduler_address)
    assert summary.executor == "dask" and summary.slots == 1
    assert stored_content(tmp_path) == reference[2]


def test_single_objective_specs_run_the_default_ik_method(tmp_path):
    spec = ExperimentSpec.from_dict({**SMALL, "robot": "panda", "metric": "geodesic",
                                     "algorithms": ["EOSMA-LM", "EOSMA"]})
    summary = run_experiment(spec, tmp_path, workers=1)
    assert summary.done_now == N_TASKS and not summary.errors
    with Store.open(tmp_path) as store:
        rows = store.results()
    hybrid = [r for r in rows if r["algorithm"] == "EOSMA-LM"]
    paper = [r for r in rows if r["algorithm"] == "EOSMA"]
    assert all(r["success"] and r["position_error"] <= 1e-9 for r in hybrid)
    # each row stores the settings its method reported it ran with
    assert {r["params"]["tol"] for r in hybrid} == {1e-9}
    assert {(r["params"]["pop_size"], r["params"]["max_iter"]) for r in paper} == {(12, 40)}
    euler = ExperimentSpec.from_dict({**SMALL, "metric": "euler", "algorithms": ["EOSMA-LM"]})
    with pytest.raises(SpecError, match="geodesic"):
        run_experiment(euler, tmp_path / "euler", workers=1)
