"""`pareto_ik`: the bi-objective IK of the paper (f1 position, f2 posture) as a Pareto front."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from eosma.checks import real_array
from eosma.ik.front_polish import front_weights, polish_front
from eosma.ik.paper_rule import seed_sequence
from eosma.ik.target import as_target, ik_problem
from eosma.kinematics import Chain, get_robot
from eosma.optim import minimize_multi
from eosma.optim.indicators import hypervolume, knee_point
from eosma.optim.pareto import archive_update
from eosma.optim.rng import stream_state
from eosma.paper import MO_ARCHIVE, MO_BUDGET

HYBRID = "MOEOSMA-LM"  # eosma's hybrid: MOEOSMA, then the front polish
HYBRID_BASE = "MOEOSMA"
POLISH_ITERATIONS = 100  # trial steps per archive member

# The paper's desired poses (m, rad) and their HV reference points ("Multi objective
# optimization"); P1 is printed with five numbers and read as (−25, 100, 50, 0, 0, 0) cm/deg.
PAPER_POSES = {
    "P1": (np.array([-0.25, 1.0, 0.5, 0.0, 0.0, 0.0]), (2.088567, 2.466816)),
    "P2": (np.array([0.5, -0.25, 0.75, 0.0, 0.0, 0.0]), (1.695669, 2.524178)),
}


@dataclass
class ParetoResult:
    """Final archive of a multi-objective IK run, sorted by position error."""

    q: np.ndarray  # (K, n) joint vectors
    F: np.ndarray  # (K, 2) position error (m), orientation error (rad)
    knee: int
    hypervolume: float | None
    ref: tuple[float, float] | None
    metric: str
    method: str
    nfev: int
    time_s: float
    seed: int | None

    def as_dict(self, angle_unit: str = "rad") -> dict[str, Any]:
        conv = np.rad2deg if angle_unit == "deg" else (lambda v: v)
        front = [{"q": [float(v) for v in conv(q)], "position_error": float(f[0]),
                  "orientation_error": float(f[1])} for q, f in zip(self.q, self.F, strict=True)]
        return {"front": front, "knee": self.knee, "hypervolume": self.hypervolume,
                "ref": None if self.ref is None else list(self.ref), "metric": self.metric,
                "method": self.method, "nfev": self.nfev, "time_s": self.time_s,
                "seed": self.seed, "angle_unit": angle_unit}


def paper_reference_point(chain: Chain, target) -> tuple[float, float] | None:
    """The paper's HV reference point when ``target`` is its P1 or P2 on its arm."""
    if chain.name != "paper7dof":
        return None
    tgt = as_target(target)
    if tgt.euler is None:
        return None
    vec = np.concatenate([tgt.position, tgt.euler])
    for pose, ref in PAPER_POSES.values():
        if np.allclose(vec, pose, atol=1e-9):
            return ref
    return None


def _reference_point(ref) -> tuple[float, float]:
    """``ref`` as (position error m, orientation error rad): two finite positive numbers, or a
    clear error before any run."""
    point = real_array(ref, "ref").reshape(-1)
    if point.shape != (2,) or not np.all(point > 0):
        raise ValueError(f"ref must be two positive numbers (position error in m, orientation "
                         f"error in rad), got {ref!r}")
    return float(point[0]), float(point[1])


