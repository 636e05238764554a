"""pykep side by side (issue 18, point 5): pykep 3's indirect minimum-time Earth-Mars rendezvous
and esail's cold starts of the closest comparable E-sail problems, in one run.

Run:  python bench/bench_pykep.py [--pykep-python /tmp/pykep-venv/bin/python] [--starts 30]
                                  [--seed 0] [--repeat 3] [--skip-3d]

pykep is a bench extra (``pip install -e .[bench]``), not a dependency. Its wheel may pin a heyoka
other than esail's, so it is best kept in an environment of its own::

    python -m venv /tmp/pykep-venv && /tmp/pykep-venv/bin/pip install pykep==3.0.1

and named with ``--pykep-python`` (default: this interpreter). The pykep part then runs in that
interpreter as a child process of this one (``--worker``, which imports no esail), in the same
run, one after the other, so the two sides see the same machine load.

1. **pykep** (the problem of its documentation notebook "Indirect methods II (minimum time,
   Cartesian)", ``doc/notebooks/pontryagin_cartesian_time.ipynb``): the single-shooting UDP
   ``pykep.trajopt.pontryagin_cartesian_time`` (in pykep 3.0.1 it lives in ``trajopt``, not in
   ``pykep.leg``), Earth to Mars (``jpl_lp`` ephemerides) leaving at MJD2000 400, T_max = 0.6 N,
   Isp = 3000 s, m0 = 1500 kg (0.4 mm/s^2 at departure), tof guess 250 days, costates normalised
   (``lambda0=None``), Taylor tolerances 1e-8 / 1e-6. Each start is a random decision vector
   inside the UDP's bounds (``pygmo.population(prob, 1, seed=seed + i)`` as in the notebook, or
   numpy's generator with the same seeds when pygmo is absent), solved by MINPACK ``hybr``
   (``scipy.optimize.root``, ``tol=1e-8``, ``factor=1``, unit ``diag``, the dummy first residual
   of the notebook); a success is the notebook's criterion, every constraint within
   ``c_tol = 1e-6``. Both the notebook's analytic-gradient solver and its finite-difference one
   are tried; a path that raises is reported with its error and left out.
2. **esail**, cold (no guess): (a) the planar circle-to-circle ``min_time_transfer(1 au, 1.524
   au, a_c, "refined")``; (b) the 3-D rendezvous with Mars on its DE421 ephemeris,
   ``body_transfer("earth", "mars", date, a_c, "refined")``, on pykep's departure date
   (2001-02-04) and on 2032-03-01. a_c = 0.4 mm/s^2 is pykep's thrust over mass at departure;
   1 mm/s^2 is esail's reference case. The first call of the process is timed apart (it loads
   the compiled integrators); the planar solve is deterministic, so it is one start repeated
   ``--repeat`` times (median).

The problems are alike, not the same: pykep's thrust is constant and the spacecraft loses mass
(its acceleration grows to about 0.6 mm/s^2), while the E-sail's thrust falls as 1/r and needs no
propellant; so the flight times differ, and the table prints their ratio beside the cost ratio.

**pykep 3.0.1 as installed from the package index** fails at ``import pykep``: its wheel lacks
``pykep/trajopt/gym/tops/*.json`` (TOPS benchmark tables that ``pykep.trajopt.gym`` reads on
import). The worker checks for the missing files before importing and, if any are missing,
builds a temporary overlay of the installed package (directories recreated, every file a
symbolic link to the installed one, ``pykep.libs`` linked beside it for the extension's RPATH)
holding empty JSON tables ``{}`` under those names, and puts it first on ``sys.path``. Nothing
inside the installed package is changed; the TOPS gym problems are unusable in that run (not
used here). The output says whether the overlay was needed, and which files it supplied.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: pykep's notebook problem (pontryagin_cartesian_time.ipynb, "Solving in single shooting").
PYKEP_CASE = {"t0_mjd2000": 400.0, "T_max": 0.6, "Isp": 3000.0, "m0": 1500.0, "tof_guess_days": 250.0,
              "taylor_tolerance": 1e-8, "taylor_tolerance_var": 1e-6, "c_tol": 1e-6}
PYKEP_DATE = "2001-02-04"            # MJD2000 400 (UTC midnight; pykep's epoch has no time scale)
DATES = (PYKEP_DATE, "2032-03-01")
A_C_MM_S2 = (0.4, 1.0)               # pykep's T_max / m0 at departure; esail's reference case


# ----------------------------------------------------------------------------------------------
# The pykep side: runs in the pykep interpreter (no esail import).

def missing_pykep_data() -> tuple[Path, list[str]]:
    """The installed pykep package directory and the TOPS tables its gym reads but lacks."""
    import importlib.util

    spec = importlib.util.find_spec("pykep")       # locates the package without importing it
    if spec is None or not spec.submodule_search_locations:
        raise SystemExit("pykep is not installed in this interpreter (see --pykep-python)")
    pkg = Path(list(spec.submodule_search_locations)[0])
    gym_init = pkg / "trajopt" / "gym" / "__init__.py"
    names = re.findall(r'_load_tops_json\(\s*"([^"]+)"\s*\)', gym_init.read_text()) if gym_init.exists() else []
    return pkg, [n for n in names if not (pkg / "trajopt" / "gym" / "tops" / n).exists()]


def build_overlay(pkg: Path, missing: list[str], root: Path) -> None:
    """A symlink copy of the installed package under ``root`` with empty tables for ``missing``."""
    for dirpath, dirnames, filenames in os.walk(pkg):
        dirnames[:] = [d for d in dirnames if d != "__pycache__"]
        dest = root / "pykep" / Path(dirpath).relative_to(pkg)
        dest.mkdir(parents=True, exist_ok=True)
        for f in filenames:
            (dest / f).symlink_to(Path(dirpath) / f)
    libs = pkg.parent / "pykep.libs"                 # the extension's RPATH is $ORIGIN/../pykep.libs
    if libs.exists():
        (root / "pykep.libs").symlink_to(libs)
    tops = root / "pykep" / "trajopt" / "gym" / "tops"
    tops.mkdir(parents=True, exist_ok=True)
    for name in missing:
        (tops / name).write_text("{}")


def import_pykep(overlay_root: Path):
    """Import pykep, through an overlay when its data files are missing; returns (pk, note)."""
    pkg, missing = missing_pykep_data()
    note = "plain import"
    if missing:
        build_overlay(pkg, missing, overlay_root)
        sys.path.insert(0, str(overlay_root))
        note = (f"the installed wheel lacks pykep/trajopt/gym/tops/{{{', '.join(missing)}}}: imported through a "
                f"temporary symlink overlay of {pkg} holding empty tables under those names (installed files "
                f"untouched; the TOPS gym problems are unusable in this run)")
    import pykep as pk
    return pk, note


def make_problem(pk, pg):
    """The notebook's UDP and, when pygmo is present, its pygmo problem."""
    c = PYKEP_CASE
    udp = pk.trajopt.pontryagin_cartesian_time(
        source=pk.planet(pk.udpla.jpl_lp("earth")), target=pk.planet(pk.udpla.jpl_lp("mars")),
        tof_guess=c["tof_guess_days"], t0=pk.epoch(c["t0_mjd2000"]), lambda0=None, T_max=c["T_max"],
        Isp=c["Isp"], m0=c["m0"], L=pk.AU, MU=pk.MU_SUN, MASS=c["m0"], with_gradient=True,
        taylor_tolerance=c["taylor_tolerance"], taylor_tolerance_var=c["taylor_tolerance_var"])
    prob = None
    if pg is not None:
        prob = pg.problem(udp)
        prob.c_tol = c["c_tol"]
    return udp, prob


