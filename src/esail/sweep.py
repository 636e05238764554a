"""Parameter sweeps and Monte Carlo on Dask: local by default, a cluster when the user has one.

A sweep runs one point function over a :class:`Design` (a cartesian grid, a list of points, or
N Monte Carlo samples) and returns one table with a row per point: the swept parameters, every
output, and ``success``, ``status``, ``message``.

* Where it runs: in-process when ``workers=1`` (for debugging; identical numbers), on an embedded
  ``LocalCluster`` (processes, one per core) by default, or on an existing Dask cluster when a
  scheduler address is given (``scheduler=`` or the ``ESAIL_SCHEDULER`` environment variable).
* Randomness: point ``i`` of a sweep with seed ``s`` draws from
  ``Generator(PCG64(SeedSequence(s, spawn_key=(i,))))`` -- the i-th child of ``SeedSequence(s)`` --
  so its numbers do not depend on workers, scheduling order or restarts.
* Nothing lost: a point that raises or does not converge is a row with its status and message;
  finished tasks are written to ``out/parts/`` as they complete and a re-run into the same
  directory computes only the missing points; a task lost with a killed worker is re-run by
  Dask (each task carries its own slice of the design, so no worker holds data others need),
  then submitted again up to three times, and only then are its points recorded as failed
  (status ``STATUS_WORKER_LOST``; such rows are not saved in the parts, so a re-run computes
  them). A damaged part file is deleted, recomputed and named in the result's message.
* Chains: points that form a continuation chain run in order in one task, each receiving the
  previous point's ``carry`` as ``guess``; chains run in parallel.
* Batching: short points are grouped into tasks so per-task overhead stays small.

The point function is called as ``fn(**params, **fixed)`` plus ``rng=`` and/or ``guess=`` when
its signature names them; it returns a mapping of outputs or a :class:`PointResult`. It must be
importable by the workers (a module-level function of an installed module).
"""

from __future__ import annotations

import hashlib
import inspect
import itertools
import json
import math
import os
import time
import traceback
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

import numpy as np

from . import __version__
from .errors import EsailError, InputError, check_range

__all__ = [
    "PointResult", "Design", "grid", "point_list", "monte_carlo", "SweepResult", "run_sweep",
    "STATUS_OK", "STATUS_FAILED", "STATUS_EXCEPTION", "STATUS_WORKER_LOST", "SCHEDULER_ENV",
]

STATUS_OK = 0
STATUS_FAILED = 1          # the point function reported failure (e.g. no convergence)
STATUS_EXCEPTION = 2       # the point function raised
STATUS_WORKER_LOST = 3     # the task could not be completed by any worker
SCHEDULER_ENV = "ESAIL_SCHEDULER"
CONNECT_TIMEOUT_S = 5.0
_PROGRESS_AFTER_S = 2.0


@dataclass(frozen=True)
class PointResult:
    """What a point function may return: outputs, whether it worked, and a chain carry."""

    outputs: Mapping[str, Any] = field(default_factory=dict)
    success: bool = True
    status: int = STATUS_OK
    message: str = ""
    carry: Any = None


@dataclass(frozen=True)
class Design:
    """The points of a sweep: a column per swept parameter (SI), optional chains and sampler."""

    params: Mapping[str, np.ndarray]
    n: int
    chains: tuple[tuple[int, ...], ...] | None = None
    sampler: Callable[[np.random.Generator], Mapping[str, float]] | None = None
    seed: int | None = None
    labels: tuple[str, ...] = ()   # columns recorded in the table but not passed to the function

    def point(self, i: int) -> dict[str, Any]:
        return {k: _py(v[i]) for k, v in self.params.items()}


def _py(x: Any) -> Any:
    return x.item() if isinstance(x, np.generic) else x


def _values(name: str, values: Any) -> np.ndarray:
    arr = np.atleast_1d(np.asarray(values))
    if arr.ndim != 1:
        raise InputError(f"{name}: the values of a swept parameter must be a 1-D list; got shape {arr.shape}")
    if arr.size == 0:
        raise InputError(f"{name} = []: empty range; a swept parameter needs at least one value")
    if arr.dtype.kind in "fc" and not np.all(np.isfinite(arr)):
        raise InputError(f"{name}: values must be finite (not NaN or infinity)")
    return arr


