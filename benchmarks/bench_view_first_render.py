"""Time from starting ``eosma view --robot panda`` to the first render of the arm in a
browser: Debian's Chromium (software WebGL, SwiftShader) through Playwright, started
beforehand as a user's browser would be. Prints, per run, the seconds until the command
prints its address and until a screenshot shows the arm's orange (over 400 pixels), and the
median of each. ``python benchmarks/bench_view_first_render.py [RUNS] [--no-shadows]``."""

from __future__ import annotations

import io
import statistics
import subprocess
import sys
import time

import numpy as np
from PIL import Image
from playwright.sync_api import sync_playwright

ARGS = ["--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
        "--no-sandbox", "--disable-dev-shm-usage"]


def orange(png: bytes) -> int:
    im = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(float)
    r, g, b = im[..., 0], im[..., 1], im[..., 2]
    mask = (r > 90) & (r - b > 70) & (g > 0.35 * r) & (g < 0.8 * r)
    mask[:220, :340] = False  # the page's orange notice of software WebGL
    return int(mask.sum())


def one(browser, extra: list[str]) -> tuple[float, float]:
    t0 = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "eosma", "view", "--robot", "panda",
                             "--port", "0", *extra], stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True)
    try:
        line = proc.stdout.readline()
        ready = time.perf_counter() - t0
        url = line.split(" at ")[1].split()[0]
        page = browser.new_page(viewport={"width": 960, "height": 720})
        page.goto(url)
        while orange(page.screenshot()) < 400:
            if time.perf_counter() - t0 > 120:
                raise RuntimeError("no render in 120 s")
            page.wait_for_timeout(100)
        shown = time.perf_counter() - t0
        page.close()
        return ready, shown
    finally:
        proc.terminate()
        proc.wait()


def main() -> None:
    runs = int(next((a for a in sys.argv[1:] if a.isdigit()), "3"))
    extra = ["--no-shadows"] if "--no-shadows" in sys.argv else []
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path="/usr/bin/chromium", args=ARGS)
        times = [one(browser, extra) for _ in range(runs)]
        browser.close()
    for k, (ready, shown) in enumerate(times):
        print(f"run {k + 1}: address printed after {ready:.2f} s, arm drawn after {shown:.2f} s")
    how = f"{runs} runs" + (", --no-shadows" if extra else "")
    print(f"median: address {statistics.median(t[0] for t in times):.2f} s, first render "
          f"{statistics.median(t[1] for t in times):.2f} s ({how})")


if __name__ == "__main__":
    main()
