"""EOSMA-LM, eosma's default IK method (not the paper's): seed-first projected
Levenberg–Marquardt with random restarts and an EOSMA global fallback, in compiled code: a
local phase and, only for a target it left pending, the EOSMA phase, compiled apart so that a
first solve compiles no EOSMA (:mod:`eosma.ik._solver`).

Order of attempts per target (:mod:`eosma.ik._solver`): ``x0``, then ``q_ref``, then
``LOCAL_STARTS`` starts in boxes of 0.05·2^k rad around them (only when one is given), the
robot's named configurations, ``RANDOM_STARTS`` uniform random starts, and the rest of the
``max_failures`` fallbacks as short EOSMA runs (N = 20, 30 iterations, scenario 2 operators)
whose best point starts a refinement of ``LONG_LM_STEPS`` (for a target of several rotations,
every second random start aims at one of them in turn; see below). A ``q_ref`` whose pose is
within 0.1 m and 0.1 rad of the target (tracking) gets ``LONG_LM_STEPS`` too, every other
attempt at most ``LM_STEPS`` damped least-squares steps; the first that reaches ``tol`` (1e-9
m and 1e-9 rad) ends the search, and with ``q_ref`` the answer then walks in the null space
towards ``q_ref``. (Tracking 20 random walks of 100 steps per arm with ``q_ref`` = the
previous answer, 30 steps from ``q_ref`` left the branch for a fallback start on 6 Panda and 2
xArm7 poses, 300 on 3 and 0. A far ``q_ref``, such as a named configuration for a random pose,
keeps the short budget: 300 steps there cost 27 % of the p95 time on 500 Panda poses.)

Why this order and budget (measured on 1000 random reachable poses per robot, seed-free
attempts only, one thread, kernel time per target; ``benchmarks/bench_gradient_ik.py``):

======================  ===================  ===================  ====================
fallbacks, LM steps      Panda med / p95 µs   iiwa14 med / p95 µs  paper7dof med / p95
======================  ===================  ===================  ====================
50 random, 100 steps     13.5 / 290           15.6 / 196           16.8 / 525
0 random + 50 EOSMA      13.8 / 650           238 / 537            17.2 / 894
50 random, 30 steps      13.6 / 132           15.5 / 95            17.5 / 232
50 random, 15 steps      13.9 / 155           19.4 / 84            22.5 / 188 (99.9 %)
======================  ===================  ===================  ====================

All reached 1e-9 on 100 % of poses except where marked. An EOSMA start costs about 20 random
starts and converged no more often there, so random starts come first and 30 steps keep the
tail short. On the two Panda poses that 50 random starts missed in a batch of 10,000, an EOSMA
start with 300 LM steps converged in 69 % and 34 % of 100 tries, against 44 % and 13 % for a
random start with 300 steps (1.7 % and 0.7 % with 30): so EOSMA, with the long refinement, is
the last resort for such poses (near the limits, or out of reach).

A six-number pose (position and Eq. 26 angles) counts four rotations. On the 0.1 % of
paper7dof poses that 78 starts missed, only one of the four was reachable: LM aimed at it
alone converged within 1–15 random starts, while LM aimed at the nearest rotation at every
step kept locking onto unreachable ones. So every second random start aims at one rotation in
turn, and such a target gets :data:`MAX_FAILURES_SET` starts by default. Over 30,000 paper7dof
triples (three seeds of the same 10,000), failures fell from 27 (nearest rule, 78 starts) to
20 (alternating aims) and to 0 (with 128 starts).
"""

from __future__ import annotations

import os
import time
from functools import lru_cache
from typing import Any

import numpy as np

from eosma._tiers import Tiered
from eosma.checks import Param, real_array
from eosma.ik import _solver
from eosma.ik.result import Discontinuity, IKBatchResult, IKResult, PathResult
from eosma.ik.target import as_pose_rows, as_target, beyond_reach, pose_matrix_problem
from eosma.kinematics import Chain
from eosma.kinematics._kernels import euler_eq26, pose_fault, rotation_defect
from eosma.kinematics.pose import ROTATION_TOL

