"""esail attitude in-process, the attitude scenario files, sweep targets, figures and the ATT report."""

import csv
import json
import math
from pathlib import Path

import pytest

from esail.cli import main
from esail.scenario import ScenarioError, load_scenario, parse_scenario

ROOT = Path(__file__).resolve().parents[2]


def _rows(path):
    return list(csv.DictReader(line for line in open(path) if not line.startswith("#")))


def test_attitude_case_writes_outputs_and_summary(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["attitude", "--case", "att-sail-5", "--duration-h", "0.02", "--num", "201", "--control",
                 "--control-duration-h", "0.1", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "sigma1/sigma = 0.993791 (Eq. 40)" in printed and "closed loop (eq40)" in printed
    names = {p.name for p in out.iterdir()}
    assert names == {"history.csv", "attitude.png", "thrust.png", "removal.csv", "removal.png", "summary.json",
                     "closed_loop.csv", "closed_loop.png"}
    rows = _rows(out / "history.csv")
    assert len(rows) == 201 and float(rows[0]["alpha_n_deg"]) == pytest.approx(10.0)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["sail"]["N"] == 100
    assert round(summary["removal_at_alpha_n0"]["sigma1_ratio_eq40"], 4) == 0.9938
    assert summary["closed_loop"]["pitch_range_deg"] < 0.05
    drift = summary["free"]["invariant_drift"]          # issue 14: the run's invariants, 1000 rtol
    assert drift["sun_line_momentum"] < 1e-9 and drift["energy"] < 1e-9 and drift["spin_rate"] < 1e-9
    assert "invariants kept to" in printed
    rem = _rows(out / "removal.csv")
    assert float(rem[-1]["alpha_n_deg"]) == pytest.approx(10.0)
    assert float(rem[-1]["sigma1_ratio_root"]) == pytest.approx(0.993787, abs=1e-6)


def test_attitude_from_options_and_scenario_file(tmp_path, capsys):
    s = tmp_path / "a.toml"
    s.write_text('analysis = "attitude"\n[sail]\nN = 20\nL_km = 3.0\nomega_rph = 20.0\nV_kv = 15.0\n'
                 '[initial]\nalpha_n_deg = 5.0\n[run]\nduration_h = 0.01\nnum = 101\nform = "euler312"\n')
    assert main(["attitude", str(s), "--out", str(tmp_path / "a")]) == 0
    summary = json.loads((tmp_path / "a" / "summary.json").read_text())
    assert summary["sail"]["L"] == 3000.0 and summary["free"]["form"] == "euler312"
    assert "command line" not in (tmp_path / "a" / "history.csv").read_text().splitlines()[0]
    # options override the file
    assert main(["attitude", str(s), "--tethers", "40", "--out", str(tmp_path / "b")]) == 0
    assert json.loads((tmp_path / "b" / "summary.json").read_text())["sail"]["N"] == 40
    assert main(["attitude", "--tethers", "8", "--length-km", "1", "--omega-rph", "60", "--duration-h", "0.005",
                 "--out", str(tmp_path / "c")]) == 0


def test_example_scenario_loads():
    spec = load_scenario(ROOT / "examples" / "attitude.toml")
    assert spec.analysis == "attitude" and spec.sail.build().N == 100
    assert spec.control.start == "zero-drift"


@pytest.mark.parametrize("argv,expected", [
    (["attitude", "--tethers", "5", "--length-km", "1", "--omega-rph", "10"], "sail.N = 5: the sail needs an even number"),
    (["attitude", "--tethers", "2", "--length-km", "1", "--omega-rph", "10"], "sail.N = 2"),
    (["attitude", "--length-km", "-1", "--tethers", "10", "--omega-rph", "10"], "sail.L_km = -1.0: outside the valid range"),
    (["attitude", "--case", "att-sail-2", "--voltage-kv", "0.5"], "must exceed the solar-wind potential"),
    (["attitude", "--case", "att-sail-2", "--omega-rph", "0"], "sail.omega_rph = 0.0: outside the valid range"),
    (["attitude", "--case", "att-sail-2", "--inertia-kg-m2", "-3"], "sail.I_t_kg_m2 = -3.0"),
    (["attitude", "--case", "att-sail-9"], "case = 'att-sail-9': unknown"),
    (["attitude", "--case", "att-sail-2", "--alpha-n-deg", "nan"], "is not finite"),
    (["attitude", "--case", "att-sail-2", "--duration-h", "-1"], "run.duration_h = -1.0"),
    (["attitude", "--tethers", "10"], "give case = \"att-sail-N\" or all of N, L_km, omega_rph"),
    (["attitude", "--form", "euler321"], "Invalid value for '--form'"),
    (["attitude", "nosuch.toml"], "no such scenario file"),
])
def test_user_mistakes_give_one_line_exit_2_and_write_nothing(tmp_path, capsys, argv, expected):
    out = tmp_path / "never"
    assert main(argv + ["--out", str(out)]) == 2
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1 and err[0].startswith("esail: error:") and expected in err[0], err
    assert not out.exists() and not list(tmp_path.glob(".never*"))


def test_wrong_analysis_in_scenario_file(tmp_path, capsys):
    s = tmp_path / "t.toml"
    s.write_text('analysis = "thrust"\n[model]\nname = "refined"\n')
    assert main(["attitude", str(s), "--out", str(tmp_path / "x")]) == 2
    assert "esail attitude needs analysis = \"attitude\"" in capsys.readouterr().err


@pytest.mark.parametrize("data,expected", [
    ({"sail": {"case": "att-sail-1", "bogus": 1}}, "sail.bogus = 1: unknown key"),
    ({"sail": {"N": 100.0, "L_km": 1.0, "omega_rph": 1.0}}, "sail.N = 100.0: wrong type"),
    ({"sail": {"case": "att-sail-1"}, "control": {"law": "pid"}}, "control.law = 'pid'"),
    ({"sail": {"case": "att-sail-1"}, "control": {"alpha_n_deg": 95.0}}, "control.alpha_n_deg = 95.0"),
    ({"sail": {"case": "att-sail-1"}, "run": {"num": 1}}, "run.num = 1: outside the valid range [2, 2000001]"),
    ({"sail": {"case": "att-sail-1", "lam": 1.0}}, "sail.lam = 1.0: outside the valid range [-1, 1)"),
])
def test_scenario_errors_name_key_value_and_range(data, expected):
    with pytest.raises(ScenarioError) as err:
        parse_scenario({"analysis": "attitude", **data}, "s.toml")
    assert expected in str(err.value)


def test_sweep_targets_of_the_attitude_analysis():
    from esail.sweep import grid, run_sweep
    from esail.sweep.targets import get_target

    t = get_target("attitude-removal")
    out = t.fn(N=100.0, L=10e3, omega=8.69 * 2 * math.pi / 3600, alpha_n=math.radians(10))
    assert round(out["sigma1_ratio_eq40"], 4) == 0.9938 and round(out["sigma1_ratio_root"], 4) == 0.9938
    p = get_target("attitude-periods")
    res = run_sweep(p.fn, grid(N=[100.0, 200.0]), fixed={"L": 10e3, "omega": 8.69 * 2 * math.pi / 3600,
                                                          "alpha_n": math.radians(10)}, workers=1, progress=False)
    tab = res.table
    assert list(tab["success"]) == [True, True]
    assert tab["pitch_period_exact"].iloc[0] == pytest.approx(15.3798, abs=1e-4)


def test_figures_draw_result_objects():
    import matplotlib

    matplotlib.use("Agg")
    from esail.attitude import from_case, removal_curves, simulate_attitude, simulate_torque_removal
    from esail.plotting.attitude import (
        plot_axis, plot_closed_loop_azimuth, plot_closed_loop_pitch, plot_drift_vs_tethers, plot_pitch, plot_removal,
        plot_thrust,
    )

    s = from_case("att-sail-5")
    h = simulate_attitude(s, 30.0, num=31)
    c = simulate_torque_removal(s, 200.0, num=51)
    for fn, arg in ((plot_pitch, h), (plot_axis, h), (plot_thrust, h), (plot_closed_loop_pitch, [c]),
                    (plot_closed_loop_azimuth, [c]), (plot_drift_vs_tethers, [[c]]),
                    (plot_removal, removal_curves({"5": s}, [0.0, 0.1], [0.1]))):
        ax = fn(arg)
        assert ax.lines


def test_att_report_numbers_match_or_are_explained(monkeypatch):
    from esail.papers import run_report
    from esail.papers.base import PAPERS

    # the flying part (issue 19) has no published numbers and takes minutes: the slow test below
    att = PAPERS["ATT"]
    monkeypatch.setattr(att, "parts", [p for p in att.parts if not p[0].startswith("Flying")])
    report = run_report(["ATT"])
    assert not report.failed_parts, report.failed_parts
    bad = [n for n in report.numbers if n.verdict == "MISMATCH"]
    assert not bad, bad
    assert len(report.numbers) >= 15


@pytest.mark.slow  # ten coupled flights of MT's transfers at two bounds: minutes on two cores
def test_att_flying_part_tables_the_modulation_each_sail_needs():
    from esail.papers.att_fly import BOUNDS, fly_part
    from esail.papers.base import PAPERS, PartContext, PartResult

    result = PartResult("flying")
    fly_part(PartContext(PAPERS["ATT"], result))
    (table,) = result.tables
    rows = table.rows
    assert len(rows) == 10 and [r[2] for r in rows] == [str(k) for k in range(1, 6)] * 2
    for a_c in ("1", "0.1"):
        need = [float(r[3]) for r in rows if r[0] == a_c]
        assert all(b > a for a, b in zip(need, need[1:]))              # grows from sail 1 to sail 5
        for r, n in zip([r for r in rows if r[0] == a_c], need):
            assert list(r[6:9]) == ["yes" if n <= 100 * b else "no" for b in BOUNDS]
