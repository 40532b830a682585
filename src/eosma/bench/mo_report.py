"""The report of a bi-objective experiment (``pareto_ik``; the paper's Table 8, Figs. 17/18):
report.md, results.csv (one row per run), fronts.csv (every archive member of every run),
report.json and PNG figures, from the store alone. :func:`eosma.bench.report.build_report`
calls :func:`build_mo_report` for stores of ``mode = "biobjective"``."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from eosma.bench import figures
from eosma.bench import fingerprint as fingerprints
from eosma.bench.paper_tables import MO_ALGORITHMS, PAPER_MO_SETTINGS, TABLE8
from eosma.bench.report_format import fmt, json_safe, plural, sessions_table
from eosma.bench.spec import ExperimentSpec, paper_pose
from eosma.bench.stats import (
    BOX_DECIMALS,
    Friedman,
    HVStats,
    box_hypervolume,
    compare_hv,
    reaches_box,
    reference_front,
    summarize_igd,
)
from eosma.optim.indicators import igd

FIGURES = {"fronts": "fronts.png", "fronts_all": "fronts_all_runs.png",
           "hv": "hv_boxplot.png", "wilcoxon": "wilcoxon.png"}
PAIRING = ("Friedman ranks are taken within each run index: run r of every algorithm forms one "
           "block (the runs are independent, each seeded from its own (algorithm, run) key, so "
           "the pairing is fixed but carries no meaning of its own); rank 1 = the highest HV, "
           "ties share the mean rank; only run indices that every algorithm has finished "
           "count.")
TIMING_NOTE = (
    "Times are `pareto_ik`'s `time_s`: the wall time (perf_counter) of one call of the compiled "
    "multi-objective kernel (`minimize_multi`: after the kernel is loaded and the initial "
    "population drawn; the problem build, the sort of the archive and the HV computation are "
    "outside), measured inside the worker process. Kernels were loaded before the first task "
    "(numba's load or compile is not counted); each worker process runs one task at a time, "
    "one process per core (or per one-thread Dask worker). `task_time_s` in results.csv is the "
    "worker's wall time around the whole `pareto_ik` call. The paper's times are MATLAB R2020b "
    "on an Intel i7-9700 (3.00 GHz).")


def _hv(v: float | None) -> str:
    return "—" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.6f}"


def _point(ref) -> str:
    return ", ".join(repr(float(v)) for v in ref)


def _runs(count: int) -> str:
    return f"{count} run {'index' if count == 1 else 'indices'}"


def median_run(rows: list[dict]) -> dict:
    """The run of the median HV: runs sorted by (HV, run index), the one at place
    (n − 1) // 2 (the lower median for an even count)."""
    ordered = sorted(rows, key=lambda r: (r["hypervolume"], r["run"]))
    return ordered[(len(ordered) - 1) // 2]


def _paper_context(spec: ExperimentSpec) -> tuple[str | None, str | None, dict, str]:
    """(pose, caption, the paper's rows, note) for this spec; no rows away from P1 / P2."""
    pose = paper_pose(spec)
    if pose is None:
        return None, None, {}, ("The paper has no Table 8 numbers for this target "
                                f"(robot {spec.robot}).")
    from eosma.ik.pareto import PAPER_POSES

    robot, pop, iters, archive, runs, metric = PAPER_MO_SETTINGS
    caption = f"Table 8, {pose}"
    note = (f"Paper values: {caption} ({runs} runs, N = {pop}, {iters} iterations, archive "
            f"{archive}, metric {metric} (Eq. 30), reference point "
            f"({_point(PAPER_POSES[pose][1])}); ten algorithms, so its "
            "Friedman ranks and places are among those ten).")
    ours = (spec.robot, spec.pop_size, spec.max_iter, spec.archive_size, spec.runs,
            spec.metric, tuple(spec.hv_ref))
    if ours != (robot, pop, iters, archive, runs, metric, tuple(PAPER_POSES[pose][1])):
        note += (f" **This spec differs** ({spec.runs} runs, N = {spec.pop_size}, "
                 f"{spec.max_iter} iterations, archive {spec.archive_size}, metric "
                 f"{spec.metric}, ref ({_point(spec.hv_ref)})): the columns "
                 "are not like for like.")
    labels = {a.label for a in spec.algorithms}
    if labels != set(MO_ALGORITHMS):
        note += (f" Our Friedman ranks are among this spec's {plural(len(labels), 'algorithm')}"
                 + (f" (not run here: {', '.join(sorted(set(MO_ALGORITHMS) - labels))})"
                    if set(MO_ALGORITHMS) - labels else "") + ".")
    # a label of the table, or the published-code variant of one, gets the paper's row
    rows = {a.label: TABLE8[pose][a.method] for a in spec.algorithms
            if a.method in TABLE8[pose] and (a.label == a.method
                                             or dict(a.params) == {"code_variant": 1.0})}
    return pose, caption, rows, note


def _results_table(table: list[HVStats], reference: str, box: float) -> list[str]:
    lines = [f"| Algorithm | Runs | HV mean | HV std | HV best | HV worst | HV median | FR | "
             f"Rank | Mean time (s) | Median time (s) | Mean nfev | p ({reference} vs) | "
             f"Runs at r1·r2 |", "|" + "---|" * 14]
    for s in table:
        lines.append(
            f"| {s.algorithm} | {s.runs} | {_hv(s.mean)} | {fmt(s.std)} | {_hv(s.best)} | "
            f"{_hv(s.worst)} | {_hv(s.median)} | {fmt(s.friedman_rank, 'r')} | "
            f"{'—' if s.rank is None else s.rank} | {fmt(s.mean_time_s, 't')} | "
            f"{fmt(s.median_time_s, 't')} | {s.mean_nfev:.0f} | {fmt(s.wilcoxon_p)} | "
            f"{s.box_runs} of {s.runs} |")
    return lines


def _igd_section(table: list[HVStats], igd_stats: dict[str, dict], kind: str,
                 n_ref: int) -> list[str]:
    if kind == "exact":
        what = ("the single point (0, 0): some run found an exact solution (both errors ≤ "
                "1e-12), which dominates every other point, so it is the whole Pareto front; "
                "IGD is then the distance from (0, 0) to the nearest member")
    else:
        what = (f"the best front known, the non-dominated union of every stored run's front "
                f"({plural(n_ref, 'point')}; no run found an exact solution)")
    lines = [f"IGD (moocore) of each run's final front against {what}; lower is better.", "",
             "| Algorithm | IGD mean | IGD median |", "|---|---|---|"]
    for s in table:
        g = igd_stats[s.algorithm]
        lines.append(f"| {s.algorithm} | {fmt(g['igd_mean'])} | {fmt(g['igd_median'])} |")
    return lines


def _paper_table(table: list[HVStats], paper: dict) -> list[str]:
    lines = ["| Algorithm | HV mean ours | HV mean paper | HV std ours | HV std paper | FR ours | "
             "FR paper | Rank ours | Rank paper | Time ours (s) | Time paper (s) |",
             "|" + "---|" * 11]
    for s in table:
        p = paper.get(s.algorithm, {})
        lines.append(
            f"| {s.algorithm} | {_hv(s.mean)} | {_hv(p.get('mean'))} | {fmt(s.std)} | "
            f"{fmt(p.get('std'))} | {fmt(s.friedman_rank, 'r')} | "
            f"{fmt(p.get('friedman_rank'), 'r')} | {'—' if s.rank is None else s.rank} | "
            f"{p.get('rank', '—')} | {fmt(s.mean_time_s, 't')} | {fmt(p.get('time_s'), 't')} |")
    return lines


def _write_results_csv(path: Path, rows: list[dict], ref) -> None:
    head = ["algorithm", "target", "run", "method", "params", "seed_spawn_key", "seed_int",
            "hypervolume", "reaches_box", "front_size", "knee", "knee_position_error",
            "knee_orientation_error", "min_position_error", "min_orientation_error", "igd",
            "nfev", "time_s", "task_time_s"]
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(head)
        for r in rows:
            F = r["F"]
            w.writerow([r["algorithm"], r["target"], r["run"], r["method"],
                        json.dumps(r["params"]), " ".join(map(str, r["seed"]["spawn_key"])),
                        r["seed"]["int"], repr(r["hypervolume"]),
                        int(reaches_box(r["hypervolume"], ref)), len(F), r["knee"],
                        repr(float(F[r["knee"], 0])), repr(float(F[r["knee"], 1])),
                        repr(float(F[:, 0].min())), repr(float(F[:, 1].min())),
                        repr(r["igd"]), r["nfev"],
                        repr(r["time_s"]), repr(r["task_time_s"])])


def _write_fronts_csv(path: Path, rows: list[dict]) -> None:
    dof = rows[0]["q"].shape[1] if rows else 0
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["algorithm", "run", "point", "position_error", "orientation_error",
                    *[f"q{i + 1}" for i in range(dof)]])
        for r in rows:
            for k, (f, q) in enumerate(zip(r["F"], r["q"], strict=True)):
                w.writerow([r["algorithm"], r["run"], k, repr(float(f[0])), repr(float(f[1])),
                            *[repr(float(v)) for v in q]])


