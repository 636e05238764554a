"""Faults, tried as a user meets them: Ctrl-C, killed workers, damaged part files, outputs that
cannot be written (a file in the way, a path under a file, the disk full).

Each must end in one line and a known exit status, with nothing half-written and no process
left behind. The seconds are printed by ``bench/fault_sweep.py``; no test asserts a duration
(the limits below only stop a hung run).
"""

import importlib.util
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from esail.cli import main
from esail.sweep import read_table

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("fault_sweep", ROOT / "bench" / "fault_sweep.py")
fault_sweep = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(fault_sweep)

THRUST = """analysis = "sweep"
target = "thrust"
[fixed]
model = "refined"
[grid]
alpha_n_deg = { start = 0.0, stop = 90.0, num = 10 }
r_au = [1.0, 2.0]
"""


def _lines(text):
    return [line for line in text.splitlines() if line.strip()]


def _one_error_line(capsys, *expected):
    err = _lines(capsys.readouterr().err)
    assert len(err) == 1 and err[0].startswith("esail: error:"), err
    for e in expected:
        assert e in err[0], err[0]
    return err[0]


def _scenario(tmp_path, text=THRUST):
    p = tmp_path / "s.toml"
    p.write_text(text)
    return p


# --- damaged part files ------------------------------------------------------------------
@pytest.mark.parametrize("damage", ["truncated", "garbage", "foreign rows"])
def test_a_damaged_part_is_named_in_the_summary_and_recomputed(tmp_path, capsys, damage):
    out = tmp_path / "o"
    argv = ["sweep", str(_scenario(tmp_path)), "--serial", "--quiet", "--batch-size", "5", "--out", str(out)]
    assert main(argv) == 0
    first = capsys.readouterr().out
    assert "damaged part" not in first
    full, _ = read_table(out / "table.parquet")
    part = sorted((out / "parts").glob("part-*.parquet"))[1]
    data = part.read_bytes()
    if damage == "truncated":
        part.write_bytes(data[: len(data) // 2])
    elif damage == "garbage":
        part.write_bytes(os.urandom(len(data)))
    else:  # a readable Parquet file whose rows are not points of this sweep
        pd.DataFrame({"point_id": [10**6], "success": [True], "status": [0], "message": [""]}).to_parquet(part)
    assert main(argv) == 0
    summary = capsys.readouterr().out
    assert f"1 damaged part file recomputed ({part.name})" in summary, summary
    assert "15 resumed" in summary
    again, _ = read_table(out / "table.parquet")
    pd.testing.assert_frame_equal(again, full)
    assert not part.exists()
    assert len(list((out / "parts").glob("part-*.parquet"))) == 4


def test_a_damaged_manifest_is_one_line(tmp_path, capsys):
    out = tmp_path / "o"
    argv = ["sweep", str(_scenario(tmp_path)), "--serial", "--quiet", "--out", str(out)]
    assert main(argv) == 0
    capsys.readouterr()
    (out / "sweep.json").write_bytes(b"\x00garbage{")
    assert main(argv) == 2
    _one_error_line(capsys, "sweep.json is damaged")


# --- output paths that cannot be used ----------------------------------------------------
def _thrust_argv(out):
    return ["thrust", "--num", "5", "--out", str(out)]


def _dnko_argv(out):
    return ["dnko", "--r-au", "1", "--psi-deg", "80", "--type2", "--out", str(out)]


def _sweep_argv(tmp_path, out):
    return ["sweep", str(_scenario(tmp_path)), "--serial", "--quiet", "--batch-size", "1", "--out", str(out)]


def _reproduce_argv(out):
    return ["reproduce", "--paper", "ATT", "--quiet", "--out", str(out)]


def _commands(tmp_path, out):
    return {"thrust": _thrust_argv(out), "dnko": _dnko_argv(out), "sweep": _sweep_argv(tmp_path, out),
            "reproduce": _reproduce_argv(out)}


@pytest.fixture
def no_report(monkeypatch):
    """``esail reproduce`` must refuse a bad --out before it computes anything."""
    import esail.papers

    def refuse(*args, **kwargs):
        raise AssertionError("the report was computed before the output path was checked")

    monkeypatch.setattr(esail.papers, "run_report", refuse)


@pytest.mark.parametrize("command", ["thrust", "dnko", "sweep", "reproduce"])
def test_a_file_where_the_output_directory_should_be(tmp_path, capsys, command, no_report):
    f = tmp_path / "file"
    f.write_text("x")
    assert main(_commands(tmp_path, f)[command]) == 2
    _one_error_line(capsys, f"out = {str(f)!r}: exists and is not a directory")
    assert f.read_text() == "x"
    assert sorted(p.name for p in tmp_path.iterdir() if p.name != "s.toml") == ["file"]


@pytest.mark.parametrize("command", ["thrust", "dnko", "sweep", "reproduce"])
def test_an_output_path_under_a_regular_file(tmp_path, capsys, command, no_report):
    f = tmp_path / "file"
    f.write_text("x")
    out = f / "sub" / "o"
    assert main(_commands(tmp_path, out)[command]) == 2
    _one_error_line(capsys, "lies under", "a regular file")
    assert f.read_text() == "x"


@pytest.fixture
def tiny_fs(tmp_path):
    """A 64 KiB tmpfs (the disk-full case); skipped where the platform refuses the mount."""
    where = tmp_path / "tiny"
    where.mkdir()
    if not hasattr(os, "geteuid") or os.geteuid() != 0 or shutil.which("mount") is None:
        pytest.skip("mounting a small tmpfs needs root and mount(8)")
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(where)], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip(f"the platform refused a tmpfs mount: {r.stderr.strip()}")
    try:
        yield where
    finally:
        subprocess.run(["umount", str(where)], check=False)


def _fill(directory):
    """Fill the file system of ``directory`` to the last byte."""
    fd = os.open(directory / "filler", os.O_WRONLY | os.O_CREAT)
    try:
        for chunk in (b"\0" * 4096, b"\0"):
            try:
                while True:
                    os.write(fd, chunk)
            except OSError:
                pass
    finally:
        os.close(fd)


def _left(directory):
    return sorted(str(p.relative_to(directory)) for p in directory.rglob("*") if not p.name.startswith("filler"))


@pytest.mark.parametrize("command", ["thrust", "dnko", "reproduce"])
def test_disk_full_leaves_nothing(tmp_path, capsys, command, tiny_fs, monkeypatch):
    if command == "reproduce":  # the writing, not minutes of computing: an empty report
        import esail.papers
        from esail.papers import Report

        monkeypatch.setattr(esail.papers, "run_report", lambda keys, on_part=None, workers=None: Report([]))
    _fill(tiny_fs)
    out = tiny_fs / "o"
    code = main(_commands(tmp_path, out)[command])
    assert code == 1
    _one_error_line(capsys, f"out = {str(out)!r}", "No space left on device")
    assert _left(tiny_fs) == []


def test_sweep_disk_full_mid_way_keeps_only_whole_parts(tmp_path, capsys, tiny_fs):
    out = tiny_fs / "o"
    argv = _sweep_argv(tmp_path, out)
    assert main(argv) == 1  # 20 one-point parts of a few KiB each do not fit in 64 KiB
    _one_error_line(capsys, "cannot write", "No space left on device")
    left = _left(tiny_fs)
    assert "o/table.parquet" not in left and "o/table.csv" not in left
    assert not [p for p in left if Path(p).name.startswith(".")], left
    parts = sorted(out.glob("parts/part-*.parquet"))
    assert 0 < len(parts) < 20
    for p in parts:  # every part saved is whole
        assert len(pd.read_parquet(p)) == 1
    # with space again, the same command finishes from the parts it kept
    shutil.move(str(out), str(tmp_path / "o"))
    argv[-1] = str(tmp_path / "o")
    assert main(argv) == 0
    assert f"{len(parts)} resumed" in capsys.readouterr().out


# --- Ctrl-C ------------------------------------------------------------------------------
def _design_scenario(tmp_path, points):
    p = tmp_path / "mc.toml"
    p.write_text(fault_sweep.SCENARIO.format(points=points))
    return p


@pytest.mark.slow  # a cluster start: 6-30 s on 2 cores
def test_ctrl_c_during_a_sweep_on_a_local_cluster(tmp_path):
    """SIGINT to the process group, as a terminal sends it, once the cluster is computing."""
    out = tmp_path / "o"
    proc = fault_sweep.start_sweep(_design_scenario(tmp_path, 10**6), out, "--workers", "2", "--batch-size", "2000")
    deadline = time.monotonic() + 120
    while proc.poll() is None and fault_sweep.n_parts(out) < 2 and time.monotonic() < deadline:
        time.sleep(0.02)
    assert proc.poll() is None, proc.communicate()
    fig = fault_sweep.interrupt(proc)
    assert fig["exit_status"] == 130
    assert fig["lines"] == ["esail: interrupted"]
    assert fig["processes_before"] >= 2 and fig["processes_left"] == 0
    assert not (out / "table.parquet").exists() and not (out / "table.csv").exists()
    assert not [p.name for p in out.rglob(".*")]
    for p in (out / "parts").glob("part-*.parquet"):
        assert len(pd.read_parquet(p)) == 2000


def test_ctrl_c_during_a_serial_sweep(tmp_path):
    out = tmp_path / "o"
    proc = fault_sweep.start_sweep(_design_scenario(tmp_path, 10**6), out, "--serial", "--batch-size", "500")
    _wait_for(proc, lambda: fault_sweep.n_parts(out) >= 1)
    fig = fault_sweep.interrupt(proc)
    assert fig["exit_status"] == 130
    assert fig["lines"] == ["esail: interrupted"]
    assert not (out / "table.parquet").exists() and not (out / "table.csv").exists()
    assert not [p.name for p in out.rglob(".*")]
    for p in (out / "parts").glob("part-*.parquet"):
        assert len(pd.read_parquet(p)) == 500


def _wait_for(proc, cond, limit_s=300):
    deadline = time.monotonic() + limit_s
    while proc.poll() is None and not cond() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert proc.poll() is None, proc.communicate()


def test_ctrl_c_during_reproduce(tmp_path):
    out = tmp_path / "report"
    proc = subprocess.Popen(fault_sweep.esail_command() + ["reproduce", "--out", str(out)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    # the pool's workers busy in their first parts (SIGINT blocked in them): they must be stopped,
    # not waited for (a busy machine once hung here 60 s: the pool forgot its workers at shutdown)
    _wait_for(proc, lambda: len(fault_sweep.worker_pids(proc.pid)) >= 2)
    time.sleep(3.0)
    assert proc.poll() is None, proc.communicate()
    # a hang guard, not a timing: the exit takes 0.3-1 s (measured at load 5); waiting for the parts
    # to finish took ~50 s, and the report's longest parts take longer than this guard
    fig = fault_sweep.interrupt(proc, hang_s=10.0)
    print(fig)
    assert fig["exit_status"] == 130
    assert fig["lines"] == ["esail: interrupted"]
    assert fig["processes_left"] == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == []


@pytest.mark.slow
def test_ctrl_c_during_reproduce_while_its_cluster_runs(tmp_path):
    """The transfer studies of MT run on a LocalCluster in the serial report (the parallel one runs
    them as tasks of its pool, as test_ctrl_c_during_reproduce): interrupt it there; no worker
    stays, and the exit is prompt (the workers, busy in a point function, are killed, not waited for)."""
    out = tmp_path / "report"
    proc = subprocess.Popen(fault_sweep.esail_command() + ["reproduce", "--paper", "MT", "--workers", "1",
                                                           "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    _wait_for(proc, lambda: len(fault_sweep.worker_pids(proc.pid)) >= 2)
    time.sleep(2.0)
    fig = fault_sweep.interrupt(proc)
    print(fig)
    assert fig["exit_status"] == 130
    assert fig["lines"] == ["esail: interrupted"]
    assert fig["processes_before"] >= 2 and fig["processes_left"] == 0
    # exit_after_s is printed, not asserted (0.6-1.1 s measured; the workers are killed, not closed gracefully):
    # a busy machine is slower, and a hang is caught by interrupt()'s 60-s guard (exit status -9)
    assert sorted(p.name for p in tmp_path.iterdir()) == []


# --- large sweeps: Ctrl-C and resume, killed workers (slow) --------------------------------
@pytest.mark.slow
def test_interrupted_200000_point_sweep_resumes_only_the_missing_points(tmp_path):
    fig = fault_sweep.run_interrupted(200_000, 40, 2, tmp_path)
    print(fig)
    assert fig["interrupt_exit_status"] == 130 and fig["interrupt_output"] == "esail: interrupted"
    assert fig["worker_processes_left"] == 0 and fig["files_half_written"] == 0
    assert 0 < fig["points_saved_before_resume"] < 200_000
    assert fig["points_computed_by_resume"] == fig["points_missing_before_resume"]
    assert f"{fig['points_saved_before_resume']} resumed" in fig["resume_summary"]
    assert fig["points_lost"] == 0 and fig["points_saved_twice"] == 0
    assert fig["table_equals_uninterrupted"]


@pytest.mark.slow
def test_100000_point_sweep_with_a_worker_killed_every_10_s(tmp_path):
    fig = fault_sweep.run(100_000, 10.0, 2, tmp_path)
    print(fig)
    assert fig["exit_status"] == 0, fig["summary"]
    assert fig["workers_killed"] >= 1
    assert fig["points_lost"] == 0 and fig["points_saved_twice"] == 0
    assert fig["table_equals_serial"]
