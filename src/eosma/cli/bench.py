"""``eosma bench run SPEC``, ``eosma bench report DIR`` and ``eosma bench compare DIR...``.
Light at import: the runner, SciPy, matplotlib and Dask load only when a bench command runs."""

from __future__ import annotations

import argparse
import signal
import sys
from pathlib import Path

from eosma.cli.io import file_name


def _algorithms(text: str) -> list[str]:
    names = [n.strip() for n in text.split(",")]
    if not all(names):
        raise argparse.ArgumentTypeError(f"bad algorithm list {text!r}; use A,B,C")
    return names


def cmd_run(args: argparse.Namespace) -> int:
    from eosma.bench.catalog import load_spec
    from eosma.bench.runner import run_experiment
    from eosma.cli.io import check_out_dir, note

    if args.out is not None:
        check_out_dir(args.out, "--out")
    spec = load_spec(args.spec).with_overrides(algorithms=args.algorithms,
                                               targets=args.targets, runs=args.runs)
    for text in spec.notes:
        note(text)
    out = args.out or f"bench-{spec.name}"
    check_out_dir(out, "--out")
    try:
        s = run_experiment(spec, out, workers=args.workers, scheduler=args.scheduler,
                           progress=not args.quiet, portable=args.portable,
                           allow_mixed=args.allow_mixed)
    except KeyboardInterrupt as exc:  # SIGINT or SIGTERM (eosma.bench.runner.Interrupted)
        signum = getattr(exc, "signum", signal.SIGINT)
        print(f"eosma bench: interrupted ({signal.Signals(signum).name}); finished tasks are "
              f"stored in {out}; run the same command again to resume", file=sys.stderr)
        return 128 + signum
    for line in s.mixed:
        print(f"eosma bench: warning: {out} now mixes results of other code, libraries or "
              f"CPU targets ({line}); its report flags it", file=sys.stderr)
    if s.done_now == 0 and not s.errors:
        print(f"{out}: all {s.total} tasks were already done")
    else:
        over = "—" if s.overhead is None else f"{100 * s.overhead:.1f} %"
        rule = "" if spec.multiobjective else f"; {s.failures} missed the success rule"
        print(f"{out}: {s.done_now} tasks done now, {s.done_before + s.done_now} of {s.total} "
              f"stored{rule}")
        print(f"  {s.executor}, {s.slots} slots: start-up {s.startup_s:.2f} s, loop "
              f"{s.loop_s:.2f} s, Σ task time {s.task_time_s:.2f} s, runner overhead {over}")
    for line in s.errors[:5]:
        print(f"  error: {line}", file=sys.stderr)
    if s.errors:
        print(f"eosma bench: {len(s.errors)} tasks raised errors (not stored; a rerun retries "
              "them)", file=sys.stderr)
        return 1
    print(f"report: eosma bench report {out}")
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from eosma.bench.errors import BenchError
    from eosma.bench.report import build_report
    from eosma.bench.store import FILENAME
    from eosma.cli.io import InputError, check_out_dir
    from eosma.extras import MissingExtraError, require

    try:
        require("matplotlib", "bench report (its figures)")
        if (Path(args.dir) / FILENAME).is_file():  # the report goes into DIR: writable first
            check_out_dir(args.dir, "DIR")
    except (MissingExtraError, InputError) as exc:
        raise BenchError(str(exc)) from None
    try:
        paths = build_report(args.dir, reference=args.reference)
    except OSError as exc:
        raise BenchError(f"cannot write the report into {args.dir}: {exc}") from None
    files = [p.name for k, p in paths.items() if k != "markdown" and p.suffix != ".png"]
    n = sum(p.suffix == ".png" for p in paths.values())
    print(f"wrote {paths['markdown']}, {', '.join(files)} and {n} "
          f"figure{'' if n == 1 else 's'}")
    return 0


def cmd_compare(args: argparse.Namespace) -> int:
    from eosma.bench.compare import build_comparison
    from eosma.bench.errors import BenchError
    from eosma.cli.io import InputError, check_out_dir
    from eosma.extras import MissingExtraError, require

    try:
        require("matplotlib", "bench compare (its figure)")
        check_out_dir(args.out, "--out")
    except (MissingExtraError, InputError) as exc:
        raise BenchError(str(exc)) from None
    try:
        paths = build_comparison(args.dirs, args.out, reference=args.reference)
    except OSError as exc:
        raise BenchError(f"cannot write the comparison into {args.out}: {exc}") from None
    print(f"wrote {', '.join(str(p) for p in paths.values())}")
    return 0


def add_bench_commands(subparsers) -> None:
    """Add ``bench run`` and ``bench report`` to the ``eosma`` command's subparsers."""
    bench = subparsers.add_parser("bench", help="run and report comparison experiments")
    sub = bench.add_subparsers(dest="bench_command", required=True, metavar="BENCH_COMMAND")

    p = sub.add_parser("run", help="run an experiment spec (resumes an unfinished one)")
    p.add_argument("spec", metavar="SPEC",
                   help="built-in spec (scenario1, scenario2, scenario1-panda, "
                        "scenario2-iiwa14, …, each also as …-equal-nfev; mo-p1, mo-p2) or a "
                        "TOML file")
    p.add_argument("--out", metavar="DIR", type=file_name,
                   help="output folder (default: bench-<spec name>)")
    p.add_argument("--algorithms", type=_algorithms, metavar="A,B,...",
                   help="only these algorithms (labels of the spec or registry names)")
    p.add_argument("--targets", type=int, metavar="N", help="number of targets")
    p.add_argument("--runs", type=int, metavar="R",
                   help="runs per target and algorithm (bi-objective: runs per algorithm)")
    p.add_argument("--workers", type=int, metavar="N",
                   help="local worker processes (default: all cores)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on a Dask distributed scheduler, e.g. tcp://host:8786")
    p.add_argument("--portable", action="store_true",
                   help="bit-identical results across x86-64 CPUs (same library versions): "
                        "workers compile for a generic CPU, without FMA contraction; slower")
    p.add_argument("--allow-mixed", action="store_true",
                   help="resume a folder made with other code, libraries or CPU target "
                        "(refused by default); the report flags the mix")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("report", help="write report.md, results.csv, report.json, figures")
    p.add_argument("dir", metavar="DIR", type=file_name, help="output folder of a bench run")
    p.add_argument("--reference", default=None,
                   help="algorithm tested against the others (default EOSMA; MOEOSMA in a "
                        "bi-objective experiment)")
    p.set_defaults(func=cmd_report)

    p = sub.add_parser("compare", help="several studies side by side: a table per robot and "
                                       "a Friedman ranking over all of them")
    p.add_argument("dirs", metavar="DIR", type=file_name, nargs="+",
                   help="output folders of single-objective bench runs")
    p.add_argument("--out", metavar="DIR", type=file_name, required=True,
                   help="folder for comparison.md, comparison.json and ranks.png")
    p.add_argument("--reference", default="EOSMA",
                   help="algorithm tested against the others in each study (default EOSMA)")
    p.set_defaults(func=cmd_compare)
