"""The progress bar of a sweep (rich, on stderr), shown only once the sweep has run 2 s."""

from __future__ import annotations

import time
from typing import Any

__all__: list[str] = []

_PROGRESS_AFTER_S = 2.0


class _Progress:
    """A live bar (done/total, failures, rate, time left), shown once the sweep runs past 2 s."""

    def __init__(self, total: int, done: int, enabled: bool) -> None:
        self.total, self.done, self.failed = total, done, 0
        self.enabled = enabled
        self.t0 = time.monotonic()
        self._bar = None
        self._task = None

    def update(self, rows: list[dict[str, Any]]) -> None:
        self.done += len(rows)
        self.failed += sum(1 for r in rows if not r["success"])
        if not self.enabled:
            return
        if self._bar is None and time.monotonic() - self.t0 > _PROGRESS_AFTER_S:
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

            self._bar = Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(),
                                 TextColumn("failed {task.fields[failed]}"),
                                 TextColumn("{task.fields[rate]:.1f} pt/s"), TimeRemainingColumn(),
                                 console=Console(stderr=True), transient=True)
            self._bar.start()
            self._task = self._bar.add_task("sweep", total=self.total, completed=self.done,
                                            failed=self.failed, rate=0.0)
        if self._bar is not None:
            rate = self.done / max(time.monotonic() - self.t0, 1e-9)
            self._bar.update(self._task, completed=self.done, failed=self.failed, rate=rate)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.stop()

    def __enter__(self) -> "_Progress":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

