"""EOSMA-LM's outcome in words and flags: where an answer was found from, each target's
reason, and which rows succeeded (for one target, a batch and a path)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from eosma.ik import _solver
from eosma.ik.target import beyond_reach
from eosma.kinematics import Chain

FOUND_FROM = {_solver.FROM_X0: "x0", _solver.FROM_Q_REF: "q_ref",
              _solver.FROM_NAMED: "named", _solver.FROM_LOCAL: "local",
              _solver.FROM_RANDOM: "random", _solver.FROM_GLOBAL: "global"}


def reason(chain: Chain, stats: np.ndarray, target_position: np.ndarray, tol: float,
            use_rot: bool, bad: str | None = None) -> str:
    if bad is not None:
        return bad
    status = int(stats[_solver.STATUS])
    if status in FOUND_FROM:
        return found(status, tol, use_rot)
    pos, ang = stats[_solver.POS], stats[_solver.ROT]
    errors = f"errors {pos:.3g} m, {ang:.3g} rad" if use_rot else f"position error {pos:.3g} m"
    return (f"{errors} not within {tol:g} after {int(stats[_solver.ATTEMPTS])} attempts"
            + beyond_reach(chain, target_position))


@lru_cache(maxsize=256)
def found(status: int, tol: float, use_rot: bool) -> str:
    what = "position and rotation errors" if use_rot else "position error"
    return f"{what} within {tol:g} (from {FOUND_FROM[status]})"


def success(stats: np.ndarray, tol: float, use_rot: bool) -> np.ndarray:
    pos = stats[..., _solver.POS]
    ok = pos <= tol
    return ok & (stats[..., _solver.ROT] <= tol) if use_rot else ok
