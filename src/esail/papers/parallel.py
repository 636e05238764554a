"""The report's parts in parallel: a pool of processes, each paper's shared results computed once.

Every part and every shared result (:attr:`esail.papers.base.Paper.shared_results`, e.g. MT's
Fig. 13 and Fig. 15 studies) is a task of a pool of worker processes (``spawn``: each imports
esail afresh), and each part's figures are rendered to PNG in its worker. A task is sent when a
worker is free: of the tasks ready, the one of largest declared cost (CPU seconds, a scheduling
hint only), a shared result counting with the longest part that waits for it. A paper's parts
registered as ``independent`` are ready at once; its other parts once all its shared results are
back, each given a copy of them in ``ctx.shared``. The numbers do not depend on the number of
workers or on the order: a part computes the same thing in any process (the report's CSV files
are the same bytes as a serial run's), and nothing outlives the run.
"""

from __future__ import annotations

import dataclasses
import io
import os
import time
import traceback
from typing import Any, Callable, Sequence

from .base import PAPERS, PartResult

__all__ = ["run_parallel", "PngFigure", "TaskSpan"]


@dataclasses.dataclass(frozen=True)
class PngFigure:
    """A figure rendered in a worker: its PNG bytes, written by :meth:`savefig`.

    Parameters
    ----------
    png : bytes
        The PNG file.
    dpi : int
        The resolution it was rendered at.
    """

    png: bytes
    dpi: int

    def savefig(self, path: Any, dpi: int | None = None) -> None:
        """Write the PNG file (rendered at ``self.dpi``; ``dpi`` must be that or None).

        Parameters
        ----------
        path : path-like
            Where to write it.
        dpi : int or None
            The resolution asked for.

        Raises
        ------
        ValueError
            If ``dpi`` differs from the one the figure was rendered at.
        """
        if dpi is not None and dpi != self.dpi:
            raise ValueError(f"dpi = {dpi}: this figure was rendered at {self.dpi} dpi")
        with open(path, "wb") as fh:
            fh.write(self.png)


#: The resolution of the report's figures (esail.papers.report writes them at this dpi).
FIGURE_DPI = 110


def _without_sigint(fn: Callable[[], Any]) -> None:
    """Call ``fn`` with SIGINT blocked (:func:`esail.sweep.cluster.without_sigint`), so that the
    worker processes it starts inherit the blocked signal: a Ctrl-C at the terminal reaches the
    whole process group, and this process, not each worker (still importing, or in a part),
    ends the report."""
    from ..sweep.cluster import without_sigint

    without_sigint(fn, "esail-report-submit")


@dataclasses.dataclass(frozen=True)
class TaskSpan:
    """When and where one task of the pool ran (``run_parallel``'s ``trace``).

    Times are ``time.perf_counter()`` of the worker, which on Linux is the system-wide monotonic
    clock, so that the spans of all workers and of the report's process share one time line.

    Parameters
    ----------
    task : str
        "paper: part title" or "paper: shared: key".
    pid : int
        The worker's process id.
    ready : float
        When the worker had imported esail (its initializer's end) [s].
    start, end : float
        The task's start and end in the worker [s].
    cpu : float
        The worker's CPU time (user + system) over the task [s].
    """

    task: str
    pid: int
    ready: float
    start: float
    end: float
    cpu: float


_READY = [float("nan")]   # in a worker: when its initializer ended


def _init_worker() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import esail.papers  # noqa: F401  (registers every paper's parts)
    import esail.plotting.figure  # noqa: F401  (matplotlib: every part draws; the report's process does not)

    _READY[0] = time.perf_counter()


def _timed(task: str, fn: Callable[..., Any], *args: Any) -> tuple[Any, TaskSpan]:
    """``fn(*args)`` and the span it ran in (:class:`TaskSpan`)."""
    t0, c0 = time.perf_counter(), time.process_time()
    value = fn(*args)
    return value, TaskSpan(task, os.getpid(), _READY[0], t0, time.perf_counter(), time.process_time() - c0)


