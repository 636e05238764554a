"""The equilibria analysis in the shape every analysis has: registry entry, run(spec), write_outputs,
status enums, options objects and the old name ``aep`` as an alias."""

import json

import pytest

from esail.constants import YEAR
from esail.equilibria import (ClosedLoopStatus, Feedback, MonteCarloStatus, RandomWindSettings, RunOptions,
                              aep_at_distance, simulate)
from esail.errors import InputError
from esail.scenario import parse_scenario


def test_registry_entry_and_alias():
    from esail.registry import canonical_name, get_analysis

    a = get_analysis("equilibria")
    assert a.name == "equilibria" and a.aliases == ("aep",) and a.papers == ("AEP",)
    assert canonical_name("aep") == "equilibria"


def test_old_and_new_scenario_keys_give_the_same_model():
    data = {"aep": {"rho_sun0": 0.980521}, "simulation": {"duration_years": 1.0}}
    old = parse_scenario({"analysis": "aep", **data}, "s.toml")
    new = parse_scenario({"analysis": "equilibria", **data}, "s.toml")
    assert old == new and new.analysis == "equilibria"


def test_status_enums_keep_their_integers():
    assert [int(s) for s in ClosedLoopStatus] == [0, 1, 2]
    assert [int(s) for s in MonteCarloStatus] == [0, 1, 2]
    r = simulate(aep_at_distance(0.980521), Feedback(5.0), 0.5 * YEAR)
    assert r.success and r.status is ClosedLoopStatus.OK and r.status == 0


def test_options_are_validated_objects():
    assert RunOptions().rtol == 1e-12 and RunOptions(backend="scipy").backend == "scipy"
    with pytest.raises(TypeError):
        simulate(aep_at_distance(0.980521), Feedback(5.0), YEAR, sample_intervall=1.0)
    with pytest.raises(InputError, match="k1"):
        RandomWindSettings(k1=-1.0)
    with pytest.raises(InputError, match="leg"):
        RandomWindSettings(duration=YEAR, leg=2 * YEAR)


def test_run_and_write_outputs_without_the_command(tmp_path):
    from esail.equilibria.analysis import run, write_outputs

    spec = parse_scenario({"analysis": "equilibria", "aep": {"a_c0_mm_s2": 0.3},
                           "simulation": {"duration_years": 1.0}}, "test")
    result = run(spec, source="test")
    assert result.success and result.status == 0 and "held the AEP" in result.message
    files = write_outputs(result, tmp_path)
    assert [f.name for f in files] == ["summary.json", "trajectory.csv", "trajectory.png", "distance_beta.png",
                                       "eigenvalues.png"]
    assert all(f.is_file() for f in files)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["source"] == "test" and summary["run"]["status"] == 0


def test_both_command_names(tmp_path):
    from esail.cli import main

    for name in ("equilibria", "aep"):
        out = tmp_path / name
        assert main([name, "--case", "aep-0.3", "--duration-years", "0.5", "--out", str(out)]) == 0
        assert (out / "summary.json").is_file()
