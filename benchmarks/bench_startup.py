"""Start-up figures of issue 11, each in fresh processes: imports, a first solve (Panda and a URDF
arm, empty numba cache), ``eosma solve``, 1000 solves in one process (empty and warm cache) and,
with ``--demo``, a first ``eosma demo``. Wall seconds over ``--repeat`` runs: their range
(as the performance page gives it, docs/guide/performance.md), median and each run, under a line
that names the machine.

    python benchmarks/bench_startup.py [--repeat 3] [--demo]

Run it beside another checkout by ``PYTHONPATH=<its src>`` and alternate, as the machine drifts.
Bytecode is written (this sandbox's PYTHONDONTWRITEBYTECODE is dropped), as in a user's venv.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

URDF = Path(__file__).resolve().parents[1] / "tests" / "data" / "lbr_iiwa.urdf"
FIRST = ("import numpy as np, eosma\narm = eosma.get_robot('panda')\n"
         "T = arm.fk(arm.random_q(np.random.default_rng(0)))\n"
         "assert eosma.solve_ik(arm, T, seed=0).success\n")
FIRST_URDF = ("import numpy as np, eosma\nfrom eosma.kinematics.urdf import load_urdf\n"
              f"arm = load_urdf({str(URDF)!r})\n"
              "T = arm.fk(arm.random_q(np.random.default_rng(0)))\n"
              "assert eosma.solve_ik(arm, T, seed=0).success\n")
LOOP = ("import numpy as np, eosma\narm = eosma.get_robot('panda')\n"
        "P = np.load({path!r})\n"
        "assert all(eosma.solve_ik(arm, p, seed=i).success for i, p in enumerate(P))\n")
SOLVE = [sys.executable, "-m", "eosma.cli", "solve", "--robot", "panda", "--target",
         "0.4", "0.1", "0.5", "0", "0.2", "0.1"]


def _wall(cmd: list[str], cache: str) -> float:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["NUMBA_CACHE_DIR"] = cache
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def _code(code: str) -> list[str]:
    return [sys.executable, "-c", code]


def machine() -> str:
    """The machine and software the figures were measured on, in one line."""
    import platform

    import eosma

    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            model = next(line.split(":", 1)[1].strip() for line in fh
                         if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    return (f"{os.cpu_count()} cores ({model}), load {load:.1f} at the start, Python "
            f"{platform.python_version()}, eosma {eosma.__version__}, "
            f"{time.strftime('%Y-%m-%d', time.gmtime())}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--demo", action="store_true", help="also a first `eosma demo` (~15 s)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        positions = Path(tmp) / "positions.npy"
        import eosma

        arm = eosma.get_robot("panda")  # 1000 reachable positions, made here
        np.save(positions, arm.fk(arm.random_q(np.random.default_rng(0), 1000))[:, :3, 3])
        loop = _code(LOOP.format(path=str(positions)))
        warm = str(Path(tmp) / "warm")
        _wall(loop, warm)  # fills the warm cache
        cases = {"import numba": (_code("import numba"), warm),
                 "import eosma": (_code("import eosma"), warm),
                 "eosma solve": (SOLVE, warm),
                 "1000 solves, warm cache": (loop, warm),
                 "first solve_ik, Panda, empty cache": (_code(FIRST), None),
                 "first solve_ik, URDF arm, empty cache": (_code(FIRST_URDF), None),
                 "1000 solves, empty cache": (loop, None)}
        if args.demo:
            cases["first eosma demo, empty cache"] = ([sys.executable, "-m", "eosma.cli",
                                                       "demo"], None)
        print(f"{machine()}\n\n| case | range, wall s | median | runs |\n|---|---|---|---|")
        for name, (cmd, cache) in cases.items():
            times = []
            for _ in range(args.repeat):
                with tempfile.TemporaryDirectory() as empty:
                    times.append(_wall(cmd, cache or empty))
            print(f"| {name} | {min(times):.2f}–{max(times):.2f} | {np.median(times):.2f} | "
                  f"{', '.join(f'{t:.2f}' for t in times)} |", flush=True)


if __name__ == "__main__":
    main()
