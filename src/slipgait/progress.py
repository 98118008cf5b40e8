"""Progress of long computations: a rich bar on a terminal, plain lines in a log, or nothing."""

from __future__ import annotations

import contextlib
import sys
import time

from rich.console import Console
from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                           TimeElapsedColumn, TimeRemainingColumn)

LOG_INTERVAL_S = 30.0
"""Seconds between the plain progress lines written where the output is not a terminal."""


@contextlib.contextmanager
def map_progress(total: int, enabled: bool, description: str = "return maps"):
    """Yield ``advance(n)``, which moves the progress of ``total`` units on by n.

    On a terminal a rich bar is drawn. Elsewhere (a pipe, a log file, CI) a bar cannot be
    redrawn, so plain lines go to stderr instead: one every ``LOG_INTERVAL_S`` seconds, and a
    last one that says whether the work completed or where it stopped.
    """
    if not enabled:
        yield lambda n: None
        return
    console = Console(stderr=True)
    if not console.is_terminal:
        with _log_progress(total, description, sys.stderr) as advance:
            yield advance
        return
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
               TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn())
    with Progress(*columns, console=console, transient=False) as bar:
        task = bar.add_task(description, total=total)
        yield lambda n: bar.advance(task, n)


@contextlib.contextmanager
def _log_progress(total: int, description: str, stream, clock=time.monotonic):
    """Plain-text progress lines on ``stream`` (see ``map_progress``)."""
    start = clock()
    state = {"done": 0, "logged": start}

    def advance(n: int) -> None:
        state["done"] += n
        now = clock()
        if now - state["logged"] >= LOG_INTERVAL_S and state["done"] < total:
            state["logged"] = now
            _line(stream, f"{description}: {state['done']}/{total} after {_clock(now - start)}")

    try:
        yield advance
    except BaseException:
        _line(stream, f"{description}: stopped at {state['done']}/{total} after "
                      f"{_clock(clock() - start)}")
        raise
    _line(stream, f"{description}: {state['done']}/{total} completed in "
                  f"{_clock(clock() - start)}")


def _line(stream, text: str) -> None:
    stream.write(text + "\n")
    stream.flush()


def _clock(seconds: float) -> str:
    """``h:mm:ss`` of a duration [s]."""
    minutes, secs = divmod(int(round(seconds)), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}"
