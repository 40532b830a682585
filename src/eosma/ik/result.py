"""Result records of the IK solvers: one target (:class:`IKResult`), a batch
(:class:`IKBatchResult`) and a path (:class:`PathResult`). Errors in metres and radians."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


def _json_float(value: float | None) -> float | None:
    return None if value is None or not np.isfinite(value) else float(value)


def _pair(pair: tuple[str, str] | None) -> list[str] | None:
    return None if pair is None else list(pair)


NO_HISTORY = np.zeros(0)  # the history of a solve that keeps none (shared, read-only)
NO_HISTORY.setflags(write=False)


@dataclass
class IKResult:
    """Outcome of :func:`eosma.solve_ik`.

    ``time_s`` is the wall time of the whole call; ``kernel_time_s`` the part spent in the
    solver's kernels (for the metaheuristic methods: the summed run times). ``compiled`` is
    False when EOSMA-LM's local phase ran as its Python twin, as a process's first solves do
    (:mod:`eosma._tiers`: the same bits, slower). ``settings`` holds every setting the method
    ran with.
    """

    q: np.ndarray
    success: bool
    reason: str
    position_error: float
    orientation_error: float | None  # Eq. 30 Euler error; None in position mode
    rotation_error: float | None  # geodesic angle of R_targetᵀ·R; None without a target rotation
    fitness: float
    nfev: int
    nit: int
    restarts: int
    time_s: float
    method: str
    mode: str
    seed: int | None
    within_limits: bool
    history: np.ndarray = field(repr=False)
    run_fitness: list[float] = field(default_factory=list, repr=False)
    kernel_time_s: float = 0.0
    settings: dict[str, Any] = field(default_factory=dict, repr=False)
    found_from: str = ""  # EOSMA-LM: "x0", "q_ref", "named", "random", "global" or ""
    # The target rotation the answer reached: of an Eq. 26 triple's four, the nearest
    reached_rotation: np.ndarray | None = field(default=None, repr=False)
    compiled: bool = True
    # with goals: each goal's value at the answer (eosma.ik.goal_solve.GoalValue), in order
    goals: list[Any] | None = field(default=None, repr=False)
    # with a Clearance goal: the smallest signed distance (m) and its pair (link, obstacle or
    # link)
    min_distance: float | None = None
    closest: tuple[str, str] | None = None

    def as_dict(self, angle_unit: str = "rad") -> dict[str, Any]:
        """JSON-ready fields (``q`` in ``angle_unit``; errors always in m and rad)."""
        q = np.rad2deg(self.q) if angle_unit == "deg" else self.q
        return {
            "q": [float(v) for v in q], "angle_unit": angle_unit, "success": self.success,
            "reason": self.reason, "position_error": _json_float(self.position_error),
            "orientation_error": _json_float(self.orientation_error),
            "rotation_error": _json_float(self.rotation_error),
            "fitness": _json_float(self.fitness), "nfev": self.nfev, "nit": self.nit,
            "restarts": self.restarts, "time_s": self.time_s,
            "kernel_time_s": self.kernel_time_s, "method": self.method, "mode": self.mode,
            "seed": self.seed, "within_limits": self.within_limits,
            "found_from": self.found_from, "compiled": self.compiled,
            "reached_rotation": (None if self.reached_rotation is None
                                 else self.reached_rotation.tolist()),
            **({} if self.goals is None else {"goals": [g.as_dict() for g in self.goals]}),
            **({} if self.min_distance is None else
               {"min_distance": _json_float(self.min_distance),
                "closest": _pair(self.closest)}),
        }


@dataclass
class IKBatchResult:
    """Outcome of :func:`eosma.solve_ik_batch`: one row per target."""

    q: np.ndarray  # (M, n) rad (NaN rows for bad targets)
    success: np.ndarray  # (M,) bool
    reason: list[str]
    position_error: np.ndarray  # (M,) m
    rotation_error: np.ndarray  # (M,) rad (NaN in position mode)
    nfev: np.ndarray  # (M,) int
    attempts: np.ndarray  # (M,) int
    found_from: list[str]
    time_s: float  # wall time of the whole call
    mode: str
    seed: int | None
    method: str = "EOSMA-LM"
    settings: dict[str, Any] = field(default_factory=dict, repr=False)
    # which of a row's target rotations was reached (0 … 3 for Eq. 26 poses; −1: none)
    rotation_index: np.ndarray | None = field(default=None, repr=False)
    # with goals: their labels, and (M, G) each row's values (a constraint's error, a cost's
    # value in its own sense)
    goals: list[str] | None = field(default=None, repr=False)
    goal_values: np.ndarray | None = field(default=None, repr=False)
    # with a Clearance goal: each row's smallest signed distance (M,) m and its pair
    min_distance: np.ndarray | None = field(default=None, repr=False)
    closest: list[tuple[str, str] | None] | None = field(default=None, repr=False)

    def __len__(self) -> int:
        return int(self.q.shape[0])

    @property
    def solve_rate(self) -> float:
        """Targets solved per second of wall time."""
        return len(self) / self.time_s if self.time_s > 0 else float("inf")

    def rows(self, angle_unit: str = "rad") -> list[dict[str, Any]]:
        """One JSON-ready dict per target."""
        q = np.rad2deg(self.q) if angle_unit == "deg" else self.q
        return [{"index": i, "q": [_json_float(v) for v in q[i]], "angle_unit": angle_unit,
                 "success": bool(self.success[i]), "reason": self.reason[i],
                 "position_error": _json_float(self.position_error[i]),
                 "rotation_error": _json_float(self.rotation_error[i]),
                 "nfev": int(self.nfev[i]), "attempts": int(self.attempts[i]),
                 "found_from": self.found_from[i],
                 **({} if self.goals is None or self.goal_values is None else
                    {"goals": self.goals,
                     "goal_values": [_json_float(v) for v in self.goal_values[i]]}),
                 **({} if self.min_distance is None or self.closest is None else
                    {"min_distance": _json_float(self.min_distance[i]),
                     "closest": _pair(self.closest[i])})}
                for i in range(len(self))]


@dataclass
class Discontinuity:
    """A place where a path leaves its branch: pose ``index`` and why."""

    index: int
    reason: str


@dataclass
class Reconfiguration:
    """A joint step over its limit at pose ``index`` (from pose index − 1; pose 0: from q0):
    ``step`` (n,) the joint change (rad) and why no chain under the limits was found."""

    index: int
    step: np.ndarray
    reason: str

    def as_dict(self) -> dict[str, Any]:
        return {"index": self.index, "step_rad": [float(v) for v in self.step],
                "reason": self.reason}


@dataclass
class PathResult:
    """Outcome of :func:`eosma.solve_path`: one row per pose, in order."""

    q: np.ndarray  # (K, n) rad
    success: np.ndarray  # (K,) bool
    position_error: np.ndarray  # (K,) m
    rotation_error: np.ndarray  # (K,) rad (NaN in position mode)
    steps: np.ndarray  # (K,) largest joint change from the previous pose (pose 0: from q0), rad
    discontinuities: list[Discontinuity]
    time_s: float
    mode: str
    seed: int | None
    settings: dict[str, Any] = field(default_factory=dict, repr=False)
    # with goals: their labels, and (K, G) each pose's values, as IKBatchResult's
    goals: list[str] | None = field(default=None, repr=False)
    goal_values: np.ndarray | None = field(default=None, repr=False)
    # with a Clearance goal: each pose's smallest signed distance (K,) m and its pair
    min_distance: np.ndarray | None = field(default=None, repr=False)
    closest: list[tuple[str, str] | None] | None = field(default=None, repr=False)
    # steps over the step limits (dt × velocity limits, max_step, or 7°), by pose
    reconfigurations: list[Reconfiguration] = field(default_factory=list)
    stage: str = "greedy"  # "greedy" (the greedy pass, smoothed) or "global"
    # with dt: time stamps (K,) s, joint velocities and accelerations (K, n) rad/s, rad/s²
    t: np.ndarray | None = field(default=None, repr=False)
    qd: np.ndarray | None = field(default=None, repr=False)
    qdd: np.ndarray | None = field(default=None, repr=False)

    def timed(self, dt: float | None) -> PathResult:
        """Set ``t``, ``qd``, ``qdd`` for poses ``dt`` s apart (None: leave them None).
        Finite differences of q: second-order central ones inside, second-order one-sided
        ones at both ends (:func:`numpy.gradient`, ``edge_order=2``; first-order for fewer
        than 3 poses), q̈ the same differences of q̇. A pose not reached (NaN) makes its
        neighbours' values NaN."""
        if dt is None:
            return self
        k = self.q.shape[0]
        self.t = np.arange(k) * float(dt)
        if k < 2:
            self.qd = self.qdd = np.zeros_like(self.q)
            return self
        step = float(dt)
        if k >= 3:
            self.qd = np.gradient(self.q, step, axis=0, edge_order=2)
            self.qdd = np.gradient(self.qd, step, axis=0, edge_order=2)
        else:
            self.qd = np.gradient(self.q, step, axis=0, edge_order=1)
            self.qdd = np.gradient(self.qd, step, axis=0, edge_order=1)
        return self

    @property
    def max_step(self) -> float:
        """The largest joint change between consecutive poses (rad)."""
        return float(np.nanmax(self.steps)) if self.steps.size else 0.0

    @property
    def continuous(self) -> bool:
        return not self.discontinuities and bool(np.all(self.success))
