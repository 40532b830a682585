"""Reach positions with the tool pointing straight down and its roll left free, and use the
freedom for manipulability.

    python examples/tool_pointing_down.py [--points 5]
"""

import argparse

import numpy as np

import eosma
from eosma import goals

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--points", type=int, default=5)
args = parser.parse_args()

arm = eosma.get_robot("panda")
rng = np.random.default_rng(2)
down = goals.Axis(local_axis=[0, 0, 1], direction=[0, 0, -1])   # tool z along world −z
for p in np.column_stack([rng.uniform(0.3, 0.6, args.points),
                          rng.uniform(-0.3, 0.3, args.points),
                          rng.uniform(0.1, 0.4, args.points)]):
    res = eosma.solve_ik(arm, goals=[goals.Position(p), down, goals.Manipulability()],
                         seed=0)
    z = arm.fk(res.q)[:3, 2]
    print(f"p = {np.round(p, 3)}: {res.success}, tool z = {np.round(z, 6)}, "
          f"manipulability {res.goals[-1].value:.4f}")
