"""The fuzzing of the scenario loader, every subcommand and the public API, at 2.5 times its
default size (over 10^4 generated inputs), counted from hypothesis' own statistics.

    .venv/bin/python -m pytest -m slow tests/test_fuzz_scale.py -s

runs ``tests/test_fuzz.py``, ``tests/test_fuzz_commands.py`` and ``tests/test_api_hardening.py``
in a subprocess with ``ESAIL_FUZZ_SCALE=2.5`` and prints the count. Any traceback, any example
past its hypothesis deadline (the no-hang rule) or a run past the overall limit fails it.
"""

import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FILES = ["tests/test_fuzz.py", "tests/test_fuzz_commands.py", "tests/test_api_hardening.py"]
SCALE = "2.5"
HANG_S = 3600  # the whole run; each example has its own hypothesis deadline


def count_examples(statistics: str) -> int:
    """Sum the passing and failing examples over every test and phase of ``--hypothesis-show-statistics``."""
    return sum(int(p) + int(f) for p, f in
               re.findall(r"(\d+) passing(?: examples?)?, (\d+) failing", statistics))


def test_count_examples_reads_the_statistics():
    text = ("  - during generate phase (1.2 seconds):\n    - 600 passing examples, 0 failing examples, 3 invalid\n"
            "  - during reuse phase (0.0 seconds):\n    - 1 passing example, 1 failing example, 0 invalid\n")
    assert count_examples(text) == 602


@pytest.mark.slow
def test_fuzzing_at_scale():
    env = {**os.environ, "ESAIL_FUZZ_SCALE": SCALE}
    t0 = time.monotonic()
    # -n 0: in one process, so that hypothesis' statistics are printed where count_examples reads them
    proc = subprocess.run([sys.executable, "-m", "pytest", *FILES, "-q", "-n", "0", "-p", "no:cacheprovider",
                           "-m", "not slow", "--hypothesis-show-statistics"], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=HANG_S)
    n = count_examples(proc.stdout)
    failed = re.findall(r"^(?:FAILED|ERROR) \S+", proc.stdout, flags=re.M)
    print(f"\nfuzzing at scale {SCALE}: {n} generated inputs over {len(FILES)} files in {time.monotonic() - t0:.0f} s; "
          f"pytest exit status {proc.returncode}" + (f", {len(failed)} failed: {', '.join(failed)}" if failed else ""))
    if proc.returncode != 0:
        print(proc.stdout)  # the falsifying examples, for the one who fixes them
    assert proc.returncode == 0, proc.stdout[-5000:]
    assert "Traceback" not in proc.stderr
    assert "RuntimeWarning" not in proc.stdout + proc.stderr  # also those pytest's filter does not make errors
    assert n >= 10_000
