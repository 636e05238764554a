"""Benchmark of real-date transfers (issue 17): the cold start, and the launch-window scan's growth.

Run:  python bench/bench_window.py [--dates 10 30 100] [--workers 2] [--cold 5]

1. Earth to Mars rendezvous at a_c = 1 mm/s^2 (refined) from a cold start on ``--cold`` departure
   dates spread over 2031-2033: wall time, work (integration steps x systems), residual
   evaluations (with or without the tangents) and the departure slip (days the sail waits with
   Earth when Mars is ahead of the free-phase arrival point) per solve; median and the spread.
   The process's first solve (imports, the integrators loaded from heyoka's cache) is timed apart,
   on a date outside the list, so every listed date is a cold start in a warm process. The floor
   beside it: one propagation of the converged extremal with its tangents (the cost of one
   Newton iteration), built in the same process, so the ratio says how many such propagations the
   cold start costs.
2. The window scan 2031-01-01..2033-01-01 for each ``--dates`` count on a LocalCluster of
   ``--workers`` processes (cluster start timed apart): seconds, seconds per date, dates
   converged, and the growth exponent between consecutive counts (1 = linear).
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np


def _cold_starts(n: int) -> None:
    from esail.bodies import parse_date
    from esail.constants import MM_S2
    from esail.transfer.spatial import shooting
    from esail.transfer.spatial.missions import body_transfer

    counter = {"n": 0}
    orig = shooting.SpatialProblem.evaluate

    def counted(self, z, jacobian=True):
        counter["n"] += 1
        return orig(self, z, jacobian)

    shooting.SpatialProblem.evaluate = counted
    start, end = parse_date("2031-01-01"), parse_date("2033-01-01")
    t = time.perf_counter()
    body_transfer("earth", "mars", "2030-06-01", 1.0 * MM_S2)
    print(f"the process's first solve (2030-06-01, not counted): {time.perf_counter() - t:.2f} s")
    rows = []
    for e in np.linspace(start, end, n):
        counter["n"] = 0
        t, cpu = time.perf_counter(), time.process_time()
        res = body_transfer("earth", "mars", float(e), 1.0 * MM_S2)
        rows.append((time.perf_counter() - t, res.transfer.work, counter["n"], res.success, res.tof_days, res,
                     time.process_time() - cpu))
    shooting.SpatialProblem.evaluate = orig
    print("cold start, Earth -> Mars rendezvous, 1 mm/s^2, refined")
    print(f"{'date':>22} {'ok':>3} {'days':>8} {'wait':>7} {'s':>7} {'cpu s':>7} {'work':>9} {'evals':>6}")
    for sec, work, evals, ok, days, res, cpu in rows:
        wait = res.transfer.wait / 86400.0
        print(f"{res.summary()['departure_date'][:19]:>22} {str(ok):>3} {days:8.2f} {wait:7.2f} {sec:7.2f} "
              f"{cpu:7.2f} {work:9.3g} {evals:6d}")
    secs, cpus = [r[0] for r in rows], [r[6] for r in rows]
    print(f"median {statistics.median(secs):.2f} s, min {min(secs):.2f} s, max {max(secs):.2f} s "
          f"(process CPU time: median {statistics.median(cpus):.2f} s, the wall time less the waits of a "
          f"loaded machine); {sum(r[3] for r in rows)} of {n} converged")
    ok = [r[5] for r in rows if r[3]]
    if ok:
        _floor(ok[0], statistics.median(secs))


def _floor(res, median_s: float) -> None:
    """One propagation of a converged extremal with its tangents (one Newton iteration's cost)."""
    from esail.constants import MM_S2
    from esail.scales import HELIO
    from esail.transfer.hamiltonian import thrust_scale_nd
    from esail.transfer.spatial.laws import spatial_law
    from esail.transfer.spatial.shooting import SpatialProblem
    from esail.transfer.spatial.boundary import TargetArrival
    from esail.transfer.spatial.rendezvous import HyperbolicDeparture
    from esail.bodies import BodyTrajectory

    law, a_c = spatial_law("refined", None, 1.0 * MM_S2)
    launch = res.departure_epoch + res.transfer.wait      # the extremal leaves then (after a slip)
    x0 = BodyTrajectory("earth", launch).state_si(0.0)
    prob = SpatialProblem(law, thrust_scale_nd(a_c, law.exponent, HELIO), HyperbolicDeparture(tuple(x0[:3]), tuple(x0[3:])),
                          TargetArrival(BodyTrajectory("mars", launch)))
    z = np.array(res.transfer.z)
    assert np.max(np.abs(prob.evaluate(z)[0])) < 1e-8      # the converged extremal's problem
    t = time.perf_counter()
    for _ in range(5):
        prob.evaluate(z)
    one = (time.perf_counter() - t) / 5
    print(f"floor: one residual with its exact Jacobian on the converged extremal {one * 1e3:.1f} ms; "
          f"the median cold start costs {median_s / one:.0f} of them")


def _windows(counts: list[int], workers: int) -> None:
    from dask.distributed import Client, LocalCluster

    from esail.constants import MM_S2
    from esail.transfer.spatial.window import launch_window

    t = time.perf_counter()
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True)
    client = Client(cluster)
    print(f"LocalCluster of {workers} workers started in {time.perf_counter() - t:.1f} s (not counted)")
    print(f"{'dates':>6} {'s':>8} {'s/date':>8} {'converged':>10} {'exponent':>9}")
    prev = None
    for n in counts:
        t = time.perf_counter()
        w = launch_window("earth", "mars", "2031-01-01", "2033-01-01", n, 1.0 * MM_S2, refine=False,
                          sweep={"client": client, "progress": False})
        sec = time.perf_counter() - t
        expo = "" if prev is None else f"{math.log(sec / prev[1]) / math.log(n / prev[0]):9.2f}"
        print(f"{n:6d} {sec:8.1f} {sec / n:8.2f} {int(np.sum(w.converged)):>6}/{n:<3} {expo}")
        prev = (n, sec)
    client.close()
    cluster.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dates", type=int, nargs="*", default=[10, 30, 100])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--cold", type=int, default=5)
    args = ap.parse_args()
    if args.cold:
        _cold_starts(args.cold)
    if args.dates:
        _windows(args.dates, args.workers)


if __name__ == "__main__":
    main()
