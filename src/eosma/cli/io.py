"""What every command of the command line shares at its edges: one-line usage errors, option
types with a declared domain, input files read through one reader, output paths checked
before any work, strict JSON, and notes held back until the command is known not to fail.

Bad input raises :class:`InputError`; ``eosma.cli.main`` prints it as one line on stderr and
exits 2."""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import re
import stat
import sys
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

from eosma.checks import Param

MAX_INPUT_BYTES = 256 * 2**20  # a text input file (JSON, CSV, URDF) larger than this is refused
MAX_SEED = 2**128 - 1  # the widest seed eosma reports (a SeedSequence's entropy)


class InputError(Exception):
    """Bad command-line input: reported in one line, exit status 2."""


class UsageError(InputError):
    """An argparse error, its message already prefixed with the command's name."""


# A value, not an option: -1, -.5, -1e-05, -2.5E+3, -inf, -nan (argparse's own pattern takes
# the last four for unknown options, so "--target 0.3 -1e-05 0.5" would fail)
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$",
                              re.IGNORECASE)


class Parser(argparse.ArgumentParser):
    """argparse with a one-line error (no usage block) raised as :class:`UsageError`, so that
    ``main`` returns 2 instead of exiting, and negative numbers in any float notation read as
    values; sub-commands inherit both."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER  # argparse's hook for this test

    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{self.prog}: error: {message} (see {self.prog} --help)")


# ----------------------------------------------------------------- option types
def number(text: str) -> float:
    """``float(text)``, but no underscores: Python's float() reads ``0_3`` as 3.0, a typo for
    0.3 or 0,3 more likely than a digit separator (a ValueError, as float's own)."""
    if "_" in text:
        raise ValueError(f"not a number: {text!r} (no underscores in numbers)")
    return float(text)


def _typed(kind: Callable[[str], int | float], param: Param, name: str,
           domain: str | None = None) -> Callable[[str], Any]:
    def parse(text: str) -> int | float:
        try:
            if "_" in text:
                raise ValueError(text)  # int() and float() take 1_000 and 0_3
            value = kind(text)
        except (ValueError, OverflowError):
            raise argparse.ArgumentTypeError(f"needs {name}, got {text!r}") from None
        try:
            return param.check(value, "value")
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be {domain or param.describe()}, got "
                                             f"{text}") from None

    parse.__name__ = name
    return parse


def integer(low: int, high: int, domain: str | None = None) -> Callable[[str], int]:
    """An argparse type: an integer in [low, high] (a count, a seed); ``domain`` says so in
    words where the numbers are long."""
    return _typed(int, Param(None, low, high, integer=True), "an integer", domain)


def real(low: float = -math.inf, high: float = math.inf, *, low_open: bool | None = None,
         high_open: bool | None = None) -> Callable[[str], float]:
    """An argparse type: a real number in the domain (default: any finite number; NaN and
    inf are refused where they are typed)."""
    param = Param(None, low, high, low_open=low_open, high_open=high_open)
    return _typed(float, param, "a number")


def file_name(text: str) -> str:
    """An argparse type: a path that is not empty (an empty one would mean the current
    folder or no file at all)."""
    if not text.strip() or "\0" in text:
        raise argparse.ArgumentTypeError(f"needs a file or folder name, got {text!r}")
    return text


SEED = integer(0, MAX_SEED, "an integer in [0, 2^128 - 1]")


# ----------------------------------------------------------------- input files
def input_file(path: str | os.PathLike, option: str) -> Path:
    """``path`` names a readable regular file (not a folder, a FIFO or a device, which could
    block or never end)."""
    p = Path(path)
    try:
        info = p.stat()
        if stat.S_ISDIR(info.st_mode):
            raise InputError(f"{option} {path} is a folder; give a file")
        if not stat.S_ISREG(info.st_mode):
            raise InputError(f"{option} {path} is not a regular file")
        with open(p, "rb"):
            pass
    except OSError as exc:
        raise InputError(f"cannot read {option} {path}: {exc.strerror or exc}") from None
    return p


def read_text(path: str | os.PathLike, option: str) -> str:
    """The UTF-8 text of an input file (a byte-order mark dropped), at most
    ``MAX_INPUT_BYTES``."""
    p = input_file(path, option)
    try:
        if p.stat().st_size > MAX_INPUT_BYTES:
            raise InputError(f"{option} {path} is larger than {MAX_INPUT_BYTES >> 20} MiB")
        with open(p, "rb") as fh:
            data = fh.read(MAX_INPUT_BYTES + 1)
    except OSError as exc:
        raise InputError(f"cannot read {option} {path}: {exc.strerror or exc}") from None
    if len(data) > MAX_INPUT_BYTES:
        raise InputError(f"{option} {path} is larger than {MAX_INPUT_BYTES >> 20} MiB")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{option} {path} is not a UTF-8 text file (byte {exc.start} is "
                         f"{data[exc.start]:#04x})") from None


def read_json(path: str | os.PathLike, option: str) -> Any:
    """The JSON value of an input file; every way it can fail is an :class:`InputError`."""
    text = read_text(path, option)
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"{option} {path} is not JSON: {exc.msg} (line {exc.lineno})") \
            from None
    except RecursionError:
        raise InputError(f"{option} {path} nests lists or objects too deeply") from None
    except ValueError:  # an integer literal longer than Python's int conversion limit
        raise InputError(f"{option} {path} holds an integer of more than "
                         f"{sys.get_int_max_str_digits()} digits") from None


