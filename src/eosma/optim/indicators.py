"""Quality indicators of a Pareto front approximation, through moocore (the library pymoo
wraps too), and the knee point of a front."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def _front(F: np.ndarray) -> np.ndarray:
    F = np.atleast_2d(np.asarray(F, dtype=float))
    if F.ndim != 2 or F.shape[0] == 0:
        raise ValueError("a front needs at least one objective vector (K, M)")
    if not np.all(np.isfinite(F)):
        raise ValueError("front contains NaN or inf")
    return F


def hypervolume(F: np.ndarray, ref: ArrayLike) -> float:
    """Hypervolume (minimisation) dominated by F and bounded by the reference point ``ref``."""
    import moocore

    F = _front(F)
    point = np.asarray(ref, dtype=float).reshape(-1)
    if point.shape[0] != F.shape[1]:
        raise ValueError(f"reference point has {point.shape[0]} values for {F.shape[1]} "
                         "objectives")
    return float(moocore.hypervolume(F, ref=point))


def igd(F: np.ndarray, reference_front: np.ndarray) -> float:
    """Inverted generational distance of F to a known reference front."""
    import moocore

    return float(moocore.igd(_front(F), ref=_front(reference_front)))


def knee_point(F: np.ndarray) -> int:
    """Index of the knee of a front: after scaling each objective to [0, 1], the member farthest
    below the line through the two extreme members (the member itself for fronts of one or two
    points is the one nearest the ideal point)."""
    F = _front(F)
    span = F.max(axis=0) - F.min(axis=0)
    Z = (F - F.min(axis=0)) / np.where(span > 0, span, 1.0)
    if F.shape[0] <= 2 or F.shape[1] != 2:
        return int(np.argmin(np.linalg.norm(Z, axis=1)))
    a = Z[np.argmin(Z[:, 0])]
    b = Z[np.argmin(Z[:, 1])]
    d = b - a
    norm = np.linalg.norm(d)
    if norm == 0:
        return int(np.argmin(np.linalg.norm(Z, axis=1)))
    # signed distance from the chord a→b, positive towards the ideal point
    dist = ((Z[:, 0] - a[0]) * d[1] - (Z[:, 1] - a[1]) * d[0]) / norm
    return int(np.argmax(-dist if (0 - a[0]) * d[1] - (0 - a[1]) * d[0] < 0 else dist))
