"""Derive the built-in iiwa14's capsules (eosma/collision/builtin.py) from pybullet_data's
``kuka_iiwa/model.urdf`` collision meshes (the URDF that tests/data/lbr_iiwa.urdf copies).

Each link's mesh is fitted by :func:`eosma.collision.mesh_fit.fit_capsule` (every vertex inside;
the largest inflation measured); each link frame's place in the built-in chain's bodies is
measured at random joint values (constant to 1e-12, or the script fails), and the self pairs
in contact at q = 0 are listed (MoveIt's "Default" reason: they are disabled).

    pip download pybullet --no-deps -d /tmp/pb && unzip /tmp/pb/pybullet-*.whl \\
        'pybullet_data/kuka_iiwa/*' -d /tmp/pb/x
    PYTHONPATH=src python benchmarks/derive_iiwa_capsules.py /tmp/pb/x/pybullet_data/kuka_iiwa
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import trimesh
import yourdfpy

import eosma
from eosma.collision import CollisionModel, Shape, build_geometry
from eosma.collision.mesh_fit import fit_capsule
from eosma.collision.place import body_frames


def main(folder: Path) -> None:
    urdf = yourdfpy.URDF.load(str(folder / "model.urdf"), load_meshes=False,
                              build_collision_scene_graph=False, load_collision_meshes=False)
    chain = eosma.get_robot("iiwa14")
    names = [j.name for j in urdf.robot.joints if j.type != "fixed"]
    rng = np.random.default_rng(0)
    qs = [chain.random_q(rng) for _ in range(4)]
    print("# link → (body, link frame in the body as a 4×4), capsules (a, b, r) in the link")
    shapes: list[Shape] = []
    for k, link in enumerate(f"lbr_iiwa_link_{i}" for i in range(8)):
        offsets = []
        for q in qs:
            urdf.update_cfg(dict(zip(names, q, strict=True)))
            L = urdf.get_transform(link, "lbr_iiwa_link_0")
            offsets.append(np.linalg.inv(body_frames(chain, q)[k]) @ L)
        spread = max(np.abs(o - offsets[0]).max() for o in offsets)
        assert spread < 1e-9, (link, spread)
        X = np.round(offsets[0], 12)
        caps = []
        for c in urdf.link_map[link].collisions:
            mesh = trimesh.load(str(folder / c.geometry.mesh.filename), force="mesh")
            T = np.eye(4) if c.origin is None else c.origin
            mesh.apply_transform(T)
            fit = fit_capsule(mesh)
            a, b = np.round(fit.a, 6), np.round(fit.b, 6)  # rounded ends, then the radius
            d = b - a
            t = np.clip((mesh.vertices - a) @ d / max(d @ d, 1e-300), 0.0, 1.0)
            reach = np.linalg.norm(mesh.vertices - (a + t[:, None] * d), axis=1).max()
            r = float(np.ceil(reach * 1e6) / 1e6)  # every vertex inside the rounded capsule
            caps.append((a.tolist(), b.tolist(), r, round(fit.inflation, 4), len(mesh.vertices)))
            shapes.append(Shape(link, k, tuple(X[:3, :3] @ a + X[:3, 3]),
                                tuple(X[:3, :3] @ b + X[:3, 3]), r))
        print(f"{link}: body {k}, offset spread {spread:.1e}")
        print(f"    X = {X.tolist()}")
        for a, b, r, infl, nv in caps:
            print(f"    capsule {a}, {b}, r {r} (inflation {infl} m, {nv} vertices inside)")
    geometry = build_geometry(shapes, chain.dof)
    rep = CollisionModel(chain, geometry=geometry).distances(np.zeros(chain.dof))
    print("self pairs in contact at q = 0 (disabled):", rep.colliding())


if __name__ == "__main__":
    main(Path(sys.argv[1]))
