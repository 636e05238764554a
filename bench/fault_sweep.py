"""A Monte Carlo sweep on a LocalCluster with a worker process killed at a fixed interval.

Runs ``esail sweep`` (target ``design``, Monte Carlo over the solar-wind pressure) as a user
would, in a subprocess with ``--workers N``, and SIGKILLs one of its worker processes every
``--kill-every`` seconds, from the moment the first part file is saved (the cluster is up) until
the sweep ends (the cluster's nanny restarts the worker). Then it counts,
from the part files the sweep saved, the points lost (ids never saved) and the points saved twice
(ids in more than one row), and compares the final table with the one of ``esail sweep --serial``.

    .venv/bin/python bench/fault_sweep.py                  # 10^5 points, a kill every 10 s
    .venv/bin/python bench/fault_sweep.py --points 20000 --kill-every 2

``--interrupt`` instead sends Ctrl-C (SIGINT to the process group, as a terminal does) once
``--parts`` part files are saved, then re-runs the same command into the same directory and
counts the points the re-run computed (rows of the parts it added), against an uninterrupted run:

    .venv/bin/python bench/fault_sweep.py --interrupt --points 200000

Prints one line per figure; exit status 0 when the checks hold (lost = twice = 0, tables equal;
for --interrupt also: exit 130 with one line, no worker left, only the missing points computed).
This is a fault-injection check, not a timed benchmark: the seconds are printed for information.
"""

from __future__ import annotations

import argparse
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Mapping

SCENARIO = """analysis = "sweep"
target = "design"
[fixed]
N = 100
L_km = 20.0
mass_kg = 200.0
V_kv = 25.0
[monte_carlo]
samples = {points}
params.p_dyn_npa = {{ dist = "lognormal", median = 1.84, sigma = 0.55 }}
[run]
seed = 1
"""


def esail_command() -> list[str]:
    """The ``esail`` entry point of the interpreter running this script, with SIGINT handled as in a
    terminal session. A shell that starts a job in the background (``cmd &``, as a CI runner or
    ``nohup ... &`` may) sets SIGINT to be ignored for it, every process below inherits that, and
    Python then installs no KeyboardInterrupt handler: the Ctrl-C these checks send would be
    ignored (the tests failed that way when the suite ran in the background)."""
    return [sys.executable, "-c", "import signal, sys; signal.signal(signal.SIGINT, signal.default_int_handler); "
                                  "from esail.cli import main; sys.exit(main())"]


def worker_pids(parent: int) -> list[int]:
    """Worker processes of the LocalCluster started by process ``parent`` (multiprocessing spawns)."""
    import psutil

    try:
        children = psutil.Process(parent).children(recursive=True)
    except psutil.NoSuchProcess:
        return []
    pids = []
    for c in children:
        try:
            if "spawn_main" in " ".join(c.cmdline()):
                pids.append(c.pid)
        except psutil.Error:
            continue
    return pids


def count_parts(out: Path) -> tuple[int, int]:
    """(rows saved, distinct point ids saved) over ``out/parts``."""
    import pandas as pd

    ids = [pd.read_parquet(p, columns=["point_id"])["point_id"] for p in sorted((out / "parts").glob("part-*.parquet"))]
    allids = pd.concat(ids) if ids else pd.Series([], dtype=int)
    return len(allids), int(allids.nunique())


def start_sweep(scenario: Path, out: Path, *options: str) -> subprocess.Popen:
    """``esail sweep SCENARIO --quiet --out OUT OPTIONS`` in its own process group."""
    return subprocess.Popen(esail_command() + ["sweep", str(scenario), "--quiet", "--out", str(out), *options],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)


def n_parts(out: Path) -> int:
    return len(list((out / "parts").glob("part-*.parquet"))) if (out / "parts").is_dir() else 0


def interrupt(proc: subprocess.Popen, hang_s: float = 60.0) -> dict[str, object]:
    """Ctrl-C to ``proc``'s process group; wait for it; what it printed and left running."""
    import psutil

    workers = [c.pid for c in psutil.Process(proc.pid).children(recursive=True)]
    t0 = time.monotonic()
    os.killpg(proc.pid, signal.SIGINT)
    try:
        stdout, stderr = proc.communicate(timeout=hang_s)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        stdout, stderr = proc.communicate()
    exit_s = time.monotonic() - t0
    deadline = time.monotonic() + 5.0  # a worker may take a moment to see its parent gone
    left = workers
    while left and time.monotonic() < deadline:
        left = [p for p in left if psutil.pid_exists(p) and psutil.Process(p).status() != psutil.STATUS_ZOMBIE]
        time.sleep(0.1)
    lines = [line for line in (stdout + stderr).splitlines() if line.strip()]
    return {"exit_status": proc.returncode, "exit_after_s": round(exit_s, 2), "lines": lines,
            "processes_left": len(left), "processes_before": len(workers)}


