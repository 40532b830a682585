"""Command line: ``eosma robots | fk | solve | demo``. Exit 0 on success, 1 when a solve
misses the success rule (the best found is still printed), 2 for bad input."""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Sequence

import numpy as np

LENGTH_UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}
ANGLE_UNITS = ("rad", "deg")
MAX_ANGLE_RAD = 4 * np.pi  # larger joint or Euler values are almost surely a unit mistake

# The paper's simulation case ("Simulation and test", Table 9)
DEMO_START_DEG = (45.0, 0.0, 45.0, 0.0, 45.0, 0.0, 0.0)
DEMO_TARGET = (0.50, -0.75, 0.75, 0.0, 0.0, 0.0)  # P2 in m and rad
PAPER_TABLE9 = {  # joint angles (deg) and distance from θ1 (deg)
    "EOSMA": ((43.506898, -90.0, -90.0, -38.841935, -2.78e-14, 64.745704, 20.589333), 185.6794),
    "SMA": ((-0.014719, -90.0, -90.0, 24.224333, 2.93e-12, 53.065842, 12.725225), 184.2310),
    "EO": ((-174.758930, -86.555831, 79.782405, -18.741263, 10.776619, -51.677450,
            -14.648226), 247.7969),
}


class InputError(Exception):
    """Bad command-line input: reported in one line, exit status 2."""


def _to_rad(values: np.ndarray, unit: str) -> np.ndarray:
    return np.deg2rad(values) if unit == "deg" else values


def _from_rad(values: np.ndarray, unit: str) -> np.ndarray:
    return np.rad2deg(values) if unit == "deg" else values


def _finite(values: Sequence[float], what: str) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{what} contains NaN or inf")
    return arr


def _robot(args: argparse.Namespace):
    """The chain of ``--robot`` or of ``--urdf FILE [--base-link L] [--tip-link L]``."""
    from eosma.kinematics import get_robot

    try:
        if getattr(args, "urdf", None):
            from eosma.kinematics.urdf import load_urdf

            return load_urdf(args.urdf, base_link=args.base_link, tip_link=args.tip_link)
        return get_robot(args.robot)
    except ValueError as exc:
        raise InputError(str(exc)) from None


def _add_robot_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--robot", default="paper7dof",
                   help="built-in robot name (see `eosma robots`; default paper7dof)")
    p.add_argument("--urdf", metavar="FILE", help="use the chain of a URDF file instead")
    p.add_argument("--base-link", help="URDF base link (default: the root link)")
    p.add_argument("--tip-link", help="URDF tip link (default: the end of the only branch)")


def _add_pose_args(p: argparse.ArgumentParser, required_orientation: bool = False) -> None:
    what = "x y z α β γ" if required_orientation else "x y z [α β γ]"
    p.add_argument("--target", nargs="+", type=float, metavar="V",
                   help=f"{what}: a position, or a position and the Eq. 26 Euler angles")
    p.add_argument("--quat", nargs=4, type=float, metavar=("W", "X", "Y", "Z"),
                   help="orientation as a unit quaternion, with a 3-number --target")
    p.add_argument("--matrix-json", metavar="FILE",
                   help="the target pose as a 4×4 matrix in a JSON file ([[…],…] or "
                        "{\"matrix\": …}); its translation in --length-unit")


def cmd_robots(args: argparse.Namespace) -> int:
    from eosma.kinematics import get_robot, robot_names

    rows = []
    for name in robot_names():
        chain = get_robot(name)
        rows.append({"name": name, "dof": chain.dof, "description": chain.description,
                     "lower": chain.lower.tolist(), "upper": chain.upper.tolist(),
                     "reach_m": chain.reach})
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    for row in rows:
        limits = ", ".join(f"[{lo:.3f}, {hi:.3f}]" for lo, hi in zip(row["lower"], row["upper"],
                                                                     strict=True))
        print(f"{row['name']:<12} {row['dof']} joints  {row['description']}")
        print(f"{'':<12} limits (rad): {limits}")
    return 0


