"""Follow a straight Cartesian line with the tool and plot the joint angles along it
(needs ``pip install 'eosma[plot]'``).

    python examples/cartesian_line.py [--steps 200] [--out line.png]
"""

import argparse

import matplotlib

matplotlib.use("Agg")  # files only, no window
import matplotlib.pyplot as plt
import numpy as np

import eosma

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--steps", type=int, default=200)
parser.add_argument("--out", default="line.png")
args = parser.parse_args()

arm = eosma.get_robot("panda")
q0 = arm.named_configurations["ready"]
start = arm.fk(q0)
end = start.copy()
end[:3, 3] += [0.0, 0.3, -0.15]                          # 34 cm sideways and down
path = eosma.solve_path(arm, eosma.straight_line(start, end, args.steps), q0=q0)
print(f"{path.success.sum()} of {args.steps} poses reached, largest joint step "
      f"{path.steps.max():.4f} rad, {len(path.discontinuities)} discontinuities")

fig, ax = plt.subplots(figsize=(7, 3.5), dpi=110)
s = np.linspace(0, 1, args.steps)
for j, name in enumerate(arm.joint_names):
    ax.plot(s, path.q[:, j], label=name)
ax.set_xlabel("fraction of the line")
ax.set_ylabel("joint angle (rad)")
ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1, 0.5))
fig.tight_layout()
fig.savefig(args.out)
print("wrote", args.out)
