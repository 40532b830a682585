"""Where batches run: local worker processes (default) or a Dask distributed cluster.

Both give ``slots`` (tasks that run at once), ``submit(tasks)`` returning a
``concurrent.futures.Future`` of :func:`eosma.bench.worker.run_batch`'s rows, ``abort()``
(drop queued and running batches now) and ``close()``. Workers are warmed up (kernels loaded)
before the first batch.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import multiprocessing as mp
import os
import re
import socket
import time
from collections.abc import Callable, Iterator
from concurrent.futures.process import BrokenProcessPool
from typing import Any, TypeVar

from eosma.bench.errors import BenchError
from eosma.bench.fingerprint import cpu_target, portable_env
from eosma.bench.lifetime import tie_to_parent
from eosma.bench.worker import SolveSettings, Task, init_worker, ping, run_batch, warm_up

T = TypeVar("T")
# [scheme://]host:port, host a name, IPv4 or [IPv6]
_ADDRESS = re.compile(r"^(?:(?P<scheme>tcp|tls|ws|wss|ucx)://)?"
                      r"(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9][A-Za-z0-9._-]*):(?P<port>\d{1,5})$")


def scheduler_address(address: str) -> tuple[str, str, int]:
    """(scheme, host, port) of a Dask scheduler address, or a :class:`BenchError`."""
    if address.startswith("inproc://"):  # a cluster in this process (the Python API)
        return "inproc", "", 0
    m = _ADDRESS.match(address.strip())
    if m is None or not 1 <= int(m["port"]) <= 65535:
        raise BenchError(f"--scheduler {address!r} is not a scheduler address; give "
                         "[tcp://]HOST:PORT, e.g. tcp://127.0.0.1:8786")
    return m["scheme"] or "tcp", m["host"].strip("[]"), int(m["port"])


def check_scheduler(address: str, timeout_s: float = 5.0) -> None:
    """Refuse a malformed address, and one where nothing listens (within ``timeout_s``),
    before Dask's own retries and before any work."""
    scheme, host, port = scheduler_address(address)
    if scheme in ("tcp", "tls", "ws", "wss"):
        try:
            socket.create_connection((host, port), timeout=timeout_s).close()
        except OSError as exc:
            raise BenchError(f"cannot reach the Dask scheduler at {address}: "
                             f"{exc.strerror or exc}") from None


def _fork_context() -> mp.context.BaseContext | None:
    return mp.get_context("fork") if "fork" in mp.get_all_start_methods() else None


@contextlib.contextmanager
def _environment(env: dict[str, str]) -> Iterator[None]:
    """``env`` in os.environ for processes started meanwhile; restored afterwards."""
    old = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    try:
        yield
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def call_portable(fn: Callable[..., T], *args: Any) -> T:
    """``fn(*args)`` in a fresh portable-mode process (for what the parent computes, e.g.
    random targets by FK, as its own numba compiles for this CPU)."""
    with _environment(portable_env()), cf.ProcessPoolExecutor(
            1, mp_context=mp.get_context("spawn"), initializer=tie_to_parent,
            initargs=(os.getpid(),)) as pool:
        return pool.submit(fn, *args).result()


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


