"""Every public propagation-backed call against the floor: a raw heyoka integrator of the same equations.

Run:  python bench/bench_floor.py [--repeat N] [--quick]

For each call the benchmark first records what the call asks of the propagation layer (every
``Propagator.propagate`` / ``propagate_legs`` / ``advance`` / ``advance_legs``: the system, the
start, the end or the leg edges with their parameters, the tolerance). The floor replays exactly those spans on a
``heyoka.taylor_adaptive`` built here from the same symbolic equations (``OdeSystem.symbolic()``)
at the same tolerance, without events and without output (``propagate_until``; for legs, the
parameters set and ``propagate_until`` to each edge). The call is timed as a user makes it (input
checks, sampling, post-processing and the result included). Printed: best of ``--repeat`` timings
of each, and their ratio, both measured in this process, interleaved so that load affects both;
by this thread's CPU time unless ``--wall`` (on a shared machine the wall clock of a millisecond
call mostly measures the other processes). Also printed: the best of ``--repeat`` calls made back to
back (no floor in between, as a scan makes them) and the minor page faults a call there (fresh pages
cost ~3 us each on this machine: glibc returns freed memory above its trim threshold).

``--batch`` adds the Monte Carlo legs three ways (heyoka's batch mode, merged scalar legs, every
daily leg a stop), the measurement behind the choice of docs/propagation.md.

Targets (issue 18): ``simulate(aep, Feedback(k1=5), 50 * YEAR)`` at most 4x the floor, with
``sample_interval = 10 days`` at most 2x; a 10-year Monte Carlo run at most 1.0 ms (serial).
The transfer solvers are left out (a shooting search makes thousands of calls of a few steps:
bench/bench_transfer.py).
"""

from __future__ import annotations

import argparse
import datetime
import math
import os
import platform
import sys
import time
from typing import Any, Callable

import numpy as np

from esail.constants import DAY, YEAR
from esail.core.propagate import Propagator

RECORDED: list[tuple] = []


def _recording(name: str, original: Callable) -> Callable:
    def wrapper(self, *args, **kwargs):
        RECORDED.append((name, self, args, kwargs))
        return original(self, *args, **kwargs)
    return wrapper


def record(call: Callable[[], Any]) -> list[tuple]:
    """The propagation-layer calls one public call makes."""
    saved = {n: getattr(Propagator, n) for n in ("propagate", "propagate_legs", "advance", "advance_legs")
             if hasattr(Propagator, n)}     # (an older checkout has no advance_legs)
    RECORDED.clear()
    try:
        for n, f in saved.items():
            setattr(Propagator, n, _recording(n, f))
        call()
    finally:
        for n, f in saved.items():
            setattr(Propagator, n, f)
    return list(RECORDED)


_RAW: dict[int, Any] = {}


def raw_integrator(prop: Propagator):
    """heyoka's integrator of ``prop``'s equations, built here: no events, no output."""
    import heyoka as hy

    key = id(prop.system)
    if key not in _RAW:
        sys_ = prop.system
        # heyoka sizes the parameters by those the equations use (the events may use more)
        _RAW[key] = hy.taylor_adaptive(sys_.symbolic(), [0.0] * sys_.n_state, tol=prop.rtol)
    return _RAW[key]


def replay(records: list[tuple]) -> Callable[[], None]:
    """A function that integrates the recorded spans with the raw integrators."""
    plan = []
    for name, prop, args, kwargs in records:
        ta = raw_integrator(prop)
        if name in ("propagate_legs", "advance_legs"):
            y0, edges, pars = args[0], np.asarray(args[1], float), np.asarray(args[2], float)
            plan.append((ta, np.asarray(y0, float), float(edges[0]),
                         [(t, p[:len(ta.pars)]) for t, p in zip(edges[1:].tolist(), pars)]))
        else:
            y0, t0, t1 = args[0], float(args[1]), float(args[2])
            pars = np.atleast_1d(np.asarray(args[3] if len(args) > 3 else kwargs.get("pars", ()), float))
            plan.append((ta, np.asarray(y0, float), t0, [(t1, pars[:len(ta.pars)])]))

    def run() -> None:
        for ta, y0, t0, legs in plan:
            ta.time = t0
            ta.state[:] = y0
            for t_end, p in legs:
                ta.pars[:] = p
                ta.propagate_until(t_end)
    return run


def timed_pair(call: Callable[[], Any], floor: Callable[[], None], repeat: int,
               clock: Callable[[], float]) -> tuple[float, float]:
    """Best times of ``call`` and ``floor`` [s] by ``clock``, interleaved."""
    best_c = best_f = math.inf
    for _ in range(repeat):
        t0 = clock()
        call()
        t1 = clock()
        floor()
        t2 = clock()
        best_c, best_f = min(best_c, t1 - t0), min(best_f, t2 - t1)
    return best_c, best_f


