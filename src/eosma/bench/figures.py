"""PNG figures of an experiment (matplotlib, Agg backend), after the paper's Figs. 7–18."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

FLOOR = 1e-18  # the paper sets results below 1e-18 to 1e-18 in its box plots (Figs. 10, 15)


def _plt():
    from eosma.extras import pyplot

    return pyplot()


REFERENCES = ("EOSMA", "MOEOSMA")


def _colors(n: int) -> list:
    """tab20's ten strong colours first, then its ten light ones."""
    cmap = _plt().get_cmap("tab20")
    order = [*range(0, 20, 2), *range(1, 20, 2)]
    return [cmap(order[i % 20]) for i in range(n)]


def _styles(labels: Sequence[str]) -> list[dict]:
    """One distinct line style per algorithm: the paper's algorithm in thick black, the others
    in tab20 colours, dashed once the twenty colours are used up."""
    colors = iter(_colors(len(labels)))
    styles = []
    k = 0
    for label in labels:
        if label in REFERENCES:
            styles.append({"color": "black", "lw": 2.2, "ls": "-", "zorder": 5})
            continue
        styles.append({"color": next(colors), "lw": 1.3, "ls": "-" if k < 20 else "--"})
        k += 1
    return styles


def _save(fig, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    _plt().close(fig)


def _log_line_axes(ax, xlabel: str, ylabel: str, title: str) -> None:
    """Log y, labels, grid and a two-column legend: the line plots of Figs. 8/13 and 9/14."""
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)


def mean_curve(histories: Sequence[np.ndarray]) -> np.ndarray:
    """Mean best-so-far fitness per iteration; a shorter history (early stop) is padded
    with its last value."""
    n = max(len(h) for h in histories)
    padded = np.array([np.pad(h, (0, n - len(h)), mode="edge") for h in histories])
    return padded.mean(axis=0)


def convergence(histories: Mapping[str, Sequence[np.ndarray]], path: Path, title: str) -> None:
    """Average convergence curves, log y (Figs. 8 and 13), means below 1e-18 drawn at 1e-18."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 5))
    for (label, hs), style in zip(histories.items(), _styles(list(histories)), strict=True):
        curve = np.maximum(mean_curve(hs), FLOOR)
        ax.plot(np.arange(1, len(curve) + 1), curve, label=label, **style)
    _log_line_axes(ax, "iteration", "mean best fitness (floored at 1e-18)", title)
    _save(fig, path)


def error_boxplot(values: Mapping[str, Sequence[float]], path: Path, title: str) -> None:
    """Box plot of final fitness per algorithm, log y, values below 1e-18 set to 1e-18
    (Figs. 10 and 15)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(max(6, 0.55 * len(values) + 2), 5))
    data = [np.maximum(np.asarray(v, dtype=float), FLOOR) for v in values.values()]
    ax.boxplot(data, showfliers=True)
    ax.set_xticks(np.arange(1, len(data) + 1), list(values))
    ax.set_yscale("log")
    ax.set_ylabel("final fitness (values < 1e-18 set to 1e-18)")
    ax.set_title(title)
    ax.tick_params(axis="x", rotation=45)
    ax.grid(True, axis="y", alpha=0.3)
    _save(fig, path)


def solve_times(times: Mapping[str, np.ndarray], path: Path, title: str) -> None:
    """Solve time per target (mean over runs) for each algorithm, log y (Figs. 9 and 14)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 5))
    for (label, t), style in zip(times.items(), _styles(list(times)), strict=True):
        style = {**style, "lw": min(style["lw"], 1.4)}
        ax.plot(np.arange(len(t)), t, label=label, marker=".", ms=3, **style)
    _log_line_axes(ax, "target", "solve time (s)", title)
    _save(fig, path)


def wilcoxon_bars(p_values: Mapping[str, float], reference: str, path: Path,
                  title: str) -> None:
    """Rank-sum p-value of ``reference`` against each algorithm, log y, with p = 0.05 marked
    (Figs. 11 and 16)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(max(6, 0.55 * len(p_values) + 2), 5))
    labels = list(p_values)
    heights = [max(p, 1e-300) for p in p_values.values()]
    ax.bar(labels, heights, color="tab:blue")
    ax.axhline(0.05, color="tab:red", ls="--", lw=1, label="p = 0.05")
    ax.set_yscale("log")
    ax.set_ylabel(f"p-value, {reference} vs algorithm")
    ax.set_title(title)
    ax.tick_params(axis="x", rotation=45)
    ax.legend()
    _save(fig, path)


