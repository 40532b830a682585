"""A Pareto front of exact IK solutions: two costs traded against each other while every
constraint holds to ``tol`` (``pareto_ik(robot, target, costs=[c1, c2], goals=[...])``).

Each point of the front is an EOSMA-LM goal solve of the constraints with the scalarised
cost w·c1/s1 + (1 − w)·c2/s2, for ``points`` weights w spread over [0, 1]; s_k is cost k's
spread between the two ends of the front (each cost alone, the best of many exact
solutions), so that the weights spread the points whatever the costs' units. The points come
two ways: each weight solved afresh (all of them in one parallel batch,
:mod:`eosma.ik.goal_batch`), and each weight walked from the previous weight's answer, from
either end (a continuation along a self-motion branch, which a fresh solve would leave for
another branch). A weighted sum stops only on the front's convex part, so a fill follows
(:func:`_fill`): the joints between consecutive members taken onto the constraints, and
random joints likewise. Every answer meets the constraints to ``tol`` or is left out; the
front keeps the non-dominated ones, of near-equal points (within 1e-9 relative) the first.

What the fill adds (``benchmarks/check_goal_front_fill.py``: 20 random poses per arm,
Manipulability against Displacement, each front against the union of it and 200 exact
solutions from random starts, by their hypervolume):
the front's least share of the union's went from 0.976 to 0.997 on the iiwa14 and 0.985 to
0.988 on the xArm7, and stayed 0.938 on the Panda (one pose's best stretch lies on a branch
neither finds), its median there from 0.9978 to 0.9997; fronts with ≥ 10 non-dominated
members from 18 to 19 of 20 on the Panda (the 20th is one point: none of the 200 is
non-dominated beside it) and the iiwa14, 20 on the xArm7; the median members from 40 to 60, 34
to 44 and 48 to 61, for 3–13 % more time.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from eosma.ik import goal_solve
from eosma.ik.goal_batch import solve_batch
from eosma.ik.starts import root_words
from eosma.kinematics import Chain
from eosma.objectives import goals as kinds
from eosma.objectives.goals.table import values_at

POINTS = 24
# the walks' steps (goal_solve's default is 25): on 20 Panda fronts (Manipulability against
# Displacement) 25 steps left three fronts with fewer members than 100 steps (5 against 52,
# 24 against 36, 28 against 54) for a median 0.22 s against 0.31 s a front
DESCENT_STEPS = 100
FILL_STEP, FILL_MAX, FILL_RANDOM = 0.05, 16, 32  # _fill's points
FILL_STREAM = 0x46494C4C  # spawn key of _fill's random joints ("FILL")


@dataclass
class GoalFront:
    """The non-dominated exact solutions, by the first cost's value (each cost's value in its
    own sense: ``senses``)."""

    q: np.ndarray  # (K, n)
    F: np.ndarray  # (K, 2) the two costs' values
    costs: list[str]
    senses: list[str]
    weights: np.ndarray  # (K,) the w of each point (NaN: a point of the fill, no weight)
    time_s: float
    seed: int | None
    settings: dict[str, Any]

    def as_dict(self, angle_unit: str = "rad") -> dict[str, Any]:
        q = np.rad2deg(self.q) if angle_unit == "deg" else self.q
        return {"front": [{"q": [float(v) for v in qi], "costs": [float(v) for v in f],
                           "weight": None if np.isnan(w) else float(w)}
                          for qi, f, w in zip(q, self.F, self.weights, strict=True)],
                "costs": self.costs, "senses": self.senses, "time_s": self.time_s,
                "seed": self.seed, "angle_unit": angle_unit}


def pareto_goals(chain: Chain, target, costs, goals=(), *, seed=None, tol=None,
                 points: int = POINTS, mode=None) -> GoalFront:
    """See the module text."""
    t0 = time.perf_counter()
    pair = kinds.check_goals(costs)
    if len(pair) != 2 or not all(c.is_cost for c in pair):
        raise ValueError("costs must be two cost goals (Posture, Displacement, LimitMargin, "
                         "Manipulability), e.g. [goals.Manipulability(), "
                         "goals.Displacement(q_from)]")
    constraints = kinds.check_goals(goals)
    if any(g.is_cost for g in constraints):
        raise ValueError("pareto_ik's goals are its constraints; give the costs as costs=")
    if not isinstance(points, int) or isinstance(points, bool) or points < 2:
        raise ValueError(f"points must be an integer ≥ 2, got {points!r}")
    if seed is None:  # one drawn seed for every solve below, reported
        _, seed = root_words(None)
    targets = None if target is None else [target]
    ends = solve_batch(chain, targets * 2 if targets else None,
                       [[*constraints, pair[0], pair[1].weighted(1e-12)],
                        [*constraints, pair[0].weighted(1e-12), pair[1]]], seed=seed, tol=tol,
                       mode=mode, descent=DESCENT_STEPS)
    if not ends.success.all():
        raise ValueError(f"no exact solution of the constraints: {ends.reason[0]}")
    sign = np.array([-1.0 if c.sense == "max" else 1.0 for c in pair])
    end_values = _values(ends)
    spread = np.abs(end_values[0, -2:] - end_values[1, -2:])
    spread = np.where(spread > 0, spread, 1.0)
    w = np.linspace(0.0, 1.0, points)
    rows = [[*constraints, pair[0].weighted(max(wi, 1e-12) / spread[0]),
             pair[1].weighted(max(1.0 - wi, 1e-12) / spread[1])] for wi in w]
    res = solve_batch(chain, targets * points if targets else None, rows, seed=seed, tol=tol,
                      mode=mode, descent=DESCENT_STEPS)
    found_q, found_f, found_w = ([res.q[res.success]], [_values(res)[res.success][:, -2:]],
                                 [w[res.success]])
    for end, order in ((0, range(points)), (1, range(points - 1, -1, -1))):
        prev = ends.q[1 - end]  # the end where c2 (w = 0) or c1 (w = 1) is least
        for i in order:
            walk = goal_solve.solve(chain, target, rows[i], mode=mode, seed=seed,
                                    tol=res.settings["tol"], x0=prev, q_ref=None, starts=1,
                                    exact=1, descent=DESCENT_STEPS)
            if walk.success and walk.goals is not None:
                prev = walk.q
                found_q.append(walk.q[None])
                found_f.append(np.array([[walk.goals[-2].value, walk.goals[-1].value]]))
                found_w.append(np.array([w[i]]))
    Q, F, W = np.vstack(found_q), np.vstack(found_f), np.concatenate(found_w)
    fill_q, fill_f = _fill(chain, targets, constraints, pair, Q, F * sign, seed, tol, mode)
    Q, F = np.vstack([Q, fill_q]), np.vstack([F, fill_f])
    W = np.concatenate([W, np.full(len(fill_q), np.nan)])
    idx = _front_order(F * sign, F[:, 0])
    return GoalFront(q=Q[idx], F=F[idx], costs=[c.label for c in pair],
                     senses=[c.sense for c in pair], weights=W[idx],
                     time_s=time.perf_counter() - t0, seed=res.seed,
                     settings={"points": points, "tol": res.settings["tol"],
                               "constraints": [g.label for g in constraints]})


def _fill(chain: Chain, targets, constraints, pair, Q: np.ndarray, F: np.ndarray, seed, tol,
          mode) -> tuple[np.ndarray, np.ndarray]:
    """More exact candidates, with their two costs' values: the joints between consecutive
    members of the front so far (F minimised), every :data:`FILL_STEP` rad of the larger
    joint gap (at most :data:`FILL_MAX` per gap), and :data:`FILL_RANDOM` uniform random
    joints (a stream of their own), each taken onto the constraints by LM from there (one
    parallel batch). A weighted sum stops only on the front's convex part; points between
    two members fill a concave stretch of their branch, and the random ones other branches."""
    starts: list[np.ndarray] = []
    for a, b in itertools.pairwise(_front_order(F, F[:, 0])):
        k = min(int(np.abs(Q[b] - Q[a]).max() / FILL_STEP), FILL_MAX)
        starts.extend((1.0 - t) * Q[a] + t * Q[b] for t in np.arange(1, k + 1) / (k + 1))
    words, _ = root_words(seed)
    rng = np.random.default_rng(np.random.SeedSequence([int(w) for w in words],
                                                       spawn_key=(FILL_STREAM,)))
    X0 = np.vstack([*starts, chain.random_q(rng, FILL_RANDOM)])
    res = solve_batch(chain, targets * len(X0) if targets else None, list(constraints),
                      x0=X0, max_failures=1, seed=seed, tol=tol, mode=mode)
    found = res.q[res.success]
    values = np.zeros((len(found), 2, 2))
    table = kinds.goal_table(pair, chain.lower, chain.upper)
    values_at(chain.frames, chain.joint_types, chain.lower, chain.upper, table, found, values)
    return found, values[:, :, 0]


def _values(res) -> np.ndarray:
    """A goal batch's (M, G) goal values."""
    assert res.goal_values is not None  # a goal batch has them
    return res.goal_values


def _front_order(F: np.ndarray, key: np.ndarray) -> np.ndarray:
    """The rows of F (minimised) that :func:`_non_dominated` keeps, in the order of key."""
    keep = _non_dominated(F)
    return np.flatnonzero(keep)[np.argsort(key[keep], kind="stable")]


def _non_dominated(F: np.ndarray) -> np.ndarray:
    """Which rows of F (minimised) no other row dominates; of near-equal rows (within 1e-9
    of each column's scale) the first."""
    keep = np.ones(F.shape[0], dtype=bool)
    eps = 1e-9 * np.maximum(np.abs(F).max(axis=0), 1e-300)
    for i in range(F.shape[0]):
        better = np.all(F[i] + eps >= F, axis=1) & np.any(F[i] - eps > F, axis=1)
        same = np.all(np.abs(F - F[i]) <= eps, axis=1)
        same[i:] = False
        keep[i] = not (better.any() or same.any())
    return keep
