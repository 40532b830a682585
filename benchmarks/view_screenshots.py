"""The screenshots of the viewer's guide page (``docs/assets/view-*.png``), reproducibly:
each view is set up from Python (fixed targets, seed 0), opened in Debian's Chromium
(software WebGL, SwiftShader) through Playwright, and shot once two screenshots a second
apart are the same (the scene drawn, nothing moving). The notice of software WebGL is hidden.

- ``view-solve.png``: the Panda reaching a moved target, the gizmo on it, the IK panel;
- ``view-branches.png``: the same target's other IK branches as ghost arms;
- ``view-path.png``: a solved path (``eosma.solve_path``, a 60 cm line) played back half-way,
  the tool trace in green;
- ``view-scene.png``: cuRobo's ``collision_table.yml`` (a table), the fingers 2.5 cm above
  it: the closest pair (a finger and the table) and the clearance.

``python benchmarks/view_screenshots.py [OUT_DIR]`` (default ``docs/assets``), about a minute
a view on a shared 2-core machine."""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from playwright.sync_api import sync_playwright

import eosma
from eosma.collision import Scene
from eosma.view import show

ARGS = ["--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
        "--no-sandbox", "--disable-dev-shm-usage"]
ROOT = Path(__file__).parents[1]
SIZE = {"width": 1100, "height": 700}
HIDE = "[class*='mantine-Notification'] { display: none !important; }"


def moved(T: np.ndarray, dp, rz: float = 0.0) -> np.ndarray:
    """``T`` shifted by ``dp`` (m) in the world and turned by ``rz`` (rad) about its z axis."""
    c, s = np.cos(rz), np.sin(rz)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    out = T.copy()
    out[:3, :3] = T[:3, :3] @ R
    out[:3, 3] += dp
    return out


def shoot(browser, viewer, file: Path, camera=None, budget: float = 180.0) -> None:
    if camera is not None:
        cam = viewer.server.initial_camera
        cam.position, cam.look_at = camera
    page = browser.new_page(viewport=SIZE)
    page.goto(viewer.url)
    page.wait_for_function("() => document.querySelector('canvas') !== null",
                           timeout=budget * 1000)
    page.add_style_tag(content=HIDE)
    page.wait_for_timeout(5000)
    t0, last = time.perf_counter(), b""
    while time.perf_counter() - t0 < budget:
        png = page.screenshot()
        if png == last:
            break
        last = png
        page.wait_for_timeout(1000)
    else:
        raise RuntimeError(f"{file.name}: the page did not settle in {budget} s")
    file.write_bytes(png)
    page.close()
    print(f"{file}: {len(png)} bytes", flush=True)


def main() -> None:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "docs" / "assets"
    out.mkdir(parents=True, exist_ok=True)
    arm = eosma.get_robot("panda")
    ready = arm.fk(arm.named_configurations["ready"])
    target = moved(ready, [0.15, 0.25, -0.15], rz=0.6)
    line = [moved(ready, [0.2, -0.3 + 0.6 * s, -0.25]) for s in np.linspace(0.0, 1.0, 60)]
    path = eosma.solve_path(arm, np.array(line), seed=0)
    assert path.success.all(), "the path's poses are all reached"
    scene = Scene.from_yaml(ROOT / "tests" / "data" / "curobo" / "collision_table.yml")
    low = moved(ready, np.array([0.5, 0.1, 0.025]) - ready[:3, 3])

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path="/usr/bin/chromium", args=ARGS)
        v = show("panda", port=0)
        try:
            v.move_target(target)  # as a drag of the gizmo to it
            assert v.state.status.success, v.state.status.text()
            shoot(browser, v, out / "view-solve.png")
            n = v.show_branches()
            assert n > 0, "other branches found"
            shoot(browser, v, out / "view-branches.png")
        finally:
            v.stop()
        v = show("panda", path=path, port=0)
        try:
            v.set_path_index(len(line) // 2)
            shoot(browser, v, out / "view-path.png")
        finally:
            v.stop()
        v = show("panda", target=low, scene=scene, port=0)
        try:
            assert v.state.status.success, v.state.status.text()
            shoot(browser, v, out / "view-scene.png")
        finally:
            v.stop()
        browser.close()


if __name__ == "__main__":
    main()
