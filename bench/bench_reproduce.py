"""Where the wall time of ``esail reproduce`` goes: one run of the whole report on the pool, each
task's span and CPU, each worker's start and idle time, and the report's writing.

Prints a table of the pool's tasks (in the order they started: worker, start, end, wall and CPU
seconds), the workers' start (process start and imports, from the pool's creation to the end of
the initializer), their idle time, and the totals: wall, CPU (this process and its children) and
the ratios against the two bounds the run cannot beat, the CPU spread over the workers and the
longest task. Timings only: the report's numbers are compared with ``--compare DIR`` (a report
written by another run, e.g. of another commit), which checks ``numbers.csv`` and
``invariants.csv`` byte for byte and the figures' PNG bytes.

    python bench/bench_reproduce.py [--workers 2] [--paper all] [--out DIR] [--compare DIR]
"""

from __future__ import annotations

import argparse
import filecmp
import resource
import shutil
import sys
import tempfile
import time
from pathlib import Path


def _cpu() -> tuple[float, float]:
    """(this process, its reaped children): user + system CPU seconds."""
    own, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime, kids.ru_utime + kids.ru_stime


def _table(trace: list, t0: float, t_end: float) -> None:
    pids = sorted({s.pid for s in trace}, key=lambda p: min(s.start for s in trace if s.pid == p))
    print(f"{'task':<78} {'w':>2} {'start':>6} {'end':>6} {'wall':>6} {'cpu':>6}")
    for s in sorted(trace, key=lambda s: s.start):
        print(f"{s.task[:78]:<78} {pids.index(s.pid):>2} {s.start - t0:6.1f} {s.end - t0:6.1f} "
              f"{s.end - s.start:6.1f} {s.cpu:6.1f}")
    print()
    for w, pid in enumerate(pids):
        spans = [s for s in trace if s.pid == pid]
        ready, busy = spans[0].ready - t0, sum(s.end - s.start for s in spans)
        last = max(s.end for s in spans) - t0
        print(f"worker {w}: ready at {ready:5.1f} s (process start and imports), busy {busy:6.1f} s, "
              f"cpu {sum(s.cpu for s in spans):6.1f} s, idle {last - ready - busy:5.1f} s between tasks, "
              f"done at {last:6.1f} s, then idle {t_end - t0 - last:5.1f} s")


def _compare(out: Path, ref: Path) -> bool:
    same = True
    for name in ("numbers.csv", "invariants.csv"):
        ok = filecmp.cmp(out / name, ref / name, shallow=False)
        print(f"{name}: {'identical' if ok else 'DIFFERS'}")
        same &= ok
    figs = sorted(p.name for p in (out / "figures").glob("*.png"))
    ref_figs = sorted(p.name for p in (ref / "figures").glob("*.png"))
    differ = [n for n in figs if n in ref_figs and not filecmp.cmp(out / "figures" / n, ref / "figures" / n, False)]
    print(f"figures: {len(figs)} here, {len(ref_figs)} there, {len(differ)} with other bytes {differ[:6]}")
    return same and figs == ref_figs and not differ


def main() -> int:
    """Run the report once on the pool and print where its time went.

    Returns
    -------
    int
        0, or 1 when ``--compare`` finds another ``numbers.csv`` or ``invariants.csv``.
    """
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--paper", default="all")
    ap.add_argument("--out", type=Path, default=None, help="keep the report here (replaced)")
    ap.add_argument("--compare", type=Path, default=None, help="a report to compare the CSV files and figures with")
    args = ap.parse_args()
    c_start = time.perf_counter()
    from esail.papers import PAPER_KEYS, run_report, write_report

    keys = list(PAPER_KEYS) if args.paper == "all" else [args.paper.upper()]
    t_import = time.perf_counter() - c_start
    trace: list = []
    t0 = time.perf_counter()
    report = run_report(keys, workers=args.workers, trace=trace)
    t_run = time.perf_counter()
    out = Path(tempfile.mkdtemp(prefix="bench-reproduce-")) if args.out is None else args.out
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    write_report(report, out)
    t_write = time.perf_counter()
    own, kids = _cpu()
    if trace:
        _table(trace, t0, t_run)
    longest = max((s.end - s.start for s in trace), default=float("nan"))
    wall = t_write - c_start
    print(f"\nimport of esail.papers here {t_import:.1f} s; the pool's run {t_run - t0:.1f} s; writing "
          f"{t_write - t_run:.1f} s; wall {wall:.1f} s")
    print(f"CPU: this process {own:.1f} s, the workers {kids:.1f} s, in all {own + kids:.1f} s; the tasks "
          f"{sum(s.cpu for s in trace):.1f} s")
    print(f"wall / (CPU / workers) = {wall / ((own + kids) / args.workers):.2f}; wall / longest task = "
          f"{wall / longest:.2f}; failed parts: {report.failed_parts or 'none'}")
    ok = _compare(out, args.compare) if args.compare is not None else True
    if args.out is None:
        shutil.rmtree(out)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