def _number(value: Any) -> float:
    """A JSON number as a float (null as NaN, an integer beyond float as ±inf); TypeError for
    anything else (true/false and strings are not numbers)."""
    if value is None:
        return math.nan
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise TypeError(value)
    try:
        return float(value)
    except OverflowError:
        return math.inf if value > 0 else -math.inf


def json_numbers(value: Any, max_depth: int = 2) -> np.ndarray | None:
    """A list of JSON numbers, or a list of such lists of one length (``max_depth`` levels),
    as a float array; None for anything else (a bool, string or object inside, ragged
    lists, deeper nesting)."""
    if not isinstance(value, list) or max_depth < 1:
        return None
    if all(not isinstance(v, list) for v in value):
        try:
            return np.array([_number(v) for v in value], dtype=float)
        except TypeError:
            return None
    if max_depth < 2 or not all(isinstance(v, list) for v in value):
        return None
    rows = [json_numbers(v, max_depth - 1) for v in value]
    arrays = [r for r in rows if r is not None]
    if len(arrays) < len(rows) or len({r.shape for r in arrays}) > 1:
        return None
    return np.array(arrays, dtype=float)


# ----------------------------------------------------------------- outputs
def _can_write_in(folder: Path) -> str | None:
    """None if a file can be made in ``folder`` (tried: a nameless temporary file, so root's
    access rights, read-only mounts and /proc count), else why not."""
    if not os.access(folder, os.W_OK | os.X_OK):
        return "permission denied"
    try:
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        return exc.strerror or type(exc).__name__
    return None


def check_out_file(path: str, option: str, types: Sequence[str]) -> Path:
    """``path`` can be written (its folder exists and is writable) and ends in one of
    ``types``; nothing is written here."""
    out = Path(path)
    if out.suffix.lower() not in types:
        raise InputError(f"{option} {path}: give a file name ending in {' or '.join(types)}")
    if out.is_dir():
        raise InputError(f"{option} {path} is a folder; give a file name")
    folder = out.parent
    if not folder.is_dir():
        what = "is not a folder" if folder.exists() else "does not exist"
        raise InputError(f"{option} {path}: the folder {folder} {what}")
    why = "permission denied" if out.exists() and not os.access(out, os.W_OK) else \
        _can_write_in(folder)
    if why:
        raise InputError(f"{option} {path}: cannot write there ({why})")
    return out


def check_out_dir(path: str, option: str) -> Path:
    """``path`` is a writable folder or can be created as one (nothing is created here)."""
    out = Path(path)
    if out.exists():
        if not out.is_dir():
            raise InputError(f"{option} {path} exists and is not a folder")
        why = _can_write_in(out)
        if why:
            raise InputError(f"{option} {path}: cannot write in this folder ({why})")
        return out
    parent = out.absolute().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise InputError(f"{option} {path}: cannot create it, {parent} is not a folder")
    why = _can_write_in(parent)
    if why:
        raise InputError(f"{option} {path}: cannot create it in {parent} ({why})")
    return out


def plain(value: Any) -> Any:
    """``value`` with NumPy arrays and scalars as Python lists and numbers, and every
    non-finite float as None (JSON has no NaN or infinity)."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, Path):
        return str(value)
    return value


def json_text(data: Any) -> str:
    """Strict JSON (RFC 8259) of ``data``, indented: what every ``--json`` prints."""
    return json.dumps(plain(data), indent=2, allow_nan=False)


# ----------------------------------------------------------------- notes
_NOTES: list[str] = []


def note(text: str) -> None:
    """A ``note:`` for stderr, printed once the command has finished without an input error
    (so a refused command prints its error line alone)."""
    _NOTES.append(text)


def flush_notes(show: bool) -> None:
    """Print the held notes (``show``) or drop them; either way start afresh."""
    if show:
        for text in _NOTES:
            print(f"note: {text}", file=sys.stderr)
    _NOTES.clear()


def text_streams() -> None:
    """Let stdout carry file names typed in any encoding (argv's undecodable bytes come back
    as they were) and stderr never fail on a character."""
    for stream, errors in ((sys.stdout, "surrogateescape"), (sys.stderr, "backslashreplace")):
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None:
            with contextlib.suppress(ValueError, OSError, TypeError):  # a closed or odd stream
                reconfigure(errors=errors)


# ----------------------------------------------------------------- numbers
def distances(points: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """Euclidean distances of ``points`` (..., 3) from ``origin`` without overflow or a
    warning: scaled by the largest component, inf where a coordinate is infinite, NaN where
    one is NaN."""
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        d = np.abs(np.asarray(points, dtype=float) - origin)
        scale = d.max(axis=-1)
        safe = np.where((scale > 0) & np.isfinite(scale), scale, 1.0)
        out = scale * np.sqrt(((d / safe[..., None]) ** 2).sum(axis=-1))
        out = np.where(np.isinf(scale), np.inf, out)
        return np.where(np.isnan(d).any(axis=-1), np.nan, out)
