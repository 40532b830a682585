"""``eosma path --poses-file``: pose files with quaternions and time stamps, besides the row
files of ``solve --targets-file`` (:mod:`eosma.cli.rows`).

* **CSV** with a header that names the columns: ``x, y, z`` and the quaternion ``qx, qy, qz,
  qw`` in any order (``t, x, y, z, qx, qy, qz, qw`` as STAMPEDE writes them, or ``x, y, z, qw,
  qx, qy, qz``), an optional time column ``t`` (or ``time``, s). Without such a header: rows of
  3, 6 or 16 numbers, as for ``--targets-file``.
* **JSON**: a list of objects with those keys, or a list of rows as for ``--targets-file``.
* **.npy**: (M, 3), (M, 6), (M, 16) or (M, 4, 4) as for ``--targets-file``; (M, 7) is ``x y z
  qx qy qz qw`` and (M, 8) ``t x y z qx qy qz qw`` (SciPy's scalar-last order).

Quaternions must be unit (within 1e-3; normalised). Time stamps must rise evenly: their step is
the path's ``dt`` unless ``--dt`` is given. ``--relative``: the poses are relative to the first
one, and the path starts at the tool pose of ``--q0`` (pose k = FK(q0)·T₀⁻¹·T_k).
"""

from __future__ import annotations

import numpy as np

from eosma.cli.io import InputError, read_json, read_text
from eosma.cli.rows import _read_npy_rows, read_rows_file

QUAT = ("qx", "qy", "qz", "qw")
NAMES = ("x", "y", "z", *QUAT)
UNIT_QUAT_TOL = 1e-3


def _matrices(values: np.ndarray, what: str, start: int = 0) -> np.ndarray:
    """(M, 7) rows x y z qx qy qz qw → (M, 4, 4); a row whose quaternion is not unit is an
    InputError naming it (``start``: the first row's number)."""
    from scipy.spatial.transform import Rotation

    q = values[:, 3:7]
    norm = np.linalg.norm(q, axis=1)
    with np.errstate(invalid="ignore"):
        bad = np.flatnonzero(~(np.abs(norm - 1.0) <= UNIT_QUAT_TOL))
    if bad.size:
        i = int(bad[0])
        raise InputError(f"{what}, row {i + start}: quaternion (qx qy qz qw) {q[i].tolist()} "
                         f"has norm {norm[i]:.6g}, not 1")
    T = np.tile(np.eye(4), (values.shape[0], 1, 1))
    T[:, :3, :3] = Rotation.from_quat(q / norm[:, None]).as_matrix()
    T[:, :3, 3] = values[:, :3]
    return T


def _header_columns(cells: list[str]) -> dict[str, int] | None:
    """Column index of each name when a header names x y z qx qy qz qw (and maybe t)."""
    names = [c.strip().lower() for c in cells]
    if not set(NAMES) <= set(names):
        return None
    cols = {n: names.index(n) for n in NAMES}
    for t in ("t", "time"):
        if t in names:
            cols["t"] = names.index(t)
    return cols


def _read_csv(path: str, what: str) -> tuple[np.ndarray, np.ndarray | None] | None:
    """Quaternion rows of a CSV whose header names them; None for a plain row file."""
    lines = [(i, ln.strip()) for i, ln in enumerate(read_text(path, what).split("\n"), 1)]
    lines = [(i, ln) for i, ln in lines if ln and not ln.startswith("#")]
    if not lines:
        return None
    split = (lambda s: [c.strip() for c in s.split(",")]) if "," in lines[0][1] else str.split
    cols = _header_columns(split(lines[0][1]))
    if cols is None:
        if ";" in lines[0][1] and "," not in lines[0][1]:
            raise InputError(f"{what} {path}: cells separated by ';'; use ',' or spaces")
        return None
    width = len(split(lines[0][1]))
    rows = []
    for lineno, text in lines[1:]:
        cells = split(text)
        if len(cells) != width:
            raise InputError(f"{what} {path}, line {lineno}: {len(cells)} cells, the header "
                             f"has {width}")
        try:
            rows.append([_float(c) for c in cells])
        except ValueError:
            bad = next(c for c in cells if not _number(c))
            raise InputError(f"{what} {path}, line {lineno}: {bad!r} is not a number") from None
    if not rows:
        raise InputError(f"{what} {path} holds a header and no rows")
    arr = np.array(rows)
    values = arr[:, [cols[n] for n in NAMES]]
    return values, arr[:, cols["t"]] if "t" in cols else None