NAME = "EOSMA-LM"
MULTISTART = "MULTISTART-LM"  # the same local phase from random starts only (a baseline)
TOL = 1e-9  # m and rad
LOCAL_STARTS = 8  # with x0 or q_ref: starts in boxes of 0.05·2^k rad around it
RANDOM_STARTS = 50
GLOBAL_STARTS = 20
MAX_FAILURES = LOCAL_STARTS + RANDOM_STARTS + GLOBAL_STARTS
# A target of several rotations (an Eq. 26 triple names four; often one of them is reachable)
# gets 50 more EOSMA starts: with 78 starts 6–8 of 10,000 paper7dof triples failed, with 128
# none of 30,000 (issue 11).
MAX_FAILURES_SET = MAX_FAILURES + 50
LM_STEPS = 30  # per start
LONG_LM_STEPS = 300  # after an EOSMA start, and from a q_ref near the target
GLOBAL_POP, GLOBAL_ITERS = 20, 30
NULL_GAIN = 0.1
SMOOTH_SWEEPS = 50  # at most, of solve_path's smoothing (about 10 are kept on a 7-DOF arm)
JUMP_FACTOR = 2.0  # solve_path smooths a path with a step over this × its median step
BATCH_CHUNK = 4096  # targets per parallel kernel call (progress granularity)


def _compile_target_checks() -> None:
    """Compile the target checks that :func:`~eosma._tiers.quick` runs as twins until then
    (a matrix's rotation, a pose matrix, the Eq. 26 angles of one matrix)."""
    T = np.eye(4)
    rotation_defect(T)
    pose_fault(T, ROTATION_TOL)
    euler_eq26(T, np.empty(3))


# One target's local phase: as its Python twin for a process's first solves (eosma._tiers);
# the target checks are compiled with it
_LOCAL = Tiered(_solver.solve_local, then=_compile_target_checks)

_FOUND_FROM = {_solver.FROM_X0: "x0", _solver.FROM_Q_REF: "q_ref",
               _solver.FROM_NAMED: "named", _solver.FROM_LOCAL: "local",
               _solver.FROM_RANDOM: "random", _solver.FROM_GLOBAL: "global"}
_NO_HISTORY = np.zeros(0)
_MASK64 = (1 << 64) - 1


def root_words(seed) -> tuple[np.ndarray, int | None]:
    """The four 64-bit root words of ``seed`` (an int ≥ 0, a SeedSequence, a Generator or
    None for fresh entropy) and the int to report (the drawn one when ``seed`` is None)."""
    if seed is None:
        seed = int.from_bytes(os.urandom(8), "little")  # (secrets would cost 3 ms of import)
    if isinstance(seed, np.random.SeedSequence):
        return seed.generate_state(4, np.uint64), None
    if isinstance(seed, np.random.Generator):
        return seed.integers(0, _MASK64, size=4, dtype=np.uint64, endpoint=True), None
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer):
        raise TypeError(f"seed must be a non-negative integer, a SeedSequence or a Generator, "
                        f"got {seed!r}")
    value = int(seed)
    if value < 0:
        raise ValueError(f"seed must be a non-negative integer, got {value}")
    words = [0, 0, 0, 0]
    k = 0
    while True:  # fold the integer's 64-bit words into four
        words[k % 4] ^= (value >> (64 * k)) & _MASK64
        k += 1
        if value >> (64 * k) == 0:
            break
    return np.array(words, dtype=np.uint64), value


@lru_cache(maxsize=64)
def _named(chain: Chain) -> np.ndarray:
    values = list(chain.named_configurations.values())
    if not values:
        return np.zeros((0, chain.dof))
    return np.ascontiguousarray(np.clip(np.array(values, dtype=float), chain.lower, chain.upper))


def joint_rows(chain: Chain, q, name: str, count: int | None = None) -> np.ndarray:
    """``q`` as (1, n) (one joint vector) or, for a batch of ``count``, (count, n); an empty
    (0, n) for None. A TypeError for anything but real numbers, a clear ValueError for a wrong
    shape, NaN or inf."""
    n = chain.dof
    if q is None:
        return _no_rows(n)
    arr = np.array(real_array(q, name), order="C", ndmin=1)
    shapes = f"({n},)" if count is None else f"({n},) or ({count}, {n})"
    if arr.shape == (n,):
        arr = arr.reshape(1, n)
    elif count is None or arr.shape != (count, n):
        raise ValueError(f"{name} must have shape {shapes} for {chain.name}, got {arr.shape}")
    return arr