def pareto_ik(
    robot: str | Chain,
    target=None,
    *,
    costs=None,
    goals=(),
    method: str = HYBRID,
    metric: str = "euler",
    seed: int | None = None,
    ref: tuple[float, float] | None = None,
    pop_size: int = MO_BUDGET[0],
    max_iter: int = MO_BUDGET[1],
    archive_size: int = MO_ARCHIVE,
    **params: Any,  # the algorithm's parameters (minimize_multi takes other keywords too)
) -> ParetoResult:
    """Pareto front of (position error, orientation error) for a pose ``target``.

    ``metric="euler"`` is the paper's Eq. 30 posture error, ``"geodesic"`` the rotation angle.
    The hypervolume uses ``ref``, or the paper's reference point for its poses P1 and P2.

    ``method="MOEOSMA-LM"`` (the default) is eosma's hybrid, not the paper's (that is
    ``method="MOEOSMA"``): the MOEOSMA run (same settings, its own seed stream) is followed by
    a weighted least-squares polish (:mod:`eosma.ik.front_polish`) of every archive member
    and of ``archive_size`` random joint vectors (weights μ log-spaced over [1e-3, 1e3], so
    that a basin the archive missed, an exact solution above all, is still found); the
    polished points are merged into the archive by the same update rules (steps 1–5). Its
    ``nfev`` adds, per polished point, its start, each trial step and its final scoring
    (Jacobians are not counted); its ``time_s`` adds the polish.

    With ``costs`` (two cost goals of :mod:`eosma.goals`, e.g. ``[goals.Manipulability(),
    goals.Displacement(q_from)]``), the front trades them against each other over exact
    solutions instead: the target's Pose or Position constraint and ``goals`` hold to 1e-9 at
    every point (:mod:`eosma.ik.goal_front`; a :class:`~eosma.ik.goal_front.GoalFront`).
    """
    chain = get_robot(robot)
    if costs is not None:
        if method != HYBRID or params:
            raise ValueError("a front of costs is EOSMA-LM's (goal solves); it takes seed, "
                             "not method or an algorithm's parameters")
        from eosma.ik.goal_front import pareto_goals  # loaded with goals

        return pareto_goals(chain, target, costs, goals, seed=seed)  # type: ignore[return-value]
    if target is None:
        raise ValueError("pareto_ik needs a target pose (or costs= for a front of goals)")
    tgt = as_target(target)
    ref = None if ref is None else _reference_point(ref)
    problem = ik_problem(chain, tgt, mode="biobjective", metric=metric)
    root, seed = seed_sequence(seed)  # a drawn seed is reported, so the run can be repeated
    hybrid = isinstance(method, str) and method.upper() == HYBRID
    if hybrid:
        global_seed, merge_seed = root.spawn(2)
        res = minimize_multi(problem, HYBRID_BASE, seed=global_seed, pop_size=pop_size,
                             max_iter=max_iter, archive_size=archive_size, **params)
        X, F, nfev, elapsed = _polish_archive(chain, tgt, problem, metric == "euler", res.X,
                                              res.F, res.settings["archive_size"], merge_seed)
        name, nfev, time_s = HYBRID, res.nfev + nfev, res.time_s + elapsed
    else:
        res = minimize_multi(problem, method, seed=root, pop_size=pop_size,
                             max_iter=max_iter, archive_size=archive_size, **params)
        X, F, name, nfev, time_s = res.X, res.F, res.method, res.nfev, res.time_s
    order = np.argsort(F[:, 0], kind="stable")
    q, F = X[order], F[order]
    if ref is None and metric == "euler":
        ref = paper_reference_point(chain, target)
    hv = None if ref is None else hypervolume(F, ref)
    return ParetoResult(q=q, F=F, knee=knee_point(F), hypervolume=hv, ref=ref, metric=metric,
                        method=name, nfev=nfev, time_s=time_s, seed=seed)


def _polish_archive(chain: Chain, tgt, problem, use_euler: bool, AX: np.ndarray,
                    AF: np.ndarray, capacity: int, seed: np.random.SeedSequence):
    """MOEOSMA-LM's second phase: polish each member and as many random starts, merge them
    into the archive; returns (X, F, evaluations, seconds)."""
    target34 = np.ascontiguousarray(tgt.matrix[:3, :])
    euler0 = np.zeros(3) if tgt.euler is None else np.asarray(tgt.euler, dtype=float)
    if not polish_front.signatures:  # load (or compile) the kernel before the clock starts
        polish_front(chain.frames, chain.joint_types, AX[:1].copy(), np.ones(1), chain.lower,
                     chain.upper, target34, euler0, use_euler, 1)
    gen = np.random.default_rng(seed)
    rng = stream_state(gen)
    t0 = time.perf_counter()
    order = np.argsort(AF[:, 0], kind="stable")
    starts = chain.random_q(gen, capacity)
    Q = np.ascontiguousarray(np.vstack([AX[order], starts]))
    mu = np.concatenate([front_weights(AF[order]), np.logspace(-3, 3, capacity)])
    trials = polish_front(chain.frames, chain.joint_types, Q, mu,
                          chain.lower, chain.upper, target34, euler0, use_euler,
                          POLISH_ITERATIONS)
    FQ = problem(Q)
    n = AX.shape[0]
    BX = np.empty((capacity + Q.shape[0], AX.shape[1]))
    BF = np.empty((capacity + Q.shape[0], AF.shape[1]))
    BX[:n], BF[:n] = AX, AF
    ranks = np.zeros(capacity + Q.shape[0], dtype=np.int64)
    count = archive_update(BX, BF, n, Q, FQ, capacity, rng, ranks)
    elapsed = time.perf_counter() - t0
    return BX[:count].copy(), BF[:count].copy(), int(trials) + 2 * Q.shape[0], elapsed
