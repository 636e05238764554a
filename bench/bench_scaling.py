"""How cost grows: the Monte Carlo time against the number of runs, the sweep overhead against the number of points.

Run:  python bench/bench_scaling.py [--max-runs 100000] [--max-points 100000] [--workers 2] [--out out/bench]

1. Monte Carlo (AEP Sec. IV-C: 10 years, 1-day legs, OMNI empirical pressure, k1 = 5, total cap):
   ``run_monte_carlo`` with 10^2 .. ``--max-runs`` runs, serially in this process (up to 10^3 runs)
   and on a LocalCluster of ``--workers`` processes (started once, its start timed apart, warmed by
   a small run). Printed per row: wall time, time per run, the time per run over that of the
   smallest cluster run (1.0 = linear) and the cluster's overhead, 1 - (the tasks' compute time
   on the workers, from Dask's task stream) / (workers x wall time).
2. Sweep overhead: a trivial point function over 10^2 .. ``--max-points`` points, serially and on
   the same cluster: time per point (the sweep layer's own cost, per point).

Each is printed as a table and saved as a log-log plot (``mc_scaling.png``, ``sweep_scaling.png``)
in ``--out`` (default ``out/bench``, not committed). Targets (issue 18): 10^5 runs under 60 s on a
2-worker LocalCluster, linear from 10^2 to 10^5, scheduling overhead under 5 %; a serial run at most
1.0 ms.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "sweep"))
import sweep_funcs as sf  # noqa: E402

from esail.equilibria import run_monte_carlo  # noqa: E402
from esail.sweep import grid, run_sweep  # noqa: E402


def decades(top: int) -> list[int]:
    """10^2, 10^3, ... up to ``top``."""
    out, n = [], 100
    while n <= top:
        out.append(n)
        n *= 10
    return out


def timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def on_cluster(client, fn) -> tuple[float, float]:
    """Wall time of ``fn()`` [s] and the tasks' compute time on the workers [s] (task stream)."""
    from dask.distributed import get_task_stream

    client.get_task_stream()            # the first task is missed without it (dask/distributed#9253)
    with get_task_stream(client=client) as stream:
        wall = timed(fn)
    compute = sum(ss["stop"] - ss["start"] for task in stream.data for ss in task["startstops"]
                  if ss["action"] == "compute")
    return wall, compute


