"""Row files: the targets of ``solve --targets-file`` and the poses of ``path --poses-file``
read from .csv, .json or .npy and brought to m and rad, and the CSV files the commands write."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from eosma.cli.common import LENGTH_UNITS, check_eq26, check_reach, to_rad
from eosma.cli.io import (
    InputError,
    distances,
    input_file,
    json_numbers,
    number,
    read_json,
    read_text,
)
from eosma.kinematics.orientation import EQ26_BOUND

ROW_FILE_TYPES = (".csv", ".json", ".npy")  # --targets-file and --poses-file
ROW_WIDTHS = "3 numbers (x y z), 6 (x y z α β γ) or 16 (a 4×4 matrix, row by row)"


def read_rows_file(path: str, what: str) -> np.ndarray:
    """The rows of a .csv, .json or .npy file, unscaled: (M, 3), (M, 6) or (M, 4, 4)."""
    suffix = Path(path).suffix.lower()
    if suffix not in ROW_FILE_TYPES:
        raise InputError(f"{what} {path}: unknown file type {suffix or '(no suffix)'}; use "
                         f"{', '.join(ROW_FILE_TYPES)}")
    if suffix == ".npy":
        arr = _read_npy_rows(path, what)
    elif suffix == ".json":
        arr = _read_json_rows(path, what)
    else:
        arr = _read_csv_rows(path, what)
    if arr.shape[0] == 0:
        raise InputError(f"{what} {path} holds no rows")
    if arr.ndim == 2 and arr.shape[1] == 16:
        arr = arr.reshape(-1, 4, 4)
    return arr


def _read_csv_rows(path: str, what: str) -> np.ndarray:
    rows: list[list[float]] = []
    first_line = 0
    header_seen = False
    for lineno, line in enumerate(read_text(path, what).split("\n"), 1):
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        if ";" in text and "," not in text:
            raise InputError(f"{what} {path}, line {lineno}: its cells are separated by ';'; "
                             "separate them by commas or spaces (a decimal point, not a comma)")
        cells = [c.strip() for c in text.split(",")] if "," in text else text.split()
        try:
            values = [number(c) for c in cells]
        except ValueError:
            if not rows and not header_seen and not any(map(_is_number, cells)):
                header_seen = True  # a header line: words only (a row with a typo is no header)
                continue
            bad = next(c for c in cells if not _is_number(c))
            raise InputError(f"{what} {path}, line {lineno}: {bad!r} is not a "
                             "number") from None
        if len(values) not in (3, 6, 16):
            raise InputError(f"{what} {path}, line {lineno}: {len(values)} numbers; each "
                             f"row needs {ROW_WIDTHS}")
        if rows and len(values) != len(rows[0]):
            raise InputError(f"{what} {path}, line {lineno}: {len(values)} numbers, but "
                             f"line {first_line} has {len(rows[0])}; all rows need the "
                             "same form")
        if not rows:
            first_line = lineno
        rows.append(values)
    return np.array(rows, dtype=float).reshape(len(rows), len(rows[0]) if rows else 3)


def _is_number(text: str) -> bool:
    try:
        number(text)
    except ValueError:
        return False
    return True


def _read_json_rows(path: str, what: str) -> np.ndarray:
    data = read_json(path, what)
    if not isinstance(data, list):
        raise InputError(f"{what} {path} must hold a list of rows, each {ROW_WIDTHS} or a "
                         "4×4 nested list")
    rows: list[np.ndarray] = []
    for i, row in enumerate(data):
        arr = json_numbers(row)  # null reads as NaN: that row fails alone
        if arr is not None and arr.shape == (16,):
            arr = arr.reshape(4, 4)
        if arr is None or arr.shape not in ((3,), (6,), (4, 4)):
            raise InputError(f"{what} {path}, row {i}: needs {ROW_WIDTHS} or a 4×4 nested "
                             "list of numbers")
        if rows and arr.shape != rows[0].shape:
            raise InputError(f"{what} {path}, row {i}: not of the form of row 0; all rows "
                             "need the same form")
        rows.append(arr)
    return np.array(rows) if rows else np.zeros((0, 3))


def _read_npy_rows(path: str, what: str) -> np.ndarray:
    """The array of a .npy file, its header checked against the file's size first (memory
    mapped, so a header that claims more rows than the file holds allocates nothing)."""
    try:
        arr = np.load(input_file(path, what), mmap_mode="r", allow_pickle=False)
    except (ValueError, EOFError, OSError) as exc:
        reason = "it is empty" if isinstance(exc, EOFError) else str(exc) or type(exc).__name__
        if "mmap length is greater than file size" in reason:  # numpy's words for it
            reason = "its header claims more rows than the file holds (cut short?)"
        raise InputError(f"{what} {path} is not a plain .npy array: {reason}") from None
    if not isinstance(arr, np.ndarray) or arr.dtype.kind not in "iuf":
        raise InputError(f"{what} {path} must hold real numbers")
    if not ((arr.ndim == 2 and arr.shape[1] in (3, 6, 16))
            or (arr.ndim == 3 and arr.shape[1:] == (4, 4))):
        raise InputError(f"{what} {path} has shape {arr.shape}; it needs (M, 3), (M, 6), "
                         "(M, 16) or (M, 4, 4)")
    return np.array(arr, dtype=float)


def scale_rows(arr: np.ndarray, args: argparse.Namespace, chain, what: str) -> np.ndarray:
    """Rows (M, 3), (M, 6) or (M, 4, 4) in --length-unit / --angle-unit → m and rad, with the
    unit-mistake checks of ``--target`` on every finite row (NaN rows fail alone later)."""
    arr = np.array(arr, dtype=float)
    label = (lambda i: f"{what} row {i}") if arr.shape[0] > 1 else (lambda i: what)
    scale = LENGTH_UNITS[args.length_unit]
    if arr.ndim == 3:
        arr[:, :3, 3] *= scale
        positions = arr[:, :3, 3]
    else:
        arr[:, :3] *= scale
        positions = arr[:, :3]
        if arr.shape[1] == 6:
            arr[:, 3:] = to_rad(arr[:, 3:], args.angle_unit)
            with np.errstate(invalid="ignore"):  # NaN and inf rows fail alone, later
                wild = np.flatnonzero(np.any(np.isfinite(arr[:, 3:])
                                             & (np.abs(arr[:, 3:]) > EQ26_BOUND + 1e-12), axis=1))
            if wild.size:
                check_eq26(arr[wild[0], 3:], label(wild[0]), args.angle_unit)
    distance = distances(positions, chain.frames[0, :, 3])
    with np.errstate(invalid="ignore"):  # an inf cell fails its row alone, later
        far = np.flatnonzero(np.isfinite(positions).all(axis=1) & (distance > 10 * chain.reach))
    if far.size:
        try:
            check_reach(positions[far[0]], chain)
        except InputError as exc:
            raise InputError(f"{label(far[0])}: {exc}") from None
    return arr


def write_csv(path: Path, header: Sequence[str], rows) -> None:
    import csv

    try:
        with open(path, "w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(header)
            writer.writerows(rows)
    except OSError as exc:
        raise InputError(f"cannot write {path}: {exc.strerror or exc}") from None


def csv_bool(value) -> str:
    return "true" if value else "false"
