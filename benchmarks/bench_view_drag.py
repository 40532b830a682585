"""Solves per second that reach the page during a smooth drag of the target of ``eosma view``.

The viewer (``eosma.view.show("panda", port=0)``) is opened in Debian's Chromium (software
WebGL, SwiftShader) through Playwright. For ``--seconds`` (10) the target moves along a
circle (radius 5 cm, one turn in 4 s, the tool's orientation fixed) at 60 Hz, each pose put
to the viewer's solve worker exactly as the gizmo's callback puts a dragged pose (the worker
solves the newest pose and drops those it had no time for). Counted:

- at the server: the solves done (a wrapper records each ``ViewerState.move_target`` call
  of the worker, its time and the joints it leaves shown);
- at the page, websocket-bound: the message batches that reach the page's main thread from
  viser's websocket worker (a wrapper of ``window.Worker`` installed before the page loads)
  and move the arm's last body (``/arm/body7``) to a new position;
- at the page, render-bound: of those, how many were drawn: a WebGL draw call after a new
  arm position arrived (``drawElements``/``drawArrays`` wrapped), at most one per frame.

Rates are counted in the whole 1 s windows of the drag: median and 5th percentile. The
solver is warmed first (``WARM`` solves of the circle's first pose: a process's first solves
run in plain Python until the compiled kernels are loaded; a cold numba cache compiles them,
a minute or more). The largest joint step between consecutive solves says whether the
arm jumped (a smooth drag on one branch moves each joint a little per solve).
``python benchmarks/bench_view_drag.py [--seconds S] [--shadows]``."""

from __future__ import annotations

import argparse
import threading
import time

import numpy as np
from playwright.sync_api import sync_playwright

from eosma.view import show

ARGS = ["--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
        "--no-sandbox", "--disable-dev-shm-usage"]
RATE = 60.0  # Hz, the drag's pose stream
RADIUS, PERIOD = 0.05, 4.0  # m, s
WARM = 60  # solves before the drag

# Installed before the page's scripts: counts arm updates arriving and drawn.
PROBE = """
(() => {
  const p = window.__probe = {arrived: [], drawn: [], frames: 0, batches: 0,
                              pending: false, last: null, frame: 0, drawnFrame: -1};
  const NAME = "%s";
  const onBatch = (event) => {
    const d = event.data;
    if (!d || d.type !== "message_batch") return;
    p.batches++;
    let pos = null;
    for (const m of d.messages) {
      if (m.type === "SetPositionMessage" && m.name === NAME) pos = m.position;
    }
    if (pos === null) return;
    const key = Array.from(pos).map((v) => v.toFixed(7)).join(",");
    if (key === p.last) return;
    p.last = key;
    p.arrived.push(performance.now());
    p.pending = true;
  };
  const Base = window.Worker;
  window.Worker = class extends Base {
    constructor(...a) { super(...a); this.addEventListener("message", onBatch); }
  };
  const tick = () => { p.frame++; requestAnimationFrame(tick); };
  requestAnimationFrame(tick);
  for (const C of [WebGL2RenderingContext, WebGLRenderingContext]) {
    for (const f of ["drawElements", "drawArrays", "drawElementsInstanced",
                     "drawArraysInstanced"]) {
      const orig = C.prototype[f];
      if (!orig) continue;
      C.prototype[f] = function (...a) {
        if (p.drawnFrame !== p.frame) { p.drawnFrame = p.frame; p.frames++; }
        if (p.pending) { p.pending = false; p.drawn.push(performance.now()); }
        return orig.apply(this, a);
      };
    }
  }
})();
"""


def per_second(times: np.ndarray, t0: float, t1: float) -> np.ndarray:
    """Counts of ``times`` in the whole 1 s windows of [t0, t1)."""
    edges = t0 + np.arange(int(t1 - t0) + 1)
    return np.histogram(times, bins=edges)[0]


