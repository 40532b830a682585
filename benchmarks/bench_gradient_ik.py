"""eosma's EOSMA-LM IK (``solve_ik``, ``solve_ik_batch``, ``solve_path``) against Robotics
Toolbox for Python's C++ ``ik_LM`` and TRAC-IK, on 6-D poses, in one process (not a test).

Sections (``--sections``, default all):

* ``race``: per robot, ``--poses`` random reachable poses (FK of uniform random joints inside
  the limits). eosma ``solve_ik(chain, T, seed=s_i)``; ``ik_LM`` (``tol=1e-20``,
  ``slimit=100``, ``ilimit=30``, ``joint_limits=True``) from a random q0; TRAC-IK ("Speed",
  ``eps=1e-9``, 5 ms) from a random seed. eosma's kernels are compiled first (``eosma
  warmup``: its EOSMA phase, which only a hard pose runs, would otherwise compile inside a
  timed call), and each solver is warmed up on one extra pose; then perf_counter around each
  Python call. Success, for all three by the same code (``_peers.errors``, eosma's FK of the
  returned q): position < 1e-9 m AND geodesic rotation < 1e-9 rad AND inside the limits. ``own
  ok``: each solver's own flag. Also ``q_ref`` closeness (200 poses, ``q_ref=q_true``: share
  with max|q - q_true| <= 1e-6) and tracking (20 cases of 100 steps of 0.01·d, d in [-1, 1]^n
  with max|d| = 1, reflected at the limits; each pose solved with ``q_ref`` = the previous
  answer: largest joint step, cases over 0.05, and of those, how many had no solution within
  0.05 of the previous answer at that pose among 4400 found, :func:`nearest_solution`; and
  the same walks solved as one ``solve_path`` from the start q, which sees the poses ahead).
* ``batch``: ``--batch-size`` Panda poses in one ``solve_ik_batch`` call (after a warm-up
  call on 10 poses): solves/s, success, and whether the first 1000 rows solved alone give
  bit-identical q.
* ``path``: ``solve_path`` on the FK of a smooth Panda joint path q(t) = q_mid + 0.4·sin(2π t
  f_j + φ_j), t in [0, 1] (``--path-poses``), from q(0); and on a 200-pose ``straight_line``
  between two random reachable poses, from the first one's joints.
* ``paths``: per robot, ``--sine-paths`` random sine paths of that family, greedy against
  smoothed (paths with a step over twice their own, median wall times).

Facts: ``ik_LM``'s ``tol`` bounds E = ½·eᵀe, not the error: 1e-20 means ‖e‖ < 1.4e-10 (1e-14
would only give 1.4e-7). Its first search starts at our q0; its restarts draw from Eigen's
``Random`` (C ``rand()``), which Python never seeds. It is called on ``robot.ets()``: in
roboticstoolbox-python 1.5.0 ``DHRobot.ik_LM`` removes the tool from the target although
``DHRobot.ets()`` already ends with it, so the Panda (flange as tool) would be solved for the
wrong pose with the success flag set. Targets, eosma's seeds, ik_LM's q0, TRAC-IK's seeds and
the tracking cases come from independent children of ``SeedSequence(--seed)`` (child 0:
targets), so no solver starts at the answer. ``FK Δ``: max |ΔT| of the peer's FK against
eosma's on 20 random q.

Set up (Python 3.11; roboticstoolbox-python 1.5.0, pytracik 0.0.3, yourdfpy 0.0.60)::

    python3 -m venv /work/venv-bench
    /work/venv-bench/bin/pip install roboticstoolbox-python==1.5.0 pytracik==0.0.3 yourdfpy
    /work/venv-bench/bin/pip install -e /work/main

Run (from the repository root)::

    /work/venv-bench/bin/python benchmarks/bench_gradient_ik.py [--poses 1000] [--seed 2022] \\
        [--robots panda,iiwa14,paper7dof,xarm7] [--batch-size 10000] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np
from _peers import errors, get_chain, make_rtb, make_tracik, rtb_ets

import eosma

TOL = 1e-9
ROBOTS = "panda,iiwa14,paper7dof,xarm7"


def table(title: str, headers: list[str], rows: list[list]) -> None:
    print(f"\n### {title}\n\n| " + " | ".join(headers) + " |\n|" + "---|" * len(headers))
    for row in rows:
        print("| " + " | ".join(str(v) for v in row) + " |")


def score(chain, Q, poses) -> np.ndarray:
    """Success at TOL for every row, by eosma's FK (``_peers.errors``)."""
    rows = [errors(chain, q, T) for q, T in zip(Q, poses, strict=True)]
    return np.array([p < TOL and r < TOL and inside for p, r, inside in rows])


