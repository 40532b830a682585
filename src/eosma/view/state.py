"""The viewer's state and what changes it, without a browser: the shown joint vector, the
target, the goal toggles, the last solve's outcome, the other IK branches of the target, the
clearance to a scene and the playback position on a path. :mod:`eosma.view.server` draws it;
tests drive it directly.

A moved target is solved from the shown configuration (``q_ref``, and ``x0``), so the arm
follows the branch it is on; a target not reached leaves the arm where it was and says why.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eosma.collision.place import body_frames
from eosma.kinematics import Chain, get_robot
from eosma.view.path_data import PathData, as_path

LIVE_FAILURES = 8  # fallback starts of a live solve: a target out of reach fails in ms
BRANCH_STARTS = 48  # random starts of a branch search
BRANCH_GAP = 0.3  # rad: two solutions closer than this (largest joint difference) are one


@dataclass(frozen=True)
class Goals:
    """The goal toggles: the tool's roll about its z axis free, the largest manipulability,
    the largest distance from the joint limits."""

    free_roll: bool = False
    manipulability: bool = False
    limit_margin: bool = False

    def labels(self) -> list[str]:
        return [name for name, on in (("free roll", self.free_roll),
                                      ("manipulability", self.manipulability),
                                      ("limit margin", self.limit_margin)) if on]


@dataclass
class Status:
    """What the panel shows of the last change: ``source`` ("solve", "joints", "branch",
    "path", "start"), whether the target is reached, the errors (m, rad; NaN where not
    measured), why it failed and the solve's wall time (s)."""

    source: str
    success: bool
    position_error: float = float("nan")
    rotation_error: float = float("nan")
    reason: str = ""
    time_s: float = 0.0

    def text(self) -> str:
        if self.source in ("joints", "start"):
            return "forward kinematics: the target is the tool pose"
        if self.source == "path":  # a recorded answer: its pose, no solve of its own
            return (f"path {self.reason}" if self.success
                    else f"path: {self.reason} (the arm stays where it was)")
        head = "reached" if self.success else "NOT REACHED"
        errs = f"position error {self.position_error:.2e} m"
        if np.isfinite(self.rotation_error):
            errs += f", rotation error {self.rotation_error:.2e} rad"
        tail = "" if self.success else f"; {self.reason} (the arm stays where it was)"
        return f"{head} ({self.source}, {self.time_s * 1e3:.1f} ms): {errs}{tail}"


@dataclass
class Clearance:
    """The smallest signed distance (m) at the shown q and its pair (None: no pairs)."""

    distance: float
    pair: tuple[str, str] | None
    index: int  # the pair's index in the collision model's order (-1: none)


