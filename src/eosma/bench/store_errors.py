"""Errors of the results store as one-line messages: what is wrong and what to do.

Every public :class:`eosma.bench.store.Store` method goes through :func:`translated`, which
turns ``sqlite3`` errors and ``OSError`` into :class:`StoreError`. Nothing committed is lost:
rows are committed per batch, a failed transaction is rolled back, and a store that cannot be
read is left as it is.
"""

from __future__ import annotations

import errno
import functools
import sqlite3
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

from eosma.bench.errors import BenchError

F = TypeVar("F", bound=Callable[..., Any])
_FULL = (errno.ENOSPC, getattr(errno, "EDQUOT", errno.ENOSPC))
_READ_ONLY = (errno.EACCES, errno.EPERM, errno.EROFS)


class StoreError(BenchError):
    """The results store cannot be read or written; the message says why and what to do."""


def explain(path: Path, exc: BaseException) -> str:
    """The one-line message for ``exc`` raised while using the store at ``path``."""
    text = str(exc)
    low = text.lower()
    code = getattr(exc, "errno", None)
    kept = "the rows stored so far are kept"
    if code in _FULL or "disk is full" in low:
        return (f"cannot write {path}: the disk is full ({text}); {kept}: free some space "
                "and run the same command again to resume")
    if "not a database" in low or "malformed" in low or "encrypted" in low:
        return (f"{path} is not a readable results store ({text}); it is left as it is: "
                "move it away (or restore a backup) and run again, or choose another --out")
    if "locked" in low or "busy" in low:
        return (f"{path} is locked by another process ({text}); wait for it to finish, or "
                "choose another --out")
    if code in _READ_ONLY or "readonly" in low or "read-only" in low:
        return (f"cannot write {path} ({text}); check the folder's permissions, or choose "
                "another --out")
    if "unable to open" in low:
        return (f"cannot open {path} ({text}); check that its folder exists and is readable "
                "and writable")
    if "i/o error" in low or isinstance(exc, OSError):
        return (f"cannot read or write {path} ({text}); check the disk; {kept}, and "
                "running the same command again resumes")
    return f"the results store {path} failed ({text}); {kept}"


def check_file(path: Path) -> None:
    """Refuse a zero-byte store file (SQLite would take it for a new, empty one)."""
    if path.is_file() and path.stat().st_size == 0:
        raise StoreError(f"{path} is empty (0 bytes), not a results store, and holds no "
                         "rows: delete it and run again to start afresh, or choose another "
                         "--out")


def not_a_store(path: Path) -> StoreError:
    return StoreError(f"{path} is an SQLite file but not an eosma bench store; it is left as "
                      "it is: choose another --out")


def translated(method: F) -> F:
    """Wrap a :class:`Store` method: store errors become :class:`StoreError`."""

    @functools.wraps(method)
    def wrapper(self, *args: Any, **kwargs: Any) -> Any:
        try:
            return method(self, *args, **kwargs)
        except (sqlite3.IntegrityError, sqlite3.ProgrammingError, sqlite3.InterfaceError):
            raise  # a bug, not the store's state
        except (sqlite3.DatabaseError, OSError) as exc:
            raise StoreError(explain(self.path, exc)) from None

    return wrapper  # type: ignore[return-value]
