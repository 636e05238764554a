"""The 48-point grid of issue 18: every planar minimum-time transfer from a cold start.

Run:  python bench/bench_grid48.py [--workers 1] [--max-work 3e7] [--time-limit 600]
                                   [--models refined classical] [--r1-au 0.3 ...] [--a-c 0.1 ...]

From 1 au to r1 in {0.3, 0.4, 0.5, 0.7, 1.3, 1.6} au, a_c in {0.1, 0.2, 0.5, 1} mm/s^2, for the
refined and the classical (alpha_max = 30 deg) models: each point one ``min_time_transfer`` with
no guess (effort "normal", the solver's own work budget unless ``--max-work``), in a worker
process whose first call (it loads the compiled integrators) is timed apart. With
``--workers N`` the points are shared among N processes (the wall times then include the
competition for the cores).

Printed as a markdown table (model, r1, a_c, status, flight time, work units, seconds, how the
extremal was found), then the median and the largest time and the count of points under 10 s.
Targets (issue 18): every point under 10 s, the median under 0.5 s, on a quiet 2-core machine.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from esail.constants import AU, DAY, MM_S2
from esail.transfer import SearchSettings, min_time_transfer

R1_AU = (0.3, 0.4, 0.5, 0.7, 1.3, 1.6)
A_C_MM_S2 = (0.1, 0.2, 0.5, 1.0)
MODELS = ("refined", "classical")
TARGET_S = 10.0


def warm_up() -> float:
    """The worker's first call (it loads the compiled integrators) [s]."""
    t = time.perf_counter()
    min_time_transfer(AU, 1.524 * AU, 1.0 * MM_S2, "refined")
    return time.perf_counter() - t


def run_point(point: tuple[str, float, float], max_work: float, time_limit: float) -> dict:
    """One cold start: its status, flight time, work and wall time."""
    model, r1_au, a_c = point
    settings = SearchSettings(max_work=max_work, time_limit=time_limit)
    t = time.perf_counter()
    res = min_time_transfer(AU, r1_au * AU, a_c * MM_S2, model, settings=settings)
    sec = time.perf_counter() - t
    return {"model": model, "r1": r1_au, "a_c": a_c, "status": res.status.name, "success": res.success,
            "tof_days": res.tof / DAY if res.success else math.nan, "work": res.work, "seconds": sec,
            "method": res.method if res.success else res.message}


def _worker_init() -> None:
    warm_up()


def run_grid(points: list[tuple[str, float, float]], workers: int, max_work: float, time_limit: float) -> list[dict]:
    """Every point, in order, on ``workers`` processes (each warmed up first)."""
    if workers <= 1:
        print(f"first call of the process (loads the compiled integrators): {warm_up():.2f} s", flush=True)
        rows = []
        for p in points:
            rows.append(run_point(p, max_work, time_limit))
            _progress(rows[-1])
        return rows
    with ProcessPoolExecutor(workers, initializer=_worker_init) as ex:
        futures = [ex.submit(run_point, p, max_work, time_limit) for p in points]
        rows = []
        for f in futures:
            rows.append(f.result())
            _progress(rows[-1])
        return rows


def _progress(r: dict) -> None:
    print(f"  {r['model']:9s} r1 {r['r1']:4.2f} au a_c {r['a_c']:4.2f}: {r['status']:13s} {r['seconds']:8.2f} s",
          flush=True)


def print_table(rows: list[dict]) -> None:
    """The markdown table, the median and the largest time, the count under the target."""
    print("\n| model | r1 [au] | a_c [mm/s^2] | status | flight time [days] | work units | wall [s] | found by |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['model']} | {r['r1']:g} | {r['a_c']:g} | {r['status']} | {r['tof_days']:.2f} | "
              f"{r['work']:.3g} | {r['seconds']:.2f} | {r['method'][:80]} |")
    sec = np.array([r["seconds"] for r in rows])
    ok = sum(r["success"] for r in rows)
    worst = rows[int(np.argmax(sec))]
    print(f"\n{ok} of {len(rows)} converged; median {np.median(sec):.2f} s, largest {sec.max():.2f} s "
          f"({worst['model']}, r1 {worst['r1']:g} au, a_c {worst['a_c']:g} mm/s^2); "
          f"{int(np.sum(sec < TARGET_S))} of {len(rows)} under {TARGET_S:g} s; total {sec.sum():.1f} s")


def main(argv: list[str] | None = None) -> int:
    """Parse the options, run the grid, print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--max-work", type=float, default=SearchSettings().max_work,
                    help="work budget per point (integration steps)")
    ap.add_argument("--time-limit", type=float, default=600.0, help="wall-clock guard per point [s]")
    ap.add_argument("--models", nargs="+", choices=MODELS, default=list(MODELS))
    ap.add_argument("--r1-au", type=float, nargs="+", default=list(R1_AU))
    ap.add_argument("--a-c", type=float, nargs="+", default=list(A_C_MM_S2), help="a_c [mm/s^2]")
    args = ap.parse_args(argv)
    print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, Python "
          f"{platform.python_version()}, load average {os.getloadavg()[0]:.1f}, {args.workers} worker(s)")
    points = [(m, r1, a) for m in args.models for r1 in args.r1_au for a in args.a_c]
    rows = run_grid(points, args.workers, args.max_work, args.time_limit)
    print_table(rows)
    print(f"load average at the end {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
