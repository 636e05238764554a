"""esail transfer in-process: outputs, presets, scenario files, one-line errors, non-convergence."""

import json
from pathlib import Path

import pytest

from esail.cli import main
from esail.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]


def test_transfer_case_writes_outputs(tmp_path, capsys):
    out = tmp_path / "em"
    assert main(["transfer", "--case", "earth-mars", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "minimum flight time 518.7" in text and "found by:" in text
    s = json.loads((out / "summary.json").read_text())
    assert s["success"] and s["tof_days"] == pytest.approx(518.73, abs=0.02)
    assert s["model"] == "refined" and s["n_switches"] == 2
    head = (out / "history.csv").read_text().splitlines()
    assert any(line.startswith("t_days,r_au,theta_deg") for line in head)
    assert (out / "trajectory.png").stat().st_size > 1000 and (out / "diagnostics.png").stat().st_size > 1000


def test_transfer_options_and_classical_preset(tmp_path, capsys):
    out = tmp_path / "c"
    assert main(["transfer", "--case", "earth-mars-classical", "--out", str(out)]) == 0
    assert json.loads((out / "summary.json").read_text())["tof_days"] == pytest.approx(400.06, abs=0.02)
    # a preset's alpha_max does not carry over to another model
    assert main(["transfer", "--case", "earth-mars-classical", "--model", "refined", "--out", str(out)]) == 0
    assert json.loads((out / "summary.json").read_text())["tof_days"] == pytest.approx(518.73, abs=0.02)


def test_transfer_scenario_study(tmp_path, capsys):
    s = tmp_path / "s.toml"
    s.write_text('analysis = "transfer"\n[transfer]\nr1_au = 1.524\na_c_mm_s2 = 1.0\n'
                 '[study]\nparam = "a_c_mm_s2"\nvalues = [1.0, 0.8]\nmodels = ["refined"]\n')
    out = tmp_path / "st"
    assert main(["transfer", str(s), "--out", str(out)]) == 0
    csv = (out / "study.csv").read_text()
    assert csv.count("refined") == 2 and (out / "study.png").exists()


@pytest.mark.parametrize("argv,expected", [
    (["transfer", "--r1-au", "1.0", "--a-c-mm-s2", "1"], "transfer: r1_au = 1.0 equals r0_au"),
    (["transfer", "--r1-au", "-1", "--a-c-mm-s2", "1"], "transfer.r1_au = -1.0: outside the valid range [0.05, 100] au"),
    (["transfer", "--r1-au", "30", "--a-c-mm-s2", "0.001"], "the solver handles up to 100 years"),
    (["transfer", "--r1-au", "1.5", "--a-c-mm-s2", "0"], "transfer.a_c_mm_s2 = 0.0: outside the valid range"),
    (["transfer", "--r1-au", "1.5", "--a-c-mm-s2", "1", "--model", "classical", "--alpha-max-deg", "95"],
     "transfer.alpha_max_deg = 95.0: outside the valid range (0, 90)"),
    (["transfer", "--r1-au", "1.5", "--a-c-mm-s2", "1", "--alpha-max-deg", "20"],
     "alpha_max_deg is an option of the classical model only"),
    (["transfer", "--r1-au", "1.5", "--a-c-mm-s2", "1", "--theta1-deg", "nan"], "is not finite"),
    (["transfer", "--r1-au", "1.5", "--a-c-mm-s2", "1", "--moving-target"], "moving_target = true needs theta1_deg"),
    (["transfer", "--r1-au", "1.5"], "transfer.a_c_mm_s2: missing"),
    (["transfer", "--case", "earth-venus"], "case = 'earth-venus': unknown"),
])
def test_bad_requests_one_line_exit_2_nothing_written(tmp_path, capsys, argv, expected):
    out = tmp_path / "never"
    assert main(argv + ["--out", str(out)]) == 2
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1 and expected in err[0], err
    assert not out.exists()


def test_non_convergence_is_reported_with_exit_1(tmp_path, capsys, monkeypatch):
    import dataclasses

    import esail.transfer.solve as solve

    real = solve.min_time_transfer

    def hopeless(*args, **kwargs):
        return real(*args, **{**kwargs, "settings": dataclasses.replace(kwargs["settings"], max_work=1.0)})

    monkeypatch.setattr(solve, "min_time_transfer", hopeless)
    out = tmp_path / "never"
    assert main(["transfer", "--case", "earth-mars", "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert "status 1" in err and "best residual" in err and "Tried:" in err
    assert not out.exists()


def test_examples_load():
    for name in ("transfer.toml", "transfer_study.toml"):
        spec = load_scenario(ROOT / "examples" / name)
        assert spec.analysis == "transfer"


def test_scenario_and_api_share_the_default_budget():
    from esail.transfer.scenario import TransferSpec
    from esail.transfer.settings import DEFAULT_MAX_WORK, DEFAULT_TIME_LIMIT, SearchSettings

    spec = TransferSpec(r1_au=1.5, a_c_mm_s2=1.0)
    assert spec.search_seconds == DEFAULT_TIME_LIMIT and spec.max_work == DEFAULT_MAX_WORK
    api = SearchSettings()
    assert api.time_limit == DEFAULT_TIME_LIMIT and api.max_work == DEFAULT_MAX_WORK


def _r1_sweep(tmp_path, r1_au):
    """An `esail sweep` of the transfer target over r1 at 1 mm/s^2 (refined), chained in r1:
    its table sorted by r1."""
    from esail.sweep import read_table

    s = tmp_path / "sw.toml"
    s.write_text('analysis = "sweep"\ntarget = "transfer"\n[fixed]\na_c_mm_s2 = 1.0\nmodel = "refined"\n'
                 f'[grid]\nr1_au = {list(r1_au)}\n[run]\nchain = "r1_au"\n')
    out = tmp_path / "swo"
    assert main(["sweep", str(s), "--serial", "--out", str(out), "--quiet"]) == 0
    table, _ = read_table(out / "table.parquet")
    return table.sort_values("r1")


def test_sweep_target_transfer(tmp_path, capsys):
    table = _r1_sweep(tmp_path, [1.2, 1.3])
    assert table["success"].all()
    assert list(table["tof_days"].round(2)) == [307.96, 373.63]


@pytest.mark.slow  # 95 s on two cores
def test_sweep_chain_carries_a_singular_arc_structure(tmp_path):
    # beyond 1.7 au at 1 mm/s^2 (refined) the optima have singular arcs; the chain passes the
    # multi-arc structure on, so only the first point is a cold start
    table = _r1_sweep(tmp_path, [2.0, 2.5, 3.0])
    assert table["success"].all() and (table["n_singular_arcs"] == 1).all()
    methods = list(table["method"])
    assert "singular-arc continuation" in methods[0]
    assert all(m.startswith("structure continuation from the neighbour") for m in methods[1:])
    # the cold-start values of docs/transfer.md (837.84, 1199.75, 1591.89 days)
    assert list(table["tof_days"].round(2)) == [837.84, 1199.75, 1591.89]