def random_start(udp, pg, prob, seed: int):
    """A random decision vector inside the UDP's bounds (the notebook's pygmo population of one)."""
    import numpy as np

    if pg is not None:
        return np.array(pg.population(prob, 1, seed=seed).champion_x)
    lb, ub = (np.array(b) for b in udp.get_bounds())
    return lb + (ub - lb) * np.random.default_rng(seed).random(lb.size)


def dense_jacobian(udp):
    """The notebook's dense Jacobian of the residuals from the UDP's sparse gradient."""
    import numpy as np

    sp = np.array(udp.gradient_sparsity())

    def jac(x):
        n = len(x)
        g = np.zeros((n, n))
        g[sp[:, 0], sp[:, 1]] = udp.gradient(x)
        return g
    return jac


class ParamCountFix:
    """pykep 3.0.1's dynamics cfunc called with all the parameters it declares (``nparams``).

    ``pontryagin_cartesian_time.gradient`` passes ``ta_var.pars[:2]`` to a compiled function
    that takes 3 (mu, c1, c2) and raises; this wrapper, set on the UDP instance in this process
    only, passes ``ta_var.pars[:nparams]`` instead.
    """

    def __init__(self, udp):
        self.fn, self.udp = udp.dyn_func, udp

    def __call__(self, inputs, pars=None):
        return self.fn(inputs, pars=self.udp.ta_var.pars[:self.fn.nparams])


