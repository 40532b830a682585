"""MOEOSMA at the paper's poses P1 and P2 (20 runs each, N = 100, 1000 iterations, archive
100): hypervolume with the paper's reference points and time per run (not a test).

    python benchmarks/bench_moeosma.py [--runs 20] [--seed 2022] [--method MOEOSMA-LM]
"""

from __future__ import annotations

import argparse

import numpy as np

from eosma.ik.pareto import PAPER_POSES, pareto_ik

PAPER_TABLE8 = {"P1": {"mean": 5.07631, "std": 0.02007, "time_s": 5.87559},
                "P2": {"mean": 4.28017, "std": 3.17e-13, "time_s": 0.81779}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=20)
    parser.add_argument("--seed", type=int, default=2022)
    parser.add_argument("--method", default="MOEOSMA")
    args = parser.parse_args()
    seeds = np.random.SeedSequence(args.seed).generate_state(args.runs)
    pareto_ik("paper7dof", PAPER_POSES["P2"][0], method=args.method, seed=0, max_iter=2)
    for name, (pose, ref) in PAPER_POSES.items():
        hv, times = [], []
        for s in seeds:
            res = pareto_ik("paper7dof", pose, method=args.method, seed=int(s))
            hv.append(res.hypervolume)
            times.append(res.time_s)
        hv = np.array(hv)
        box = ref[0] * ref[1]
        p = PAPER_TABLE8[name]
        print(f"{name} ({args.runs} runs): HV mean {hv.mean():.6f} std {hv.std(ddof=1):.2e} "
              f"min {hv.min():.6f} max {hv.max():.6f}; runs at the largest HV "
              f"{box:.6f}: {int(np.sum(np.round(hv, 6) >= np.round(box, 6)))}; "
              f"time median {np.median(times):.3f} s")
        print(f"    paper (MOEOSMA): HV mean {p['mean']} std {p['std']}, time {p['time_s']} s "
              f"(MATLAB), {p['time_s'] / np.median(times):.0f}× our median")


if __name__ == "__main__":
    main()
