"""Parallel kernels called from several Python threads at once: numba's ``workqueue``
threading layer is not thread-safe and aborts the whole process ("Concurrent access has been
detected") when two threads launch parallel regions at the same time; ``omp`` and ``tbb`` take
concurrent launches. :func:`parallel_section` runs the parallel kernel calls of a batch or a
path one at a time until a parallel region has shown which layer numba chose, and from then on
only under ``workqueue`` (the others run concurrently, unlocked)."""

from __future__ import annotations

import contextlib
import sys
import threading
from collections.abc import Iterator

_lock = threading.Lock()
_concurrent = False  # True once numba's layer is known to take concurrent launches


@contextlib.contextmanager
def parallel_section() -> Iterator[None]:
    """Around a call of a ``parallel=True`` kernel: one at a time unless numba's threading
    layer is known to be thread-safe (see the module text)."""
    if _concurrent:
        yield
        return
    with _lock:
        yield
        _learn_layer()


def _learn_layer() -> None:
    """Set :data:`_concurrent` once numba says which threading layer its parallel regions
    run on (it can tell only after the first one ran)."""
    global _concurrent
    numba = sys.modules.get("numba")
    if numba is None:
        return
    try:
        layer = numba.threading_layer()
    except ValueError:  # no parallel region has run yet
        return
    _concurrent = layer != "workqueue"
