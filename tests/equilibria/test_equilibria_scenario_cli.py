"""Scenario files (analysis = "aep") and the `esail aep` command, in-process, with bad input."""

import json
from pathlib import Path

import pytest

from esail.cli import main
from esail.scenario import ScenarioError, load_scenario, parse_scenario

ROOT = Path(__file__).resolve().parents[2]


def test_examples_load_and_plan():
    d = load_scenario(ROOT / "examples" / "aep.toml").plan()
    assert d.kind == "deterministic" and d.aep.rho_sun0 == 0.980521 and d.feedback.k1 == 5.0
    m = load_scenario(ROOT / "examples" / "aep_montecarlo.toml").plan()
    assert m.kind == "montecarlo" and m.runs == 100 and m.law.V_max == 80e3 and m.pressure == "empirical"


@pytest.mark.parametrize("data,match", [
    ({"aep": {"rho_sun0": 1.5}}, "aep.rho_sun0 = 1.5: outside the valid range [0.3, 1)"),
    ({"aep": {"rho_sun0": 0.1}}, "aep.rho_sun0 = 0.1: outside the valid range [0.3, 1)"),
    ({"aep": {"a_c0_mm_s2": 50.0}}, "aep.a_c0_mm_s2 = 50.0: outside the valid range (0, 10] mm/s^2"),
    ({"aep": {"rho_sun0": 0.995}}, "below the natural L1 point"),
    ({"aep": {}}, "give exactly one of a_c0_mm_s2 and rho_sun0"),
    ({"aep": {"a_c0_mm_s2": 0.3}, "control": {"k1": -1.0}}, "control.k1 = -1.0: outside the valid range [0, 1000]"),
    ({"aep": {"a_c0_mm_s2": 0.3}, "random_wind": {"V_max_kv": 20.0}}, "V_max_kv = 20.0: must be >= V0_kv = 25.0"),
    ({"aep": {"a_c0_mm_s2": 0.3}, "random_wind": {"leg_days": 0.0}}, "random_wind.leg_days = 0.0: outside the valid range"),
    ({"aep": {"a_c0_mm_s2": 0.3}, "random_wind": {"pressure": {"model": "lognormal", "sigma": -1.0}}},
     "random_wind.pressure.sigma = -1.0"),
    ({"aep": {"a_c0_mm_s2": 0.3}, "random_wind": {"pressure": {"model": "samples"}}}, "needs path"),
    ({"aep": {"a_c0_mm_s2": 0.3}, "random_wind": {"pressure": {"model": "gamma", "sigma": 0.5}}},
     "sigma is not an option of pressure model 'gamma'"),
    ({"aep": {"a_c0_mm_s2": 0.3}, "monte_carlo": {"runs": 10}}, "[monte_carlo] needs [random_wind]"),
    ({"aep": {"a_c0_mm_s2": 0.3}, "simulation": {"model": "elliptic"}, "random_wind": {}}, "circular"),
    ({"aep": {"a_c0_mm_s2": 0.3}, "simulation": {"duration_years": float("nan")}}, "must be finite"),
    ({"aep": {"a_c0_mm_s2": 0.3, "mu": 1.0}}, "aep.mu = 1.0: unknown key"),
    ({"aep": {"a_c0_mm_s2": 0.3}, "simulation": {"feedforward": True}}, "only for model"),
])
def test_bad_scenarios_give_one_line(data, match):
    with pytest.raises(ScenarioError) as exc:
        parse_scenario({"analysis": "aep", **data}, "s.toml")
    msg = str(exc.value)
    assert match in msg and "\n" not in msg and msg.startswith("s.toml: ")


