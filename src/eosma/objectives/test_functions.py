"""Classic benchmark functions, compiled: the kinds of :meth:`Problem.test_function
<eosma.objectives.Problem.test_function>` and their default boxes."""

from __future__ import annotations

import numpy as np

from eosma._jit import njit

SPHERE = 20
RASTRIGIN = 21
ROSENBROCK = 22
ACKLEY = 23
GRIEWANK = 24
TEST_FUNCTIONS = {"sphere": SPHERE, "rastrigin": RASTRIGIN, "rosenbrock": ROSENBROCK,
                  "ackley": ACKLEY, "griewank": GRIEWANK}
DEFAULT_BOUNDS = {"sphere": 100.0, "rastrigin": 5.12, "rosenbrock": 30.0, "ackley": 32.0,
                  "griewank": 600.0}  # the box [−b, b]^D of each


@njit(cache=True, error_model="numpy")
def test_function_value(kind, x, shift):
    D = x.shape[0]
    has_shift = shift.shape[0] == D
    s = 0.0
    if kind == SPHERE:
        for j in range(D):
            z = x[j] - shift[j] if has_shift else x[j]
            s += z * z
    elif kind == RASTRIGIN:
        s = 10.0 * D
        for j in range(D):
            z = x[j] - shift[j] if has_shift else x[j]
            s += z * z - 10.0 * np.cos(2.0 * np.pi * z)
    elif kind == ROSENBROCK:
        for j in range(D - 1):
            z0 = (x[j] - shift[j] if has_shift else x[j]) + 1.0
            z1 = (x[j + 1] - shift[j + 1] if has_shift else x[j + 1]) + 1.0
            s += 100.0 * (z0 * z0 - z1) ** 2 + (z0 - 1.0) ** 2
    elif kind == ACKLEY:
        s1 = 0.0
        s2 = 0.0
        for j in range(D):
            z = x[j] - shift[j] if has_shift else x[j]
            s1 += z * z
            s2 += np.cos(2.0 * np.pi * z)
        s = -20.0 * np.exp(-0.2 * np.sqrt(s1 / D)) - np.exp(s2 / D) + 20.0 + np.e
    elif kind == GRIEWANK:
        s1 = 0.0
        p = 1.0
        for j in range(D):
            z = x[j] - shift[j] if has_shift else x[j]
            s1 += z * z
            p *= np.cos(z / np.sqrt(j + 1.0))
        s = s1 / 4000.0 - p + 1.0
    else:
        s = np.nan
    return s
