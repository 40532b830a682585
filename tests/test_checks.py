"""eosma.checks' Python-float shortcuts against the NumPy tests they replace: is_rotation
(np.allclose of RᵀR and I, det > 0) on random rotations, rotations with noise round both
tolerances, reflections and permutations; all_finite (np.isfinite(...).all())."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from eosma.checks import all_finite, is_rotation


def test_is_rotation_agrees_with_allclose_and_det():
    rng = np.random.default_rng(2026)
    seen = {True: 0, False: 0}
    for _ in range(3000):
        R = Rotation.random(random_state=rng).as_matrix()
        noise = rng.choice([1e-10, 1e-7, 3e-6, 1e-5, 3e-5, 1e-3])
        for M in (R, R + rng.normal(scale=noise, size=(3, 3)), -R, R[:, [1, 0, 2]], 2 * R):
            for atol in (1e-5, 1e-9):
                expected = bool(np.allclose(M.T @ M, np.eye(3), atol=atol)
                                and np.linalg.det(M) > 0)
                assert is_rotation(M, atol) == expected, (M, atol)
                seen[expected] += 1
    assert min(seen.values()) > 1000  # both answers were tested, often


def test_is_rotation_refuses_nan():
    R = np.eye(3)
    R[1, 2] = np.nan
    assert not is_rotation(R, 1e-5)


def test_all_finite_agrees_with_numpy_on_short_and_long_arrays():
    """The Python-float path (≤ 32 entries) and NumPy's (longer) give np.isfinite(...).all()
    for NaN, ±inf and huge finite values anywhere in arrays of any shape."""
    rng = np.random.default_rng(7)
    for size in (1, 3, 9, 32, 33, 200):
        for _ in range(50):
            a = rng.normal(size=size) * 10.0 ** rng.integers(-300, 300, size=size)
            if rng.random() < 0.7:
                a[rng.integers(size)] = rng.choice([np.nan, np.inf, -np.inf])
            for shaped in (a, a.reshape(1, -1), a[::-1]):
                assert all_finite(shaped) == bool(np.isfinite(shaped).all())
