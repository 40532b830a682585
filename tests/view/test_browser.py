"""The viewer in a real browser: Debian's Chromium (software WebGL, SwiftShader) driven by
Playwright loads the page, the arm is drawn where the camera puts it (pixels of the arm's
colour inside the box its joints project to), and a target moved from Python moves it on the
page. The screenshots are saved to ``$EOSMA_ARTIFACTS`` (CI) or the test's folder.

Skips, saying why, without viser, Playwright or a Chromium at ``/usr/bin/chromium``
(``apt-get install -y --no-install-recommends chromium``); Playwright's own browser download
is never used."""

from __future__ import annotations

import io
import os
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("viser", reason="the viewer needs viser: pip install 'eosma[view]'")
sync_api = pytest.importorskip("playwright.sync_api",
                               reason="the browser test needs playwright: pip install playwright")
Image = pytest.importorskip("PIL.Image", reason="reading screenshots needs Pillow")
CHROMIUM = Path("/usr/bin/chromium")
if not CHROMIUM.exists():
    pytest.skip("no Chromium at /usr/bin/chromium: apt-get install -y --no-install-recommends "
                "chromium", allow_module_level=True)

from eosma.collision.place import body_frames  # noqa: E402
from eosma.view import show  # noqa: E402
from eosma.view.server import CAMERA_FOV  # noqa: E402

WIDTH, HEIGHT = 960, 720
BUDGET = 40.0  # s for each render to appear (SwiftShader is slow)
MARGIN = 30  # px around the projected joints: the links' radius and the gizmo
ARGS = ["--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
        "--no-sandbox", "--disable-dev-shm-usage"]


def _artifacts(tmp_path: Path) -> Path:
    out = Path(os.environ.get("EOSMA_ARTIFACTS", tmp_path))
    out.mkdir(parents=True, exist_ok=True)
    return out


def project(viewer, points: np.ndarray) -> np.ndarray:
    """Pixel coordinates (x right, y down) of world points under the initial camera."""
    cam = viewer.server.initial_camera
    eye, look = np.asarray(cam.position, float), np.asarray(cam.look_at, float)
    f = (look - eye) / np.linalg.norm(look - eye)
    r = np.cross(f, [0.0, 0.0, 1.0])
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    d = points - eye
    scale = 0.5 * HEIGHT / np.tan(0.5 * CAMERA_FOV)
    z = d @ f
    return np.column_stack([0.5 * WIDTH + scale * (d @ r) / z,
                            0.5 * HEIGHT - scale * (d @ u) / z])


def arm_box(viewer, q) -> tuple[int, int, int, int]:
    chain = viewer.state.chain
    pts = np.vstack([body_frames(chain, q)[:, :3, 3], chain.fk(q)[:3, 3]])
    px = project(viewer, pts)
    x0, y0 = np.floor(px.min(axis=0)).astype(int) - MARGIN
    x1, y1 = np.ceil(px.max(axis=0)).astype(int) + MARGIN
    return max(x0, 0), max(y0, 0), min(x1, WIDTH), min(y1, HEIGHT)


def arm_pixels(png: bytes) -> np.ndarray:
    """Where the screenshot has the arm's orange, shaded lighter or darker."""
    im = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(float)
    r, g, b = im[..., 0], im[..., 1], im[..., 2]
    return (r > 90) & (r - b > 70) & (g > 0.35 * r) & (g < 0.8 * r)


def wait_for_arm(page, box, deadline: float) -> tuple[bytes, int, int]:
    """Screenshots until arm pixels fill part of ``box`` and few lie outside it (a frame
    drawn between the scene's first messages and its last may show the arm elsewhere);
    (png, inside, outside)."""
    x0, y0, x1, y1 = box
    while True:
        png = page.screenshot()
        mask = arm_pixels(png)
        inside = int(mask[y0:y1, x0:x1].sum())
        mask[:220, :340] = False  # the page's notice of software WebGL, in orange
        outside = int(mask.sum()) - inside
        if (inside > 400 and outside < 0.1 * inside) or time.perf_counter() > deadline:
            return png, inside, outside
        page.wait_for_timeout(250)


def test_the_arm_renders_where_the_camera_puts_it_and_follows_the_target(tmp_path):
    out = _artifacts(tmp_path)
    viewer = show("panda", port=0, shadows=False)
    try:
        with sync_api.sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
            page = browser.new_page(viewport={"width": WIDTH, "height": HEIGHT})
            t0 = time.perf_counter()
            page.goto(viewer.url)
            page.wait_for_function("() => document.querySelector('canvas') !== null",
                                   timeout=BUDGET * 1000)
            box = arm_box(viewer, viewer.state.q)
            png, inside, outside = wait_for_arm(page, box, t0 + BUDGET)
            (out / "view-panda.png").write_bytes(png)
            print(f"first render of the arm after {time.perf_counter() - t0:.1f} s")
            assert len(viewer.server.get_clients()) == 1  # the page's websocket
            assert inside > 400, f"no arm in {box} after {BUDGET} s (see view-panda.png)"
            assert outside < 0.1 * inside, f"{outside} arm pixels outside {box}"

            q = viewer.state.q.copy()
            q[0] += 2.5  # the whole arm swings about its base
            viewer.move_target(viewer.state.chain.fk(q))
            assert viewer.state.status.success
            moved = arm_box(viewer, viewer.state.q)
            png2, inside2, outside2 = wait_for_arm(page, moved, time.perf_counter() + BUDGET)
            (out / "view-panda-moved.png").write_bytes(png2)
            browser.close()
        assert inside2 > 400 and outside2 < 0.1 * inside2, (moved, inside2, outside2)
        # where the arm was and is no more, its pixels are gone
        gone = np.zeros((HEIGHT, WIDTH), dtype=bool)
        gone[box[1]:box[3], box[0]:box[2]] = True
        gone[moved[1]:moved[3], moved[0]:moved[2]] = False
        before, after = int(arm_pixels(png)[gone].sum()), int(arm_pixels(png2)[gone].sum())
        assert before > 200 and after < 0.1 * before, (box, moved, before, after)
    finally:
        viewer.stop()
