"""How much of the true front ``pareto_ik`` finds, with and without its fill (not a test).

Per robot, ``--poses`` poses (the FK of random joints, child 0 of ``SeedSequence(--seed)``)
and a ``q_from`` each (child 1), as in :mod:`bench_goal_front`: the front of Manipulability
(max) against ``Displacement(q_from)`` (min), then ``--random`` exact solutions of the same
pose from random starts (``MULTISTART-LM``, other seeds). Both scored by pinocchio's
manipulability and ‖q − q_from‖. Per pose: the front's share of the hypervolume of the front
and the random solutions together (normalised to their joint range), and how many front
members a random solution dominates; then medians. ``--no-fill`` runs ``pareto_ik`` with its
fill (:func:`eosma.ik.goal_front._fill`) switched off, for the comparison.

    PYTHONPATH=src:benchmarks /work/benchvenv/bin/python benchmarks/check_goal_front_fill.py \\
        --robots panda,iiwa14,xarm7 [--no-fill]
"""

from __future__ import annotations

import argparse
import time

import _peers
import numpy as np
from bench_goal_front import non_dominated, pin_manipulability

from eosma import goals, solve_ik
from eosma.ik import goal_front
from eosma.ik.pareto import pareto_ik
from eosma.optim.indicators import hypervolume


def no_fill(chain, *args):
    return np.zeros((0, chain.dof)), np.zeros((0, 2))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", default="panda,iiwa14,xarm7")
    ap.add_argument("--poses", type=int, default=20)
    ap.add_argument("--random", type=int, default=200)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--no-fill", action="store_true")
    args = ap.parse_args()
    if args.no_fill:
        goal_front._fill = no_fill
    for name in args.robots.split(","):
        chain, manip = _peers.get_chain(name), pin_manipulability(name)
        targets_rng, from_rng = (np.random.default_rng(s)
                                 for s in np.random.SeedSequence(args.seed).spawn(2))
        Q, Q_from = chain.random_q(targets_rng, args.poses), chain.random_q(from_rng, args.poses)
        shares, dominated, members, times = [], [], [], []
        for k in range(args.poses):
            T = chain.fk(Q[k])
            t0 = time.perf_counter()
            res = pareto_ik(chain, T, costs=[goals.Manipulability(),
                                             goals.Displacement(Q_from[k])], seed=k)
            times.append(time.perf_counter() - t0)
            front = np.c_[[-manip(q) for q in res.q], np.linalg.norm(res.q - Q_from[k], axis=1)]
            S = np.array([r.q for s in range(args.random)
                          if (r := solve_ik(chain, T, seed=10_000 + s,
                                            method="MULTISTART-LM")).success])
            rand = np.c_[[-manip(q) for q in S], np.linalg.norm(S - Q_from[k], axis=1)]
            union = np.vstack([front, rand])
            low, ref = union.min(axis=0), union.max(axis=0) + 1e-9
            shares.append(hypervolume((front - low) / (ref - low), np.ones(2))
                          / hypervolume((union - low) / (ref - low), np.ones(2)))
            dominated.append(sum(bool(np.any(np.all(rand <= f, axis=1)
                                             & np.any(rand < f, axis=1))) for f in front))
            members.append(non_dominated(-front[:, 0], front[:, 1]))
            print(f"{name} pose {k:2d}: {members[-1]:3d} non-dominated, hypervolume share "
                  f"{shares[-1]:.4f}, members a random solution dominates {dominated[-1]}",
                  flush=True)
        print(f"{name}{' (no fill)' if args.no_fill else ''}: hypervolume share median "
              f"{np.median(shares):.4f}, min {min(shares):.4f}; members dominated "
              f"{sum(dominated)}; non-dominated median {np.median(members):.1f}, min "
              f"{min(members)}; fronts with ≥ 10: {sum(m >= 10 for m in members)}/"
              f"{args.poses}; median {np.median(times):.3f} s", flush=True)


if __name__ == "__main__":
    main()