@lru_cache(maxsize=64)
def _no_rows(n: int) -> np.ndarray:
    """The (0, n) rows of an absent x0 or q_ref (shared: nothing can be written into them)."""
    return np.zeros((0, n))


_TOL = Param(TOL, 0, low_open=True)
_MAX_FAILURES = Param(MAX_FAILURES, 1, 10**6, integer=True)
_NULL_GAIN = Param(NULL_GAIN, 0, 1)


def _check(tol, max_failures, null_gain) -> tuple[float, int | None, float]:
    return (float(_TOL.check(TOL if tol is None else tol, "tol")),
            None if max_failures is None else int(_MAX_FAILURES.check(max_failures,
                                                                      "max_failures")),
            float(_NULL_GAIN.check(null_gain, "null_gain")))


def _failures(max_failures: int | None, rows: np.ndarray, use_rot: bool) -> int:
    """``max_failures``, or the default for these (M, K, 3, 4) rows: more starts when a
    target counts K > 1 rotations (:data:`MAX_FAILURES_SET`)."""
    if max_failures is not None:
        return max_failures
    return MAX_FAILURES_SET if use_rot and rows.shape[1] > 1 else MAX_FAILURES


def _mode(mode: str | None, has_rotation: bool) -> bool:
    """use_rot for ``mode`` (default: pose when the targets carry a rotation)."""
    if mode is None:
        return has_rotation
    if mode not in ("position", "pose"):
        raise ValueError(f"unknown mode {mode!r}; choose 'position' or 'pose'")
    if mode == "pose" and not has_rotation:
        raise ValueError("mode 'pose' needs an orientation: give 6 numbers or a 4×4 matrix")
    return mode == "pose"


@lru_cache(maxsize=64)
def _budget(max_failures: int, global_phase: bool = True) -> np.ndarray:
    """The kernel's budget record: ``max_failures`` fallback starts, local ones first (used
    only with x0 or q_ref), then random ones, then EOSMA ones (none without
    ``global_phase``: all random)."""
    local = min(LOCAL_STARTS, max_failures)
    random = min(RANDOM_STARTS if global_phase else max_failures, max_failures - local)
    budget = np.zeros(_solver.N_BUDGET, dtype=np.int64)
    budget[_solver.B_LOCAL] = local
    budget[_solver.B_RANDOM] = random
    budget[_solver.B_GLOBAL] = max_failures - local - random
    budget[_solver.B_POP] = GLOBAL_POP
    budget[_solver.B_ITERS] = GLOBAL_ITERS
    budget[_solver.B_STEPS] = LM_STEPS
    budget[_solver.B_LONG_STEPS] = LONG_LM_STEPS
    budget.setflags(write=False)
    return budget


def settings(tol: float, max_failures: int, null_gain: float, use_rot: bool,
             global_phase: bool = True) -> dict[str, Any]:
    """Everything EOSMA-LM (or, without ``global_phase``, MULTISTART-LM) runs with (a dict of
    the caller's own)."""
    return dict(_settings(tol, max_failures, null_gain, use_rot, global_phase))


@lru_cache(maxsize=64)
def _settings(tol: float, max_failures: int, null_gain: float, use_rot: bool,
              global_phase: bool) -> dict[str, Any]:
    budget = _budget(max_failures, global_phase)
    return {"method": NAME if global_phase else MULTISTART,
            "mode": "pose" if use_rot else "position", "tol": tol,
            "max_failures": max_failures, "local_starts": int(budget[_solver.B_LOCAL]),
            "random_starts": int(budget[_solver.B_RANDOM]),
            "global_starts": int(budget[_solver.B_GLOBAL]), "lm_steps": LM_STEPS,
            "long_lm_steps": LONG_LM_STEPS, "global_pop_size": GLOBAL_POP,
            "global_max_iter": GLOBAL_ITERS, "null_gain": null_gain, "metric": "geodesic"}


