"""Solve a pose on an arm read from a URDF file (needs ``pip install 'eosma[urdf]'``).

    python examples/solve_urdf_pose.py [URDF] [--tip-link LINK]

Without a file it reads the KUKA LBR iiwa of the tests (tests/data/lbr_iiwa.urdf).
"""

import argparse
from pathlib import Path

import numpy as np

import eosma

IIWA = Path(__file__).resolve().parents[1] / "tests" / "data" / "lbr_iiwa.urdf"

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("urdf", nargs="?", default=str(IIWA))
parser.add_argument("--tip-link", help="the tool link (default: the end of the only branch)")
args = parser.parse_args()

arm = eosma.load_urdf(args.urdf, tip_link=args.tip_link)
print(arm.description, "|", arm.dof, "joints:", ", ".join(arm.joint_names))
T = arm.fk(arm.random_q(np.random.default_rng(7)))          # a reachable pose
res = eosma.solve_ik(arm, T, seed=0)
print("solved:", res.success, "| position error", f"{res.position_error:.1e} m",
      "| rotation error", f"{res.rotation_error:.1e} rad")
print("q (rad):", np.array2string(res.q, precision=4))
