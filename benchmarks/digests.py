"""Result digests of every algorithm and IK entry point, in portable mode (not a test).

A digest is the SHA-256 of a result's numbers: its arrays as float64 / int64 little-endian
bytes (booleans as bytes, strings as UTF-8), its counters (``nfev``, ``nit``, ...) as int64,
field by field in a fixed order; timings, settings and the ``compiled`` flag are left out.
Equal digests before and after a change mean the change kept every result bit for bit
(CONTRIBUTING: bit-identical refactors).

The runs are computed in a child process started with
:func:`eosma.bench.fingerprint.portable_env` (``bench run --portable``'s code generation:
numba's generic x86-64 target without FMA contraction, NumPy's baseline SIMD, glibc's non-FMA
libm, a numba cache of its own), so the digests are the same on any x86-64 CPU with the same
library versions. Budgets are small, so a cold run is mostly compiling.

Cases (``name``: what runs):

* ``s1/<ALG>``, ``s2/<ALG>``: ``solve_ik("paper7dof", target, method=ALG, seed=...,
  pop_size=16, max_iter=8, max_failures=1)`` for every single-objective algorithm of the
  registry, at the paper's scenario 1 position and at a 6-number pose (scenario 2).
* ``minimize/EOSMA``: ``eosma.minimize`` on the 7-dimensional Rastrigin function;
  ``minimize/IPOP-CMA-ES`` on the 2-dimensional one, long enough for its restarts (at
  ``s1``/``s2``'s budget it gives CMA-ES's digests).
* ``pareto/MOEOSMA``, ``pareto/MOEOSMA-LM``: ``eosma.pareto_ik`` at the 6-number pose.
* ``lm/<robot>/single | x0 | q_ref | batch | path`` (paper7dof, panda, iiwa14): EOSMA-LM by
  ``solve_ik`` (a reachable 4×4 pose; from ``x0``; walked towards ``q_ref``),
  ``solve_ik_batch`` (20 reachable poses) and ``solve_path`` (the FK of 20 points of a
  straight joint-space line, from its first point); ``lm/paper7dof/position`` at the
  scenario 1 position, ``lm/paper7dof/fallback`` at the 6-number pose, out of reach, so that
  its EOSMA phase runs.

Run from the repository root::

    python benchmarks/digests.py [--check tests/data/digests.json] [--write FILE]
        [--only NAME,PREFIX/,... | --subset] [--cache DIR] [--dump FILE]

``--write`` writes ``{"versions": {...}, "digests": {name: sha256 hex}}``: the versions of
NumPy, numba, llvmlite, libc and Python the child ran with, since the same bits are promised
only for the same libraries. ``--check`` exits 1 when a digest differs from the file (or is
missing there), with a note when the file's libraries differ; ``--only`` keeps the cases
whose name is given or starts with a given prefix ending in ``/``, ``--subset`` those of
``tests/test_digests.py`` (:data:`SUBSET`);
``--cache`` is the numba cache's base folder (its ``eosma-portable`` subfolder is used; an
empty folder gives a cold run); ``--dump`` pickles each case's fields, to find the first
differing values of a digest that changed.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import pickle
import struct
import subprocess
import sys
import tempfile
import time
from dataclasses import fields, is_dataclass
from pathlib import Path

POSITION = [0.5, -0.75, 0.75]  # the paper's scenario 1 target
POSE = [0.5, -0.75, 0.75, 0.3, -0.4, 1.2]  # position + Eq. 26 angles (scenario 2)
BUDGET = {"pop_size": 16, "max_iter": 8, "max_failures": 1}  # MTDE needs 15
MO_BUDGET = {"pop_size": 20, "max_iter": 10, "archive_size": 20}
ROBOTS = ("paper7dof", "panda", "iiwa14")
N_POSES = 20
#: The cases of the test (tests/test_digests.py): EOSMA, MOEOSMA and EOSMA-LM's single, batch
#: and path solves (each other algorithm costs the cold suite a compile; the script covers them).
SUBSET = ("s1/EOSMA", "s2/EOSMA", "pareto/MOEOSMA", "lm/paper7dof/position", "lm/paper7dof/single",
          "lm/paper7dof/x0", "lm/paper7dof/q_ref", "lm/paper7dof/batch", "lm/paper7dof/path",
          "lm/panda/single")

# Result fields, in the order they are hashed (a field a result lacks is hashed as None).
IK_FIELDS = ("q", "success", "reason", "position_error", "orientation_error",
             "rotation_error", "fitness", "nfev", "nit", "restarts", "within_limits",
             "history", "run_fitness", "found_from", "reached_rotation")
BATCH_FIELDS = ("q", "success", "reason", "position_error", "rotation_error", "nfev",
                "attempts", "found_from", "rotation_index")
PATH_FIELDS = ("q", "success", "position_error", "rotation_error", "steps", "discontinuities")
OPT_FIELDS = ("x", "fun", "nfev", "nit", "history", "success", "message")
PARETO_FIELDS = ("q", "F", "knee", "nfev")  # not the hypervolume: moocore's, from F


def _feed(h, v) -> None:
    """Hash ``v`` into ``h`` with a type tag, so that different structures never collide."""
    import numpy as np

    if v is None:
        h.update(b"N")
    elif isinstance(v, bool | np.bool_):
        h.update(b"B" + bytes([bool(v)]))
    elif isinstance(v, int | np.integer):
        h.update(b"I" + struct.pack("<q", int(v)))
    elif isinstance(v, float | np.floating):
        h.update(b"F" + struct.pack("<d", float(v)))
    elif isinstance(v, str):
        data = v.encode()
        h.update(b"S" + struct.pack("<q", len(data)) + data)
    elif isinstance(v, np.ndarray) and v.dtype.kind in "biuf":
        dtype = {"b": "u1", "i": "<i8", "u": "<i8", "f": "<f8"}[v.dtype.kind]
        h.update(b"A" + v.dtype.kind.encode() + struct.pack(f"<{v.ndim + 1}q", v.ndim, *v.shape))
        h.update(np.ascontiguousarray(v, dtype=dtype).tobytes())
    elif isinstance(v, np.ndarray | list | tuple):
        items = list(v.ravel()) if isinstance(v, np.ndarray) else list(v)
        h.update(b"L" + struct.pack("<q", len(items)))
        for item in items:
            _feed(h, item)
    elif is_dataclass(v):
        h.update(b"D" + type(v).__name__.encode())
        for f in fields(v):
            _feed(h, getattr(v, f.name))
    else:
        raise TypeError(f"cannot hash a {type(v).__name__}")


def digest(res, names: tuple[str, ...]) -> tuple[str, dict]:
    """The SHA-256 hex digest of ``res``'s fields ``names``, and those fields."""
    values = {name: getattr(res, name, None) for name in names}
    h = hashlib.sha256()
    for name in names:
        _feed(h, name)
        _feed(h, values[name])
    return h.hexdigest(), values