#: The residual rows of the notebook's solve: its dummy zero, then the UDP's constraints.
ROWS = ("dummy", "x", "y", "z", "vx", "vy", "vz", "lambda_m", "norm")


def jacobian_check(udp, jac, x0) -> list:
    """max |J_analytic - J_fd| / max |J_fd| at ``x0``: over the costate columns, the tof's, its worst row."""
    import numpy as np

    def f(x):
        return np.array([0.0] + list(udp.fitness(x)[1:]))
    h, n = 1e-6, len(x0)
    fd = np.column_stack([(f(x0 + h * e) - f(x0 - h * e)) / (2 * h) for e in np.eye(n)])
    d = np.abs(jac(x0) - fd) / np.max(np.abs(fd))
    return [float(np.max(d[:, :-1])), float(np.max(d[:, -1])), ROWS[int(np.argmax(d[:, -1]))]]


def solve_start(udp, x0, jac):
    """One MINPACK hybr solve from ``x0`` as the notebook's ``my_solver``; (x, seconds)."""
    import numpy as np
    from scipy.optimize import root

    n = len(x0)

    def residual(x):
        return [0.0] + list(udp.fitness(x)[1:])
    t = time.perf_counter()
    res = root(residual, x0, method="hybr", tol=1e-8, jac=jac, options={"factor": 1.0, "diag": [1.0] * n})
    return np.asarray(res.x), time.perf_counter() - t


def multistart(udp, pg, prob, jac, starts: int, seed: int) -> dict:
    """``starts`` random starts; successes by the notebook's criterion (|ceq| <= c_tol)."""
    import numpy as np

    times, tofs, lam0 = [], [], []
    for i in range(starts):
        x, sec = solve_start(udp, random_start(udp, pg, prob, seed + i), jac)
        times.append(sec)
        ceq = np.asarray(udp.fitness(x)[1:])
        if np.all(np.isfinite(ceq)) and np.max(np.abs(ceq)) <= PYKEP_CASE["c_tol"]:
            tofs.append(float(x[-1]) * udp.TIME / 86400.0)
            lam0.append(float(x[7]))
    return {"starts": starts, "successes": len(tofs), "seconds": times, "tof_days": tofs, "lambda0": lam0}


