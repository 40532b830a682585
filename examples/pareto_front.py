"""A Pareto front of exact solutions: the tool held at one pose's position pointing down (the
roll free), manipulability traded against the distance from a reference posture (needs
``pip install 'eosma[plot]'`` for the figure).

    python examples/pareto_front.py [--out front.png]
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import eosma
from eosma import goals

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="front.png")
args = parser.parse_args()

arm = eosma.get_robot("panda")
ready = arm.named_configurations["ready"]
p = arm.fk(ready)[:3, 3] + [0.1, 0.1, -0.1]
front = eosma.pareto_ik(arm, p, goals=[goals.Axis([0, 0, 1], [0, 0, -1])],
                        costs=[goals.Manipulability(), goals.Displacement(ready)], seed=0)
print(f"{len(front.q)} exact solutions on the front ({front.costs[0]} {front.senses[0]}, "
      f"{front.costs[1]} {front.senses[1]})")
for q in front.q:
    assert np.linalg.norm(arm.fk(q)[:3, 3] - p) < 1e-8       # every point is exact
for end, (m, d) in (("one end", front.F[0]), ("the other", front.F[-1])):
    print(f"  {end}: manipulability {m:.4f}, squared distance from ready {d:.3f} rad²")

fig, ax = plt.subplots(figsize=(5, 3.5), dpi=110)
ax.plot(front.F[:, 1], front.F[:, 0], "o-")
ax.set_xlabel("Σ (q − q_ready)² (rad²)")
ax.set_ylabel("manipulability")
fig.tight_layout()
fig.savefig(args.out)
print("wrote", args.out)
