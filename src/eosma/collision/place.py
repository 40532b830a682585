"""Robot shapes placed in the world by FK, in NumPy (the compiled kernels do the same in
:mod:`eosma.collision._kernels`; this is their plain twin for checks and reports)."""

from __future__ import annotations

import numpy as np

from eosma.collision.model import RobotGeometry
from eosma.kinematics._kernels import REVOLUTE
from eosma.kinematics.chain import Chain


def body_frames(chain: Chain, q: np.ndarray) -> np.ndarray:
    """The n + 1 body frames (n + 1, 4, 4) at joint vector ``q``: body 0 is the base frame,
    body i is ``M_0 · J_1 · … · M_{i−1} · J_i``."""
    q = chain.check_q(q, ndim=1)
    out = np.empty((chain.dof + 1, 4, 4))
    out[0] = np.eye(4)
    T = np.eye(4)
    for i in range(chain.dof):
        M = np.eye(4)
        M[:3] = chain.frames[i]
        J = np.eye(4)
        if chain.joint_types[i] == REVOLUTE:
            c, s = np.cos(q[i]), np.sin(q[i])
            J[:2, :2] = [[c, -s], [s, c]]
        else:
            J[2, 3] = q[i]
        T = T @ M @ J
        out[i + 1] = T
    return out


def world_shapes(chain: Chain, geometry: RobotGeometry, q: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The ends ``a``, ``b`` (S, 3) of every robot shape in the world at ``q``."""
    F = body_frames(chain, q)[geometry.body]
    a = np.einsum("sij,sj->si", F[:, :3, :3], geometry.a) + F[:, :3, 3]
    b = np.einsum("sij,sj->si", F[:, :3, :3], geometry.b) + F[:, :3, 3]
    return a, b
