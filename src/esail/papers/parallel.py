"""The report's parts in parallel: a pool of processes, each paper's shared results computed once.

Every part is a task of a pool of worker processes (``spawn``: each imports esail afresh), sent
in the report's order, and each part's figures are rendered to PNG in its worker. A paper with
shared results (:attr:`esail.papers.base.Paper.shared_results`, e.g. MT's Fig. 13 and Fig. 15
studies) has them computed in this process while the pool runs the other parts (those of the
other papers, and the paper's own parts registered as ``independent``); its other parts follow,
each given a copy of them in ``ctx.shared``. The numbers do not depend on the
number of workers: a part computes the same thing in any process (the report's CSV files are the
same bytes as a serial run's), and nothing outlives the run.
"""

from __future__ import annotations

import dataclasses
import io
import traceback
from typing import Any, Callable, Sequence

from .base import PAPERS, PartResult

__all__ = ["run_parallel", "PngFigure"]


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
    """Call ``fn`` in a helper thread with SIGINT blocked, so that the worker processes it starts
    inherit the blocked signal: a Ctrl-C at the terminal reaches the whole process group, and
    this process, not each worker (still importing, or in a part), ends the report."""
    import signal
    import threading

    errors: list[BaseException] = []

    def run() -> None:
        if hasattr(signal, "pthread_sigmask"):
            signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
        try:
            fn()
        except BaseException as exc:  # handed to the caller's thread
            errors.append(exc)

    t = threading.Thread(target=run, name="esail-report-submit", daemon=True)
    t.start()
    t.join()
    if errors:
        raise errors[0]


def _init_worker() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import esail.papers  # noqa: F401  (registers every paper's parts)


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


def _result(future: Any, title: str) -> PartResult:
    """The part's result, or a failed one where its worker died."""
    try:
        return future.result()
    except Exception as exc:
        res = PartResult(title)
        res.error = f"{type(exc).__name__}: {exc}"
        res.notes.append(traceback.format_exc(limit=4))
        return res


def run_parallel(keys: Sequence[str], workers: int, on_part: Callable[[str, str], None] | None = None) -> list:
    """Run the parts of the papers ``keys`` on a pool of ``workers`` processes.

    Parameters
    ----------
    keys : sequence of str
        Paper keys, in the report's order.
    workers : int
        Worker processes (>= 1).
    on_part : callable, optional
        ``on_part(paper_key, text)``, called as each part finishes and as each shared result
        starts (progress display).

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
    from concurrent.futures import ProcessPoolExecutor

    futures: dict[tuple[str, int], Any] = {}
    pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"), initializer=_init_worker)
    try:
        def submit(key: str, shared: dict[str, Any] | None, waiting: bool) -> None:
            paper = PAPERS[key]
            for k, (title, _) in enumerate(paper.parts):
                if waiting == (bool(paper.shared_results) and title not in paper.independent_parts):
                    futures[(key, k)] = pool.submit(_run_one, key, k, shared)

        _without_sigint(lambda: [submit(key, None, False) for key in keys])   # first the parts that wait for nothing
        for key in keys:
            if PAPERS[key].shared_results:
                shared = _shared_results(key, on_part)
                _without_sigint(lambda: submit(key, shared, True))
        out = []
        for key in keys:
            parts = []
            for k, (title, _) in enumerate(PAPERS[key].parts):
                parts.append(_result(futures[(key, k)], title))
                if on_part is not None:
                    on_part(key, f"{title}: done")
            out.append((PAPERS[key], parts))
    except BaseException:   # Ctrl-C: the queued parts are cancelled and the workers stopped
        pool.shutdown(wait=False, cancel_futures=True)
        for proc in list((getattr(pool, "_processes", None) or {}).values()):
            proc.terminate()
        raise
    pool.shutdown()
    return out
