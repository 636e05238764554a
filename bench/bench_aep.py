"""Benchmark of the equilibria analysis (AEP paper): ratios measured in the same run.

Run:  python bench/bench_aep.py [--repeat N] [--quick] [--workers W]

1. 50-year P-controlled propagation (Niccolai et al., Fig. 4: rho_sun0 = 0.980521, k1 = 5, the
   insertion error of Eq. 28) at rtol = atol = 1e-12, maximum distance from the AEP included:
     baseline: scipy solve_ivp(DOP853) with a plain Python right-hand side (math module), dense
               output sampled every 10 days and refined by the same Hermite step as esail;
     esail:    esail.equilibria.simulate (heyoka through esail.core.propagate), 10-day and 1-day samples.
   Goal: >= 100 x faster, the same maximum distance to 1 km, under 1 ms.
2. Monte Carlo, 10 years, 1-day legs, OMNI empirical pressure, V0 = 25 kV, V_max = 80 kV, total cap:
     baseline: one run restarting solve_ivp(DOP853) with a Python right-hand side on every leg;
     esail:    run_monte_carlo (through esail.sweep), 100 runs serial, 10^3 serial, 10^4 on a local
               Dask cluster (startup timed apart).
   Goals: 100 runs < 1 s, 10^4 runs < 60 s on 2 cores, linear in runs, >= 300 x per run.
"""

from __future__ import annotations

import argparse
import datetime
import math
import os
import platform
import statistics
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

from esail.constants import AU, DAY, KM, KV, NPA, YEAR
from esail.equilibria import Feedback, VoltageLaw, aep_at_distance, run_monte_carlo, simulate, synodic_scales
from esail.equilibria.closed_loop import hermite_max
from esail.equilibria.montecarlo import random_wind_run
from esail.solarwind import omni_model
from esail.sweep import point_rng

AEP = aep_at_distance(0.980521)
MU, B0, X0 = AEP.mass_ratio, AEP.beta0, AEP.x0
SC = synodic_scales(MU)
RTOL = 1e-12


def plain_rhs(k1: float, k2: float, q: float = 1.0, s_cap: float = 1e6):
    """The controlled planar circular problem in plain Python (math), for solve_ivp."""
    sqrt = math.sqrt

    def f(t, y):
        x, yy, vx, vy = y
        xs, xe = x + MU, x - 1.0 + MU
        rs2 = xs * xs + yy * yy
        re2 = xe * xe + yy * yy
        rs, re = sqrt(rs2), sqrt(re2)
        b = B0 * q - k1 * (x - X0) - k2 * vx
        b = min(max(b, 0.0), B0 * s_cap)
        gs = (b * rs - 1.0) * (1.0 - MU) / (rs2 * rs)
        ge = MU / (re2 * re)
        return [vx, vy, 2.0 * vy + x + gs * xs - ge * xe, -2.0 * vx + yy + gs * yy - ge * yy]

    return f


def y0() -> list[float]:
    return [X0 + 1000 * KM / AU, 1000 * KM / AU, 1.0 / SC.velocity, 1.0 / SC.velocity]


def max_distance(t: np.ndarray, y: np.ndarray) -> float:
    """Largest distance [m] from samples (t, y) with the Hermite refinement esail uses."""
    dx, dy = y[:, 0] - X0, y[:, 1]
    return math.sqrt(hermite_max(t, dx * dx + dy * dy, 2 * (dx * y[:, 2] + dy * y[:, 3]))[0]) * AU


def timed(fn, repeat: int):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), statistics.median(times), out


