"""What a stored result depends on besides its spec: eosma's code, the library versions and the
CPU target numba compiles for. The store keeps the fingerprint of the run that made it; a
resume with another one is refused unless asked for (``--allow-mixed``), and then flagged.

Portable mode (``bench run --portable``) makes results bit-identical across x86-64 CPUs with
the same library versions. Its worker processes start with :func:`portable_env`: numba
compiles for the ``generic`` x86-64 target with no extra features, the one FMA contraction of
the kernels is off (``EOSMA_PORTABLE=1``), NumPy keeps to its baseline SIMD code, glibc's libm
to its non-FMA variants, and compiled kernels go to a cache of their own.
"""

from __future__ import annotations

import hashlib
import json
import os
import platform
from collections.abc import Mapping, Sequence
from functools import lru_cache
from pathlib import Path

NATIVE, PORTABLE = "native", "portable"
#: Modules that only present stored results (reports, figures, command line), left out of
#: the source hash so that changing them does not block a resume; a name ending in ``/`` is a
#: folder (every module in it).
PRESENTATION = frozenset({
    "cli/", "progress.py", "bench/report.py", "bench/mo_report.py",
    "bench/figures.py", "bench/paper_tables.py", "bench/stats.py", "bench/compare.py",
    "bench/report_format.py"})
_LABELS = {"eosma": "eosma", "source": "source", "python": "Python", "numpy": "NumPy",
           "numba": "numba", "llvmlite": "llvmlite", "mode": "mode", "cpu_name": "CPU target",
           "cpu_features": "CPU features"}


