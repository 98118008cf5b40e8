"""Progress of long computations: a rich bar on a terminal, tqdm's bar in a notebook (a widget
with ipywidgets, a line redrawn in place without), plain lines in a log, or nothing.

Every public function that may compute for long takes ``progress``: True, False, or None (the
default), which shows a bar where a person watches — a terminal or a Jupyter notebook
(``watched``) — and, in a log or a pipe, plain lines for work that lasts longer than
``LOG_INTERVAL_S`` (a short call stays silent); nothing under CI.
"""

from __future__ import annotations

import contextlib
import os
import sys
import time

from rich.console import Console
from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                           TimeElapsedColumn, TimeRemainingColumn)

LOG_INTERVAL_S = 30.0
"""Seconds between the plain progress lines written where the output is not a terminal."""


def watched() -> bool:
    """Whether a person likely watches the output: standard error is a terminal or a Jupyter
    notebook (rich's detection), and the environment variable ``CI`` is not set."""
    if os.environ.get("CI"):
        return False
    console = Console(stderr=True)
    return console.is_terminal or console.is_jupyter


def wanted(progress: bool | None) -> bool:
    """``progress`` as the functions take it: True, False, or None for ``watched()``."""
    return watched() if progress is None else bool(progress)


def noticed(progress: bool | None) -> bool:
    """Whether progress and one-line notices of a long run (a Dask dashboard's link) are
    written: for ``progress`` True, and for None (the default) anywhere but under CI — on a
    terminal, in a notebook and in a log alike (``map_progress`` draws what each can show)."""
    return bool(progress) if progress is not None else not os.environ.get("CI")


def say(line: str) -> None:
    """One line of information for the person watching, on standard error (as the bars)."""
    Console(stderr=True, highlight=False).print(line, markup=False, soft_wrap=True)


@contextlib.contextmanager
def map_progress(total: int, enabled: bool | None, description: str = "return maps"):
    """Yield ``advance(n)``, which moves the progress of ``total`` units on by n; ``enabled``
    None shows it anywhere but under CI (``noticed``), as each output can show it.

    On a terminal a rich bar is drawn; in a Jupyter notebook, where rich's live display needs
    ipywidgets and plain lines would fill a red stderr box, tqdm's (``_notebook_bar``). Elsewhere (a
    pipe, a log file) a bar cannot be redrawn, so plain lines go to stderr instead: one every
    ``LOG_INTERVAL_S`` seconds, and a last one that says whether the work completed or where
    it stopped — by default (``enabled`` None) only for work that lasts longer than
    ``LOG_INTERVAL_S``, so that a script's short calls leave its log alone; under CI, nothing.
    """
    if not noticed(enabled):
        yield lambda n: None
        return
    console = Console(stderr=True)
    if console.is_jupyter:
        with _notebook_bar()(total=total, desc=description) as bar:
            yield bar.update
        return
    if not console.is_terminal:
        with _log_progress(total, description, sys.stderr,
                           only_if_long=enabled is None) as advance:
            yield advance
        return
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
               TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn())
    with Progress(*columns, console=console, transient=False) as bar:
        task = bar.add_task(description, total=total)
        yield lambda n: bar.advance(task, n)


def _notebook_bar():
    """tqdm's bar for a notebook: its widget where ipywidgets is installed, else its text bar,
    redrawn in place (``tqdm.auto`` would warn "IProgress not found" at every bar)."""
    try:
        import ipywidgets  # noqa: F401 -- tqdm's widget needs it
    except ImportError:
        from tqdm.std import tqdm
    else:
        from tqdm.notebook import tqdm
    return tqdm


@contextlib.contextmanager
def _log_progress(total: int, description: str, stream, clock=None, only_if_long: bool = False):
    """Plain-text progress lines on ``stream`` (see ``map_progress``), timed by ``clock``
    (default ``time.monotonic``); ``only_if_long``: the last line only after a line between
    (the work lasted ``LOG_INTERVAL_S`` or more)."""
    clock = time.monotonic if clock is None else clock
    start = clock()
    state = {"done": 0, "logged": start}

    def last(text: str) -> None:
        if not only_if_long or state["logged"] > start:
            _line(stream, text)

    def advance(n: int) -> None:
        state["done"] += n
        now = clock()
        if now - state["logged"] >= LOG_INTERVAL_S and state["done"] < total:
            state["logged"] = now
            _line(stream, f"{description}: {state['done']}/{total} after {_clock(now - start)}")

    try:
        yield advance
    except BaseException:
        last(f"{description}: stopped at {state['done']}/{total} after {_clock(clock() - start)}")
        raise
    last(f"{description}: {state['done']}/{total} completed in {_clock(clock() - start)}")


def _line(stream, text: str) -> None:
    stream.write(text + "\n")
    stream.flush()


def _clock(seconds: float) -> str:
    """``h:mm:ss`` of a duration [s]."""
    minutes, secs = divmod(int(round(seconds)), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}"
