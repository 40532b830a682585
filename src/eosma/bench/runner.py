"""The run loop: the tasks of a spec not yet in the store go to the workers in small batches;
rows are stored (one commit per batch) as they come back. Single-objective tasks are
(algorithm, target, run) ``solve_ik`` calls; in a bi-objective spec the one target is fixed and
tasks are (algorithm, run) ``pareto_ik`` calls, stored under the same key with target 0.

Batches start with one task and then grow to about ``TARGET_BATCH_S`` seconds of work (from
the mean task time seen so far), never more than ``MAX_BATCH`` tasks or an even share of what
is left, with two batches per slot in flight, so that workers never wait for the parent and
the parent's cost per task is a small fraction of a millisecond. Ctrl-C (SIGINT) or SIGTERM
stops cleanly: rows already back are stored, queued and running batches are dropped (the
workers are killed), the session is marked "interrupted", and rerunning the same command
resumes. Rows are only added to a store made with the same code fingerprint
(:mod:`eosma.bench.fingerprint`).
"""

from __future__ import annotations

import concurrent.futures as cf
import signal
import threading
import time
from collections import deque
from collections.abc import Callable
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from eosma.bench import fingerprint as fingerprints
from eosma.bench.errors import BenchError
from eosma.bench.executors import call_portable, check_pool_options, make_pool
from eosma.bench.resolve import resolve_algorithms, resolved_params
from eosma.bench.spec import ExperimentSpec, check_size
from eosma.bench.store import Store
from eosma.bench.store_errors import StoreError
from eosma.bench.targets import make_targets
from eosma.bench.worker import SolveSettings, Task
from eosma.progress import progress_bar

TARGET_BATCH_S = 0.2
MAX_BATCH = 64


@dataclass
class RunSummary:
    """What one :func:`run_experiment` call did. Times in seconds; ``task_time_s`` is the sum
    of the workers' wall time around each ``solve_ik`` call, ``solve_time_s`` of its
    ``time_s``."""

    out: Path
    total: int
    done_before: int
    done_now: int = 0
    failures: int = 0
    errors: list[str] = field(default_factory=list)
    executor: str = ""
    slots: int = 0
    startup_s: float = 0.0
    loop_s: float = 0.0
    task_time_s: float = 0.0
    solve_time_s: float = 0.0
    interrupted: bool = False
    mixed: list[str] = field(default_factory=list)

    @property
    def overhead(self) -> float | None:
        """Runner overhead per task as a share of task time: (loop wall × slots − Σ task
        time) / Σ task time; includes workers idle at the end of the run."""
        if self.task_time_s <= 0:
            return None
        return (self.loop_s * self.slots - self.task_time_s) / self.task_time_s


def settings_of(spec: ExperimentSpec) -> SolveSettings:
    return SolveSettings(robot=spec.robot, mode=spec.mode, pop_size=spec.population,
                         max_iter=spec.iterations, max_failures=spec.max_failures,
                         success_threshold=spec.success_threshold, metric=spec.metric,
                         seed=spec.seed, archive_size=spec.archive_size,
                         ref=spec.ref, budget=spec.budget, urdf=spec.urdf, goals=spec.goals)


def all_tasks(spec: ExperimentSpec, targets: np.ndarray) -> list[Task]:
    """Every task, runs outermost and algorithms innermost (so that progress and its time
    estimate see every algorithm from the start)."""
    return [Task(a.label, a.method, tuple(a.params.items()), t, r, targets[t])
            for r in range(spec.runs) for t in range(len(targets)) for a in spec.algorithms]


class Interrupted(KeyboardInterrupt):
    """The run was stopped by ``signum`` (SIGINT or SIGTERM)."""

    def __init__(self, signum: int = signal.SIGINT) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = int(signum)