def _figures(out: Path, spec: ExperimentSpec, by: dict[str, list[dict]],
             table: list[HVStats], reference: str, where: str) -> list[str]:
    labels = [s.algorithm for s in table]
    if not labels:
        return []
    figures.pareto_fronts({lab: [median_run(by[lab])["F"]] for lab in labels},
                          out / FIGURES["fronts"], f"Pareto fronts (median-HV run), {where}")
    figures.pareto_fronts({lab: [r["F"] for r in by[lab]] for lab in labels},
                          out / FIGURES["fronts_all"], f"Pareto fronts (all runs), {where}",
                          alpha=0.3)
    figures.hv_boxplot({lab: [r["hypervolume"] for r in by[lab]] for lab in labels},
                       out / FIGURES["hv"], f"Hypervolume over runs, {where}",
                       box=box_hypervolume(spec.hv_ref))
    made = [FIGURES["fronts"], FIGURES["fronts_all"], FIGURES["hv"]]
    p_values = {s.algorithm: s.wilcoxon_p for s in table if s.wilcoxon_p is not None}
    if p_values:
        figures.wilcoxon_bars(p_values, reference, out / FIGURES["wilcoxon"],
                              f"Wilcoxon rank-sum test on HV, {where}")
        made.append(FIGURES["wilcoxon"])
    return made