def _float(text: str) -> float:
    """float(), without Python's underscores ('0_3' is no number in a pose file)."""
    if "_" in text:
        raise ValueError(text)
    return float(text)


def _number(text: str) -> bool:
    try:
        _float(text)
    except ValueError:
        return False
    return True


def _read_json(path: str, what: str) -> tuple[np.ndarray, np.ndarray | None] | None:
    data = read_json(path, what)
    if not (isinstance(data, list) and data and all(isinstance(r, dict) for r in data)):
        return None
    keys = set(NAMES)
    values, times = [], []
    for i, row in enumerate(data):
        missing = sorted(keys - set(row))
        if missing:
            raise InputError(f"{what} {path}, row {i}: no {', '.join(missing)} (each object "
                             "needs x y z qx qy qz qw, and t optional)")
        try:
            values.append([float(row[k]) for k in NAMES])
            times.append(float(row["t"]) if "t" in row else np.nan)
        except (TypeError, ValueError):
            raise InputError(f"{what} {path}, row {i}: x y z qx qy qz qw (and t) must be "
                             "numbers") from None
    t = np.array(times)
    return np.array(values), None if np.isnan(t).all() else t


def read_pose_file(path: str, what: str) -> tuple[np.ndarray, float | None]:
    """The poses of a path file (module text), unscaled, and the step of its time stamps (None
    without them)."""
    suffix = path.lower().rsplit(".", 1)[-1] if "." in path else ""
    found: tuple[np.ndarray, np.ndarray | None] | None = None
    if suffix == "csv":
        found = _read_csv(path, what)
    elif suffix == "json":
        found = _read_json(path, what)
    elif suffix == "npy":
        arr = _read_npy_rows_any(path, what)
        if arr.ndim == 2 and arr.shape[1] in (7, 8):
            found = (arr[:, -7:], arr[:, 0] if arr.shape[1] == 8 else None)
    if found is None:
        return read_rows_file(path, what), None
    values, t = found
    if not np.isfinite(values).all():
        i = int(np.flatnonzero(~np.isfinite(values).all(axis=1))[0])
        raise InputError(f"{what} {path}, row {i}: NaN or inf")
    return _matrices(values, f"{what} {path}"), _time_step(t, f"{what} {path}")


def _read_npy_rows_any(path: str, what: str) -> np.ndarray:
    """A .npy's rows, (M, 7) and (M, 8) allowed besides the row-file shapes."""
    try:
        return _read_npy_rows(path, what)
    except InputError as exc:
        try:
            arr = np.load(path, mmap_mode="r", allow_pickle=False)
        except (ValueError, EOFError, OSError):
            raise exc from None
        if isinstance(arr, np.ndarray) and arr.ndim == 2 and arr.shape[1] in (7, 8) \
                and arr.dtype.kind in "iuf":
            return np.array(arr, dtype=float)
        raise InputError(f"{exc}, (M, 7) x y z qx qy qz qw or (M, 8) t x y z qx qy qz "
                         "qw") from None


def _time_step(t: np.ndarray | None, where: str) -> float | None:
    if t is None or t.size < 2:
        return None
    d = np.diff(t)
    if not np.isfinite(t).all() or not (d > 0).all():
        raise InputError(f"{where}: the time stamps must be finite and rise")
    if np.abs(d - d.mean()).max() > 1e-6 * max(abs(d.mean()), 1e-12) + 1e-9:
        raise InputError(f"{where}: the time stamps are not evenly spaced (steps from "
                         f"{d.min():.6g} to {d.max():.6g} s); resample them or give --dt")
    return float(d.mean())


def relative_to(T: np.ndarray, start: np.ndarray) -> np.ndarray:
    """Poses (M, 4, 4) relative to their first, placed at ``start`` (4×4):
    start · T₀⁻¹ · T_k."""
    inv = np.linalg.inv(T[0])
    return np.einsum("ij,jk,mkl->mil", start, inv, T)
