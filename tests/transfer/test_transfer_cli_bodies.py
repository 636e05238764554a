"""esail transfer between real bodies on real dates: the examples, the OEM read back, one-line errors."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from esail.cli import main
from esail.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
BODY_EXAMPLES = ("transfer_earth_mars_dates", "transfer_earth_venus_dates", "transfer_asteroid", "window_earth_mars",
                 "window_arrive_on_date", "transfer_fixed_dates", "window_earth_venus_low_ac")

_BASE = 'analysis = "transfer"\n[transfer]\na_c_mm_s2 = 1.0\n'
_DEP = '[departure]\nbody = "earth"\ndate = "2032-03-01"\n'


def _check_arrival(out: Path, target) -> dict:
    """The OEM's last state equals the target's ephemeris state (1 km, 1 mm/s)."""
    from esail.bodies import BodyTrajectory
    from esail.ccsds import read_oem
    from esail.scales import HELIO

    oem = read_oem(out / "trajectory.oem")
    s = json.loads((out / "summary.json").read_text())
    assert oem.epochs[0] == pytest.approx(s["departure_epoch_tdb_s"], abs=1e-3)
    assert oem.epochs[-1] == pytest.approx(s["arrival_epoch_tdb_s"], abs=1e-3)
    want = BodyTrajectory(target, 0.0).state_si(oem.epochs[-1] / HELIO.time)
    assert np.linalg.norm(oem.states[-1, :3] - want[:3]) < 1e3
    assert np.linalg.norm(oem.states[-1, 3:] - want[3:]) < 1e-3
    return s


@pytest.mark.parametrize("name", BODY_EXAMPLES)
def test_body_examples_load(name):
    spec = load_scenario(EXAMPLES / f"{name}.toml")
    assert spec.bodies and (spec.window is not None) == name.startswith("window")


@pytest.mark.slow  # one solve, about 10-30 s on a loaded machine
def test_earth_mars_example_oem_meets_mars(tmp_path, capsys):
    out = tmp_path / "em"
    assert main(["transfer", str(EXAMPLES / "transfer_earth_mars_dates.toml"), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "earth -> mars (rendezvous)" in text and "2032-03-01" in text
    s = _check_arrival(out, "mars")
    assert s["success"] and s["target"] == "mars" and s["departure_date"].startswith("2032-03-01")
    assert s["arrival_position_difference_m"] < 1e3 and s["arrival_velocity_difference_m_s"] < 1e-3
    lines = (out / "attitude.csv").read_text().splitlines()
    header = next(line for line in lines if not line.startswith("#"))
    assert header == "t_days,epoch_tdb_s,date_utc,tau,pitch_deg,cone_deg,nx,ny,nz"
    for name in ("history.csv", "trajectory.png", "diagnostics.png"):
        assert (out / name).stat().st_size > 1000


@pytest.mark.slow
@pytest.mark.parametrize("name,target", [("transfer_earth_venus_dates", "venus"), ("transfer_asteroid", None)])
def test_venus_and_asteroid_examples_meet_their_targets(tmp_path, name, target):
    from esail.transfer.scenario_bodies import target as target_of

    out = tmp_path / name
    assert main(["transfer", str(EXAMPLES / f"{name}.toml"), "--out", str(out)]) == 0
    body = target or target_of(load_scenario(EXAMPLES / f"{name}.toml").arrival)
    assert _check_arrival(out, body)["success"]


@pytest.mark.slow  # 4 dates and a few regula falsi steps: minutes
def test_arrival_date_example_arrives_on_the_date(tmp_path, capsys):
    from esail.bodies import parse_date

    out = tmp_path / "a"
    assert main(["transfer", str(EXAMPLES / "window_arrive_on_date.toml"), "--out", str(out)]) == 0
    s = _check_arrival(out, "mars")
    search = s["arrival_date_search"]
    assert search["status"] == "OK" and search["arrival_date"].startswith("2034-07-20")
    assert abs(s["departure_epoch_tdb_s"] + s["tof_days"] * 86400.0 - parse_date("2034-07-20")) <= 60.0


@pytest.mark.slow  # 8 dates and a refinement: minutes
def test_window_example_writes_table_plot_and_best(tmp_path, capsys):
    out = tmp_path / "w"
    assert main(["transfer", str(EXAMPLES / "window_earth_mars.toml"), "--out", str(out)]) == 0
    lines = [line for line in (out / "window.csv").read_text().splitlines() if not line.startswith("#")]
    assert lines[0].startswith("departure_date,departure_epoch_tdb_s,tof_days") and len(lines) == 9
    assert (out / "window.png").stat().st_size > 1000
    s = _check_arrival(out, "mars")
    assert s["window"]["status"] in ("ok", "partial")


@pytest.mark.slow  # 37 dates at 0.5 mm/s^2: about 3 minutes in one process
def test_earth_venus_low_ac_window_converges_on_every_date(tmp_path):
    """Issue 17's question (Venus, 0.5 mm/s^2, 2031-2033): every date converges (before the rescue
    of stalled continuations, 3 of 37 did), the flight time falls between the jumps, and the best
    departure is the window's shortest, arriving at Venus."""
    out = tmp_path / "v"
    assert main(["transfer", str(EXAMPLES / "window_earth_venus_low_ac.toml"), "--out", str(out)]) == 0
    import csv

    lines = [line for line in (out / "window.csv").read_text().splitlines() if not line.startswith("#")]
    rows = list(csv.DictReader(lines))
    assert len(rows) == 37 and all(r["converged"] in ("True", "true", "1") for r in rows), \
        [r["message"] for r in rows]
    tof = np.array([float(r["tof_days"]) for r in rows])
    jumps = np.flatnonzero(np.diff(tof) > 0.0)
    assert len(jumps) <= 3, tof          # falling, but for the jumps by about a synodic period
    s = _check_arrival(out, "venus")
    assert s["tof_days"] <= tof.min() + 1e-6 and 500.0 < s["tof_days"] < 560.0