def targets_3d(targets: np.ndarray, mode: str, path: Path, title: str,
               axis_length: float = 0.1) -> None:
    """Targets in the workspace, coloured by height (Fig. 7); in pose mode a short line along
    each target's approach (z) axis shows its orientation (Fig. 12)."""
    plt = _plt()
    arr = np.asarray(targets, dtype=float)
    positions = arr if mode == "position" else arr[:, :3, 3]
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    sc = ax.scatter(*positions.T, c=positions[:, 2], cmap="viridis", s=14)
    if mode == "pose":
        ends = positions + axis_length * arr[:, :3, 2]
        for p, e in zip(positions, ends, strict=True):
            ax.plot(*np.stack([p, e]).T, color="0.3", lw=0.8)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(title)
    fig.colorbar(sc, ax=ax, shrink=0.6, label="height z (m)")
    _save(fig, path)


_MARKERS = "os^vD<>phx*+"


def pareto_fronts(fronts: Mapping[str, Sequence[np.ndarray]], path: Path, title: str,
                  alpha: float = 1.0) -> None:
    """Pareto fronts (position error, orientation error) per algorithm, linear axes (Figs. 17
    and 18): each front as markers joined in order of position error; several fronts per
    algorithm are drawn in the same colour (with ``alpha`` < 1 for light overlays)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 6))
    for i, ((label, fs), color) in enumerate(zip(fronts.items(), _colors(len(fronts)),
                                                 strict=True)):
        for k, F in enumerate(fs):
            F = np.asarray(F, dtype=float).reshape(-1, 2)
            F = F[np.argsort(F[:, 0], kind="stable")]
            ax.plot(F[:, 0], F[:, 1], color=color, lw=0.8 if alpha == 1 else 0.5,
                    marker=_MARKERS[i % len(_MARKERS)], ms=4 if alpha == 1 else 2.5,
                    alpha=alpha, label=label if k == 0 else None)
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.set_xlabel("position error f1 (m)")
    ax.set_ylabel("orientation error f2 (rad)")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    legend = ax.legend(fontsize=7, ncol=2)
    for handle in legend.legend_handles:
        handle.set_alpha(1)
    _save(fig, path)


def hv_boxplot(values: Mapping[str, Sequence[float]], path: Path, title: str,
               box: float | None = None) -> None:
    """Box plot of the runs' hypervolume per algorithm, linear y, with the box r1·r2 (the
    largest HV possible) marked."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(max(6, 0.55 * len(values) + 2), 5))
    data = [np.asarray(v, dtype=float) for v in values.values()]
    ax.boxplot(data, showfliers=True)
    ax.set_xticks(np.arange(1, len(data) + 1), list(values))
    if box is not None:
        ax.axhline(box, color="tab:red", ls="--", lw=1, label=f"r1·r2 = {box:.6f}")
        ax.legend()
    ax.set_ylabel("hypervolume")
    ax.set_title(title)
    ax.tick_params(axis="x", rotation=45)
    ax.grid(True, axis="y", alpha=0.3)
    _save(fig, path)


def rank_heatmap(ranks: np.ndarray, labels: Sequence[str], studies: Sequence[str], path: Path,
                 title: str) -> None:
    """Mean Friedman rank of each algorithm (rows) in each study (columns), annotated; NaN
    where a study lacks the algorithm."""
    plt = _plt()
    r = np.asarray(ranks, dtype=float)
    fig, ax = plt.subplots(figsize=(1.6 + 1.25 * len(studies), 1.0 + 0.38 * len(labels)))
    image = ax.imshow(np.ma.masked_invalid(r), cmap="viridis_r", aspect="auto")
    ax.set_xticks(range(len(studies)), studies, rotation=30, ha="right", fontsize=8)
    ax.set_yticks(range(len(labels)), labels, fontsize=8)
    for (i, j), v in np.ndenumerate(r):
        if np.isfinite(v):
            ax.text(j, i, f"{v:.1f}", ha="center", va="center", fontsize=7,
                    color="white" if v > np.nanmean(r) else "black")
    fig.colorbar(image, ax=ax, label="mean rank")
    ax.set_title(title, fontsize=9)
    _save(fig, path)