class _StopFlag:
    """The first SIGINT or SIGTERM sets the flag (the loop stops at its next check); a
    second one raises :class:`Interrupted` at once. Only in the main thread."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self) -> None:
        self.signum: int | None = None
        self._old: dict[int, Any] = {}

    @property
    def is_set(self) -> bool:
        return self.signum is not None

    def _handler(self, signum, frame) -> None:
        if self.is_set:
            raise Interrupted(signum)
        self.signum = signum

    def check(self) -> None:
        if self.signum is not None:
            raise Interrupted(self.signum)

    def __enter__(self) -> _StopFlag:
        if threading.current_thread() is threading.main_thread():
            self._old = {s: signal.signal(s, self._handler) for s in self.SIGNALS}
        return self

    def __exit__(self, *exc: object) -> None:
        for s, old in self._old.items():
            signal.signal(s, old)


class _Progress:
    """A rich progress bar on stderr (tasks done, failures to meet the success rule unless
    ``failures`` is False, tasks that raised, time left), or nothing."""

    def __init__(self, enabled: bool, total: int, done: int, label: str,
                 failed_before: int = 0, failures: bool = True) -> None:
        self._bar = None
        self._failed_before = failed_before
        if not enabled:
            return
        self._bar = progress_bar(("failures {task.fields[failures]}  " if failures else "")
                                 + "errors {task.fields[errors]}")
        self._id = self._bar.add_task(label, total=total, completed=done,
                                      failures=failed_before, errors=0)
        self._bar.start()

    def update(self, advance: int, failures: int, errors: int) -> None:
        if self._bar is not None:
            self._bar.update(self._id, advance=advance,
                             failures=self._failed_before + failures, errors=errors)

    def stop(self) -> None:
        if self._bar is not None:
            self._bar.stop()


def _batch_size(mean_task_s: float | None, left: int, slots: int) -> int:
    if mean_task_s is None:
        return 1
    size = int(TARGET_BATCH_S / max(mean_task_s, 1e-6))
    share = -(-left // (2 * slots))  # ceil: keep the tail balanced across slots
    return max(1, min(size, MAX_BATCH, share))


def run_experiment(spec: ExperimentSpec, out: str | Path, *, workers: int | None = None,
                   scheduler: str | None = None, progress: bool = False,
                   on_batch: Callable[[int], None] | None = None, portable: bool = False,
                   allow_mixed: bool = False) -> RunSummary:
    """Run every task of ``spec`` not yet stored in ``out`` and store each as it finishes.

    ``workers``: local processes (default: all cores); ``scheduler``: a Dask scheduler
    address instead. ``portable``: workers compile for a fixed CPU target, without FMA
    contraction (:func:`eosma.bench.fingerprint.portable_env`; they are started with
    ``spawn``, so a script that calls this needs ``if __name__ == "__main__":``). Random
    targets are then computed in such a process too. ``allow_mixed``: resume a
    store made with another code fingerprint instead of refusing (each session records its
    fingerprint; the report flags the mix).
    ``on_batch(n)`` is called after each commit with the number of rows this call has stored
    (a test hook; an exception it raises stops the run like Ctrl-C). SIGINT and SIGTERM
    raise :class:`Interrupted` once the run has stopped.
    """
    t_start = time.perf_counter()
    check_pool_options(workers, scheduler)
    resolve_algorithms(spec)  # every algorithm loads and takes its parameters
    params = resolved_params(spec)
    if portable and not spec.targets.single_pose:
        targets = call_portable(make_targets, spec)  # FK (or a file), computed as in workers
    else:
        targets = make_targets(spec)
    check_size(spec, len(targets))
    fingerprint = fingerprints.current(portable)
    with _StopFlag() as stop, Store.create_or_resume(out, spec, targets, fingerprint,
                                                     allow_mixed) as store:
        tasks = all_tasks(spec, store.targets())  # the stored ones (JSON keeps every bit)
        done = store.done_keys()
        todo = deque(t for t in tasks if t.key not in done)
        summary = RunSummary(out=Path(out), total=len(tasks), done_before=len(tasks) - len(todo))
        if not todo:
            return summary
        mixed = fingerprints.check_resume(store, fingerprint, allow_mixed)
        stop.check()  # stopped before the workers start
        methods = tuple(dict.fromkeys(e.method for e in spec.algorithms))
        pool = make_pool(settings_of(spec), methods, workers=workers, scheduler=scheduler,
                         portable=portable)
        status, session, bar = "failed", None, None
        t_loop = time.perf_counter()
        try:
            rows_print, by_workers = fingerprints.check_workers(
                pool.worker_targets, fingerprint, allow_mixed)
            summary.mixed = mixed + by_workers
            summary.executor, summary.slots = pool.kind, pool.slots
            session = store.start_session(pool.kind, pool.slots, len(todo), rows_print)
            summary.startup_s = time.perf_counter() - t_start
            bar = _Progress(progress, len(tasks), summary.done_before, spec.name,
                            store.count(failed_only=True), failures=not spec.multiobjective)
            t_loop = time.perf_counter()
            try:
                _loop(pool, store, session, todo, summary, bar, stop, on_batch, params)
            finally:
                summary.loop_s = time.perf_counter() - t_loop
            status = "finished"
            pool.close()
        except BaseException as exc:
            summary.interrupted = True
            status = "interrupted" if isinstance(exc, KeyboardInterrupt) else "failed"
            pool.abort()
            raise
        finally:
            if bar is not None:
                bar.stop()
            if session is not None:
                try:
                    store.finish_session(session, status=status, tasks_done=summary.done_now,
                                         errors=len(summary.errors),
                                         startup_s=summary.startup_s, loop_s=summary.loop_s,
                                         task_time_s=summary.task_time_s,
                                         solve_time_s=summary.solve_time_s)
                except StoreError:
                    if status == "finished":
                        raise  # else the error that stopped the run is the one to report
    return summary


def _loop(pool, store: Store, session: int, todo: deque, summary: RunSummary, bar: _Progress,
          stop: _StopFlag, on_batch: Callable[[int], None] | None,
          params: dict[str, dict]) -> None:
    inflight: dict[cf.Future, list[Task]] = {}
    mean_task_s: float | None = None
    while todo or inflight:
        while todo and len(inflight) < 2 * pool.slots and not stop.is_set:
            n = min(_batch_size(mean_task_s, len(todo), pool.slots), len(todo))
            batch = [todo.popleft() for _ in range(n)]
            inflight[pool.submit(batch)] = batch
        finished, _ = cf.wait(inflight, timeout=0.2, return_when=cf.FIRST_COMPLETED)
        for fut in finished:
            batch = inflight.pop(fut)
            summary.slots = max(summary.slots, pool.slots)
            try:
                rows = fut.result()
            except BrokenProcessPool:
                raise BenchError(
                    f"a worker process died (crashed or was killed) while running "
                    f"{len(batch)} task{'s' if len(batch) > 1 else ''} from "
                    f"{batch[0].key}; the rows stored so far are kept and a rerun resumes "
                    "(if it dies again, run that task alone to see why)") from None
            # single-objective rows carry the settings their method ran with
            good = [{"params": params.get(r["algorithm"]), **r} for r in rows
                    if "error" not in r]
            summary.errors += [f"{r['key']}: {r['error']}" for r in rows if "error" in r]
            summary.done_now += store.add(good, session)
            summary.failures += sum(not r.get("success", True) for r in good)  # SO only
            summary.task_time_s += sum(r["task_time_s"] for r in good)
            summary.solve_time_s += sum(r["time_s"] for r in good)
            if summary.done_now:
                mean_task_s = summary.task_time_s / summary.done_now
            bar.update(len(rows), summary.failures, len(summary.errors))
            if on_batch is not None:
                on_batch(summary.done_now)
        stop.check()
