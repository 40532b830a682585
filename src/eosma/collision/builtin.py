"""Collision models of the built-in robots.

``panda``: example-robot-data's ``panda_collision.urdf`` (franka_description, Apache-2.0): each
link's cylinder with a sphere of its radius at either end is one capsule here, between the two
spheres' centres (13 capsules for the URDF's 39 shapes: the union is the same up to the URDF's
rounded angles, 1.57 for π/2, which tilt a cylinder's axis by 8e-4 rad, under 1e-4 m at its
ends). Fingers held open (0.04 m each). Self pairs: adjacent links skipped, and the
``disable_collisions`` pairs of its ``panda.srdf``. ``tests/collision`` checks both against
copies of the files in ``tests/data``.

``iiwa14``: one capsule per link around pybullet_data's ``kuka_iiwa/model.urdf`` collision
meshes (the URDF of ``tests/data/lbr_iiwa.urdf``), fitted by ``benchmarks/derive_iiwa_capsules.py``
(every vertex inside, the least volume over 403 axes; their inflation, the largest distance
from a capsule's surface to its mesh, is 0.032–0.095 m). Adjacent links skipped, and links 5
and 7, whose capsules touch at q = 0.
"""

from __future__ import annotations

import numpy as np

from eosma.collision.model import RobotGeometry, Shape, build_geometry, transform
from eosma.kinematics.chain import Chain
from eosma.kinematics.robots import get_robot

# link → capsules (end, end, radius) in the link's URDF frame
_PANDA: dict[str, list[tuple[tuple[float, ...], tuple[float, ...], float]]] = {
    "panda_link0": [((-0.06, 0.0, 0.06), (-0.09, 0.0, 0.06), 0.09)],
    "panda_link1": [((0.0, 0.0, -0.05), (0.0, 0.0, -0.333), 0.09)],
    "panda_link2": [((0.0, 0.0, 0.06), (0.0, 0.0, -0.06), 0.09)],
    "panda_link3": [((0.0, 0.0, -0.07), (0.0, 0.0, -0.22), 0.09)],
    "panda_link4": [((0.0, 0.0, 0.06), (0.0, 0.0, -0.06), 0.09)],
    "panda_link5": [((0.0, 0.0, -0.21), (0.0, 0.0, -0.31), 0.09),
                    ((0.0, 0.08, -0.06), (0.0, 0.08, -0.2), 0.055)],
    "panda_link6": [((0.0, 0.0, 0.01), (0.0, 0.0, -0.07), 0.08)],
    "panda_link7": [((0.0, 0.0, 0.08), (0.0, 0.0, -0.06), 0.07),
                    ((0.043535534, 0.043535534, 0.09), (0.036464466, 0.036464466, 0.09),
                     0.045)],
    "panda_hand": [((0.0, -0.075, 0.03), (0.0, 0.075, 0.03), 0.05)],
    "panda_leftfinger": [((0.0, 0.015, 0.015), (0.0, 0.015, 0.045), 0.015)],
    "panda_rightfinger": [((0.0, -0.015, 0.015), (0.0, -0.015, 0.045), 0.015)],
}
PANDA_FINGER_OPENING = 0.04
_PANDA_D = (0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0)  # panda()'s modified-DH d column
_PANDA_OFF = {
    ("panda_hand", "panda_leftfinger"), ("panda_hand", "panda_link3"),
    ("panda_hand", "panda_link4"), ("panda_hand", "panda_link5"),
    ("panda_hand", "panda_link6"), ("panda_hand", "panda_link7"),
    ("panda_hand", "panda_rightfinger"), ("panda_leftfinger", "panda_link3"),
    ("panda_leftfinger", "panda_link4"), ("panda_leftfinger", "panda_link6"),
    ("panda_leftfinger", "panda_link7"), ("panda_leftfinger", "panda_rightfinger"),
    ("panda_link0", "panda_link1"), ("panda_link0", "panda_link2"),
    ("panda_link0", "panda_link3"), ("panda_link0", "panda_link4"),
    ("panda_link1", "panda_link2"), ("panda_link1", "panda_link3"),
    ("panda_link1", "panda_link4"), ("panda_link2", "panda_link3"),
    ("panda_link2", "panda_link4"), ("panda_link3", "panda_link4"),
    ("panda_link3", "panda_link5"), ("panda_link3", "panda_link6"),
    ("panda_link3", "panda_link7"), ("panda_link3", "panda_rightfinger"),
    ("panda_link4", "panda_link5"), ("panda_link4", "panda_link6"),
    ("panda_link4", "panda_link7"), ("panda_link4", "panda_rightfinger"),
    ("panda_link5", "panda_link6"), ("panda_link5", "panda_link7"),
    ("panda_link6", "panda_link7"), ("panda_link6", "panda_rightfinger"),
    ("panda_link7", "panda_rightfinger"),
}


