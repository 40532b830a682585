"""Helpers shared by several test modules."""

import os
import subprocess
import sys

import numpy as np

from eosma.objectives import Problem


def recording(func, dim, bound):
    """``func`` (a batch objective) on [−bound, bound]^dim as a Python-callback problem, and
    the list of every population it was asked to evaluate."""
    seen = []

    def f(X):
        seen.append(X.copy())
        return func(X)

    return Problem.from_callable(f, np.full(dim, -bound), np.full(dim, bound)), seen


def zdt1(n=5):
    """ZDT1 on n variables as a Python-callback problem, and the list of every population it
    was asked to evaluate."""
    seen = []

    def f(X):
        seen.append(X.copy())
        g = 1 + 9 * X[:, 1:].mean(axis=1)
        return np.column_stack([X[:, 0], g * (1 - np.sqrt(X[:, 0] / g))])

    return Problem.from_callable(f, np.zeros(n), np.ones(n), n_obj=2), seen


def table_rows(markdown: str, header_start: str) -> dict[str, list[str]]:
    """The rows of the Markdown table whose header starts with ``header_start``, by first
    cell."""
    lines = markdown.splitlines()
    i = next(k for k, line in enumerate(lines) if line.startswith(header_start))
    rows = {}
    for line in lines[i + 2:]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        rows[cells[0]] = cells[1:]
    return rows


def stored_content(out) -> list[dict]:
    """A study store's rows without the fields a rerun may change (timings, session, time
    stamp), histories as bytes: equal lists mean bit-identical results."""
    from eosma.bench.store import TIMING_FIELDS, Store

    with Store.open(out) as store:
        rows = store.results()
    for r in rows:
        for key in TIMING_FIELDS:
            del r[key]
        r["history"] = r["history"].tobytes()
    return rows


def interrupt_then_resume(spec, out, error, n_tasks: int) -> int:
    """Run ``spec`` into ``out`` until ``error`` is raised after three stored tasks, check what
    the store kept (its session marked interrupted or failed), then resume on two workers and
    check that exactly the rest ran; the number of tasks kept before the resume."""
    import pytest

    from eosma.bench.runner import run_experiment
    from eosma.bench.store import Store

    def stop_after_three(n_stored: int) -> None:
        if n_stored >= 3:
            raise error("injected")

    with pytest.raises(error):
        run_experiment(spec, out, workers=1, on_batch=stop_after_three)
    with Store.open(out) as store:
        kept = store.count()
        status = "interrupted" if error is KeyboardInterrupt else "failed"
        assert [s["status"] for s in store.sessions()] == [status]
    assert 3 <= kept < n_tasks
    summary = run_experiment(spec, out, workers=2)
    assert (summary.done_before, summary.done_now) == (kept, n_tasks - kept)
    return kept


# A script's opening that records, in ``names``, every eosma function numba compiles while a
# block runs under ``with event.install_listener('numba:compile', L()):``.
COMPILE_NAMES = (
    "from numba.core import event\n"
    "names = []\n"
    "class L(event.Listener):\n"
    "    def on_start(self, ev):\n"
    "        f = ev.data['dispatcher'].py_func\n"
    "        if f.__module__.startswith('eosma'): names.append(f.__qualname__)\n"
    "    def on_end(self, ev): pass\n")


def run_fresh(args: list[str], cache, **env: str) -> str:
    """The output of ``python *args`` in a fresh process whose numba cache is ``cache``."""
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, check=True,
                          env={**os.environ, "NUMBA_CACHE_DIR": str(cache), **env}).stdout