def grid(chain: str | None = None, seed: int | None = None, **axes: Any) -> Design:
    """Cartesian product of ``axes`` (name -> values); the first axis varies slowest.

    ``chain=name`` makes the points that differ only in that axis a continuation chain, run in
    the order the axis lists its values.
    """
    if not axes:
        raise InputError("grid: at least one swept parameter is needed")
    names = list(axes)
    vals = [_values(n, axes[n]) for n in names]
    shape = tuple(v.size for v in vals)
    idx = np.indices(shape).reshape(len(shape), -1)
    params = {n: v[i] for n, v, i in zip(names, vals, idx)}
    n = int(np.prod(shape))
    chains = None
    if chain is not None:
        if chain not in axes:
            raise InputError(f"chain = {chain!r}: not a swept parameter; valid names are {', '.join(names)}")
        k = names.index(chain)
        flat = np.arange(n).reshape(shape)
        chains = tuple(tuple(int(i) for i in np.moveaxis(flat, k, -1).reshape(-1, shape[k])[j])
                       for j in range(n // shape[k]))
    return Design(params, n, chains, None, _seed(seed))


def point_list(rows: Sequence[Mapping[str, Any]], chains: Sequence[Sequence[int]] | None = None,
               seed: int | None = None) -> Design:
    """An explicit list of points (dicts with the same keys); optional chains of row indices."""
    if len(rows) == 0:
        raise InputError("points = []: a sweep needs at least one point")
    keys = list(rows[0])
    for i, r in enumerate(rows):
        if list(r) != keys:
            raise InputError(f"points[{i}]: keys {sorted(r)} differ from those of points[0] {sorted(keys)}")
    params = {k: _values(k, [r[k] for r in rows]) for k in keys}
    ch = None
    if chains is not None:
        ch = tuple(tuple(int(i) for i in c) for c in chains)
        flat = sorted(i for c in ch for i in c)
        if flat != list(range(len(rows))):
            raise InputError("chains: every point index must appear in exactly one chain")
    return Design(params, len(rows), ch, None, _seed(seed))


def monte_carlo(samples: int, sampler: Callable[[np.random.Generator], Mapping[str, float]] | None = None,
                seed: int = 0) -> Design:
    """``samples`` Monte Carlo points; point i's parameters are ``sampler(rng_i)`` (recorded in the
    table) and the point function receives the same ``rng_i`` for any further draws."""
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)):
        raise InputError(f"samples = {samples!r}: must be a whole number >= 1")
    if samples < 1:
        raise InputError(f"samples = {samples}: must be >= 1")
    return Design({}, int(samples), None, sampler, _seed(seed))


def _seed(seed: Any) -> int | None:
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(f"seed = {seed!r}: must be a whole number >= 0")
    return int(seed)


