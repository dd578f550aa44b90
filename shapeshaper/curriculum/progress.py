"""The run's progress on stderr: lessons done / running / failed and the time left (rich)."""

from __future__ import annotations

import sys
from typing import Any

__all__ = ["Display"]


class Display:
    """A progress bar of the curriculum's lessons on stderr, and one line per lesson that ends.

    Args:
        total: lessons in the plan.
        slots: lessons that can run at once (the engine's CPUs).
        enabled: False: nothing is shown.
    """

    def __init__(self, total: int, slots: int = 1, *, enabled: bool = True):
        self.total, self.slots, self.enabled = total, max(1, slots), enabled
        self.done = self.failed = self.submitted = 0
        self._progress: Any = None
        self._task: Any = None
        if enabled:
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )

            self._console = Console(stderr=True, file=sys.stderr)
            self._progress = Progress(TextColumn("curriculum"), BarColumn(), MofNCompleteColumn(),
                                      TextColumn("{task.fields[counts]}"), TimeElapsedColumn(),
                                      TextColumn("ETA"), TimeRemainingColumn(), console=self._console,
                                      transient=False)

    @property
    def running(self) -> int:
        return max(0, min(self.slots, self.submitted - self.done - self.failed))

    def _counts(self) -> str:
        return f"done {self.done} · running {self.running} · failed {self.failed}"

    def start(self, done: int = 0, failed: int = 0) -> None:
        """Begin, with lessons already ended in an earlier run of the same plan."""
        self.done, self.failed = done, failed
        self.submitted = done + failed
        if self._progress is not None:
            self._progress.start()
            self._task = self._progress.add_task("lessons", total=self.total, completed=done + failed,
                                                 counts=self._counts())

    def _update(self, advance: int = 0) -> None:
        if self._progress is not None and self._task is not None:
            self._progress.update(self._task, advance=advance, counts=self._counts())

    def started(self, key: str) -> None:
        self.submitted += 1
        self._update()

    def retried(self) -> None:
        """A lesson that had failed in an earlier run is run again."""
        self.failed -= 1
        self.submitted -= 1
        if self._progress is not None and self._task is not None:
            self._progress.update(self._task, advance=-1, counts=self._counts())

    def finished(self, line: str, ok: bool) -> None:
        if ok:
            self.done += 1
        else:
            self.failed += 1
        self.note(line)
        self._update(1)

    def tick(self) -> None:
        self._update()

    def note(self, line: str) -> None:
        if self._progress is not None:
            self._progress.console.print(line, markup=False, highlight=False, soft_wrap=True)

    def close(self) -> None:
        if self._progress is not None:
            self._progress.stop()
