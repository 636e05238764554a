"""esail transfer in 3-D: [departure]/[arrival] scenarios, outputs, one-line errors, the transfer3d sweep."""

import json
from pathlib import Path

import pytest

from esail.cli import main
from esail.scenario import load_scenario, parse_scenario

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


def test_plane_change_example_writes_outputs(tmp_path, capsys):
    out = tmp_path / "pc"
    assert main(["transfer", str(EXAMPLES / "transfer_plane_change.toml"), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "(3-D)" in text and "minimum flight time" in text and "found by:" in text
    s = json.loads((out / "summary.json").read_text())
    # a 10 deg plane change at 1 au, 1 mm/s^2 (refined): thrust arcs about the nodes
    assert s["success"] and s["tof_days"] == pytest.approx(366.89, rel=1e-3)
    assert s["attempts"] and "free phase" in s["arrival"] and "i = 10 deg" in s["arrival"]
    head = (out / "history.csv").read_text().splitlines()
    assert head[0].startswith("# esail transfer (3-D)")
    assert any(line.startswith("t_days,x_au,y_au,z_au") for line in head)
    for name in ("trajectory.png", "diagnostics.png"):
        assert (out / name).stat().st_size > 1000


@pytest.mark.slow  # the size-and-plane change's cold start and its collocations: 10 s at load 1
def test_venus_example_converges(tmp_path, capsys):
    out = tmp_path / "v"
    assert main(["transfer", str(EXAMPLES / "transfer_venus_3d.toml"), "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["success"] and 100.0 < s["tof_days"] < 800.0


@pytest.mark.slow  # the bounded escape (collocations, then multi-arc shooting): a minute or more
def test_escape_example(tmp_path, capsys):
    out = tmp_path / "esc"
    assert main(["transfer", str(EXAMPLES / "transfer_escape.toml"), "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["success"] and s["min_radius_au"] >= 0.5 * (1 - 1e-6)
    # the bounded minimum (bounded_escape: 17.9643 y), not the 23.03 y spiral-out extremal
    assert 17.9 < s["tof_years"] < 18.05 and s["min_radius_au"] < 0.51
    assert "bounded escape" in s["solver"]
    assert (out / "trajectory.png").exists()


def test_examples_are_3d_scenarios():
    from esail.transfer.spatial.boundary import EscapeGoal, OrbitArrival, OrbitDeparture

    kinds = {}
    for name in ("transfer_plane_change", "transfer_venus_3d", "transfer_escape"):
        spec = load_scenario(EXAMPLES / f"{name}.toml")
        assert spec.spatial and spec.study is None
        dep, arr = spec.boundaries()
        assert isinstance(dep, OrbitDeparture) and dep.nu is None
        kinds[name] = type(arr)
    assert kinds == {"transfer_plane_change": OrbitArrival, "transfer_venus_3d": OrbitArrival,
                     "transfer_escape": EscapeGoal}
    assert not load_scenario(EXAMPLES / "transfer.toml").spatial     # the planar path is unchanged


def test_scenario_tables_give_the_boundaries():
    from esail.constants import AU, DEG, KM
    from esail.transfer.spatial.boundary import OrbitDeparture, TargetArrival
    from esail.transfer.spatial.orbits import circular_orbit, planet_orbit

    spec = parse_scenario({"analysis": "transfer", "transfer": {"a_c_mm_s2": 1.0, "model": "photon"},
                           "departure": {"planet": "mars", "nu_deg": 30.0},
                           "arrival": {"a_au": 2.0, "e": 0.1, "i_deg": 5.0, "raan_deg": 40.0, "argp_deg": -20.0,
                                       "nu_deg": 90.0}})
    dep, arr = spec.boundaries()
    assert dep.orbit == planet_orbit("mars") and dep.nu == pytest.approx(30.0 * DEG)
    assert isinstance(arr, TargetArrival) and "90 deg" in arr.describe()
    # [departure] omitted: the circular 1 au orbit in the ecliptic, as r0_au defaults to 1 au
    spec = parse_scenario({"analysis": "transfer", "transfer": {"a_c_mm_s2": 1.0},
                           "arrival": {"escape_radius_au": 50.0, "speed_km_s": 20.0}})
    dep, arr = spec.boundaries()
    assert dep == OrbitDeparture(circular_orbit(AU))
    assert arr.radius == pytest.approx(50.0 * AU) and arr.speed == pytest.approx(20.0 * KM)


def test_planet_names_agree_with_the_solver():
    from esail.transfer.quantities import PLANETS
    from esail.transfer.spatial.orbits import PLANET_ELEMENTS

    assert PLANETS == tuple(PLANET_ELEMENTS)


_BASE = 'analysis = "transfer"\n[transfer]\na_c_mm_s2 = 1.0\n'


@pytest.mark.parametrize("tables,argv,expected", [
    ('[arrival]\na_au = 1.5\ne = 1.2\n', [], "arrival.e = 1.2: a hyperbolic or parabolic orbit"),
    ('[arrival]\na_au = 1.5\ne = 0.97\n', [], "arrival.e = 0.97: outside the valid range [0, 0.95]"),
    ('[departure]\na_au = 1.0\ni_deg = 190.0\n[arrival]\na_au = 1.5\n', [],
     "departure.i_deg = 190.0: outside the valid range [0, 180] deg"),
    ('[arrival]\na_au = 2000.0\n', [], "arrival.a_au = 2000.0: outside the valid range [0.05, 1000] au"),
    ('[arrival]\nplanet = "pluto"\n', [], "arrival.planet = 'pluto'"),
    ('[arrival]\nplanet = "venus"\na_au = 0.7\n', [], "give a planet or the elements, not both"),
    ('[arrival]\nescape_radius_au = 0.8\n', [],
     "arrival.escape_radius_au = 0.8 au: the escape radius must lie beyond the departure orbit"),
    ('[departure]\nplanet = "mars"\n[arrival]\nescape_radius_au = 1.6\n', [],
     "the escape radius must lie beyond the departure orbit (aphelion 1.666"),
    ('[arrival]\nescape_radius_au = 100.0\nmin_radius_au = 1.5\n', [],
     "arrival.min_radius_au = 1.5 au: the bound must lie inside the departure orbit"),
    ('[arrival]\nescape_radius_au = 100.0\na_au = 2.0\n', [], "an orbit or an escape goal, not both"),
    ('[arrival]\nmin_radius_au = 0.5\na_au = 2.0\n', [], "min_radius_au: an option of an escape goal"),
    ('[departure]\na_au = 1.0\n', [], "arrival: missing (required)"),
    ('[arrival]\na_au = 1.0\n', [], "the departure and arrival orbits coincide"),
    ('[arrival]\na_au = 1.5\n', ["--r1-au", "1.5"], "transfer.r1_au: a key of the planar"),
    ('[arrival]\na_au = 1.5\n', ["--direct"], "--direct: the direct cross-check solves planar transfers only"),
    ('[arrival]\na_au = 1.5\n', ["--a-c-mm-s2", "20"], "transfer.a_c_mm_s2 = 20.0: outside the valid range (0, 10] mm/s^2 of a 3-D"),
    ('[arrival]\na_au = 1.5\n[study]\nparam = "a_c_mm_s2"\nvalues = [1.0]\n', [], "study: a [study] is of planar"),
    ('r1_au = 1.5\n', ["--model", "photon"], "transfer.model = 'photon': a model of 3-D transfers only"),
])
def test_bad_3d_requests_one_line_exit_2_nothing_written(tmp_path, capsys, tables, argv, expected):
    s = tmp_path / "s.toml"
    s.write_text(_BASE.replace("a_c_mm_s2 = 1.0\n", "a_c_mm_s2 = 1.0\n" + tables) if tables.startswith("r1_au")
                 else _BASE + tables)
    out = tmp_path / "never"
    assert main(["transfer", str(s), *argv, "--out", str(out)]) == 2
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1 and expected in err[0], err
    assert not out.exists()


def test_3d_non_convergence_is_reported_with_exit_1(tmp_path, capsys, monkeypatch):
    import esail.transfer.spatial.solve as solve

    real = solve.min_time_transfer_3d
    monkeypatch.setattr(solve, "min_time_transfer_3d", lambda *a, **kw: real(*a, **{**kw, "max_work": 2.0}))
    out = tmp_path / "never"
    assert main(["transfer", str(EXAMPLES / "transfer_plane_change.toml"), "--out", str(out)]) == 1
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1 and "status 1" in err[0] and "Tried:" in err[0] and "i = 10 deg" in err[0]
    assert not out.exists()


@pytest.mark.parametrize("extra, expected", [
    ("", {"max_work": None, "time_limit": None}),
    ("max_work = 5e6\ntime_limit_s = 7200.0\n", {"max_work": 5e6, "time_limit": 7200.0}),
])
def test_3d_scenario_budget_and_guard_default_to_the_solvers(tmp_path, monkeypatch, extra, expected):
    # unset keys reach the 3-D solver as None (its own defaults, which grow with a long plane
    # change), set ones as given; the call is stopped at its first step
    import esail.transfer.spatial.solve as solve

    seen = {}

    def spy(*args, **kwargs):
        seen.update(kwargs)
        raise KeyboardInterrupt

    monkeypatch.setattr(solve, "min_time_transfer_3d", spy)
    text = (EXAMPLES / "transfer_plane_change.toml").read_text().replace("[departure]", extra + "\n[departure]", 1)
    path = tmp_path / "s.toml"
    path.write_text(text)
    from esail.transfer.analysis import run

    with pytest.raises(KeyboardInterrupt):
        run(load_scenario(path))
    assert {k: seen[k] for k in expected} == expected


def test_default_guard_grows_with_the_3d_budget():
    from esail.transfer.spatial.solve import DEFAULT_MAX_WORK, DEFAULT_TIME_LIMIT, default_guard

    # the least guard for a small budget; proportional beyond (3600 s for the default 2e7, 5x for 5x)
    assert default_guard(1e5) == DEFAULT_TIME_LIMIT
    assert default_guard(DEFAULT_MAX_WORK) == pytest.approx(3600.0)
    assert default_guard(5 * DEFAULT_MAX_WORK) == pytest.approx(5 * 3600.0)


def test_sweep_target_transfer3d_chains_in_inclination(tmp_path):
    from esail.sweep import read_table

    s = tmp_path / "sw.toml"
    s.write_text('analysis = "sweep"\ntarget = "transfer3d"\n[fixed]\na1_au = 1.0\na_c_mm_s2 = 1.0\n'
                 '[grid]\ni1_deg = [10.0, 12.0]\n[run]\nchain = "i1_deg"\n')
    out = tmp_path / "swo"
    assert main(["sweep", str(s), "--serial", "--out", str(out), "--quiet"]) == 0
    table = read_table(out / "table.parquet")[0].sort_values("i1")
    assert table["success"].all()
    assert list(table["tof_days"].round(1)) == [366.9, 436.7]
    # the second point starts from the first one's converged unknowns
    assert table["method"].iloc[1] == "the guess given"