def pykep_worker(starts: int, seed: int) -> dict:
    """Both solvers of the notebook on its problem; a path that raises is reported, not run."""
    import numpy as np

    with tempfile.TemporaryDirectory(prefix="pykep-overlay-") as tmp:
        pk, note = import_pykep(Path(tmp))
        try:
            import pygmo as pg
        except ImportError:
            pg = None
        udp, prob = make_problem(pk, pg)
        out = {"pykep": pk.__version__, "import": note, "starts_from": "pygmo.population" if pg else "numpy",
               "runs": {}}
        x0 = random_start(udp, pg, prob, seed)
        t = time.perf_counter()
        udp.fitness(x0)                                  # the first call is timed apart
        out["first_fitness_s"] = time.perf_counter() - t
        try:
            jac = dense_jacobian(udp)
            jac(x0)
            out["runs"]["analytic gradient"] = multistart(udp, pg, prob, jac, starts, seed)
        except Exception as exc:                          # noqa: BLE001 - pykep's error is the finding
            out["runs"]["analytic gradient"] = {"error": f"{type(exc).__name__}: {exc}"[:300]}
        out["runs"]["finite differences"] = multistart(udp, pg, prob, None, starts, seed)
        if "error" in out["runs"]["analytic gradient"]:
            fixed, _ = make_problem(pk, pg)
            fixed.dyn_func = ParamCountFix(fixed)
            jac = dense_jacobian(fixed)
            run = multistart(fixed, pg, prob, jac, starts, seed)
            run["jacobian_vs_fd"] = jacobian_check(fixed, jac, x0)
            out["runs"]["analytic gradient, parameter count fixed here"] = run
        out["tof_guess_bounds_days"] = [b[-1] * udp.TIME / 86400.0 for b in udp.get_bounds()]
        out["numpy"] = np.__version__
    return out


# ----------------------------------------------------------------------------------------------
# The esail side and the table: runs in esail's interpreter.

def esail_planar(a_c_mm_s2: float, repeat: int) -> dict:
    """The planar Earth-Mars circle-to-circle transfer, cold, ``repeat`` times (one start each)."""
    from esail.constants import AU, DAY, MM_S2
    from esail.transfer import min_time_transfer

    times, res = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        res = min_time_transfer(AU, 1.524 * AU, a_c_mm_s2 * MM_S2, "refined")
        times.append(time.perf_counter() - t)
    return {"method": f"esail planar circles, {a_c_mm_s2:g} mm/s^2", "starts": 1,
            "successes": int(res.success), "seconds": [statistics.median(times)],
            "tof_days": [res.tof / DAY] if res.success else [], "note": res.message}


def esail_body(date: str, a_c_mm_s2: float) -> dict:
    """The 3-D rendezvous with Mars on its DE421 ephemeris leaving Earth on ``date``, cold."""
    from esail.constants import MM_S2
    from esail.transfer.spatial.missions import body_transfer

    t = time.perf_counter()
    res = body_transfer("earth", "mars", date, a_c_mm_s2 * MM_S2, "refined")
    sec = time.perf_counter() - t
    return {"method": f"esail 3-D rendezvous {date}, {a_c_mm_s2:g} mm/s^2", "starts": 1,
            "successes": int(res.success), "seconds": [sec],
            "tof_days": [res.tof_days] if res.success else [], "note": res.message}


def run_worker(python: str, starts: int, seed: int) -> dict:
    """The pykep side in ``python`` (a child process of this run); its JSON, or why it failed."""
    cmd = [python, str(Path(__file__).resolve()), "--worker", "--starts", str(starts), "--seed", str(seed)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=1800)
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("{")]
    if proc.returncode != 0 or not lines:
        return {"failed": (proc.stderr.strip().splitlines() or ["no output"])[-1][:300]}
    return json.loads(lines[-1])


def pykep_rows(out: dict) -> list[dict]:
    """The worker's runs as table rows (an erroring path as a row with its error)."""
    rows = []
    for name, run in out["runs"].items():
        if "error" in run:
            rows.append({"method": f"pykep hybr, {name}", "starts": 0, "successes": 0, "seconds": [],
                         "tof_days": [], "note": run["error"]})
            continue
        tofs = run["tof_days"] or [math.nan]
        note = (f"successes' flight times {min(tofs):.4f}-{max(tofs):.4f} days; lambda0 >= 0 in "
                f"{sum(1 for lam in run['lambda0'] if lam >= 0.0)} of them (lambda0 enters the norm constraint only)")
        if "jacobian_vs_fd" in run:
            costate, tof, row = run["jacobian_vs_fd"]
            note += (f"; fixed Jacobian against central differences: costate columns {costate:.0e}, "
                     f"tof column {tof:.0e} (relative to its largest entry; worst in row {row})")
        rows.append({"method": f"pykep hybr, {name}", **{k: run[k] for k in ("starts", "successes", "seconds",
                                                                             "tof_days")}, "note": note})
    return rows


