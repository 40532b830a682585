"""Input checks shared by every entry point: a parameter's declared domain (:class:`Param`),
switches (:func:`flag`), real-valued arrays (:func:`real_array`) and rotation matrices
(:func:`is_rotation`). TypeError for a wrong type
(bool, str, complex, object), ValueError for a value outside its domain; each message names
what was checked, the domain and the value given. Nothing here imports the rest of eosma."""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Any

import numpy as np


def _show(value: Any) -> str:
    """A value as the user typed it (``-1.0``, not ``np.float64(-1.0)``)."""
    return repr(value.item() if isinstance(value, np.generic) else value)


def _end(x: float) -> str:
    if math.isinf(x):
        return "∞" if x > 0 else "-∞"
    return f"{x:g}" if isinstance(x, float) and not x.is_integer() else str(int(x))


@dataclass(frozen=True)
class Param:
    """A parameter's default and domain: a real number (or an integer, ``integer=True``) in
    [low, high]. ``low_open`` / ``high_open`` exclude an end; they default to open for an
    infinite end (so a plain domain admits finite numbers only) and closed for a finite one.
    ``note`` says what a special value means (for the parameter table)."""

    default: float | None
    low: float = -math.inf
    high: float = math.inf
    integer: bool = False
    low_open: bool | None = None
    high_open: bool | None = None
    note: str = ""

    def __post_init__(self) -> None:
        if self.low_open is None:
            object.__setattr__(self, "low_open", math.isinf(self.low))
        if self.high_open is None:
            object.__setattr__(self, "high_open", math.isinf(self.high))
        if self.default is not None:
            self.check(self.default, "default")

    @property
    def interval(self) -> str:
        """The domain in interval notation, e.g. ``(0, 1]``."""
        return (f"{'(' if self.low_open else '['}{_end(self.low)}, {_end(self.high)}"
                f"{')' if self.high_open else ']'}")

    def describe(self) -> str:
        """The domain in words: ``0 or 1``, ``an integer in [1, 1000000]``, ``in (0, ∞)``."""
        if self.integer and self.low == 0 and self.high == 1:
            return "0 or 1"
        if self.integer:
            return f"an integer in {self.interval}"
        if math.isinf(self.low) and math.isinf(self.high) and self.low_open and self.high_open:
            return "a finite number"
        return f"in {self.interval}"

    def check(self, value: Any, what: str) -> int | float:
        """``value`` as an int (integer domain) or float; a TypeError unless it is a real
        number, a ValueError naming ``what``, the domain and the value unless it lies in it."""
        if type(value) is float or type(value) is int:  # the common case, without ABC checks
            v = value
        elif isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Real):
            raise TypeError(f"{what} must be a real number, got {_show(value)} "
                            f"({type(value).__name__})")
        else:
            v = float(value) if not isinstance(value, numbers.Integral) else int(value)
        inside = not (isinstance(v, float) and math.isnan(v)) and (
            (v > self.low if self.low_open else v >= self.low)
            and (v < self.high if self.high_open else v <= self.high))
        if inside and self.integer and isinstance(v, float):
            inside = v.is_integer()
        if not inside:
            raise ValueError(f"{what} must be {self.describe()}, got {_show(value)}")
        return int(v) if self.integer else float(v)


def flag(value: Any, what: str) -> bool:
    """``value`` as a bool: True or False (NumPy's too); a TypeError for anything else (a
    string such as ``'no'`` is true to Python, an int is a number, not a switch)."""
    if isinstance(value, bool | np.bool_):
        return bool(value)
    raise TypeError(f"{what} must be True or False, got {_show(value)} ({type(value).__name__})")


def real_array(value: Any, what: str, *, ndim: int | tuple[int, ...] | None = None,
               finite: bool = True) -> np.ndarray:
    """``value`` as a float64 array: a TypeError unless it holds real numbers (ints or floats;
    no bool, complex, str or objects), a ValueError for a wrong number of dimensions or, with
    ``finite``, NaN or inf."""
    try:
        arr = np.asarray(value)
    except ValueError as exc:  # NumPy's "setting an array element with a sequence"
        if "inhomogeneous" not in str(exc):
            raise
        detail = str(exc).split(". ")[-1].rstrip(".")
        raise ValueError(f"{what} is ragged: its rows must all have the same length (NumPy: "
                         f"{detail[:1].lower()}{detail[1:]})") from None
    if arr.dtype.kind not in "iuf":
        raise TypeError(f"{what} must be real numbers, got dtype {arr.dtype}")
    arr = arr.astype(np.float64, copy=False)
    dims = (ndim,) if isinstance(ndim, int) else ndim
    if dims is not None and arr.ndim not in dims:
        raise ValueError(f"{what} must have {' or '.join(map(str, dims))} dimension(s), got "
                         f"shape {arr.shape}")
    if finite and not all_finite(arr):
        raise ValueError(f"{what} contains NaN or inf")
    return arr


def all_finite(arr: np.ndarray) -> bool:
    """Whether every entry of the float array is finite: for a few entries in Python floats
    (0.5 µs for a vector of 3, where ``np.isfinite(arr).all()`` takes about 2)."""
    if arr.size <= 32:
        return all(map(math.isfinite, arr.ravel().tolist()))
    return bool(np.isfinite(arr).all())


def is_rotation(R: np.ndarray, atol: float) -> bool:
    """Whether the 3×3 array R is a rotation: RᵀR close to I entry by entry as
    ``np.allclose(RᵀR, I, atol=atol)`` has it (within atol + 1e-5·|I_jk|), and det R > 0. In
    Python floats: a few µs, where ``np.allclose`` and ``np.linalg.det`` take about 25."""
    (a, b, c), (d, e, f), (g, h, i) = R.tolist()
    cols = ((a, d, g), (b, e, h), (c, f, i))
    for j in range(3):
        for k in range(j, 3):
            dot = cols[j][0] * cols[k][0] + cols[j][1] * cols[k][1] + cols[j][2] * cols[k][2]
            if not abs(dot - (1.0 if j == k else 0.0)) <= atol + (1e-5 if j == k else 0.0):
                return False
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g) > 0
