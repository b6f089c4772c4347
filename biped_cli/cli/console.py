"""The console: stdout for results, stderr for messages and rich progress bars (``bars``).

rich is imported at the first message or bar, not with the commands.
"""

from __future__ import annotations

from contextlib import contextmanager


class _Console:
    """A rich Console made at its first use: ``biped --help`` never imports rich."""

    def __init__(self, **options) -> None:
        self._options = options
        self._console = None

    def rich(self):
        """The rich Console itself."""
        if self._console is None:
            from rich.console import Console

            self._console = Console(**self._options)
        return self._console

    def __getattr__(self, name: str):
        return getattr(self.rich(), name)


err = _Console(stderr=True)
out = _Console(soft_wrap=True)


@contextmanager
def progress_bar(total: int | None, label: str, quiet: bool, unit: str = "it"):
    """A rich progress bar on stderr (episodes of a run, runs of a sweep, steps of a report).

    It starts at the first update and is left out when quiet or when stderr is no terminal
    (no bar, and no stray blank line, in logs and pipes). ``update(done, of, label, unit)``
    may switch the bar to a new stage: a new total, label and unit restart its clock.
    """
    if quiet or not err.is_terminal:
        yield None
        return
    from rich.progress import Progress

    from biped_cli.cli.bars import columns

    term = err.rich() if isinstance(err, _Console) else err  # a test may put its own Console
    bar = Progress(*columns(), console=term, transient=True)
    task = bar.add_task(label, total=total, unit=unit)

    def update(
        done: int, of: int | None = None, label: str | None = None, unit: str | None = None
    ) -> None:
        if not bar.live.is_started:
            bar.start()
        if label is not None and label != bar.tasks[0].description:
            bar.reset(task, total=of, description=label, unit=unit or "it")
        bar.update(task, completed=done, **({"total": of} if of is not None else {}))

    try:
        yield update
    finally:
        if bar.live.is_started:
            bar.stop()
