"""The console: stdout for results, stderr for messages and rich progress bars."""

from __future__ import annotations

from contextlib import contextmanager

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

err = Console(stderr=True)
out = Console(soft_wrap=True)


@contextmanager
def progress_bar(total: int | None, label: str, quiet: bool):
    """A rich progress bar on stderr (episodes of a run, or runs of a sweep).

    It starts at the first update and is left out when quiet or when stderr is no terminal
    (no bar, and no stray blank line, in logs and pipes).
    """
    if quiet or not err.is_terminal:
        yield None
        return
    bar = Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=err,
        transient=True,
    )
    task = bar.add_task(label, total=total)

    def update(done: int, of: int | None = None) -> None:
        if not bar.live.is_started:
            bar.start()
        bar.update(task, completed=done, **({"total": of} if of is not None else {}))

    try:
        yield update
    finally:
        if bar.live.is_started:
            bar.stop()
