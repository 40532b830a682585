"""The race figure and table of the performance page (docs/guide/performance.md) and the
README, from the measured race in ``benchmarks/data/race.json`` (written down from
``benchmarks/bench_gradient_ik.py --sections race``).

    python benchmarks/race_figure.py            # writes docs/assets/race.png, prints the table

``tests/test_docs.py`` checks that the README's and the performance page's tables are this
script's rows.
"""

from __future__ import annotations

import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "benchmarks" / "data" / "race.json"
FIGURE = ROOT / "docs" / "assets" / "race.png"


def load() -> dict:
    return json.loads(DATA.read_text(encoding="utf-8"))


def _ratio(r: list[float]) -> str:
    lo, hi = min(r), max(r)
    return f"{lo:.2f}" if lo == hi else f"{lo:.2f}–{hi:.2f}"


def table_rows(race: dict | None = None) -> list[str]:
    """The table's lines: success at 1e-9 and median time per solver, the ratio as a range."""
    race = race or load()
    rows = ["| robot | eosma | ik_LM (C++) | TRAC-IK | ratio |", "|---|---|---|---|---|"]
    for r in race["robots"]:
        e, lm, tr = r["eosma"], r["ik_LM"], r["TRAC-IK"]
        rows.append(f"| {r['robot']} | {e[0]:g} %, {e[1]:.3f} ms | {lm[0]:g} %, {lm[1]:.3f} ms "
                    f"| {tr[0]:g} %, {tr[1]:.3f} ms | {_ratio(r['ratio'])} |")
    return rows


def figure(path: Path = FIGURE) -> Path:
    """Median solve time per robot and solver, log scale, success rates on the bars."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    race = load()
    names = [r["robot"] for r in race["robots"]]
    solvers = ["eosma", "ik_LM", "TRAC-IK"]
    x = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(7, 3.4), dpi=120)
    for k, solver in enumerate(solvers):
        ms = [r[solver][1] for r in race["robots"]]
        bars = ax.bar(x + (k - 1) * 0.27, ms, 0.27, label=solver)
        for bar, r in zip(bars, race["robots"], strict=True):
            ax.text(bar.get_x() + bar.get_width() / 2, bar.get_height() * 1.08,
                    f"{r[solver][0]:g}%", ha="center", fontsize=7)
    ax.set_yscale("log")
    ax.set_ylim(0.015, 4)
    ax.set_yticks([0.03, 0.1, 0.3, 1], ["0.03", "0.1", "0.3", "1"])
    ax.minorticks_off()
    ax.set_xticks(x, names)
    ax.set_ylabel("median time per solve (ms)")
    ax.set_title("1000 random reachable poses per arm, success at 1e-9 m and rad", fontsize=9)
    ax.legend(fontsize=8, loc="upper center", ncols=3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


if __name__ == "__main__":
    print(f"wrote {figure().relative_to(ROOT)}")
    print("\n".join(table_rows()))
