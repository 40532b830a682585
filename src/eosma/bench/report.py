"""``eosma bench report DIR``: report.md (tables), results.csv (one row per task),
report.json (numbers) and PNG figures, from the store in DIR alone. Bi-objective experiments
get Table 8's report instead (:mod:`eosma.bench.mo_report`, which adds fronts.csv)."""

from __future__ import annotations

import csv
import json
from collections.abc import Collection
from pathlib import Path

import numpy as np

from eosma.bench import figures
from eosma.bench import fingerprint as fingerprints
from eosma.bench.errors import BenchError
from eosma.bench.paper_tables import FIELDS as PAPER_FIELDS
from eosma.bench.paper_tables import PAPER_SETTINGS, paper_table
from eosma.bench.report_format import fmt, json_safe, plural, sessions_table
from eosma.bench.spec import ExperimentSpec
from eosma.bench.stats import AlgorithmStats, Friedman, compare
from eosma.bench.store import Store

FIGURES = {
    "targets": "targets.png", "convergence": "convergence.png", "errors": "errors_boxplot.png",
    "times": "solve_times.png", "wilcoxon": "wilcoxon.png",
}
TIMING_NOTE = (
    "Times are `solve_ik`'s `time_s`: the wall time (perf_counter) of the compiled optimizer "
    "runs of one task, all restarts of the success rule summed, measured inside the worker "
    "process. Kernels were loaded before the first task (numba's load or compile is not "
    "counted); each worker process runs one task at a time, one process per core (or per "
    "one-thread Dask worker). The table gives the mean and the median over tasks. `task_time_s`"
    " in results.csv adds `solve_ik`'s Python work around the runs (building the problem, FK "
    "of the answer). The paper's times are MATLAB R2020b on an Intel i7-9700 (3.00 GHz).")


def _paper_context(spec: ExperimentSpec) -> tuple[str | None, dict, str]:
    """(caption, table, note) of the paper's table for this spec; no table for another
    robot."""
    robot, pop, iters = PAPER_SETTINGS[spec.mode]
    if spec.robot != robot:
        return None, {}, f"The paper has no numbers for robot {spec.robot}."
    caption, table = paper_table(spec.mode)
    note = f"Paper values: {caption} (100 targets, one run each, N = {pop}, {iters} iterations)."
    ours = (spec.pop_size, spec.max_iter, spec.success_threshold, spec.max_failures)
    if ours != (pop, iters, 1e-6, 10):
        note += (f" **This spec differs** (N = {spec.pop_size}, {spec.max_iter} iterations, "
                 f"threshold {spec.success_threshold:g}, {spec.max_failures} failures): the "
                 "columns are not like for like.")
    if spec.max_nfev is not None:
        note += (f" **Equal evaluations** ({spec.max_nfev:,} per run for every metaheuristic), "
                 "not the paper's protocol: the columns are not like for like.")
    return caption, table, note


PYTHON_MARK = "†"
PYTHON_NOTE = (f"{PYTHON_MARK} Python ask/tell optimizer: its times are not comparable with the "
               "compiled kernels'.")


def _python_labels(spec: ExperimentSpec) -> set[str]:
    """Labels of Python ask/tell algorithms, whose time cells get a †; one that cannot be
    loaded now (a plugin not installed) stays unmarked."""
    from eosma.optim.registry import is_compiled

    return {a.label for a in spec.algorithms if is_compiled(a.method) is False}


def _time(v: float | None, label: str, python: Collection[str]) -> str:
    cell = fmt(v, "t")
    return cell + PYTHON_MARK if label in python and cell != "—" else cell


PROTOCOL_NOTE = (
    "the paper's: every algorithm gets the same population size N and iterations, not the "
    "same evaluations, so the evaluations per run differ by algorithm (EOSMA with q = 1, "
    "scenario 2, evaluates 2N points per iteration, twice what EO, SMA and most others do); "
    "see the Evaluations / run column.")
EQUAL_NFEV_NOTE = (
    "equal evaluations (`budget = \"nfev\"`): every metaheuristic's run may spend at most "
    "N·T = {nfev:,} evaluations, and runs for as many iterations as spend them (the budget "
    "divided by its evaluations per iteration: EOSMA with q = 1 does T/2), so that its "
    "schedule runs to its end. eosma's own EOSMA-LM and MULTISTART-LM are not budgeted this "
    "way: they stop at their tolerance, with their own restart budget. See the Evaluations / "
    "run column.")


def protocol_note(spec: ExperimentSpec) -> str:
    """Which budget protocol the tables of ``spec`` follow, in one paragraph."""
    if spec.max_nfev is None:
        return PROTOCOL_NOTE
    return EQUAL_NFEV_NOTE.format(nfev=spec.max_nfev)


