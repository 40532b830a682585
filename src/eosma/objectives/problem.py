"""The objective contract: a :class:`Problem` wraps a compiled kind (IK, test function) or a
Python callable, and is what every optimizer of :mod:`eosma.optim` minimises."""

from __future__ import annotations

import itertools
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from eosma.checks import real_array
from eosma.collision.distance import NO_COLLISION
from eosma.kinematics._kernels import ChainArrays
from eosma.objectives import dispatch
from eosma.objectives.ik_kernel import BI_KINDS, SINGLE_KINDS
from eosma.objectives.test_functions import DEFAULT_BOUNDS, TEST_FUNCTIONS

_EMPTY_FRAMES = np.zeros((1, 3, 4))
_EMPTY_INT = np.zeros(0, dtype=np.int64)
_EMPTY_TARGET = np.zeros((3, 4))
_EMPTY = np.zeros(0)
IK_KINDS = frozenset(SINGLE_KINDS + BI_KINDS)
_keys = itertools.count(1)
_lock = threading.Lock()


@dataclass(frozen=True, eq=False)
class Problem:
    """A box-bounded minimisation problem that compiled algorithms evaluate in batches.

    ``kind`` selects a compiled objective (:mod:`eosma.objectives.dispatch`); ``n_obj`` is
    the number of objectives. Use the constructors :meth:`from_callable`,
    :meth:`test_function`, or :func:`eosma.objectives.ik_objective` (from a pose:
    :func:`eosma.ik.ik_problem`).
    """

    kind: int
    lower: np.ndarray
    upper: np.ndarray
    n_obj: int = 1
    frames: np.ndarray = field(default_factory=lambda: _EMPTY_FRAMES)
    joint_types: np.ndarray = field(default_factory=lambda: _EMPTY_INT)
    target: np.ndarray = field(default_factory=lambda: _EMPTY_TARGET)
    params: np.ndarray = field(default_factory=lambda: _EMPTY)
    vec: np.ndarray = field(default_factory=lambda: _EMPTY)
    callback: Callable[[np.ndarray], np.ndarray] | None = None
    name: str = ""
    # goals: a Clearance's shapes and obstacles (CollisionArrays); None: none
    collision: Any = None

    def __post_init__(self) -> None:
        lower = real_array(self.lower, "lower bounds", finite=False).reshape(-1)
        upper = real_array(self.upper, "upper bounds", finite=False).reshape(-1)
        check_bounds(lower, upper)
        # One array layout for every problem (C order, read-only, fixed ranks), so numba
        # compiles each kernel once for all IK kinds and once for all the others (the two
        # record layouts of eosma.objectives.dispatch).
        arrays = {"lower": (lower, np.float64, 1), "upper": (upper, np.float64, 1),
                  "frames": (self.frames, np.float64, 3),
                  "joint_types": (self.joint_types, np.int64, 1),
                  "target": (self.target, np.float64, 2), "params": (self.params, np.float64, 1),
                  "vec": (self.vec, np.float64, 1)}
        for attr, (value, dtype, ndim) in arrays.items():
            arr = np.array(value, dtype=dtype, order="C", copy=True)
            if arr.ndim != ndim:
                raise ValueError(f"problem field {attr} must have {ndim} dimensions")
            arr.setflags(write=False)
            object.__setattr__(self, attr, arr)
        if self.kind == dispatch.PYTHON and self.callback is None:
            raise ValueError("a Python problem needs a callback")

    @property
    def dim(self) -> int:
        return int(self.lower.shape[0])

    @classmethod
    def from_callable(cls, func: Callable[[np.ndarray], np.ndarray], lower, upper, *,
                      n_obj: int = 1, name: str = "") -> Problem:
        """A problem from a batch objective ``func(X: (P, D)) -> (P,)`` or ``(P, n_obj)``."""
        if not callable(func):
            raise TypeError("objective must be callable")
        return cls(kind=dispatch.PYTHON, lower=lower, upper=upper, n_obj=n_obj,
                   callback=func, name=name or getattr(func, "__name__", "python"))

    @classmethod
    def goals(cls, chain, goals, *, name: str = "") -> Problem:
        """The metaheuristics' objective of ``goals`` (:mod:`eosma.objectives.goals`) for
        ``chain`` over its joint box: Σ weight × error of the constraints plus Σ weight ×
        cost (:func:`~eosma.objectives.goals.table.goal_fitness`)."""
        from eosma.objectives.goals import check_goals, goal_table
        from eosma.objectives.goals.clearance import collision_arrays

        listed = check_goals(goals)
        return cls(kind=dispatch.IK_GOALS, lower=chain.lower, upper=chain.upper,
                   frames=chain.frames, joint_types=chain.joint_types,
                   target=goal_table(listed, chain.lower, chain.upper),
                   name=name or f"{chain.name}:goals",
                   collision=collision_arrays(chain, listed))

    @classmethod
    def test_function(cls, name: str, dim: int, *, bound: float | None = None,
                      shift: np.ndarray | None = None) -> Problem:
        """A classic benchmark (sphere, rastrigin, …) on [−bound, bound]^dim, optionally shifted."""
        try:
            kind = TEST_FUNCTIONS[name]
        except KeyError:
            raise ValueError(f"unknown test function {name!r}; choose from "
                             f"{', '.join(TEST_FUNCTIONS)}") from None
        b = DEFAULT_BOUNDS[name] if bound is None else float(bound)
        vec = _EMPTY if shift is None else np.asarray(shift, dtype=np.float64).reshape(dim)
        return cls(kind=kind, lower=np.full(dim, -b), upper=np.full(dim, b), vec=vec, name=name)

    def as_tuple(self, key: int = 0) -> tuple:
        """The numba-typed record that compiled algorithms receive (its two layouts:
        :mod:`eosma.objectives.dispatch`); ``key`` names a Python callback."""
        if self.kind in IK_KINDS:
            return (np.int64(self.kind), np.int64(self.n_obj),
                    ChainArrays(self.frames, self.joint_types), self.target, self.params,
                    self.vec)
        if self.kind == dispatch.IK_GOALS:
            return (np.int64(self.kind), np.int64(self.n_obj),
                    ChainArrays(self.frames, self.joint_types), self.target, self.lower,
                    self.upper, NO_COLLISION if self.collision is None else self.collision)
        return np.int64(self.kind), np.int64(self.n_obj), self.vec, np.int64(key)

    def bind(self) -> _Bound:
        """Context manager yielding the compiled record; registers a Python callback if any."""
        return _Bound(self)

    def __call__(self, X: np.ndarray) -> np.ndarray:
        """Evaluate points X (D,) or (P, D) from Python (for checks and reporting)."""
        X = np.ascontiguousarray(np.atleast_2d(np.asarray(X, dtype=float)))
        if X.shape[1] != self.dim:
            raise ValueError(f"expected points with {self.dim} coordinates, got {X.shape[1]}")
        with self.bind() as rec:
            if self.n_obj == 1:
                f = np.empty(X.shape[0])
                dispatch.evaluate(rec, X, f)
                return f
            F = np.empty((X.shape[0], self.n_obj))
            dispatch.evaluate_multi(rec, X, F)
            return F