def point_rng(seed: int, i: int) -> np.random.Generator:
    """The generator of point ``i``: the i-th child of ``SeedSequence(seed)``."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(i,))))


# --- running one task (on a worker or in-process) ----------------------------------------
def _point_params(design: Design, i: int, row: int | None = None) -> tuple[dict[str, Any], np.random.Generator]:
    """Point i's parameters (swept and sampled) and its generator, after the sampler's draws.

    ``row`` is where point i's swept values sit in ``design.params`` (default i; a task's own
    slice of the design holds them at 0, 1, ...)."""
    params = design.point(i if row is None else row)
    rng = point_rng(design.seed if design.seed is not None else 0, i)
    if design.sampler is not None:
        params.update({k: _py(v) for k, v in dict(design.sampler(rng)).items()})
    return params, rng


def _call(fn: Callable[..., Any], kw: Mapping[str, Any], rng: Any, guess: Any, wants: tuple[bool, bool]) -> PointResult:
    extra = {}
    if wants[0]:
        extra["rng"] = rng
    if wants[1]:
        extra["guess"] = guess
    try:
        out = fn(**kw, **extra)
    except Exception as exc:
        msg = f"{type(exc).__name__}: {exc}".replace("\n", " ")
        return PointResult({}, False, STATUS_EXCEPTION, msg)
    if isinstance(out, PointResult):
        return out
    if not isinstance(out, Mapping):
        return PointResult({}, False, STATUS_EXCEPTION,
                           f"TypeError: the point function returned {type(out).__name__}, not a mapping or PointResult")
    return PointResult(dict(out))


def _task_design(design: Design, ids: Sequence[int]) -> Design:
    """The part of ``design`` that points ``ids`` need: their swept values only, in that order.

    A task carries it by value, so it depends on no data held by a worker that may be killed."""
    sel = np.asarray(ids, dtype=np.int64)
    return Design({k: v[sel] for k, v in design.params.items()}, len(ids), None, design.sampler, design.seed,
                  design.labels)


def _run_task(fn: Callable[..., Any], design: Design, fixed: Mapping[str, Any], ids: Sequence[int],
              chained: bool, sliced: bool = False) -> list[dict[str, Any]]:
    """Run points ``ids`` (in order; a chain when ``chained``); return one record per point.

    ``sliced``: ``design`` is :func:`_task_design` of ``ids`` (row j holds point ``ids[j]``)."""
    sig = inspect.signature(fn).parameters
    wants = ("rng" in sig, "guess" in sig)
    rows = []
    carry = None
    for j, i in enumerate(ids):
        params, rng = _point_params(design, i, j if sliced else None)
        kw = {k: v for k, v in params.items() if k not in design.labels}
        res = _call(fn, {**kw, **fixed}, rng, carry, wants)
        if chained and res.success:
            carry = res.carry
        row = {"point_id": int(i), **params}
        for k, v in res.outputs.items():
            if k in row or k in ("success", "status", "message"):
                k = f"out_{k}"
            row[k] = _py(v)
        row.update(success=bool(res.success), status=int(res.status), message=str(res.message))
        rows.append(row)
    return rows


# --- results ------------------------------------------------------------------------------
@dataclass
class SweepResult:
    """One row per point (``table``, a pandas DataFrame indexed by ``point_id``)."""

    table: Any
    success: bool
    status: int
    message: str
    n_points: int
    n_failed: int
    n_resumed: int
    out: Path | None = None
    metadata: dict[str, Any] = field(default_factory=dict)
    damaged_parts: tuple[str, ...] = ()   # part files found unreadable, deleted and recomputed


def _fingerprint(fn: Callable[..., Any], design: Design, fixed: Mapping[str, Any]) -> str:
    h = hashlib.sha256()
    h.update(f"{fn.__module__}.{fn.__qualname__}|{__version__}|{design.n}|{design.seed}".encode())
    if design.sampler is not None:
        h.update(f"{design.sampler.__module__}.{getattr(design.sampler, '__qualname__', repr(design.sampler))}".encode())
    for k in sorted(design.params):
        h.update(k.encode())
        h.update(np.ascontiguousarray(design.params[k]).tobytes())
    h.update(repr((design.chains, design.labels)).encode())
    h.update(json.dumps(fixed, sort_keys=True, default=repr).encode())
    return h.hexdigest()


def _tasks(design: Design, todo: set[int], batch_size: int) -> list[tuple[tuple[int, ...], bool]]:
    if design.chains is not None:
        return [(c, True) for c in design.chains if c[0] in todo]
    ids = sorted(todo)
    return [(tuple(ids[j:j + batch_size]), False) for j in range(0, len(ids), batch_size)]


class _Parts:
    """The incremental store: one Parquet file per finished task under ``out/parts``.

    A part that cannot be read back (truncated, garbage, rows that are not this sweep's points)
    is deleted, its points are recomputed, and its name is kept in ``damaged`` for the summary.
    """

    def __init__(self, out: Path | None, fingerprint: str, meta: dict[str, Any], n: int) -> None:
        self.out = out
        self.rows: list[dict[str, Any]] = []
        self.done: set[int] = set()
        self.damaged: list[str] = []
        if out is None:
            return
        self.dir = out / "parts"
        try:
            out.mkdir(parents=True, exist_ok=True)
            self.dir.mkdir(exist_ok=True)
        except FileExistsError:
            raise InputError(f"out = {str(out)!r}: exists and is not a directory") from None
        except OSError as exc:
            raise InputError(f"out = {str(out)!r}: cannot create the sweep directory ({exc.strerror})") from None
        self._check_manifest(out / "sweep.json", fingerprint, meta)
        for tmp in self.dir.glob(".part-*.tmp"):  # a write cut short by an interruption
            tmp.unlink(missing_ok=True)
        for part in sorted(self.dir.glob("part-*.parquet")):
            recs = _read_part(part, n)
            if recs is None:
                self.damaged.append(part.name)
                part.unlink(missing_ok=True)
                continue
            new = [r for r in recs if r["point_id"] not in self.done]
            self.rows.extend(new)
            self.done.update(r["point_id"] for r in new)

    def _check_manifest(self, manifest: Path, fingerprint: str, meta: dict[str, Any]) -> None:
        from .io import atomic_write

        if manifest.exists():
            try:
                old = json.loads(manifest.read_text())
            except (ValueError, UnicodeDecodeError):
                raise InputError(f"out = {str(self.out)!r}: its sweep.json is damaged, so its parts cannot be "
                                 f"trusted; choose another --out or delete it") from None
            if not isinstance(old, dict) or old.get("fingerprint") != fingerprint:
                raise InputError(
                    f"out = {str(self.out)!r}: holds a different sweep (other function, points, seed or esail "
                    f"version); choose another --out or delete it"
                )
        else:
            text = json.dumps({**meta, "fingerprint": fingerprint}, indent=2, default=repr)
            atomic_write(manifest, lambda tmp: tmp.write_text(text))

    def add(self, rows: list[dict[str, Any]], save: bool = True) -> None:
        """Record finished rows; ``save=False`` keeps them out of the parts (recomputed on resume)."""
        rows = [r for r in rows if r["point_id"] not in self.done]
        if not rows:
            return
        if self.out is not None and save:
            import pandas as pd

            from .io import atomic_write

            name = f"part-{rows[0]['point_id']:09d}-{uuid.uuid4().hex[:8]}.parquet"
            frame = pd.DataFrame(rows)
            atomic_write(self.dir / name, lambda tmp: frame.to_parquet(tmp, index=False))
        self.rows.extend(rows)
        self.done.update(r["point_id"] for r in rows)


def _read_part(part: Path, n: int) -> list[dict[str, Any]] | None:
    """The rows of one part file, or None when it is damaged."""
    import pandas as pd

    try:
        df = pd.read_parquet(part)
        ids = df["point_id"]
        ok = (ids.dtype.kind in "iu" and len(df) > 0 and {"success", "status", "message"} <= set(df.columns)
              and bool(((ids >= 0) & (ids < n)).all()) and ids.is_unique)
    except Exception:  # truncated or garbage: anything the Parquet reader refuses
        return None
    if not ok:
        return None
    recs = df.to_dict("records")
    for r in recs:
        r["point_id"] = int(r["point_id"])
    return recs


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


def _connect(scheduler: str | None, workers: int | None) -> tuple[Any, Any]:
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
                               loop=runner.loop)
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


_CLOSE_TIMEOUT_S = 10.0
_INTERRUPTED_CLOSE_TIMEOUT_S = 2.0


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
    import threading

    from distributed.utils import LoopRunner

    if hasattr(signal, "pthread_sigmask"):
        from multiprocessing import resource_tracker

        resource_tracker.ensure_running()
    runner = LoopRunner(asynchronous=False)
    failed: list[BaseException] = []

    def start() -> None:
        try:
            if hasattr(signal, "pthread_sigmask"):
                signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
            runner.start()  # the loop thread inherits this thread's signal mask
        except BaseException as exc:  # handed to the main thread
            failed.append(exc)

    helper = threading.Thread(target=start, name="esail-start-loop", daemon=True)
    helper.start()
    helper.join()
    if failed:
        raise failed[0]
    return runner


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
    """Run ``fn`` over ``design``; see the module docstring.

    ``workers=1`` runs in-process; ``workers=N`` (or ``None``: one per core) an embedded
    LocalCluster; ``scheduler`` (default ``$ESAIL_SCHEDULER``) an existing cluster; ``client`` an
    existing ``dask.distributed.Client``. ``out`` makes the sweep incremental and resumable and
    receives ``table.parquet`` (with the metadata) at the end.
    """
    import pandas as pd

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
    scheduler = scheduler or os.environ.get(SCHEDULER_ENV) or None
    serial = client is None and scheduler is None and workers == 1
    meta = {"esail_version": __version__, "function": f"{fn.__module__}.{fn.__qualname__}",
            "n_points": design.n, "seed": design.seed, "fixed": fixed, **(metadata or {})}
    out_path = Path(out).expanduser() if out is not None else None
    own = None
    interrupted = False
    if not serial and client is None:
        client, own = _connect(scheduler, workers)  # before anything is written: a bad address writes nothing
    bar = None
    try:
        parts = _Parts(out_path, _fingerprint(fn, design, fixed), meta, design.n)
        n_resumed = len(parts.done)
        todo = set(range(design.n)) - parts.done
        n_exec = 1 if serial else max(1, len(client.scheduler_info().get("workers", {})) or (workers or 1))
        if batch_size is None:
            batch_size = max(1, min(5000, math.ceil(len(todo) / (16 * n_exec)))) if todo else 1
        tasks = _tasks(design, todo, batch_size)
        bar = _Progress(design.n, n_resumed, progress)
        if not tasks:
            pass
        elif serial:
            for ids, chained in tasks:
                rows = _run_task(fn, design, fixed, ids, chained)
                parts.add(rows)
                bar.update(rows)
        else:
            _run_distributed(client, fn, design, fixed, tasks, parts, bar, own, workers)
    except KeyboardInterrupt:
        _quiet_asyncio()  # the pending gathers of a closed client are reported when collected
        interrupted = True
        raise
    finally:
        if bar is not None:
            bar.close()
        if own is not None:
            _close_own(client, own, interrupted)

    table = pd.DataFrame(parts.rows)
    if len(table):
        flags = ["success", "status", "message"]
        table = table[[c for c in table.columns if c not in flags] + flags]
        table = table.sort_values("point_id").set_index("point_id")
    n_failed = int((~table["success"].astype(bool)).sum()) if len(table) else 0
    if len(table) != design.n:  # cannot happen unless the store was tampered with
        raise EsailError(f"sweep table has {len(table)} rows for {design.n} points")
    if out_path is not None:
        _write_table(table, out_path / "table.parquet", {**meta, "n_failed": n_failed})
    msg = f"{design.n} points, {n_failed} failed" + (f", {n_resumed} resumed from {out_path}" if n_resumed else "")
    msg += _damaged_note(parts.damaged)
    return SweepResult(table, True, STATUS_OK, msg, design.n, n_failed, n_resumed, out_path, meta,
                       tuple(parts.damaged))


def _damaged_note(names: Sequence[str], shown: int = 3) -> str:
    if not names:
        return ""
    listed = ", ".join(names[:shown]) + (f" and {len(names) - shown} more" if len(names) > shown else "")
    return f", {len(names)} damaged part file{'s' if len(names) > 1 else ''} recomputed ({listed})"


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
                     own: Any = None, workers: int | None = None) -> None:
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
        rows = [{"point_id": int(i), **_point_params(design, i)[0], "success": False, "status": STATUS_WORKER_LOST,
                 "message": f"task lost: {msg}"} for i in ids]
        parts.add(rows, save=False)  # in the table, not in the parts: a re-run computes them again
    else:
        parts.add(rows)
    bar.update(rows)
    f.release()


def _write_table(table: Any, path: Path, meta: Mapping[str, Any]) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq

    t = pa.Table.from_pandas(table.reset_index())
    md = dict(t.schema.metadata or {})
    md[b"esail"] = json.dumps(meta, default=repr).encode()
    t = t.replace_schema_metadata(md)
    from .io import atomic_write

    atomic_write(path, lambda tmp: pq.write_table(t, tmp))


def read_table(path: str | os.PathLike[str]) -> tuple[Any, dict[str, Any]]:
    """Read a sweep's ``table.parquet``: the DataFrame and the esail metadata."""
    import pyarrow.parquet as pq

    t = pq.read_table(path)
    meta = json.loads((t.schema.metadata or {}).get(b"esail", b"{}"))
    return t.to_pandas().set_index("point_id"), meta
