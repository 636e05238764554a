"""Monte Carlo over the pressure through the sweep layer: reproducible seeds, serial vs a real
LocalCluster, re-running one run, the sweep target."""

import math

import numpy as np
import pandas as pd
import pytest

from esail.constants import DAY, KM, NPA, YEAR
from esail.equilibria import MonteCarloResult, monte_carlo_run, random_wind_point, run_monte_carlo
from esail.errors import InputError
from esail.solarwind import LognormalPressure
from esail.sweep import point_rng

SHORT = dict(runs=12, seed=3, duration=2 * YEAR)




def test_serial_vs_local_cluster_identical_monte_carlo(client):
    serial = run_monte_carlo(**SHORT, workers=1)
    dist = run_monte_carlo(**SHORT, client=client, batch_size=2)
    assert isinstance(serial, MonteCarloResult) and serial.success
    pd.testing.assert_frame_equal(serial.table, dist.table)
    assert serial.global_max_distance == dist.global_max_distance
    assert serial.table["pressure_mean"].nunique() == SHORT["runs"]      # every run its own pressures


def test_same_seed_same_numbers_other_seed_other_numbers():
    a = run_monte_carlo(**SHORT)
    b = run_monte_carlo(**SHORT)
    c = run_monte_carlo(**{**SHORT, "seed": 4})
    pd.testing.assert_frame_equal(a.table, b.table)
    assert not np.allclose(a.table["max_distance"], c.table["max_distance"])


def test_monte_carlo_run_reproduces_a_row():
    mc = run_monte_carlo(**SHORT)
    i = int(mc.table["max_distance"].to_numpy().argmax())
    r = monte_carlo_run(i, mc)
    assert r.max_distance == mc.table["max_distance"].iloc[i]
    assert int(r.saturated.sum()) == mc.table["n_saturated"].iloc[i]
    # and by hand: run i draws its legs from the i-th child of SeedSequence(seed)
    p = mc.model.draw(point_rng(SHORT["seed"], i), len(r.pressures))
    np.testing.assert_array_equal(p, r.pressures)


def test_statistics_are_those_of_the_table():
    mc = run_monte_carlo(**SHORT)
    t = mc.table
    assert mc.mean_distance == pytest.approx(t["mean_distance"].mean())
    assert mc.mean_max_distance == pytest.approx(t["max_distance"].mean())
    assert mc.global_max_distance == t["max_distance"].max()
    n_legs = math.ceil(2 * YEAR / DAY)
    assert mc.saturated_fraction == pytest.approx(t["n_saturated"].sum() / (SHORT["runs"] * n_legs))
    assert mc.max_distance_percentiles[50] <= mc.max_distance_percentiles[90] <= mc.global_max_distance


def test_lost_runs_are_rows_with_a_status():
    mc = run_monte_carlo(pressure=LognormalPressure(0.5 * NPA, 1.5), runs=4, seed=0, duration=10 * YEAR)
    assert mc.success and mc.status == 1 and mc.n_lost >= 1
    lost = mc.table[mc.table["status"] == 1]
    assert len(lost) == mc.n_lost and (~lost["success"]).all()
    assert lost["t_lost"].between(0, 10 * YEAR).all()
    assert "lost the point" in lost["message"].iloc[0]
    assert "lost the point" in mc.message


def test_point_function_draws_only_from_its_generator():
    a = random_wind_point(point_rng(9, 2), duration=YEAR)
    b = random_wind_point(point_rng(9, 2), duration=YEAR)
    assert a.outputs == b.outputs and a.success


def test_named_model_options_and_bad_input():
    mc = run_monte_carlo(pressure="lognormal", pressure_options={"median": 1.5 * NPA, "sigma": 0.7}, runs=3,
                         duration=YEAR)
    assert "median 1.500 nPa, sigma 0.700" in mc.pressure
    with pytest.raises(InputError, match="pressure_options: unknown key"):
        run_monte_carlo(pressure_options={"mu": 1.0}, runs=2)
    with pytest.raises(InputError, match="pressure model = 'weird'"):
        run_monte_carlo(pressure="weird", runs=2)
    with pytest.raises(InputError, match="samples = 0"):
        run_monte_carlo(runs=0)
    with pytest.raises(InputError, match="leg = 0.0"):
        run_monte_carlo(runs=2, leg=0.0)


def test_sweep_target_runs_a_monte_carlo(tmp_path):
    """`esail sweep` with target aep-montecarlo: the same numbers as run_monte_carlo."""
    from esail.cli import main
    from esail.sweep import read_table

    s = tmp_path / "mc.toml"
    s.write_text('analysis = "sweep"\ntarget = "aep-montecarlo"\n[fixed]\nduration_years = 2.0\nrho_sun0 = 0.980521\n'
                 '[monte_carlo]\nsamples = 5\n[run]\nseed = 3\n')
    assert main(["sweep", str(s), "--serial", "--out", str(tmp_path / "o"), "--quiet"]) == 0
    tab, meta = read_table(tmp_path / "o" / "table.parquet")
    mc = run_monte_carlo(runs=5, seed=3, duration=2 * YEAR)
    np.testing.assert_allclose(tab["max_distance"].to_numpy(), mc.table["max_distance"].to_numpy(), rtol=0, atol=0)


def test_closed_loop_target():
    from esail.equilibria.targets import closed_loop_point

    r = closed_loop_point(rho_sun0=0.980521, k1=5.0, k2=0.0)
    assert r.success and r.outputs["max_distance"] / KM == pytest.approx(7381.58, abs=0.05)
    lost = closed_loop_point(rho_sun0=0.980521, k1=1.0)
    assert not lost.success and lost.status == 1 and "lost" in lost.message
