"""Benchmark: vectorized thrust-model evaluation against plain Python loops, in one process.

Run:  python bench/bench_thrust.py [--n 20000]

For each registered model it times ``model.acceleration(r, n_hat)`` on N positions and sail
normals at once, against (a) a Python loop calling the same method one point at a time and
(b) for the refined model, a hand-written pure-Python loop (math module, no numpy) of
Quarta & Mengali (2016) Eq. (7). Ratios are printed against the vectorized call; machines here
are noisy, so compare ratios, not seconds.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from esail.constants import AU, MM_S2
from esail.thrust.kernels import B_COEFFS_DEG, C_COEFFS_DEG
from esail.thrust import get_model, model_names


def best_of(fn, repeat=5):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def pure_python_refined(r, n, a_c):
    out = []
    for (x, y, z), (nx, ny, nz) in zip(r, n):
        rr = math.sqrt(x * x + y * y + z * z)
        rx, ry, rz = x / rr, y / rr, z / rr
        c = rx * nx + ry * ny + rz * nz
        if c < 0:
            nx, ny, nz, c = -nx, -ny, -nz, -c
        an = math.degrees(math.acos(min(c, 1.0)))
        alpha = max(sum(b * an**i for i, b in enumerate(B_COEFFS_DEG)), 0.0) * math.pi / 180
        gamma = sum(cc * an**i for i, cc in enumerate(C_COEFFS_DEG))
        tx, ty, tz = nx - c * rx, ny - c * ry, nz - c * rz
        tn = math.sqrt(tx * tx + ty * ty + tz * tz)
        if tn > 1e-15:
            tx, ty, tz = tx / tn, ty / tn, tz / tn
        mag = a_c * (AU / rr) * gamma
        ca, sa = math.cos(alpha), math.sin(alpha)
        out.append((mag * (ca * rx + sa * tx), mag * (ca * ry + sa * ty), mag * (ca * rz + sa * tz)))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=20_000, help="points per evaluation")
    args = ap.parse_args()
    rng = np.random.default_rng(1)
    r = rng.normal(size=(args.n, 3)) * AU
    n = rng.normal(size=(args.n, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    loop_n = min(args.n, 2_000)  # the API loop is slow; time a subset and scale per point

    print(f"{'model':10s} {'vectorized [us/pt]':>19s} {'API loop [us/pt]':>17s} {'loop/vec':>9s}")
    for name in model_names():
        model = get_model(name, a_c=1.0 * MM_S2)
        t_vec = best_of(lambda: model.acceleration(r, n)) / args.n
        t_loop = best_of(lambda: [model.acceleration(r[i], n[i]) for i in range(loop_n)], repeat=2) / loop_n
        print(f"{name:10s} {t_vec * 1e6:19.3f} {t_loop * 1e6:17.2f} {t_loop / t_vec:9.0f}")

    model = get_model("refined", a_c=1.0 * MM_S2)
    vec = model.acceleration(r, n)
    rl, nl = r.tolist(), n.tolist()
    t_vec = best_of(lambda: model.acceleration(r, n)) / args.n
    t_py = best_of(lambda: pure_python_refined(rl, nl, 1.0 * MM_S2), repeat=2) / args.n
    err = np.max(np.abs(np.array(pure_python_refined(rl, nl, 1.0 * MM_S2)) - vec)) / np.max(np.abs(vec))
    print(f"\nrefined, pure-Python math loop: {t_py * 1e6:.2f} us/pt; ratio to vectorized {t_py / t_vec:.0f}x "
          f"(largest relative difference {err:.1e})")


if __name__ == "__main__":
    main()
