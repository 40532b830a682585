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

import time
from functools import lru_cache
from typing import Any

import numpy as np

from eosma._tiers import Tiered
from eosma.checks import Param
from eosma.ik import _solver
from eosma.ik.outcome import FOUND_FROM as _FOUND_FROM
from eosma.ik.outcome import reason as _reason
from eosma.ik.outcome import success as _success
from eosma.ik.result import NO_HISTORY, IKBatchResult, IKResult
from eosma.ik.starts import joint_rows, root_words
from eosma.ik.starts import named as _named
from eosma.ik.target import (
    as_pose_rows,
    as_target,
    check_reach,
    mark_far_rows,
    mark_unreachable_rows,
    out_of_reach,
    pose_matrix_problem,
)
from eosma.ik.threads import parallel_section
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
LONG_LM_STEPS = 300  # after an EOSMA start, from a q_ref near the target, and in a rescue
RESCUE_ROUNDS = 2  # more rounds of the budget for a target it left unreached
_MASK64 = (1 << 64) - 1
GLOBAL_POP, GLOBAL_ITERS = 20, 30
NULL_GAIN = 0.1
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

_TOL = Param(TOL, 0, low_open=True)
_MAX_FAILURES = Param(MAX_FAILURES, 1, 10**6, integer=True)
_NULL_GAIN = Param(NULL_GAIN, 0, 1)


def _check(tol, max_failures, null_gain) -> tuple[float, int | None, float]:
    tol = TOL if tol is None else _TOL.check(tol, "tol")  # the defaults: valid as they are
    gain = NULL_GAIN if null_gain is NULL_GAIN else _NULL_GAIN.check(null_gain, "null_gain")
    failures = None if max_failures is None else _MAX_FAILURES.check(max_failures, "max_failures")
    return float(tol), None if failures is None else int(failures), float(gain)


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
def _budget(max_failures: int, global_phase: bool = True, steps: int = LM_STEPS) -> np.ndarray:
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
    budget[_solver.B_STEPS] = steps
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
         first=0, global_phase=True, steps=LM_STEPS):
    """Solve every row; returns (Q, S, compiled): compiled is False when the local phase of a
    single row ran as its Python twin (:mod:`eosma._tiers`, the same bits)."""
    m = rows.shape[0]
    Q = np.full((m, chain.dof), np.nan)  # NaN, never uninitialised memory, where none wrote
    S = np.full((m, _solver.N_STATS), np.nan)
    named = _named(chain) if global_phase else _named(chain)[:0]
    rows = _read_only(rows)
    budget = _budget(max_failures, global_phase, steps)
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
    if parallel:  # one at a time where numba's threading layer needs it (eosma.ik.threads)
        with parallel_section():
            _solver.solve_many_parallel(*args, rows, use_rot, tol, X0, Q_ref, named, null_gain,
                                        root, first, budget, Q, S)
    else:
        _solver.solve_many(*args, rows, use_rot, tol, X0, Q_ref, named, null_gain, root, first,
                           budget, Q, S)
    pending = np.flatnonzero(S[:, _solver.STATUS] == _solver.PENDING)
    if pending.size:
        with parallel_section():
            _solver.solve_pending(*args, rows, use_rot, tol, X0, Q_ref, named, null_gain, root,
                                  first, budget, _solver.GLOBAL_WEIGHTS, pending, Q, S)
    return Q, S, True


