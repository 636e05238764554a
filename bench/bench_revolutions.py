"""How cost grows: the planar transfer's cold start against the number of revolutions (issue 18, point 4).

Run:  python bench/bench_revolutions.py [--r1-au 0.3] [--max-work 1e7] [--time-limit 300]
                                        [--run-budget 540] [--models refined classical]
                                        [--a-c 1 0.5 ...] [--out out/bench]

Inward spirals from 1 au to ``--r1-au`` (default 0.3 au, the issue's 22-revolution case) at a
decreasing characteristic acceleration, for the refined and the classical (alpha_max = 30 deg)
models: each ``min_time_transfer`` cold (no guess, effort "normal"), in this process, one after
the other, the process's first call timed apart (it loads the compiled integrators). The number
of revolutions is counted from the result's history, (theta(t1) - theta(0)) / 2 pi.

Budgets: each case gets the search's work budget ``--max-work`` (integration steps, the same on
any machine; default 1e7, a third of the solver's own default 3e7, so that a case that does not
converge costs a bounded time) and the outer wall-clock guard ``--time-limit``; a case that
exceeds either is a row with its status (``NOT_CONVERGED`` when the work budget is spent,
``TIME_LIMIT`` when the guard fires). Once the whole run has taken ``--run-budget`` seconds the
cases left are rows with status "skipped (run budget)", so the run stays near ten minutes. The
refined cases run first (mostly cheap), then the classical ones, the issue's 22-revolution case
first of them so that the run budget never skips it; ``--models`` and ``--a-c`` run a subset.

Printed as a markdown table (model, a_c, status, revolutions, flight time, wall time, work units,
how the extremal was found) with, per model, the least-squares exponent p of wall time ~ revs^p
and of work ~ revs^p over the converged cases; saved as a log-log plot (``revolutions.png``)
in ``--out`` (default ``out/bench``, not committed). Target (issue 18): the 22-revolution case
(classical, 0.3 au, 0.1 mm/s^2) under 15 s.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import time
from pathlib import Path

import numpy as np

from esail.constants import AU, DAY, MM_S2
from esail.transfer import SearchSettings, min_time_transfer

#: a_c [mm/s^2] per model, from about 1 (classical) or 3 (refined) to about 25 revolutions to
#: 0.3 au. The refined model at 2 mm/s^2 (about 1.5 revolutions) is left out: it did not converge
#: (113 s spent, 2026-12-17), so it would only spend a fifth of the run budget on a failure.
A_C_MM_S2 = {"refined": (1.0, 0.5, 0.3, 0.2, 0.17),
             "classical": (2.0, 1.0, 0.5, 0.3, 0.2, 0.15, 0.1)}
#: The issue's case (classical, 0.1 mm/s^2, 22 revolutions to 0.3 au) runs first of its model.
FIRST = ("classical", 0.1)


def revolutions(res) -> float:
    """(theta(t1) - theta(0)) / 2 pi from the result's history (NaN without one)."""
    if not res.success or res.history is None:
        return math.nan
    theta = res.history.theta
    return float((theta[-1] - theta[0]) / (2.0 * math.pi))


def run_case(model: str, a_c_mm_s2: float, r1: float, settings: SearchSettings) -> dict:
    """One cold start: its status, revolutions, flight time, wall time and work."""
    t = time.perf_counter()
    res = min_time_transfer(AU, r1, a_c_mm_s2 * MM_S2, model, settings=settings)
    sec = time.perf_counter() - t
    return {"model": model, "a_c": a_c_mm_s2, "status": res.status.name, "success": res.success,
            "revs": revolutions(res), "tof_days": res.tof / DAY, "seconds": sec, "work": res.work,
            "method": res.method if res.success else res.message}


def cases(models: list[str], a_c: list[float] | None) -> list[tuple[str, float]]:
    """The (model, a_c) to run, in order: :data:`A_C_MM_S2` (or ``a_c`` for each model), FIRST first."""
    out = [(m, a) for m in models for a in (a_c or A_C_MM_S2[m])]
    return sorted(out, key=lambda c: (models.index(c[0]), c != FIRST))


def run_all(todo: list[tuple[str, float]], r1: float, settings: SearchSettings, run_budget: float) -> list[dict]:
    """Every case of ``todo``, the rest skipped once ``run_budget`` seconds have passed.

    The rows come back by model, then by decreasing a_c (increasing revolutions).
    """
    rows, t0 = [], time.perf_counter()
    for model, a in todo:
        if time.perf_counter() - t0 > run_budget:
            rows.append({"model": model, "a_c": a, "status": "skipped (run budget)", "success": False,
                         "revs": math.nan, "tof_days": math.nan, "seconds": math.nan, "work": math.nan,
                         "method": ""})
            continue
        rows.append(run_case(model, a, r1, settings))
        r = rows[-1]
        print(f"  {model:9s} {a:5.2f} mm/s^2: {r['status']:13s} {r['revs']:6.2f} revs {r['seconds']:7.2f} s",
              flush=True)
    order = list(dict.fromkeys(m for m, _ in todo))
    return sorted(rows, key=lambda r: (order.index(r["model"]), -r["a_c"]))


