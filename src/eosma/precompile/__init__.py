"""Compile a first run's functions in a second process while this one compiles too (issue 11:
a first run in seconds).

A first solve with one of the registry's algorithms compiles its kernel and, before that, each
function the kernel calls: the helpers (bound repair, greedy selection, the generator, …),
the forward kinematics and orientation kernels, and for MOEOSMA-LM the front polish after the
search. numba compiles one function at a time, so one core does all of it while a second one
idles. Only the kernel and the objective dispatch take the problem record; every other
function's argument types are arrays and scalars that the code fixes. They are listed per
algorithm, in the order a first solve compiles them, in ``eosma/precompile/signatures.json``
(written by ``python -m eosma.precompile --record``; a test fails when it is stale).

:func:`start` launches ``python -m eosma.precompile NAME``, which compiles them into eosma's
disk cache (:mod:`eosma._cache`) from the last to the first, while this process compiles from
the first. numba looks in the cache before it compiles a function, so each process loads what
the other one has finished, and they meet in the middle (a race costs only the saving). The
machine code is that of a one-process compile: numba loads a cached function with its bitcode,
which it links into a caller as it links a fresh one.

The command line starts it (``eosma demo``, ``solve --method NAME``, ``pareto``) where some
listed function is not in the cache yet and two or more cores are free to this process;
``EOSMA_PRECOMPILE=0`` turns it off. A running second process is stopped when this one exits.
"""

from __future__ import annotations

import atexit
import importlib
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

Entry = tuple[str, str, tuple[str, ...]]  # module, kernel name, argument types (numba reprs)
SIGNATURES = Path(__file__).with_name("signatures.json")


def helper_signatures() -> dict[str, list[Entry]]:
    """The recorded table (``signatures.json`` beside this module): algorithm → the functions a
    first solve compiles, in that order."""
    table = json.loads(SIGNATURES.read_text(encoding="utf-8"))
    return {name: [(m, k, tuple(sig)) for m, k, sig in entries]
            for name, entries in table.items()}


def _entries(method: str) -> list[Entry] | None:
    table = helper_signatures()
    names = {name.upper(): name for name in table}
    name = names.get(method.upper()) if isinstance(method, str) else None
    return None if name is None else table[name]


def _cached(folder: Path) -> set[str]:
    """``module.function`` of each function numba's cache in ``folder`` holds (numba names its
    index ``<module's last part>.<function>-<line>.py<version>.nbi``)."""
    return {path.name.rsplit("-", 1)[0] for path in folder.rglob("*.nbi")}


def cached(function: str) -> bool:
    """Whether numba's disk cache of this eosma holds ``function`` (``module.name`` by the
    module's last part, e.g. ``eosma.eosma_kernel``), so that a run loads it rather than
    compiles it (for some argument types at least)."""
    import eosma

    folder = Path(eosma.CACHE_FOLDER)
    return folder.is_dir() and function in _cached(folder)


def _cores() -> int:
    affinity = getattr(os, "sched_getaffinity", None)
    return len(affinity(0)) if affinity is not None else (os.cpu_count() or 1)


def start(method: str) -> subprocess.Popen | None:
    """Compile ``method``'s listed functions in a background process where that pays (see the
    module text); returns the process, or None where nothing was started."""
    if os.environ.get("EOSMA_PRECOMPILE", "") == "0" or _cores() < 2:
        return None
    try:
        entries = _entries(method)
    except (OSError, ValueError):  # an install without its table: solve as before
        return None
    if not entries:
        return None
    import eosma

    cached = _cached(eosma.CACHE_FOLDER)
    if all(f"{m.rpartition('.')[2]}.{k}" in cached for m, k, _ in entries):
        return None
    try:
        process = subprocess.Popen([sys.executable, "-m", "eosma.precompile", method],
                                   stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                   stderr=subprocess.DEVNULL)
    except OSError:
        return None
    atexit.register(_stop, process)
    return process


def _stop(process: subprocess.Popen) -> None:
    if process.poll() is None:
        process.terminate()  # numba writes each cache file whole (a rename), so none is torn
        process.wait()


def parse_types(signature: tuple[str, ...]) -> tuple:
    """numba's types from their reprs (as :func:`record` writes them)."""
    from numba.core import types

    return tuple(eval(t, {"__builtins__": {}}, vars(types)) for t in signature)


def compile_helpers(method: str) -> int:
    """Compile ``method``'s listed functions for their listed argument types (numba saves each
    to its disk cache), from the last to the first: the solve compiles them in the listed
    order, so the two processes meet in the middle. Returns how many compiled. One whose types
    no longer type-check is skipped: the solve compiles it as usual."""
    from eosma._jit import Kernel, load_numba

    load_numba()
    done = 0
    for module, name, signature in reversed(_entries(method) or []):
        function = getattr(importlib.import_module(module), name)
        dispatcher = function.dispatcher if isinstance(function, Kernel) else function
        try:
            dispatcher.compile(parse_types(signature))
        except Exception:  # a stale entry, see above
            continue
        done += 1
    return done