def _results_table(table: list[AlgorithmStats], reference: str,
                   python: Collection[str] = ()) -> list[str]:
    lines = [f"| Algorithm | Tasks | Success | Worst | Mean | Best | Std | Median | "
             f"Evaluations / run | Mean time (s) | Median time (s) | p ({reference} vs) | "
             f"Friedman rank |", "|" + "---|" * 13]
    for s in table:
        evals = "-" if s.nfev_per_run is None else f"{s.nfev_per_run:,.0f}"
        lines.append(
            f"| {s.algorithm} | {s.runs} | {fmt(s.success_rate, 'pct')} | {fmt(s.worst)} | "
            f"{fmt(s.mean)} | {fmt(s.best)} | {fmt(s.std)} | {fmt(s.median)} | {evals} | "
            f"{_time(s.mean_time_s, s.algorithm, python)} | "
            f"{_time(s.median_time_s, s.algorithm, python)} | "
            f"{fmt(s.wilcoxon_p)} | {fmt(s.friedman_rank, 'r')} |")
    return lines


def _paper_table(table: list[AlgorithmStats], paper: dict,
                 python: Collection[str] = ()) -> list[str]:
    head = ["Worst", "Mean", "Best", "Std", "Mean time (s)"]
    lines = ["| Algorithm | " + " | ".join(f"{h} ours | {h} paper" for h in head) + " |",
             "|" + "---|" * (1 + 2 * len(head))]
    ours_fields = ("worst", "mean", "best", "std", "mean_time_s")
    for s in table:
        p = paper.get(s.algorithm, {})
        cells = []
        for ours_key, paper_key in zip(ours_fields, PAPER_FIELDS, strict=True):
            kind = "t" if paper_key == "time_s" else "e"
            ours = (_time(s.mean_time_s, s.algorithm, python) if paper_key == "time_s"
                    else fmt(getattr(s, ours_key), kind))
            cells += [ours, fmt(p.get(paper_key), kind)]
        lines.append(f"| {s.algorithm} | " + " | ".join(cells) + " |")
    return lines


def _write_csv(path: Path, rows: list[dict], dof: int) -> None:
    head = ["algorithm", "target", "run", "method", "params", "seed_spawn_key", "fitness",
            "success", "position_error", "orientation_error", "rotation_error",
            "within_limits", "nfev", "nit", "restarts", "time_s", "task_time_s",
            *[f"q{i + 1}" for i in range(dof)], "run_fitness"]
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(head)
        for r in rows:
            w.writerow([r["algorithm"], r["target"], r["run"], r["method"],
                        json.dumps(r["params"]), " ".join(map(str, r["seed"]["spawn_key"])),
                        repr(r["fitness"]), int(r["success"]), repr(r["position_error"]),
                        "" if r["orientation_error"] is None else repr(r["orientation_error"]),
                        "" if r["rotation_error"] is None else repr(r["rotation_error"]),
                        int(r["within_limits"]), r["nfev"], r["nit"], r["restarts"],
                        repr(r["time_s"]), repr(r["task_time_s"]), *map(repr, r["q"]),
                        json.dumps(r["run_fitness"])])


def _figures(out: Path, spec: ExperimentSpec, targets: np.ndarray, rows: list[dict],
             table: list[AlgorithmStats], reference: str) -> list[str]:
    labels = [s.algorithm for s in table]
    scen = f"{spec.name} ({spec.mode})"
    by = {lab: [r for r in rows if r["algorithm"] == lab] for lab in labels}
    made = []
    figures.targets_3d(targets, spec.mode, out / FIGURES["targets"],
                       f"{len(targets)} targets in the workspace, {scen}")
    made.append(FIGURES["targets"])
    if not labels:
        return made
    figures.convergence({lab: [r["history"] for r in by[lab]] for lab in labels},
                        out / FIGURES["convergence"], f"Average convergence, {scen}")
    figures.error_boxplot({lab: [r["fitness"] for r in by[lab]] for lab in labels},
                          out / FIGURES["errors"], f"Final fitness, {scen}")
    times = {}
    for lab in labels:
        per_target: dict[int, list[float]] = {}
        for r in by[lab]:
            per_target.setdefault(r["target"], []).append(r["time_s"])
        times[lab] = np.array([np.mean(per_target[t]) for t in sorted(per_target)])
    figures.solve_times(times, out / FIGURES["times"], f"Solve time per target, {scen}")
    made += [FIGURES["convergence"], FIGURES["errors"], FIGURES["times"]]
    p_values = {s.algorithm: s.wilcoxon_p for s in table if s.wilcoxon_p is not None}
    if p_values:
        figures.wilcoxon_bars(p_values, reference, out / FIGURES["wilcoxon"],
                              f"Wilcoxon rank-sum test, {scen}")
        made.append(FIGURES["wilcoxon"])
    return made