@pytest.mark.parametrize("tables,expected", [
    (_DEP + '[arrival]\nbody = "marz"\n', "arrival: body = 'marz': unknown; valid names are"),
    ('[departure]\nbody = "eart"\ndate = "2032-03-01"\n[arrival]\nbody = "mars"\n', "departure.body: body = 'eart'"),
    ('[departure]\nbody = "earth"\ndate = "2032-13-01"\n[arrival]\nbody = "mars"\n',
     "departure.date: departure date = '2032-13-01': not a valid calendar date"),
    ('[departure]\nbody = "earth"\ndate = "2060-01-01"\n[arrival]\nbody = "mars"\n',
     "outside the span of the ephemeris DE421"),
    (_DEP + '[arrival]\nbody = "mars"\n[window]\nstart = "2031-01-01"\nend = "2032-01-01"\ndates = 4\n',
     "departure.date = '2032-03-01' and [window]"),
    ('[departure]\nbody = "earth"\n[arrival]\nbody = "mars"\n[window]\nstart = "2051-01-01"\n'
     'end = "2055-01-01"\ndates = 4\n', "window.end: epoch = 2055-01-01"),
    ('[departure]\nbody = "earth"\n[arrival]\nbody = "mars"\n[window]\nstart = "2032-01-01"\n'
     'end = "2031-01-01"\ndates = 4\n', "end = '2031-01-01': must come after start"),
    ('[departure]\nbody = "earth"\n[arrival]\nbody = "mars"\n', "departure.date: missing"),
    (_DEP + '[arrival]\nname = "x"\na_au = 1.1\ne = 1.2\nmean_anomaly_deg = 10.0\nepoch = "2030-01-01"\n',
     "arrival.e = 1.2: a hyperbolic or parabolic orbit"),
    (_DEP + '[arrival]\nname = "x"\na_au = 1.1\ni_deg = 200.0\nmean_anomaly_deg = 10.0\nepoch = "2030-01-01"\n',
     "arrival.i_deg = 200.0: outside the valid range [0, 180] deg"),
    (_DEP + '[arrival]\nname = "x"\na_au = 1.1\nmean_anomaly_deg = 10.0\n', "epoch: missing"),
    (_DEP + '[arrival]\nbody = "mars"\nplanet = "mars"\n', "give a body or an orbit, not both"),
    (_DEP + '[arrival]\nbody = "earth"\n', "the same body as the departure"),
    (_DEP.replace('"2032-03-01"\n', '"2032-03-01"\nv_inf_km_s = 12.0\n') + '[arrival]\nbody = "mars"\n',
     "departure.v_inf_km_s = 12.0: outside the valid range [0, 10] km/s"),
    ('[departure]\nplanet = "earth"\n[arrival]\nbody = "mars"\n', "arrival.body: goes with [departure].body"),
    (_DEP + '[arrival]\nbody = "mars"\ndate = "2031-07-20"\n',
     "arrival.date: '2031-07-20': must come after the departure's date"),
    ('[departure]\nbody = "earth"\n[arrival]\nbody = "mars"\ndate = "2031-01-20"\n[window]\nstart = "2031-01-01"\n'
     'end = "2031-02-15"\ndates = 4\n', "arrival.date: '2031-01-20': must come after the window's end"),
    ('[departure]\nbody = "earth"\n[arrival]\nbody = "mars"\ndate = "2034-07-20"\n[window]\nstart = "2031-01-01"\n'
     'end = "2031-02-15"\ndates = 4\nphoton = true\n', "window.photon: not with arrival.date"),
    ('[departure]\nplanet = "earth"\ndate = "2032-03-01"\n[arrival]\nplanet = "mars"\n', "date: goes with body"),
])
def test_bad_body_requests_one_line_exit_2_nothing_written(tmp_path, capsys, tables, expected):
    s = tmp_path / "s.toml"
    s.write_text(_BASE + tables)
    out = tmp_path / "never"
    assert main(["transfer", str(s), "--out", str(out)]) == 2
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1 and expected in err[0], err
    assert not out.exists()