def stats_ms(times) -> tuple[float, float]:
    ms = np.asarray(times) * 1e3
    return float(np.median(ms)), float(np.percentile(ms, 95))


def race_robot(name: str, n: int, rngs: dict) -> dict:
    import pytracik

    chain = get_chain(name)
    q_true = chain.random_q(rngs["targets"], n + 1)  # the last one: warm-up pose
    poses = chain.fk(q_true)
    seeds = [int(s) for s in rngs["eosma"].integers(0, 2**63, size=n + 1)]
    q0_rtb = chain.random_q(rngs["rtb"], n + 1)
    q_trac = chain.random_q(rngs["tracik"], n + 1)
    rtb, trac = make_rtb(name), make_tracik(name)

    def run_eosma(i):
        res = eosma.solve_ik(chain, poses[i], seed=seeds[i])
        return res.q, res.success

    def run_trac(i):
        q = trac(poses[i], q_trac[i])
        return q, q is not None

    solvers = {"eosma solve_ik": run_eosma, "rtb ik_LM": lambda i: rtb(poses[i], q0_rtb[i]),
               "TRAC-IK": run_trac}
    Qc = chain.random_q(rngs["targets"], 20)
    ets = rtb_ets(name)
    fk_delta = {"eosma solve_ik": 0.0,
                "rtb ik_LM": max(float(np.abs(ets.fkine(q).A - chain.fk(q)).max()) for q in Qc),
                "TRAC-IK": max(float(np.abs(pytracik.fk(trac.solver, q) - chain.fk(q)).max())
                               for q in Qc)}
    out = {}
    for label, solve in solvers.items():
        solve(n)  # warm-up (compiles eosma's kernels on the first robot)
        Q, own, times = [], [], []
        for i in range(n):
            t0 = time.perf_counter()
            q, flag = solve(i)
            times.append(time.perf_counter() - t0)
            Q.append(q)
            own.append(flag)
        med, p95 = stats_ms(times)
        out[label] = {"success": float(score(chain, Q, poses[:n]).mean()),
                      "own_ok": float(np.mean(own)), "median_ms": med, "p95_ms": p95,
                      "fk_delta": fk_delta[label]}
    base = out["rtb ik_LM"]["median_ms"]
    for row in out.values():
        row["median_vs_ik_LM"] = row["median_ms"] / base

    m = min(200, n)  # q_ref closeness
    close = [np.abs(eosma.solve_ik(chain, poses[i], seed=seeds[i], q_ref=q_true[i]).q
                    - q_true[i]).max() <= 1e-6 for i in range(m)]
    lo, hi = chain.lower, chain.upper
    worst, over, ok, steps_total, fallback, forced = 0.0, 0, 0, 0, 0, 0  # tracking
    path_over, path_worst = 0, 0.0  # the same walks as one solve_path (lookahead)
    for case in range(20):
        q = chain.random_q(rngs["track"])
        d = rngs["track"].uniform(-1.0, 1.0, chain.dof)
        d /= np.abs(d).max()
        start = prev = q  # the first pose's q_ref: the start q
        case_max, path = 0.0, []
        for _ in range(100):
            d[(q + 0.01 * d < lo) | (q + 0.01 * d > hi)] *= -1.0
            q = q + 0.01 * d
            path.append(q)
        walk = chain.fk(np.array(path))
        for k, T in enumerate(walk):
            res = eosma.solve_ik(chain, T, q_ref=prev, seed=0)
            step = float(np.abs(res.q - prev).max())
            if step > case_max:
                case_max, at = step, (k, T, prev)
            ok += bool(score(chain, [res.q], [T])[0])
            steps_total += 1
            fallback += res.found_from != "q_ref"
            prev = res.q
        worst = max(worst, case_max)
        over += case_max > 0.05
        if case_max > 0.05:
            forced += nearest_solution(chain, at[1], at[2], (case, at[0])) > 0.05
        whole = eosma.solve_path(chain, walk, q0=start, seed=0)
        path_over += whole.max_step > 0.05
        path_worst = max(path_worst, whole.max_step)
    return {"solvers": out, "q_ref_close": float(np.mean(close)), "q_ref_poses": m,
            "track_success": ok / steps_total, "track_max_step": worst,
            "track_cases_over_0.05": over, "track_fallback_starts": fallback,
            "track_forced": forced, "track_path_over_0.05": path_over,
            "track_path_max_step": path_worst}


