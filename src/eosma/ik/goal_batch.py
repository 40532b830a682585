"""EOSMA-LM on goals for many targets at once: ``solve_ik_batch(robot, targets, goals=...)``,
in parallel over rows in compiled code (:func:`eosma.ik.goal_solver.solve_goals_many`).

``goals`` is one list for every row, or one list per row (the same kinds in the same order);
``targets`` (optional) gives each row its Pose or Position constraint ahead of them, ``q_ref``
(n,) or (M, n) a Displacement cost. The goal tables are (M, G, W): the shared goals are
encoded once and the targets' rows filled by array operations, so a batch pays no Python per
row. Row i draws from streams of its index alone, as :func:`eosma.solve_ik_batch` does.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np

from eosma.ik import goal_solver as gs
from eosma.ik._solver import NFEV, NOT_REACHED, STATUS, WITHIN
from eosma.ik.goal_solve import (
    _FROM,
    COST_GLOBAL_STARTS,
    DESCENDED,
    DESCENT_STEPS,
    EXACT_SOLUTIONS,
    GLOBAL_STARTS,
    STARTS,
    _budget,
    goal_list,
)
from eosma.ik.hybrid import NULL_GAIN, _check
from eosma.ik.result import IKBatchResult
from eosma.ik.starts import joint_rows, named, root_words
from eosma.ik.target import as_pose_rows
from eosma.kinematics import Chain
from eosma.objectives import goals as kinds
from eosma.objectives.goals.clearance import Clearance, clearance_of
from eosma.objectives.goals.layout import KIND, P0, POSE, POSITION, POSTURE, VEC, WEIGHT, width

BATCH_CHUNK = 4096


def shared_clearance(chain: Chain, goals):
    """(the collision record, the Clearance or None, its column) of one goal list or of
    per-row lists, which must share one Clearance object (its shapes and obstacles travel
    beside the tables, once for all rows)."""
    per_row = _rows_of(goals)
    rows = per_row if per_row is not None else [kinds.check_goals(() if goals is None
                                                                  else goals)]
    found = {id(c): c for r in rows for c in [clearance_of(r)] if c is not None}
    if len(found) > 1:
        raise ValueError("per-row goals must share one Clearance object (one scene for the "
                         "whole batch)")
    goal = next(iter(found.values()), None)
    if goal is None:
        return kinds.NO_COLLISION, None, -1
    k = next(i for i, g in enumerate(rows[0]) if isinstance(g, Clearance))
    return goal.arrays(chain), goal, k


def clearance_report(chain: Chain, goal, column: int, E: np.ndarray, S: np.ndarray):
    """Each row's (min_distance, closest pair) from the solver's E and S, or (None, None)."""
    if goal is None:
        return None, None
    labels = goal.model(chain).labels
    closest = [labels[int(c)] if 0 <= c < len(labels) else None for c in S[:, gs.CLOSEST]]
    return E[:, column, 1].copy(), closest


def _rows_of(goals) -> list[tuple[kinds.Goal, ...]] | None:
    """Per-row goal lists (a sequence of sequences of goals), or None for one shared list."""
    if isinstance(goals, Sequence) and goals and all(
            isinstance(g, Sequence) and not isinstance(g, str) for g in goals):
        rows = [kinds.check_goals(g) for g in goals]
        first = [type(g) for g in rows[0]]
        for i, r in enumerate(rows):
            if [type(g) for g in r] != first:
                raise ValueError(f"per-row goals must list the same kinds in the same order; "
                                 f"row {i} has {[type(g).__name__ for g in r]}, row 0 "
                                 f"{[t.__name__ for t in first]}")
        return rows
    return None


def tables(chain: Chain, targets, goals, mode, q_ref) -> tuple[np.ndarray, list[str],
                                                                list[str | None], list[bool]]:
    """The (M, G, W) goal tables, the goals' labels, each row's bad-target reason, and which
    goals are costs."""
    n = chain.dof
    per_row = _rows_of(goals)
    head: list[np.ndarray] = []
    bad: list[str | None] = []
    labels: list[str] = []
    cost: list[bool] = []
    m = None
    if targets is not None:
        rows, has_rotation, bad = as_pose_rows(targets)
        m = rows.shape[0]
        pose = has_rotation and mode != "position"
        if pose and rows.shape[1] > 1:
            raise ValueError("6-number paper poses name four rotations; with goals give the "
                             "ones you mean as 4×4 matrices")
        block = np.zeros((m, width(n)))
        block[:, KIND] = POSE if pose else POSITION
        block[:, WEIGHT] = 1.0
        if pose:
            block[:, P0:P0 + 12] = rows[:, 0].reshape(m, 12)
        else:
            block[:, P0:P0 + 3] = rows[:, 0, :, 3]
        head.append(block[:, None])
        labels.append("Pose" if pose else "Position")
        cost.append(False)
    if per_row is not None:
        if m is not None and len(per_row) != m:
            raise ValueError(f"goals has {len(per_row)} rows for {m} targets")
        m = len(per_row)
        body = np.stack([kinds.goal_table(r, chain.lower, chain.upper) for r in per_row])
        sample: tuple[kinds.Goal, ...] = per_row[0]
    else:
        sample = kinds.check_goals(() if goals is None else goals)
        if m is None:
            raise ValueError("give targets, or one list of goals per row")
        body = np.broadcast_to(kinds.goal_table(sample, chain.lower, chain.upper),
                               (m, len(sample), width(n)))
    head.append(body)
    labels += [g.label for g in sample]
    cost += [g.is_cost for g in sample]
    if q_ref is not None:
        ref = np.zeros((m, 1, width(n)))
        ref[:, 0, KIND], ref[:, 0, WEIGHT] = POSTURE, 1.0
        ref[:, 0, VEC:VEC + n] = q_ref
        ref[:, 0, VEC + n:VEC + 2 * n] = 1.0
        head.append(ref)
        labels.append("Displacement")
        cost.append(True)
    if not any(not c for c in cost):
        goal_list(chain, None, sample, mode, None)  # the error for goals without a constraint
    table = np.ascontiguousarray(np.concatenate(head, axis=1))
    table.setflags(write=False)
    return table, labels, bad or [None] * m, cost


def solve_batch(chain: Chain, targets, goals, *, mode=None, seed=None, tol=None, x0=None,
                q_ref=None, max_failures=None, exact_solutions=None,
                on_progress=None, descent: int = DESCENT_STEPS) -> IKBatchResult:
    """EOSMA-LM on goals for every row (see the module text), the finalists of a cost solve
    walking ``descent`` steps."""
    t0 = time.perf_counter()
    tol, max_failures, _ = _check(tol, max_failures, NULL_GAIN)
    m_rows = None if targets is None else len(as_pose_rows(targets)[0])
    Q_ref = joint_rows(chain, q_ref, "q_ref", m_rows) if q_ref is not None else None
    table, labels, bad, cost = tables(chain, targets, goals, mode, Q_ref)
    coll, clear, column = shared_clearance(chain, goals)
    column += 1 if clear is not None and targets is not None else 0
    m = table.shape[0]
    X0 = joint_rows(chain, x0 if x0 is not None else q_ref, "x0", m)
    root, seed_value = root_words(seed)
    starts = STARTS if max_failures is None else int(max_failures)
    exact = EXACT_SOLUTIONS if exact_solutions is None else int(exact_solutions)
    has_costs = any(cost)
    Q = np.full((m, chain.dof), np.nan)
    S = np.zeros((m, gs.N_STATS))
    E = np.zeros((m, table.shape[1], 2))
    args = (chain.frames, chain.joint_types, chain.lower, chain.upper)
    for start in range(0, m, BATCH_CHUNK):
        part = slice(start, min(start + BATCH_CHUNK, m))
        x0_part = X0[part] if X0.shape[0] > 1 else X0
        gs.solve_goals_many(*args, table[part], coll, tol, x0_part, named(chain), root, start,
                            _budget(starts, exact, 0, DESCENDED, descent), Q[part], S[part],
                            E[part])
        if on_progress is not None:
            on_progress(part.stop, m)
    ok_target = np.array([b is None for b in bad])
    reached = S[:, STATUS] != NOT_REACHED
    for rows, global_starts in ((~reached, GLOBAL_STARTS),
                                (reached if has_costs else ~ok_target, COST_GLOBAL_STARTS)):
        pending = np.flatnonzero(rows & ok_target)
        if pending.size and global_starts:
            gs.solve_goals_pending(*args, table, coll, tol, root, 0,
                                   _budget(starts, exact, global_starts, DESCENDED, descent),
                                   pending, Q, S, E)
    first = np.array(cost) | (np.arange(len(labels)) == column)  # a Clearance's: its error
    values = np.where(first[None, :], E[:, :, 0], E.max(axis=2))
    holds = (values <= tol) | np.array(cost)[None, :]
    success = holds.all(axis=1) & (S[:, WITHIN] == 1.0) & ok_target
    Q[~ok_target] = np.nan
    reasons: list[str] = []
    for i in range(m):
        why = bad[i]
        if why is not None:
            reasons.append(why)
        elif success[i]:
            reasons.append(f"every constraint within {tol:g}")
        else:
            k = int(np.argmax(np.where(np.array(cost), -np.inf, values[i])))
            reasons.append(f"{labels[k]} error {values[i, k]:.3g} not within {tol:g} after "
                           f"{int(S[i, gs.ATTEMPTS])} attempts")
    kinds_of = [_FROM.get(int(s), "") for s in S[:, STATUS]]
    dmin, closest = clearance_report(chain, clear, column, E, S)
    position = [k for k, lab in enumerate(labels) if lab in ("Pose", "Position")]
    return IKBatchResult(
        q=Q, success=success, reason=reasons,
        position_error=E[:, position, 0].max(axis=1) if position else np.full(m, np.nan),
        rotation_error=E[:, 0, 1] if labels and labels[0] == "Pose" else np.full(m, np.nan),
        nfev=S[:, NFEV].astype(np.int64), attempts=S[:, gs.ATTEMPTS].astype(np.int64),
        found_from=kinds_of, time_s=time.perf_counter() - t0, mode="goals", seed=seed_value,
        settings={"method": "EOSMA-LM", "mode": "goals", "tol": tol, "max_failures": starts,
                  "exact_solutions": exact, "goals": labels},
        goals=labels, goal_values=values, min_distance=dmin, closest=closest)