def test_cli_deterministic_run_writes_outputs(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["aep", "--case", "aep-0.3", "--duration-years", "5", "--k2", "5", "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["aep"]["k_star"] == pytest.approx(3.8159, abs=1e-4)
    assert s["run"]["status"] == 0 and s["run"]["max_distance_km"] == pytest.approx(4513.8, abs=0.5)
    assert s["run"]["jacobi_drift"] is None           # controlled: no integral (issue 14)
    for f in ("trajectory.csv", "trajectory.png", "distance_beta.png", "eigenvalues.png"):
        assert (out / f).stat().st_size > 1000
    text = capsys.readouterr().out
    assert "PD control" in text and "max distance" in text


def test_cli_elliptic_and_scenario_file(tmp_path, capsys):
    out = tmp_path / "e"
    assert main(["aep", str(ROOT / "examples" / "aep.toml"), "--model", "elliptic", "--duration-years", "3",
                 "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["run"]["model"] == "elliptic" and s["run"]["max_distance_au"] > 1e-4


def test_cli_monte_carlo(tmp_path, capsys):
    out = tmp_path / "mc"
    assert main(["aep", "--case", "aep-random-wind", "--runs", "4", "--seed", "2", "--duration-years", "2",
                 "--out", str(out), "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())["monte_carlo"]
    assert s["runs"] == 4 and s["seed"] == 2 and "OMNI" in s["pressure_model"]
    assert (out / "runs.csv").read_text().count("\n") == 5
    assert "max_distance_km" in (out / "runs.csv").read_text().splitlines()[0]
    assert (out / "montecarlo.png").stat().st_size > 1000


def test_cli_single_random_run_with_a_user_file(tmp_path, capsys):
    f = tmp_path / "p.txt"
    f.write_text("0.1\n2.0\n3.0\n1.5\n")
    out = tmp_path / "r"
    assert main(["aep", "--a-c0-mm-s2", "0.3", "--random-wind", "--pressure-file", str(f), "--duration-years", "1",
                 "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())["run"]
    assert s["saturated_legs"] > 0 and s["voltage_peak_kv"] <= 80.0 + 1e-9
    assert (out / "radial_voltage.png").exists()


@pytest.mark.parametrize("argv,expected", [
    (["aep", "--rho-sun0", "1.5"], "aep.rho_sun0 = 1.5: outside the valid range [0.3, 1)"),
    (["aep", "--case", "aep-0.3", "--k1", "5000"], "control.k1 = 5000.0: outside the valid range [0, 1000]"),
    (["aep", "--case", "aep-random-wind", "--leg-days", "1e-6"], "at most 1e+06 legs"),
    (["aep", "--rho-sun0", "0.995"], "below the natural L1 point"),
    (["aep", "--case", "aep-0.3", "--k1", "-2"], "control.k1 = -2.0"),
    (["aep", "--case", "aep-0.3", "--k2", "nan"], "is not finite"),
    (["aep", "--case", "aep-random-wind", "--v-max-kv", "10"], "V_max_kv = 10.0: must be >= V0_kv = 25.0"),
    (["aep", "--case", "aep-random-wind", "--leg-days", "0"], "random_wind.leg_days = 0.0"),
    (["aep", "--case", "aep-0.3", "--pressure-file", "/no/such/file"], "no such file"),
    (["aep", "--case", "aep-0.3", "--workers", "2"], "--workers: only for a Monte Carlo"),
    (["aep", "--case", "nope"], "case = 'nope': unknown"),
    (["aep"], "no equilibrium point: give a scenario file, --case"),
    (["aep", "--case", "aep-0.3", "--seed", "3"], "--seed: only for a Monte Carlo"),
])
def test_cli_bad_input_one_line_exit_2_nothing_written(tmp_path, capsys, argv, expected):
    out = tmp_path / "never"
    assert main(argv + ["--out", str(out)]) == 2
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1 and expected in err[0], err
    assert not out.exists()


def test_cli_lost_point_is_reported_not_raised(tmp_path, capsys):
    out = tmp_path / "lost"
    assert main(["aep", "--case", "aep-0.3", "--k1", "1", "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())["run"]
    assert s["status"] == 1 and s["t_lost_years"] < 2
    assert "lost the point" in capsys.readouterr().out


def test_cli_help_gives_units(capsys):
    assert main(["aep", "--help"]) == 0
    text = capsys.readouterr().out
    for unit in ("[mm/s^2]", "[years]", "[kV]", "[days]", "[deg]", "[km]", "[m/s]"):
        assert unit in text