def back_to_back(call: Callable[[], Any], repeat: int, clock: Callable[[], float]) -> tuple[float, float]:
    """Best time of ``call`` [s] made ``repeat`` times one after another (as a scan calls it: the
    memory the last call freed is what the next one gets) and its minor page faults a call."""
    import resource

    best = math.inf
    f0 = resource.getrusage(resource.RUSAGE_THREAD).ru_minflt
    for _ in range(repeat):
        t0 = clock()
        call()
        best = min(best, clock() - t0)
    return best, (resource.getrusage(resource.RUSAGE_THREAD).ru_minflt - f0) / repeat


def cases(quick: bool) -> list[tuple[str, Callable[[], Any], int, str]]:
    """(label, call, runs per call, target) of every public propagation-backed call."""
    from esail.attitude import from_case, simulate_attitude, simulate_torque_removal
    from esail.displaced import nonlinear_growth
    from esail.equilibria import Feedback, aep_at_distance, run_monte_carlo, simulate, simulate_random_wind
    from esail.equilibria import VoltageLaw
    from esail.equilibria.montecarlo import random_wind_run
    from esail.sweep import point_rng

    aep = aep_at_distance(0.980521)
    sail = from_case("att-sail-5")
    n_mc = 20 if quick else 100
    p_legs = np.full(3653, 2e-9)
    return [
        ("simulate(aep, Feedback(k1=5), 50 y) (daily samples)", lambda: simulate(aep, Feedback(5.0), 50 * YEAR),
         1, "<= 4x"),
        ("the same, sample_interval = 10 days",
         lambda: simulate(aep, Feedback(5.0), 50 * YEAR, sample_interval=10 * DAY), 1, "<= 2x"),
        ("simulate, elliptic, 50 y", lambda: simulate(aep, Feedback(5.0), 50 * YEAR, elliptic=True), 1, ""),
        ("simulate, spatial, 50 y", lambda: simulate(aep, Feedback(5.0), 50 * YEAR, spatial=True), 1, ""),
        ("simulate_random_wind, 10 y, constant pressure (3653 legs merged)",
         lambda: simulate_random_wind(aep, Feedback(5.0), VoltageLaw(), p_legs), 1, ""),
        ("random_wind_run (one Monte Carlo run, 10 y, 1-day legs)",
         lambda: random_wind_run(point_rng(0, 0)), 1, "<= 1.0 ms"),
        (f"run_monte_carlo(runs={n_mc}, workers=1), per run", lambda: run_monte_carlo(runs=n_mc, seed=1), n_mc,
         "<= 1.0 ms"),
        ("simulate_attitude(att-sail-5, 300 s)", lambda: simulate_attitude(sail, 300.0), 1, ""),
        ("simulate_torque_removal(att-sail-5)", lambda: simulate_torque_removal(sail), 1, ""),
        ("displaced nonlinear_growth(psi = 30 deg, w = 0.5)",
         lambda: nonlinear_growth(math.radians(30.0), 0.5), 1, ""),
    ]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=15, help="timings of each call (best taken)")
    ap.add_argument("--quick", action="store_true", help="fewer repeats and Monte Carlo runs")
    ap.add_argument("--batch", action="store_true", help="also time the Monte Carlo legs in heyoka's batch mode")
    ap.add_argument("--only", default="", help="time only the calls whose label contains this text")
    ap.add_argument("--wall", action="store_true",
                    help="time by the wall clock (default: this thread's CPU time, which other processes on a "
                         "shared machine disturb less)")
    args = ap.parse_args(argv)
    clock = time.perf_counter if args.wall else time.thread_time
    repeat = 5 if args.quick else args.repeat
    import heyoka

    print(f"# bench_floor, {datetime.date.today()}, {platform.machine()} ({os.cpu_count()} CPUs), Python "
          f"{sys.version.split()[0]}, numpy {np.__version__}, heyoka {heyoka.__version__}; "
          f"{'wall clock' if args.wall else 'thread CPU time'}, best of {repeat}; load average "
          f"{os.getloadavg()[0]:.1f} at the start\n")
    print("| call | calls of the layer | steps | call [ms] | floor [ms] | ratio | target | back to back [ms] | "
          "page faults a call |")
    print("|---|---|---|---|---|---|---|---|---|")
    for label, call, per, target in cases(args.quick):
        if args.only not in label:
            continue
        call()                                  # warm: integrators, numba kernels, caches
        recs = record(call)
        floor = replay(recs)
        floor()
        t_call, t_floor = timed_pair(call, floor, repeat, clock)
        t_loop, faults = back_to_back(call, repeat, clock)
        steps = _floor_steps(recs)
        print(f"| {label} | {len(recs) // per} | {steps // per} | {t_call / per * 1e3:.3f} | "
              f"{t_floor / per * 1e3:.3f} | {t_call / t_floor:.2f} | {target} | {t_loop / per * 1e3:.3f} | "
              f"{faults:.0f} |")
    if args.batch:
        batch_mode()
    print(f"\nload average {os.getloadavg()[0]:.1f} at the end")
    return 0


