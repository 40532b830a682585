"""The viewer's panels: the solve's outcome, the goal toggles, the IK branches, the joint
sliders, the clearance and the path's time slider with play / pause. Each control calls a
method of :class:`~eosma.view.server.Viewer`; :meth:`Panels.refresh` shows the state."""

from __future__ import annotations

import threading
import time
from typing import Any

import numpy as np

PLAY_RATE = 30.0  # poses a second without time stamps
RATE_WINDOW = 1.0  # s: the solves-a-second figure counts over this


class Panels:
    def __init__(self, viewer: Any) -> None:
        self.viewer = viewer
        gui = viewer.server.gui
        st = viewer.state
        chain = st.chain
        self._syncing = False
        self._solves: list[tuple[float, int]] = []
        with gui.add_folder("IK"):
            self.status = gui.add_markdown("")
            self.rate = gui.add_markdown("")
            self.free_roll = gui.add_checkbox("free roll about the tool z axis", False)
            self.manip = gui.add_checkbox("maximise manipulability", False)
            self.margin = gui.add_checkbox("limit margin", False)
            self.shapes = gui.add_checkbox("collision shapes", False,
                                           disabled=not st.has_geometry)
            self.find = gui.add_button("other IK branches")
            self.branch = gui.add_dropdown("branch", ["(none)"])
            self.pick = gui.add_button("pick this branch")
        for box, key in ((self.free_roll, "free_roll"), (self.manip, "manipulability"),
                         (self.margin, "limit_margin")):
            box.on_update(lambda _, b=box, k=key: viewer.set_goals(**{k: bool(b.value)}))
        self.shapes.on_update(lambda _: viewer.show_collision(bool(self.shapes.value)))
        self.find.on_click(lambda _: viewer.show_branches())
        self.pick.on_click(lambda _: self._pick())
        with gui.add_folder("Joints (forward kinematics)", expand_by_default=False):
            self.sliders = [gui.add_slider(name, min=float(lo), max=float(hi), step=1e-3,
                                           initial_value=float(np.clip(0.0, lo, hi)))
                            for name, lo, hi in zip(chain.joint_names, _finite(chain.lower),
                                                    _finite(chain.upper), strict=True)]
        for s in self.sliders:
            s.on_update(lambda _: self._joints())
        self.clearance = None
        if st.scene is not None:
            with gui.add_folder("Scene"):
                self.clearance = gui.add_markdown("")
        self.time = self.play = None
        self._playing = threading.Event()
        self._stop = threading.Event()
        if st.path is not None:
            with gui.add_folder("Path"):
                self.time = gui.add_slider("pose", min=0, max=max(st.path.length - 1, 1),
                                           step=1, initial_value=0)
                self.play = gui.add_checkbox("play", False)
                self.path_info = gui.add_markdown(self._path_text())
            self.time.on_update(lambda _: None if self._syncing else
                                viewer.set_path_index(int(self.time.value)))
            self.play.on_update(lambda _: self.set_playing(bool(self.play.value)))
            threading.Thread(target=self._player, daemon=True, name="eosma-view-play").start()

    def _path_text(self) -> str:
        path = self.viewer.state.path
        marks = ", ".join(str(i) for i in path.reconfigurations) or "none"
        when = f"{path.dt:g} s apart" if path.dt else f"played at {PLAY_RATE:g} a second"
        return f"{path.length} poses ({when}); reconfigurations at poses: {marks}"

    # ------------------------------------------------------------------ actions
    def _pick(self) -> None:
        value = self.branch.value
        if value.startswith("branch "):
            self.viewer.pick_branch(int(value.split()[1]) - 1)

    def _joints(self) -> None:
        if not self._syncing:
            self.viewer.set_joints([s.value for s in self.sliders])

    def set_playing(self, on: bool) -> None:
        if on:
            self._playing.set()
        else:
            self._playing.clear()

    def _player(self) -> None:
        st = self.viewer.state
        step = st.path.dt or 1.0 / PLAY_RATE
        while not self._stop.is_set():
            if not self._playing.wait(0.2):
                continue
            nxt = (st.path_index + 1) % st.path.length
            self.viewer.set_path_index(nxt)
            time.sleep(step)

    def stop(self) -> None:
        self._stop.set()

    # ------------------------------------------------------------------ drawing
    def refresh(self) -> None:
        """Show the state: status, rate, sliders, branches, clearance, path position."""
        v, st = self.viewer, self.viewer.state
        text = st.status.text()
        self.status.content = text if st.status.success else f"**⚠ {text}**"
        now = time.perf_counter()
        self._solves = [(t, n) for t, n in self._solves if now - t <= RATE_WINDOW]
        self._solves.append((now, v.solves))
        done = self._solves[-1][1] - self._solves[0][1]
        span = now - self._solves[0][0]
        count = f"{v.solves} target move{'' if v.solves == 1 else 's'} solved"
        self.rate.content = (f"{count}; {done / span:.0f} a second while dragging"
                             if span > 0 and done else count)
        self._syncing = True
        try:
            for s, value in zip(self.sliders, st.q, strict=True):
                s.value = float(value)
            if self.time is not None and int(self.time.value) != st.path_index:
                self.time.value = st.path_index
        finally:
            self._syncing = False
        options = [f"branch {k + 1}" for k in range(len(st.branches))] or ["(none)"]
        if tuple(self.branch.options) != tuple(options):
            self.branch.options = options
        if self.clearance is not None:
            c = st.clearance
            self.clearance.content = (
                "no collision shapes for this robot" if c is None else
                f"clearance **{c.distance:.4f} m**: {c.pair[0]} – {c.pair[1]}"
                + (" (in collision)" if c.distance < 0 else "") if c.pair else "no pairs")


def _finite(limits: np.ndarray) -> np.ndarray:
    return np.where(np.isfinite(limits), limits, np.sign(limits) * np.pi)
