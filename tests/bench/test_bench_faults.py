"""eosma.bench under faults: signals to the parent, two runs into one folder, a resume with
other code, damaged stores, a full disk, bad command lines, and a pool whose workers ignore
SIGTERM. Each ends in one stderr line (exit 2, or 128 + signal) with nothing lost."""

from __future__ import annotations

import errno
import multiprocessing as mp
import os
import shutil
import signal
import sqlite3
import struct
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from eosma.bench import fingerprint
from eosma.bench.catalog import load_spec
from eosma.bench.executors import LocalPool
from eosma.bench.runner import settings_of
from eosma.bench.spec import ExperimentSpec
from eosma.bench.store import FILENAME, Store
from eosma.bench.targets import make_targets
from eosma.cli import main

LONG = 'mode = "position"\nseed = 5\nalgorithms = ["EOSMA"]\n[targets]\ncount = 300\n'
TINY = ('name = "tiny"\nmode = "position"\nseed = 7\nruns = 1\npop_size = 12\nmax_iter = 20\n'
        'algorithms = ["EOSMA"]\n[targets]\ncount = 3\n')
linux_only = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")


def children(pid: int) -> list[int]:
    """The worker processes of ``pid`` (its children but multiprocessing's helpers)."""
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
            cmdline = (stat.parent / "cmdline").read_bytes()
        except (OSError, IndexError):
            continue
        if int(fields[1]) == pid and b"resource_tracker" not in cmdline:
            out.append(int(stat.parent.name))
    return out


def alive_after(pids: list[int], timeout_s: float) -> list[int]:
    """Those of ``pids`` still running (zombies count as gone) after up to ``timeout_s``."""
    deadline = time.monotonic() + timeout_s
    while True:
        alive = []
        for pid in pids:
            try:
                state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
            except OSError:
                continue
            if state != "Z":
                alive.append(pid)
        if not alive or time.monotonic() > deadline:
            return alive
        time.sleep(0.05)


def start_cli(tmp_path: Path, min_rows: int = 2) -> tuple[subprocess.Popen, Path, Path]:
    """``eosma bench run`` of 300 position targets on 2 workers, once ``min_rows`` are
    stored: the process, the spec file and the output folder."""
    spec_file = tmp_path / "long.toml"
    spec_file.write_text(LONG)
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "eosma.cli", "bench", "run", str(spec_file),
                             "--out", str(out), "--workers", "2", "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    deadline, stored = time.monotonic() + 60, 0
    while stored < min_rows and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.02)
        if (out / FILENAME).exists():
            with sqlite3.connect(f"file:{out / FILENAME}?mode=ro", uri=True) as conn:
                try:
                    stored = conn.execute("SELECT COUNT(*) FROM results").fetchone()[0]
                except sqlite3.OperationalError:
                    stored = 0
    assert stored >= min_rows, proc.stderr.read() if proc.poll() is not None else "slow"
    return proc, spec_file, out


def statuses(out: Path) -> list[str]:
    with Store.open(out) as store:
        return [s["status"] for s in store.sessions()]


def one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@linux_only
def test_sigterm_stops_the_run_its_workers_and_a_second_run_is_refused(tmp_path, capsys):
    proc, spec_file, out = start_cli(tmp_path)
    try:
        workers = children(proc.pid)
        assert len(workers) == 2
        # a second run into the same folder, meanwhile: refused, nothing done
        assert main(["bench", "run", str(spec_file), "--out", str(out), "--workers", "1",
                     "--quiet"]) == 2
        assert "in use by another `eosma bench run` (pid" in one_line(capsys.readouterr().err)
        os.kill(proc.pid, signal.SIGTERM)
        _, err = proc.communicate(timeout=30)
    finally:
        proc.kill()
    assert proc.returncode == 128 + signal.SIGTERM, err
    assert "interrupted (SIGTERM)" in one_line(err) and "resume" in err
    assert alive_after(workers, 5.0) == []
    assert statuses(out) == ["interrupted"]


@linux_only
def test_killed_parent_takes_its_workers_and_its_session_reads_killed(tmp_path):
    proc, spec_file, out = start_cli(tmp_path)
    workers = children(proc.pid)
    assert len(workers) == 2
    os.kill(proc.pid, signal.SIGKILL)  # the parent only: no clean-up at all
    proc.communicate(timeout=30)
    assert alive_after(workers, 5.0) == []
    assert statuses(out) == ["killed"]  # "running" in the table, but its process is gone
    spec = load_spec(spec_file)
    with Store.create_or_resume(out, spec, make_targets(spec)):
        pass  # a resume marks it for good
    with sqlite3.connect(out / FILENAME) as conn:
        assert conn.execute("SELECT status, pid FROM sessions").fetchall() == [
            ("killed", proc.pid)]


