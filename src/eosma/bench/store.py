"""The durable store of an experiment: ``results.sqlite`` (SQLite, WAL) in its output folder.

Tables: ``meta`` (format, spec as JSON, creation time), ``targets`` (one JSON row each),
``results`` (one row per finished single-objective task, primary key (algorithm, target, run),
so nothing is counted twice), ``fronts`` (the same for bi-objective tasks: hypervolume, the
final archive's objective vectors ``F`` (K, 2) and joint vectors ``q`` (K, n) as little-endian
float64 blobs, row-major) and ``sessions`` (one row per ``bench run``: executor, slots, timings,
status, the process (pid, host) and its code fingerprint). A store holds one experiment, so
only one of ``results`` / ``fronts`` has rows. Rows are committed per batch as they come back, so a
crash or Ctrl-C loses no finished task, and a rerun skips them. With WAL and ``synchronous=NORMAL``
a commit survives the process dying at any moment (not a power cut right after it).

A writer holds the folder's lock (:class:`eosma.bench.lifetime.FolderLock`) while the store is
open, so a second ``bench run`` into the folder is refused. A session still marked "running"
whose process is gone (killed, or the machine went down) reads as "killed", and is marked so
when the folder is resumed. Errors of SQLite and the file system come out as one-line
:class:`eosma.bench.store_errors.StoreError` messages.
"""

from __future__ import annotations

import json
import os
import sqlite3
import time
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from eosma.bench import fingerprint as fingerprints
from eosma.bench.errors import BenchError
from eosma.bench.lifetime import FolderLock, host_name, pid_alive
from eosma.bench.spec import ExperimentSpec
from eosma.bench.store_errors import check_file, not_a_store, translated

