"""solve_path on the field's Cartesian paths: CppFlow's Panda problems (TORM's paths).

Reads ``cppflow/paths/<name>.csv`` (``time, x, y, z, qw, qx, qy, qz``) and the offsets of
``cppflow/problems/panda__<name>.yaml`` (pose k: position + path_xyz_offset, rotation
R_k · path_R_offset) from a CppFlow checkout (``--cppflow``, e.g. a clone of
github.com/jstmn/cppflow). The poses are for the Panda's ``panda_hand`` frame (at the flange,
turned −45° about z), so eosma's Panda (flange, link 8) aims at T_k · Rz(45°). Obstacles are
not modelled. Per path: waypoints at 1e-9 (by FK here), reconfigurations (a joint step over 7°,
CppFlow's rule, between waypoints both at 1e-9), the largest such step, wall time; solve_path
without q0 (the start chosen).

    PYTHONPATH=src python benchmarks/bench_field_paths.py --cppflow /path/to/cppflow
"""

from __future__ import annotations

import argparse
import re
import time
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

import eosma

PROBLEMS = ("1cube", "2cubes", "flappy_bird", "square")


def _offsets(text: str) -> tuple[np.ndarray, np.ndarray]:
    """path_xyz_offset and path_R_offset of a problem file (a small YAML subset)."""
    flat = " ".join(text.split())
    xyz = re.search(r"path_xyz_offset:\s*\[([^\]]*)\]", flat)
    rot = re.search(r"path_R_offset:\s*\[\s*\[(.*?)\]\s*\]", flat)
    assert xyz and rot, "offsets not found"
    R = np.array([[float(v) for v in row.split(",") if v.strip()]
                  for row in re.split(r"\]\s*,\s*\[", rot.group(1))])
    return np.array([float(v) for v in xyz.group(1).split(",")]), R


def poses(root: Path, name: str) -> np.ndarray:
    data = np.loadtxt(root / "cppflow" / "paths" / f"{name}.csv", delimiter=",", skiprows=1)
    xyz, R_off = _offsets((root / "cppflow" / "problems" / f"panda__{name}.yaml").read_text())
    T = np.tile(np.eye(4), (len(data), 1, 1))
    T[:, :3, 3] = data[:, 1:4] + xyz
    quat = data[:, [5, 6, 7, 4]]  # w x y z → SciPy's x y z w
    T[:, :3, :3] = Rotation.from_quat(quat).as_matrix() @ R_off
    hand = np.eye(4)
    hand[:3, :3] = Rotation.from_euler("z", np.pi / 4).as_matrix()
    return T @ hand


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cppflow", required=True, type=Path)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    chain = eosma.get_robot("panda")
    eosma.solve_path(chain, poses(args.cppflow, PROBLEMS[0])[:20], seed=0)  # compile
    print("| path | waypoints | at 1e-9 | steps over 7° | largest step (°) | stage | wall s |")
    print("|---|---|---|---|---|---|---|")
    for name in PROBLEMS:
        T = poses(args.cppflow, name)
        t0 = time.perf_counter()
        res = eosma.solve_path(chain, T, seed=args.seed)
        wall = time.perf_counter() - t0
        F = chain.fk(np.nan_to_num(res.q))
        D = np.einsum("kji,kjl->kil", T[:, :3, :3], F[:, :3, :3])
        w = np.stack([D[:, 2, 1] - D[:, 1, 2], D[:, 0, 2] - D[:, 2, 0],
                      D[:, 1, 0] - D[:, 0, 1]], 1)
        ang = np.arctan2(np.linalg.norm(w, axis=1) / 2, (np.trace(D, axis1=1, axis2=2) - 1) / 2)
        pos = np.linalg.norm(F[:, :3, 3] - T[:, :3, 3], axis=1)
        exact = (pos <= 1e-9) & (ang <= 1e-9)
        steps = np.abs(np.diff(res.q, axis=0)).max(1)[exact[1:] & exact[:-1]]  # both exact
        print(f"| {name} | {len(T)} | {int(exact.sum())} | "
              f"{int((steps > np.deg2rad(7)).sum())} | {np.rad2deg(steps.max()):.2f} | "
              f"{res.stage} | {wall:.3f} |", flush=True)


if __name__ == "__main__":
    main()