def cases() -> dict:
    """name → (a function of no arguments that runs the case, the result fields hashed)."""
    import numpy as np

    import eosma

    out = {}
    for name in eosma.algorithm_names(multiobjective=False, builtin=True):
        for tag, target in (("s1", POSITION), ("s2", POSE)):
            out[f"{tag}/{name}"] = (lambda n=name, t=target: eosma.solve_ik(
                "paper7dof", t, method=n, seed=11, **BUDGET)), IK_FIELDS
    out["minimize/EOSMA"] = (lambda: eosma.minimize(
        eosma.Problem.test_function("rastrigin", 7), "EOSMA", seed=5, pop_size=12,
        max_iter=20)), OPT_FIELDS
    out["minimize/IPOP-CMA-ES"] = (lambda: eosma.minimize(  # restarts (none in s1/s2's budget)
        eosma.Problem.test_function("rastrigin", 2), "IPOP-CMA-ES", seed=5, pop_size=8,
        max_iter=300)), OPT_FIELDS
    for method in ("MOEOSMA", "MOEOSMA-LM"):
        out[f"pareto/{method}"] = (lambda m=method: eosma.pareto_ik(
            "paper7dof", POSE, method=m, seed=3, **MO_BUDGET)), PARETO_FIELDS
    out["lm/paper7dof/position"] = (lambda: eosma.solve_ik("paper7dof", POSITION, seed=2),
                                    IK_FIELDS)
    out["lm/paper7dof/fallback"] = (lambda: eosma.solve_ik(  # out of reach: EOSMA phase
        "paper7dof", POSE, seed=2, max_failures=60)), IK_FIELDS
    for robot in ROBOTS:
        chain = eosma.get_robot(robot)
        rng = np.random.default_rng(sum(map(ord, robot)))
        q_a, q_b = chain.random_q(rng), chain.random_q(rng)
        pose = chain.fk(q_a)
        near = np.clip(q_a + 0.2, chain.lower, chain.upper)
        poses = chain.fk(chain.random_q(rng, N_POSES))
        line = chain.fk(q_a + np.linspace(0.0, 0.5, N_POSES)[:, None] * (q_b - q_a))
        out[f"lm/{robot}/single"] = (lambda r=robot, p=pose: eosma.solve_ik(r, p, seed=1),
                                     IK_FIELDS)
        out[f"lm/{robot}/x0"] = (lambda r=robot, p=pose, x=near: eosma.solve_ik(
            r, p, x0=x, seed=1)), IK_FIELDS
        out[f"lm/{robot}/q_ref"] = (lambda r=robot, p=pose, x=near: eosma.solve_ik(
            r, p, q_ref=x, seed=1)), IK_FIELDS
        out[f"lm/{robot}/batch"] = (lambda r=robot, p=poses: eosma.solve_ik_batch(
            r, p, seed=4)), BATCH_FIELDS
        out[f"lm/{robot}/path"] = (lambda r=robot, p=line, q=q_a: eosma.solve_path(
            r, p, q0=q, seed=6)), PATH_FIELDS
    return out


def versions() -> dict[str, str]:
    """What the digests depend on besides eosma: the libraries that compute the numbers."""
    import platform

    import llvmlite
    import numba
    import numpy

    libc = " ".join(platform.libc_ver())
    return {"numpy": numpy.__version__, "numba": numba.__version__,
            "llvmlite": llvmlite.__version__, "libc": libc,
            "python": platform.python_version()}


