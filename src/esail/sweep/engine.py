"""Running a sweep: :func:`run_sweep`, in-process or on a Dask cluster, into one table."""

from __future__ import annotations

import math
import os
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Callable, Iterator, Mapping

from .. import __version__
from ..errors import InputError, check_range
from .cluster import SCHEDULER_ENV, _close_own, _connect, _quiet_asyncio
from .design import Design
from .progress import _Progress
from .result import SweepResult, SweepStatus
from .store import _Parts, _damaged_note, _fingerprint, _write_table
from .task import _run_task

__all__ = ["run_sweep"]


def run_sweep(
    fn: Callable[..., Any],
    design: Design,
    *,
    fixed: Mapping[str, Any] | None = None,
    out: str | os.PathLike[str] | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    batch_size: int | None = None,
    progress: bool = True,
    metadata: Mapping[str, Any] | None = None,
    client: Any = None,
) -> SweepResult:
    """Run the point function ``fn`` at every point of ``design``; see :mod:`esail.sweep`.

    Parameters
    ----------
    fn : callable
        The point function, called as ``fn(**params, **fixed)`` plus ``rng=`` and/or ``guess=``
        when its signature names them; it returns a mapping of outputs or a
        :class:`PointResult`. It must be importable by the workers (a module-level function of
        an installed module).
    design : Design
        The points (:func:`grid`, :func:`point_list`, :func:`monte_carlo`).
    fixed : mapping of str to object, optional
        Parameters passed to every point (SI units); none of them may be swept.
    out : str or os.PathLike, optional
        Sweep directory: makes the sweep incremental and resumable (``parts/``, ``sweep.json``)
        and receives ``table.parquet`` (with the metadata) at the end.
    workers : int, optional
        1: run in this process; N: an embedded LocalCluster of N worker processes; None: one
        per core.
    scheduler : str, optional
        Address of a running Dask scheduler; default ``$ESAIL_SCHEDULER``.
    batch_size : int, optional
        Points per task (without chains); default automatic (about 16 tasks per worker, at
        most 5000 points each).
    progress : bool
        Whether to show a progress bar (on stderr, once the sweep has run 2 s).
    metadata : mapping of str to object, optional
        Added to the metadata recorded in ``sweep.json`` and ``table.parquet``.
    client : dask.distributed.Client, optional
        An existing client to run on.

    Returns
    -------
    SweepResult
        The table (one row per point) and the summary.

    Raises
    ------
    InputError
        When ``fn`` is not callable, ``workers`` or ``batch_size`` is out of range, a parameter
        is both fixed and swept, the scheduler does not answer, or ``out`` cannot hold this
        sweep (not a directory, or another sweep's).
    EsailError
        When the local cluster cannot start or has had no worker for 300 s.
    """
    workers, batch_size, fixed = _checked(fn, design, fixed, workers, batch_size)
    scheduler = scheduler or os.environ.get(SCHEDULER_ENV) or None
    serial = client is None and scheduler is None and workers == 1
    meta = {"esail_version": __version__, "function": f"{fn.__module__}.{fn.__qualname__}",
            "n_points": design.n, "seed": design.seed, "fixed": fixed, **(metadata or {})}
    out_path = Path(out).expanduser() if out is not None else None
    own = None
    if not serial and client is None:
        client, own = _connect(scheduler, workers)  # before anything is written: a bad address writes nothing
    with _closing(client, own):
        parts = _Parts(out_path, _fingerprint(fn, design, fixed), meta, design.n)
        n_resumed = len(parts.done)
        with _Progress(design.n, n_resumed, progress) as bar:
            _execute(fn, design, fixed, parts, bar, None if serial else client, own, workers, batch_size)
    return _result(parts, design, meta, out_path, n_resumed)


@contextmanager
def _closing(client: Any, own: Any) -> Iterator[None]:
    """Close the embedded cluster ``own`` (if any) at the end, at once after a Ctrl-C."""
    interrupted = False
    try:
        yield
    except KeyboardInterrupt:
        _quiet_asyncio()  # the pending gathers of a closed client are reported when collected
        interrupted = True
        raise
    finally:
        if own is not None:
            _close_own(client, own, interrupted)


def _checked(fn: Callable[..., Any], design: Design, fixed: Mapping[str, Any] | None, workers: int | None,
             batch_size: int | None) -> tuple[int | None, int | None, dict[str, Any]]:
    """The arguments of :func:`run_sweep` checked: workers, batch size (as ints) and ``fixed``."""
    if not callable(fn):
        raise InputError(f"fn = {fn!r}: must be a callable point function")
    if workers is not None:
        check_range("workers", workers, 1, 4096)
        workers = int(workers)
    if batch_size is not None:
        check_range("batch_size", batch_size, 1, 10**7)
        batch_size = int(batch_size)
    fixed = dict(fixed or {})
    clash = set(fixed) & set(design.params)
    if clash:
        raise InputError(f"fixed: {', '.join(sorted(clash))} is also swept; a parameter is either fixed or swept")
    return workers, batch_size, fixed


def _execute(fn: Callable[..., Any], design: Design, fixed: Mapping[str, Any], parts: _Parts, bar: _Progress,
             client: Any, own: Any, workers: int | None, batch_size: int | None) -> None:
    """Run the points not yet in ``parts``: in this process when ``client`` is None."""
    todo = set(range(design.n)) - parts.done
    n_exec = 1 if client is None else max(1, len(client.scheduler_info().get("workers", {})) or (workers or 1))
    if batch_size is None:
        batch_size = max(1, min(5000, math.ceil(len(todo) / (16 * n_exec)))) if todo else 1
    tasks = _tasks(design, todo, batch_size)
    if not tasks:
        return
    if client is None:
        for ids, chained in tasks:
            rows = _run_task(fn, design, fixed, ids, chained)
            parts.add(rows)
            bar.update(rows)
    else:
        from .distributed import _run_distributed

        _run_distributed(client, fn, design, fixed, tasks, parts, bar, own)


def _tasks(design: Design, todo: set[int], batch_size: int) -> list[tuple[tuple[int, ...], bool]]:
    """The tasks of the points ``todo``: whole chains, or batches of ``batch_size`` points."""
    if design.chains is not None:
        return [(c, True) for c in design.chains if c[0] in todo]
    ids = sorted(todo)
    return [(tuple(ids[j:j + batch_size]), False) for j in range(0, len(ids), batch_size)]


def _result(parts: _Parts, design: Design, meta: dict[str, Any], out_path: Path | None,
            n_resumed: int) -> SweepResult:
    """The table of the finished sweep (written to ``out_path/table.parquet``) and its summary."""
    table = parts.table(design.n)
    n_failed = int((~table["success"].astype(bool)).sum()) if len(table) else 0
    if out_path is not None:
        _write_table(table, out_path / "table.parquet", {**meta, "n_failed": n_failed})
    msg = f"{design.n} points, {n_failed} failed" + (f", {n_resumed} resumed from {out_path}" if n_resumed else "")
    msg += _damaged_note(parts.damaged)
    return SweepResult(table=table, success=True, status=SweepStatus.OK, message=msg, n_points=design.n,
                       n_failed=n_failed, n_resumed=n_resumed, out=out_path, metadata=meta,
                       damaged_parts=tuple(parts.damaged))

