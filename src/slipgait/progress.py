"""Progress bars for long computations (rich), or a silent stand-in."""

from __future__ import annotations

import contextlib

from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                           TimeElapsedColumn, TimeRemainingColumn)


@contextlib.contextmanager
def map_progress(total: int, enabled: bool, description: str = "return maps"):
    """Yield ``advance(n)``, which moves a bar of ``total`` units (rows of the grid) on by n."""
    if not enabled:
        yield lambda n: None
        return
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
               TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn())
    with Progress(*columns, transient=False) as bar:
        task = bar.add_task(description, total=total)
        yield lambda n: bar.advance(task, n)