def _markdown(spec: ExperimentSpec, n_rows: int, n_expected: int, table: list[AlgorithmStats],
              fr: Friedman, reference: str, sessions: list[dict], made: list[str]) -> str:
    caption, paper, paper_note = _paper_context(spec)
    python = _python_labels(spec)
    python_note = [PYTHON_NOTE, ""] if python & {s.algorithm for s in table} else []
    t = spec.targets
    source = (f"file {t.file}" if t.file else
              f"random (FK of uniform joints), seed {spec.seed if t.seed is None else t.seed}")
    md = [f"# Experiment `{spec.name}`", "",
          f"Robot {spec.robot}"
          + ("" if spec.urdf is None else f" (URDF {spec.urdf.path}, "
             f"{spec.urdf.base_link or 'root'} → {spec.urdf.tip_link or 'leaf'})")
          + f", mode **{spec.mode}** (metric {spec.metric}), "
          f"{plural(len(spec.algorithms), 'algorithm')}, {plural(t.count, 'target')} ({source}), "
          f"{plural(spec.runs, 'run')} per target and algorithm, N = {spec.pop_size}, "
          f"{spec.max_iter} iterations"
          + ("" if spec.max_nfev is None else f" (at most {spec.max_nfev:,} evaluations per run)")
          + ", success when the "
          f"fitness is below {spec.success_threshold:g} (up to {spec.max_failures} runs), "
          f"seed {spec.seed}.", "",
          f"Tasks stored: {n_rows} of {n_expected}"
          + (" (complete)." if n_rows == n_expected else " (**incomplete**: rerun `eosma bench "
             "run` with the same spec to finish)."), "",
          "## Results", "",
          "Each task's value is its final fitness (the best run under the success rule); std "
          f"is the sample standard deviation (ddof = 1); p is the two-sided Wilcoxon rank-sum "
          f"test of {reference} against the algorithm; Friedman rank is the mean rank over "
          "targets (1 = best). Evaluations / run is the median over tasks of a task's "
          "evaluations divided by the runs it made.", "",
          f"Protocol: {protocol_note(spec)}", "",
          *_results_table(table, reference, python), "", *python_note]
    if caption:
        md += [f"## Beside the paper ({caption})", "", paper_note, "",
               *_paper_table(table, paper, python), "", *python_note]
    else:
        md += [paper_note, ""]
    md += ["## Friedman test", ""]
    if fr.p_value is None:
        md.append(f"Not computed (needs ≥ 3 algorithms and ≥ 2 complete targets, and not every "
                  f"row tied); mean ranks over {fr.n_targets} targets are in the table.")
    else:
        md.append(f"χ² = {fr.statistic:.4g}, p = {fr.p_value:.3g} over {fr.n_targets} targets "
                  f"and {len(fr.mean_ranks)} algorithms.")
    md += ["", "## How times were taken", "", TIMING_NOTE, "",
           "Runner sessions (overhead = (loop wall × slots − Σ task time) / Σ task time, "
           "with task time the worker's wall time around each `solve_ik` call):", "",
           *sessions_table(sessions), "", "## Figures", ""]
    notes = {FIGURES["errors"]: " Results below 1e-18 are set to 1e-18, as the paper does.",
             FIGURES["convergence"]: " Mean over tasks of the best run's best-so-far fitness; "
                                     "means below 1e-18 drawn at 1e-18."}
    for name in made:
        md += [f"![{name}]({name}){notes.get(name, '')}", ""]
    return "\n".join(md)


def build_report(out: str | Path, reference: str | None = None) -> dict[str, Path]:
    """Write report.md, results.csv, report.json and the figures into ``out``; returns the
    paths by kind. ``reference``: the algorithm tested against the others (default EOSMA,
    MOEOSMA in a bi-objective experiment)."""
    out = Path(out)
    with Store.open(out) as store:
        spec = store.spec()
        targets = store.targets()
        rows = store.results()
        sessions = store.sessions()
    labels = [a.label for a in spec.algorithms]
    if reference is not None:
        by_upper = {lab.upper(): lab for lab in labels}
        if reference.upper() not in by_upper:
            raise BenchError(f"--reference {reference!r} is not an algorithm of this "
                             f"experiment; choose one of {', '.join(labels)}")
        reference = by_upper[reference.upper()]
    if spec.multiobjective:
        from eosma.bench.mo_report import build_mo_report

        return build_mo_report(out, spec, targets, rows, sessions, reference)
    reference = reference or "EOSMA"
    table, fr = compare(rows, labels, reference)
    caption, paper, _ = _paper_context(spec)
    n_expected = len(targets) * spec.runs * len(labels)
    made = _figures(out, spec, targets, rows, table, reference)
    paths = {"markdown": out / "report.md", "csv": out / "results.csv",
             "json": out / "report.json"}
    paths["markdown"].write_text(
        _markdown(spec, len(rows), n_expected, table, fr, reference, sessions, made) + "\n",
        encoding="utf-8")
    _write_csv(paths["csv"], rows, len(rows[0]["q"]) if rows else 0)
    data = {
        "spec": spec.to_dict(), "tasks_stored": len(rows), "tasks_expected": n_expected,
        "reference": reference, "paper_table": caption,
        "algorithms": {s.algorithm: {**s.as_dict(), "paper": paper.get(s.algorithm)}
                       for s in table},
        "friedman": {"mean_ranks": fr.mean_ranks, "n_targets": fr.n_targets,
                     "statistic": fr.statistic, "p_value": fr.p_value},
        "sessions": sessions, "mixed_fingerprints": fingerprints.is_mixed(sessions),
        "figures": made, "timing": TIMING_NOTE, "protocol": protocol_note(spec),
    }
    paths["json"].write_text(json.dumps(json_safe(data), indent=2) + "\n", encoding="utf-8")
    paths.update({name: out / name for name in made})
    return paths
