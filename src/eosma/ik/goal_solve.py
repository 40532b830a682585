"""EOSMA-LM on goals (:mod:`eosma.goals`): ``solve_ik(robot, target, goals=[...])``.

A target given as today becomes a :class:`~eosma.goals.Pose` or
:class:`~eosma.goals.Position` constraint ahead of the goals, and a ``q_ref`` a
:class:`~eosma.goals.Displacement` cost (the closest solution). Compiled in
:mod:`eosma.ik.goal_solver`: projected LM on the stacked constraint rows from ``x0`` (or
``q_ref``), the named configurations, the middle of the limits and uniform random starts;
without costs the first exact start ends the search; with costs the :data:`DESCENDED` least
costly of :data:`EXACT_SOLUTIONS` exact solutions walk a short way down the costs in the
constraints' null space, the best two to the end, and the least costly walk is returned.
When no start reaches the constraints, :data:`GLOBAL_STARTS` EOSMA runs on the goals'
fitness follow (compiled on first need), as in EOSMA-LM; with costs,
:data:`COST_GLOBAL_STARTS` run beside the random starts' solutions.

Why no EOSMA runs with costs (``benchmarks/bench_goal_starts.py``, 20 random exact Panda
poses, the three rules alternated pose by pose): 4 EOSMA runs (N = 20, 30 iterations) added
to the default made each call 2.1–2.4× as long; at that time, more random exact solutions and
walks instead gave the best value on 100 % (Manipulability) and 90 % (LimitMargin) of poses,
the EOSMA runs on 95 % and 65 %, the default alone on 95 % and 55 %. So random starts come
first here, and EOSMA's global phase is the fallback for goals no start reaches (it reached
every one of 12 Position + Axis targets that a single random start missed).

Costs against the best of 200 exact solutions from random starts (``MULTISTART-LM``, other
seeds), 12 Panda poses, LimitMargin: 4 full walks of 32 solutions ended at 0.95–0.997 of it
on 2 poses (the best branch's solutions were not among the 4 least costly before walking);
16 short walks and 2 full ones reach at least it on all 12.

How far the walks go (an A/B script, 30 random exact poses each of the Panda and the iiwa14,
Manipulability and LimitMargin, the rules alternated pose by pose on a busy 2-core machine,
against the best of 200 random exact solutions; before the damping of
``goal_lm.ERROR_DAMPING``): :data:`DESCENT_STEPS` 25 instead of
100 (16 walks of 6 steps and 2 of 25, instead of 25 and 100) left the share of poses at
least that best (at 1e-6 relative) unchanged in all four cases (100, 93.3, 96.7 and 93.3 %;
the mean value ratio equal to 1e-6) and cut the median call by 15–40 % (Panda
Manipulability 19.5 → 11.9 ms under that load, 6.1 → 3.8 ms on a quieter machine). At 1e-9
relative one case fell (iiwa14 Manipulability 93.3 → 86.7 %: two walks stopped within 1e-6
of the optimum). LimitMargin's misses (min ratio 0.85) are branches the 32 solutions did not
reach; a start at the middle of the limits did not find them either.
"""

from __future__ import annotations

import math
import time
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from eosma.checks import Param
from eosma.collision.distance import NO_COLLISION
from eosma.ik import goal_solver as gs
from eosma.ik._solver import (
    FROM_GLOBAL,
    FROM_NAMED,
    FROM_RANDOM,
    FROM_X0,
    NFEV,
    NOT_REACHED,
    STATUS,
    WITHIN,
)
from eosma.ik.result import NO_HISTORY, IKResult
from eosma.ik.starts import joint_rows, named, root_words
from eosma.ik.target import as_target, pose_matrix_problem
from eosma.kinematics import Chain, _kernels
from eosma.objectives import goals as kinds
from eosma.objectives.goals.clearance import clearance_of
from eosma.objectives.goals.layout import PLACING, POSE, TURNING

NAME = "EOSMA-LM"
STARTS = 78  # random starts at most (EOSMA-LM's max_failures)
EXACT_SOLUTIONS = 32  # with costs: exact solutions collected
DESCENDED = 16  # of which the least costly walk down the costs (the best 2 to the end)
LM_STEPS = 30
DESCENT_STEPS = 25  # the finalists' walk; the 16 first walks take a quarter (see above)
GLOBAL_STARTS = 20  # EOSMA runs when no start reached the constraints (EOSMA-LM's budget)
COST_GLOBAL_STARTS = 0  # EOSMA runs beside the exact solutions of random starts, with costs
GLOBAL_POP, GLOBAL_ITERS, LONG_LM_STEPS = 20, 30, 300
_FROM = {FROM_X0: "x0", FROM_NAMED: "named", gs.FROM_MIDDLE: "middle", FROM_RANDOM: "random",
         FROM_GLOBAL: "global"}