def _run_one(key: str, index: int, shared: dict[str, Any] | None) -> PartResult:
    """Part ``index`` of paper ``key``, its figures rendered to PNG."""
    import matplotlib.pyplot as plt

    paper = PAPERS[key]
    title, fn = paper.parts[index]
    result = paper.run_part(title, fn, dict(shared) if shared else None)
    figures = []
    for f in result.figures:
        buf = io.BytesIO()
        f.figure.savefig(buf, format="png", dpi=FIGURE_DPI)
        plt.close(f.figure)
        figures.append(dataclasses.replace(f, figure=PngFigure(buf.getvalue(), FIGURE_DPI)))
    result.figures = figures
    return result


def _shared_results(key: str, on_part: Callable[[str, str], None] | None) -> dict[str, Any]:
    """The paper's shared results, computed here (one that raises is left out: the parts that need
    it compute it themselves, and record their own error)."""
    shared = {}
    for name, fn in PAPERS[key].shared_results:
        if on_part is not None:
            on_part(key, f"shared: {name}")
        try:
            shared[name] = fn()
        except Exception:
            pass
    return shared


def _share_one(key: str, k: int) -> Any:
    """Shared result ``k`` of paper ``key``, computed in a worker."""
    return PAPERS[key].shared_results[k][1]()


def _unpack(future: Any, trace: list | None) -> tuple[Any, BaseException | None]:
    """(value, None) of a task sent through :func:`_timed`, its span appended to ``trace``; (None,
    the exception) where it raised or its worker died."""
    try:
        value, span = future.result()
    except Exception as exc:
        return None, exc
    if trace is not None:
        trace.append(span)
    return value, None


def _result(value: Any, exc: BaseException | None, title: str) -> PartResult:
    """The part's result, or a failed one where its worker died."""
    if exc is None:
        return value
    res = PartResult(title)
    res.error = f"{type(exc).__name__}: {exc}"
    res.notes.append("".join(traceback.format_exception(exc, limit=4)))
    return res


@dataclasses.dataclass
class _Schedule:
    """The tasks of a parallel report: the parts and shared results ready to run, the parts waiting for
    their paper's shared results, and what came back."""

    ready: list = dataclasses.field(default_factory=list)       # (priority, order, key, index, shared)
    waiting: dict = dataclasses.field(default_factory=dict)     # key -> part indices
    missing: dict = dataclasses.field(default_factory=dict)     # key -> shared results not back yet
    shared: dict = dataclasses.field(default_factory=dict)      # key -> {name: value}
    results: dict = dataclasses.field(default_factory=dict)     # (key, index) -> PartResult
    orders: dict = dataclasses.field(default_factory=dict)      # (key, index) -> place in the report

    @classmethod
    def of(cls, keys: Sequence[str]) -> "_Schedule":
        """Every part of the papers ``keys``: the independent ones ready, the others waiting."""
        sch, order = cls(), 0
        for key in keys:
            paper = PAPERS[key]
            sch.waiting[key], sch.shared[key] = [], {}
            for k, (title, _) in enumerate(paper.parts):
                sch.orders[(key, k)] = order
                if paper.shared_results and title not in paper.independent_parts:
                    sch.waiting[key].append(k)
                else:
                    sch.ready.append((paper.costs.get(title, 1.0), order, key, k, False))
                order += 1
            # a shared result first: the parts waiting for it are on the report's longest path
            tail = max((paper.costs.get(paper.parts[k][0], 1.0) for k in sch.waiting[key]), default=0.0)
            for k, (name, _) in enumerate(paper.shared_results):
                sch.ready.append((paper.costs.get(name, 1.0) + tail, order, key, k, True))
                order += 1
            sch.missing[key] = len(paper.shared_results)
        return sch

    def next(self) -> tuple:
        """The ready task of highest priority (the longest first; ties in the report's order)."""
        best = min(range(len(self.ready)), key=lambda i: (-self.ready[i][0], self.ready[i][1]))
        return self.ready.pop(best)

    def shared_back(self, key: str, name: str, value: Any, exc: BaseException | None = None) -> None:
        """A shared result is back (one that raised, ``exc`` not None, is left out: the parts compute
        it themselves); when it is the paper's last, its waiting parts are ready."""
        if exc is None:
            self.shared[key][name] = value
        self.missing[key] -= 1
        if self.missing[key] == 0:
            paper = PAPERS[key]
            self.ready += [(paper.costs.get(paper.parts[k][0], 1.0), self.orders[(key, k)], key, k, False)
                           for k in self.waiting[key]]
            self.waiting[key] = []


