"""Where a sweep runs: an existing Dask cluster, or an embedded ``LocalCluster`` started and
closed here, so that no worker process outlives the sweep and a Ctrl-C ends it in one line.

* ``scheduler`` (or the ``ESAIL_SCHEDULER`` environment variable): a running Dask scheduler.
* Otherwise an embedded ``LocalCluster`` of worker processes (one thread each), whose IO loop
  and workers ignore SIGINT: the esail process, not each worker, stops the sweep. Its workers run
  without Dask's statistical profiler (:data:`WORKER_CONFIG`).
"""

from __future__ import annotations

import os
from typing import Any, Iterable

from ..errors import EsailError, InputError

__all__ = ["SCHEDULER_ENV", "CONNECT_TIMEOUT_S", "dask_setup", "without_sigint"]

SCHEDULER_ENV = "ESAIL_SCHEDULER"
WORKER_CONFIG = {"distributed": {"worker": {"profile": {"enabled": False}}}}
"""Dask configuration of the embedded cluster's workers. The statistical profiler (which feeds the
dashboard's profile page) samples the task thread's stack every 10 ms from the worker's event loop,
taking the GIL each time: measured on a 10-year Monte Carlo run (2 workers, 2 cores), it cost the
event loop ~0.3 ms of CPU a run and the task thread ~10-25 % more CPU a run (docs/propagation.md)."""
CONNECT_TIMEOUT_S = 5.0
_CLOSE_TIMEOUT_S = 10.0
_INTERRUPTED_CLOSE_TIMEOUT_S = 2.0


def _connect(scheduler: str | None, workers: int | None) -> tuple[Any, Any]:
    """A client of the scheduler at ``scheduler``, or of a new embedded cluster of ``workers``.

    Returns ``(client, own)``: ``own`` is the embedded cluster (None for an existing one), to be
    closed by :func:`_close_own`. A bad address raises InputError, a cluster that cannot start
    EsailError.
    """
    from dask.distributed import Client, LocalCluster

    if scheduler:
        try:
            return Client(scheduler, timeout=CONNECT_TIMEOUT_S), None
        except (OSError, TimeoutError) as exc:
            raise InputError(
                f"scheduler = {scheduler!r}: no Dask scheduler answered within {CONNECT_TIMEOUT_S:g} s ({type(exc).__name__})"
            ) from None
        except ValueError as exc:
            raise InputError(f"scheduler = {scheduler!r}: not a scheduler address ({exc})") from None
    n = workers or os.cpu_count() or 1
    runner = _loop_without_sigint()
    try:
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                               silence_logs=50, preload=[__name__],  # runs dask_setup in each worker
                               loop=runner.loop, config=_worker_config())
    except (RuntimeError, OSError, TimeoutError) as exc:  # e.g. a worker process killed while it started
        runner.stop(timeout=_INTERRUPTED_CLOSE_TIMEOUT_S)  # the cluster closed itself; its loop too
        raise EsailError(f"workers = {n}: the local Dask cluster could not start ({exc}); "
                         f"run again, or use --serial") from None
    except KeyboardInterrupt:  # Ctrl-C while the cluster starts: no handle to close it by
        _quiet_asyncio()  # the nannies' start, cut short, is reported by asyncio when collected
        _abandon(_unclosed_clusters(), runner)
        raise
    cluster._esail_runner = runner
    try:
        return Client(cluster), cluster
    except BaseException:
        _abandon([cluster], runner)
        raise


def _worker_config() -> dict:
    """This process's Dask configuration with :data:`WORKER_CONFIG` over it (a nanny replaces the
    top-level sections it is given: they must be whole)."""
    import dask

    return dask.config.merge(dask.config.config, WORKER_CONFIG)


def _loop_without_sigint() -> Any:
    """A started Dask IO loop whose thread, and every thread and process it starts, has SIGINT
    blocked.

    The loop thread starts the nannies' threads, and they spawn the worker processes, which
    inherit the blocked signal: a Ctrl-C at the terminal reaches the whole process group, and a
    worker still importing (before :func:`dask_setup` runs in it) would otherwise print a
    KeyboardInterrupt traceback. The loop is started from a helper thread that blocks SIGINT for
    itself, so the main thread never blocks it: a Ctrl-C is always delivered to the main thread,
    which raises KeyboardInterrupt at once, even while it waits on the loop.

    multiprocessing's resource tracker is started first, here: started lazily by the loop
    thread (for the nannies' queues), it would unblock SIGINT in that thread after spawning
    itself (``resource_tracker.ensure_running``), and the workers spawned later would take the
    Ctrl-C again.
    """
    import signal

    from distributed.utils import LoopRunner

    if hasattr(signal, "pthread_sigmask"):
        from multiprocessing import resource_tracker

        resource_tracker.ensure_running()
    runner = LoopRunner(asynchronous=False)
    without_sigint(runner.start, "esail-start-loop")    # the loop thread inherits the mask
    return runner


