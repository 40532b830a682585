"""Time eosma's compiled signed distances: ns per pair, medians of repeats.

1. Each pair kind alone: ``pair_distances`` over 4,096 random pairs (robot sphere or capsule
   against each obstacle kind; about a fifth penetrate, as in check_distances_coal.py), few
   enough to stay in cache (100,000 pairs, 21 MB, measured the memory more than the kernel).
2. A whole robot: the built-in Panda's 13 capsules against cuRobo's ``collision_test`` and
   ``collision_primitives_3d`` worlds and its 28 self pairs, at 10,000 random joint vectors in
   one compiled call (FK of the bodies included), and with gradients one q per call.

    NUMBA_NUM_THREADS=1 PYTHONPATH=src python benchmarks/bench_distances.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

import eosma
from eosma.collision import CollisionModel, Scene
from eosma.collision._kernels import pair_distances, scene_distances, scene_distances_batch
from eosma.collision.scene import KIND_NAMES

DATA = Path(__file__).resolve().parents[1] / "tests" / "data" / "curobo"
REPEATS = 7


def _median_ns(fn, count: int, calls: int = 1) -> float:
    """Median over REPEATS samples of ``calls`` calls, per item (``count`` items a call)."""
    fn()  # compile / warm
    times = []
    for _ in range(REPEATS):
        t0 = time.perf_counter_ns()
        for _ in range(calls):
            fn()
        times.append(time.perf_counter_ns() - t0)
    return float(np.median(times)) / (count * calls)


def per_kind(n: int = 4096) -> None:
    rng = np.random.default_rng(0)
    print(f"pair_distances, {n} random pairs per kind, 50 calls, median of {REPEATS} "
          "(ns/pair: all / "
          "apart / penetrating; the core of a sphere or capsule obstacle is a point or a "
          "segment, so 'apart' there means the cores):")
    for capsule in (False, True):
        row = []
        for kind in range(5):
            R = Rotation.random(n, random_state=rng).as_matrix()
            pose = np.ascontiguousarray(np.concatenate(
                [R, rng.normal(scale=0.05, size=(n, 3, 1))], axis=2))
            dims = np.zeros((n, 3))
            dims[:, 0] = rng.uniform(0.01, 0.2, n)
            dims[:, 1] = rng.uniform(0.01, 0.3, n)
            dims[:, 2] = rng.uniform(0.01, 0.3, n)
            c = pose[:, :, 3] + rng.normal(scale=0.25, size=(n, 3))
            axis = rng.normal(size=(n, 3)) * 0.15 * capsule
            ends = np.ascontiguousarray(np.hstack([c - axis, c + axis]))
            kinds = np.full(n, kind, dtype=np.int64)
            out = np.empty((n, 5))
            pair_distances(kinds, ends, pose, dims, out)
            cells = []
            for part in (np.ones(n, dtype=bool), out[:, 0] > 0, out[:, 0] <= 0):
                m = int(part.sum())
                if m == 0:
                    cells.append("-")
                    continue
                args = (np.ascontiguousarray(kinds[part]), np.ascontiguousarray(ends[part]),
                        np.ascontiguousarray(pose[part]), np.ascontiguousarray(dims[part]),
                        np.empty((m, 5)))
                cells.append(f"{_median_ns(lambda a=args: pair_distances(*a), m, 50):.0f}")
            row.append(f"{KIND_NAMES[kind]} {'/'.join(cells)}")
        print(f"  robot {'capsule' if capsule else 'sphere ':7s}: " + ", ".join(row))


def whole_robot(m: int = 10_000) -> None:
    chain = eosma.get_robot("panda")
    scene = Scene.from_yaml(DATA / "collision_test.yml")
    prim = Scene.from_yaml(DATA / "collision_primitives_3d.yml")
    for name in prim.names:
        i = prim.names.index(name)
        k = prim.kind_of(i)
        if k == "box":
            continue
        if k == "sphere":
            scene.add_sphere(name, prim.arrays().pose[i, :, 3], prim.arrays().dims[i, 0])
    scene.add_cylinder("post", 0.05, 0.6, [0.3, 0.4, 0.3, 1, 0, 0, 0])
    scene.add_capsule("bar", 0.03, [0.5, -0.4, 0.6], [0.5, 0.4, 0.6])
    scene.add_halfspace("wall", (-1, 0, 0), (0.9, 0, 0))
    model = CollisionModel(chain, scene)
    Q = np.ascontiguousarray(chain.random_q(np.random.default_rng(1), m))
    D = np.empty((m, model.n_pairs))
    args = (chain.frames, chain.joint_types, Q, model.geometry.body, model.ends,
            model.geometry.radius, model.checked, model.pairs_self, model.kind, model.pose,
            model.dims, D)
    ns = _median_ns(lambda: scene_distances_batch(*args), m)
    print(f"Panda ({model.geometry.n_shapes} capsules) × {len(scene)} obstacles "
          f"({scene!r}) + {len(model.pairs_self)} self pairs = {model.n_pairs} pairs:")
    print(f"  distances of {m} joint vectors in one call: {ns / 1e3:.2f} µs per q, "
          f"{ns / model.n_pairs:.1f} ns per pair (FK included)")
    G = np.empty((model.n_pairs, chain.dof))
    d = np.empty(model.n_pairs)
    q = np.ascontiguousarray(Q[0])

    def with_grad() -> None:
        for row in Q[:2000]:
            scene_distances(chain.frames, chain.joint_types, row, model.geometry.body,
                            model.ends, model.geometry.radius, model.checked,
                            model.pairs_self, model.kind, model.pose, model.dims, d, G, True)

    ns_g = _median_ns(with_grad, 2000)
    print(f"  with gradients, one q per call from Python: {ns_g / 1e3:.2f} µs per q "
          f"({ns_g / model.n_pairs:.1f} ns per pair, a Python call's overhead included)")
    ns_py = _median_ns(lambda: model.distances(q, gradient=True), 1)
    print(f"  CollisionModel.distances(q, gradient=True): {ns_py / 1e3:.1f} µs per call")


if __name__ == "__main__":
    print(f"python {sys.version.split()[0]}, numpy {np.__version__}")
    per_kind()
    whole_robot()
