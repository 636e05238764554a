"""Running a sweep's tasks on a Dask cluster: each task carries its own slice of the design, a
task lost with a killed worker is submitted again, and an embedded cluster that loses its
workers gets new ones."""

from __future__ import annotations

import time
import uuid
from typing import Any, Callable, Mapping

from ..errors import EsailError
from .design import Design, _point_params, _task_design
from .progress import _Progress
from .result import PointResult, SweepStatus, _point_record
from .store import _Parts
from .task import _run_task

__all__: list[str] = []

_RESUBMITS = 3   # a task lost with its workers (or cancelled) is submitted again this many times
_WORKERLESS_RESTORE_S = 10.0   # an own cluster short of workers this long gets new ones
_WORKERLESS_GIVE_UP_S = 300.0  # no worker at all this long: the sweep stops (its parts stay)


class _Watchdog:
    """Keeps an embedded cluster at its size when killed workers are not restarted by their nanny
    (one killed again while it starts is not), and stops a sweep that has had no worker for
    ``_WORKERLESS_GIVE_UP_S`` instead of waiting forever."""

    def __init__(self, client: Any, own: Any, wanted: int) -> None:
        self.client, self.own, self.wanted = client, own, wanted
        self.next_check = time.monotonic() + 1.0
        self.short_since: float | None = None
        self.none_since: float | None = None

    def check(self) -> None:
        now = time.monotonic()
        if now < self.next_check:
            return
        self.next_check = now + 1.0
        live = len(self.client.nthreads())
        self.short_since = None if live >= self.wanted else (self.short_since or now)
        self.none_since = None if live else (self.none_since or now)
        if self.own is not None and self.short_since is not None and now - self.short_since > _WORKERLESS_RESTORE_S:
            self.own.scale(len(self.own.worker_spec) + self.wanted - live)
            self.short_since = None
        if self.none_since is not None and now - self.none_since > _WORKERLESS_GIVE_UP_S:
            raise EsailError(f"no Dask worker for {_WORKERLESS_GIVE_UP_S:g} s; the sweep stopped (the points "
                             f"finished so far are saved: re-run the same command to go on)")


def _run_distributed(client: Any, fn: Callable[..., Any], design: Design, fixed: Mapping[str, Any],
                    tasks: list[tuple[tuple[int, ...], bool]], parts: _Parts, bar: _Progress,
                    own: Any = None) -> None:
    """Run ``tasks`` on ``client``; each task carries its own slice of the design (nothing is
    scattered, so a killed worker takes no shared data with it)."""
    from dask.distributed import as_completed

    def submit(ids: tuple[int, ...], chained: bool) -> Any:
        f = client.submit(_run_task, fn, _task_design(design, ids), fixed, ids, chained, True, pure=False,
                          key=f"esail-sweep-{ids[0]}-{uuid.uuid4().hex[:8]}")
        pending[f.key] = (ids, chained, tries.get(ids, 0))
        return f

    pending: dict[str, tuple[tuple[int, ...], bool, int]] = {}
    tries: dict[tuple[int, ...], int] = {}
    wanted = len(own.worker_spec) if own is not None else max(1, len(client.nthreads()))
    watchdog = _Watchdog(client, own, wanted)
    queue = as_completed([submit(ids, chained) for ids, chained in tasks])
    while not queue.is_empty():
        batch = queue.next_batch(block=False)
        if not batch:
            watchdog.check()
            time.sleep(0.02)
            continue
        for f in batch:
            _collect(f, pending, tries, submit, queue, client, design, parts, bar)


def _collect(f: Any, pending: dict, tries: dict, submit: Callable[..., Any], queue: Any, client: Any,
             design: Design, parts: _Parts, bar: _Progress) -> None:
    """Save one finished task's rows, or submit a lost task again (up to ``_RESUBMITS`` times)."""
    ids, chained, tried = pending.pop(f.key)
    try:
        rows = f.result()
    except Exception as exc:  # KilledWorker after the allowed retries, a cancelled task, a lost scheduler
        if tried < _RESUBMITS and client.status == "running":
            tries[ids] = tried + 1
            queue.add(submit(ids, chained))
            f.release()
            return
        msg = f"{type(exc).__name__}: {exc}".replace("\n", " ")
        lost = PointResult({}, False, SweepStatus.WORKER_LOST, f"task lost: {msg}")
        rows = [_point_record(i, _point_params(design, i)[0], lost) for i in ids]
        parts.add(rows, save=False)  # in the table, not in the parts: a re-run computes them again
    else:
        parts.add(rows)
    bar.update(rows)
    f.release()

