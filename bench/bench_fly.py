"""Benchmark of flying a transfer (issue 19): the coupled orbit + averaged attitude against the raw orbit.

Run:  python bench/bench_fly.py [--repeat 3] [--guidance]

MT's Earth-Mars transfer at a_c = 1 mm/s^2 (refined model, 519 days, thrust-coast-thrust) flown by
ATT's sail 3 with its tethers' inertia, 5% modulation, the axis held on the coast. The baseline is
the raw orbit: the same DOP853 (same tolerance, same arcs, same 10% extension) with the thrust of
the commanded attitude and no attitude state, in the same process. Target: the coupled flight of
a 500-day transfer in < 5 s on one core. Machines here are shared and noisy: compare ratios, not seconds.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from scipy.integrate import solve_ivp

from esail.attitude import from_case
from esail.attitude.averaged import with_tether_inertia
from esail.attitude.steering import SteeringLaw
from esail.constants import AU, DAY, GM_SUN, MM_S2
from esail.fly import FlightOptions, attitude_schedule, fly_transfer
from esail.transfer import min_time_transfer


def best_of(fn, repeat):
    out, best = None, math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def raw_orbit(sched, rtol, window):
    """The orbit alone under the commanded attitude, arc by arc (the baseline)."""
    f0 = sched.a_c * AU ** sched.exponent
    nfev = 0
    y = np.array([sched.r0, 0.0, 0.0, 0.0, math.sqrt(GM_SUN / sched.r0), 0.0])
    scale = np.array([sched.r0] * 3 + [math.sqrt(GM_SUN / sched.r0)] * 3)
    for i, arc in enumerate(sched.arcs):
        t1 = sched.tof * (1 + window) if i == len(sched.arcs) - 1 else arc.t1

        def rhs(t, y, arc=arc):
            r = math.sqrt(y[0] ** 2 + y[1] ** 2 + y[2] ** 2)
            rx, ry = y[0] / r, y[1] / r
            g = -GM_SUN / r**3
            ax, ay = g * y[0], g * y[1]
            if arc.on:
                a, _ = arc.pitch(t)
                f = f0 / r ** sched.exponent
                kx, ky = math.cos(a) * rx - math.sin(a) * ry, math.cos(a) * ry + math.sin(a) * rx
                p, q = f * (sched.d - sched.R), 2.0 * f * sched.R * math.cos(a)
                ax, ay = ax + p * rx + q * kx, ay + p * ry + q * ky
            return [y[3], y[4], y[5], ax, ay, g * y[2]]

        sol = solve_ivp(rhs, (arc.t0, t1), y, method="DOP853", rtol=rtol, atol=rtol * scale)
        nfev += sol.nfev
        y = sol.y[:, -1]
    return nfev


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--guidance", action="store_true",
                    help="also time the two guidances (re-plan, re-solve; spin held, once each) against the open-loop flight")
    args = ap.parse_args()
    tr = min_time_transfer(AU, 1.524 * AU, 1.0 * MM_S2)
    sail = with_tether_inertia(from_case("att-sail-3"))
    opts = FlightOptions()
    sched = attitude_schedule(tr)
    law = SteeringLaw(m_max=0.05)
    t_raw, nfev_raw = best_of(lambda: raw_orbit(sched, opts.rtol, opts.window), args.repeat)
    fly_transfer(tr, sail, law, opts)      # warm (imports, shape quadrature)
    t_fly, fl = best_of(lambda: fly_transfer(tr, sail, law, opts), args.repeat)
    print(f"transfer: {tr.tof / DAY:.1f} days, arcs {len(sched.arcs)}; flight: {fl.message}")
    print(f"raw orbit (baseline) : {t_raw:8.3f} s  {nfev_raw:7d} evaluations")
    print(f"coupled flight       : {t_fly:8.3f} s  {fl.evaluations:7d} evaluations  "
          f"ratio {t_fly / t_raw:5.2f} x the raw orbit  (target < 5 s: {'met' if t_fly < 5 else 'NOT met'})")
    if args.guidance:
        guidance(tr, sail, law)


def guidance(tr, sail, law):
    """The shooting re-plan and the re-solve (5 re-plans each), against the open-loop flight (spin held)."""
    from esail.fly import guided_flight, resolved_flight

    held = FlightOptions(spin="held")
    t_open, fl = best_of(lambda: fly_transfer(tr, sail, law, held), 1)
    print(f"open loop (spin held): {t_open:8.3f} s  {fl.message}")
    for name, fn in (("re-plan", guided_flight), ("re-solve", resolved_flight)):
        t, g = best_of(lambda fn=fn: fn(tr, sail, law, held), 1)
        print(f"{name:21s}: {t:8.3f} s  ratio {t / t_open:5.1f} x the open loop  {g.message}")


if __name__ == "__main__":
    main()