def without_sigint(fn: Any, name: str = "esail-without-sigint") -> None:
    """Call ``fn()`` in a helper thread that blocks SIGINT for itself, and wait for it; an
    exception of ``fn`` is raised again in the caller's thread. Threads and processes that ``fn``
    starts inherit the blocked signal, so a Ctrl-C at the terminal reaches the caller's (main)
    thread only, never blocked itself.

    Parameters
    ----------
    fn : callable
        Called without arguments.
    name : str
        The helper thread's name.
    """
    import signal
    import threading

    failed: list[BaseException] = []

    def run() -> None:
        try:
            if hasattr(signal, "pthread_sigmask"):
                signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
            fn()
        except BaseException as exc:  # handed to the caller's thread
            failed.append(exc)

    helper = threading.Thread(target=run, name=name, daemon=True)
    helper.start()
    helper.join()
    if failed:
        raise failed[0]


def _quiet_asyncio() -> None:
    """After a Ctrl-C: asyncio's reports of the Dask tasks cut short (never-retrieved
    exceptions, pending gathers) are not shown; the interrupted command says so in one line."""
    import logging

    logging.getLogger("asyncio").setLevel(logging.CRITICAL + 1)


def _unclosed_clusters() -> list[Any]:
    from distributed.deploy.spec import SpecCluster

    return [c for c in list(SpecCluster._instances) if c.status.name != "closed"]


def _close_own(client: Any, own: Any, interrupted: bool = False) -> None:
    """Close the embedded cluster and its IO loop.

    After a Ctrl-C (``interrupted``) the worker processes are killed first: their tasks' results
    are not wanted, and a worker deep in a point function would otherwise hold the graceful
    close for seconds. Otherwise the cluster is closed gracefully; if it does not close in time
    (a nanny stuck restarting a killed worker), its worker processes are ended so none outlives
    the sweep.
    """
    runner = getattr(own, "_esail_runner", None)
    limit = _INTERRUPTED_CLOSE_TIMEOUT_S if interrupted else _CLOSE_TIMEOUT_S
    try:
        if interrupted:
            _kill_workers(own)
        client.close(timeout=limit / 2)
        own.close(timeout=limit)
        if runner is not None:
            runner.stop(timeout=limit)
    except Exception:  # it did not close in time: its worker processes are ended instead
        _abandon([own], runner)
    except BaseException:  # a second Ctrl-C while closing
        _abandon([own], runner)
        raise


def _kill_workers(cluster: Any) -> None:
    """SIGKILL the worker processes of ``cluster``'s nannies, each nanny told first not to
    restart its worker (it closes instead)."""
    import signal

    for nanny in list(getattr(cluster, "workers", {}).values()):
        try:
            nanny.close_gracefully(reason="esail-interrupted")
            pid = nanny.pid
            if pid:
                os.kill(pid, signal.SIGKILL)
        except (AttributeError, OSError):  # not a nanny, or its process already gone
            continue


def _abandon(clusters: Iterable[Any], runner: Any = None) -> None:
    """End the worker processes of this process, forget ``clusters`` (so that Dask's own close
    at exit does not try them again and print a traceback) and stop the IO loop ``runner``."""
    import multiprocessing

    from distributed.deploy.spec import SpecCluster

    for proc in multiprocessing.active_children():
        proc.kill()
    for c in list(clusters):
        SpecCluster._instances.discard(c)
    if runner is not None:
        try:
            runner.stop(timeout=_INTERRUPTED_CLOSE_TIMEOUT_S)
        except Exception:
            pass


def dask_setup(worker: Any) -> None:
    """Dask preload hook, run in each worker process of the embedded cluster when it starts.

    The worker ignores SIGINT: a Ctrl-C at the terminal reaches the whole process group, and the
    esail process, not each worker, stops the sweep and closes the cluster (one line, no worker
    tracebacks). A worker started by hand (``dask worker``) keeps its own handling.

    Parameters
    ----------
    worker : distributed.Worker
        The worker being started (unused).
    """
    import signal

    try:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # not the main thread of the worker process: leave it
        pass