class LocalPool:
    """``workers`` processes of this machine, one task at a time each, tied to this process
    (they die with it, however it dies)."""

    kind = "local processes"

    def __init__(self, workers: int, settings: SolveSettings, methods: tuple[str, ...],
                 portable: bool = False) -> None:
        if workers < 1:
            raise BenchError(f"--workers must be at least 1, got {workers}")
        self.slots = workers
        # With fork the workers inherit the kernels the parent loads here; elsewhere each
        # worker loads them in its initializer. Either way before its first task. Portable
        # workers are fresh interpreters (spawn) that start with portable_env(), as numba
        # reads its target when imported.
        context = None if portable else _fork_context()
        if context is not None:
            warm_up(settings, methods)
        self._pool = cf.ProcessPoolExecutor(
            workers, mp_context=mp.get_context("spawn") if portable else context,
            initializer=init_worker, initargs=(settings, methods, os.getpid()))
        self._settings = settings
        with _environment(portable_env() if portable else {}):
            self.worker_targets = self._start(workers)  # all workers start in here

    def _start(self, workers: int) -> list[dict]:
        """Start the workers; what each ping answered (pid and CPU target)."""
        pings = [self._pool.submit(ping) for _ in range(workers)]
        try:
            cf.wait(pings)
            return [f.result() for f in pings]
        except BaseException as exc:
            self.abort()
            if isinstance(exc, BrokenProcessPool):
                raise BenchError("the worker processes failed to start (see their error "
                                 "above)") from None
            raise

    def submit(self, tasks: list[Task]) -> cf.Future:
        return self._pool.submit(run_batch, self._settings, tasks)

    def abort(self, timeout_s: float = 5.0) -> None:
        """Drop queued and running batches now: kill the workers (SIGKILL: nothing of theirs
        is worth keeping, and a worker that ignores SIGTERM must not outlive the run), unblock
        the pool's pipes, and give its management thread at most ``timeout_s`` seconds to
        end.

        A worker killed while sending a result leaves half a message in the result pipe,
        and the management thread would wait for the rest for ever (this process holds the
        pipe's write end too), and so would the interpreter at exit. Closing that end turns
        the wait into an EOF, which the thread takes for a broken pool: it then closes the
        call queue's reader itself (closing it here too could close a reused descriptor)."""
        pool = self._pool
        processes = list((getattr(pool, "_processes", None) or {}).values())
        manager = getattr(pool, "_executor_manager_thread", None)
        call_queue = getattr(pool, "_call_queue", None)
        result_queue = getattr(pool, "_result_queue", None)
        for p in processes:
            p.kill()
        deadline = time.monotonic() + timeout_s
        for p in processes:
            p.join(max(0.0, deadline - time.monotonic()))
        if result_queue is not None:
            result_queue._writer.close()
        if call_queue is not None:  # no wait for its feeder thread (its reader is gone)
            call_queue.cancel_join_thread()
        pool.shutdown(wait=False, cancel_futures=True)
        if manager is not None:
            manager.join(max(0.1, deadline - time.monotonic()))

    def close(self) -> None:
        self._pool.shutdown(wait=True)


class DaskPool:
    """The workers of a Dask distributed scheduler at ``address`` (one thread per worker
    keeps one task per core; every worker needs eosma installed). Workers that join later
    are warmed up by a worker plugin and used too."""

    kind = "dask"

    def __init__(self, address: str, settings: SolveSettings, methods: tuple[str, ...],
                 connect_timeout_s: float = 5.0, workers_timeout_s: float = 60.0) -> None:
        from eosma.extras import MissingExtraError, require

        try:
            require("distributed", "--scheduler (a Dask cluster)")
        except MissingExtraError as exc:
            raise BenchError(str(exc)) from None
        from distributed import Client

        from eosma.bench.dask_plugin import WarmUp
        check_scheduler(address, connect_timeout_s)
        try:
            self._client = Client(address, timeout=connect_timeout_s, set_as_default=False)
        except (OSError, TimeoutError) as exc:
            raise BenchError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
        try:
            self._client.wait_for_workers(1, timeout=workers_timeout_s)
            self._client.register_plugin(WarmUp(settings, methods), name=WarmUp.name)
            self.worker_targets = list(self._client.run(cpu_target).values())
        except (OSError, TimeoutError) as exc:
            self._client.close()
            raise BenchError(f"the Dask scheduler at {address} has no worker ready: "
                             f"{exc}") from None
        self._slots, self._checked = self._count_threads(), time.monotonic()
        self._settings = settings
        self._executor = self._client.get_executor(pure=False)

    def _count_threads(self) -> int:
        return max(1, sum(self._client.nthreads().values()))

    @property
    def slots(self) -> int:
        """Worker threads of the cluster, checked every few seconds (workers may join)."""
        if time.monotonic() - self._checked > 5.0:
            self._slots, self._checked = self._count_threads(), time.monotonic()
        return self._slots

    def submit(self, tasks: list[Task]) -> cf.Future:
        return self._executor.submit(run_batch, self._settings, tasks)

    def abort(self) -> None:
        self._executor.shutdown(wait=False)
        self._client.close()

    def close(self) -> None:
        self._executor.shutdown(wait=False)
        self._client.close()


def check_pool_options(workers: int | None, scheduler: str | None) -> None:
    """Refuse bad ``workers`` / ``scheduler`` values before any work starts."""
    if scheduler is not None:
        if workers is not None:
            raise BenchError("give --workers (local processes) or --scheduler (a Dask "
                             "cluster, whose worker threads are the slots), not both")
        check_scheduler(scheduler)
    elif workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                  or workers < 1):
        raise BenchError(f"--workers must be at least 1, got {workers}")


def make_pool(settings: SolveSettings, methods: tuple[str, ...], *, workers: int | None,
              scheduler: str | None, portable: bool = False) -> LocalPool | DaskPool:
    """A Dask pool when ``scheduler`` is given, else local processes (all cores by default;
    in portable mode started with :func:`eosma.bench.fingerprint.portable_env`)."""
    check_pool_options(workers, scheduler)
    if scheduler is not None:
        return DaskPool(scheduler, settings, methods)
    return LocalPool(default_workers() if workers is None else workers, settings, methods,
                     portable)
