"""Benchmark: the Fig. 13 and Fig. 15 studies (issue 18's target: under 10 s each).

Run:  python bench/bench_studies.py [--serial]

Each study (Quarta & Mengali 2016: 28 final radii x 2 models at a_c = 1 mm/s^2; 19 a_c x 2 models
for Earth-Mars) is timed through the sweep layer on a warm pool: a LocalCluster of one worker per
core, started and warmed up first (its start is timed apart and printed), reached through
``ESAIL_SCHEDULER`` as a user's own cluster would be. Then both studies in one sweep
(:func:`esail.transfer.study.transfer_studies`, as the report runs them), and each study with its
own cluster started inside the call (the plain ``workers=None`` call). The ratios printed at the
end are the warm pool's time against the own-cluster call's, and with ``--serial`` against the
same study in this process (``workers=1``): the baselines are timed in the same run.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from esail.constants import AU, DAY, MM_S2

R13 = np.linspace(0.3, 1.6, 28) * AU
AC15 = np.linspace(1.0, 0.1, 19) * MM_S2


def _warm(client) -> None:
    """Import the solver in every worker and solve one short transfer (loads the integrators)."""
    def warm() -> None:
        from esail.transfer import min_time_transfer

        min_time_transfer(AU, 1.524 * AU, 1.0 * MM_S2, "refined", effort="quick")
        min_time_transfer(AU, 1.524 * AU, 1.0 * MM_S2, "classical", effort="quick")

    client.run(warm)


TIMES: dict[tuple[str, str], float] = {}


def _row(how: str, label: str, seconds: float, st) -> None:
    TIMES[(how, label)] = seconds
    print(f"   {label:34s} {seconds:6.1f} s  {st.message}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--serial", action="store_true", help="also time each study in this process")
    args = ap.parse_args()
    from dask.distributed import Client, LocalCluster

    from esail.sweep import SCHEDULER_ENV
    from esail.transfer.study import transfer_studies, transfer_study

    print(f"load average at start: {os.getloadavg()[0]:.2f} ({os.cpu_count()} cores)")
    t = time.perf_counter()
    cluster = LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1, processes=True,
                           dashboard_address=":0", silence_logs=50)
    client = Client(cluster)
    t_start = time.perf_counter() - t
    t = time.perf_counter()
    _warm(client)
    print(f"cluster start {t_start:.1f} s, warm-up {time.perf_counter() - t:.1f} s (timed apart)")
    os.environ[SCHEDULER_ENV] = cluster.scheduler_address
    try:
        print("\n1. on the warm pool (target: under 10 s each)")
        t = time.perf_counter()
        st13 = transfer_study("r1", R13, a_c=1.0 * MM_S2, workers=None)
        _row("warm", "Fig. 13", time.perf_counter() - t, st13)
        t = time.perf_counter()
        st15 = transfer_study("a_c", AC15, r1=1.524 * AU, workers=None)
        _row("warm", "Fig. 15", time.perf_counter() - t, st15)
        t = time.perf_counter()
        both = transfer_studies([{"param": "r1", "values": R13, "a_c": 1.0 * MM_S2},
                                 {"param": "a_c", "values": AC15, "r1": 1.524 * AU}], workers=None)
        print(f"   both in one sweep (the report's call)  {time.perf_counter() - t:6.1f} s")
        same = all(np.array_equal(a.tof(m), b.tof(m), equal_nan=True)
                   for a, b in ((st13, both[0]), (st15, both[1])) for m in a.models)
        print(f"   the same flight times at every point, alone and together: {same}")
    finally:
        del os.environ[SCHEDULER_ENV]
        client.close()
        cluster.close()
    print("\n2. each with its own cluster started inside the call (workers=None)")
    for label, kw in (("Fig. 13", {"param": "r1", "values": R13, "a_c": 1.0 * MM_S2}),
                      ("Fig. 15", {"param": "a_c", "values": AC15, "r1": 1.524 * AU})):
        t = time.perf_counter()
        st = transfer_studies([kw], workers=None)[0]
        _row("own", label, time.perf_counter() - t, st)
    if args.serial:
        print("\n3. in this process (workers=1)")
        t = time.perf_counter()
        st = transfer_study("r1", R13, a_c=1.0 * MM_S2, workers=1)
        _row("serial", "Fig. 13", time.perf_counter() - t, st)
        t = time.perf_counter()
        st = transfer_study("a_c", AC15, r1=1.524 * AU, workers=1)
        _row("serial", "Fig. 15", time.perf_counter() - t, st)
    print("\nratios (the same run):")
    for label in ("Fig. 13", "Fig. 15"):
        warm = TIMES[("warm", label)]
        text = f"   {label}: warm pool / own cluster {warm / TIMES[('own', label)]:.2f}"
        if ("serial", label) in TIMES:
            text += f", warm pool / in-process {warm / TIMES[('serial', label)]:.2f}"
        print(text)
    print(f"\nEarth-Mars a_c = 0.1 mm/s^2: refined {st15.tof('refined')[-1] / DAY:.2f} days, classical "
          f"{st15.tof('classical')[-1] / DAY:.2f} days; load average at end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