def _rescue(chain, rows, use_rot, tol, X0, Q_ref, null_gain, root, max_failures, Q, S,
            first=0) -> None:
    """Rows that the whole budget left unreached (in Q, S, in place) get up to
    :data:`RESCUE_ROUNDS` more rounds of it, each from streams of its own (the root words
    turned by the round) and with :data:`LONG_LM_STEPS` per start; the best answer is kept,
    the evaluations and attempts add up. Without it 1 Panda and 5 paper7dof poses of 100,000
    reachable ones failed in a batch, 0 and 6 solved one by one (iiwa14: none); with it none
    of the 600,000 (``benchmarks/bench_tail.py``), the p99.9 time unchanged. A target beyond
    the arm's reach skips it; one within reach that no round reaches costs three budgets."""
    base = chain.frames[0, :, 3]
    for i in np.flatnonzero(S[:, _solver.STATUS] == _solver.NOT_REACHED):
        if not np.linalg.norm(rows[i, 0, :, 3] - base) <= chain.reach:
            continue  # out of reach (or NaN): no round could reach it
        one = slice(i, i + 1)
        for r in range(1, RESCUE_ROUNDS + 1):
            turned = root ^ np.uint64((0x9E3779B97F4A7C15 * r) & _MASK64)
            q, s, _ = _run(chain, rows[one], use_rot, tol, _part(X0, one), _part(Q_ref, one),
                           null_gain, turned, max_failures, first=first + i,
                           steps=LONG_LM_STEPS)
            nfev, attempts = S[i, _solver.NFEV] + s[0, _solver.NFEV], \
                S[i, _solver.ATTEMPTS] + s[0, _solver.ATTEMPTS]
            reached = s[0, _solver.STATUS] != _solver.NOT_REACHED
            if reached or s[0, _solver.POS] + s[0, _solver.ROT] \
                    < S[i, _solver.POS] + S[i, _solver.ROT]:
                Q[i], S[i] = q[0], s[0]
            S[i, _solver.NFEV], S[i, _solver.ATTEMPTS] = nfev, attempts
            if reached:
                break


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


def _pose_row(target) -> tuple[np.ndarray, bool]:
    """One target as (1, K, 3, 4) pose rows and whether it carries a rotation (the checks of
    :func:`~eosma.ik.target.as_target`, without building a Target for a plain matrix)."""
    if isinstance(target, np.ndarray) and target.shape == (4, 4) \
            and target.dtype == np.float64 and pose_matrix_problem(target) is None:
        return target[None, None, :3, :].copy(), True
    tgt = as_target(target)  # the other forms, and the error for a bad matrix
    return tgt.rows()[None], tgt.has_orientation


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
                                q_ref=q_ref, starts=max_failures, exact=exact_solutions)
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
    check_reach(chain, rows[0, 0, :, 3])
    use_rot = _mode(mode, has_rotation)
    max_failures = _failures(max_failures, rows, use_rot)
    if out_of_reach(chain, rows[0, 0, :, 3]):  # no start can reach it: the starts before the
        max_failures = 1  # fallbacks show the closest approach, at once (not 79, or 10**6)
    X0 = joint_rows(chain, x0, "x0")
    Q_ref = joint_rows(chain, q_ref, "q_ref")
    root, seed_value = root_words(seed)
    t0 = time.perf_counter()
    Q, S, compiled = _run(chain, rows, use_rot, tol, X0, Q_ref, null_gain, root, max_failures,
                          global_phase=global_phase)
    if global_phase:
        _rescue(chain, rows, use_rot, tol, X0, Q_ref, null_gain, root, max_failures, Q, S)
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
        history=NO_HISTORY, kernel_time_s=kernel_time, compiled=compiled,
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
    mark_far_rows(chain, rows, bad)  # a bad row, as NaN is: its errors would overflow
    mark_unreachable_rows(chain, rows, bad)  # refused per row: no start could reach them
    use_rot = _mode(mode, has_rotation)
    max_failures = _failures(max_failures, rows, use_rot)
    m = rows.shape[0]
    X0 = joint_rows(chain, x0, "x0", m)
    Q_ref = joint_rows(chain, q_ref, "q_ref", m)
    root, seed_value = root_words(seed)
    Q = np.full((m, chain.dof), np.nan)
    S = np.full((m, _solver.N_STATS), np.nan)
    for start in range(0, m, BATCH_CHUNK):
        stop = min(start + BATCH_CHUNK, m)
        part = slice(start, stop)
        Q[part], S[part], _ = _run(chain, rows[part], use_rot, tol, _part(X0, part),
                                _part(Q_ref, part), null_gain, root, max_failures,
                                parallel=stop - start > 1, first=start)
        if on_progress is not None:
            on_progress(stop, m)
    _rescue(chain, rows, use_rot, tol, X0, Q_ref, null_gain, root, max_failures, Q, S)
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
