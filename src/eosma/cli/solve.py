"""``eosma robots``, ``eosma fk`` and ``eosma solve``: one target, or every row of
``--targets-file`` with a method that solves batches (EOSMA-LM)."""

from __future__ import annotations

import argparse
import contextlib
import sys
import time
from collections.abc import Iterator

import numpy as np

from eosma.cli.common import (
    LENGTH_UNITS,
    LISTED,
    chain_of,
    from_rad,
    ik_method,
    joint_values,
    method_starts,
    parse_target,
    print_result,
    refuse_without,
)
from eosma.cli.goals import (
    check_goal_options,
    given_goal_options,
    goal_lines,
    goal_list,
    has_target,
)
from eosma.cli.io import InputError, check_out_file, json_text, note
from eosma.cli.rows import csv_bool, read_rows_file, scale_rows, write_csv

BATCH_OUT_TYPES = (".csv", ".json")
PROGRESS_MIN_TARGETS = 2000  # a progress bar above this many targets (stderr a terminal)


def cmd_robots(args: argparse.Namespace) -> int:
    from eosma.kinematics import get_robot, robot_names

    rows = []
    for name in robot_names():
        chain = get_robot(name)
        rows.append({"name": name, "dof": chain.dof, "description": chain.description,
                     "lower": chain.lower.tolist(), "upper": chain.upper.tolist(),
                     "reach_m": chain.reach})
    if args.json:
        print(json_text(rows))
        return 0
    for row in rows:
        limits = ", ".join(f"[{lo:.3f}, {hi:.3f}]" for lo, hi in zip(row["lower"], row["upper"],
                                                                     strict=True))
        print(f"{row['name']:<12} {row['dof']} joints  {row['description']}")
        print(f"{'':<12} limits (rad): {limits}")
    return 0


def _shown(values) -> str:
    """Values as ``fk`` prints them: rounded to 9 decimals, so FK's rounding noise
    (-7.0167093e-15 for a zero) shows as 0 and no -0 appears; ``--json`` keeps them exact."""
    return "  ".join(f"{v:.9g}" for v in np.round(np.asarray(values, dtype=float), 9) + 0.0)


def _exact(value: float) -> str:
    """A float that reads back bit for bit, without an exponent (argparse takes "-1e-17" for
    an option)."""
    return np.format_float_positional(float(value), unique=True, trim="-")


def cmd_fk(args: argparse.Namespace) -> int:
    from scipy.spatial.transform import Rotation

    from eosma.kinematics import euler_eq26, matrix_to_quaternion

    chain = chain_of(args)
    q = joint_values(args.q, "--q", chain, args.angle_unit)
    T = chain.fk(q)
    scale = LENGTH_UNITS[args.length_unit]
    position = T[:3, 3] / scale
    euler = from_rad(euler_eq26(T), args.angle_unit)
    quat = matrix_to_quaternion(T)
    rpy = from_rad(Rotation.from_matrix(T[:3, :3]).as_euler("xyz"), args.angle_unit)
    if not chain.within_limits(q):
        note(f"q lies outside {chain.name}'s joint limits")
    robot = f"--robot {chain.name}" if args.urdf is None else " ".join(
        [f"--urdf {args.urdf}"] + [f"{o} {v}" for o, v in (("--base-link", args.base_link),
                                                          ("--tip-link", args.tip_link))
                                   if v is not None])
    back = (f"eosma solve {robot} --target " + " ".join(map(_exact, position))
            + " --quat " + " ".join(map(_exact, quat))
            + ("" if args.length_unit == "m" else f" --length-unit {args.length_unit}"))
    if args.json:
        print(json_text({"position": position, "quaternion": quat, "euler": euler, "rpy": rpy,
                         "matrix": T, "length_unit": args.length_unit,
                         "angle_unit": args.angle_unit, "solve": back}))
        return 0
    print(f"position ({args.length_unit}): " + _shown(position))
    print("quaternion (w x y z, scalar first): " + _shown(quat))
    print(f"Eq. 26 angles α β γ ({args.angle_unit}; the paper's, shared by four rotations): "
          + _shown(euler))
    print(f"roll pitch yaw ({args.angle_unit}; about the fixed x, y, z axes, SciPy 'xyz'): "
          + _shown(rpy))
    print("matrix:")
    for row in T:
        print("  " + "  ".join(f"{v:12.9f}" for v in np.round(row, 9) + 0.0))
    print(f"this pose back: {back}")
    return 0