def _target_text(spec: ExperimentSpec, target: np.ndarray, pose: str | None) -> str:
    x, y, z, a, b, g = (float(v) for v in target)
    cm = ", ".join(f"{v:g}" for v in (100 * x, 100 * y, 100 * z))
    deg = ", ".join(f"{v:g}" for v in np.rad2deg([a, b, g]))
    name = f"the paper's {pose} " if pose else ""
    text = f"{name}({cm} cm, {deg} deg; Eq. 26 angles)"
    if pose == "P1":
        text += (" — the paper prints P1 with five numbers, (−25, 100, 50, 0, 0); read as "
                 "(−25, 100, 50, 0, 0, 0)")
    return text


def _markdown(spec: ExperimentSpec, target: np.ndarray, n_rows: int, n_expected: int,
              table: list[HVStats], fr: Friedman, reference: str, sessions: list[dict],
              made: list[str], medians: dict[str, int], igd_info: tuple) -> str:
    pose, caption, paper, paper_note = _paper_context(spec)
    box = box_hypervolume(spec.hv_ref)
    where = f"{spec.name} ({pose or 'bi-objective'})"
    md = [f"# Experiment `{spec.name}` (bi-objective)", "",
          f"Robot {spec.robot}, `pareto_ik` on one pose, {_target_text(spec, target, pose)}; "
          f"objectives f1 = position error (m), f2 = orientation error (rad, metric "
          f"{spec.metric}{', Eq. 30' if spec.metric == 'euler' else ''}); "
          f"{plural(len(spec.algorithms), 'algorithm')}, "
          f"{plural(spec.runs, 'independent run')} each, "
          f"N = {spec.pop_size}, {spec.max_iter} iterations, archive {spec.archive_size}; HV "
          f"reference point ({_point(spec.hv_ref)}); seed {spec.seed} (each "
          "run's int seed is the first 64-bit word of its (algorithm, run) seed sequence).", "",
          f"Tasks stored: {n_rows} of {n_expected}"
          + (" (complete)." if n_rows == n_expected else " (**incomplete**: rerun `eosma bench "
             "run` with the same spec to finish)."), "",
          f"## Results ({where})", "",
          "HV of each run's final archive at the reference point (moocore); std is the sample "
          f"standard deviation (ddof = 1); FR is the Friedman mean rank on HV, Rank its place; "
          f"p is the two-sided Wilcoxon rank-sum test of {reference} against the algorithm on "
          f"HV; \"runs at r1·r2\" counts runs whose HV equals the box r1·r2 = {box:.6f} (the "
          f"largest HV possible: a front holding (0, 0), an exact solution) to {BOX_DECIMALS} "
          "decimals.", "", *_results_table(table, reference, box), "", PAIRING, "",
          "## Distance to the front (IGD)", "", *_igd_section(table, *igd_info), ""]
    if caption:
        md += [f"## Beside the paper ({caption})", "", paper_note, "",
               *_paper_table(table, paper), ""]
    else:
        md += [paper_note, ""]
    md += ["## Friedman test", ""]
    if fr.p_value is None:
        md.append(f"Not computed (needs ≥ 3 algorithms and ≥ 2 complete run indices, and not "
                  f"every block tied); mean ranks over {_runs(fr.n_targets)} are in "
                  "the table.")
    else:
        md.append(f"χ² = {fr.statistic:.4g}, p = {fr.p_value:.3g} over "
                  f"{_runs(fr.n_targets)} and {len(fr.mean_ranks)} algorithms.")
    md += ["", "## How times were taken", "", TIMING_NOTE, "",
           "Runner sessions (overhead = (loop wall × slots − Σ task time) / Σ task time, "
           "with task time the worker's wall time around each `pareto_ik` call):", "",
           *sessions_table(sessions), "", "## Figures", ""]
    med = ", ".join(f"{lab} run {k}" for lab, k in medians.items())
    notes = {FIGURES["fronts"]: f" Each algorithm's front from its median-HV run (runs sorted "
                                f"by HV, the lower median): {med}.",
             FIGURES["fronts_all"]: " Every run's front, drawn lightly.",
             FIGURES["hv"]: " The dashed line is the box r1·r2."}
    for name in made:
        md += [f"![{name}]({name}){notes.get(name, '')}", ""]
    md += ["Every archive member of every run (objectives and joints, rad) is in fronts.csv.",
           ""]
    return "\n".join(md)


