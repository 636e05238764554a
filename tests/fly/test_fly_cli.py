"""``esail fly``, its scenario and the ``fly`` sweep target (issue 19, point 6)."""

import json
from pathlib import Path

import pytest

from esail.cli import main
from esail.constants import AU, DEG, MM_S2, RPH

ROOT = Path(__file__).resolve().parents[2]
QUICK = ["--rtol", "1e-8", "--num", "101"]


def test_fly_writes_the_flight_and_its_figures(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["fly", str(ROOT / "examples" / "fly.toml"), *QUICK, "--out", str(out)]) == 0
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted(["flight.csv", "pointing.png", "modulation.png", "voltages.png", "spin.png",
                            "summary.json"])
    s = json.loads((out / "summary.json").read_text())
    # sail 3 needs 2.17% (docs/fly.md): flyable at 5%, with the switch error after the coast
    assert s["flight"]["status"] == 0 and 0.02 < s["flight"]["modulation_needed"] < 0.025
    assert s["flight"]["switch_errors_deg"][0] > 45.0 and s["flight"]["tof_penalty_days"] > 0.0
    assert "flight (OK)" in capsys.readouterr().out


@pytest.mark.slow
def test_an_unflyable_bound_is_a_result(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["fly", "--m-max", "0.01", *QUICK, "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["flight"]["status"] == 1 and not s["success"] and "not flyable" in s["message"]


@pytest.mark.parametrize("argv, words", [
    (["--m-max", "1"], "m_max"),
    (["--m-max", "0"], "m_max"),
    (["--no-tether-inertia"], "too slow"),
    (["--max-work", "10"], "did not converge"),
])
def test_bad_input_is_one_line_and_writes_nothing(argv, words, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["fly", *argv, *QUICK, "--out", str(out)]) != 0
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1 and err[0].startswith("esail: error:") and words in err[0], err
    assert not out.exists()


def test_every_scenario_key_is_in_the_reference(tmp_path):
    """The generated scenario reference (docs/hooks.py) lists every key of ``analysis = "fly"``,
    each with its meaning."""
    import sys

    import esail.fly.scenario as sc

    sys.path.insert(0, str(ROOT / "docs"))
    try:
        from hooks import _scenarios
    finally:
        sys.path.pop(0)
    _scenarios(tmp_path / "scenarios.md")
    text = (tmp_path / "scenarios.md").read_text()
    fly = text[text.index('## `analysis = "fly"`'):]
    fly = fly[:fly.find("\n## ", 1)] if "\n## " in fly[1:] else fly
    for model in (sc.FlyScenario, sc.FlyTransferSpec, sc.FlyLawSpec, sc.FlyFlightSpec, sc.FlyGuidanceSpec,
                  sc.FlySailSpec, sc.FlyArrivalSpec):
        for name in model.model_fields:
            rows = [line for line in fly.splitlines() if line.startswith(f"| `{name}` |")]
            assert rows, f"{model.__name__}.{name} is not in the scenario reference"


def test_sweep_target_flies_a_design():
    """The target ``fly``: sail 1 (N = 500, L = 2 km, 43.46 rph) needs 0.73% on MT Earth-Mars; a
    bound under it fails the point, and the hub alone (no tether inertia) is a refused design."""
    from esail.fly.targets import fly_point
    from esail.sweep.targets import all_targets

    target = all_targets()["fly"]
    assert {"N", "L_km", "omega_rph", "m_max"} <= set(target.params)
    kw = dict(N=500, L=2000.0, omega=43.46 * RPH, r0=AU, r1=1.524 * AU, a_c=1.0 * MM_S2)
    ok = fly_point(m_max=0.01, **kw)
    assert ok.success and 0.006 < ok.outputs["modulation_needed"] < 0.01
    assert ok.outputs["switch_error"] > 45 * DEG and ok.outputs["miss_position"] > 1e3
    tight = fly_point(m_max=0.005, **kw)
    assert not tight.success and tight.outputs["flyable"] == 0.0


@pytest.mark.slow
def test_guidance_from_the_command_line(tmp_path):
    out = tmp_path / "out"
    assert main(["fly", "--guidance", "resolve", *QUICK, "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["guidance"]["method"] == "resolve" and s["guidance"]["status"] == 0
    assert s["guidance"]["miss_position_km"] < 1e-2 * s["flight"]["miss_position_km"]
    rows = (out / "guidance.csv").read_text().splitlines()
    assert rows[[r.startswith("#") for r in rows].index(False)].split(",")[:2] == ["t_days", "converged"]
    assert len([r for r in rows if not r.startswith("#")]) == 1 + s["guidance"]["replans"]


def test_an_arrival_orbit_excludes_r1_and_guidance():
    from esail.errors import InputError
    from esail.scenario import parse_scenario

    base = {"analysis": "fly", "arrival": {"a_au": 1.0, "i_deg": 5.0}}
    assert parse_scenario(base, "test").arrival.orbit().i == pytest.approx(5 * DEG)
    with pytest.raises(InputError, match="r1_au"):
        parse_scenario({**base, "transfer": {"r1_au": 1.5}}, "test")
    with pytest.raises(InputError, match="planar"):
        parse_scenario({**base, "guidance": {"method": "replan"}}, "test")


@pytest.mark.slow
def test_fly_a_3d_plane_change(tmp_path):
    """``[arrival]``: a 5 deg plane change at 1 au, flown open loop (docs/fly.md: needs 2.85%,
    32.9 deg off the command after the coast)."""
    path = tmp_path / "pc.toml"
    path.write_text('analysis = "fly"\n[transfer]\na_c_mm_s2 = 1.0\n[arrival]\na_au = 1.0\ni_deg = 5.0\n')
    out = tmp_path / "out"
    assert main(["fly", str(path), *QUICK, "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["flight"]["status"] == 0 and 0.027 < s["flight"]["modulation_needed"] < 0.03
    assert 30.0 < s["flight"]["switch_errors_deg"][0] < 36.0