def cmd_solve(args: argparse.Namespace) -> int:
    from eosma.ik import solve_ik
    from eosma.precompile import start as start_precompile

    given = given_goal_options(args)
    if args.targets_file:
        if given:
            raise InputError(f"{given[0]} goes with one target, not --targets-file (goals do "
                             "not run on a batch); solve the targets one at a time")
        return _solve_batch(args)
    if args.out is not None:
        raise InputError("--out goes with --targets-file")
    if given:
        return _solve_goals(args, given)
    if args.target is None and args.matrix_json is None:
        raise InputError("give the target: --target X Y Z [A B G], --target X Y Z --quat W X "
                         "Y Z, --matrix-json FILE, many in --targets-file FILE, or goals "
                         "(--goals FILE, --axis, --look-at)")
    start_precompile(args.method)  # a registry algorithm's helpers on a second core
    chain = chain_of(args)
    target = parse_target(args, chain)
    oriented = target.ndim == 2 or target.shape[0] == 6
    mode = args.mode or ("pose" if oriented else "position")
    if mode == "pose" and not oriented:
        raise InputError("--mode pose needs an orientation: 6 target numbers, --quat or "
                         "--matrix-json")
    if mode == "position":
        target = target[:3, 3] if target.ndim == 2 else target[:3]
    method = ik_method(args.method)
    starts = method_starts(args, chain, method)
    try:
        res = solve_ik(chain, target, mode=mode, method=method.name, seed=args.seed,
                       max_failures=args.max_failures, metric=args.metric, **starts)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    print_result(res, args)
    return 0 if res.success else 1


def _solve_goals(args: argparse.Namespace, given: list[str]) -> int:
    """``eosma solve`` with goal options: a method that takes goals (EOSMA-LM) on the target's
    constraint and the goals (:mod:`eosma.cli.goals`); one line per goal after the usual
    result."""
    from eosma.ik import solve_ik

    method = ik_method(args.method, multiobjective=None)
    check_goal_options(args, given, method)
    chain = chain_of(args)
    target = parse_target(args, chain) if has_target(args) else None
    goals = goal_list(args, chain, target)
    starts = method_starts(args, chain, method)
    try:
        res = solve_ik(chain, goals=goals, method=method.name, seed=args.seed,
                       max_failures=args.max_failures, **starts)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    print_result(res, args)
    if not args.json:
        print("\n".join(goal_lines(res.goals or [])))
    return 0 if res.success else 1


def _solve_batch_checks(args: argparse.Namespace):
    """The options that do not go with ``--targets-file`` (before anything is read); the
    method that solves the batch."""
    given = [o for o in ("target", "matrix_json", "quat", "rpy", "euler")
             if getattr(args, o) is not None]
    if given:
        raise InputError(f"give either --targets-file or --{given[0].replace('_', '-')}, "
                         "not both")
    method = ik_method(args.method, multiobjective=None)
    refuse_without(method, "batch", "--targets-file solves with {methods} only, not --method "
                                    "{method}; solve one target at a time for the other methods")
    if args.metric is not None and args.metric not in method.metrics:
        raise InputError(f"--targets-file solves with {method.name}, which uses the "
                         f"{' or '.join(method.metrics)} rotation error; drop --metric "
                         f"{args.metric}")
    return method


@contextlib.contextmanager
def _progress(total: int, label: str) -> Iterator:
    """A Rich progress bar on stderr as ``on_progress(done, total)``, or None for small jobs
    and when stderr is not a terminal."""
    isatty = getattr(sys.stderr, "isatty", None)
    if total <= PROGRESS_MIN_TARGETS or not (isatty and isatty()):
        yield None
        return
    from eosma.progress import progress_bar

    with progress_bar() as bar:
        task = bar.add_task(label, total=total)
        yield lambda done, _total: bar.update(task, completed=done)