class ViewerState:
    """The viewer's state (module text). ``robot``: a built-in name or a Chain; ``q``: the
    shown joints (default: a named ``ready``/``home`` configuration, else the middle of the
    limits); ``target``: a 4×4 pose to solve at the start; ``scene``: an
    :class:`eosma.Scene`; ``path``: a :class:`~eosma.view.path_data.PathData`, a PathResult,
    (K, n) joints or a path.csv file; ``goals``: the toggles."""

    def __init__(self, robot: str | Chain, q=None, target=None, scene=None, path=None,
                 goals: Goals | None = None) -> None:
        self.chain: Chain = get_robot(robot)
        self.scene = scene
        self.goals = Goals() if goals is None else goals
        self._model = self._collision_model()
        self.path: PathData | None = None if path is None else as_path(path, self.chain)
        self.branches: list[np.ndarray] = []
        self.clearance: Clearance | None = None
        self.path_index = 0
        start = self._start_q() if q is None else self.chain.check_q(q, ndim=1)
        self.q: np.ndarray = np.array(start, dtype=float)
        self._show(self.q)
        self.status = Status("start", True)
        self.target: np.ndarray = self.chain.fk(self.q)
        if target is not None:
            self.move_target(_pose(target))
        elif self.path is not None:
            self.set_path_index(0)

    def __repr__(self) -> str:
        return f"ViewerState({self.chain.name}, q={np.round(self.q, 4).tolist()})"

    # ------------------------------------------------------------------ set-up
    def _start_q(self) -> np.ndarray:
        named = self.chain.named_configurations
        for key in ("ready", "home", "zero"):
            if key in named and self.chain.within_limits(named[key]):
                return named[key]
        lo = np.where(np.isfinite(self.chain.lower), self.chain.lower, -np.pi)
        hi = np.where(np.isfinite(self.chain.upper), self.chain.upper, np.pi)
        return 0.5 * (lo + hi)

    def _collision_model(self):
        """A CollisionModel of the chain's shapes and the scene, or None without shapes."""
        from eosma.collision import CollisionModel, Scene
        from eosma.collision.urdf import geometry_of

        if self.scene is not None and not isinstance(self.scene, Scene):
            raise TypeError(f"scene must be an eosma.Scene, got {type(self.scene).__name__}; "
                            "read a file with eosma.Scene.from_yaml(path)")
        try:
            geometry_of(self.chain)
        except ValueError:
            return None
        return CollisionModel(self.chain, self.scene)

    @property
    def has_geometry(self) -> bool:
        return self._model is not None

    # ------------------------------------------------------------------ queries
    def frames(self, q: np.ndarray | None = None) -> np.ndarray:
        """The n + 1 body frames (n + 1, 4, 4) at ``q`` (default: the shown q)."""
        return body_frames(self.chain, self.q if q is None else q)

    def tool(self, q: np.ndarray | None = None) -> np.ndarray:
        return self.chain.fk(self.q if q is None else q)

    def goal_list(self, target: np.ndarray) -> tuple[object, list]:
        """The target argument and the goals of a solve of ``target`` under the toggles."""
        from eosma import goals as g

        costs: list = []
        if self.goals.manipulability:
            costs.append(g.Manipulability())
        if self.goals.limit_margin:
            costs.append(g.LimitMargin())
        if self.goals.free_roll:
            return target[:3, 3].copy(), [g.Axis([0.0, 0.0, 1.0], target[:3, 2]), *costs]
        return target, costs

    # ------------------------------------------------------------------ changes
    def _show(self, q: np.ndarray) -> None:
        self.q = q
        if self._model is not None:
            rep = self._model.distances(q)
            k = int(np.argmin(rep.values)) if rep.values.size else -1
            self.clearance = Clearance(rep.min_distance, rep.closest, k)

    def move_target(self, target) -> Status:
        """Solve ``target`` (4×4) from the shown q; on success show the answer."""
        from eosma.ik import solve_ik

        T = _pose(target)
        self.target = T
        arg, goals = self.goal_list(T)
        keywords: dict = {"q_ref": self.q, "seed": 0, "max_failures": LIVE_FAILURES}
        if goals:
            keywords["goals"] = goals
        else:
            keywords["x0"] = self.q
        try:
            res = solve_ik(self.chain, arg, **keywords)
        except ValueError as exc:  # a target the solver refuses (e.g. far out of reach)
            self.status = Status("solve", False, reason=str(exc))
            return self.status
        rot = np.nan if res.rotation_error is None else float(res.rotation_error)
        if self.goals.free_roll:  # the tool axis's angle to the target's
            z = self.tool(res.q)[:3, 2]
            rot = float(np.arctan2(np.linalg.norm(np.cross(z, T[:3, 2])), z @ T[:3, 2]))
        self.status = Status("solve", bool(res.success), float(res.position_error), rot,
                             res.reason, res.time_s)
        if res.success:
            self._show(np.array(res.q, dtype=float))
            self.branches = []
        return self.status

    def set_goals(self, goals: Goals) -> Status:
        """New toggles; the target is solved again under them."""
        self.goals = goals
        return self.move_target(self.target)

    def set_joints(self, q) -> Status:
        """Forward kinematics: show ``q`` (clipped into the limits) and put the target at its
        tool pose."""
        q = np.clip(self.chain.check_q(q, ndim=1), self.chain.lower, self.chain.upper)
        self._show(np.array(q, dtype=float))
        self.target = self.tool()
        self.branches = []
        self.status = Status("joints", True)
        return self.status

    def find_branches(self, starts: int = BRANCH_STARTS, seed: int = 0) -> list[np.ndarray]:
        """Other exact solutions of the target: a batch solve of the target from ``starts``
        random joint vectors, one per group of answers within ``BRANCH_GAP`` of each other
        (largest joint difference), the shown q's own group left out, nearest first."""
        from eosma.ik import solve_ik_batch

        arg, goals = self.goal_list(self.target)
        constraints = [goal for goal in goals if type(goal).__name__ == "Axis"]
        rng = np.random.default_rng(seed)
        X0 = self.chain.random_q(rng, starts)
        rows = np.repeat(np.asarray(arg)[None], starts, axis=0)
        res = solve_ik_batch(self.chain, rows, x0=X0, seed=seed, max_failures=1,
                             goals=constraints or None)
        found = res.q[res.success]
        order = np.argsort(np.abs(found - self.q).max(axis=1), kind="stable")
        kept: list[np.ndarray] = [self.q]
        for q in found[order]:
            if all(np.abs(q - k).max() > BRANCH_GAP for k in kept):
                kept.append(np.array(q))
        self.branches = kept[1:]
        return self.branches

    def pick_branch(self, i: int) -> Status:
        """Show branch ``i`` of :meth:`find_branches`; the others stay listed."""
        if not 0 <= i < len(self.branches):
            raise IndexError(f"branch {i}: {len(self.branches)} branches found")
        q = self.branches[i]
        self.branches[i] = self.q
        self._show(np.array(q))
        err = np.abs(self.tool()[:3, 3] - self.target[:3, 3]).max()
        self.status = Status("branch", True, float(err))
        return self.status

    def set_path_index(self, i: int) -> Status:
        """Show pose ``i`` of the path (a pose not reached keeps the arm where it was)."""
        if self.path is None:
            raise ValueError("no path loaded")
        path = self.path
        i = int(np.clip(i, 0, path.length - 1))
        self.path_index = i
        q = path.q[i]
        if path.success[i] and np.isfinite(q).all():
            self._show(np.array(q))
            self.target = self.tool()
            self.status = Status("path", True, reason=f"pose {i}")
        else:
            self.status = Status("path", False, reason=f"pose {i} was not reached")
        return self.status


def _pose(target) -> np.ndarray:
    T = np.array(target, dtype=float)
    if T.shape != (4, 4) or not np.isfinite(T).all():
        raise ValueError(f"a target must be a finite 4×4 pose, got shape {T.shape}")
    return T