def build_mo_report(out: Path, spec: ExperimentSpec, targets: np.ndarray, rows: list[dict],
                    sessions: list[dict], reference: str | None = None) -> dict[str, Path]:
    """Write report.md, results.csv, fronts.csv, report.json and the figures into ``out``;
    returns the paths by kind."""
    reference = reference or "MOEOSMA"
    labels = [a.label for a in spec.algorithms]
    table, fr = compare_hv(rows, labels, spec.hv_ref, reference)
    pose, caption, paper, _ = _paper_context(spec)
    by = {s.algorithm: [r for r in rows if r["algorithm"] == s.algorithm] for s in table}
    front, kind = reference_front([r["F"] for r in rows]) if rows else (np.zeros((1, 2)), "")
    for r in rows:
        r["igd"] = igd(r["F"], front)
    igd_stats = {lab: summarize_igd([r["igd"] for r in rs]) for lab, rs in by.items()}
    medians = {lab: median_run(rs)["run"] for lab, rs in by.items()}
    n_expected = spec.runs * len(labels)
    where = f"{spec.name} ({pose or 'bi-objective'})"
    made = _figures(out, spec, by, table, reference, where)
    paths = {"markdown": out / "report.md", "csv": out / "results.csv",
             "fronts_csv": out / "fronts.csv", "json": out / "report.json"}
    paths["markdown"].write_text(
        _markdown(spec, targets[0], len(rows), n_expected, table, fr, reference, sessions,
                  made, medians, (igd_stats, kind, len(front))) + "\n", encoding="utf-8")
    _write_results_csv(paths["csv"], rows, spec.hv_ref)
    _write_fronts_csv(paths["fronts_csv"], rows)
    data: dict[str, Any] = {
        "spec": spec.to_dict(), "target": targets[0].tolist(), "paper_pose": pose,
        "tasks_stored": len(rows), "tasks_expected": n_expected, "reference": reference,
        "ref": list(spec.hv_ref), "box_hypervolume": box_hypervolume(spec.hv_ref),
        "box_decimals": BOX_DECIMALS, "paper_table": caption,
        "algorithms": {s.algorithm: {**s.as_dict(), **igd_stats[s.algorithm],
                                     "median_hv_run": medians[s.algorithm],
                                     "paper": paper.get(s.algorithm)} for s in table},
        "igd_reference": {"kind": kind, "points": front.tolist()},
        "friedman": {"mean_ranks": fr.mean_ranks, "n_runs": fr.n_targets,
                     "statistic": fr.statistic, "p_value": fr.p_value, "pairing": PAIRING},
        "sessions": sessions, "mixed_fingerprints": fingerprints.is_mixed(sessions),
        "figures": made, "timing": TIMING_NOTE,
    }
    paths["json"].write_text(json.dumps(json_safe(data), indent=2) + "\n", encoding="utf-8")
    paths.update({name: out / name for name in made})
    return paths