def part1(repeat: int) -> None:
    t1 = 50 * YEAR / SC.time
    ts = np.linspace(0.0, t1, int(50 * 365.25 / 10) + 1)

    def baseline():
        sol = solve_ivp(plain_rhs(5.0, 0.0), (0.0, t1), y0(), method="DOP853", rtol=RTOL, atol=RTOL,
                        dense_output=True)
        return max_distance(ts, sol.sol(ts).T), len(sol.t) - 1

    b_best, b_med, (b_d, b_steps) = timed(baseline, max(1, repeat // 5))
    simulate(AEP, Feedback(5.0), 50 * YEAR)                         # warm: compile or load the integrator
    e10 = timed(lambda: simulate(AEP, Feedback(5.0), 50 * YEAR, sample_interval=10 * DAY), repeat)
    e1 = timed(lambda: simulate(AEP, Feedback(5.0), 50 * YEAR), repeat)
    print("\n## 1. 50-year P-controlled propagation, rtol = atol = 1e-12, max distance included\n")
    print("| run | best [ms] | median [ms] | speed-up vs baseline | steps | max distance [km] |")
    print("|---|---|---|---|---|---|")
    print(f"| scipy solve_ivp DOP853, plain Python RHS, dense output (**baseline**) | {b_best * 1e3:.2f} | "
          f"{b_med * 1e3:.2f} | 1.0 | {b_steps} | {b_d / KM:.3f} |")
    for label, (best, med, r) in (("esail simulate, 10-day samples", e10), ("esail simulate, 1-day samples", e1)):
        print(f"| {label} | {best * 1e3:.3f} | {med * 1e3:.3f} | {b_best / best:.0f} | {r.n_steps} | "
              f"{r.max_distance / KM:.3f} |")
    d_err = abs(e10[2].max_distance - b_d) / KM
    print(f"\nmax distance, esail (10-day) minus baseline: {d_err * 1e3:.1f} m (goal: < 1 km); "
          f"speed-up {b_best / e10[0]:.0f}x (goal >= 100x); esail {e10[0] * 1e3:.3f} ms (aim < 1 ms)")


def baseline_run(pressures: np.ndarray, law: VoltageLaw) -> tuple[float, int]:
    """One random-wind run restarting solve_ivp on every leg (cap on the total voltage)."""
    y = y0()
    leg = DAY / SC.time
    ratio = law.cap_ratio(pressures)
    ts, ys = [0.0], [list(y)]
    steps = 0
    for k, s in enumerate(ratio):
        sol = solve_ivp(plain_rhs(5.0, 0.0, 1.0, float(s)), (k * leg, (k + 1) * leg), y, method="DOP853",
                        rtol=RTOL, atol=RTOL)
        y = list(sol.y[:, -1])
        steps += len(sol.t) - 1
        ts.append((k + 1) * leg)
        ys.append(y)
    return max_distance(np.array(ts), np.array(ys)), steps


def part2(repeat: int, quick: bool, workers: int) -> None:
    from dask.distributed import Client, LocalCluster

    law = VoltageLaw(25 * KV, 80 * KV, 2 * NPA, "total")
    model = omni_model()
    n_legs = int(math.ceil(10 * YEAR / DAY))
    n_base = 2 if quick else 3
    base, b_times = [], []
    for i in range(n_base):           # best of n_base runs (each its own pressures), as esail's best of repeats
        t0 = time.perf_counter()
        base.append(baseline_run(model.draw(point_rng(0, i), n_legs), law))
        b_times.append(time.perf_counter() - t0)
    b_per_run = min(b_times)
    esail_same = [random_wind_run(point_rng(0, i), pressure_model=model, sample_interval=DAY) for i in range(n_base)]
    run_monte_carlo(runs=10, seed=99)                               # warm
    r100 = timed(lambda: run_monte_carlo(runs=100, seed=1), repeat)
    t0 = time.perf_counter()
    r1k = run_monte_carlo(runs=1000, seed=2)
    t1k = time.perf_counter() - t0
    print("\n## 2. Monte Carlo, 10 years, 1-day legs (3653 legs), OMNI days, total cap\n")
    print("| run | wall [s] | per run [ms] | speed-up per run vs baseline |")
    print("|---|---|---|---|")
    print(f"| scipy solve_ivp DOP853 restarted every leg, Python RHS (**baseline**, best of {n_base} runs; "
          f"slowest {max(b_times) * 1e3:.0f} ms) | {sum(b_times):.2f} | {b_per_run * 1e3:.1f} | 1 |")
    print(f"| esail run_monte_carlo, 100 runs, serial (best of {repeat}) | {r100[0]:.3f} | {r100[0] * 10:.2f} | "
          f"{b_per_run / (r100[0] / 100):.0f} |")
    print(f"| esail run_monte_carlo, 1000 runs, serial | {t1k:.2f} | {t1k:.2f} | {b_per_run / (t1k / 1000):.0f} |")
    if not quick:
        t0 = time.perf_counter()
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                               silence_logs=50)
        client = Client(cluster)
        t_start = time.perf_counter() - t0
        run_monte_carlo(runs=2 * workers, seed=98, client=client)     # workers load the integrator
        t0 = time.perf_counter()
        r10k = run_monte_carlo(runs=10_000, seed=3, client=client)
        t10k = time.perf_counter() - t0
        client.close()
        cluster.close()
        print(f"| esail run_monte_carlo, 10^4 runs, LocalCluster({workers} workers) | {t10k:.2f} | "
              f"{t10k / 10:.2f} | {b_per_run / (t10k / 10_000):.0f} |")
        print(f"\ncluster start {t_start:.2f} s (not included); 10^4 runs: {r10k.n_lost} lost, global max "
              f"{r10k.global_max_distance / KM:.0f} km, mean of maxima {r10k.mean_max_distance / KM:.0f} km")
    print(f"\nlinearity: per-run cost 100 runs {r100[0] * 10:.2f} ms, 1000 runs {t1k:.2f} ms")
    for (bd, steps), e in zip(base, esail_same):
        print(f"same pressures: baseline max {bd / KM:.3f} km ({steps} DOP853 steps), esail {e.max_distance / KM:.3f} km "
              f"({e.n_steps} heyoka steps, {e.n_legs_integrated} legs after merging)")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=20, help="repetitions of the short timings (best taken)")
    ap.add_argument("--quick", action="store_true", help="skip the 10^4-run cluster Monte Carlo")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 2, help="local cluster workers")
    args = ap.parse_args(argv)
    import heyoka
    import scipy

    print(f"# bench_aep, {datetime.date.today()}, {platform.machine()} {platform.processor() or ''} "
          f"({os.cpu_count()} CPUs), Python {sys.version.split()[0]}, numpy {np.__version__}, scipy {scipy.__version__}, "
          f"heyoka {heyoka.__version__}")
    part1(args.repeat)
    part2(max(1, args.repeat // 4), args.quick, args.workers)
    return 0


if __name__ == "__main__":
    sys.exit(main())