_STARTS = Param(STARTS, 1, 10**6, integer=True)
_EXACT = Param(EXACT_SOLUTIONS, 1, 10**6, integer=True)


class GoalValue(NamedTuple):
    """One goal at the answer: a constraint's error (m or rad; a Pose's larger of its two,
    both in ``errors``) and whether it holds to ``tol``, or a cost's value (in its own
    sense: ``goal.sense``) with ``holds`` None. (A NamedTuple: immutable, and made in a
    third of a frozen dataclass's time, once per goal and call.)"""

    goal: kinds.Goal
    value: float
    holds: bool | None
    errors: tuple[float, ...]

    def as_dict(self) -> dict:
        return {"goal": self.goal.label, "role": "cost" if self.goal.is_cost else "constraint",
                "value": self.value, "holds": self.holds, "errors": list(self.errors),
                "unit": self.goal.unit, "sense": self.goal.sense or None}


def target_goal(target, mode: str | None) -> kinds.Goal:
    """The constraint a target given as today stands for: Pose, or Position."""
    if type(target) is np.ndarray and target.shape == (4, 4) and target.dtype == np.float64:
        # as as_target checks it (without its Eq. 26 angles), compiled: goals run compiled
        problem = pose_matrix_problem(target, _kernels.pose_fault)
        if problem is not None:
            raise ValueError(f"target matrix: {problem}")
        return kinds.Position(target[:3, 3].copy()) if mode == "position" else kinds.Pose(
            target.copy())
    tgt = as_target(target)
    if not tgt.has_orientation or mode == "position":
        return kinds.Position(tgt.position)
    if tgt.rotations is not None and tgt.rotations.shape[0] > 1:
        raise ValueError("a 6-number paper pose names four rotations; with goals give the one "
                         "you mean as a 4×4 matrix or an eosma.Pose")
    return kinds.Pose(tgt.matrix)


def goal_list(chain: Chain, target, goals, mode: str | None, q_ref) -> tuple[kinds.Goal, ...]:
    """The goals a call stands for: the target's constraint, the goals, q_ref's cost."""
    listed = kinds.check_goals(() if goals is None else goals)
    if target is not None:
        listed = (target_goal(target, mode), *listed)
    if q_ref is not None:
        listed = (*listed, kinds.Displacement(chain.check_q(q_ref, name="q_ref", ndim=1)))
    if not any(not g.is_cost for g in listed):
        raise ValueError("goals need a constraint to reach: give a target or a goal such as "
                         "goals.Position, goals.Pose or goals.Axis")
    return listed


@lru_cache(maxsize=64)
def _budget(starts: int, exact: int, global_starts: int, descended: int,
            descent: int = DESCENT_STEPS) -> np.ndarray:
    budget = np.zeros(gs.N_BUDGET, dtype=np.int64)
    budget[gs.B_STARTS], budget[gs.B_EXACT] = starts, exact
    budget[gs.B_STEPS], budget[gs.B_DESCENT] = LM_STEPS, descent
    budget[gs.B_DESCENDED] = descended
    budget[gs.B_GLOBAL], budget[gs.B_POP] = global_starts, GLOBAL_POP
    budget[gs.B_ITERS], budget[gs.B_LONG_STEPS] = GLOBAL_ITERS, LONG_LM_STEPS
    budget.setflags(write=False)
    return budget


class Report(NamedTuple):
    """:func:`report`'s answer: each goal's value, whether every constraint holds, the
    largest position error (m; NaN without a placing goal) and rotation error (rad; None
    without a turning one)."""

    values: list[GoalValue]
    holds: bool
    position_error: float
    rotation_error: float | None


def report(goals: tuple[kinds.Goal, ...], values: np.ndarray, tol: float) -> Report:
    """Each goal's value from the solver's (G, 2) record of them at the answer
    (:func:`~eosma.objectives.goals.table.goal_values`), and the summary of them."""
    out = []
    holds, position, rotation = True, None, None
    for g, (a, b) in zip(goals, values.tolist(), strict=True):
        if g.is_cost:
            out.append(GoalValue(g, a, None, (a,)))
            continue
        kind = g.kind
        if kind == POSE:
            worst = max(a, b) if math.isfinite(a) and math.isfinite(b) else math.inf
            errs: tuple[float, ...] = (a, b)
        else:
            worst = a if math.isfinite(a) else math.inf
            errs = (a,)
        ok = worst <= tol
        holds = holds and ok
        out.append(GoalValue(g, worst, ok, errs))
        if kind in PLACING and (position is None or errs[0] > position):  # as max() does
            position = errs[0]
        if kind in TURNING and (rotation is None or errs[-1] > rotation):
            rotation = errs[-1]
    return Report(out, holds, math.nan if position is None else position, rotation)