FORMAT = "eosma-bench/1"
FILENAME = "results.sqlite"
# Fields a rerun may change: timings and bookkeeping, not results
TIMING_FIELDS = ("time_s", "task_time_s", "session", "finished_at")

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS targets (idx INTEGER PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS results (
    algorithm TEXT NOT NULL, target INTEGER NOT NULL, run INTEGER NOT NULL,
    method TEXT NOT NULL, params TEXT NOT NULL, seed TEXT NOT NULL,
    fitness REAL NOT NULL, success INTEGER NOT NULL,
    position_error REAL NOT NULL, orientation_error REAL, rotation_error REAL,
    q TEXT NOT NULL, within_limits INTEGER NOT NULL,
    nfev INTEGER NOT NULL, nit INTEGER NOT NULL, restarts INTEGER NOT NULL,
    time_s REAL NOT NULL, task_time_s REAL NOT NULL,
    run_fitness TEXT NOT NULL, history BLOB NOT NULL,
    session INTEGER NOT NULL, finished_at REAL NOT NULL,
    PRIMARY KEY (algorithm, target, run)
);
CREATE TABLE IF NOT EXISTS fronts (
    algorithm TEXT NOT NULL, target INTEGER NOT NULL, run INTEGER NOT NULL,
    method TEXT NOT NULL, params TEXT NOT NULL, seed TEXT NOT NULL,
    hypervolume REAL NOT NULL, knee INTEGER NOT NULL, front_size INTEGER NOT NULL,
    n_var INTEGER NOT NULL, F BLOB NOT NULL, q BLOB NOT NULL,
    nfev INTEGER NOT NULL, time_s REAL NOT NULL, task_time_s REAL NOT NULL,
    session INTEGER NOT NULL, finished_at REAL NOT NULL,
    PRIMARY KEY (algorithm, target, run)
);
CREATE TABLE IF NOT EXISTS sessions (
    id INTEGER PRIMARY KEY AUTOINCREMENT, started_at REAL NOT NULL, finished_at REAL,
    status TEXT NOT NULL, executor TEXT NOT NULL, slots INTEGER NOT NULL,
    tasks_todo INTEGER NOT NULL, tasks_done INTEGER NOT NULL DEFAULT 0,
    errors INTEGER NOT NULL DEFAULT 0, startup_s REAL, loop_s REAL,
    task_time_s REAL, solve_time_s REAL, pid INTEGER, host TEXT, fingerprint TEXT
);
"""
_TABLES = {"meta", "targets", "results", "fronts", "sessions", "sqlite_sequence"}
# sessions columns added after the first stores were written
_SESSION_COLUMNS = {"pid": "INTEGER", "host": "TEXT", "fingerprint": "TEXT"}

_COLUMNS = ("algorithm", "target", "run", "method", "params", "seed", "fitness", "success",
            "position_error", "orientation_error", "rotation_error", "q", "within_limits",
            "nfev", "nit", "restarts", "time_s", "task_time_s", "run_fitness", "history",
            "session", "finished_at")
_INSERT = (f"INSERT INTO results ({', '.join(_COLUMNS)}) VALUES "
           f"({', '.join('?' * len(_COLUMNS))}) ON CONFLICT (algorithm, target, run) DO NOTHING")
_MO_COLUMNS = ("algorithm", "target", "run", "method", "params", "seed", "hypervolume", "knee",
               "front_size", "n_var", "F", "q", "nfev", "time_s", "task_time_s", "session",
               "finished_at")
_MO_INSERT = (f"INSERT INTO fronts ({', '.join(_MO_COLUMNS)}) VALUES "
              f"({', '.join('?' * len(_MO_COLUMNS))}) "
              "ON CONFLICT (algorithm, target, run) DO NOTHING")


def _dumps(value: Any) -> str:
    return json.dumps(value, sort_keys=True)


def _differences(old: Mapping[str, Any], new: Mapping[str, Any]) -> list[str]:
    keys = sorted(set(old) | set(new))
    return [k for k in keys if old.get(k) != new.get(k)]


class Store:
    """An experiment's SQLite file. Open with :meth:`create_or_resume` (to write: takes the
    folder's lock) or :meth:`open` (to read)."""

    def __init__(self, path: Path, lock: FolderLock | None = None) -> None:
        self.path = path
        self._lock = lock
        self._connection: sqlite3.Connection | None = None
        self._multiobjective: bool | None = None
        try:
            self._connect()
        except BaseException:
            self.close()
            raise

    @property
    def _conn(self) -> sqlite3.Connection:
        """The open connection; using a closed store is a bug (as sqlite3 reports it)."""
        if self._connection is None:
            raise sqlite3.ProgrammingError(f"the results store {self.path} is closed")
        return self._connection

    @translated
    def _connect(self) -> None:
        self._connection = sqlite3.connect(self.path, timeout=30)
        if self._tables() - _TABLES:  # before anything is written into another's file
            raise not_a_store(self.path)
        self._conn.execute("PRAGMA journal_mode=WAL")
        self._conn.execute("PRAGMA synchronous=NORMAL")

    @translated
    def _tables(self) -> set[str]:
        return {n for (n,) in self._conn.execute(
            "SELECT name FROM sqlite_master WHERE type = 'table'")}

    # ------------------------------------------------------------------ opening
    @classmethod
    def create_or_resume(cls, out: str | Path, spec: ExperimentSpec, targets: np.ndarray,
                         fingerprint: Mapping[str, str] | None = None,
                         allow_mixed: bool = False) -> Store:
        """The store in ``out``, locked for this process: new (recording ``fingerprint``),
        or an existing one made by the same spec and targets (a :class:`BenchError`
        otherwise; see :func:`eosma.bench.fingerprint.check_targets` for targets computed
        with other code). Sessions left "running" by a process that is gone become "killed"."""
        folder = Path(out)
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise BenchError(f"cannot create the output folder {folder}: {exc}") from None
        lock = FolderLock(folder)
        lock.acquire()
        try:
            check_file(folder / FILENAME)
        except BaseException:
            lock.release()
            raise
        store = cls(folder / FILENAME, lock)
        try:
            store._init(spec, targets, fingerprint, allow_mixed)
        except BaseException:
            store.close()
            raise
        return store

    @translated
    def _init(self, spec: ExperimentSpec, targets: np.ndarray,
              fingerprint: Mapping[str, str] | None, allow_mixed: bool) -> None:
        self._multiobjective = spec.multiobjective
        with self._conn:
            self._conn.executescript(_SCHEMA)
            have = {row[1] for row in self._conn.execute("PRAGMA table_info(sessions)")}
            for name, kind in _SESSION_COLUMNS.items():
                if name not in have:
                    self._conn.execute(f"ALTER TABLE sessions ADD COLUMN {name} {kind}")
            self._conn.execute("UPDATE sessions SET status = 'killed' WHERE status = 'running'")
        meta = self.meta()
        spec_dict = spec.to_dict()
        if "spec" not in meta:
            if self.count():
                raise not_a_store(self.path)
            with self._conn:
                self._conn.executemany("INSERT OR REPLACE INTO meta VALUES (?, ?)", [
                    ("format", FORMAT), ("spec", _dumps(spec_dict)),
                    ("created_at", repr(time.time())),
                    *([("fingerprint", _dumps(dict(fingerprint)))] if fingerprint else [])])
                self._conn.execute("DELETE FROM targets")
                self._conn.executemany("INSERT INTO targets VALUES (?, ?)", [
                    (i, _dumps(t.tolist())) for i, t in enumerate(targets)])
            return
        if meta.get("format") != FORMAT:
            raise BenchError(f"{self.path} has format {meta.get('format')!r}, not {FORMAT}")
        old = json.loads(meta["spec"])
        if old != spec_dict:
            raise BenchError(
                f"{self.path.parent} holds results of a different experiment spec (differs "
                f"in {', '.join(_differences(old, spec_dict))}); rerun with the same spec and "
                "options to resume, or choose another --out")
        if not np.array_equal(self.targets(), targets):
            fingerprints.check_targets(self, fingerprint, allow_mixed)

    @classmethod
    def open(cls, out: str | Path) -> Store:
        """An existing store, for reading."""
        path = Path(out) / FILENAME
        if not path.is_file():
            raise BenchError(f"no results in {out} (expected {path})")
        check_file(path)
        store = cls(path)
        try:
            if "meta" not in store._tables():
                raise not_a_store(store.path)
            if "spec" not in store.meta():
                raise BenchError(f"{path} holds no experiment")
        except BaseException:
            store.close()
            raise
        return store

    def close(self) -> None:
        if self._connection is not None:
            self._connection.close()
            self._connection = None
        if self._lock is not None:
            self._lock.release()
            self._lock = None

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ fingerprint
    def fingerprint(self) -> dict[str, str]:
        """The fingerprint of the run that made the store ({} if it predates them)."""
        raw = self.meta().get("fingerprint")
        return json.loads(raw) if raw else {}

    @translated
    def set_meta(self, key: str, value: Any) -> None:
        """Store ``value`` (as JSON) under ``key`` in the meta table."""
        with self._conn:
            self._conn.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (key, _dumps(value)))

    # ------------------------------------------------------------------ reading
    @translated
    def meta(self) -> dict[str, str]:
        return dict(self._conn.execute("SELECT key, value FROM meta"))

    def spec(self) -> ExperimentSpec:
        return ExperimentSpec.from_dict(json.loads(self.meta()["spec"]), stored=True)

    @translated
    def targets(self) -> np.ndarray:
        rows = self._conn.execute("SELECT value FROM targets ORDER BY idx").fetchall()
        return np.array([json.loads(v) for (v,) in rows], dtype=float)

    @property
    def multiobjective(self) -> bool:
        """Whether this store's experiment is bi-objective (its rows are in ``fronts``)."""
        if self._multiobjective is None:
            spec = self.meta().get("spec")
            self._multiobjective = (spec is not None and
                                    json.loads(spec).get("mode") == "biobjective")
        return self._multiobjective

    @property
    def _table(self) -> str:
        return "fronts" if self.multiobjective else "results"

    @translated
    def done_keys(self) -> set[tuple[str, int, int]]:
        return set(self._conn.execute(f"SELECT algorithm, target, run FROM {self._table}"))

    @translated
    def count(self, *, failed_only: bool = False) -> int:
        """Stored tasks (only those that missed the success rule with ``failed_only``; none
        in a bi-objective experiment, which has no such rule)."""
        if self.multiobjective:
            return 0 if failed_only else self._conn.execute(
                "SELECT COUNT(*) FROM fronts").fetchone()[0]
        where = " WHERE success = 0" if failed_only else ""
        return self._conn.execute(f"SELECT COUNT(*) FROM results{where}").fetchone()[0]

    @translated
    def results(self) -> list[dict[str, Any]]:
        """Every stored row, decoded (JSON fields parsed, ``history`` as float64 array; in a
        bi-objective experiment ``F`` (K, 2) and ``q`` (K, n) as float64 arrays), ordered by
        algorithm, target, run."""
        if self.multiobjective:
            return self._fronts()
        cur = self._conn.execute(f"SELECT {', '.join(_COLUMNS)} FROM results "
                                 "ORDER BY algorithm, target, run")
        out = []
        for values in cur:
            row = dict(zip(_COLUMNS, values, strict=True))
            for key in ("params", "seed", "q", "run_fitness"):
                row[key] = json.loads(row[key])
            row["success"] = bool(row["success"])
            row["within_limits"] = bool(row["within_limits"])
            row["history"] = np.frombuffer(row["history"], dtype="<f8").copy()
            out.append(row)
        return out

    def _fronts(self) -> list[dict[str, Any]]:
        cur = self._conn.execute(f"SELECT {', '.join(_MO_COLUMNS)} FROM fronts "
                                 "ORDER BY algorithm, target, run")
        out = []
        for values in cur:
            row = dict(zip(_MO_COLUMNS, values, strict=True))
            for key in ("params", "seed"):
                row[key] = json.loads(row[key])
            k, n = row["front_size"], row["n_var"]
            row["F"] = np.frombuffer(row["F"], dtype="<f8").reshape(k, 2).copy()
            row["q"] = np.frombuffer(row["q"], dtype="<f8").reshape(k, n).copy()
            out.append(row)
        return out

    @translated
    def sessions(self) -> list[dict[str, Any]]:
        """Every ``bench run`` session (``fingerprint`` decoded); one marked "running"
        whose process is gone reads "killed"."""
        cur = self._conn.execute("SELECT * FROM sessions ORDER BY id")
        names = [d[0] for d in cur.description]
        out = [dict(zip(names, r, strict=True)) for r in cur]
        for s in out:
            s["fingerprint"] = json.loads(s["fingerprint"]) if s.get("fingerprint") else None
            if s["status"] == "running" and not self._alive(s):
                s["status"] = "killed"
        return out

    def _alive(self, session: Mapping[str, Any]) -> bool:
        if self._lock is not None:  # this process writes: the session is this one's
            return session.get("pid") == os.getpid() and session.get("host") == host_name()
        if not FolderLock.is_held(self.path.parent):
            return False
        return session.get("host") != host_name() or pid_alive(session.get("pid") or 0)

    # ------------------------------------------------------------------ writing
    @translated
    def add(self, rows: Iterable[Mapping[str, Any]], session: int) -> int:
        """Insert finished tasks in one transaction; returns how many were new."""
        now = time.time()
        if self.multiobjective:
            return self._add_fronts(rows, session, now)
        values = [(
            r["algorithm"], int(r["target"]), int(r["run"]), r["method"], _dumps(r["params"]),
            _dumps(r["seed"]), float(r["fitness"]), int(bool(r["success"])),
            float(r["position_error"]), r["orientation_error"], r["rotation_error"],
            json.dumps([float(v) for v in r["q"]]), int(bool(r["within_limits"])),
            int(r["nfev"]), int(r["nit"]), int(r["restarts"]), float(r["time_s"]),
            float(r["task_time_s"]), json.dumps(r["run_fitness"]),
            np.asarray(r["history"], dtype="<f8").tobytes(), session, now) for r in rows]
        with self._conn:
            before = self._conn.total_changes
            self._conn.executemany(_INSERT, values)
            return self._conn.total_changes - before

    def _add_fronts(self, rows: Iterable[Mapping[str, Any]], session: int, now: float) -> int:
        values = []
        for r in rows:
            F = np.asarray(r["F"], dtype="<f8").reshape(-1, 2)
            q = np.asarray(r["q"], dtype="<f8").reshape(len(F), -1)
            values.append((
                r["algorithm"], int(r["target"]), int(r["run"]), r["method"],
                _dumps(r["params"]), _dumps(r["seed"]), float(r["hypervolume"]),
                int(r["knee"]), len(F), q.shape[1], F.tobytes(), q.tobytes(), int(r["nfev"]),
                float(r["time_s"]), float(r["task_time_s"]), session, now))
        with self._conn:
            before = self._conn.total_changes
            self._conn.executemany(_MO_INSERT, values)
            return self._conn.total_changes - before

    @translated
    def start_session(self, executor: str, slots: int, todo: int,
                      fingerprint: Mapping[str, str] | None = None) -> int:
        """A new "running" session of this process; returns its id."""
        with self._conn:
            cur = self._conn.execute(
                "INSERT INTO sessions (started_at, status, executor, slots, tasks_todo, pid, "
                "host, fingerprint) VALUES (?, 'running', ?, ?, ?, ?, ?, ?)",
                (time.time(), executor, slots, todo, os.getpid(), host_name(),
                 None if fingerprint is None else _dumps(dict(fingerprint))))
        assert cur.lastrowid is not None  # an INSERT sets it
        return cur.lastrowid

    @translated
    def finish_session(self, session: int, **fields: Any) -> None:
        allowed = {"status", "tasks_done", "errors", "startup_s", "loop_s", "task_time_s",
                   "solve_time_s"}
        unknown = set(fields) - allowed
        if unknown:
            raise ValueError(f"unknown session fields {sorted(unknown)}")
        fields["finished_at"] = time.time()
        sets = ", ".join(f"{k} = ?" for k in fields)
        with self._conn:
            self._conn.execute(f"UPDATE sessions SET {sets} WHERE id = ?",
                               (*fields.values(), session))
