"""Scenario files: valid ones load; every malformed one is one clear ScenarioError line."""

import pytest

from esail.constants import DEG, MM_S2
from esail.scenario import ScenarioError, load_scenario, parse_scenario
from esail.thrust.scenario import ThrustScenario


def _write(tmp_path, text, name="s.toml"):
    p = tmp_path / name
    p.write_text(text) if isinstance(text, str) else p.write_bytes(text)
    return p


def test_valid_thrust_scenario_builds_the_model(tmp_path):
    p = _write(tmp_path, 'analysis = "thrust"\n[model]\nname = "classical"\na_c_mm_s2 = 0.5\nalpha_max_deg = 30\n[table]\nnum = 11\nsigned = true\n')
    s = load_scenario(p)
    assert isinstance(s, ThrustScenario)
    m = s.model.build()
    assert m.name == "classical"
    assert m.a_c == pytest.approx(0.5 * MM_S2)
    assert m.alpha_max == pytest.approx(30 * DEG)
    assert s.table.num == 11 and s.table.signed


@pytest.mark.parametrize("text,expected", [
    ('analysis = "thrust"\n[model]\nname = "refined"\na_c_mm_s2 = -1\n',
     r"model\.a_c_mm_s2 = -1: outside the valid range \(0, 1000\] mm/s\^2"),
    ('analysis = "thrust"\n[model]\nname = "yamaguchy"\n', r"model\.name = 'yamaguchy': unknown thrust model; valid names are radial, classical, refined"),
    ('analysis = "thrust"\n[model]\nname = "refined"\nfoo = 1\n', r"model\.foo = 1: unknown key; valid keys here are name, a_c_mm_s2"),
    ('analysis = "thrust"\n[model]\nname = "refined"\na_c_mm_s2 = "1"\n', r"model\.a_c_mm_s2 = '1': wrong type"),
    ('analysis = "thrust"\n[model]\nname = "refined"\na_c_mm_s2 = nan\n', r"model\.a_c_mm_s2 = nan: must be finite"),
    ('analysis = "thrust"\n[model]\nname = "refined"\na_c_mm_s2 = inf\n', r"must be finite"),
    ('analysis = "thrust"\n[model]\nname = "refined"\nalpha_max_deg = 30\n', r"alpha_max_deg is not an option of model 'refined'"),
    ('analysis = "thrust"\n[model]\nname = "refined"\n[table]\nnum = 1\n', r"table\.num = 1: outside the valid range \[2, 100001\]"),
    ('analysis = "thrust"\n[model]\nname = "refined"\n[table]\nsigned = 1\n', r"table\.signed = 1: wrong type"),
    ('analysis = "thrust"\nmodel = "refined"\n', r"model = 'refined': expected a table"),
    ('analysis = "thrust"\n', r"model: missing \(required\)"),
    ('analysis = "thrst"\n', r"analysis = 'thrst': unknown; valid values are 'thrust'"),
    ('[model]\nname = "refined"\n', r"analysis: missing"),
    ('analysis = "thrust"\n[model\nname = "refined"\n', r"not valid TOML"),
    ('', r"empty file"),
    ('   \n\n', r"empty file"),
    (b"\x00\xff\xfe\x89PNG", r"not a text \(UTF-8\) file"),
])
def test_malformed_scenarios_give_one_line(tmp_path, text, expected):
    p = _write(tmp_path, text)
    with pytest.raises(ScenarioError, match=expected) as info:
        load_scenario(p)
    assert "\n" not in str(info.value)
    assert str(p) in str(info.value)


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(ScenarioError, match="no such scenario file"):
        load_scenario(tmp_path / "nope.toml")
    with pytest.raises(ScenarioError, match="is a directory"):
        load_scenario(tmp_path)


def test_several_problems_are_counted():
    with pytest.raises(ScenarioError, match=r"and 1 more problem"):
        parse_scenario({"analysis": "thrust", "model": {"name": "refined", "a_c_mm_s2": -1, "P": 5}})


def test_option_of_another_model_lists_the_right_options():
    with pytest.raises(ScenarioError, match=r"its options: alpha_max_deg, exponent"):
        parse_scenario({"analysis": "thrust", "model": {"name": "classical", "P": 0.9}})