@lru_cache(maxsize=256)
def _reached(tol: float, status: int) -> str:
    """A success's reason (formatted once per tol and start kind)."""
    return f"every constraint within {tol:g} (from {_FROM[status]})"


def closest_pair(goals, chain: Chain, values: np.ndarray, closest: float):
    """(min_distance, closest pair) of the Clearance among ``goals`` from a solver's
    (G, 2) values and its CLOSEST stat; (None, None) without one."""
    goal = clearance_of(goals)
    if goal is None:
        return None, None
    k = next(i for i, g in enumerate(goals) if g is goal)
    labels = goal.model(chain).labels
    return float(values[k, 1]), labels[int(closest)] if 0 <= closest < len(labels) else None


def why_not(value: GoalValue, dmin, pair, attempts: int, tol: float) -> str:
    """The reason of a failed solve, from its worst goal."""
    if isinstance(value.goal, kinds.Clearance):
        where = f" ({pair[0]} – {pair[1]})" if pair else ""
        return (f"Clearance: smallest distance {dmin:.3g} m{where} below the margin "
                f"{value.goal.margin:g} m after {attempts} attempts")
    return (f"{value.goal.label} error {value.value:.3g} not within {tol:g} after "
            f"{attempts} attempts")


def solve(chain: Chain, target, goals, *, mode, seed, tol: float, x0, q_ref,
          starts: int | None = None, exact: int | None = None,
          descent: int = DESCENT_STEPS) -> IKResult:
    """EOSMA-LM on ``goals`` (and the target's constraint), the finalists walking ``descent``
    steps; ``time_s`` is set by the caller."""
    listed = goal_list(chain, target, goals, mode, q_ref)
    clearance = clearance_of(listed)
    coll = NO_COLLISION if clearance is None else clearance.arrays(chain)
    starts = STARTS if starts is None else int(_STARTS.check(starts, "max_failures"))
    exact = EXACT_SOLUTIONS if exact is None else int(_EXACT.check(exact, "exact_solutions"))
    table = kinds.goal_table(listed, chain.lower, chain.upper)
    has_costs = any([g.is_cost for g in listed])  # a list: cheaper than a generator here
    start = joint_rows(chain, x0 if x0 is not None else q_ref, "x0")
    root, seed_value = root_words(seed)
    q, stats = np.empty(chain.dof), np.zeros(gs.N_STATS)
    errors = np.zeros((len(listed), 2))
    head = (chain.frames, chain.joint_types, chain.lower, chain.upper, table, *coll, tol)
    t0 = time.perf_counter()
    gs.solve_one(*head, start[0] if start.shape[0] else start.ravel(), named(chain), root,
                 _budget(starts, exact, 0, DESCENDED, descent), q, stats, errors)
    reached = stats[STATUS] != NOT_REACHED
    global_starts = COST_GLOBAL_STARTS if has_costs and reached else GLOBAL_STARTS
    if global_starts and (has_costs or not reached):
        gs.solve_one_global(*head, root, _budget(starts, exact, global_starts, DESCENDED,
                                                 descent), q, stats, errors)
    kernel_time = time.perf_counter() - t0
    values, holds, position_error, rotation_error = report(listed, errors, tol)
    st = stats.tolist()  # Python floats: cheaper to read than NumPy scalars
    within = st[WITHIN] != 0.0
    success = within and holds
    attempts, found, status = int(st[gs.ATTEMPTS]), int(st[gs.EXACT]), int(st[STATUS])
    if success:
        reason = _reached(tol, status)
        if has_costs:
            reason += f"; the least cost of {found} exact solution{'s' * (found != 1)}"
    dmin, pair = (None, None) if clearance is None else \
        closest_pair(listed, chain, errors, st[gs.CLOSEST])
    if not success:
        worst = max((v for v in values if v.holds is False), key=lambda v: v.value)
        reason = why_not(worst, dmin, pair, attempts, tol)
    return IKResult(
        q=q, success=success, reason=reason, position_error=position_error,
        orientation_error=None, rotation_error=rotation_error, fitness=st[gs.COST],
        nfev=int(st[NFEV]), nit=int(st[NFEV]),
        restarts=max(attempts - 1, 0), time_s=kernel_time, method=NAME, mode="goals",
        seed=seed_value, within_limits=within, history=NO_HISTORY,
        kernel_time_s=kernel_time, compiled=True,
        settings={"method": NAME, "mode": "goals", "tol": tol, "max_failures": starts,
                  "exact_solutions": exact, "descended": DESCENDED, "lm_steps": LM_STEPS,
                  "descent_steps": descent, "global_starts": global_starts,
                  "goals": [g.label for g in listed]},
        found_from=_FROM.get(status, ""), goals=values, min_distance=dmin,
        closest=pair)