def _run(chain, rows, use_rot, tol, X0, Q_ref, null_gain, root, max_failures, parallel=False,
         first=0, global_phase=True):
    """Solve every row; returns (Q, S, compiled): compiled is False when the local phase of a
    single row ran as its Python twin (:mod:`eosma._tiers`, the same bits)."""
    m = rows.shape[0]
    Q = np.empty((m, chain.dof))
    S = np.empty((m, _solver.N_STATS))
    named = _named(chain) if global_phase else _named(chain)[:0]
    rows = _read_only(rows)
    budget = _budget(max_failures, global_phase)
    args = (chain.frames, chain.joint_types, chain.lower, chain.upper)
    if m == 1:  # solve_local itself, with the argument types solve_many gives it: a first
        # solve compiles no solve_many (whose own compile re-optimizes all of solve_local's)
        x0, q_ref = _first_row(X0), (_first_row(Q_ref) if Q_ref.size else None)
        compiled = _LOCAL(*args, rows[0], use_rot, tol, x0, q_ref, named, null_gain, root,
                          first, budget, Q[0], S[0])
        if S[0, _solver.STATUS] == _solver.PENDING:
            _solver.solve_global(*args, rows[0], use_rot, tol, x0, q_ref, named, null_gain,
                                 root, first, budget, _solver.GLOBAL_WEIGHTS, Q[0], S[0])
        return Q, S, compiled
    kernel = _solver.solve_many_parallel if parallel else _solver.solve_many
    kernel(*args, rows, use_rot, tol, X0, Q_ref, named, null_gain, root, first, budget, Q, S)
    pending = np.flatnonzero(S[:, _solver.STATUS] == _solver.PENDING)
    if pending.size:
        _solver.solve_pending(*args, rows, use_rot, tol, X0, Q_ref, named, null_gain, root,
                              first, budget, _solver.GLOBAL_WEIGHTS, pending, Q, S)
    return Q, S, True


def _first_row(A: np.ndarray) -> np.ndarray:
    """What :func:`eosma.ik._solver._row` gives solve_local for target 0 of (0 or 1, n)
    rows."""
    return A[0] if A.shape[0] == 1 else A.ravel()[:0]


def _read_only(rows: np.ndarray) -> np.ndarray:
    """``rows`` (C order) as the read-only array the kernels are compiled for."""
    rows = np.ascontiguousarray(rows)
    if rows.flags.writeable:
        rows = rows.view()
        rows.flags.writeable = False
    return rows


def _reason(chain: Chain, stats: np.ndarray, target_position: np.ndarray, tol: float,
            use_rot: bool, bad: str | None = None) -> str:
    if bad is not None:
        return bad
    status = int(stats[_solver.STATUS])
    if status in _FOUND_FROM:
        return _found(status, tol, use_rot)
    pos, ang = stats[_solver.POS], stats[_solver.ROT]
    errors = f"errors {pos:.3g} m, {ang:.3g} rad" if use_rot else f"position error {pos:.3g} m"
    return (f"{errors} not within {tol:g} after {int(stats[_solver.ATTEMPTS])} attempts"
            + beyond_reach(chain, target_position))


@lru_cache(maxsize=256)
def _found(status: int, tol: float, use_rot: bool) -> str:
    what = "position and rotation errors" if use_rot else "position error"
    return f"{what} within {tol:g} (from {_FOUND_FROM[status]})"


def _pose_row(target) -> tuple[np.ndarray, bool]:
    """One target as (1, K, 3, 4) pose rows and whether it carries a rotation (the checks of
    :func:`~eosma.ik.target.as_target`, without building a Target for a plain matrix)."""
    if isinstance(target, np.ndarray) and target.shape == (4, 4) \
            and target.dtype == np.float64 and pose_matrix_problem(target) is None:
        return target[None, None, :3, :].copy(), True
    tgt = as_target(target)  # the other forms, and the error for a bad matrix
    return tgt.rows()[None], tgt.has_orientation


def _success(stats: np.ndarray, tol: float, use_rot: bool) -> np.ndarray:
    pos = stats[..., _solver.POS]
    ok = pos <= tol
    return ok & (stats[..., _solver.ROT] <= tol) if use_rot else ok


