"""Running eosma's command line in-process, as the bad-input corpus and the fuzz tests do: the
contract every run keeps, and a time limit that turns a hang into a test failure."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import warnings
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from eosma.cli import main

EXIT_CODES = (0, 1, 2)  # done; a solve missed the success rule; bad input
# A call still running after this long is hung. Generous because a call can compile kernels
# (cold, on two test workers sharing two cores, a batch kernel took over 20 s).
HANG_SECONDS = 120.0


class Hang(BaseException):
    """A command that ran past its time limit (a BaseException: nothing in eosma catches it)."""


@contextlib.contextmanager
def time_limit(seconds: float) -> Iterator[None]:
    """Raise :class:`Hang` in the main thread once ``seconds`` have passed."""
    def alarm(signum, frame):
        raise Hang(f"still running after {seconds} s")

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


@dataclass
class Run:
    """One command's exit status, stdout, stderr and the warnings it raised."""

    argv: list[str]
    code: int
    out: str
    err: str
    warnings: list[str] = field(default_factory=list)

    def __str__(self) -> str:
        return (f"eosma {' '.join(map(repr, self.argv))} → {self.code}\nstdout: {self.out!r}\n"
                f"stderr: {self.err!r}\nwarnings: {self.warnings}")


def run_cli(capsys, argv: Sequence[str], seconds: float = HANG_SECONDS) -> Run:
    """``eosma.cli.main(argv)`` with stdout and stderr captured, warnings recorded and a time
    limit."""
    capsys.readouterr()
    with warnings.catch_warnings(record=True) as caught, time_limit(seconds):
        warnings.simplefilter("always")
        try:
            code = main(list(argv))
        except SystemExit as exc:  # --help and --version only
            code = exc.code
    out, err = capsys.readouterr()
    return Run(list(argv), code, out, err, [f"{w.category.__name__}: {w.message}"
                                            for w in caught])


def check_contract(run: Run) -> None:
    """What every command line gets: exit 0, 1 or 2, no traceback, no warning; and for bad
    input (2) exactly one line on stderr, an error naming the command, nothing on stdout."""
    assert run.code in EXIT_CODES, run
    assert "Traceback" not in run.err and "Traceback" not in run.out, run
    assert not run.warnings, run
    if run.code in (0, 1) and "--json" in run.argv:
        json.loads(run.out, parse_constant=_not_json)  # strict JSON: no NaN or Infinity
    if run.code == 2:
        assert run.out == "", run
        assert run.err.count("\n") == 1 and run.err.endswith("\n"), run
        assert run.err.startswith("eosma") and ": error: " in run.err, run


def _not_json(name: str):
    raise AssertionError(f"{name} printed in --json output: not JSON")


def tree(folder: Path) -> dict[str, tuple[int, int] | None]:
    """Every folder under ``folder`` and every file with its size and modification time: what
    a refused command must leave as it found it."""
    found: dict[str, tuple[int, int] | None] = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs:
            found[str(Path(root, name).relative_to(folder))] = None
        for name in files:
            path = Path(root, name)
            info = path.lstat()
            found[str(path.relative_to(folder))] = (info.st_size, info.st_mtime_ns)
    return found
