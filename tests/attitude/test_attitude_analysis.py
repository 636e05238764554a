"""The attitude analysis in the shape every analysis has: registry entry, run(spec), write_outputs,
the input checks in the scenario model, status enums and options objects."""

import pytest

from esail.attitude import (AttitudeStatus, PeriodStatus, RemovalStatus, RootStatus, SimulationOptions,
                            TorqueRemovalStatus, from_case, simulate_attitude)
from esail.scenario import ScenarioError, parse_scenario


def test_registry_entry():
    from esail.registry import get_analysis

    a = get_analysis("attitude")
    assert a.name == "attitude" and a.package == "esail.attitude" and a.papers == ("ATT",)


def test_status_enums_keep_their_integers():
    assert [int(s) for s in AttitudeStatus] == [0, 1, 2]
    assert [int(s) for s in TorqueRemovalStatus] == [0, 1]
    assert [int(s) for s in RemovalStatus] == [0, 1] and [int(s) for s in RootStatus] == [0, 1]
    assert [int(s) for s in PeriodStatus] == [0, 1, 2]
    h = simulate_attitude(from_case("att-sail-5"), 10.0, num=11)
    assert h.success and h.status is AttitudeStatus.OK


def test_simulation_options():
    assert SimulationOptions().num == 2001
    with pytest.raises(TypeError):
        simulate_attitude(from_case("att-sail-5"), 10.0, nmu=11)


def test_the_pitch_to_hold_is_checked_by_the_scenario():
    with pytest.raises(ScenarioError, match=r"control.alpha_n_deg = 95: the pitch angle to hold must be in \(0, 90\)"):
        parse_scenario({"analysis": "attitude", "sail": {"case": "att-sail-1"}, "initial": {"alpha_n_deg": 95.0},
                        "control": {}}, "s.toml")
    spec = parse_scenario({"analysis": "attitude", "sail": {"case": "att-sail-1"}, "control": {"alpha_n_deg": 5.0}},
                          "s.toml")
    assert spec.hold_pitch() == pytest.approx(5.0 * 3.141592653589793 / 180)


def test_run_and_write_outputs_without_the_command(tmp_path):
    from esail.attitude.analysis import run, write_outputs

    spec = parse_scenario({"analysis": "attitude", "sail": {"case": "att-sail-5"}, "run": {"duration_h": 0.005,
                           "num": 51}, "removal": {"num": 3}}, "test")
    result = run(spec, source="test")
    assert result.success and result.closed is None
    files = write_outputs(result, tmp_path)
    assert [f.name for f in files] == ["history.csv", "attitude.png", "thrust.png", "removal.csv", "removal.png",
                                       "summary.json"]
    assert all(f.is_file() for f in files)
    assert (tmp_path / "history.csv").read_text().startswith("# esail")
