"""The viewer: a viser server, the arm, the target gizmo and the panels, wired to a
:class:`~eosma.view.state.ViewerState`.

A drag of the gizmo sends a stream of poses; a worker thread solves the newest one and drops
those it had no time for, so the arm keeps up with the hand. Every change goes through the
methods below (the panels' callbacks call them too), so tests drive the viewer from Python.
"""

from __future__ import annotations

import contextlib
import socket
import sys
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from eosma.view.arm import ARM, GHOST, RED, ArmDrawing, wxyz_of
from eosma.view.panels import Panels
from eosma.view.scene_draw import ClosestPair, draw_scene
from eosma.view.state import Goals, ViewerState

CAMERA_FOV = 50.0 * np.pi / 180.0  # rad, vertical
TRACE = (40, 160, 60)
RECONFIG = (220, 0, 0)


def free_port(host: str, port: int) -> int:
    """``port`` if it can be bound on ``host`` (0: a free one), else an OSError saying what
    to do."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        try:
            s.bind((host, port))
        except OSError as exc:
            raise OSError(f"port {port} on {host} is in use ({exc.strerror}): give another "
                          "--port, or --port 0 for any free one") from None
        return int(s.getsockname()[1])


def pose_of(position, wxyz) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    w, x, y, z = (float(v) for v in wxyz)
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat([x, y, z, w]).as_matrix()
    T[:3, 3] = np.asarray(position, dtype=float)
    return T


class _Newest:
    """A worker thread that calls ``fn`` with the newest item put, dropping older ones."""

    def __init__(self, fn: Callable[[Any], None]) -> None:
        self.fn, self.item, self.stopped = fn, None, False
        self.busy = False
        self.cv = threading.Condition()
        self.thread = threading.Thread(target=self._run, daemon=True, name="eosma-view-solve")
        self.thread.start()

    def put(self, item: Any) -> None:
        with self.cv:
            self.item = item
            self.cv.notify()

    def idle(self, timeout: float = 10.0) -> bool:
        """Wait until no item is waiting and none is being handled."""
        with self.cv:
            return self.cv.wait_for(lambda: self.item is None and not self.busy, timeout)

    def stop(self) -> None:
        with self.cv:
            self.stopped = True
            self.cv.notify_all()

    def _run(self) -> None:
        while True:
            with self.cv:
                self.cv.wait_for(lambda: self.item is not None or self.stopped)
                if self.stopped:
                    return
                item, self.item, self.busy = self.item, None, True
            try:
                self.fn(item)
            finally:
                with self.cv:
                    self.busy = False
                    self.cv.notify_all()


class Viewer:
    """The running viewer of :func:`eosma.view.show` (its arguments there)."""

    def __init__(self, robot: Any, *, q=None, target=None, scene=None, path=None,
                 urdf: str | Path | None = None, host: str = "127.0.0.1", port: int = 8080,
                 shadows: bool = True) -> None:
        from eosma.extras import require

        require("viser", "eosma view (the viewer)")
        import viser

        if isinstance(robot, str | Path) and str(robot).lower().endswith((".urdf", ".xml")):
            from eosma.collision import load_urdf

            urdf, robot = Path(robot), load_urdf(robot)
        self.state = ViewerState(robot, q=q, target=target, scene=scene, path=path)
        self.lock = threading.RLock()
        self.port = free_port(host, port)
        with contextlib.redirect_stdout(sys.stderr):  # viser's banner: stdout is the caller's
            self.server = viser.ViserServer(host=host, port=self.port, verbose=False)
        self.url = f"http://{host}:{self.port}"
        self.solves = 0  # solves of gizmo moves done (the panel's rate counts them)
        self._setup_scene(shadows)
        chain = self.state.chain
        base = None
        if urdf is not None and "URDF " in chain.description:
            base = chain.description.split(": ", 1)[1].split(" → ")[0]
        geometry = getattr(self.state._model, "geometry", None)
        self.arm = ArmDrawing(self.server, chain, "/arm", urdf=urdf, base_link=base,
                              geometry=geometry)
        self.ghosts: list[ArmDrawing] = []
        self.closest = ClosestPair(self.server.scene) if self.state.scene is not None else None
        if self.state.scene is not None:
            draw_scene(self.server.scene, self.state.scene)
        self.gizmo = self.server.scene.add_transform_controls(
            "/target", scale=0.25 * max(chain.reach, 0.4), depth_test=False)
        self._draw_path()
        self.panels = Panels(self)
        self.worker = _Newest(self._solve_drag)
        self.gizmo.on_update(lambda _: self.worker.put(
            pose_of(self.gizmo.position, self.gizmo.wxyz)))
        self.refresh(move_gizmo=True)

    def _setup_scene(self, shadows: bool) -> None:
        sc = self.server.scene
        sc.set_up_direction("+z")
        sc.configure_default_lights(cast_shadow=shadows)
        sc.add_grid("/grid", width=2.0, height=2.0, cell_size=0.1, section_size=0.5,
                    shadow_opacity=0.0)
        reach = max(self.state.chain.reach, 0.4)
        cam = self.server.initial_camera
        cam.fov = CAMERA_FOV
        cam.look_at = (0.0, 0.0, 0.35 * reach)
        cam.position = (1.1 * reach, 1.1 * reach, 0.9 * reach)

    def _draw_path(self) -> None:
        path = self.state.path
        self.tips = None
        if path is None:
            return
        ok = path.success & np.isfinite(path.q).all(axis=1)
        tips = np.array([self.state.tool(q)[:3, 3] if good else np.full(3, np.nan)
                         for q, good in zip(path.q, ok, strict=True)])
        segs = [(tips[i], tips[i + 1]) for i in range(path.length - 1)
                if ok[i] and ok[i + 1] and i + 1 not in path.reconfigurations]
        if segs:
            self.server.scene.add_line_segments("/path/trace", np.array(segs), TRACE,
                                                thickness=0.005)
        for i in path.reconfigurations:
            if ok[i]:
                self.server.scene.add_icosphere(f"/path/reconfig{i}", radius=0.02,
                                                color=RECONFIG, position=tips[i],
                                                cast_shadow=False)
                self.server.scene.add_label(f"/path/reconfig{i}/label",
                                            f"reconfiguration at pose {i}")
        self.tips = tips

    # ------------------------------------------------------------------ changes
    def refresh(self, move_gizmo: bool = False) -> None:
        """Draw the state: the arm (red while the target is not reached), the gizmo (moved
        with ``move_gizmo``: after a change that is not a drag), the panels."""
        st = self.state
        with self.lock, self.server.atomic():
            if self.ghosts and not st.branches:  # a new solve: the old branches are gone
                self._clear_ghosts()
            self.arm.update(st.q)
            self.arm.set_color(ARM if st.status.success else RED)
            if move_gizmo:
                self.gizmo.position = st.target[:3, 3]
                self.gizmo.wxyz = wxyz_of(st.target[:3, :3])
            if self.closest is not None:
                self.closest.update(st._model, st.q, st.clearance)
            self.panels.refresh()

    def _solve_drag(self, T: np.ndarray) -> None:
        with self.lock:
            self.state.move_target(T)
            self.solves += 1
        self.refresh()

    def move_target(self, T) -> None:
        """Move the target to ``T`` (4×4), solve it and draw the answer, as a drag does."""
        with self.lock:
            self.state.move_target(T)
            self.solves += 1
        self.refresh(move_gizmo=True)

    def set_joints(self, q) -> None:
        with self.lock:
            self.state.set_joints(q)
            self._clear_ghosts()
        self.refresh(move_gizmo=True)

    def set_goals(self, **toggles: bool) -> None:
        """Switch goals (``free_roll``, ``manipulability``, ``limit_margin``) and solve the
        target again."""
        with self.lock:
            old = self.state.goals
            self.state.set_goals(Goals(**{**old.__dict__, **toggles}))
            self._clear_ghosts()
        self.refresh()

    def show_branches(self) -> int:
        """Find the target's other IK branches and draw them as ghost arms; their count."""
        with self.lock:
            self._clear_ghosts()
            found = self.state.find_branches()
            self._draw_ghosts()
        self.refresh()
        return len(found)

    def pick_branch(self, i: int) -> None:
        """Show branch ``i`` (the shown one takes its place among the ghosts)."""
        with self.lock:
            self.state.pick_branch(i)
            self._clear_ghosts()
            self._draw_ghosts()
        self.refresh(move_gizmo=True)

    def set_path_index(self, i: int) -> None:
        with self.lock:
            self.state.set_path_index(i)
        self.refresh(move_gizmo=True)

    def show_collision(self, on: bool) -> None:
        self.arm.show_collision(on)

    def _draw_ghosts(self) -> None:
        for k, q in enumerate(self.state.branches):
            ghost = ArmDrawing(self.server, self.state.chain, f"/ghost{k}", color=GHOST,
                               opacity=0.35)
            ghost.update(q)
            self.ghosts.append(ghost)

    def _clear_ghosts(self) -> None:
        for g in self.ghosts:
            g.remove()
        self.ghosts = []

    def wait(self, timeout: float = 10.0) -> bool:
        """Wait until the gizmo's last pose is solved and drawn."""
        return self.worker.idle(timeout)

    def stop(self) -> None:
        self.panels.stop()
        self.worker.stop()
        with contextlib.redirect_stdout(sys.stderr):
            self.server.stop()
