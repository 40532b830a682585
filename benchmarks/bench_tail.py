"""The default's failure tail on reachable poses (not a test): ``--poses`` random reachable
poses per built-in arm (FK of uniform random joints inside the limits), solved by EOSMA-LM as
one batch and one by one (``--single`` of them), with fresh seeds. Prints the failures (their
index, errors and attempts) and the batch's p99.9 / max attempts and time.

Run: ``python benchmarks/bench_tail.py [--poses 100000] [--single 100000] [--seed 26]``
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from eosma import get_robot, robot_names, solve_ik, solve_ik_batch


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--poses", type=int, default=100_000)
    ap.add_argument("--single", type=int, default=100_000)
    ap.add_argument("--robots", default=",".join(robot_names()))
    ap.add_argument("--seed", type=int, default=26)
    args = ap.parse_args()
    for name in args.robots.split(","):
        arm = get_robot(name)
        target_ss, solver_ss = np.random.SeedSequence([args.seed, len(name)]).spawn(2)
        T = arm.fk(arm.random_q(np.random.default_rng(target_ss), args.poses))
        seed = int(np.random.default_rng(solver_ss).integers(0, 2**63))
        solve_ik_batch(arm, T[:10], seed=0)
        t0 = time.perf_counter()
        res = solve_ik_batch(arm, T, seed=seed)
        dt = time.perf_counter() - t0
        bad = np.flatnonzero(~res.success)
        print(f"{name}: batch {len(T)} poses, {len(bad)} failures, {len(T) / dt:.0f} solves/s, "
              f"attempts p99.9 {np.percentile(res.attempts, 99.9):.0f} max "
              f"{res.attempts.max()}", flush=True)
        for i in bad:
            print(f"  row {i}: {res.reason[i]}")
        fails, times = [], []
        for i in range(min(args.single, len(T))):
            t0 = time.perf_counter()
            r = solve_ik(arm, T[i], seed=seed + i)
            times.append(time.perf_counter() - t0)
            if not r.success:
                fails.append((i, r.reason))
        t = np.array(times) * 1e3
        print(f"{name}: single {len(t)} poses, {len(fails)} failures, median {np.median(t):.3f}"
              f" ms, p99.9 {np.percentile(t, 99.9):.2f} ms, max {t.max():.2f} ms", flush=True)
        for i, why in fails:
            print(f"  pose {i}: {why}")


if __name__ == "__main__":
    main()
