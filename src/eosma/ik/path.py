"""Cartesian paths: a straight line between two poses, position interpolated linearly and
rotation by spherical linear interpolation (SciPy's ``Slerp``)."""

from __future__ import annotations

import numpy as np

from eosma.ik.target import as_target

MAX_STEPS = 10**6  # poses of a straight line


def straight_line(start, end, steps: int) -> np.ndarray:
    """``steps`` poses (steps, 4, 4) from ``start`` to ``end`` (each a 4×4 matrix or 6 numbers:
    position + Eq. 26 angles), both included, at equal arc-length fractions."""
    from scipy.spatial.transform import Rotation, Slerp

    if isinstance(steps, bool) or not isinstance(steps, int | np.integer) or not 2 <= steps \
            <= MAX_STEPS:
        raise ValueError(f"steps must be an integer in [2, {MAX_STEPS}] (a million poses are "
                         f"128 MB of matrices and about 10 s of solve_path), got {steps!r}")
    a, b = as_target(start), as_target(end)
    if a.rotation is None or b.rotation is None:  # not has_orientation
        raise ValueError("a straight-line path needs two full poses (4×4 matrices or 6 numbers)")
    s = np.linspace(0.0, 1.0, int(steps))
    out = np.zeros((int(steps), 4, 4))
    out[:, 3, 3] = 1.0
    out[:, :3, 3] = (1.0 - s)[:, None] * a.position + s[:, None] * b.position
    slerp = Slerp([0.0, 1.0], Rotation.from_matrix(np.stack([a.rotation, b.rotation])))
    out[:, :3, :3] = slerp(s).as_matrix()
    out[0, :3, :3], out[-1, :3, :3] = a.rotation, b.rotation
    return out