def _process_cpu() -> float:
    """CPU time of this whole process [s] (all its threads; run in each worker by ``client.run``)."""
    import resource

    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def monte_carlo_rows(client, workers: int, max_runs: int, serial_max: int) -> list[dict]:
    """One row per number of runs: serial and cluster wall times [s], the workers' compute time [s]
    (task stream), the CPU time of the worker processes and of this process (client and scheduler)
    over the cluster run [s], and the serial run's CPU time [s]."""
    run_monte_carlo(runs=10, seed=99)                          # warm this process
    run_monte_carlo(runs=4 * workers, seed=98, client=client)  # warm the workers
    rows = []
    for n in decades(max_runs):
        cpu0 = time.process_time()
        serial = timed(lambda: run_monte_carlo(runs=n, seed=1)) if n <= serial_max else float("nan")
        serial_cpu = time.process_time() - cpu0 if n <= serial_max else float("nan")
        w0, c0 = client.run(_process_cpu), time.process_time()
        cluster, compute = on_cluster(client, lambda: run_monte_carlo(runs=n, seed=1, client=client))
        w1, c1 = client.run(_process_cpu), time.process_time()
        rows.append({"n": n, "serial": serial, "cluster": cluster, "compute": compute, "serial_cpu": serial_cpu,
                     "worker_cpu": sum(w1[k] - w0[k] for k in w0), "client_cpu": c1 - c0})
    base = rows[0]["cluster"] / rows[0]["n"]
    print(f"\n## Monte Carlo, 10 years, 1-day legs: time against runs ({workers}-worker LocalCluster)\n")
    print("| runs | serial [s] | per run, serial [ms] | cluster [s] | per run, cluster [ms] | "
          "per run / smallest run's | overhead: 1 - compute / (workers x wall) |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        overhead = 1.0 - r["compute"] / (workers * r["cluster"])
        s = f"{r['serial']:.3f} | {r['serial'] / r['n'] * 1e3:.3f}" if r["serial"] == r["serial"] else "- | -"
        print(f"| {r['n']} | {s} | {r['cluster']:.3f} | {r['cluster'] / r['n'] * 1e3:.3f} | "
              f"{r['cluster'] / r['n'] / base:.2f} | {overhead:.1%} |")
    print("\nWhere the cluster's time goes (CPU time, all threads of each process):\n")
    print("| runs | serial CPU per run [ms] | workers' CPU per run [ms] | workers' CPU / (workers x wall) | "
          "client + scheduler CPU [s] |")
    print("|---|---|---|---|---|")
    for r in rows:
        s = f"{r['serial_cpu'] / r['n'] * 1e3:.3f}" if r["serial_cpu"] == r["serial_cpu"] else "-"
        print(f"| {r['n']} | {s} | {r['worker_cpu'] / r['n'] * 1e3:.3f} | "
              f"{r['worker_cpu'] / (workers * r['cluster']):.1%} | {r['client_cpu']:.2f} |")
    per_serial = min(r["serial"] / r["n"] for r in rows if r["serial"] == r["serial"])
    print(f"\nserial cost per run (best row): {per_serial * 1e3:.3f} ms (target <= 1.0 ms); overhead: the part of "
          "the workers' time not spent in the tasks (scheduling, transfers, the client's table; target < 5 %)")
    return rows


def _run_loop(n: int, seed: int = 0) -> tuple[float, float]:
    """``n`` Monte Carlo runs in a plain loop (no sweep, no task) in the calling thread: its CPU and
    wall time per run [ms] (run in this process, in a plain subprocess and inside a Dask worker)."""
    from esail.equilibria.montecarlo import random_wind_run
    from esail.sweep import point_rng

    for i in range(10):
        random_wind_run(point_rng(seed + 1, i))          # warm
    t0, c0 = time.perf_counter(), time.thread_time()
    for i in range(n):
        random_wind_run(point_rng(seed, i))
    return (time.thread_time() - c0) / n * 1e3, (time.perf_counter() - t0) / n * 1e3


def _loop_in_process(args) -> tuple[float, float]:
    n, start = args
    start.wait()
    return _run_loop(n)


def controls(client, workers: int, n: int = 1000) -> None:
    """Why a run on a worker costs more CPU than a serial one: the same loop of runs (no sweep) in
    this process, in one plain process alone, in ``workers`` plain processes at once, and inside
    each Dask worker (``client.run``, the worker's own process), against the runs as tasks."""
    import multiprocessing as mp

    ctx = mp.get_context("spawn")
    rows = [("this process, alone", [_run_loop(n)])]
    for k in (1, workers):
        with ctx.Manager() as mgr:
            start = mgr.Event()
            with ctx.Pool(k) as pool:
                res = pool.map_async(_loop_in_process, [(n, start)] * k)
                time.sleep(3.0)                 # every process started and warm before they run
                start.set()
                rows.append((f"{k} plain process(es) at once", res.get()))
    rows.append((f"inside the {workers} Dask workers at once (client.run)", list(client.run(_run_loop, n).values())))
    print(f"\n## A run's CPU time by where it runs ({n} runs each, a plain loop; load average "
          f"{os.getloadavg()[0]:.1f})\n")
    print("| where | CPU per run [ms] | wall per run [ms] |")
    print("|---|---|---|")
    for label, r in rows:
        print(f"| {label} | {', '.join(f'{c:.3f}' for c, _ in r)} | {', '.join(f'{w:.3f}' for _, w in r)} |")


def sweep_rows(client, max_points: int) -> list[dict]:
    """One row per number of points of a trivial sweep: serial and cluster wall times [s]."""
    rows = []
    for n in decades(max_points):
        d = grid(x=np.arange(float(n)))
        serial = timed(lambda: run_sweep(sf.trivial, d, workers=1, progress=False))
        cluster = timed(lambda: run_sweep(sf.trivial, d, client=client, progress=False))
        rows.append({"n": n, "serial": serial, "cluster": cluster})
    print("\n## Sweep overhead: a trivial point function, time against points\n")
    print("| points | serial [s] | per point, serial [us] | cluster [s] | per point, cluster [us] |")
    print("|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['n']} | {r['serial']:.3f} | {r['serial'] / r['n'] * 1e6:.1f} | {r['cluster']:.3f} | "
              f"{r['cluster'] / r['n'] * 1e6:.1f} |")
    return rows


def plot(rows: list[dict], path: Path, title: str, xlabel: str) -> None:
    """Log-log plot of the serial and cluster times with the linear law through the last point."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(5.5, 4.0))
    ax = fig.add_subplot()
    n = np.array([r["n"] for r in rows], dtype=float)
    for key, label in (("serial", "serial"), ("cluster", "LocalCluster")):
        t = np.array([r[key] for r in rows], dtype=float)
        ok = np.isfinite(t)
        if ok.any():
            ax.loglog(n[ok], t[ok], "o-", label=label)
    t_last = rows[-1]["cluster"]
    ax.loglog(n, t_last * n / n[-1], "k--", lw=0.8, label="linear")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("wall time [s]")
    ax.set_title(title)
    ax.grid(True, which="both", lw=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max-runs", type=int, default=100_000)
    ap.add_argument("--serial-max", type=int, default=1000, help="largest Monte Carlo also run serially")
    ap.add_argument("--max-points", type=int, default=100_000)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="out/bench")
    ap.add_argument("--controls", type=int, default=0, metavar="N",
                    help="also time N runs in a plain loop here, in plain processes and inside the workers")
    args = ap.parse_args(argv)
    from dask.distributed import Client, LocalCluster

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print(f"# bench_scaling, {datetime.date.today()}, {platform.machine()} ({os.cpu_count()} CPUs), "
          f"Python {sys.version.split()[0]}, numpy {np.__version__}")
    t0 = time.perf_counter()
    from esail.sweep.cluster import _worker_config

    cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                           silence_logs=50, config=_worker_config())   # the workers esail's own cluster starts
    client = Client(cluster)
    print(f"\ncluster start: {time.perf_counter() - t0:.2f} s (not in the timings below); load average "
          f"{os.getloadavg()[0]:.2f}")
    try:
        if args.controls:
            controls(client, args.workers, args.controls)
        mc = monte_carlo_rows(client, args.workers, args.max_runs, args.serial_max)
        print(f"\nload average after the Monte Carlo rows: {os.getloadavg()[0]:.2f}")
        plot(mc, out / "mc_scaling.png", "Monte Carlo: 10-year runs, 1-day legs", "runs")
        sw = sweep_rows(client, args.max_points)
        plot(sw, out / "sweep_scaling.png", "Sweep overhead: trivial point function", "points")
    finally:
        client.close()
        cluster.close()
    print(f"\nplots: {out / 'mc_scaling.png'}, {out / 'sweep_scaling.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