@lru_cache(maxsize=1)
def source_hash() -> str:
    """SHA-256 (first 16 hex digits) over the path and bytes of every eosma module except
    the presentation ones."""
    root = Path(__file__).resolve().parents[1]
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root).as_posix()
        if rel not in PRESENTATION and not any(
                rel.startswith(p) for p in PRESENTATION if p.endswith("/")):
            digest.update(rel.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def cpu_target() -> dict[str, str]:
    """What this process's numba compiles for: CPU name and features, and the mode
    (portable when the kernels were loaded without FMA contraction for the generic CPU)."""
    from numba.core.registry import cpu_target as numba_target

    from eosma.kinematics import _kernels

    _, name, features = numba_target.target_context.codegen().magic_tuple()
    portable = _kernels.PORTABLE and name == "generic"
    return {"mode": PORTABLE if portable else NATIVE, "cpu_name": name,
            "cpu_features": features}


def current(portable: bool) -> dict[str, str]:
    """The fingerprint of a run from this process: versions, source hash, mode and the CPU
    target its local workers compile for (``generic`` in portable mode, else this process's)."""
    import llvmlite
    import numba
    import numpy

    import eosma

    target = ({"mode": PORTABLE, "cpu_name": "generic", "cpu_features": ""} if portable
              else {**cpu_target(), "mode": NATIVE})
    return {"eosma": eosma.__version__, "source": source_hash(),
            "python": platform.python_version(), "numpy": numpy.__version__,
            "numba": numba.__version__, "llvmlite": llvmlite.__version__, **target}


def target_of(fingerprint: Mapping[str, str]) -> dict[str, str]:
    return {k: fingerprint.get(k, "") for k in ("mode", "cpu_name", "cpu_features")}


def differences(old: Mapping[str, str], new: Mapping[str, str]) -> list[str]:
    """What changed, one phrase per field, e.g. ``"numba 0.60.0 → 0.61.0"``."""
    out = []
    for key, label in _LABELS.items():
        a, b = old.get(key), new.get(key)
        if a == b:
            continue
        if key == "cpu_features":
            fa, fb = set((a or "").split(",")), set((b or "").split(","))
            out.append(f"{label} ({len(fa ^ fb)} differ)")
        else:
            out.append(f"{label} {a or '—'} → {b or '—'}")
    return out


def summary(fingerprint: Mapping[str, str]) -> str:
    """One line for reports."""
    if not fingerprint:
        return "not recorded (the store predates fingerprints)"
    f = fingerprint
    return (f"eosma {f.get('eosma')} (source {f.get('source')}), Python {f.get('python')}, "
            f"NumPy {f.get('numpy')}, numba {f.get('numba')}, llvmlite {f.get('llvmlite')}; "
            f"{f.get('mode')} mode, CPU target {f.get('cpu_name')}")


def _cache_root() -> Path:
    base = os.environ.get("NUMBA_CACHE_DIR")
    if base:
        return Path(base) / "eosma-portable"
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(xdg) / "eosma" / "numba-portable"


def portable_env() -> dict[str, str]:
    """Environment variables for a portable-mode worker (set before it imports numba)."""
    env = {"EOSMA_PORTABLE": "1", "NUMBA_CPU_NAME": "generic", "NUMBA_CPU_FEATURES": "",
           "NUMBA_DISABLE_INTEL_SVML": "1", "NUMBA_CACHE_DIR": str(_cache_root())}
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__
    except ImportError:  # pragma: no cover - NumPy < 2
        # the same module under its NumPy 1 name
        from numpy.core._multiarray_umath import __cpu_dispatch__  # type: ignore[no-redef]
    if __cpu_dispatch__:
        env["NPY_DISABLE_CPU_FEATURES"] = " ".join(__cpu_dispatch__)
    tunables = [t for t in os.environ.get("GLIBC_TUNABLES", "").split(":") if t]
    env["GLIBC_TUNABLES"] = ":".join([*tunables, "glibc.cpu.hwcaps=-AVX2,-FMA,-FMA4"])
    return env


def check_resume(store, fingerprint: Mapping[str, str], allow_mixed: bool) -> list[str]:
    """Before adding rows to ``store`` (a :class:`eosma.bench.store.Store`): refuse when
    they would be made with another fingerprint than its own, unless ``allow_mixed`` (each
    session records its fingerprint, and the report flags a mix). A store without rows or
    fingerprint takes this one. Returns what differs (allowed)."""
    from eosma.bench.errors import BenchError

    old = store.fingerprint()
    if old == dict(fingerprint):
        return []
    if not old and not store.count():
        store.set_meta("fingerprint", dict(fingerprint))
        return []
    changes = (", ".join(differences(old, fingerprint)) if old else
               "its rows predate code fingerprints")
    if not allow_mixed:
        raise BenchError(
            f"{store.path.parent} was run with other code, libraries or CPU target "
            f"({changes}); resuming would mix results: finish it with what started it, "
            "choose another --out, or pass --allow-mixed to resume anyway (the report then "
            "flags the mix)")
    return [changes]


def check_targets(store, fingerprint: Mapping[str, str] | None, allow_mixed: bool) -> None:
    """The targets just computed differ from ``store``'s: a :class:`BenchError`, unless
    they were computed with another fingerprint and ``allow_mixed`` (the run then goes on
    with the stored targets)."""
    from eosma.bench.errors import BenchError

    old = store.fingerprint()
    changed = differences(old, fingerprint) if old and fingerprint else []
    folder = store.path.parent
    if not changed:
        raise BenchError(f"{folder} was made with other targets (has the targets file "
                         "changed?); choose another --out")
    if not allow_mixed:
        raise BenchError(
            f"{folder} was made with other targets, computed with other code or CPU target "
            f"({', '.join(changed)}); run it as it was started (e.g. with or without "
            "--portable), choose another --out, or pass --allow-mixed to go on with its "
            "stored targets (the report then flags the mix)")


def check_workers(reported: Sequence[Mapping[str, str]], fingerprint: Mapping[str, str],
                  allow_mixed: bool) -> tuple[dict[str, str], list[str]]:
    """Compare the CPU targets the workers reported with the run's fingerprint. Returns the
    fingerprint of the rows they will make (with the workers' targets, ``a | b`` where
    they differ) and the differences, which raise a :class:`BenchError` unless
    ``allow_mixed``."""
    from eosma.bench.errors import BenchError

    expected = target_of(fingerprint)
    found: list[str] = []
    for worker in reported:
        diff = ", ".join(differences(expected, target_of(worker)))
        if diff and diff not in found:
            found.append(diff)
    if not found:
        return dict(fingerprint), []
    if not allow_mixed:
        hint = (" (portable mode on Dask needs workers started with the environment of "
                "eosma.bench.fingerprint.portable_env())" if expected["mode"] == PORTABLE
                else "")
        raise BenchError(f"the workers compile for another CPU target than this run's "
                         f"fingerprint ({'; '.join(found)}){hint}; pass --allow-mixed to run "
                         "anyway (the report then flags the mix)")
    seen = {k: " | ".join(dict.fromkeys(w.get(k, "") for w in reported)) for k in expected}
    return {**fingerprint, **seen}, found


def report_lines(sessions: Sequence[Mapping]) -> list[str]:
    """Markdown lines on the sessions' fingerprints, flagging a store that mixes them."""
    by: dict[str, list[int]] = {}
    prints: dict[str, Mapping] = {}
    for s in sessions:
        key = json.dumps(s.get("fingerprint"), sort_keys=True)
        by.setdefault(key, []).append(s["id"])
        prints[key] = s.get("fingerprint") or {}
    if len(by) <= 1:
        return [f"Code and CPU target: {summary(next(iter(prints.values()), {}))}."]
    first = next(iter(prints.values()))
    lines = ["**Mixed results**: the sessions ran with different code, libraries or CPU "
             "targets (resumed with `--allow-mixed`), so rows may differ from what one "
             "version gives:", ""]
    for key, ids in by.items():
        diff = ", ".join(differences(first, prints[key])) if prints[key] is not first else ""
        lines.append(f"- session{'s' if len(ids) > 1 else ''} {', '.join(map(str, ids))}: "
                     f"{summary(prints[key])}" + (f" (differs in {diff})" if diff else ""))
    return lines


def is_mixed(sessions: Sequence[Mapping]) -> bool:
    return len({json.dumps(s.get("fingerprint"), sort_keys=True) for s in sessions}) > 1