@linux_only
def test_watchdog_ends_a_worker_whose_parent_died_where_there_is_no_pdeathsig():
    code = textwrap.dedent("""
        import os, sys, time
        from eosma.bench import lifetime
        parent = os.getpid()
        if os.fork() == 0:
            sys.platform = "darwin"  # no prctl there: the portable watchdog
            print(os.getpid(), lifetime.tie_to_parent(parent, poll_s=0.05), flush=True)
            time.sleep(30)
            os._exit(0)
        time.sleep(0.5)
        os._exit(0)  # the parent dies
    """)
    t0 = time.monotonic()
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=20)  # returns when the orphan closes its stdout
    pid, how = done.stdout.split()
    assert how == "watchdog" and time.monotonic() - t0 < 10
    assert alive_after([int(pid)], 2.0) == []


@pytest.fixture(scope="module")
def tiny(tmp_path_factory) -> tuple[Path, Path]:
    """The spec file and output folder of a finished 3-task study."""
    root = tmp_path_factory.mktemp("tiny")
    spec_file = root / "tiny.toml"
    spec_file.write_text(TINY)
    assert main(["bench", "run", str(spec_file), "--out", str(root / "out"), "--workers", "1",
                 "--quiet"]) == 0
    return spec_file, root / "out"


def copy_of(tiny, tmp_path: Path) -> Path:
    shutil.copytree(tiny[1], tmp_path / "out")
    return tmp_path / "out"


def test_resume_with_other_code_is_refused_or_flagged(tiny, tmp_path, monkeypatch, capsys):
    out = copy_of(tiny, tmp_path)
    with sqlite3.connect(out / FILENAME) as conn:
        conn.execute("DELETE FROM results WHERE target = 2")
    monkeypatch.setattr(fingerprint, "source_hash", lambda: "0123456789abcdef")
    run = ["bench", "run", str(tiny[0]), "--out", str(out), "--workers", "1", "--quiet"]
    assert main(run) == 2
    line = one_line(capsys.readouterr().err)
    assert "was run with other code" in line and "→ 0123456789abcdef" in line
    assert "--allow-mixed" in line
    assert main([*run, "--allow-mixed"]) == 0
    assert "now mixes results" in capsys.readouterr().err
    assert main(["bench", "report", str(out)]) == 0
    assert "**Mixed results**" in (out / "report.md").read_text()
    assert '"mixed_fingerprints": true' in (out / "report.json").read_text()