def batch_mode(runs: int = 4, repeat: int = 5) -> None:
    """The Monte Carlo legs three ways: heyoka batch mode (the runs in SIMD lanes: they share
    their stops, so every daily edge is one), the scalar integrator with merged legs (the scheme
    chosen) and the scalar integrator stopping at every daily edge; no events, no output."""
    import heyoka as hy

    from esail.equilibria import kernels as kern
    from esail.equilibria import random_wind as rw
    from esail.equilibria.closed_loop import RunOptions, _initial_state, check_common
    from esail.equilibria.montecarlo import RandomWindSettings
    from esail.equilibria.sampling import scales
    from esail.sweep import point_rng

    st = RandomWindSettings()
    aep, fb, law, pert, n = st.objects()
    sc = scales(aep.mass_ratio)
    run = check_common(aep, fb, DAY * n, pert, RunOptions(sample_interval=st.sample_interval))
    y0 = _initial_state(aep, pert, False)
    legs = [rw._legs_of(aep, fb, law, law.V0 * np.sqrt(law.p_mean / st.model().draw(point_rng(1, i), n)),
                        np.arange(n + 1) * (DAY / sc.time), run.lost_distance) for i in range(runs)]
    sym = kern.circular_system(False).symbolic()
    n_par = 7                                   # the equations use the first 7 (the events the rest)
    rows = np.stack([lg.rows(np.arange(n), lg.s_cap, kern.NO_EVENT)[:, :n_par] for lg in legs], axis=2)
    bta = hy.taylor_adaptive_batch(sym, np.tile(y0[:, None], (1, runs)), tol=1e-12, pars=np.zeros((n_par, runs)))
    ta = hy.taylor_adaptive(sym, [0.0] * len(y0), tol=1e-12)
    merged = []
    for lg in legs:
        cap = np.minimum(lg.s_cap, 1.1)
        keep = np.ones(lg.n, dtype=bool)
        keep[1:] = (lg.q[1:] != lg.q[:-1]) | (cap[1:] != cap[:-1])
        idx = np.nonzero(keep)[0]
        merged.append((np.append(lg.edges[idx], lg.edges[-1])[1:].tolist(), lg.rows(idx, cap, 1.1)[:, :n_par]))
    edges = legs[0].edges.tolist()

    def batch():
        bta.set_time(0.0)
        bta.state[:] = np.tile(y0[:, None], (1, runs))
        for k in range(n):
            bta.pars[:] = rows[k]
            bta.propagate_until(edges[k + 1])

    def scalar(plan):
        for e_list, r_list in plan:
            ta.time, ta.state[:] = 0.0, y0
            for e, r in zip(e_list, r_list):
                ta.pars[:] = r
                ta.propagate_until(e)

    daily = [(edges[1:], lg.rows(np.arange(n), lg.s_cap, 1.1)[:, :n_par]) for lg in legs[:1]]
    print(f"\n## Monte Carlo legs three ways ({runs} runs of 10 years, 1-day legs; no events, no output)\n")
    print("| scheme | per run [ms] |")
    print("|---|---|")
    for label, fn, per in ((f"batch mode ({runs} lanes), a stop at every daily edge", batch, runs),
                           ("scalar, merged legs (chosen)", lambda: scalar(merged), runs),
                           ("scalar, a stop at every daily edge", lambda: scalar(daily), 1)):
        fn()
        best = math.inf
        for _ in range(repeat):
            t0 = time.thread_time()
            fn()
            best = min(best, time.thread_time() - t0)
        print(f"| {label} | {best / per * 1e3:.3f} |")


def _floor_steps(records: list[tuple]) -> int:
    """Steps the raw integrators take for the recorded spans."""
    n = 0
    for name, prop, args, _ in records:
        ta = raw_integrator(prop)
        if name in ("propagate_legs", "advance_legs"):
            edges, pars = np.asarray(args[1], float), np.asarray(args[2], float)
            ta.time, ta.state[:] = float(edges[0]), np.asarray(args[0], float)
            for t_end, p in zip(edges[1:], pars):
                ta.pars[:] = p[:len(ta.pars)]
                n += ta.propagate_until(float(t_end))[3]
        else:
            pars = np.atleast_1d(np.asarray(args[3] if len(args) > 3 else (), float))
            ta.time, ta.state[:] = float(args[1]), np.asarray(args[0], float)
            ta.pars[:] = pars[:len(ta.pars)]
            n += ta.propagate_until(float(args[2]))[3]
    return int(n)


if __name__ == "__main__":
    sys.exit(main())