def print_table(rows: list[dict], base: dict) -> None:
    """method, starts, successes, time per start / success, flight time and the ratios to ``base``."""
    def per_success(r):
        return sum(r["seconds"]) / r["successes"] if r["successes"] else math.nan
    b_cost, b_tof = per_success(base), statistics.median(base["tof_days"])
    print("\n| method | starts | successes | per start [ms] | per success [ms] | flight time [days] | "
          "per success / esail's | flight time / esail's |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        per_start = statistics.fmean(r["seconds"]) * 1e3 if r["seconds"] else math.nan
        tof = statistics.median(r["tof_days"]) if r["tof_days"] else math.nan
        print(f"| {r['method']} | {r['starts']} | {r['successes']} | {per_start:.1f} | {per_success(r) * 1e3:.1f} | "
              f"{tof:.2f} | {per_success(r) / b_cost:.3f} | {tof / b_tof:.3f} |")
    print(f"\nesail's: '{base['method']}'")
    for r in rows:
        if r.get("note") and (not r["successes"] or r["method"].startswith("pykep")):
            print(f"- {r['method']}: {r['note']}")


def esail_rows(repeat: int, skip_3d: bool) -> list[dict]:
    """esail's cold starts (the process's first call timed apart)."""
    t = time.perf_counter()
    esail_planar(1.0, 1)
    print(f"esail: first call of the process (loads the compiled integrators): {time.perf_counter() - t:.2f} s")
    rows = [esail_planar(a, repeat) for a in A_C_MM_S2]
    if not skip_3d:
        rows += [esail_body(d, a) for d in DATES for a in A_C_MM_S2]
    return rows


def main() -> None:
    """Parse the options; the worker, or both sides and the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pykep-python", default=os.environ.get("PYKEP_PYTHON", sys.executable),
                    help="the interpreter that has pykep (default: $PYKEP_PYTHON or this one)")
    ap.add_argument("--starts", type=int, default=30, help="pykep's random starts per solver")
    ap.add_argument("--seed", type=int, default=0, help="seed of the first start (start i: seed + i)")
    ap.add_argument("--repeat", type=int, default=3, help="esail's planar cold starts (median)")
    ap.add_argument("--skip-3d", action="store_true", help="leave out esail's 3-D rendezvous")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        print(json.dumps(pykep_worker(args.starts, args.seed)))
        return
    print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, Python "
          f"{platform.python_version()}, load average {os.getloadavg()[0]:.1f}")
    rows = esail_rows(args.repeat, args.skip_3d)
    out = run_worker(args.pykep_python, args.starts, args.seed)
    if "failed" in out:
        print(f"pykep side not run ({args.pykep_python}): {out['failed']}")
    else:
        print(f"pykep {out['pykep']} ({args.pykep_python}): {out['import']}")
        print(f"pykep starts: {out['starts_from']} with seeds {args.seed}..{args.seed + args.starts - 1}; tof bounds "
              f"{out['tof_guess_bounds_days'][0]:.0f}-{out['tof_guess_bounds_days'][1]:.0f} days")
        rows += pykep_rows(out)
    ok = [r for r in rows if r["successes"] and r["method"].startswith("esail")]
    base = next((r for r in ok if PYKEP_DATE in r["method"] and "0.4 " in r["method"]), ok[0] if ok else None)
    if base is None:
        raise SystemExit("no esail case converged: no baseline for the ratios")
    print_table(rows, base)


if __name__ == "__main__":
    main()
