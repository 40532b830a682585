"""Helpers shared by several test modules."""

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