def record(method: str) -> list[Entry]:
    """The eosma functions that a first solve with ``method`` compiles, with their argument
    types, in the order it compiles them (run it in a fresh process with an empty cache): a
    position and a pose solve of the paper's arm, or a Pareto front for a multi-objective
    algorithm (with the front polish for MOEOSMA-LM). Left out: functions given the problem
    record (a tuple), whose types depend on the problem, and types that do not read back from
    their repr (a default argument's)."""
    from numba.core import event, types

    from eosma._tiers import compiled_only
    from eosma.ik import solve_ik
    from eosma.ik.methods import get_ik_method
    from eosma.optim import get_algorithm

    ik_method = get_ik_method(method, multiobjective=None)
    if ik_method.algorithm is None:
        raise ValueError(f"{ik_method.name} runs no algorithm of the registry: nothing to record")
    spec = get_algorithm(ik_method.algorithm)

    compiled: list[tuple[Any, tuple]] = []

    class Listener(event.Listener):
        def on_start(self, ev: event.Event) -> None:
            compiled.append((ev.data["dispatcher"].py_func, tuple(ev.data["args"])))

        def on_end(self, ev: event.Event) -> None:
            pass

    pose = [0.5, -0.25, 0.75, 0.0, 0.0, 0.0]
    with compiled_only(), event.install_listener("numba:compile", Listener()):
        if ik_method.multiobjective:  # a Pareto front (with MOEOSMA-LM's polish)
            ik_method.solve("paper7dof", pose, seed=0, pop_size=max(spec.min_pop_size, 10),
                            max_iter=2)
        else:
            for target, metric in (([0.5, -0.75, 0.75], "geodesic"), (pose, "euler"),
                                   (pose, "geodesic")):
                solve_ik("paper7dof", target, method=ik_method.name, metric=metric, seed=0,
                         pop_size=max(spec.min_pop_size, 10), max_iter=2, max_failures=1)
    found: list[Entry] = []
    for func, sig in compiled:
        entry = (func.__module__, func.__qualname__, tuple(repr(t) for t in sig))
        if (func.__module__.startswith("eosma.") and entry not in found
                and not any(isinstance(t, types.BaseTuple) for t in sig)
                and _reads_back(entry[2], sig)):
            found.append(entry)
    return found


def _reads_back(signature: tuple[str, ...], types_: tuple) -> bool:
    try:
        return parse_types(signature) == types_
    except Exception:  # e.g. omitted(default=0.0)
        return False


def recorded_methods() -> list[str]:
    """The built-in IK methods whose first solve :func:`record` lists: those that run an
    algorithm of the registry (every built-in algorithm, and MOEOSMA-LM)."""
    from eosma.ik.methods import get_ik_method, ik_method_names

    return [name for name in ik_method_names(multiobjective=None, builtin=True)
            if get_ik_method(name, multiobjective=None).algorithm is not None]


def record_all(names: list[str]) -> dict[str, list[Entry]]:
    """:func:`record` for each name, each in a fresh process with an empty numba cache."""
    out: dict[str, list[Entry]] = {}
    for name in names:
        with tempfile.TemporaryDirectory() as cache:
            found = Path(cache) / "found.json"
            subprocess.run([sys.executable, "-m", "eosma.precompile", "--record-one", name,
                            str(found)], env={**os.environ, "NUMBA_CACHE_DIR": cache},
                           check=True)
            out[name] = [(m, k, tuple(s)) for m, k, s in json.loads(found.read_text())]
    return out


def write_signatures(table: dict[str, list[Entry]], path: Path = SIGNATURES) -> None:
    """Write the table as :func:`helper_signatures` reads it, one function per line."""
    blocks = []
    for name, entries in table.items():
        rows = ",\n".join(f"  {json.dumps([m, k, list(sig)])}" for m, k, sig in entries)
        blocks.append(f" {json.dumps(name)}: [\n{rows}\n ]")
    path.write_text("{\n" + ",\n".join(blocks) + "\n}\n", encoding="utf-8")


def main(argv: list[str] | None = None) -> Any:
    """``python -m eosma.precompile NAME`` (compile NAME's functions), ``--record-one NAME FILE``
    (write what a first solve with NAME compiles to FILE, as JSON) or ``--record`` (rewrite
    ``signatures.json`` for every built-in algorithm and MOEOSMA-LM)."""
    import gc

    args = sys.argv[1:] if argv is None else argv
    if args == ["--record"]:
        write_signatures(record_all(recorded_methods()))
        return 0
    if len(args) == 3 and args[0] == "--record-one":
        Path(args[2]).write_text(json.dumps(record(args[1])), encoding="utf-8")
        return 0
    if len(args) == 1:
        gc.disable()  # a short-lived process that builds numba's long-lived objects
        compile_helpers(args[0])
        return 0
    raise SystemExit("usage: python -m eosma.precompile NAME | --record-one NAME FILE | --record")
