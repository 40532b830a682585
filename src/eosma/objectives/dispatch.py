"""Compiled objective dispatch: every algorithm evaluates a problem through this module.

A problem is a plain tuple that numba can type and cache (see :class:`~eosma.objectives.Problem`),
in one of two layouts::

    (kind, n_obj, chain, target, params, ref)   # IK_RECORD: an IK kind of ik_kernel
    (kind, n_obj, chain, table, lower, upper, collision)  # GOAL_RECORD: goals
    (kind, n_obj, shift, key)                   # a test function, or PYTHON with its key

with ``chain`` one :class:`~eosma.kinematics._kernels.ChainArrays` record (frames, joint
types) and ``collision`` one :class:`~eosma.collision.distance.CollisionArrays` (a Clearance
goal's shapes and obstacles; empty without one).

Algorithms call :func:`evaluate` (single objective) or :func:`evaluate_multi` on a whole
population at once. Numba cannot cache a kernel that receives a function as an argument, so
the objective is chosen by ``kind`` inside one compiled dispatcher instead; Python callables go
through an object-mode callback (a few µs per population, nothing per individual).

The layouts have different lengths, and numba prunes a branch on ``len(problem)`` before it
types the function: a kernel compiled for an IK problem compiles neither the test functions,
the goals nor the object-mode callback (about 2 s of a first EOSMA compile, issue 11), and one
compiled for the others compiles no kinematics.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit, objmode
from eosma.checks import real_array
from eosma.objectives.goals.table import goal_fitness
from eosma.objectives.ik_kernel import ik_batch
from eosma.objectives.test_functions import test_function_value

PYTHON = 0  # a Python callable, through an object-mode callback
IK_RECORD = 6  # the length of an IK problem's record; the others have 4
GOAL_RECORD = 7  # the length of a goal problem's record
IK_GOALS = 7  # the kind of a goal problem

_CALLBACKS: dict[int, object] = {}


def _python_objective(key: int, X: np.ndarray, F: np.ndarray) -> None:
    """Run the registered Python objective ``key`` on X; NaN becomes +inf (never selected).
    Anything but real numbers (strings, None, complex, bool, objects) is a TypeError."""
    values = real_array(_CALLBACKS[key](X.copy()), "the objective's values", finite=False)
    if values.size != F.size:
        raise ValueError(f"objective returned {values.size} values for {X.shape[0]} points; "
                         f"expected shape {F.shape}")
    values = values.reshape(F.shape)
    F[...] = np.where(np.isnan(values), np.inf, values)


@njit(cache=True, error_model="numpy")
def evaluate(problem, X, f):
    """Single-objective values of every row of X (P, D) into f (P,)."""
    P = X.shape[0]
    if len(problem) == IK_RECORD:
        # f as a (P, 1) view by indexing: a reshape would compile numba's reshape helper, 0.2 s
        # of a process's first compile (issue 11)
        ik_batch(problem[0], problem[2], problem[3], problem[4], problem[5], X,
                 f[:, np.newaxis])
        return
    if len(problem) == GOAL_RECORD:
        goal_fitness(problem[2], problem[3], problem[4], problem[5], problem[6], X,
                     f[:, np.newaxis])
        return
    kind = problem[0]
    if kind == PYTHON:
        key = problem[3]
        F = f[:, np.newaxis]
        with objmode():
            _python_objective(key, X, F)
        return
    for i in range(P):
        f[i] = test_function_value(kind, X[i], problem[2])


@njit(cache=True, error_model="numpy")
def evaluate_multi(problem, X, F):
    """Objective vectors of every row of X (P, D) into F (P, M)."""
    P = X.shape[0]
    if len(problem) == IK_RECORD:
        ik_batch(problem[0], problem[2], problem[3], problem[4], problem[5], X, F)
        return
    if len(problem) == GOAL_RECORD:
        goal_fitness(problem[2], problem[3], problem[4], problem[5], problem[6], X, F)
        return
    if problem[0] == PYTHON:
        key = problem[3]
        with objmode():
            _python_objective(key, X, F)
        return
    f = np.empty(P)
    evaluate(problem, X, f)
    for i in range(P):
        F[i, 0] = f[i]
