"""Benchmark of the attitude analysis (ATT paper), ratios against baselines run in the same process.

Run:  python bench/bench_attitude.py [--tethers 500] [--nodes 32]

1. Tether-by-tether torque (Bassetto, Mengali & Quarta 2019, Eqs. 43-51) of an N-tether sail,
   per-tether sigma_k: the quadrature over all tethers x nodes at once -- numpy arrays, and one fused
   numba pass (the default of ``tether_loads``) -- and the separable form (shape integrals, O(N)),
   against a Python loop over the tethers (each one integrated with numpy over its nodes), the
   baseline. Target: vectorised >= 50x the loop.
2. The simulations of Figs. 4-7 (sails 1 and 5, the spans of the report), heyoka backend, warm and
   including the integrator set-up, against the same runs on the scipy DOP853 backend. Target: < 5 s.
3. The closed loop: cost per partition crossing (one integration leg) on sail 5.
Machines here are shared and noisy: compare ratios, not seconds.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from esail.attitude import SpinningSail, from_case, simulate_attitude, simulate_torque_removal, tether_loads
from esail.attitude import frames as fr
from esail.attitude.loads import tether_azimuths
from esail.constants import RPH
from esail.papers.att import NUM_SAIL1, NUM_SAIL5, SPAN_SAIL1, SPAN_SAIL5


def best_of(fn, repeat=5):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def loop_over_tethers(sail, shape, sigma_k, r_b):
    """Baseline: one tether at a time, the same quadrature (numpy over the nodes)."""
    zeta = tether_azimuths(sail.N)
    total = np.zeros(3)
    x, w, f, fp = shape.x, shape.w, shape.f, shape.fp
    ds = np.sqrt(1.0 + fp * fp)
    for i in range(sail.N):
        c, s = math.cos(zeta[i]), math.sin(zeta[i])
        tan = np.stack([c / ds, s / ds, fp / ds], axis=-1)
        d = np.stack([x * c, x * s, f], axis=-1)
        rt = tan @ r_b
        df = r_b[None, :] - rt[:, None] * tan
        dt = np.cross(d, df)
        total += sigma_k[i] * sail.u * np.sum(dt * (w * ds)[:, None], axis=0)
        jk = np.array([-s, c, 0.0])
        total += sail.rho * sail.omega**2 * np.sum(x * f * w * ds) * jk
    return total


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tethers", type=int, default=500, help="number of tethers N (even)")
    ap.add_argument("--nodes", type=int, default=32, help="quadrature nodes per tether")
    args = ap.parse_args()

    sail = SpinningSail(N=args.tethers, L=2e3, omega=43.46 * RPH)
    shape = sail.shape(n=args.nodes)
    rng = np.random.default_rng(2)
    sk = sail.sigma * rng.uniform(0.99, 1.01, sail.N)
    a, d = 0.17, 1.3
    r_b = fr.rhat_body(a, d)
    ref = loop_over_tethers(sail, shape, sk, r_b)
    vec = tether_loads(sail, a, d, sigma_k=sk, shape=shape).torque
    vnp = tether_loads(sail, a, d, sigma_k=sk, shape=shape, method="direct-numpy").torque
    sep = tether_loads(sail, a, d, sigma_k=sk, shape=shape, method="separable").torque
    scale = sail.N * sail.sigma * sail.u * sail.L**2
    print(f"1. tether-by-tether torque, N = {sail.N}, {shape.n} nodes per tether")
    print(f"   agreement with the loop: compiled {np.abs(vec - ref).max() / scale:.1e}, numpy "
          f"{np.abs(vnp - ref).max() / scale:.1e}, "
          f"separable {np.abs(sep - ref).max() / scale:.1e} (of N sigma u L^2)")
    t_loop = best_of(lambda: loop_over_tethers(sail, shape, sk, r_b), 3)
    t_vec = best_of(lambda: tether_loads(sail, a, d, sigma_k=sk, shape=shape), 20)
    t_np = best_of(lambda: tether_loads(sail, a, d, sigma_k=sk, shape=shape, method="direct-numpy"), 20)
    t_sep = best_of(lambda: tether_loads(sail, a, d, sigma_k=sk, shape=shape, method="separable"), 20)
    print(f"   {'method':34s} {'best [ms]':>10s} {'speed-up':>9s}")
    print(f"   {'Python loop over tethers (baseline)':34s} {t_loop * 1e3:10.3f} {1.0:9.1f}")
    print(f"   {'vectorised, numpy (N, n, 3) arrays':34s} {t_np * 1e3:10.3f} {t_loop / t_np:9.1f}")
    print(f"   {'vectorised, compiled (default)':34s} {t_vec * 1e3:10.3f} {t_loop / t_vec:9.1f}")
    print(f"   {'separable (shape integrals)':34s} {t_sep * 1e3:10.3f} {t_loop / t_sep:9.1f}")

    print("2. Figs. 4-7: sail 1 for %g s (%d points), sail 5 for %g s (%d points)" % (SPAN_SAIL1, NUM_SAIL1, SPAN_SAIL5,
                                                                                      NUM_SAIL5))
    s1, s5 = from_case("att-sail-1"), from_case("att-sail-5")

    def figs(backend):
        h1 = simulate_attitude(s1, SPAN_SAIL1, num=NUM_SAIL1, backend=backend)
        h5 = simulate_attitude(s5, SPAN_SAIL5, num=NUM_SAIL5, backend=backend)
        assert h1.success and h5.success
        return h1, h5

    t0 = time.perf_counter()
    h1, h5 = figs("heyoka")
    t_first = time.perf_counter() - t0
    t_warm = best_of(lambda: figs("heyoka"), 5)
    t_scipy = best_of(lambda: figs("scipy"), 2)
    b1, b5 = figs("scipy")
    diff = max(np.abs(h1.alpha_n - b1.alpha_n).max(), np.abs(h5.alpha_n - b5.alpha_n).max())
    print(f"   {'run':34s} {'best [s]':>10s} {'speed-up':>9s}")
    print(f"   {'scipy DOP853 backend (baseline)':34s} {t_scipy:10.4f} {1.0:9.1f}")
    print(f"   {'heyoka, first call (incl. set-up)':34s} {t_first:10.4f} {t_scipy / t_first:9.1f}")
    print(f"   {'heyoka, warm':34s} {t_warm:10.4f} {t_scipy / t_warm:9.1f}")
    print(f"   steps: heyoka {h1.n_steps} + {h5.n_steps}, scipy {b1.n_steps} + {b5.n_steps}; "
          f"largest pitch difference {math.degrees(diff):.1e} deg")

    print("3. closed loop, sail 5, 5 spin periods")
    span = 5 * 2 * math.pi / s5.omega
    simulate_torque_removal(s5, span, num=501)
    t_cl = best_of(lambda: simulate_torque_removal(s5, span, num=501), 3)
    c = simulate_torque_removal(s5, span, num=501)
    print(f"   {t_cl:.4f} s for {c.switches} partition crossings: {t_cl / c.switches * 1e6:.0f} us per leg")


if __name__ == "__main__":
    main()
