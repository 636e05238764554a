"""``esail transfer --case earth-mars`` end to end: process start to files written.

Run:  python bench/bench_cli.py [--repeat N] [--bytecode cached|none|both]

Times, each as the median of ``--repeat`` runs, interleaved so that load on the machine falls on
all of them alike:

* the command, ``esail transfer --case earth-mars --out DIR``, as a subprocess (the ``esail``
  script beside this interpreter), from the process start to its exit with the four files written;
* the floor of any esail process, ``python -c "import numpy, heyoka"``, as a subprocess;
* the same command run by a small driver that times its phases (interpreter start; imports and
  parsing up to the solve; the solve, ``esail.transfer.analysis.run``; the data files,
  ``write_tables``; the figures, ``write_figures``, matplotlib's import included; the rest:
  making and renaming the output directory, printing; the interpreter's exit);
* the bare solve in this process, ``min_time_transfer(1 au, 1.524 au, 1 mm/s^2, "refined")``:
  the first call (what the command does: its compiled integrators read from the disk cache) and
  the median of the calls after it (in memory).

Printed: the medians, the command as a multiple of the floor, what the command adds to the
floor, and the CPU time (user + system) of the command and of the floor (on a shared machine the
wall clock mostly measures the other processes; the CPU time much less so). Target (issue 18):
the command under 2.5 s on a quiet 2-core machine.

``--bytecode``: ``cached`` runs the subprocesses as an installed esail runs, with Python's
compiled bytecode kept between runs (in a cache folder of its own under the temporary directory,
``PYTHONPYCACHEPREFIX``, so that the source tree is not written; a first run, not timed, fills
it); ``none`` runs them with ``PYTHONDONTWRITEBYTECODE=1`` and no cache folder, so that every run
compiles esail's own modules from source (how this project's development machines are set up:
about 0.2 s more); ``both`` (default) does each.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

COMMAND = ["transfer", "--case", "earth-mars"]
FLOOR = [sys.executable, "-c", "import numpy, heyoka"]
TARGET_S = 2.5

# The driver: the command as ``esail`` runs it, with its phases timed by wrapping the three
# functions the command calls (they are looked up on their module when called).
DRIVER = r"""
import time
T0, STARTED = time.perf_counter(), time.time()
import json, sys
import esail.transfer.analysis as A
marks = {}
def timed(name, f):
    def wrapper(*args, **kwargs):
        t = time.perf_counter()
        marks.setdefault(name + "_at", t - T0)
        try:
            return f(*args, **kwargs)
        finally:
            marks[name] = time.perf_counter() - t
    return wrapper