def run_parallel(keys: Sequence[str], workers: int, on_part: Callable[[str, str], None] | None = None,
                 trace: list | None = None) -> list:
    """Run the parts of the papers ``keys`` on a pool of ``workers`` processes.

    The pool is given a task whenever a worker is free, the ready task of largest declared cost
    first (:meth:`esail.papers.base.Paper.part`'s ``cost``); a shared result counts with the
    longest part waiting for it, so that the report's longest path starts at once.

    Parameters
    ----------
    keys : sequence of str
        Paper keys, in the report's order.
    workers : int
        Worker processes (>= 1).
    on_part : callable, optional
        ``on_part(paper_key, text)``, called as each part and each shared result finishes
        (progress display).
    trace : list, optional
        Where a :class:`TaskSpan` is appended for every task that comes back (``bench/
        bench_reproduce.py`` prints them).

    Returns
    -------
    list of (Paper, list of PartResult)
        Each paper with its parts' results, in the order of ``keys`` and of its parts.

    Notes
    -----
    The workers are spawned, as Dask's are: a script that calls this at import time needs the
    ``if __name__ == "__main__":`` guard (the ``esail`` command has it).
    """
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    sch = _Schedule.of(keys)
    in_flight: dict[Any, tuple] = {}
    pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"), initializer=_init_worker)

    def fill() -> None:
        while sch.ready and len(in_flight) < workers:
            _, _, key, k, is_shared = task = sch.next()
            if is_shared:
                label = f"{key}: shared: {PAPERS[key].shared_results[k][0]}"
                in_flight[pool.submit(_timed, label, _share_one, key, k)] = task
            else:
                shared = sch.shared[key] if PAPERS[key].shared_results else None
                label = f"{key}: {PAPERS[key].parts[k][0]}"
                in_flight[pool.submit(_timed, label, _run_one, key, k, shared)] = task

    try:
        _without_sigint(fill)
        while in_flight:
            done, _ = wait(list(in_flight), return_when=FIRST_COMPLETED)
            for future in done:
                _, _, key, k, is_shared = in_flight.pop(future)
                paper = PAPERS[key]
                value, exc = _unpack(future, trace)
                if is_shared:
                    name = paper.shared_results[k][0]
                    sch.shared_back(key, name, value, exc)
                else:
                    name = paper.parts[k][0]
                    sch.results[(key, k)] = _result(value, exc, name)
                if on_part is not None:
                    on_part(key, f"{'shared: ' if is_shared else ''}{name}: done")
            _without_sigint(fill)   # the workers a submission starts inherit the blocked SIGINT
    except BaseException:   # Ctrl-C: the queued parts are cancelled and the workers stopped
        # the workers are taken before shutdown(), which forgets them (Python 3.11 sets _processes to
        # None): busy in a part with SIGINT blocked, they would otherwise run on, and the interpreter's
        # exit would wait for them
        procs = list((getattr(pool, "_processes", None) or {}).values())
        pool.shutdown(wait=False, cancel_futures=True)
        for proc in procs:
            proc.terminate()
        raise
    pool.shutdown()
    return [(PAPERS[key], [sch.results[(key, k)] for k in range(len(PAPERS[key].parts))]) for key in keys]
