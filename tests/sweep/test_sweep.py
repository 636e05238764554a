"""The sweep layer, with real Dask clusters (LocalCluster), not mocks."""

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import sweep_funcs as f
from esail.errors import InputError
from esail.sweep import (
    STATUS_EXCEPTION,
    STATUS_FAILED,
    grid,
    monte_carlo,
    point_list,
    point_rng,
    read_table,
    run_sweep,
)

HERE = Path(__file__).resolve().parent




def test_grid_is_cartesian_first_axis_slowest():
    d = grid(x=[1.0, 2.0], y=[10.0, 20.0, 30.0])
    assert d.n == 6
    assert [d.point(i) for i in (0, 1, 3)] == [{"x": 1.0, "y": 10.0}, {"x": 1.0, "y": 20.0}, {"x": 2.0, "y": 10.0}]


def test_serial_and_local_cluster_give_identical_tables(client):
    d = grid(x=np.linspace(0, 1, 7), seed=42)
    serial = run_sweep(f.noisy, d, workers=1, progress=False)
    dist = run_sweep(f.noisy, d, client=client, batch_size=2, progress=False)
    pd.testing.assert_frame_equal(serial.table, dist.table)
    assert serial.table["noise"].nunique() == 7


def test_same_seed_same_numbers_whatever_the_batching(client):
    d = monte_carlo(40, f.sample_pressure, seed=7)
    a = run_sweep(f.echo_pressure, d, workers=1, batch_size=40, progress=False).table
    b = run_sweep(f.echo_pressure, d, client=client, batch_size=3, progress=False).table
    pd.testing.assert_frame_equal(a, b)
    c = run_sweep(f.echo_pressure, monte_carlo(40, f.sample_pressure, seed=8), workers=1, progress=False).table
    assert not np.allclose(a["p"], c["p"], rtol=1e-6, atol=0.0)


def test_sampled_values_are_the_ones_the_model_used():
    t = run_sweep(f.echo_pressure, monte_carlo(200, f.sample_pressure, seed=3), workers=1, progress=False).table
    np.testing.assert_array_equal(t["p_used"], t["p"])
    np.testing.assert_allclose(t["force_like"], t["v"] * np.sqrt(t["p"]), rtol=1e-15)
    # and they are the draws of each point's own generator (the i-th child of the seed)
    i = 17
    rng = point_rng(3, i)
    assert t.loc[i, "p"] == f.sample_pressure(rng)["p"]
    assert t["p"].std() > 0 and 1.5e-9 < np.median(t["p"]) < 2.6e-9


def test_failures_are_recorded_never_dropped(client):
    d = grid(x=np.arange(30))
    for kw in ({"workers": 1}, {"client": client}):
        r = run_sweep(f.fails_sometimes, d, progress=False, **kw)
        t = r.table
        assert len(t) == 30 and r.success
        raised = t.index[t["status"] == STATUS_EXCEPTION]
        assert list(raised) == [x for x in range(30) if x % 3 == 0]
        assert all("no convergence" in m for m in t.loc[raised, "message"])
        assert list(t.index[t["status"] == STATUS_FAILED]) == [5, 10, 20, 25]
        ok = t[t["success"]]
        np.testing.assert_array_equal(ok["z"], 2.0 * ok["x"])
        assert r.n_failed == 10 + 4


def test_chains_pass_the_carry_in_order(client):
    def check(t):
        for b in (0, 1):
            sub = t[t["b"] == b]
            np.testing.assert_array_equal(sub["value"], np.cumsum(sub["a"]))

    d = grid(b=[0, 1], a=[1.0, 2.0, 3.0, 4.0], chain="a")
    assert d.chains == ((0, 1, 2, 3), (4, 5, 6, 7))
    check(run_sweep(f.chained_b, d, workers=1, progress=False).table)
    check(run_sweep(f.chained_b, d, client=client, progress=False).table)


def test_results_are_saved_with_metadata(tmp_path):
    r = run_sweep(f.square, grid(x=[1.0, 2.0, 3.0]), fixed={"y": 1.0}, workers=1, out=tmp_path / "s",
                  progress=False, metadata={"scenario": "test"})
    table, meta = read_table(tmp_path / "s" / "table.parquet")
    pd.testing.assert_frame_equal(table, r.table)
    np.testing.assert_array_equal(table["z"], [2.0, 5.0, 10.0])
    assert meta["scenario"] == "test" and meta["esail_version"] and meta["fixed"] == {"y": 1.0}


def test_resume_computes_only_missing_points(tmp_path):
    out, logs = tmp_path / "s", tmp_path / "logs"
    logs.mkdir()
    d = grid(x=np.arange(12.0))
    fixed = {"log_dir": str(logs)}
    full = run_sweep(f.logged, d, fixed=fixed, workers=1, batch_size=4, out=out, progress=False)
    # drop one part as if the run had been interrupted before it was written
    parts = sorted((out / "parts").glob("part-*.parquet"))
    assert len(parts) == 3
    parts[1].unlink()
    for p in logs.iterdir():
        p.unlink()
    resumed = run_sweep(f.logged, d, fixed=fixed, workers=1, batch_size=4, out=out, progress=False)
    recomputed = sorted(int(x) for p in logs.iterdir() for x in p.read_text().split())
    assert recomputed == [4, 5, 6, 7]
    assert resumed.n_resumed == 8
    pd.testing.assert_frame_equal(resumed.table, full.table)


