"""Step limits of the path solvers (:mod:`eosma.ik.path_solve`, :mod:`eosma.ik.goal_path`)
and the global stage's random stream; no compiled code, so it loads with ``import eosma``."""

from __future__ import annotations

import numpy as np

from eosma.kinematics import Chain

DEFAULT_STEP = float(np.deg2rad(7.0))  # rad: a reconfiguration without dt or max_step
# (between poses only: the step from q0 to pose 0 counts under a given limit)
DEFAULT_RULE = "7° (no dt with velocity limits, no max_step)"


def step_limits(chain: Chain, dt: float | None, max_step: float | None) -> tuple[np.ndarray,
                                                                                  str]:
    """Per-joint step limits (n,) rad and the rule that gave them: ``dt`` × the chain's
    velocity limits (``chain.velocity``, rad/s, from a URDF's ``<limit velocity>``; a joint
    without one gets ``max_step``, else no limit), else ``max_step`` for every joint, else
    ``DEFAULT_STEP`` (7°: CppFlow's reconfiguration rule). The built-in DH robots carry no
    velocity limits: give ``max_step`` with them."""
    velocity = chain.velocity
    if dt is not None and velocity is not None:
        limit = np.asarray(velocity, dtype=float) * dt
        if max_step is not None:  # where a joint has no velocity limit
            limit = np.where(np.isinf(limit), float(max_step), limit)
        return limit, "dt × the URDF's velocity limits"
    if max_step is not None:
        return np.full(chain.dof, float(max_step)), "max_step"
    return np.full(chain.dof, DEFAULT_STEP), DEFAULT_RULE


def over_limit(steps: np.ndarray, limit: np.ndarray) -> np.ndarray:
    """Which rows of joint steps (K, n) have a joint over its limit (NaN rows: none)."""
    with np.errstate(invalid="ignore"):
        return (np.abs(steps) > limit).any(axis=1)


def seed_rng(root: np.ndarray) -> np.random.Generator:
    """The global stage's Generator: the seed's root words, spawn key 28."""
    return np.random.default_rng(np.random.SeedSequence([int(w) for w in root],
                                                        spawn_key=(28,)))