def test_window_refuses_search_options_it_would_ignore(tmp_path, capsys):
    out = tmp_path / "never"
    argv = ["transfer", str(EXAMPLES / "window_earth_mars.toml"), "--time-limit-s", "20", "--out", str(out)]
    assert main(argv) == 2
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1 and "transfer.time_limit_s: not an option of a [window] scan" in err[0], err
    assert not out.exists()


def test_window_passes_each_date_s_budget_on(monkeypatch):
    """max_work and alpha_max reach every date's solve (the window scan takes them)."""
    from esail.transfer import analysis_bodies

    seen = {}

    def fake_window(*args, **kwargs):
        seen.update(kwargs)
        return "window"

    monkeypatch.setattr("esail.transfer.spatial.window.launch_window", fake_window)
    spec = load_scenario(EXAMPLES / "window_earth_mars.toml")
    spec = spec.model_copy(update={"transfer": spec.transfer.model_copy(update={"max_work": 3e5,
                                                                                 "alpha_max_deg": 20.0})})
    assert analysis_bodies.run_bodies(spec, progress=False) == (None, "window")
    assert seen["max_work"] == 3e5 and seen["alpha_max"] == pytest.approx(20.0 * math.pi / 180)
    assert "time_limit" not in seen


def test_unreached_arrival_date_is_one_line_exit_1_nothing_written(tmp_path, capsys, monkeypatch):
    from esail.transfer.spatial import arrival_date as ad

    def too_early(*args, **kwargs):
        return ad._failure(ad.ArrivalDateStatus.TOO_EARLY, 0.0, np.zeros(4), np.ones(4), 4)

    monkeypatch.setattr(ad, "arrival_on", too_early)
    out = tmp_path / "never"
    assert main(["transfer", str(EXAMPLES / "window_arrive_on_date.toml"), "--out", str(out)]) == 1
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1 and "arrival on 2034-07-20" in err[0] and "TOO_EARLY" in err[0], err
    assert not out.exists()


def test_unreached_transfer_is_one_line_exit_1_nothing_written(tmp_path, capsys, monkeypatch):
    import esail.transfer.spatial.solve as solve

    real = solve.min_time_transfer_3d
    monkeypatch.setattr(solve, "min_time_transfer_3d", lambda *a, **kw: real(*a, **{**kw, "max_work": 2.0}))
    out = tmp_path / "never"
    assert main(["transfer", str(EXAMPLES / "transfer_earth_mars_dates.toml"), "--out", str(out)]) == 1
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1 and "earth -> mars leaving 2032-03-01" in err[0] and "status" in err[0], err
    assert not out.exists()
