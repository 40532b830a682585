"""Where EOSMA starts earn their place on goals with costs (not a test): on ``--poses``
random exact poses per robot, the default rule (``EXACT_SOLUTIONS`` exact solutions from
random starts, the least costly walked down) against the same with ``--eosma`` EOSMA runs on
the goals' fitness added (each best point refined to exactness and walked down), and against
a random-only rule given as many more random exact solutions and walks as fit the EOSMA
runs' time.
Per cost: the share of poses where each rule's value is the best of the three (to 1e-9
relative), the median value ratio to the default's, and the median wall time per call, all
rules alternated pose by pose in one process.

Run: ``python benchmarks/bench_goal_starts.py [--robots panda,iiwa14] [--poses 50]``
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from eosma import get_robot, goals, solve_ik
from eosma.ik import goal_solve

DESCENDED = goal_solve.DESCENDED


def run(chain, T, goal, seed, exact, eosma, descended=goal_solve.DESCENDED):
    goal_solve.COST_GLOBAL_STARTS, goal_solve.DESCENDED = eosma, descended
    t0 = time.perf_counter()
    res = solve_ik(chain, T, goals=[goal], seed=seed, exact_solutions=exact,
                   max_failures=max(goal_solve.STARTS, 3 * exact))
    dt = time.perf_counter() - t0
    goal_solve.COST_GLOBAL_STARTS, goal_solve.DESCENDED = 0, DESCENDED
    return (res.goals[1].value if res.success else -np.inf), dt


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", default="panda,iiwa14")
    ap.add_argument("--poses", type=int, default=50)
    ap.add_argument("--eosma", type=int, default=4)
    ap.add_argument("--seed", type=int, default=7)
    args = ap.parse_args()
    base = goal_solve.EXACT_SOLUTIONS
    for name in args.robots.split(","):
        chain = get_robot(name)
        rng = np.random.default_rng(args.seed)
        for label, goal in (("Manipulability", goals.Manipulability()),
                            ("LimitMargin", goals.LimitMargin())):
            run(chain, chain.fk(chain.random_q(rng)), goal, 0, base, args.eosma)  # compile
            rows = {"default": [], "with EOSMA": [], "more random": []}
            times = {k: [] for k in rows}
            for i in range(args.poses):
                T = chain.fk(chain.random_q(rng))
                v0, t0 = run(chain, T, goal, i, base, 0)
                v1, t1 = run(chain, T, goal, i, base, args.eosma)
                scale = t1 / t0  # as many exact solutions and walks as fit that time
                v2, t2 = run(chain, T, goal, i, round(base * scale), 0,
                             round(DESCENDED * scale))
                for k, v, t in (("default", v0, t0), ("with EOSMA", v1, t1),
                                ("more random", v2, t2)):
                    rows[k].append(v)
                    times[k].append(t)
            V = np.array([rows[k] for k in rows])
            best = V.max(axis=0)
            print(f"{name} {label} ({args.poses} poses, {args.eosma} EOSMA runs):")
            for j, k in enumerate(rows):
                share = np.mean(V[j] >= best * (1 - 1e-9))
                ratio = np.median(V[j] / V[0])
                print(f"  {k:12s} best on {share:.0%}, median value / default's {ratio:.4f}, "
                      f"median {1e3 * np.median(times[k]):.2f} ms")


if __name__ == "__main__":
    main()