def solve(chain: Chain, target, *, mode: str | None = None, seed=None,
          max_failures: int | None = None, tol: float | None = None, x0=None, q_ref=None,
          null_gain: float = NULL_GAIN, metric: str | None = None, goals=None,
          exact_solutions: int | None = None) -> IKResult:
    """EOSMA-LM on one target (see the module text), or on ``goals`` with the target's
    constraint (:mod:`eosma.ik.goal_solve`); ``time_s`` is filled by the caller."""
    if goals is not None or target is None:
        from eosma.ik import goal_solve  # compiled code only goals need: loaded with them

        tol, _, _ = _check(tol, None, null_gain)
        return goal_solve.solve(chain, target, goals, mode=mode, seed=seed, tol=tol, x0=x0,
                                q_ref=q_ref, named=_named(chain), root_words=root_words,
                                joint_rows=joint_rows, starts=max_failures,
                                exact=exact_solutions)
    return _solve(chain, target, mode=mode, seed=seed, max_failures=max_failures, tol=tol,
                  x0=x0, q_ref=q_ref, null_gain=null_gain, metric=metric, global_phase=True)


def solve_multistart(chain: Chain, target, *, mode: str | None = None, seed=None,
                     max_failures: int | None = None, tol: float | None = None, x0=None,
                     q_ref=None, null_gain: float = NULL_GAIN,
                     metric: str | None = None) -> IKResult:
    """MULTISTART-LM, the gradient baseline (issue 14): EOSMA-LM's local phase alone. After
    ``x0`` / ``q_ref`` (and local starts around them) when given, ``max_failures`` uniform
    random starts, each refined by the same projected damped least squares; no named
    configurations and no EOSMA phase. Beside EOSMA-LM it measures what the global phase
    adds."""
    return _solve(chain, target, mode=mode, seed=seed, max_failures=max_failures, tol=tol,
                  x0=x0, q_ref=q_ref, null_gain=null_gain, metric=metric, global_phase=False)


def _solve(chain: Chain, target, *, mode, seed, max_failures, tol, x0, q_ref, null_gain,
           metric, global_phase: bool) -> IKResult:
    name = NAME if global_phase else MULTISTART
    if metric not in (None, "geodesic"):
        raise ValueError(f"{name} refines the geodesic rotation error; use method='EOSMA' for "
                         "the paper's Euler metric")
    tol, max_failures, null_gain = _check(tol, max_failures, null_gain)
    rows, has_rotation = _pose_row(target)
    use_rot = _mode(mode, has_rotation)
    max_failures = _failures(max_failures, rows, use_rot)
    X0 = joint_rows(chain, x0, "x0")
    Q_ref = joint_rows(chain, q_ref, "q_ref")
    root, seed_value = root_words(seed)
    t0 = time.perf_counter()
    Q, S, compiled = _run(chain, rows, use_rot, tol, X0, Q_ref, null_gain, root, max_failures,
                          global_phase=global_phase)
    kernel_time = time.perf_counter() - t0
    q, stats = Q[0], S[0]
    pos, ang = float(stats[_solver.POS]), float(stats[_solver.ROT])
    success = pos <= tol and (ang <= tol or not use_rot)  # _success, for one row
    attempts = int(stats[_solver.ATTEMPTS])
    return IKResult(
        q=q, success=success, reason=_reason(chain, stats, rows[0, 0, :, 3], tol, use_rot),
        position_error=pos,
        orientation_error=float(stats[_solver.EQ30]) if use_rot else None,
        rotation_error=ang if has_rotation else None,
        fitness=0.5 * pos + 0.5 * ang if use_rot else pos, nfev=int(stats[_solver.NFEV]),
        nit=int(stats[_solver.NFEV]), restarts=max(attempts - 1, 0), time_s=kernel_time,
        method=name, mode="pose" if use_rot else "position", seed=seed_value,
        within_limits=bool(stats[_solver.WITHIN]),
        history=_NO_HISTORY, kernel_time_s=kernel_time, compiled=compiled,
        settings=settings(tol, max_failures, null_gain, use_rot, global_phase),
        found_from=_FOUND_FROM.get(int(stats[_solver.STATUS]), ""),
        reached_rotation=(rows[0, int(stats[_solver.ROTATION]), :, :3].copy() if has_rotation
                          else None),
    )


