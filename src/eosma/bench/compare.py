"""``eosma bench compare DIR... --out DIR``: several single-objective studies side by side
(robots, scenarios, budget protocols), with one table per robot and a Friedman ranking over
all of them.

Per study, each algorithm's row is the one of its own report (:func:`eosma.bench.stats.compare`).
The cross-study ranking takes the algorithms (by label) that every study has; its blocks are
the (study, target) pairs that all of them finished, each ranked by final fitness within the
block (the paper's Friedman test on Tables 5 / 7, pooled over studies: the fitness scales of
the studies never meet, only ranks do). The table of mean ranks per study shows where the
pooled ranking comes from.

Ranks on raw fitness tell 1e-17 from 1e-12, two exact answers: they reward the methods that
keep polishing after the success threshold, not those that solve more targets. A second
ranking therefore ties every fitness below its study's success threshold (solved is solved),
and a third table gives the median solve times.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from eosma.bench.errors import BenchError
from eosma.bench.report import protocol_note
from eosma.bench.report_format import fmt, json_safe
from eosma.bench.spec import ExperimentSpec
from eosma.bench.stats import AlgorithmStats, Friedman, compare, friedman, target_matrix
from eosma.bench.store import Store

RANKS_FIGURE = "ranks.png"


@dataclass
class Study:
    """One study folder: its spec, rows and per-algorithm statistics."""

    folder: Path
    spec: ExperimentSpec
    rows: list[dict]
    table: list[AlgorithmStats]
    friedman: Friedman

    @property
    def title(self) -> str:
        protocol = "equal nfev" if self.spec.max_nfev is not None else "paper protocol"
        return f"{self.spec.name}: {self.spec.robot}, {self.spec.mode}, {protocol}"


def load_study(folder: str | Path, reference: str) -> Study:
    """A finished or partial single-objective study, with its statistics."""
    folder = Path(folder)
    with Store.open(folder) as store:
        spec, rows = store.spec(), store.results()
    if spec.multiobjective:
        raise BenchError(f"{folder} is a bi-objective study; compare single-objective ones")
    labels = [a.label for a in spec.algorithms]
    table, fr = compare(rows, labels, reference)
    return Study(folder, spec, rows, table, fr)


def pooled_friedman(studies: Sequence[Study], tie_solved: bool = False
                    ) -> tuple[Friedman, list[str]]:
    """Friedman over every (study, target) block that all common algorithms finished; and the
    common labels (in the first study's order). ``tie_solved``: every fitness below its
    study's success threshold counts as 0 (ties)."""
    common = [a.label for a in studies[0].spec.algorithms
              if all(a.label in {b.label for b in s.spec.algorithms} for s in studies[1:])]
    blocks = []
    for s in studies:
        m = target_matrix(s.rows, common)[0]
        blocks.append(np.where(m < s.spec.success_threshold, 0.0, m) if tie_solved else m)
    matrix = np.vstack(blocks) if blocks else np.zeros((0, len(common)))
    return friedman(matrix, common), common


def _row(study: Study, label: str) -> AlgorithmStats | None:
    return next((r for r in study.table if r.algorithm == label), None)


def _study_table(study: Study) -> list[str]:
    lines = ["| Algorithm | Tasks | Success | Median fitness | Mean fitness | Evaluations / run "
             "| Median time (s) | Friedman rank |", "|" + "---|" * 8]
    for s in sorted(study.table, key=lambda s: (s.friedman_rank is None, s.friedman_rank)):
        evals = "-" if s.nfev_per_run is None else f"{s.nfev_per_run:,.0f}"
        lines.append(f"| {s.algorithm} | {s.runs} | {fmt(s.success_rate, 'pct')} | "
                     f"{fmt(s.median)} | {fmt(s.mean)} | {evals} | "
                     f"{fmt(s.median_time_s, 't')} | {fmt(s.friedman_rank, 'r')} |")
    return lines


def _rank_table(studies: Sequence[Study], pooled: Friedman, tied: Friedman, common: list[str]
                ) -> list[str]:
    names = [s.spec.name for s in studies]
    lines = ["| Algorithm | Pooled rank | Rank, solved tied | " + " | ".join(names)
             + " | Success (all) |", "|" + "---|" * (4 + len(names))]
    for label in sorted(common, key=lambda lab: pooled.mean_ranks.get(lab, np.inf)):
        ranks = []
        ok = total = 0
        for s in studies:
            row = _row(s, label)
            ranks.append(fmt(None if row is None else row.friedman_rank, "r"))
            if row is not None:
                ok += round(row.success_rate * row.runs)
                total += row.runs
        rate = ok / total if total else None
        success = "—" if rate is None else f"{100 * rate:.1f} % ({ok}/{total})"
        lines.append(f"| {label} | {fmt(pooled.mean_ranks.get(label), 'r')} | "
                     f"{fmt(tied.mean_ranks.get(label), 'r')} | "
                     + " | ".join(ranks) + f" | {success} |")
    return lines


def _time_table(studies: Sequence[Study], common: list[str]) -> list[str]:
    names = [s.spec.name for s in studies]
    lines = ["| Algorithm | " + " | ".join(names) + " |", "|" + "---|" * (1 + len(names))]
    for label in common:
        cells = [fmt(None if (row := _row(s, label)) is None else row.median_time_s, "t")
                 for s in studies]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return lines


def _friedman_line(fr: Friedman, n_algorithms: int, what: str) -> str:
    if fr.p_value is None:
        return (f"Friedman test ({what}) not computed (needs ≥ 3 common algorithms and ≥ 2 "
                f"blocks); {fr.n_targets} blocks.")
    return (f"Friedman ({what}) over {fr.n_targets} (study, target) blocks and "
            f"{n_algorithms} algorithms that every study has: χ² = {fr.statistic:.4g}, "
            f"p = {fr.p_value:.3g}.")


def _markdown(studies: Sequence[Study], pooled: Friedman, tied: Friedman, common: list[str],
              figure: str | None) -> str:
    md = ["# Studies compared", "",
          f"{len(studies)} studies; per-study rows as in each study's own report (`eosma "
          "bench report`). Friedman ranks: 1 = the lowest final fitness on a target. "
          "\"Rank, solved tied\" ranks again with every fitness below the study's success "
          "threshold counted as 0: raw fitness tells 1e-17 from 1e-12, two exact answers, "
          "so it rewards polishing past the threshold, not solving more targets.", "",
          "## Ranking over all studies", "", _friedman_line(pooled, len(common), "raw fitness"),
          _friedman_line(tied, len(common), "solved tied"), "",
          *_rank_table(studies, pooled, tied, common), ""]
    if figure:
        md += [f"![Mean Friedman rank per study]({figure})", ""]
    md += ["## Median solve time (s) per study", "",
           "The median over targets of a task's kernel time (all restarts of the success "
           "rule), as in each study's report.", "", *_time_table(studies, common), ""]
    for robot in dict.fromkeys(s.spec.robot for s in studies):
        md += [f"## Robot {robot}", ""]
        for study in (s for s in studies if s.spec.robot == robot):
            spec = study.spec
            md += [f"### {study.title}", "",
                   f"From `{study.folder}`: {len(study.rows)} tasks, N = {spec.pop_size}, "
                   f"{spec.max_iter} iterations, metric {spec.metric}, success below "
                   f"{spec.success_threshold:g}. Protocol: {protocol_note(spec)}", "",
                   *_study_table(study), ""]
    return "\n".join(md)


def build_comparison(folders: Sequence[str | Path], out: str | Path,
                     reference: str = "EOSMA") -> dict[str, Path]:
    """Write comparison.md, comparison.json and the rank figure into ``out``."""
    if len(folders) < 2:
        raise BenchError("compare needs at least two study folders")
    studies = [load_study(f, reference) for f in folders]
    names = [s.spec.name for s in studies]
    if len(set(names)) < len(names):
        raise BenchError(f"two folders hold studies of one name ({', '.join(names)}); "
                         "give each spec its own name")
    pooled, common = pooled_friedman(studies)
    tied, _ = pooled_friedman(studies, tie_solved=True)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = {"markdown": out / "comparison.md", "json": out / "comparison.json"}
    figure = None
    if common:
        from eosma.bench.figures import rank_heatmap

        ranks = np.array([[np.nan if (row := _row(s, lab)) is None or row.friedman_rank is None
                           else row.friedman_rank for s in studies] for lab in common])
        rank_heatmap(ranks, common, names, out / RANKS_FIGURE,
                     "Mean Friedman rank per study (1 = best)")
        figure = RANKS_FIGURE
        paths["ranks"] = out / RANKS_FIGURE
    paths["markdown"].write_text(_markdown(studies, pooled, tied, common, figure) + "\n",
                                 encoding="utf-8")
    data = {"studies": [{"folder": str(s.folder), "spec": s.spec.to_dict(),
                         "tasks": len(s.rows), "protocol": protocol_note(s.spec),
                         "algorithms": {r.algorithm: r.as_dict() for r in s.table}}
                        for s in studies],
            "pooled_friedman": {"algorithms": common, "mean_ranks": pooled.mean_ranks,
                                "blocks": pooled.n_targets, "statistic": pooled.statistic,
                                "p_value": pooled.p_value},
            "pooled_friedman_solved_tied": {"mean_ranks": tied.mean_ranks,
                                            "statistic": tied.statistic,
                                            "p_value": tied.p_value}}
    paths["json"].write_text(json.dumps(json_safe(data), indent=2) + "\n", encoding="utf-8")
    return paths