def line(what: str, times, t0: float, t1: float) -> str:
    times = np.asarray(times, dtype=float)
    times = times[(times >= t0) & (times < t1)]
    c = per_second(times, t0, t1)
    return (f"{what:<34} {len(times) / (t1 - t0):6.1f} /s overall, per second: median "
            f"{np.median(c):5.1f}, p5 {np.percentile(c, 5):5.1f}, min {c.min()}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--shadows", action="store_true", help="draw shadows (the CLI default)")
    a = ap.parse_args()

    viewer = show("panda", port=0, shadows=a.shadows)
    chain, state = viewer.state.chain, viewer.state
    solves: list[tuple[float, np.ndarray]] = []
    solve = state.move_target

    def recorded(T):
        t = time.perf_counter()
        out = solve(T)
        solves.append((time.perf_counter(), state.q.copy(), time.perf_counter() - t))
        return out

    state.move_target = recorded  # the worker's solves, timed, with the joints shown
    try:
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path="/usr/bin/chromium", args=ARGS)
            page = browser.new_page(viewport={"width": 960, "height": 720})
            page.add_init_script(PROBE % f"/arm/body{chain.dof}")
            page.goto(viewer.url)
            page.wait_for_function("() => window.__probe.frames > 10", timeout=120_000)
            page.wait_for_timeout(2000)  # the first scene's replay is drawn
            T0 = state.tool()
            c = T0[:3, 3] - [RADIUS, 0.0, 0.0]
            for _ in range(WARM):
                viewer.move_target(T0)
            page.wait_for_timeout(1000)
            solves.clear()
            js0, f0 = page.evaluate("[performance.now(), __probe.frames]")
            py0 = time.perf_counter()
            k = 0
            while (t := time.perf_counter() - py0) < a.seconds:
                T = T0.copy()
                phi = 2 * np.pi * t / PERIOD
                T[:3, 3] = c + RADIUS * np.array([np.cos(phi), np.sin(phi), 0.0])
                viewer.worker.put(T)
                k += 1
                time.sleep(max(0.0, py0 + k / RATE - time.perf_counter()))
            py1 = time.perf_counter()
            js1, f1 = page.evaluate("[performance.now(), __probe.frames]")
            viewer.wait()
            page.wait_for_timeout(1000)
            probe = page.evaluate("({arrived: __probe.arrived, drawn: __probe.drawn, "
                                  "batches: __probe.batches, frames: __probe.frames})")
            browser.close()
    finally:
        viewer.stop()
    threading.Event().wait(0.1)
    at = np.array([s[0] for s in solves])
    qs = np.array([s[1] for s in solves])
    steps = np.abs(np.diff(qs, axis=0)).max(axis=1) if len(qs) > 1 else np.zeros(1)
    ok = state.status.success
    print(f"panda, {a.seconds:.0f} s drag: circle r = {RADIUS * 100:.0f} cm, {PERIOD:.0f} s a "
          f"turn, {k} poses put at {k / (py1 - py0):.1f} Hz; shadows "
          f"{'on' if a.shadows else 'off'}; last solve {'reached' if ok else 'NOT reached'}")
    print(line("solves at the server", at, py0, py1))
    print(line("arm updates reaching the page", np.array(probe["arrived"]) / 1e3,
               js0 / 1e3, js1 / 1e3))
    print(line("arm updates drawn (WebGL)", np.array(probe["drawn"]) / 1e3,
               js0 / 1e3, js1 / 1e3))
    print(f"frames drawn by the page during the drag: {(f1 - f0) / (js1 - js0) * 1e3:.1f} /s")
    took = np.array([s[2] for s in solves])
    print(f"solve wall time: median {np.median(took) * 1e3:.1f} ms, "
          f"max {took.max() * 1e3:.1f} ms")
    print(f"largest joint step between consecutive solves: {np.degrees(steps.max()):.2f}° "
          f"(median {np.degrees(np.median(steps)):.2f}°, {len(qs)} solves)")


if __name__ == "__main__":
    main()