def _compile_batch(chain, targets: np.ndarray, method, args: argparse.Namespace,
                   starts: dict) -> float | None:
    """A first batch of this eosma compiles EOSMA-LM's batch solver (tens of seconds on 2
    cores): a one-line notice first when stderr is a terminal, and the compile done on two
    rows (their answers are dropped: a row's answer does not depend on its batch), so the
    time and rate reported after are the solving's. The compile's seconds, or None when the
    solver was cached or another method solves."""
    from eosma.ik import solve_ik_batch
    from eosma.ik.methods import DEFAULT
    from eosma.precompile import cached

    if method.name != DEFAULT or targets.shape[0] < 2 or cached("_solver.solve_many_parallel"):
        return None
    isatty = getattr(sys.stderr, "isatty", None)
    if isatty and isatty():
        print("compiling the batch solver (once per eosma version: about 15–35 s on 2 cores)…",
              file=sys.stderr, flush=True)
    t0 = time.perf_counter()
    two = {k: v[:2] if np.ndim(v) == 2 else v for k, v in starts.items()}
    solve_ik_batch(chain, targets[:2], method=method.name, seed=args.seed,
                   max_failures=args.max_failures, mode=args.mode, **two)
    return time.perf_counter() - t0


def _worst(values: np.ndarray, mask: np.ndarray) -> float | None:
    chosen = values[mask]
    chosen = chosen[np.isfinite(chosen)]
    return float(chosen.max()) if chosen.size else None


def _solve_batch(args: argparse.Namespace) -> int:
    """``eosma solve --targets-file FILE``: every row with solve_ik_batch."""
    from eosma.ik import solve_ik_batch

    method = _solve_batch_checks(args)
    out = None if args.out is None else check_out_file(args.out, "--out", BATCH_OUT_TYPES)
    chain = chain_of(args)
    starts = method_starts(args, chain, method)
    targets = scale_rows(read_rows_file(args.targets_file, "--targets-file"), args, chain,
                          "--targets-file")
    m = targets.shape[0]
    compile_s = _compile_batch(chain, targets, method, args, starts)
    with _progress(m, f"solving {m} targets") as on_progress:
        res = solve_ik_batch(chain, targets, method=method.name, seed=args.seed,
                             max_failures=args.max_failures, mode=args.mode,
                             on_progress=on_progress, **starts)
    unit = args.angle_unit
    solved = int(res.success.sum())
    data = {"seed": res.seed, "time_s": res.time_s, "mode": res.mode, "angle_unit": unit,
            "method": res.method, "robot": chain.name, "targets": m, "solved": solved,
            "solve_rate": res.solve_rate, "compile_s": compile_s, "rows": res.rows(unit)}
    if out is not None:
        if out.suffix.lower() == ".json":
            try:
                out.write_text(json_text(data) + "\n")
            except OSError as exc:
                raise InputError(f"cannot write {out}: {exc.strerror or exc}") from None
        else:
            q = from_rad(res.q, unit).tolist()
            write_csv(out, ["index", "success", "position_error_m", "rotation_error_rad",
                             "attempts", "found_from", "reason"]
                       + [f"q{j + 1}" for j in range(chain.dof)],
                       ([i, csv_bool(res.success[i]), float(res.position_error[i]),
                         float(res.rotation_error[i]), int(res.attempts[i]), res.found_from[i],
                         res.reason[i], *q[i]] for i in range(m)))
    if args.json:
        print(json_text(data))
        return 0 if solved == m else 1
    pos = _worst(res.position_error, res.success)
    rot = _worst(res.rotation_error, res.success)
    print(f"{'targets':<22}{m}  ({chain.name}, {res.mode} mode, {res.method}, seed {res.seed})")
    print(f"{'solved':<22}{solved} of {m}")
    print(f"{'time':<22}{res.time_s * 1e3:.1f} ms, {res.solve_rate:.0f} solves/s"
          + ("" if compile_s is None else f"  (and {compile_s:.1f} s to compile, once)"))
    print(f"{'worst position error':<22}" + ("n/a" if pos is None else f"{pos:.3e} m")
          + "  (solved rows)")
    if res.mode == "pose":
        print(f"{'worst rotation error':<22}" + ("n/a" if rot is None else f"{rot:.3e} rad")
              + "  (solved rows)")
    failed = np.flatnonzero(~res.success)
    for i in failed[:LISTED]:
        print(f"  row {i} failed: {res.reason[i]}")
    if failed.size > LISTED:
        print(f"  … and {failed.size - LISTED} more failed rows")
    if out is not None:
        print(f"wrote {m} rows to {out}")
    return 0 if solved == m else 1
