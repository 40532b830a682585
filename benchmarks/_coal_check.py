"""Clearance of a joint vector by coal (hpp-fcl's successor) on eosma's primitives: the robot's
spheres and capsules placed by a NumPy FK (:func:`eosma.collision.place.world_shapes`), the
scene's obstacles as coal shapes, the same pairs as a :class:`~eosma.collision.CollisionModel`
(for benchmarks, apart from eosma's compiled distances)."""

from __future__ import annotations

import numpy as np

from eosma.collision.place import world_shapes
from eosma.collision.scene import BOX, CAPSULE, CYLINDER, HALFSPACE, SPHERE
from eosma.collision.scene_values import segment_frame


class CoalClearance:
    """``min_distance(q)``: the smallest signed distance over a model's pairs, by coal."""

    def __init__(self, model) -> None:
        import coal

        self.coal, self.model = coal, model
        self.obstacles = []
        for k, pose, dims in zip(model.kind, model.pose, model.dims, strict=True):
            R, t = pose[:, :3], pose[:, 3]
            if k == SPHERE:
                shape = coal.Sphere(dims[0])
            elif k == CAPSULE:
                shape = coal.Capsule(dims[0], 2.0 * dims[1])
            elif k == BOX:
                shape = coal.Box(*(2.0 * dims))
            elif k == CYLINDER:
                shape = coal.Cylinder(dims[0], 2.0 * dims[1])
            else:
                assert k == HALFSPACE
                shape = coal.Halfspace(R[:, 2], float(R[:, 2] @ t))
                R, t = np.eye(3), np.zeros(3)
            self.obstacles.append((shape, coal.Transform3s(R, t)))

    def _robot(self, q):
        geo = self.model.geometry
        a, b = world_shapes(self.model.chain, geo, q)
        out = []
        for s in range(geo.n_shapes):
            R, c, half = segment_frame(a[s], b[s])
            shape = (self.coal.Sphere(geo.radius[s]) if half == 0.0
                     else self.coal.Capsule(geo.radius[s], 2.0 * half))
            out.append((shape, self.coal.Transform3s(R, c)))
        return out

    def _distance(self, one, two) -> float:
        req, res = self.coal.DistanceRequest(), self.coal.DistanceResult()
        req.enable_signed_distance = True
        return float(self.coal.distance(one[0], one[1], two[0], two[1], req, res))

    def min_distance(self, q) -> float:
        robot = self._robot(np.asarray(q, dtype=float))
        d = [self._distance(robot[s], obstacle) for s in self.model.checked
             for obstacle in self.obstacles]
        d += [self._distance(robot[i], robot[j]) for i, j in self.model.pairs_self]
        return min(d, default=float("inf"))