A.run = timed("solve", A.run)
A.write_tables = timed("tables", A.write_tables)
A.write_figures = timed("figures", A.write_figures)
from esail.cli import console_main
rc = console_main()
marks["script"] = time.perf_counter() - T0
marks["started"], marks["ended"] = STARTED, time.time()
print("MARKS " + json.dumps(marks), flush=True)
sys.exit(rc)
"""


def _esail_script() -> list[str]:
    script = Path(sys.executable).with_name("esail")
    return [str(script)] if script.exists() else [sys.executable, "-m", "esail.cli"]


def _env(bytecode: str) -> dict[str, str]:
    env = dict(os.environ)
    env.pop("PYTHONPYCACHEPREFIX", None)
    if bytecode == "cached":
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = str(Path(tempfile.gettempdir()) / "esail-bench-pycache")
    else:
        env["PYTHONDONTWRITEBYTECODE"] = "1"
    return env


def _cpu_children() -> float:
    use = resource.getrusage(resource.RUSAGE_CHILDREN)
    return use.ru_utime + use.ru_stime


def _run(argv: list[str], env: dict[str, str]) -> tuple[float, str, float, float, float]:
    """Wall time, stdout, CPU time (user + system, all its threads), start and end (time.time())
    of one subprocess."""
    cpu, t, started = _cpu_children(), time.perf_counter(), time.time()
    out = subprocess.run(argv, env=env, capture_output=True, text=True)
    wall, ended = time.perf_counter() - t, time.time()
    if out.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} failed ({out.returncode}):\n{out.stderr}")
    return wall, out.stdout, _cpu_children() - cpu, started, ended


def _phases(run: tuple) -> dict[str, float]:
    _, stdout, _, started, ended = run
    marks = json.loads(next(line for line in stdout.splitlines() if line.startswith("MARKS "))[6:])
    done = marks["solve"] + marks["tables"] + marks["figures"]
    return {"interpreter start": marks["started"] - started, "imports and parsing": marks["solve_at"],
            "solve": marks["solve"], "data files": marks["tables"], "figures (matplotlib import included)":
            marks["figures"], "rest (output directory, print)": marks["script"] - marks["solve_at"] - done,
            "interpreter exit": ended - marks["ended"]}


def measure(bytecode: str, repeat: int, work: Path) -> dict[str, object]:
    """Time the command, the floor and the driver ``repeat`` times each, interleaved."""
    env = _env(bytecode)
    command = _esail_script() + COMMAND
    for argv in (FLOOR, command + ["--out", str(work / "warm")]):  # fill the caches; not timed
        _run(argv, env)
    totals, floors, cpus, phases = [], [], [], []
    for i in range(repeat):
        wall, _, cpu_floor, _, _ = _run(FLOOR, env)
        floors.append(wall)
        wall, _, cpu, _, _ = _run(command + ["--out", str(work / f"cmd{i}")], env)
        totals.append(wall)
        cpus.append((cpu, cpu_floor))
        phases.append(_phases(_run([sys.executable, "-c", DRIVER, *COMMAND, "--out", str(work / f"drv{i}")], env)))
    for name in ("summary.json", "history.csv", "trajectory.png", "diagnostics.png"):
        assert (work / "cmd0" / name).stat().st_size > 0, name
    return {"command": totals, "floor": floors, "cpu": [c for c, _ in cpus], "cpu floor": [f for _, f in cpus],
            "phases": {k: [p[k] for p in phases] for k in phases[0]}}


def in_process_solve(repeat: int) -> tuple[float, float]:
    """The bare solve in this process: the first call, and the median of ``repeat`` after it."""
    from esail.constants import AU, MM_S2
    from esail.transfer import min_time_transfer

    times = []
    for _ in range(repeat + 1):
        t = time.perf_counter()
        res = min_time_transfer(1.0 * AU, 1.524 * AU, 1.0 * MM_S2, "refined")
        times.append(time.perf_counter() - t)
        assert res.success, res.message
    return times[0], statistics.median(times[1:])


def report(bytecode: str, m: dict[str, object], solve: tuple[float, float]) -> None:
    """Print one mode's medians, ratios and breakdown."""
    med = statistics.median
    total, floor = med(m["command"]), med(m["floor"])
    print(f"\n-- bytecode {bytecode}: medians of {len(m['command'])} runs [s]")
    print(f"  esail {' '.join(COMMAND)}   {total:6.3f}   (min {min(m['command']):.3f}, max {max(m['command']):.3f})"
          f"   target < {TARGET_S} s: {'met' if total < TARGET_S else 'NOT met'}")
    print(f"  floor: python -c 'import numpy, heyoka'   {floor:6.3f}")
    print(f"  command / floor   {total / floor:6.2f}x;  command - floor   {total - floor:6.3f} s")
    cpu, cpu_floor = med(m["cpu"]), med(m["cpu floor"])
    print(f"  CPU time (user + system, all threads; less sensitive to load than the wall clock): "
          f"command {cpu:.3f}, floor {cpu_floor:.3f}, ratio {cpu / cpu_floor:.2f}x")
    print(f"  bare solve in process: first call {solve[0]:.3f}, later calls {solve[1]:.3f}"
          f"   (command / first solve {total / solve[0]:.1f}x)")
    print("  breakdown (the driver's runs):")
    phases = m["phases"]
    for name, values in phases.items():
        print(f"    {name:38s} {med(values):6.3f}")
    print(f"    {'sum':38s} {sum(med(v) for v in phases.values()):6.3f}")


def main() -> None:
    """Parse the options, measure, print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5, help="runs of each (median)")
    ap.add_argument("--bytecode", choices=("cached", "none", "both"), default="both")
    args = ap.parse_args()
    modes = ("cached", "none") if args.bytecode == "both" else (args.bytecode,)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"bench_cli  {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC  "
          f"python {platform.python_version()}  {os.cpu_count()} CPUs  load average {load:.2f}")
    solve = in_process_solve(args.repeat)
    work = Path(tempfile.mkdtemp(prefix="esail-bench-cli-"))
    try:
        for mode in modes:
            report(mode, measure(mode, args.repeat, work), solve)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"\nload average at the end {load:.2f}")


if __name__ == "__main__":
    main()