def test_interrupted_client_then_resume(tmp_path):
    """Kill the client process mid-sweep; the re-run computes only what was not saved."""
    out, logs = tmp_path / "s", tmp_path / "logs"
    logs.mkdir()
    script = textwrap.dedent(f"""
        import sys; sys.path.insert(0, {str(HERE)!r})
        import numpy as np, sweep_funcs as f
        from esail.sweep import grid, run_sweep
        run_sweep(f.logged, grid(x=np.arange(40.0)), fixed={{"log_dir": {str(logs)!r}, "delay": 0.05}},
                  workers=1, batch_size=2, out={str(out)!r}, progress=False)
    """)
    proc = subprocess.Popen([sys.executable, "-c", script])
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(list((out / "parts").glob("part-*.parquet"))) < 5:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    saved = {int(i) for p in (out / "parts").glob("part-*.parquet") for i in pd.read_parquet(p)["point_id"]}
    assert 0 < len(saved) < 40
    # the fixed parameters are part of the sweep's identity: resume with the same ones
    fixed = {"log_dir": str(logs), "delay": 0.05}
    r = run_sweep(f.logged, grid(x=np.arange(40.0)), fixed=fixed, workers=1, batch_size=2, out=out, progress=False)
    counts = pd.Series([int(x) for p in logs.iterdir() for x in p.read_text().split()]).value_counts()
    assert all(counts[i] == 1 for i in saved)  # a saved point is never computed again
    assert sorted(r.table.index) == list(range(40))
    np.testing.assert_array_equal(r.table["z"], 3.0 * np.arange(40.0))
    assert r.n_resumed == len(saved)
    uninterrupted = run_sweep(f.logged, grid(x=np.arange(40.0)), fixed=fixed, workers=1, batch_size=2,
                              out=tmp_path / "fresh", progress=False)
    pd.testing.assert_frame_equal(r.table, uninterrupted.table)


def test_killed_worker_costs_only_its_tasks(tmp_path):
    from dask.distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                           silence_logs=50)
    client = Client(cluster)
    try:
        pids = client.run(os.getpid)
        victim = sorted(pids.values())[0]

        import threading

        def kill_later():
            time.sleep(1.0)
            os.kill(victim, signal.SIGKILL)

        threading.Thread(target=kill_later, daemon=True).start()
        t0 = time.monotonic()
        r = run_sweep(f.pid, grid(x=np.arange(60.0)), fixed={"delay": 0.05}, client=client, batch_size=2,
                      out=tmp_path / "s", progress=False)
        assert time.monotonic() - t0 > 1.0  # the kill happened during the sweep
        assert victim not in client.run(os.getpid).values()  # and the victim is gone
        t = r.table
        assert sorted(t.index) == list(range(60))
        assert t.index.is_unique
        assert t["success"].all(), t[~t["success"]]
    finally:
        client.close()
        cluster.close()


def test_bad_input():
    with pytest.raises(InputError, match=r"x = \[\]: empty range"):
        grid(x=[])
    with pytest.raises(InputError, match="samples = -3"):
        monte_carlo(-3, f.sample_pressure)
    with pytest.raises(InputError, match="chain = 'z': not a swept parameter"):
        grid(x=[1.0], chain="z")
    with pytest.raises(InputError, match="seed"):
        grid(x=[1.0], seed=-1)
    with pytest.raises(InputError, match="also swept"):
        run_sweep(f.square, grid(x=[1.0]), fixed={"x": 2.0}, workers=1)
    with pytest.raises(InputError, match="points"):
        point_list([])


def test_unreachable_scheduler_is_a_quick_clear_error():
    t0 = time.monotonic()
    with pytest.raises(InputError, match=r"scheduler = 'tcp://127.0.0.1:9': no Dask scheduler answered"):
        run_sweep(f.square, grid(x=[1.0]), scheduler="tcp://127.0.0.1:9", progress=False)
    assert time.monotonic() - t0 < 15


def test_a_different_sweep_in_the_same_directory_is_refused(tmp_path):
    run_sweep(f.square, grid(x=[1.0, 2.0]), workers=1, out=tmp_path, progress=False)
    with pytest.raises(InputError, match="holds a different sweep"):
        run_sweep(f.square, grid(x=[1.0, 3.0]), workers=1, out=tmp_path, progress=False)


def test_status_vocabulary_keeps_its_integers():
    from esail.sweep import STATUS_OK, STATUS_WORKER_LOST, PointResult, SweepStatus

    assert [int(s) for s in SweepStatus] == [0, 1, 2, 3]
    assert (STATUS_OK, STATUS_FAILED, STATUS_EXCEPTION, STATUS_WORKER_LOST) == (0, 1, 2, 3)
    assert STATUS_WORKER_LOST is SweepStatus.WORKER_LOST
    r = run_sweep(f.fails_sometimes, grid(x=np.arange(6)), workers=1, progress=False)
    assert r.status is SweepStatus.OK and r.success
    assert list(r.table["status"]) == [2, 0, 0, 2, 0, 1]
    assert r.table["status"].dtype.kind == "i"
    assert list(r.table.columns[-3:]) == ["success", "status", "message"]

    class Solved:  # any result with success, status and message
        success, status, message = False, SweepStatus.FAILED, "no convergence"

    p = PointResult.from_outcome(Solved(), {"z": 1.0}, carry=2.0)
    assert (p.outputs, p.success, p.status, p.message, p.carry) == ({"z": 1.0}, False, 1, "no convergence", 2.0)
