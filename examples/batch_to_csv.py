"""Solve a batch of random reachable poses in parallel and write the joints to a CSV file.

    python examples/batch_to_csv.py [--robot panda] [--count 10000] [--out solved.csv]
"""

import argparse
import csv

import numpy as np

import eosma

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--robot", default="panda")
parser.add_argument("--count", type=int, default=10_000)
parser.add_argument("--out", default="solved.csv")
args = parser.parse_args()

arm = eosma.get_robot(args.robot)
targets = arm.fk(arm.random_q(np.random.default_rng(0), args.count))    # (count, 4, 4)
batch = eosma.solve_ik_batch(arm, targets, seed=1)
with open(args.out, "w", newline="") as fh:
    out = csv.writer(fh)
    out.writerow(["success", "position_error_m", "rotation_error_rad", *arm.joint_names])
    for ok, pe, re, q in zip(batch.success, batch.position_error, batch.rotation_error,
                             batch.q, strict=True):
        out.writerow([bool(ok), f"{pe:.3e}", f"{re:.3e}", *(f"{v:.12g}" for v in q)])
print(f"{batch.success.sum()} of {args.count} solved in {batch.time_s:.2f} s; "
      f"wrote {args.out}")
