"""One look for every progress bar (Rich, on stderr, imported on first use)."""

from __future__ import annotations


def progress_bar(fields: str | None = None):
    """A Rich ``Progress``: description, bar, done of total, ``fields`` (a text column format
    such as ``"errors {task.fields[errors]}"``, if given), time elapsed and time left."""
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    middle = () if fields is None else (TextColumn(fields),)
    return Progress(TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
                    *middle, TimeElapsedColumn(), TextColumn("left"), TimeRemainingColumn(),
                    console=Console(stderr=True), transient=False)
