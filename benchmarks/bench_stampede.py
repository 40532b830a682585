"""solve_path on STAMPEDE's task recordings (Rakita et al., ICRA 2019).

Reads ``src/Stampede/FileIO/task_recordings/<task>`` (rows ``t; dx,dy,dz; qw,qx,qy,qz``: the
tool's motion relative to its start pose, position offsets in the world frame and rotations
applied before the start's) and the start joints of ``solver_outputs/relaxed_ik/<robot>/<task>``
(its first row) from a STAMPEDE checkout (``--stampede``, e.g. a clone of
github.com/uwgraphics/stampede). The repository holds no URDF, so the arms are eosma's:
iiwa14 (built in, its media flange) and a UR5 from Universal Robots' published DH table; the
start pose is each arm's FK of the recorded start joints, so the paths are STAMPEDE's motions on
these models, not on STAMPEDE's own. Per task: waypoints at 1e-9 (FK here), reconfigurations
(a joint step over 7°, CppFlow's rule, between waypoints both reached), the largest such
step, the wall time, with dt from the recording's time stamps.

    PYTHONPATH=src python benchmarks/bench_stampede.py --stampede /path/to/stampede
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

import eosma
from eosma.kinematics import Chain

TASKS = ("circle", "cookingL", "cookingR", "huboCircle", "rotations", "square")
_PI = np.pi


def ur5() -> Chain:
    """UR5, Universal Robots' DH parameters (standard convention), limits ±2π."""
    return Chain.from_dh("ur5", a=[0, -0.425, -0.39225, 0, 0, 0],
                         alpha=[_PI / 2, 0, 0, _PI / 2, -_PI / 2, 0],
                         d=[0.089159, 0, 0, 0.10915, 0.09465, 0.0823],
                         lower=[-2 * _PI] * 6, upper=[2 * _PI] * 6)


def _rows(path: Path) -> list[list[np.ndarray]]:
    return [[np.array([float(v) for v in part.split(",")]) for part in line.split(";")]
            for line in path.read_text().splitlines() if line.strip()]


def task_poses(root: Path, task: str, chain: Chain, robot: str):
    """The task's poses on ``chain`` from the recorded start joints, q0 and dt."""
    base = root / "src" / "Stampede" / "FileIO"
    rec = _rows(base / "task_recordings" / task)
    q0 = _rows(base / "solver_outputs" / "relaxed_ik" / robot / task)[0][1]
    q0 = np.clip(q0, chain.lower, chain.upper)
    T0 = chain.fk(q0)
    t = np.array([r[0][0] for r in rec])
    dp = np.array([r[1] for r in rec])
    quat = np.array([r[2] for r in rec])[:, [1, 2, 3, 0]]  # w x y z → x y z w
    T = np.tile(np.eye(4), (len(rec), 1, 1))
    T[:, :3, 3] = T0[:3, 3] + dp
    T[:, :3, :3] = Rotation.from_quat(quat).as_matrix() @ T0[:3, :3]
    return T, q0, float(np.mean(np.diff(t)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stampede", required=True, type=Path)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    arms = {"iiwa": eosma.get_robot("iiwa14"), "ur5": ur5()}
    print("| arm | task | waypoints | at 1e-9 | steps over 7° | largest step (°) | stage | "
          "wall s |")  # steps: between waypoints both at 1e-9
    print("|---|---|---|---|---|---|---|---|")
    for robot, chain in arms.items():
        T, q0, _ = task_poses(args.stampede, TASKS[0], chain, robot)
        eosma.solve_path(chain, T[:50], q0=q0, seed=0)  # compile, untimed
        for task in TASKS:
            T, q0, dt = task_poses(args.stampede, task, chain, robot)
            t0 = time.perf_counter()
            res = eosma.solve_path(chain, T, q0=q0, seed=args.seed, dt=dt)
            wall = time.perf_counter() - t0
            F = chain.fk(np.nan_to_num(res.q))
            D = np.einsum("kji,kjl->kil", T[:, :3, :3], F[:, :3, :3])
            w = np.stack([D[:, 2, 1] - D[:, 1, 2], D[:, 0, 2] - D[:, 2, 0],
                          D[:, 1, 0] - D[:, 0, 1]], 1)
            ang = np.arctan2(np.linalg.norm(w, axis=1) / 2,
                             (np.trace(D, axis1=1, axis2=2) - 1) / 2)
            pos = np.linalg.norm(F[:, :3, 3] - T[:, :3, 3], axis=1)
            exact = (pos <= 1e-9) & (ang <= 1e-9)
            steps = np.abs(np.diff(np.vstack([q0, res.q]), axis=0)).max(1)
            both = exact & np.concatenate([[True], exact[:-1]])  # steps between exact poses
            print(f"| {chain.name} | {task} | {len(T)} | {int(exact.sum())} | "
                  f"{int((steps[both] > np.deg2rad(7)).sum())} | "
                  f"{np.rad2deg(steps[both].max()):.2f} | {res.stage} | {wall:.3f} |",
                  flush=True)


if __name__ == "__main__":
    main()
