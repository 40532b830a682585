"""``solve_path`` of EOSMA-LM on bare poses: the greedy pass that follows the branch of
``q0`` (:func:`eosma.ik._solver.track`), then the smoothing of its jumps
(:mod:`eosma.ik.path_smooth`)."""

from __future__ import annotations

import time

import numpy as np

from eosma.checks import flag
from eosma.ik import _solver
from eosma.ik.hybrid import (
    _MAX_STEP,
    NULL_GAIN,
    _budget,
    _check,
    _failures,
    _mode,
    _read_only,
    settings,
)
from eosma.ik.outcome import FOUND_FROM as _FOUND_FROM
from eosma.ik.outcome import reason as _reason
from eosma.ik.outcome import success as _success
from eosma.ik.result import Discontinuity, PathResult
from eosma.ik.starts import joint_rows, root_words
from eosma.ik.starts import named as _named
from eosma.ik.target import as_pose_rows, far_rows
from eosma.ik.threads import parallel_section
from eosma.kinematics import Chain

JUMP_FACTOR = 2.0  # solve_path smooths a path with a step over this × its median step
SMOOTH_SWEEPS = 50  # at most, of solve_path's smoothing (about 10 are kept on a 7-DOF arm)


def _has_jump(Q: np.ndarray) -> bool:
    """Whether a joint path (rows in order) has a step over JUMP_FACTOR × its median step."""
    steps = np.abs(np.diff(Q, axis=0)).max(axis=1)
    return steps.size > 1 and bool(steps.max() > JUMP_FACTOR * np.median(steps))


def solve_path(chain: Chain, poses, *, q0, mode: str | None = None, tol: float | None = None,
               max_step: float | None = None, seed=None, max_failures: int | None = None,
               null_gain: float = NULL_GAIN, smooth: bool = True) -> PathResult:
    """EOSMA-LM along ``poses`` in order: pose k is refined from the answer to pose k − 1
    (pose 0 from ``q0``), so the branch of ``q0`` is followed. Then, with ``smooth`` (the
    default), the whole path's squared joint motion Σ‖q_k − q_{k−1}‖² is minimised in the
    null spaces with every pose kept (:func:`eosma.ik.path_smooth.smooth_path`; pose 0 and the
    first pose after one not reached stay as solved), when the greedy pass has a step over
    ``JUMP_FACTOR`` (2) times its median step: that pass drifts along the self-motion and then
    jumps, and smoothing spreads such jumps over the path. A pose that only a fallback start
    reaches, a pose not reached, and a joint step over ``max_step`` (rad, largest joint change)
    are each reported as a :class:`Discontinuity`."""
    t0 = time.perf_counter()
    tol, max_failures, null_gain = _check(tol, max_failures, null_gain)
    smooth = flag(smooth, "smooth")
    if max_step is not None:
        max_step = _MAX_STEP.check(max_step, "max_step")
    rows, has_rotation, bad = as_pose_rows(poses)
    far = far_rows(chain, rows)
    if far:
        raise ValueError("poses row {}: {}".format(*min(far.items())))
    use_rot = _mode(mode, has_rotation)
    max_failures = _failures(max_failures, rows, use_rot)
    if q0 is None:
        raise ValueError(f"q0 must be the {chain.dof} joint angles (rad) the path starts from, "
                         "got None")
    start = joint_rows(chain, q0, "q0")[0]
    root, seed_value = root_words(seed)
    k = rows.shape[0]
    Q = np.full((k, chain.dof), np.nan)
    S = np.full((k, _solver.N_STATS), np.nan)
    _solver.track(chain.frames, chain.joint_types, chain.lower, chain.upper, _read_only(rows),
                  use_rot, tol, start, _named(chain), null_gain, root, _budget(max_failures),
                  _solver.GLOBAL_WEIGHTS, Q, S)
    success = _success(S, tol, use_rot)
    success &= np.array([b is None for b in bad])  # a bad row is never reached
    sweeps = 0
    if smooth and k > 2 and _has_jump(Q[success]):
        fixed = ~success
        fixed[0] = True
        fixed[1:] |= ~success[:-1]  # the first pose after a gap starts a new segment
        errors = S[:, [_solver.POS, _solver.ROT]]
        from eosma.ik import path_smooth  # compiled code only paths need: loaded with them

        with parallel_section():  # its sweeps run parallel kernels
            sweeps, _, _ = path_smooth.smooth_path(
                chain.frames, chain.joint_types, chain.lower, chain.upper, _read_only(rows),
                use_rot, tol, Q, fixed, SMOOTH_SWEEPS, errors)
        S[:, _solver.POS], S[:, _solver.ROT] = errors[:, 0], errors[:, 1]
    steps = np.abs(np.diff(np.vstack([start, Q]), axis=0)).max(axis=1)
    breaks = []
    for i in range(k):
        status = int(S[i, _solver.STATUS])
        if not success[i]:
            breaks.append(Discontinuity(i, "not reached: " + _reason(
                chain, S[i], rows[i, 0, :, 3], tol, use_rot, bad[i])))
        elif status != _solver.FROM_Q_REF:
            breaks.append(Discontinuity(i, f"reached only from a {_FOUND_FROM[status]} start, "
                                           f"off the branch of the previous pose"))
        elif max_step is not None and steps[i] > max_step:
            breaks.append(Discontinuity(i, f"joint step {steps[i]:.3g} rad is over max_step "
                                           f"{max_step:g}"))
    return PathResult(
        q=Q, success=success, position_error=S[:, _solver.POS].copy(),
        rotation_error=S[:, _solver.ROT].copy() if has_rotation else np.full(k, np.nan),
        steps=steps, discontinuities=breaks, time_s=time.perf_counter() - t0,
        mode="pose" if use_rot else "position", seed=seed_value,
        settings={**settings(tol, max_failures, null_gain, use_rot), "max_step": max_step,
                  "smooth": smooth, "smooth_sweeps": int(sweeps)},
    )