def run_interrupted(points: int, parts: int, workers: int, directory: Path) -> dict[str, object]:
    """Interrupt a sweep once ``parts`` parts are saved, resume it, compare with an uninterrupted run."""
    import pandas as pd

    from esail.sweep import read_table

    scenario = directory / "mc.toml"
    scenario.write_text(SCENARIO.format(points=points))
    out, ref = directory / "interrupted", directory / "uninterrupted"
    proc = start_sweep(scenario, out, "--workers", str(workers), "--batch-size", str(max(1, points // 200)))
    while proc.poll() is None and n_parts(out) < parts:
        time.sleep(0.02)
    fig = interrupt(proc)
    leftovers = sorted(p.name for p in out.rglob("*") if p.name.startswith(".") or p.name.startswith("table"))
    before = {p.name for p in (out / "parts").glob("part-*.parquet")}
    _, saved_distinct = count_parts(out)
    t0 = time.monotonic()
    again = start_sweep(scenario, out, "--workers", str(workers), "--batch-size", str(max(1, points // 200)))
    stdout, stderr = again.communicate()
    resume_s = time.monotonic() - t0
    added = [p for p in (out / "parts").glob("part-*.parquet") if p.name not in before]
    computed = sum(len(pd.read_parquet(p, columns=["point_id"])) for p in added)
    rows, distinct = count_parts(out)
    t1 = time.monotonic()
    full = start_sweep(scenario, ref, "--workers", str(workers), "--batch-size", str(max(1, points // 200)))
    full.communicate()
    full_s = time.monotonic() - t1
    equal = False
    if again.returncode == 0 and full.returncode == 0:
        a, _ = read_table(out / "table.parquet")
        b, _ = read_table(ref / "table.parquet")
        equal = a.equals(b)
    return {"points": points, "workers": workers, "interrupt_exit_status": fig["exit_status"],
            "interrupt_exit_after_s": fig["exit_after_s"], "interrupt_output": " | ".join(fig["lines"]),
            "worker_processes_left": fig["processes_left"], "files_half_written": len(leftovers),
            "points_saved_before_resume": saved_distinct, "resume_summary": stdout.strip() or stderr.strip(),
            "points_computed_by_resume": computed, "points_missing_before_resume": points - saved_distinct,
            "points_lost": points - distinct, "points_saved_twice": rows - distinct,
            "table_equals_uninterrupted": equal, "resume_wall_s": round(resume_s, 1),
            "uninterrupted_wall_s": round(full_s, 1)}


def run(points: int, kill_every: float, workers: int, directory: Path, seed: int = 0) -> dict[str, object]:
    """Run the faulty sweep and the serial reference in ``directory``; return the figures.

    A worker is killed as soon as the first part is saved, then every ``kill_every`` seconds: so at
    least one is killed however fast the machine finishes the rest (with the first kill 10 s after
    the first part, a fast run could end before any)."""
    import pandas as pd

    from esail.sweep import read_table

    scenario = directory / "mc.toml"
    scenario.write_text(SCENARIO.format(points=points))
    out, ref = directory / "faulty", directory / "serial"
    chooser = random.Random(seed)
    t0 = time.monotonic()
    proc = subprocess.Popen(esail_command() + ["sweep", str(scenario), "--workers", str(workers), "--quiet",
                                               "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    kills = 0
    next_kill = None
    while proc.poll() is None:
        time.sleep(0.05)
        if next_kill is None:
            if (out / "parts").is_dir() and any((out / "parts").glob("part-*.parquet")):
                next_kill = time.monotonic()
        elif time.monotonic() >= next_kill:
            pids = worker_pids(proc.pid)
            if pids:
                try:
                    os.kill(chooser.choice(pids), signal.SIGKILL)
                    kills += 1
                except ProcessLookupError:
                    pass
            next_kill += kill_every
    stdout, stderr = proc.communicate()
    wall = time.monotonic() - t0
    t1 = time.monotonic()
    serial = subprocess.run(esail_command() + ["sweep", str(scenario), "--serial", "--quiet", "--out", str(ref)],
                            capture_output=True, text=True)
    serial_wall = time.monotonic() - t1
    rows, distinct = count_parts(out) if (out / "parts").is_dir() else (0, 0)
    equal = False
    if proc.returncode == 0 and serial.returncode == 0:
        a, _ = read_table(out / "table.parquet")
        b, _ = read_table(ref / "table.parquet")
        try:
            pd.testing.assert_frame_equal(a, b, check_exact=True)
            equal = True
        except AssertionError:
            equal = False
    return {"points": points, "workers": workers, "kill_every_s": kill_every, "workers_killed": kills,
            "exit_status": proc.returncode, "summary": stdout.strip() or stderr.strip(),
            "points_lost": points - distinct, "points_saved_twice": rows - distinct, "table_equals_serial": equal,
            "wall_s": round(wall, 1), "serial_wall_s": round(serial_wall, 1)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=100_000)
    ap.add_argument("--kill-every", type=float, default=10.0, help="seconds between two worker kills")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--interrupt", action="store_true", help="Ctrl-C and resume instead of killing workers")
    ap.add_argument("--parts", type=int, default=40, help="--interrupt: part files saved before the Ctrl-C")
    ap.add_argument("--dir", type=Path, default=None, help="where to keep the sweeps (default: a temporary one)")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        directory = args.dir or Path(tmp)
        directory.mkdir(parents=True, exist_ok=True)
        if args.interrupt:
            fig = run_interrupted(args.points, args.parts, args.workers, directory)
        else:
            fig = run(args.points, args.kill_every, args.workers, directory)
    for k, v in fig.items():
        print(f"{k:28s} {v}")
    return 0 if ok(fig) else 1


def ok(fig: Mapping[str, object]) -> bool:
    """Whether the figures of :func:`run` or :func:`run_interrupted` show no fault."""
    if "interrupt_exit_status" in fig:
        return (fig["interrupt_exit_status"] == 130 and fig["interrupt_output"] == "esail: interrupted"
                and fig["worker_processes_left"] == 0 and fig["files_half_written"] == 0
                and fig["points_computed_by_resume"] == fig["points_missing_before_resume"]
                and fig["points_lost"] == 0 and fig["points_saved_twice"] == 0 and bool(fig["table_equals_uninterrupted"]))
    return (fig["exit_status"] == 0 and fig["points_lost"] == 0 and fig["points_saved_twice"] == 0
            and bool(fig["table_equals_serial"]))


if __name__ == "__main__":
    sys.exit(main())