class _Bound:
    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        self.key = 0

    def __enter__(self) -> tuple:
        if self.problem.callback is not None:
            with _lock:
                self.key = next(_keys)
                dispatch._CALLBACKS[self.key] = self.problem.callback
        return self.problem.as_tuple(self.key)

    def __exit__(self, *exc) -> None:
        if self.key:
            with _lock:
                dispatch._CALLBACKS.pop(self.key, None)


def check_bounds(lower: np.ndarray, upper: np.ndarray) -> None:
    """Raise a clear ValueError for mismatched, non-finite or inverted bounds, or bounds whose
    span overflows."""
    if lower.shape != upper.shape or lower.ndim != 1 or lower.size == 0:
        raise ValueError(f"lower and upper bounds must be non-empty vectors of one length, got "
                         f"{lower.shape} and {upper.shape}")
    if not (np.all(np.isfinite(lower)) and np.all(np.isfinite(upper))):
        raise ValueError("bounds must be finite numbers (no NaN or inf)")
    bad = np.flatnonzero(lower > upper)
    if bad.size:
        j = int(bad[0])
        raise ValueError(f"bound {j}: lower {lower[j]} is above upper {upper[j]}")
    with np.errstate(over="ignore"):
        wide = np.flatnonzero(~np.isfinite(upper - lower))
    if wide.size:
        j = int(wide[0])
        raise ValueError(f"bound {j}: the span upper − lower of [{lower[j]:g}, {upper[j]:g}] is "
                         f"not a finite number; bounds must be less than {np.finfo(float).max:.3g}"
                         f" apart")

