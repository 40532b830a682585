"""Command line: ``eosma robots | fk | check | solve | pareto | simulate | path | warmup | demo``
(and the ``bench`` commands). Exit 0 on success, 1 when a solve misses the success rule (the
best found is still printed or written), 2 for bad input.

One module a job: :mod:`~eosma.cli.parser` the argument parser, :mod:`~eosma.cli.io` the edge
checks every command shares, :mod:`~eosma.cli.common` units, robot and target options,
:mod:`~eosma.cli.rows` row files, and the commands in :mod:`~eosma.cli.solve` (robots, fk,
solve), :mod:`~eosma.cli.check` (check), :mod:`~eosma.cli.motion` (simulate, path),
:mod:`~eosma.cli.pareto`, :mod:`~eosma.cli.demo` (demo, warmup) and :mod:`~eosma.cli.bench`
(bench run, report, compare). Light at import: the solvers, SciPy and matplotlib load
only when a command runs."""

from __future__ import annotations

import contextlib
import gc
import os
import re
import sys
from collections.abc import Iterator, Sequence

from eosma.cli.io import InputError, UsageError, flush_notes, text_streams
from eosma.cli.parser import build_parser
from eosma.extras import MissingExtraError

__all__ = ["build_parser", "main"]

# Library keywords named in error messages, and the options that set them at the command line
_OPTION_OF = {"base_link": "--base-link", "tip_link": "--tip-link", "q_ref": "--q-ref",
              "x0": "--x0", "max_failures": "--max-failures", "angle_unit": "--angle-unit"}
_KEYWORD = re.compile(r"(?<![\w-])(" + "|".join(_OPTION_OF) + r")\b(?!')")


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; its exit status: 0 done, 1 a solve missed the success rule (its best
    is still printed), 2 bad input (one line on stderr, nothing on stdout; an output that
    cannot be written counts as such), 130 interrupted."""
    text_streams()
    flush_notes(show=False)
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except UsageError as exc:
        print(exc, file=sys.stderr)
        return 2
    try:
        with rare_full_collections():
            code = args.func(args)
    except (InputError, ValueError, TypeError, MissingExtraError, OSError) as exc:
        if isinstance(exc, BrokenPipeError):  # output piped into e.g. `head`
            sys.stdout = open(os.devnull, "w")  # noqa: SIM115
            return 0
        flush_notes(show=False)
        print(f"eosma {args.command}: error: {_message(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        flush_notes(show=True)
        print("interrupted", file=sys.stderr)
        return 130
    flush_notes(show=True)
    return code


@contextlib.contextmanager
def rare_full_collections() -> Iterator[None]:
    """Python's full (generation 2) collections at most once per 1000 of generation 1 (10 by
    default) while a command runs, then the thresholds as they were.

    A command that compiles builds numba's many long-lived objects, and each full collection
    scans them all again: 0.4–0.5 s of a first ``eosma demo`` (six collections), 0.02 s with
    this; young objects are still collected as usual, and the demo's peak memory grows by
    about 20 MB (issue 11)."""
    thresholds = gc.get_threshold()
    gc.set_threshold(thresholds[0], thresholds[1], max(thresholds[2], 1000))
    try:
        yield
    finally:
        gc.set_threshold(*thresholds)


def _message(exc: Exception) -> str:
    """One line for an error: the library's keywords as CLI options; an OS error as what
    failed on which file."""
    if isinstance(exc, OSError) and exc.strerror:
        where = f" {exc.filename}" if exc.filename is not None else ""
        return f"cannot use{where}: {exc.strerror}"
    text = " ".join(str(exc).split()) or type(exc).__name__
    return _in_cli_words(text)


def _in_cli_words(message: str) -> str:
    """``message`` with the library's keyword names replaced by their CLI options."""
    return _KEYWORD.sub(lambda m: _OPTION_OF[m.group(1)], message)
