"""Who is alive and who owns an output folder: worker processes tied to their parent, process
liveness, and the folder lock that keeps two ``bench run`` out of one folder."""

from __future__ import annotations

import ctypes
import os
import signal
import socket
import sys
import threading
import time
from pathlib import Path

from eosma.bench.errors import BenchError

LOCK_NAME = ".eosma-bench.lock"
_PR_SET_PDEATHSIG = 1

try:
    import fcntl
except ImportError:  # pragma: no cover - not on POSIX
    fcntl = None  # type: ignore[assignment]


def host_name() -> str:
    return socket.gethostname()


def pid_alive(pid: int) -> bool:
    """Whether a process with this id exists on this host."""
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, another user's
        return True
    except OSError:  # pragma: no cover - e.g. Windows: cannot tell, assume alive
        return True
    return True


def _watch(parent_pid: int, ppid: int, poll_s: float) -> None:
    while os.getppid() == ppid and pid_alive(parent_pid):
        time.sleep(poll_s)
    os._exit(1)


def tie_to_parent(parent_pid: int, poll_s: float = 1.0) -> str:
    """Make this (worker) process die with ``parent_pid``, the process that started it: on
    Linux the kernel sends SIGKILL when the parent dies (``PR_SET_PDEATHSIG``); elsewhere a
    daemon thread polls the parent every ``poll_s`` seconds. Returns ``"pdeathsig"`` or
    ``"watchdog"``. Call it in the thread that lives as long as the process (the parent's
    thread that started the worker must outlive it too, as the kernel ties it to that thread)."""
    ppid = os.getppid()
    how = "watchdog"
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            if libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) == 0:
                how = "pdeathsig"
        except (OSError, AttributeError):  # pragma: no cover - no prctl
            pass
    if not pid_alive(parent_pid):
        os._exit(1)  # the parent died before the tie was made
    if how == "watchdog":
        threading.Thread(target=_watch, args=(parent_pid, ppid, poll_s), daemon=True,
                         name="eosma-parent-watch").start()
    return how


class FolderLock:
    """An exclusive, non-blocking lock on ``folder``'s lock file (``flock``: released by the
    kernel when the holder dies, however it dies). The file names the holder (pid, host)."""

    def __init__(self, folder: Path) -> None:
        self.path = Path(folder) / LOCK_NAME
        self._fd: int | None = None

    def acquire(self) -> None:
        """Take the lock, or a :class:`BenchError` naming who holds it."""
        try:
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise BenchError(f"cannot create the lock file {self.path}: {exc.strerror}; check "
                             "that the folder is writable, or choose another --out") from None
        if fcntl is not None:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                holder = os.pread(fd, 200, 0).decode(errors="replace").split()
                os.close(fd)
                who = f" (pid {holder[0]} on {holder[1]})" if len(holder) == 2 else ""
                raise BenchError(f"{self.path.parent} is in use by another `eosma bench run`"
                                 f"{who}; wait for it to finish, or choose another --out") \
                    from None
        try:
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"{os.getpid()} {host_name()}\n".encode(), 0)
        except OSError:  # the lock holds; the note on the holder is a courtesy
            pass
        self._fd = fd

    def release(self) -> None:
        if self._fd is not None:
            if fcntl is not None:
                fcntl.flock(self._fd, fcntl.LOCK_UN)
            os.close(self._fd)
            self._fd = None

    @staticmethod
    def is_held(folder: Path) -> bool:
        """Whether some process (this one included) holds the lock of ``folder``."""
        path = Path(folder) / LOCK_NAME
        if fcntl is None or not path.exists():
            return False
        try:
            fd = os.open(path, os.O_RDONLY)
        except OSError:
            return False
        try:
            fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except BlockingIOError:
            return True
        finally:
            os.close(fd)  # also drops the shared lock just taken
        return False
