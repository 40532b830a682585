"""Check eosma's compiled signed distances against coal (hpp-fcl's successor) on random pairs.

Every pair kind a robot meets: a robot sphere or capsule against an obstacle sphere, capsule,
box, cylinder or half-space (a sphere and a capsule obstacle are also the self pairs' kinds).
Random sizes, poses and placements (about half the pairs penetrate); coal's ``distance`` with
``enable_signed_distance`` and tight GJK/EPA tolerances is the reference. Reports the largest
and the 99.9th-percentile absolute difference per kind, apart for separated and penetrating
pairs.

Run in an environment with coal (``pip install coal``), with this checkout first on the path:

    PYTHONPATH=src python benchmarks/check_distances_coal.py [--pairs 10000] [--seed 0]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import coal
import numpy as np
from scipy.spatial.transform import Rotation

sys.path.insert(0, str(Path(__file__).parent))
import _support_depth

from eosma.collision._kernels import pair_distances
from eosma.collision.scene import BOX, CAPSULE, CYLINDER, HALFSPACE, KIND_NAMES, SPHERE
from eosma.collision.scene_values import segment_frame


def _coal_obstacle(kind: int, dims: np.ndarray):
    if kind == SPHERE:
        return coal.Sphere(dims[0])
    if kind == CAPSULE:
        return coal.Capsule(dims[0], 2.0 * dims[1])
    if kind == BOX:
        return coal.Box(*(2.0 * dims))
    if kind == CYLINDER:
        return coal.Cylinder(dims[0], 2.0 * dims[1])
    return coal.Halfspace(np.array([0.0, 0.0, 1.0]), 0.0)



def draw(rng: np.random.Generator, kind: int, robot_capsule: bool, n: int):
    """n random pairs: robot segment ends (n, 6), radii, obstacle poses (n, 3, 4), sizes."""
    R = Rotation.random(n, random_state=rng).as_matrix()
    pose = np.concatenate([R, rng.normal(scale=0.05, size=(n, 3, 1))], axis=2)
    dims = np.zeros((n, 3))
    if kind == BOX:
        dims[:] = rng.uniform(0.01, 0.3, (n, 3))
    elif kind in (SPHERE, CAPSULE, CYLINDER):
        dims[:, 0] = rng.uniform(0.01, 0.2, n)
        dims[:, 1] = rng.uniform(0.01, 0.3, n) if kind != SPHERE else 0.0
    centre = pose[:, :, 3] + rng.normal(scale=0.25, size=(n, 3))
    half = rng.uniform(0.0, 0.3, (n, 1)) * robot_capsule
    axis = rng.normal(size=(n, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    ends = np.concatenate([centre - half * axis, centre + half * axis], axis=1)
    radius = rng.uniform(0.005, 0.1, n)
    return ends, radius, pose, dims


def reference(kind: int, ends, radius, pose, dims) -> np.ndarray:
    req = coal.DistanceRequest()
    req.enable_signed_distance = True
    req.gjk_tolerance = 1e-13
    req.epa_tolerance = 1e-13
    req.gjk_max_iterations = 1000
    req.epa_max_iterations = 1000
    out = np.empty(len(radius))
    for i in range(len(radius)):
        a, b = ends[i, :3], ends[i, 3:]
        Rr, c, h = segment_frame(a, b)
        robot = coal.Sphere(radius[i]) if h == 0.0 else coal.Capsule(radius[i], 2.0 * h)
        res = coal.DistanceResult()
        out[i] = coal.distance(robot, coal.Transform3s(Rr, c), _coal_obstacle(kind, dims[i]),
                               coal.Transform3s(pose[i, :, :3].copy(), pose[i, :, 3].copy()),
                               req, res)
    return out


def cylinder_reference(ends, radius, pose, dims) -> np.ndarray:
    """Signed distances of the robot shapes to cylinders by :mod:`_support_depth`."""
    loc = np.einsum("nrc,nkr->nkc", pose[:, :, :3], ends.reshape(-1, 2, 3)
                    - pose[:, None, :, 3])
    a, b, R, h = loc[:, 0], loc[:, 1], dims[:, 0], dims[:, 1]
    out = np.empty(len(radius))
    for lo in range(0, len(radius), 200):
        sl = slice(lo, lo + 200)
        sep = _support_depth.separated(a[sl], b[sl], R[sl], h[sl])
        inside = sep <= 0
        out[sl] = sep
        if inside.any():
            idx = np.arange(lo, min(lo + 200, len(radius)))[inside]
            out[idx] = -_support_depth.depth(a[idx], b[idx], R[idx], h[idx])
    return out - radius


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    print(f"coal {coal.__version__ if hasattr(coal, '__version__') else ''}, "
          f"{args.pairs} pairs per kind, seed {args.seed}")
    print(f"{'robot':8s} {'obstacle':10s} {'pen.':>6s} {'max |err| sep':>14s} "
          f"{'max |err| pen':>14s} {'p99.9 pen':>10s} {'coal s':>7s}")
    worst = 0.0
    for robot_capsule in (False, True):
        for kind in (SPHERE, CAPSULE, BOX, CYLINDER, HALFSPACE):
            ends, radius, pose, dims = draw(rng, kind, robot_capsule, args.pairs)
            out = np.empty((args.pairs, 5))
            pair_distances(np.full(args.pairs, kind, dtype=np.int64), ends, pose, dims, out)
            mine = out[:, 0] - radius
            t0 = time.perf_counter()
            ref = reference(kind, ends, radius, pose, dims)
            spent = time.perf_counter() - t0
            err = np.abs(mine - ref)
            pen = ref < 0
            sep_max = err[~pen].max(initial=0.0)
            pen_max = err[pen].max(initial=0.0)
            p999 = np.quantile(err[pen], 0.999) if pen.any() else 0.0
            line = (f"{'capsule' if robot_capsule else 'sphere':8s} {KIND_NAMES[kind]:10s} "
                    f"{pen.mean():6.1%} {sep_max:14.3e} {pen_max:14.3e} {p999:10.3e} "
                    f"{spent:7.2f}")
            if kind == CYLINDER:
                brute = cylinder_reference(ends, radius, pose, dims)
                berr = np.abs(mine - brute)
                bpen = brute < 0
                b_sep, b_pen = berr[~bpen].max(initial=0.0), berr[bpen].max(initial=0.0)
                line += (f"   brute force: sep {b_sep:.3e}, pen {b_pen:.3e} ({bpen.mean():.1%}); "
                         f"coal off by > 1e-9 on {(err > 1e-9).sum()} pairs, brute force "
                         f"agrees there to {berr[err > 1e-9].max(initial=0.0):.1e}")
                sep_max, pen_max = b_sep, b_pen
            worst = max(worst, sep_max, pen_max)
            print(line)
    print(f"largest |eosma − coal| over all pairs: {worst:.3e} m")


if __name__ == "__main__":
    main()