def estimated_revolutions(rows: list[dict], model: str, a_c_mm_s2: float) -> float:
    """A case's revolutions from its model's converged cases (revs x a_c is nearly constant)."""
    k = [r["revs"] * r["a_c"] for r in rows if r["model"] == model and r["success"]]
    return float(np.median(k)) / a_c_mm_s2 if k else math.nan


def exponent(rows: list[dict], key: str) -> float:
    """Least-squares p of ``key`` ~ revs^p over the converged rows (NaN with fewer than 2)."""
    ok = [r for r in rows if r["success"] and r["revs"] > 0]
    if len(ok) < 2:
        return math.nan
    x = np.log([r["revs"] for r in ok])
    y = np.log([r[key] for r in ok])
    return float(np.polyfit(x, y, 1)[0])


def print_table(rows: list[dict], r1_au: float) -> None:
    """The markdown table and the growth exponents per model."""
    print(f"\n## Cold start against revolutions: 1 au to {r1_au:g} au\n")
    print("| model | a_c [mm/s^2] | status | revolutions | flight time [days] | wall [s] | work units | found by |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        revs = f"{r['revs']:.2f}" if r["success"] else f"(~{estimated_revolutions(rows, r['model'], r['a_c']):.0f})"
        print(f"| {r['model']} | {r['a_c']:g} | {r['status']} | {revs} | {r['tof_days']:.2f} | "
              f"{r['seconds']:.2f} | {r['work']:.3g} | {r['method'][:70]} |")
    print()
    for model in dict.fromkeys(r["model"] for r in rows):
        sub = [r for r in rows if r["model"] == model]
        print(f"{model}: wall time ~ revs^{exponent(sub, 'seconds'):.2f}, work ~ revs^{exponent(sub, 'work'):.2f} "
              f"({sum(r['success'] for r in sub)} of {len(sub)} converged)")
    print("(revolutions in parentheses: estimated from the converged cases of the model, revs x a_c constant)")
    key = next((r for r in rows if r["model"] == "classical" and r["a_c"] == 0.1), None)
    if key is not None and r1_au == 0.3:
        print(f"the issue's 22-revolution case (classical, 0.3 au, 0.1 mm/s^2): {key['status']}, "
              f"{key['seconds']:.1f} s, {key['work']:.3g} work units (target: under 15 s)")


def plot(rows: list[dict], path: Path, r1_au: float) -> None:
    """Log-log wall time and work against revolutions, one line per model."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9.0, 4.0))
    axes = fig.subplots(1, 2)
    for ax, key, label in zip(axes, ("seconds", "work"), ("wall time [s]", "work [integration steps]")):
        for model in dict.fromkeys(r["model"] for r in rows):
            ok = [r for r in rows if r["model"] == model and r["success"]]
            bad = [r for r in rows if r["model"] == model and not r["success"] and np.isfinite(r[key])]
            line = ax.loglog([r["revs"] for r in ok], [r[key] for r in ok], "o-", label=model)[0]
            if bad:
                ax.loglog([estimated_revolutions(rows, model, r["a_c"]) for r in bad], [r[key] for r in bad],
                          "x", ms=9, color=line.get_color(), label=f"{model}: not converged (revs estimated)")
        ax.set_xlabel("revolutions")
        ax.set_ylabel(label)
        ax.grid(True, which="both", lw=0.3)
        ax.legend()
    axes[0].set_title(f"cold start, 1 au to {r1_au:g} au")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv: list[str] | None = None) -> int:
    """Parse the options, run the cases, print the table, save the plot."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--r1-au", type=float, default=0.3, help="final orbit radius [au]")
    ap.add_argument("--max-work", type=float, default=1e7, help="work budget per case (integration steps)")
    ap.add_argument("--time-limit", type=float, default=300.0, help="wall-clock guard per case [s]")
    ap.add_argument("--run-budget", type=float, default=540.0, help="skip the cases left after this [s]")
    ap.add_argument("--models", nargs="+", choices=list(A_C_MM_S2), default=list(A_C_MM_S2))
    ap.add_argument("--a-c", type=float, nargs="+", default=None, help="a_c [mm/s^2] instead of the table's")
    ap.add_argument("--out", type=Path, default=Path("out/bench"))
    args = ap.parse_args(argv)
    print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, Python "
          f"{platform.python_version()}, load average {os.getloadavg()[0]:.1f}")
    t = time.perf_counter()
    min_time_transfer(AU, 1.524 * AU, 1.0 * MM_S2, "refined")
    print(f"first call of the process (loads the compiled integrators): {time.perf_counter() - t:.2f} s")
    settings = SearchSettings(max_work=args.max_work, time_limit=args.time_limit)
    rows = run_all(cases(args.models, args.a_c), args.r1_au * AU, settings, args.run_budget)
    print_table(rows, args.r1_au)
    args.out.mkdir(parents=True, exist_ok=True)
    plot(rows, args.out / "revolutions.png", args.r1_au)
    print(f"\nplot: {args.out / 'revolutions.png'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
