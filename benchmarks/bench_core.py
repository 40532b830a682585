"""Scenario 1 and 2 of the paper with EOSMA on random targets (not a test).

Prints, per scenario: success rate under the paper's rule (fitness < 1e-6, up to 10 failures),
single-run success, mean / worst / median error, median solve time of one run, evaluations
per second, and the share of the time spent in FK + objective (timed on the same number of
evaluations of the compiled objective alone).

    python benchmarks/bench_core.py [--targets 100] [--seed 2022] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from numba import njit

from eosma import get_robot, solve_ik
from eosma.ik import ik_problem
from eosma.objectives.dispatch import evaluate

PAPER = {  # Table 5 / Table 7, EOSMA column
    "position": {"worst": 7.85e-16, "mean": 2.64e-17, "best": 0.0, "std": 9.93e-17,
                 "time_s": 0.0567},
    "pose": {"worst": 5.55e-17, "mean": 7.79e-18, "best": 0.0, "std": 1.21e-17,
             "time_s": 0.360804},
}


@njit(cache=True)
def _objective_only(rec, X, f, repeats):
    for _ in range(repeats):
        evaluate(rec, X, f)


def objective_time(chain, target, mode, nfev, pop):
    problem = ik_problem(chain, target, mode=mode)
    X = np.ascontiguousarray(chain.random_q(np.random.default_rng(0), pop))
    f = np.empty(pop)
    rec = problem.as_tuple()
    _objective_only(rec, X, f, 1)
    t = time.perf_counter()
    _objective_only(rec, X, f, nfev // pop)
    return time.perf_counter() - t


def run(n_targets: int, seed: int) -> dict:
    chain = get_robot("paper7dof")
    root = np.random.SeedSequence(seed)
    target_ss, solver_ss = root.spawn(2)  # targets and solvers never share a stream
    target_rng = np.random.default_rng(target_ss)
    report = {}
    for mode in ("position", "pose"):
        Q = chain.random_q(target_rng, n_targets)
        poses = chain.fk(Q)
        solve_ik(chain, poses[0][:3, 3] if mode == "position" else poses[0], method="EOSMA",
                 seed=0, max_failures=1)  # load the kernel
        fits, single, times, restarts, nfevs, fk_share = [], [], [], [], [], []
        for k, (T, ss) in enumerate(zip(poses, solver_ss.spawn(n_targets), strict=True)):
            target = T[:3, 3] if mode == "position" else T
            res = solve_ik(chain, target, mode=mode, method="EOSMA", metric="euler", seed=ss)
            fits.append(res.fitness)
            single.append(res.run_fitness[0] < 1e-6)
            times.append(res.time_s / (res.restarts + 1))
            restarts.append(res.restarts)
            nfevs.append(res.nfev / (res.restarts + 1))
            if k < 10:
                per_run = res.time_s / (res.restarts + 1)
                pop = 50 if mode == "position" else 100
                fk_share.append(objective_time(chain, target, mode, int(nfevs[-1]), pop)
                                / per_run)
        fits = np.array(fits)
        report[mode] = {
            "targets": n_targets,
            "success_rate": float(np.mean(fits < 1e-6)),
            "single_run_success_rate": float(np.mean(single)),
            "mean_restarts": float(np.mean(restarts)),
            "worst": float(fits.max()), "mean": float(fits.mean()), "best": float(fits.min()),
            "median": float(np.median(fits)), "std": float(fits.std(ddof=1)),
            "median_time_s": float(np.median(times)),
            "evals_per_s": float(np.median(np.array(nfevs) / np.array(times))),
            "objective_share": float(np.median(fk_share)),
            "paper": PAPER[mode],
        }
    return report


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--targets", type=int, default=100)
    parser.add_argument("--seed", type=int, default=2022)
    parser.add_argument("--json", help="also write the numbers to this file")
    args = parser.parse_args()
    report = run(args.targets, args.seed)
    name = {"position": "scenario 1 (position, N=50, 500 it)",
            "pose": "scenario 2 (pose, N=100, 1000 it, q=1)"}
    for mode, r in report.items():
        p = r["paper"]
        print(f"\n{name[mode]}, {r['targets']} targets")
        print(f"  success (paper rule) {r['success_rate']:.0%}, single run "
              f"{r['single_run_success_rate']:.0%}, mean restarts {r['mean_restarts']:.2f}")
        print(f"  {'':8}{'ours':>12}{'paper':>12}")
        for key in ("worst", "mean", "best", "std"):
            print(f"  {key:8}{r[key]:12.3e}{p[key]:12.3e}")
        print(f"  {'median':8}{r['median']:12.3e}{'':>12}")
        print(f"  {'time (s)':8}{r['median_time_s']:12.4f}{p['time_s']:12.4f}   (ours: median "
              "of one run; paper: mean, MATLAB)")
        print(f"  {r['evals_per_s'] / 1e6:.2f} M evaluations/s; objective (FK + error) is "
              f"{r['objective_share']:.0%} of the run time")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(report, fh, indent=2)


if __name__ == "__main__":
    main()