def cmd_fk(args: argparse.Namespace) -> int:
    from eosma.kinematics import euler_eq26, matrix_to_quaternion

    chain = _robot(args)
    q = _finite(args.q, "--q")
    if q.shape[0] != chain.dof:
        raise InputError(f"--q needs {chain.dof} values for {chain.name}, got {q.shape[0]}")
    q = _to_rad(q, args.angle_unit)
    if np.any(np.abs(q) > MAX_ANGLE_RAD):
        raise InputError(f"joint values beyond ±{MAX_ANGLE_RAD:.2f} rad; did you mean "
                         "--angle-unit deg?")
    T = chain.fk(q)
    scale = LENGTH_UNITS[args.length_unit]
    position = T[:3, 3] / scale
    euler = _from_rad(euler_eq26(T), args.angle_unit)
    quat = matrix_to_quaternion(T)
    if not chain.within_limits(q):
        print(f"note: q lies outside {chain.name}'s joint limits", file=sys.stderr)
    if args.json:
        print(json.dumps({"position": position.tolist(), "euler": euler.tolist(),
                          "quaternion": quat.tolist(), "matrix": T.tolist(),
                          "length_unit": args.length_unit, "angle_unit": args.angle_unit},
                         indent=2))
        return 0
    print(f"position ({args.length_unit}): " + "  ".join(f"{v:.9g}" for v in position))
    print(f"euler Eq. 26 ({args.angle_unit}): " + "  ".join(f"{v:.9g}" for v in euler))
    print("quaternion (w x y z): " + "  ".join(f"{v:.9g}" for v in quat))
    print("matrix:")
    for row in T:
        print("  " + "  ".join(f"{v:12.9f}" for v in row))
    return 0


def _check_reach(position: np.ndarray, chain) -> None:
    distance = float(np.linalg.norm(position - chain.frames[0, :, 3]))
    if distance > 10 * chain.reach:
        raise InputError(f"target is {distance:.4g} m from the base, far beyond the reach of "
                         f"{chain.name} (at most {chain.reach:.3f} m); check --length-unit")