#: The entries of :func:`versions` that must match for the digests to be comparable (Python's
#: own arithmetic does not change between its versions; its math module calls libc's libm).
COMPARED = ("numpy", "numba", "llvmlite", "libc")


def version_mismatch(recorded: dict[str, str], here: dict[str, str]) -> list[str]:
    """``"numba 0.60.0 → 0.61.0"`` for each compared library whose version differs."""
    return [f"{k} {recorded.get(k)} → {here.get(k)}" for k in COMPARED
            if recorded.get(k) != here.get(k)]


def selected(names, only: list[str] | None) -> list[str]:
    if not only:
        return list(names)
    return [n for n in names if n in only or any(p.endswith("/") and n.startswith(p)
                                                  for p in only)]


def child(out_file: str, only: list[str] | None, dump: str | None) -> None:
    """Compute the digests in this (portable-mode) process, as JSON into ``out_file``."""
    import eosma
    from eosma.bench.fingerprint import cpu_target

    if cpu_target()["mode"] != "portable":
        sys.exit("digests: this process is not in portable mode")
    table = cases()
    chosen = selected(table, only)
    if only and len(chosen) < len(only):
        sys.exit(f"digests: no case for some of {only}")
    out, dumped, times = {}, {}, {}
    for name in chosen:
        run, names = table[name]
        t = time.perf_counter()
        out[name], dumped[name] = digest(run(), names)
        times[name] = time.perf_counter() - t
    if dump:
        with open(dump, "wb") as f:
            pickle.dump(dumped, f)
    Path(out_file).write_text(json.dumps({"eosma": eosma.__file__, "versions": versions(),
                                          "digests": out, "times": times}))


def compute(only: list[str] | None = None, cache: str | None = None,
            dump: str | None = None) -> dict:
    """Run the child in portable mode: {"eosma": its module file, "versions", "digests",
    "times"}."""
    from eosma.bench.fingerprint import portable_env

    env = {**os.environ, **portable_env()}
    if cache:  # as portable_env() names it under $NUMBA_CACHE_DIR
        env["NUMBA_CACHE_DIR"] = str(Path(cache) / "eosma-portable")
    with tempfile.TemporaryDirectory() as tmp:
        out_file = Path(tmp) / "digests.json"
        args = [sys.executable, str(Path(__file__).resolve()), "--child", str(out_file)]
        if only:
            args += ["--only", ",".join(only)]
        if dump:
            args += ["--dump", dump]
        proc = subprocess.run(args, env=env, capture_output=True, text=True)
        if proc.returncode:
            raise RuntimeError(f"the portable-mode child failed ({proc.returncode}):\n"
                               f"{(proc.stdout + proc.stderr)[-3000:]}")
        return json.loads(out_file.read_text())


def compare(digests: dict[str, str], expected: dict[str, str]) -> list[str]:
    """The names whose digest differs from ``expected`` or is missing there."""
    return [n for n, d in digests.items() if expected.get(n) != d]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--write", metavar="FILE",
                   help="write the digests to FILE (JSON; with --only, update its entries)")
    p.add_argument("--check", metavar="FILE", help="compare with the digests in FILE")
    p.add_argument("--only", help="comma-separated case names or prefixes ending in '/'")
    p.add_argument("--subset", action="store_true", help="the test's cases only")
    p.add_argument("--cache", metavar="DIR", help="numba cache base folder")
    p.add_argument("--dump", metavar="FILE", help="pickle every case's hashed fields")
    p.add_argument("--child", metavar="OUT", help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    only = list(SUBSET) if args.subset else (args.only.split(",") if args.only else None)
    if args.child:
        child(args.child, only, args.dump)
        return 0
    t = time.perf_counter()
    result = compute(only, args.cache, args.dump)
    wall = time.perf_counter() - t
    digests = result["digests"]
    recorded = json.loads(Path(args.check).read_text()) if args.check else {}
    expected = recorded.get("digests", {})
    for name, d in digests.items():
        mark = ("" if not args.check else "  same" if expected.get(name) == d
                else "  DIFFERS" if name in expected else "  new")
        print(f"{name:28s} {d[:16]}  {result['times'][name]:7.2f} s{mark}")
    print(f"{len(digests)} digests in {wall:.1f} s (eosma from {result['eosma']})")
    if args.write:  # a selection updates its entries of an existing file
        out = Path(args.write)
        kept = json.loads(out.read_text())["digests"] if only and out.exists() else {}
        out.write_text(json.dumps({"versions": result["versions"],
                                   "digests": dict(sorted({**kept, **digests}.items()))},
                                  indent=1) + "\n")
    if args.check:
        for line in version_mismatch(recorded.get("versions", {}), result["versions"]):
            print(f"note: recorded with other library versions ({line}): digests may differ")
        bad = compare(digests, expected)
        if bad:
            print(f"{len(bad)} differ: {', '.join(bad)}")
            return 1
        print("all equal")
    return 0


if __name__ == "__main__":
    sys.exit(main())
