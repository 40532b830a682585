"""``eosma pareto``: the Pareto front of position vs orientation error, and its figure."""

from __future__ import annotations

import argparse

from eosma.cli.common import (
    FIGURE_TYPES,
    chain_of,
    from_rad,
    ik_method,
    parse_target,
    pyplot,
    save_figure,
)
from eosma.cli.io import InputError, check_out_file, json_text
from eosma.extras import require


def _plot_front(res, path: str) -> None:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 4.2), dpi=150)
    ax.plot(res.F[:, 0], res.F[:, 1], "o", ms=3.5, label=f"{res.method} front")
    k = res.F[res.knee]
    ax.plot(k[0], k[1], "*", ms=13, color="crimson", label="knee")
    ax.set_xlabel("position error f1 (m)")
    ax.set_ylabel("orientation error f2 (rad, " + ("Eq. 30" if res.metric == "euler"
                                                  else "geodesic") + ")")
    title = f"Pareto front, {len(res.F)} members"
    if res.hypervolume is not None:
        title += f", HV {res.hypervolume:.6f}"
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend()
    save_figure(fig, path)


def cmd_pareto(args: argparse.Namespace) -> int:
    from eosma.precompile import start as start_precompile

    if args.plot is not None:
        require("matplotlib", "pareto --plot")
        check_out_file(args.plot, "--plot", FIGURE_TYPES)
    start_precompile(args.algorithm)  # the algorithm's helpers on a second core
    chain = chain_of(args)
    target = parse_target(args, chain)
    if target.ndim == 1 and target.shape[0] != 6:
        raise InputError("a Pareto front needs a full pose: 6 target numbers, --quat or "
                         "--matrix-json")
    method = ik_method(args.algorithm, multiobjective=True)
    try:
        res = method.solve(chain, target, seed=args.seed, metric=args.metric,
                           ref=None if args.ref is None else tuple(args.ref))
    except ValueError as exc:
        raise InputError(str(exc)) from None
    if args.plot is not None:
        _plot_front(res, args.plot)
    if args.json:
        print(json_text(res.as_dict(args.angle_unit)))
        return 0
    print(f"{res.method}: {len(res.F)} non-dominated solutions, {res.nfev} evaluations, "
          f"{res.time_s * 1e3:.0f} ms (seed {res.seed})")
    if res.hypervolume is not None and res.ref is not None:  # one is set with the other
        print(f"hypervolume {res.hypervolume:.6f} (reference point {res.ref[0]}, {res.ref[1]})")
    print(f"{'':3}{'position error (m)':>20}{'orientation error (rad)':>25}")
    for i, f in enumerate(res.F):
        mark = " ← knee" if i == res.knee else ""
        print(f"{i:3d}{f[0]:20.6e}{f[1]:25.6e}{mark}")
    q = from_rad(res.q[res.knee], args.angle_unit)
    print(f"knee q ({args.angle_unit}): " + "  ".join(f"{v:.6f}" for v in q))
    if args.plot is not None:
        print(f"front plotted to {args.plot}")
    return 0