def _read_matrix(path: str, scale: float) -> np.ndarray:
    try:
        with open(path) as fh:
            data = json.load(fh)
    except OSError as exc:
        raise InputError(f"cannot read --matrix-json {path}: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise InputError(f"--matrix-json {path} is not JSON: {exc.msg}") from None
    if isinstance(data, dict):
        data = data.get("matrix")
    try:
        T = np.array(data, dtype=float)
    except (TypeError, ValueError):
        T = np.zeros(0)
    if T.shape != (4, 4):
        raise InputError(f"--matrix-json {path} must hold a 4×4 matrix of numbers")
    T = _finite(T, "--matrix-json")
    T[:3, 3] *= scale
    return T


def _parse_target(args: argparse.Namespace, chain) -> np.ndarray:
    """The target as 3 numbers (position, m), 6 (+ Eq. 26 angles, rad) or a 4×4 matrix."""
    from eosma.kinematics import quaternion_to_matrix

    scale = LENGTH_UNITS[args.length_unit]
    if args.matrix_json:
        if args.target is not None or args.quat is not None:
            raise InputError("give either --matrix-json or --target [--quat], not both")
        T = _read_matrix(args.matrix_json, scale)
        _check_reach(T[:3, 3], chain)
        return T
    if args.target is None:
        raise InputError("give the target: --target X Y Z [A B G], --target X Y Z --quat W X "
                         "Y Z, or --matrix-json FILE")
    values = _finite(args.target, "--target")
    if values.shape[0] not in (3, 6):
        raise InputError(f"--target takes 3 numbers (x y z) or 6 (x y z α β γ), got "
                         f"{values.shape[0]}")
    values = values.copy()
    values[:3] *= scale
    _check_reach(values[:3], chain)
    if args.quat is not None:
        if values.shape[0] != 3:
            raise InputError("--quat goes with a 3-number --target (the position)")
        quat = _finite(args.quat, "--quat")
        norm = float(np.linalg.norm(quat))
        if abs(norm - 1.0) > 1e-3:
            raise InputError(f"--quat must be a unit quaternion (its norm is {norm:.6g})")
        T = np.eye(4)
        T[:3, :3] = quaternion_to_matrix(quat)
        T[:3, 3] = values
        return T
    if values.shape[0] == 6:
        values[3:] = _to_rad(values[3:], args.angle_unit)
        if np.any(np.abs(values[3:]) > MAX_ANGLE_RAD):
            raise InputError("Euler angles beyond ±4π rad; did you mean --angle-unit deg?")
    return values


def _print_result(res, args, extra: dict | None = None) -> None:
    data = res.as_dict(args.angle_unit)
    if extra:
        data.update(extra)
    if args.json:
        print(json.dumps(data, indent=2))
        return
    status = "success" if res.success else "FAILED"
    print(f"{status}: {res.reason}")
    print(f"q ({args.angle_unit}): " + "  ".join(f"{v:.6f}" for v in data["q"]))
    print(f"position error: {res.position_error:.3e} m")
    if res.orientation_error is not None:
        print(f"orientation error (Eq. 30): {res.orientation_error:.3e} rad")
    if res.rotation_error is not None:
        print(f"rotation error (geodesic): {res.rotation_error:.3e} rad")
    print(f"fitness {res.fitness:.3e}  evaluations {res.nfev}  restarts {res.restarts}  "
          f"time {res.time_s * 1e3:.1f} ms  ({res.method}, mode {res.mode}, seed {res.seed})")


def cmd_solve(args: argparse.Namespace) -> int:
    from eosma.ik import solve_ik

    chain = _robot(args)
    target = _parse_target(args, chain)
    oriented = target.ndim == 2 or target.shape[0] == 6
    mode = args.mode or ("pose" if oriented else "position")
    if mode == "pose" and not oriented:
        raise InputError("--mode pose needs an orientation: 6 target numbers, --quat or "
                         "--matrix-json")
    if mode == "position":
        target = target[:3, 3] if target.ndim == 2 else target[:3]
    try:
        res = solve_ik(chain, target, mode=mode, method=args.method, seed=args.seed,
                       max_failures=args.max_failures, metric=args.metric)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    _print_result(res, args)
    return 0 if res.success else 1


def cmd_demo(args: argparse.Namespace) -> int:
    from eosma.ik import solve_ik
    from eosma.kinematics import euler_eq26, get_robot

    chain = get_robot("paper7dof")
    start = np.deg2rad(DEMO_START_DEG)
    T0 = chain.fk(start)
    print("eosma demo: the paper's simulation case (Yin et al. 2022, 'Simulation and test')")
    print(f"  start θ1 = {DEMO_START_DEG} deg  →  P1 = "
          f"{np.round(T0[:3, 3] * 100, 6).tolist()} cm, "
          f"{np.round(np.rad2deg(euler_eq26(T0)), 6).tolist()} deg")
    print("  target P2 = (50, -75, 75) cm, (0, 0, 0) deg")
    print("  eosma EOSMA:    the paper's method, scenario 2, Eq. 31 penalty w = 1e-15 from θ1")
    print("  eosma EOSMA-LM: eosma's hybrid, closest solution by null-space descent towards θ1")
    print("  (a first run compiles the kernels, about half a minute; later runs load them)",
          flush=True)
    runs = [("EOSMA", solve_ik(chain, DEMO_TARGET, mode="pose", method="EOSMA", metric="euler",
                               seed=args.seed, penalty=1e-15, q_ref=start)),
            ("EOSMA-LM", solve_ik(chain, DEMO_TARGET, mode="pose", seed=args.seed,
                                  q_ref=start))]
    print()
    print(f"  {'':<16}" + "".join(f"{'θ' + str(i + 1) + ' (°)':>12}" for i in range(7))
          + f"{'distance':>10}{'pos err (m)':>13}{'rot err (rad)':>14}{'time':>9}")
    for name, res in runs:
        q_deg = np.rad2deg(res.q)
        distance = float(np.linalg.norm(q_deg - np.asarray(DEMO_START_DEG)))
        print(f"  {'eosma ' + name:<16}" + "".join(f"{v:12.6f}" for v in q_deg)
              + f"{distance:10.4f}{res.position_error:13.2e}{res.rotation_error:14.2e}"
              + f"{res.time_s * 1e3:7.1f}ms")
    for name, (q_deg, distance) in PAPER_TABLE9.items():
        print(f"  {'paper ' + name:<16}" + "".join(f"{v:12.6f}" for v in q_deg)
              + f"{distance:10.4f}")
    print()
    for name, res in runs:
        print(f"  {name}: {'success' if res.success else 'FAILED'} ({res.reason}); "
              f"{res.nfev} evaluations, {res.restarts} restarts, seed {res.seed}")
    return 0 if all(res.success for _, res in runs) else 1


def _plot_front(res, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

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
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def cmd_pareto(args: argparse.Namespace) -> int:
    from eosma.ik.pareto import HYBRID, pareto_ik
    from eosma.optim import get_algorithm

    chain = _robot(args)
    target = _parse_target(args, chain)
    if target.ndim == 1 and target.shape[0] != 6:
        raise InputError("a Pareto front needs a full pose: 6 target numbers, --quat or "
                         "--matrix-json")
    if args.ref is not None and not (np.all(np.isfinite(args.ref)) and min(args.ref) > 0):
        raise InputError("--ref needs two positive finite numbers")
    try:
        if (args.algorithm.upper() != HYBRID
                and not get_algorithm(args.algorithm).multiobjective):
            raise InputError(f"{args.algorithm} is single-objective; pick a multi-objective "
                             "algorithm such as MOEOSMA")
        res = pareto_ik(chain, target, method=args.algorithm, seed=args.seed,
                        metric=args.metric, ref=None if args.ref is None else tuple(args.ref))
    except ValueError as exc:
        raise InputError(str(exc)) from None
    if args.plot:
        _plot_front(res, args.plot)
    if args.json:
        print(json.dumps(res.as_dict(args.angle_unit), indent=2))
        return 0
    print(f"{res.method}: {len(res.F)} non-dominated solutions, {res.nfev} evaluations, "
          f"{res.time_s * 1e3:.0f} ms (seed {res.seed})")
    if res.hypervolume is not None:
        print(f"hypervolume {res.hypervolume:.6f} (reference point {res.ref[0]}, {res.ref[1]})")
    print(f"{'':3}{'position error (m)':>20}{'orientation error (rad)':>25}")
    for i, f in enumerate(res.F):
        mark = " ← knee" if i == res.knee else ""
        print(f"{i:3d}{f[0]:20.6e}{f[1]:25.6e}{mark}")
    q = _from_rad(res.q[res.knee], args.angle_unit)
    print(f"knee q ({args.angle_unit}): " + "  ".join(f"{v:.6f}" for v in q))
    if args.plot:
        print(f"front plotted to {args.plot}")
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    from eosma.ik import solve_ik
    from eosma.trajectory import joint_trajectory, plot_trajectory

    chain = _robot(args)
    if args.start is None:
        start = chain.named_configurations.get("theta1")
        if start is None:
            raise InputError(f"give --start: {chain.dof} joint values")
    else:
        start = _to_rad(_finite(args.start, "--start"), args.angle_unit)
        if start.shape[0] != chain.dof:
            raise InputError(f"--start needs {chain.dof} values, got {start.shape[0]}")
    if args.target is None and args.matrix_json is None:
        args.target = [50.0, -75.0, 75.0, 0.0, 0.0, 0.0]  # the paper's P2 (cm, deg)
        args.length_unit, args.angle_unit = "cm", "deg"
    target = _parse_target(args, chain)
    if args.duration <= 0 or args.steps < 2:
        raise InputError("--duration must be positive and --steps at least 2")
    extra = {"penalty": 1e-15} if args.method.upper() != "EOSMA-LM" else {}
    try:
        res = solve_ik(chain, target, method=args.method, seed=args.seed, q_ref=start, **extra)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    traj = joint_trajectory(chain, start, res.q, duration=args.duration, steps=args.steps)
    out = args.out
    files = plot_trajectory(traj, out, fmt=args.format,
                            target=target[:3, 3] if target.ndim == 2 else target[:3])
    traj.to_csv(f"{out}/trajectory.csv")
    distance = float(np.rad2deg(np.linalg.norm(res.q - start)))
    print(f"{'success' if res.success else 'FAILED'}: {res.reason} ({res.method}, "
          f"{res.time_s * 1e3:.1f} ms)")
    print("start (deg): " + "  ".join(f"{v:.4f}" for v in np.rad2deg(start)))
    print("goal  (deg): " + "  ".join(f"{v:.4f}" for v in np.rad2deg(res.q)))
    rot = "n/a" if res.rotation_error is None else f"{res.rotation_error:.3e} rad"
    print(f"joint distance {distance:.4f}°, position error {res.position_error:.3e} m, "
          f"rotation error {rot}")
    print(f"peak |q̇| {np.rad2deg(np.abs(traj.qd).max()):.2f} °/s, peak |q̈| "
          f"{np.rad2deg(np.abs(traj.qdd).max()):.2f} °/s² over {args.duration:g} s")
    print(f"wrote {out}/trajectory.csv and " + ", ".join(str(f) for f in files))
    return 0 if res.success else 1


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="eosma", description="Inverse kinematics of redundant arms with EOSMA.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("robots", help="list the built-in robots")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_robots)

    p = sub.add_parser("fk", help="forward kinematics of a joint vector")
    _add_robot_args(p)
    p.add_argument("--q", nargs="+", type=float, required=True, metavar="Q",
                   help="joint values, one per joint")
    p.add_argument("--angle-unit", choices=ANGLE_UNITS, default="rad",
                   help="unit of --q and of the printed Euler angles (default rad)")
    p.add_argument("--json", action="store_true",
                   help="print JSON with keys position, euler, quaternion, matrix")
    p.add_argument("--length-unit", choices=tuple(LENGTH_UNITS), default="m",
                   help="unit of the printed position (default m)")
    p.set_defaults(func=cmd_fk)

    p = sub.add_parser("solve", help="joint angles for a position or a pose")
    _add_robot_args(p)
    _add_pose_args(p)
    p.add_argument("--mode", choices=("position", "pose"),
                   help="default: pose when an orientation is given, else position")
    p.add_argument("--method", default="EOSMA-LM",
                   help="EOSMA-LM (default: EOSMA + damped least squares to 1e-9), EOSMA (the "
                        "paper's), or any registered algorithm")
    p.add_argument("--metric", choices=("geodesic", "euler"),
                   help="orientation error of the pose fitness: geodesic (default) or the "
                        "paper's Eq. 30 Euler error (metaheuristic methods only)")
    p.add_argument("--seed", type=int, help="random seed (default: fresh, and printed)")
    p.add_argument("--max-failures", type=int,
                   help="failed runs allowed before giving up (default 10 as in the paper; "
                        "50 attempts for EOSMA-LM)")
    p.add_argument("--length-unit", choices=tuple(LENGTH_UNITS), default="m",
                   help="unit of the target position (default m)")
    p.add_argument("--angle-unit", choices=ANGLE_UNITS, default="rad",
                   help="unit of the target angles and of the printed joints (default rad)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_solve)

    p = sub.add_parser("pareto", help="Pareto front of position vs orientation error")
    _add_robot_args(p)
    _add_pose_args(p, required_orientation=True)
    p.add_argument("--algorithm", default="MOEOSMA-LM",
                   help="MOEOSMA-LM (default: MOEOSMA, then a least-squares polish of the "
                        "front), MOEOSMA (the paper's) or any multi-objective algorithm")
    p.add_argument("--metric", choices=("euler", "geodesic"), default="euler",
                   help="orientation error: Eq. 30 (paper) or the geodesic angle")
    p.add_argument("--seed", type=int, help="random seed")
    p.add_argument("--ref", nargs=2, type=float, metavar=("R1", "R2"),
                   help="hypervolume reference point (default: the paper's for P1 and P2)")
    p.add_argument("--length-unit", choices=tuple(LENGTH_UNITS), default="m")
    p.add_argument("--angle-unit", choices=ANGLE_UNITS, default="rad")
    p.add_argument("--plot", metavar="FILE", help="write the front as PNG or SVG")
    p.add_argument("--json", action="store_true",
                   help="print JSON: front (q, position_error, orientation_error), "
                        "hypervolume, ref, knee")
    p.set_defaults(func=cmd_pareto)

    p = sub.add_parser("simulate", help="solve from a start configuration and plot the motion")
    _add_robot_args(p)
    _add_pose_args(p)
    p.add_argument("--start", nargs="+", type=float, metavar="Q",
                   help="current joints (default: the paper's θ1 on paper7dof)")
    p.add_argument("--method", default="EOSMA-LM",
                   help="EOSMA-LM (closest solution by null-space descent) or EOSMA (Eq. 31 "
                        "penalty w = 1e-15, as in the paper)")
    p.add_argument("--seed", type=int, help="random seed")
    p.add_argument("--duration", type=float, default=2.0, help="motion time in s (default 2)")
    p.add_argument("--steps", type=int, default=101, help="samples (default 101)")
    p.add_argument("--length-unit", choices=tuple(LENGTH_UNITS), default="m")
    p.add_argument("--angle-unit", choices=ANGLE_UNITS, default="rad",
                   help="unit of --start and the target angles")
    p.add_argument("--out", default="simulation", help="output folder (default ./simulation)")
    p.add_argument("--format", choices=("png", "svg"), default="png", help="figure format")
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("demo", help="solve the paper's simulation case θ1 → P2")
    p.add_argument("--seed", type=int, default=2022, help="random seed (default 2022)")
    p.set_defaults(func=cmd_demo)

    from eosma.bench.cli import add_bench_commands

    add_bench_commands(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (InputError, ValueError, TypeError) as exc:
        print(f"eosma {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into e.g. `head`
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115
        return 0


if __name__ == "__main__":
    sys.exit(main())
