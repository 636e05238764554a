"""esail displaced (older name esail dnko): design and map from options or a scenario file; one-line errors."""

import json

import numpy as np
import pytest

from esail.cli import main


def test_type2_design_from_options(capsys):
    assert main(["dnko", "--r-au", "1", "--psi-deg", "80", "--type2"]) == 0
    out = capsys.readouterr().out
    assert "cone angle = 10.0000 deg" in out and "branch 1" in out and "branch 2" in out


def test_scenario_with_map_writes_results(tmp_path, capsys):
    s = tmp_path / "d.toml"
    s.write_text('analysis = "dnko"\n[orbit]\nr_au = 1.2\npsi_deg = 5.0\nperiod_days = 700.0\n'
                 '[map]\npsi_deg = { start = 0.0, stop = 90.0, num = 91 }\nw = { start = 0.0, stop = 2.0, num = 101 }\n')
    out = tmp_path / "o"
    assert main(["dnko", str(s), "--out", str(out)]) == 0
    res = json.loads((out / "result.json").read_text())
    assert res["orbit"]["psi_deg"] == 5.0 and len(res["orbit"]["branches"]) == 2
    assert res["map"]["corrected"]["critical_elevation_deg"] == pytest.approx(15.22, abs=0.05)
    z = np.load(out / "map.npz")
    assert z["status"].shape == (101, 91)
    assert (out / "map.png").stat().st_size > 1000


@pytest.mark.parametrize("argv,expected", [
    (["dnko", "--r-au", "1", "--psi-deg", "30", "--period-days", "365"], "exceeds the refined model's maximum"),
    (["dnko", "--r-au", "1", "--psi-deg", "95", "--type2"], "orbit.psi_deg = 95.0: outside the valid range [0, 90]"),
    (["dnko", "--r-au", "-1", "--psi-deg", "5", "--type2"], "orbit.r_au = -1.0: outside the valid range"),
    (["dnko", "--r-au", "1", "--psi-deg", "5", "--period-days", "-3"], "orbit.period_days = -3.0"),
    (["dnko", "--r-au", "1", "--psi-deg", "5"], "give exactly one of period_days"),
    (["dnko", "--r-au", "1", "--psi-deg", "80", "--period-days", "300", "--branch", "2", "--model", "classical"],
     "branch = 2: the classical model"),
    (["dnko"], "nothing to do"),
])
def test_bad_requests_one_line(tmp_path, capsys, argv, expected):
    out = tmp_path / "never"
    assert main(argv + ["--out", str(out)]) != 0
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1 and expected in err[0], err
    assert not out.exists()


def test_new_and_old_names_give_the_same_result(tmp_path, capsys):
    text = '[orbit]\nr_au = 1.0\npsi_deg = 80.0\ntype2 = true\n'
    outputs = []
    for command, key in (("displaced", "displaced"), ("dnko", "dnko"), ("displaced", "dnko")):
        s = tmp_path / f"{command}-{key}.toml"
        s.write_text(f'analysis = "{key}"\n' + text)
        out = tmp_path / f"out-{command}-{key}"
        assert main([command, str(s), "--out", str(out)]) == 0
        outputs.append((out / "result.json").read_text())
        assert "cone angle = 10.0000 deg" in capsys.readouterr().out
    assert outputs[0] == outputs[1] == outputs[2]


def test_scenario_of_another_analysis_is_refused(tmp_path, capsys):
    s = tmp_path / "t.toml"
    s.write_text('analysis = "thrust"\n[model]\nname = "refined"\n')
    assert main(["displaced", str(s)]) != 0
    err = capsys.readouterr().err
    assert 'analysis = \'thrust\': esail displaced needs analysis = "displaced"' in err, err
