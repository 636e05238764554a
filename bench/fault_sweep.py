"""A Monte Carlo sweep on a LocalCluster with a worker process killed at a fixed interval.

Runs ``esail sweep`` (target ``design``, Monte Carlo over the solar-wind pressure) as a user
would, in a subprocess with ``--workers N``, and SIGKILLs one of its worker processes every
``--kill-every`` seconds, from the moment the first part file is saved (the cluster is up) until
the sweep ends (the cluster's nanny restarts the worker). Then it counts,
from the part files the sweep saved, the points lost (ids never saved) and the points saved twice
(ids in more than one row), and compares the final table with the one of ``esail sweep --serial``.

    .venv/bin/python bench/fault_sweep.py                  # 10^5 points, a kill every 10 s
    .venv/bin/python bench/fault_sweep.py --points 20000 --kill-every 2

Prints one line per figure; exit status 0 when lost = twice = 0 and the tables are equal.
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
    """The ``esail`` entry point of the interpreter running this script."""
    return [sys.executable, "-c", "import sys; from esail.cli import main; sys.exit(main())"]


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


def run(points: int, kill_every: float, workers: int, directory: Path, seed: int = 0) -> dict[str, object]:
    """Run the faulty sweep and the serial reference in ``directory``; return the figures."""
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
                next_kill = time.monotonic() + kill_every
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
    ap.add_argument("--dir", type=Path, default=None, help="where to keep the sweeps (default: a temporary one)")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        directory = args.dir or Path(tmp)
        directory.mkdir(parents=True, exist_ok=True)
        fig = run(args.points, args.kill_every, args.workers, directory)
    for k, v in fig.items():
        print(f"{k:20s} {v}")
    ok = fig["exit_status"] == 0 and fig["points_lost"] == 0 and fig["points_saved_twice"] == 0 \
        and fig["table_equals_serial"]
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
