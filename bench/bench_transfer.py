"""Benchmark: minimum-time transfers (the performance targets of docs/transfer.md).

Run:  python bench/bench_transfer.py [--skip-studies]

1. One shooting residual evaluation, Earth-Mars, refined model, a_c = 1 mm/s^2, at the converged
   unknowns: esail (heyoka Taylor integrator, the mode switches as events) against
   scipy ``solve_ivp(method="DOP853")`` with a Python right-hand side of the same equations and
   terminal events on the same switching function, at the same tolerances (rtol = atol = 1e-12),
   restarted at each switch. Ratio in the same run; target >= 50x.
2. Cold start (no guess) of Earth-Mars at a_c = 1 mm/s^2, refined and classical: target < 0.2 s
   (compiled integrators loaded from the cache: the first call of a process is timed apart).
3. The Fig. 13 study (28 final radii 0.3-1.6 au, both models) and the Fig. 15
   study (19 values of a_c from 1 to 0.1 mm/s^2, both models) through the sweep layer on all
   cores, with every point converged: target < 60 s each (bench/bench_studies.py times them on a
   warm pool against issue 18's 10 s).
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import time

import numpy as np
from scipy.integrate import solve_ivp

from esail.constants import AU, DAY, MM_S2
from esail.scales import HELIO
from esail.transfer import law_for, min_time_transfer
from esail.transfer.hamiltonian import thrust_scale_nd
from esail.transfer.shooting import ShootingProblem


def python_rhs(t, y, a, k0r, k0t, k1):
    """Quarta & Mengali (2016) Eqs. (11)-(14), (19)-(22) with the mode's maximised H', in Python."""
    r, _th, u, v, lr, lt, lu, lv = y
    lam = math.hypot(lu, lv)
    s = a / r
    hp = s * (k0r * lu + k0t * lv + k1 * lam)
    return [u, v / r, v * v / r - 1.0 / (r * r) + s * (k0r + k1 * lu / lam), -u * v / r + s * (k0t + k1 * lv / lam),
            lt * v / r**2 + lu * (v * v / r**2 - 2.0 / r**3) - lv * u * v / r**2 + hp / r, 0.0,
            -lr + lv * v / r, -lt / r - 2.0 * lu * v / r + lv * u / r]


def scipy_residual(sp: ShootingProblem, z: np.ndarray, rtol: float) -> np.ndarray:
    law = sp.law
    y = sp.initial_state(z)
    t, t1 = 0.0, sp.t1(z)
    mode = law.mode_index(math.atan2(y[7], y[6]))
    while True:
        m = law.modes[mode]
        e_u, e_v, e_abs = m.event

        def ev(t, y, *args, e_u=e_u, e_v=e_v, e_abs=e_abs):
            return e_u * y[6] + e_v * y[7] - e_abs * math.hypot(y[6], y[7])

        ev.terminal, ev.direction = True, -1
        sol = solve_ivp(python_rhs, (t, t1), y, method="DOP853", rtol=rtol, atol=rtol, events=ev,
                        args=(sp.a_c_nd, m.k0_r, m.k0_theta, m.k1))
        y = sol.y[:, -1]
        if sol.status != 1:
            break
        t = sol.t[-1]
        d = math.atan2(y[7], y[6])
        mode = law.neighbour(mode, math.sin(d - m.centre) > 0)
    return np.array([(y[0] - sp.r1) / sp.r1, y[2] / sp.v1, (y[3] - sp.v1) / sp.v1])


def best(fn, n: int) -> float:
    out = []
    for _ in range(n):
        t = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t)
    return min(out)


def _cold_start_row(model: str, best) -> None:
    """One model's cold start against its floor (see the caller's print)."""
    from esail.constants import AU, MM_S2
    from esail.scales import HELIO
    from esail.transfer import min_time_transfer
    from esail.transfer.hamiltonian import law_for, thrust_scale_nd
    from esail.transfer.shooting import ShootingProblem

    out = {}

    def run(effort="normal"):
        out[effort] = min_time_transfer(AU, 1.524 * AU, 1.0 * MM_S2, model, effort=effort)
    t = best(run, 5)
    t_th = best(lambda: run("thorough"), 3)
    r = out["normal"]
    law, a_c = law_for(model, None, 1.0 * MM_S2)
    sp = ShootingProblem(law, thrust_scale_nd(a_c, law.exponent, HELIO), 1.0, 1.524)
    z = np.array(r.seed.z)
    t_ev = best(lambda: sp.evaluate(z), 50)
    n_ev = sum(a.iterations + 1 for a in r.attempts)
    print(f"   {model:9s}: {t:6.3f} s  -> {r.tof_days:.2f} days, {r.method[:60]}")
    print(f"              {n_ev} evaluations x {t_ev * 1e3:.3f} ms = floor {n_ev * t_ev * 1e3:.1f} ms; "
          f"call / floor x{t / (n_ev * t_ev):.2f}; {r.work:.0f} work units; "
          f"effort='thorough' {t_th:.3f} s (x{t_th / t:.2f}, {out['thorough'].tof_days:.2f} days)")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--skip-studies", action="store_true")
    args = ap.parse_args()
    print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, Python {platform.python_version()}")

    # 1. residual evaluation
    res = min_time_transfer(AU, 1.524 * AU, 1.0 * MM_S2, "refined")
    law = law_for("refined")[0]
    sp = ShootingProblem(law, thrust_scale_nd(1.0 * MM_S2, 1.0, HELIO), 1.0, 1.524)
    z = np.array(res.seed.z)
    f_hy = sp.evaluate(z, jacobian=False)[0]
    f_sc = scipy_residual(sp, z, 1e-12)
    t_hy = best(lambda: sp.evaluate(z, jacobian=False), 200)
    t_hj = best(lambda: sp.evaluate(z, jacobian=True), 100)
    t_sc = best(lambda: scipy_residual(sp, z, 1e-12), 5)
    print("\n1. one shooting residual, Earth-Mars, refined, a_c = 1 mm/s^2 (rtol = atol = 1e-12, 2 switches)")
    print(f"   scipy solve_ivp DOP853, Python RHS (baseline): {t_sc * 1e3:8.2f} ms   |F| = {np.max(np.abs(f_sc)):.1e}")
    print(f"   esail heyoka, residual only:                    {t_hy * 1e3:8.3f} ms   x{t_sc / t_hy:6.0f}   "
          f"|F| = {np.max(np.abs(f_hy)):.1e}")
    print(f"   esail heyoka, residual + exact Jacobian:        {t_hj * 1e3:8.3f} ms   x{t_sc / t_hj:6.0f}")
    # where the time goes: heyoka's own stepping for the same arcs (the integrator object of the
    # propagation layer, driven directly here only to measure; esail code never does this)
    ex = sp.prop0.propagate(sp.initial_state(z), sp.t1(z))
    edges = [0.0, *ex.switch_t, sp.t1(z)]
    ta = sp.prop0.prop._ta
    pars = [sp.prop0._pars[m] for m in ex.modes]
    y0 = sp.initial_state(z)
    t1 = sp.t1(z)

    def raw():   # the heyoka calls the layer makes: each arc runs to t1 and stops at its exit event
        ta.time = 0.0
        ta.state[:] = y0
        for k in range(len(edges) - 1):
            ta.pars[:] = pars[k]
            ta.reset_cooldowns()
            ta.propagate_until(t1)
    t_raw = best(raw, 200)
    n_arcs = len(edges) - 1
    print(f"   heyoka stepping alone (same arcs, no layer):    {t_raw * 1e3:8.3f} ms   x{t_sc / t_raw:6.0f}"
          f"   (the rest, {(t_hy - t_raw) / n_arcs * 1e6:.1f} us per arc: the Python of the propagation"
          f" layer, the extremal loop and the residual, {n_arcs} arcs)")

    # the same comparison where the layer's per-call cost weighs less: a_c = 0.1 (one arc, 6 revolutions)
    low = min_time_transfer(AU, 1.524 * AU, 0.1 * MM_S2, "refined")
    sp_low = ShootingProblem(law, thrust_scale_nd(0.1 * MM_S2, 1.0, HELIO), 1.0, 1.524)
    z_low = np.array(low.seed.z)
    t_hy_low = best(lambda: sp_low.evaluate(z_low, jacobian=False), 50)
    t_sc_low = best(lambda: scipy_residual(sp_low, z_low, 1e-12), 3)
    print(f"   (a_c = 0.1 mm/s^2, no switch: scipy {t_sc_low * 1e3:.1f} ms, esail {t_hy_low * 1e3:.3f} ms, "
          f"x{t_sc_low / t_hy_low:.0f})")

    # 2. cold starts
    print("\n2. cold start, no guess (effort='normal'), Earth-Mars a_c = 1 mm/s^2, best of 5")
    print("   (floor: the call's Levenberg-Marquardt evaluations, each timed as one residual + exact\n"
          "   Jacobian of the converged extremal, the integrations no search can avoid; effort='thorough',\n"
          "   every start, beside it)")
    for model in ("refined", "classical"):
        _cold_start_row(model, best)

    # 3. studies
    if args.skip_studies:
        return
    from esail.transfer import transfer_study

    print("\n3. studies through the sweep layer (each chain out and back; cluster start included), all cores")
    vals = np.linspace(0.3, 1.6, 28) * AU
    t = time.perf_counter()
    st = transfer_study("r1", vals, a_c=1.0 * MM_S2, workers=None)
    print(f"   Fig. 13 (28 radii x 2 models): {time.perf_counter() - t:5.1f} s, {st.message}")
    t = time.perf_counter()
    st = transfer_study("a_c", np.linspace(1.0, 0.1, 19) * MM_S2, r1=1.524 * AU, workers=None)
    print(f"   Fig. 15 (19 a_c x 2 models):   {time.perf_counter() - t:5.1f} s, {st.message}")
    print(f"   Earth-Mars a_c = 0.1: refined {st.tof('refined')[-1] / DAY:.2f} days, classical "
          f"{st.tof('classical')[-1] / DAY:.2f} days")


if __name__ == "__main__":
    main()
