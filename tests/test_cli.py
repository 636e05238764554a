"""The CLI, in-process: outputs, and one line plus a non-zero exit for every user mistake."""

import csv

import numpy as np
import pytest

from esail.cli import main


def _lines(text):
    return [line for line in text.splitlines() if line.strip()]


def test_help_lists_subcommands(capsys):
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    for cmd in ("thrust", "reproduce", "cases", "info"):
        assert cmd in out


def test_every_subcommand_help_states_units(capsys):
    assert main(["thrust", "--help"]) == 0
    out = capsys.readouterr().out
    for unit in ("[mm/s^2]", "[deg]", "[-]"):
        assert unit in out


def test_version(capsys):
    from esail import __version__

    assert main(["--version"]) == 0
    assert __version__ in capsys.readouterr().out


def test_thrust_writes_csv_and_plots(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["thrust", "--model", "refined", "--num", "91", "--out", str(out)]) == 0
    assert {p.name for p in out.iterdir()} == {"thrust.csv", "cone_gamma.png", "locus.png"}
    rows = list(csv.reader(line for line in open(out / "thrust.csv") if not line.startswith("#")))
    assert rows[0] == ["alpha_n_deg", "alpha_deg", "gamma", "a_r_norm", "a_theta_norm"]
    data = np.array(rows[1:], dtype=float)
    assert data.shape == (91, 5)
    i45 = int(np.argmin(np.abs(data[:, 0] - 45)))
    assert data[i45, 1] == pytest.approx(18.66, abs=0.005)  # alpha(45 deg) to the printed digits (docs/papers-notes.md)


def test_thrust_from_scenario_and_case(tmp_path, capsys):
    s = tmp_path / "s.toml"
    s.write_text('analysis = "thrust"\n[model]\nname = "classical"\nalpha_max_deg = 25\n')
    assert main(["thrust", str(s), "--out", str(tmp_path / "a")]) == 0
    assert "alpha_max=0.436332" in capsys.readouterr().out
    assert main(["thrust", "--case", "dnko-original", "--out", str(tmp_path / "b")]) == 0
    assert "exponent=1.16667" in capsys.readouterr().out


@pytest.mark.parametrize("argv,expected", [
    (["thrust", "--a-c-mm-s2", "-1"], "a_c_mm_s2 = -1.0: outside the valid range"),
    (["thrust", "--a-c-mm-s2", "nan"], "is not finite"),
    (["thrust", "--a-c-mm-s2", "abc"], "is not a number"),
    (["thrust", "--model", "yamaguchy"], "valid names are radial"),
    (["thrust", "--model", "refined", "--alpha-max-deg", "30"], "not an option of model 'refined'"),
    (["thrust", "--case", "nope"], "case = 'nope': unknown; valid names are"),
    (["thrust", "--case", "earth-mars"], "case = 'earth-mars': unknown"),
    (["thrust", "--bogus"], "No such option"),
    (["thrust", "missing.toml"], "no such scenario file"),
    (["reproduce", "--paper", "XYZ"], "Invalid value for '--paper'"),
    (["nosuchcommand"], "No such command"),
])
def test_user_mistakes_give_one_line_and_nonzero_exit(tmp_path, capsys, argv, expected):
    out = tmp_path / "never"
    code = main(argv + (["--out", str(out)] if argv[0] == "thrust" and "--bogus" not in argv else []))
    captured = capsys.readouterr()
    assert code != 0
    lines = _lines(captured.err)
    assert len(lines) == 1, captured.err
    assert lines[0].startswith("esail: error:")
    assert expected in lines[0]
    assert not out.exists()
    assert not list(tmp_path.glob(".never*"))


def test_failed_run_leaves_previous_output_untouched(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["thrust", "--out", str(out)]) == 0
    before = (out / "thrust.csv").read_text()
    assert main(["thrust", "--a-c-mm-s2", "0", "--out", str(out)]) != 0
    assert (out / "thrust.csv").read_text() == before
    assert [p.name for p in tmp_path.iterdir()] == ["o"]


def test_out_that_is_a_file_is_refused(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["thrust", "--out", str(f)]) != 0
    assert "is not a directory" in capsys.readouterr().err
    assert f.read_text() == "x"


def test_list_models_and_cases(capsys):
    assert main(["thrust", "--list-models"]) == 0
    assert "refined" in capsys.readouterr().out
    assert main(["cases", "--kind", "attitude"]) == 0
    out = capsys.readouterr().out
    assert "att-sail-5" in out and "earth-mars" not in out


def test_info(capsys):
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "heyoka" in out
    assert "omni_daily_pressure.csv: Source: NASA/GSFC Space Physics Data Facility, OMNIWeb" in out