# link → capsules (end, end, radius, inflation) in the link's URDF frame (lbr_iiwa_link_i)
_IIWA = (
    ((-0.014158, 0.000403, 0.051122), (-0.023662, 0.000232, 0.068197), 0.143818, 0.0946),
    ((0.00034, -0.003748, 0.042562), (0.00093, -0.048334, 0.203628), 0.098925, 0.0713),
    ((0.0024, 0.158642, 0.020062), (-0.00243, -6.6e-05, 0.045593), 0.099525, 0.0666),
    ((-0.003295, 0.003508, 0.040494), (0.003377, 0.044368, 0.217609), 0.083437, 0.056),
    ((0.003214, 0.17344, 0.011325), (-0.002114, -0.001644, 0.039489), 0.080638, 0.0711),
    ((-0.001346, -0.001713, 0.026395), (0.000622, 0.068273, 0.192219), 0.075106, 0.0783),
    ((-0.000404, 0.031777, -0.005728), (0.000851, -0.028934, -0.004437), 0.075825, 0.0316),
    ((0.000598, -0.000627, 0.002877), (0.000451, -0.000527, 0.006424), 0.053036, 0.0402),
)
_IIWA_OFF = {("lbr_iiwa_link_5", "lbr_iiwa_link_7")}  # in contact at q = 0 (MoveIt's "Default")
# each URDF link frame in iiwa14()'s body of the same index (measured by the script: z offsets
# and half turns about z)
_IIWA_LINK = ((0.0, 0.0), (0.1575, 0.0), (0.0, np.pi), (0.2045, 0.0), (0.0, 0.0),
              (0.1845, np.pi), (0.0, np.pi), (0.081, 0.0))


def iiwa_geometry() -> RobotGeometry:
    """The iiwa 14's 8 capsules on :func:`~eosma.kinematics.robots.iiwa14`'s bodies."""
    shapes = []
    for k, ((a, b, r, inflation), (z, turn)) in enumerate(zip(_IIWA, _IIWA_LINK, strict=True)):
        T = transform((0.0, 0.0, z), (0.0, 0.0, turn))
        shapes.append(Shape(f"lbr_iiwa_link_{k}", k, _point(T, a), _point(T, b), r, inflation))
    return build_geometry(shapes, 7, disabled=_IIWA_OFF)


def _panda_link_frames() -> dict[str, tuple[int, np.ndarray]]:
    """Each Panda link's body and frame in it, for :func:`~eosma.kinematics.robots.panda`."""
    frames = {"panda_link0": (0, np.eye(4))}
    for i in range(1, 8):
        frames[f"panda_link{i}"] = (i, transform((0.0, 0.0, _PANDA_D[i - 1])))
    hand = transform((0.0, 0.0, 0.107)) @ transform(rpy=(0.0, 0.0, -np.pi / 4))
    frames["panda_hand"] = (7, hand)
    w = PANDA_FINGER_OPENING
    frames["panda_leftfinger"] = (7, hand @ transform((0.0, w, 0.0584)))
    frames["panda_rightfinger"] = (7, hand @ transform((0.0, -w, 0.0584)))
    return frames


def _point(T: np.ndarray, p: tuple[float, ...]) -> tuple[float, float, float]:
    q = T[:3, :3] @ np.asarray(p) + T[:3, 3]
    return (float(q[0]), float(q[1]), float(q[2]))


def panda_geometry() -> RobotGeometry:
    """The Panda's 13 capsules on :func:`~eosma.kinematics.robots.panda`'s bodies."""
    frames = _panda_link_frames()
    shapes = [Shape(link, frames[link][0], _point(frames[link][1], a),
                    _point(frames[link][1], b), r)
              for link, caps in _PANDA.items() for a, b, r in caps]
    return build_geometry(shapes, 7, disabled=_PANDA_OFF)


_BUILTIN = {"panda": panda_geometry, "iiwa14": iiwa_geometry}
_MADE: dict[str, RobotGeometry] = {}


def builtin_geometry(chain: Chain) -> RobotGeometry | None:
    """The collision model of a built-in robot (``chain`` is it when its name and its frames
    are the built-in's), or None."""
    if chain.name not in _BUILTIN:
        return None
    ref = get_robot(chain.name)
    if ref is not chain and not (np.array_equal(ref.frames, chain.frames)
                                 and np.array_equal(ref.joint_types, chain.joint_types)):
        return None
    if chain.name not in _MADE:
        _MADE[chain.name] = _BUILTIN[chain.name]()
    return _MADE[chain.name]