def _damage(out: Path, how: str) -> None:
    db = out / FILENAME
    if how == "empty":
        db.write_bytes(b"")
    elif how == "garbage":
        db.write_bytes(os.urandom(3000))
    elif how == "truncated":
        db.write_bytes(db.read_bytes()[: db.stat().st_size // 3])
    else:  # another program's SQLite file
        db.unlink()
        with sqlite3.connect(db) as conn:
            conn.execute("CREATE TABLE notes (text TEXT)")


@pytest.mark.parametrize("how", ["empty", "garbage", "truncated", "foreign"])
def test_damaged_store_is_one_line_and_left_alone(tiny, tmp_path, how, capsys):
    out = copy_of(tiny, tmp_path)
    _damage(out, how)
    before = (out / FILENAME).read_bytes()
    assert main(["bench", "run", str(tiny[0]), "--out", str(out), "--workers", "1",
                 "--quiet"]) == 2
    assert FILENAME in one_line(capsys.readouterr().err)
    assert main(["bench", "report", str(out)]) == 2
    assert FILENAME in one_line(capsys.readouterr().err)
    assert (out / FILENAME).read_bytes() == before


class _FullDisk:
    """A connection whose second insert of results fails as on a full disk."""

    def __init__(self, conn: sqlite3.Connection, exc: Exception) -> None:
        self._conn, self._exc, self._inserts = conn, exc, 0

    def executemany(self, sql: str, values):
        if sql.startswith("INSERT INTO results"):
            self._inserts += 1
            if self._inserts > 1:
                raise self._exc
        return self._conn.executemany(sql, values)

    def __getattr__(self, name: str):
        return getattr(self._conn, name)

    def __enter__(self):
        return self._conn.__enter__()

    def __exit__(self, *exc):
        return self._conn.__exit__(*exc)


@pytest.mark.parametrize("exc", [sqlite3.OperationalError("database or disk is full"),
                                 OSError(errno.ENOSPC, "No space left on device")])
def test_full_disk_is_one_line_and_keeps_the_stored_rows(tiny, tmp_path, monkeypatch, capsys,
                                                         exc):
    real = sqlite3.connect
    monkeypatch.setattr(sqlite3, "connect", lambda *a, **k: _FullDisk(real(*a, **k), exc))
    out = tmp_path / "out"
    assert main(["bench", "run", str(tiny[0]), "--out", str(out), "--workers", "1",
                 "--quiet"]) == 2
    line = one_line(capsys.readouterr().err)
    assert "the disk is full" in line and "rows stored so far are kept" in line
    monkeypatch.undo()
    with Store.open(out) as store:
        assert store.count() == 1
        assert [s["status"] for s in store.sessions()] == ["failed"]


@pytest.mark.skipif("fork" not in mp.get_all_start_methods(), reason="patches forked workers")
def test_a_crashed_worker_is_one_line_and_keeps_the_stored_rows(tiny, tmp_path, monkeypatch,
                                                                capsys):
    import eosma.ik

    real, spec = eosma.ik.solve_ik, load_spec(tiny[0])
    crash_at = make_targets(spec)[2]

    def crashing(robot, target, **kw):
        if np.array_equal(target, crash_at):
            os.kill(os.getpid(), signal.SIGKILL)  # as a segfault would end it
        return real(robot, target, **kw)

    monkeypatch.setattr(eosma.ik, "solve_ik", crashing)  # the forked workers inherit it
    out = tmp_path / "out"
    assert main(["bench", "run", str(tiny[0]), "--out", str(out), "--workers", "1",
                 "--quiet"]) == 2
    assert "a worker process died" in one_line(capsys.readouterr().err)
    with Store.open(out) as store:
        assert store.count() == 2 and [s["status"] for s in store.sessions()] == ["failed"]


@pytest.mark.parametrize(("args", "says"), [
    (["--workers", "0"], "--workers must be at least 1, got 0"),
    (["--scheduler", "notaurl"], "is not a scheduler address"),
    (["--scheduler", "tcp://127.0.0.1:1"], "cannot reach the Dask scheduler"),
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:8786"], "not both"),
    (["--targets", "1000000000000"], "--targets must be at most 1,000,000"),
    (["--targets", "1000000", "--runs", "1000"], "split it into several"),
])
def test_bad_run_options_are_one_line_before_any_work(tiny, tmp_path, args, says, capsys):
    t0 = time.monotonic()
    assert main(["bench", "run", str(tiny[0]), "--out", str(tmp_path / "x"), "--quiet",
                 *args]) == 2
    assert says in one_line(capsys.readouterr().err)
    assert time.monotonic() - t0 < 5 and not (tmp_path / "x").exists()


def test_unknown_reference_lists_the_algorithms(tiny, capsys):
    assert main(["bench", "report", str(tiny[1]), "--reference", "NOSUCH"]) == 2
    assert "choose one of EOSMA" in one_line(capsys.readouterr().err)
    assert not (tiny[1] / "report.md").exists()


def _stubborn(seconds: float, half_a_result: bool) -> None:
    """In a worker: ignore SIGTERM, maybe leave half a message in the result pipe (as a
    worker killed while sending its rows does), and hang."""
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    if half_a_result:
        frame = sys._getframe()
        while frame.f_code.co_name != "_process_worker":
            frame = frame.f_back
        writer = frame.f_locals["result_queue"]._writer
        os.write(writer.fileno(), struct.pack("!i", 1000) + b"x" * 10)
    time.sleep(seconds)


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_abort_kills_workers_that_ignore_sigterm_and_does_not_hang():
    """Workers that ignore SIGTERM, one of which left half a result in the pipe, and a call
    queue with more than its pipe holds: abort ends all, the management thread included."""
    spec = ExperimentSpec.from_dict({"name": "t", "mode": "position", "pop_size": 12,
                                     "max_iter": 5, "algorithms": ["EOSMA"]})
    pool = LocalPool(2, settings_of(spec), ("EOSMA",))
    processes = list(pool._pool._processes.values())
    try:
        for k in range(2):
            pool._pool.submit(_stubborn, 60, k == 0)
        for _ in range(4):  # more than the call queue's pipe holds, never read
            pool._pool.submit(len, b"x" * 1_000_000)
        time.sleep(0.5)
        manager = pool._pool._executor_manager_thread
        t0 = time.monotonic()
        pool.abort()
        assert time.monotonic() - t0 < 6
        assert all(p.exitcode is not None for p in processes)
        assert not manager.is_alive()
    finally:
        for p in processes:
            p.kill()
