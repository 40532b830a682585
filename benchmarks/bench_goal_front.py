"""Exact Pareto fronts of two costs (``pareto_ik(..., costs=[...])``, issue 26), checked by
pinocchio's FK (not a test).

Per robot (``--robots``; the URDFs of :mod:`_peers`), ``--poses`` targets made from uniform
random joints inside the limits (child 0 of ``SeedSequence(--seed)``), and for each a
``q_from`` drawn from child 1: the front of Manipulability (max) against Displacement(q_from)
(min) under the exact pose. Per front: how many members reach the pose to 1e-9 (m, rad) by
pinocchio and lie inside the limits, how many are non-dominated by this script's own values
(√det(J Jᵀ) from pinocchio's Jacobian, ‖q − q_from‖), and the wall time of the call.

    /work/benchvenv/bin/python benchmarks/bench_goal_front.py [--poses 20] \\
        [--robots panda,iiwa14,xarm7,ur5]
"""

from __future__ import annotations

import argparse
import time

import _peers
import numpy as np
from bench_goals import exact, pin_fk, pin_model

from eosma import goals
from eosma.ik.pareto import pareto_ik


def pin_manipulability(name: str):
    """q → Yoshikawa's √det(J Jᵀ) of the tip, by pinocchio (world-aligned frame)."""
    import pinocchio as pin

    model, data, frame, _, index, full = pin_model(name)

    def manip(q):
        full[index] = q
        J = pin.computeFrameJacobian(model, data, full, frame, pin.LOCAL_WORLD_ALIGNED)[:, index]
        return float(np.sqrt(max(np.linalg.det(J @ J.T), 0.0)))

    return manip


def non_dominated(M: np.ndarray, D: np.ndarray) -> int:
    """How many of the points (maximise M, minimise D) no other point dominates."""
    count = 0
    for i in range(len(M)):
        better = (M[i] <= M) & (D[i] >= D) & ((M[i] < M) | (D[i] > D))
        count += not better.any()
    return count


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", default="panda,iiwa14,xarm7,ur5")
    ap.add_argument("--poses", type=int, default=20)
    ap.add_argument("--seed", type=int, default=2026)
    args = ap.parse_args()
    print("| arm | fronts | members (median, min) | all exact, inside limits | "
          "non-dominated (median, min) | fronts with ≥ 10 | median s | p95 s |")
    print("|---|---|---|---|---|---|---|---|")
    for name in args.robots.split(","):
        chain = _peers.get_chain(name)
        fk, manip = pin_fk(name), pin_manipulability(name)
        targets_rng, from_rng = (np.random.default_rng(s)
                                 for s in np.random.SeedSequence(args.seed).spawn(2))
        Q = chain.random_q(targets_rng, args.poses)
        Q_from = chain.random_q(from_rng, args.poses)
        warm = [goals.Manipulability(), goals.Displacement(Q_from[0])]
        pareto_ik(chain, chain.fk(Q[0]), costs=warm, seed=0)  # compile, untimed
        sizes, nd, times, all_exact = [], [], [], 0
        for k in range(args.poses):
            T = chain.fk(Q[k])
            costs = [goals.Manipulability(), goals.Displacement(Q_from[k])]
            t0 = time.perf_counter()
            res = pareto_ik(chain, T, costs=costs, seed=k)
            times.append(time.perf_counter() - t0)
            ok = [exact(chain, fk, q, T) for q in res.q]
            all_exact += bool(ok) and all(ok)
            M = np.array([manip(q) for q in res.q])
            D = np.linalg.norm(res.q - Q_from[k], axis=1)
            sizes.append(len(res.q))
            nd.append(non_dominated(M, D))
        t = np.array(times)
        print(f"| {name} | {args.poses} | {int(np.median(sizes))}, {min(sizes)} | "
              f"{all_exact}/{args.poses} | {int(np.median(nd))}, {min(nd)} | "
              f"{sum(v >= 10 for v in nd)}/{args.poses} | {np.median(t):.3f} | "
              f"{np.percentile(t, 95):.3f} |", flush=True)


if __name__ == "__main__":
    main()