def solve_batch(chain: Chain, targets, *, mode: str | None = None, seed=None, x0=None,
                q_ref=None, tol: float | None = None, max_failures: int | None = None,
                null_gain: float = NULL_GAIN, on_progress=None) -> IKBatchResult:
    """EOSMA-LM on every row of ``targets``, in parallel over targets (numba threads).

    Target i draws from its own streams, derived from ``seed`` and its index i alone, so its
    answer does not depend on the batch size, the chunking or the thread count.
    ``on_progress(done, total)``
    is called after each chunk of ``BATCH_CHUNK`` targets.
    """
    t0 = time.perf_counter()
    tol, max_failures, null_gain = _check(tol, max_failures, null_gain)
    rows, has_rotation, bad = as_pose_rows(targets)
    use_rot = _mode(mode, has_rotation)
    max_failures = _failures(max_failures, rows, use_rot)
    m = rows.shape[0]
    X0 = joint_rows(chain, x0, "x0", m)
    Q_ref = joint_rows(chain, q_ref, "q_ref", m)
    root, seed_value = root_words(seed)
    Q = np.empty((m, chain.dof))
    S = np.empty((m, _solver.N_STATS))
    for start in range(0, m, BATCH_CHUNK):
        stop = min(start + BATCH_CHUNK, m)
        part = slice(start, stop)
        Q[part], S[part], _ = _run(chain, rows[part], use_rot, tol, _part(X0, part),
                                _part(Q_ref, part), null_gain, root, max_failures,
                                parallel=stop - start > 1, first=start)
        if on_progress is not None:
            on_progress(stop, m)
    success = _success(S, tol, use_rot)
    success[[i for i, r in enumerate(bad) if r is not None]] = False
    status = S[:, _solver.STATUS].astype(int)
    return IKBatchResult(
        q=Q, success=success,
        reason=[_reason(chain, S[i], rows[i, 0, :, 3], tol, use_rot, bad[i])
                for i in range(m)],
        position_error=S[:, _solver.POS].copy(),
        rotation_error=S[:, _solver.ROT].copy() if has_rotation else np.full(m, np.nan),
        nfev=S[:, _solver.NFEV].astype(np.int64), attempts=S[:, _solver.ATTEMPTS].astype(
            np.int64), found_from=[_FOUND_FROM.get(s, "") for s in status],
        time_s=time.perf_counter() - t0, mode="pose" if use_rot else "position",
        seed=seed_value, settings=settings(tol, max_failures, null_gain, use_rot),
        rotation_index=(np.where(np.isfinite(S[:, _solver.ROTATION]), S[:, _solver.ROTATION],
                                 -1).astype(np.int64) if has_rotation else np.full(m, -1)),
    )


def _part(rows: np.ndarray, part: slice) -> np.ndarray:
    return rows[part] if rows.shape[0] > 1 else rows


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
    if not isinstance(smooth, bool | np.bool_):
        raise TypeError(f"smooth must be True or False, got {smooth!r}")
    if max_step is not None and not (isinstance(max_step, int | float) and max_step > 0
                                     and np.isfinite(max_step)):
        raise ValueError(f"max_step must be a positive number of radians, got {max_step!r}")
    rows, has_rotation, bad = as_pose_rows(poses)
    use_rot = _mode(mode, has_rotation)
    max_failures = _failures(max_failures, rows, use_rot)
    if q0 is None:
        raise ValueError(f"q0 must be the {chain.dof} joint angles (rad) the path starts from, "
                         "got None")
    start = joint_rows(chain, q0, "q0")[0]
    root, seed_value = root_words(seed)
    k = rows.shape[0]
    Q = np.empty((k, chain.dof))
    S = np.empty((k, _solver.N_STATS))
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

        sweeps, _, _ = path_smooth.smooth_path(
            chain.frames, chain.joint_types, chain.lower, chain.upper, _read_only(rows), use_rot,
            tol, Q, fixed, SMOOTH_SWEEPS, errors)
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