def nearest_solution(chain, T, prev, key) -> float:
    """max|q − prev| of the nearest to ``prev`` of the solutions of T that 4000 random-start
    solves and 400 solves from boxes of ±0.1 rad round ``prev`` find: over 0.05, the tracker
    had no answer within 0.05 of its previous one (its earlier closest answers forced the
    step). Seeds from ``key`` alone, apart from the tracking cases' stream."""
    seq = np.random.SeedSequence(key)
    free, near = seq.spawn(2)
    x0 = np.clip(prev + np.random.default_rng(near).uniform(-0.1, 0.1, (400, chain.dof)),
                 chain.lower, chain.upper)
    found = [eosma.solve_ik_batch(chain, np.repeat(T[None], 4000, 0), seed=free),
             eosma.solve_ik_batch(chain, np.repeat(T[None], 400, 0), x0=x0, seed=near,
                                  max_failures=1)]
    Q = np.vstack([b.q[b.success] for b in found])
    return float(np.abs(Q - prev).max(axis=1).min()) if len(Q) else np.inf


def race(args, kids) -> dict:
    names = [r.strip() for r in args.robots.split(",") if r.strip()]
    streams = {k: kids[i].spawn(len(names))
               for i, k in enumerate(("targets", "eosma", "rtb", "tracik", "track"))}
    out = {}
    for r, name in enumerate(names):
        out[name] = race_robot(name, args.poses,
                               {k: np.random.default_rng(v[r]) for k, v in streams.items()})
        print(f"  race {name} done", flush=True)
    rows = [[name, label, f"{s['success']:.1%}", f"{s['own_ok']:.1%}", f"{s['median_ms']:.3f}",
             f"{s['p95_ms']:.3f}", f"{s['median_vs_ik_LM']:.2f}", f"{s['fk_delta']:.1e}"]
            for name, rob in out.items() for label, s in rob["solvers"].items()]
    table(f"race: {args.poses} random reachable poses per robot, success = pos < 1e-9 m AND "
          "rot < 1e-9 rad AND inside limits", ["robot", "solver", "ok@1e-9", "own ok",
                                                "median ms", "p95 ms", "median ÷ ik_LM",
                                                "FK Δ"], rows)
    table("q_ref closeness and tracking (eosma solve_ik with q_ref)",
          ["robot", r"q_ref = q_true: max\|q - q_true\| <= 1e-6", "tracking ok@1e-9",
           "tracking largest step (rad)", "cases > 0.05 rad (of 20)",
           "of them, no solution within 0.05 found", "answers not found from q_ref (of 2000)",
           "as solve_path: cases > 0.05 rad", "as solve_path: largest step"],
          [[name, f"{r['q_ref_close']:.1%} of {r['q_ref_poses']}",
            f"{r['track_success']:.1%}", f"{r['track_max_step']:.4f}",
            r["track_cases_over_0.05"], r["track_forced"], r["track_fallback_starts"],
            r["track_path_over_0.05"], f"{r['track_path_max_step']:.4f}"]
           for name, r in out.items()])
    return out


