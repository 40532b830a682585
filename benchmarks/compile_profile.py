"""Where a first solve's numba compile time goes (issue 11), from numba's compile events.

Run it with an empty cache, or it measures loading instead of compiling:

    NUMBA_CACHE_DIR=$(mktemp -d) python benchmarks/compile_profile.py [--robot panda] [--top 25]
    NUMBA_CACHE_DIR=$(mktemp -d) python benchmarks/compile_profile.py --demo

For each compiled function it prints the CPU time of its own compile ("own": typing, lowering
and LLVM work on its module, which holds a copy of every callee's code, optimized and emitted
again there), with its callees' compiles ("incl") and how many times it was compiled ("n": one
per specialization, i.e. per distinct argument types; an object-mode block lifted out of a
function counts as one more). ``--signatures`` also lists the argument types of every
specialization of a function compiled more than once. The pose comes from ``arm.fk``, so the
forward-kinematics kernels that compiles are not counted.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import time

import numpy as np
from numba.core import event

import eosma
from eosma.cli import main as cli_main


class CompileTimes(event.Listener):
    """Own and inclusive CPU seconds per compiled function, from nested compile events."""

    def __init__(self) -> None:
        self.stack: list[list] = []
        self.own: dict[str, float] = {}
        self.incl: dict[str, float] = {}
        self.signatures: dict[str, list[tuple]] = {}

    def on_start(self, ev: event.Event) -> None:
        name = ev.data["dispatcher"].py_func.__qualname__
        self.signatures.setdefault(name, []).append(tuple(ev.data["args"]))
        self.stack.append([name, time.process_time(), 0.0])

    def on_end(self, ev: event.Event) -> None:
        name, t0, children = self.stack.pop()
        spent = time.process_time() - t0
        self.own[name] = self.own.get(name, 0.0) + spent - children
        self.incl[name] = self.incl.get(name, 0.0) + spent
        if self.stack:
            self.stack[-1][2] += spent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="panda")
    parser.add_argument("--top", type=int, default=25)
    parser.add_argument("--demo", action="store_true",
                        help="profile `eosma demo` (its output hidden) instead of one solve")
    parser.add_argument("--signatures", action="store_true",
                        help="list the argument types of functions compiled more than once")
    args = parser.parse_args()
    arm = eosma.get_robot(args.robot)
    pose = arm.fk(arm.random_q(np.random.default_rng(0)))
    times = CompileTimes()
    t0 = time.process_time()
    with event.install_listener("numba:compile", times):
        if args.demo:
            with contextlib.redirect_stdout(io.StringIO()):
                cli_main(["demo"])
        else:
            eosma.solve_ik(arm, pose, seed=0)
    what = "eosma demo" if args.demo else f"first solve_ik on {args.robot}"
    print(f"{what}: {time.process_time() - t0:.2f} s CPU, "
          f"{sum(map(len, times.signatures.values()))} compiles")
    for name, own in sorted(times.own.items(), key=lambda kv: -kv[1])[:args.top]:
        print(f"{own:6.2f} own {times.incl[name]:6.2f} incl {len(times.signatures[name]):3d} n"
              f"  {name}")
    if args.signatures:
        for name, sigs in sorted(times.signatures.items()):
            if len(sigs) > 1:
                print(f"\n{name}: {len(sigs)} specializations")
                for sig in sigs:
                    print("   (" + ", ".join(map(str, sig)) + ")")


if __name__ == "__main__":
    main()