def batch(args, kid) -> dict:
    import numba

    chain = get_chain("panda")
    poses = chain.fk(chain.random_q(np.random.default_rng(kid), args.batch_size))
    eosma.solve_ik_batch(chain, poses[:10], seed=args.seed)  # warm-up
    t0 = time.perf_counter()
    res = eosma.solve_ik_batch(chain, poses, seed=args.seed)
    wall = time.perf_counter() - t0
    if res.q.shape != (len(poses), chain.dof) or res.success.shape != (len(poses),):
        raise RuntimeError(f"solve_ik_batch shapes: q {res.q.shape}, success "
                           f"{res.success.shape}")
    k = min(1000, len(poses))
    same = bool(np.array_equal(eosma.solve_ik_batch(chain, poses[:k], seed=args.seed).q,
                               res.q[:k]))
    out = {"size": len(poses), "threads": numba.get_num_threads(), "wall_s": wall,
           "solves_per_s": len(poses) / wall, "result_time_s": res.time_s,
           "success": float(score(chain, res.q, poses).mean()),
           "own_ok": float(res.success.mean()), "deterministic_rows": k,
           "deterministic": same}
    table(f"batch: Panda, one solve_ik_batch call, {out['threads']} numba threads",
          ["poses", "wall s", "solves/s", "ok@1e-9", "own ok", f"first {k} rows alone identical"],
          [[out["size"], f"{wall:.2f}", f"{out['solves_per_s']:.0f}", f"{out['success']:.2%}",
            f"{out['own_ok']:.2%}", same]])
    return out


def path(args, kid) -> dict:
    chain = get_chain("panda")
    rng = np.random.default_rng(kid)
    f, phi = rng.uniform(0.5, 1.5, chain.dof), rng.uniform(0.0, 2 * math.pi, chain.dof)
    t = np.linspace(0.0, 1.0, args.path_poses)[:, None]
    Qp = (chain.lower + chain.upper) / 2 + 0.4 * np.sin(2 * math.pi * t * f + phi)
    assert all(chain.within_limits(q) for q in Qp)
    qa, qb = chain.random_q(rng, 2)
    cases = {f"sine joint path, {args.path_poses} poses": (chain.fk(Qp), Qp[0], Qp),
             "straight_line, 200 poses": (eosma.straight_line(chain.fk(qa), chain.fk(qb), 200),
                                          qa, None)}
    out, rows = {}, []
    for label, (poses, q0, Qtrue) in cases.items():
        eosma.solve_path(chain, poses, q0=q0)  # warm-up: each case once, untimed
        t0 = time.perf_counter()
        res = eosma.solve_path(chain, poses, q0=q0)
        wall = time.perf_counter() - t0
        own = float(np.abs(np.diff(Qtrue, axis=0)).max()) if Qtrue is not None else None
        r = {"poses": len(poses), "wall_ms": wall * 1e3, "result_time_s": res.time_s,
             "success": float(score(chain, res.q, poses).mean()),
             "own_ok": float(np.mean(res.success)), "path_max_step": own,
             "max_step": res.max_step, "ratio": res.max_step / own if own else None,
             "max_dev_from_path": float(np.abs(res.q - Qtrue).max()) if own else None,
             "discontinuities": len(res.discontinuities),
             "first_discontinuities": [(d.index, d.reason) for d in res.discontinuities[:5]]}
        out[label] = r
        rows.append([label, f"{r['wall_ms']:.1f}", f"{r['success']:.1%}", f"{r['own_ok']:.1%}",
                     "-" if own is None else f"{own:.4f}", f"{r['max_step']:.4f}",
                     "-" if own is None else f"{r['ratio']:.3f}",
                     "-" if own is None else f"{r['max_dev_from_path']:.1e}",
                     r["discontinuities"]])
    table("path: Panda, solve_path", ["path", "wall ms", "ok@1e-9", "own ok",
                                      "path's max step", "solve_path max_step", "ratio",
                                      r"max\|q - q_path\|", "discontinuities"], rows)
    return out


def sine_paths(args, kid) -> dict:
    """Per robot, ``--sine-paths`` random 1000-pose sine paths round the middle of the limits
    (the ``path`` family; for the iiwa that is its stretched singularity): solve_path with
    ``smooth=False`` (the greedy pass) and with the default smoothing. Counts the paths whose
    largest step is over twice the path's own largest step, and the median wall times."""
    names = [r.strip() for r in args.robots.split(",") if r.strip()]
    rngs = [np.random.default_rng(s) for s in kid.spawn(len(names))]
    out, rows = {}, []
    for name, rng in zip(names, rngs, strict=True):
        chain = get_chain(name)
        r = {"paths": args.sine_paths, "greedy_over_2x": 0, "smooth_over_2x": 0,
             "greedy_ms": [], "smooth_ms": [], "ratios": [], "all_reached": True}
        eosma.solve_path(chain, chain.fk(chain.random_q(rng, 20)), q0=chain.random_q(rng))
        for _ in range(args.sine_paths):
            f, phi = rng.uniform(0.5, 1.5, chain.dof), rng.uniform(0, 2 * math.pi, chain.dof)
            t = np.linspace(0.0, 1.0, args.path_poses)[:, None]
            Q = (chain.lower + chain.upper) / 2 + 0.4 * np.sin(2 * math.pi * t * f + phi)
            poses, own = chain.fk(Q), float(np.abs(np.diff(Q, axis=0)).max())
            for key, smooth in (("greedy", False), ("smooth", True)):
                t0 = time.perf_counter()
                res = eosma.solve_path(chain, poses, q0=Q[0], seed=0, smooth=smooth)
                r[f"{key}_ms"].append((time.perf_counter() - t0) * 1e3)
                r[f"{key}_over_2x"] += res.max_step > 2 * own
                r["all_reached"] &= bool(score(chain, res.q, poses).all())
            r["ratios"].append(res.max_step / own)
        for key in ("greedy_ms", "smooth_ms"):
            r[key] = float(np.median(r[key]))
        out[name] = r
        rows.append([name, f"{r['greedy_over_2x']} of {r['paths']}",
                     f"{r['smooth_over_2x']} of {r['paths']}", f"{r['greedy_ms']:.1f}",
                     f"{r['smooth_ms']:.1f}", "yes" if r["all_reached"] else "no"])
        print(f"  sine paths {name} done", flush=True)
    table(f"random sine paths ({args.path_poses} poses): steps over 2x the path's own",
          ["robot", "greedy (smooth=False)", "smoothed (default)", "greedy median ms",
           "smoothed median ms", "every pose at 1e-9"], rows)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--poses", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=2022)
    parser.add_argument("--robots", default=ROBOTS)
    parser.add_argument("--batch-size", type=int, default=10_000)
    parser.add_argument("--path-poses", type=int, default=1000)
    parser.add_argument("--sine-paths", type=int, default=20)
    parser.add_argument("--sections", default="race,batch,path,paths")
    parser.add_argument("--json", help="also write every figure to this file")
    args = parser.parse_args()
    import roboticstoolbox

    from eosma.warmup import warmup

    warmup()  # as `eosma warmup`: every kernel of the default method, so no timed call compiles
    kids = np.random.SeedSequence(args.seed).spawn(8)
    report = {"args": vars(args), "roboticstoolbox": roboticstoolbox.__version__,
              "numpy": np.__version__}
    sections = {"race": lambda: race(args, kids[:5]), "batch": lambda: batch(args, kids[5]),
                "path": lambda: path(args, kids[6]), "paths": lambda: sine_paths(args, kids[7])}
    for name in args.sections.split(","):
        report[name] = sections[name.strip()]()
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(report, fh, indent=2)


if __name__ == "__main__":
    main()
