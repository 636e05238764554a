"""The reproduction-report framework and the thrust-model sections."""

import csv

import pytest

from esail.cli import main
from esail.papers import PAPER_KEYS, PAPERS
from esail.papers.base import Paper, _printed_tolerance


@pytest.mark.parametrize("printed,tol", [("0.7477", 5e-5), ("110", 0.5), ("109.7", 0.05), ("4.93e-5", 5e-8)])
def test_tolerance_is_half_the_last_printed_digit(printed, tol):
    assert _printed_tolerance(printed) == pytest.approx(tol)


def test_verdicts():
    p = Paper("X", "t", "c")

    def part(ctx):
        ctx.number("Eq. 1", "q", "", "0.7477", 0.74774)
        ctx.number("Eq. 2", "q", "", "0.7477", 0.7478, reason="misprint")
        ctx.number("Eq. 3", "q", "", "0.7477", 0.7490)

    result = p.run_part("t", part)
    assert [n.verdict for n in result.numbers] == ["match", "explained", "MISMATCH"]
    assert result.numbers[0].rel_diff == pytest.approx(0.4 / 7477, rel=1e-6)


def test_a_failing_part_is_recorded_not_raised():
    p = Paper("X", "t", "c")

    def part(ctx):
        raise RuntimeError("boom")

    result = p.run_part("t", part)
    assert "RuntimeError: boom" in result.error


def test_every_paper_is_registered():
    assert set(PAPERS) == {"ATT", "MT", "DNKO", "AEP"}
    assert sorted(PAPER_KEYS) == sorted(PAPERS) and PAPER_KEYS[0] == "ATT"   # the report's order


@pytest.mark.parametrize("rel,text", [(0.0, "0 %"), (0.008, "+0.80 %"), (-0.000229, "-0.023 %"),
                                      (0.842, "+84 %"), (0.0243, "+2.4 %"), (1.6e-16, "+1.6e-14 %"),
                                      (float("nan"), "")])
def test_relative_differences_are_shown_as_percentages(rel, text):
    from esail.papers.report import percent_text

    assert percent_text(rel) == text


def test_a_table_row_must_fill_the_columns():
    p = Paper("X", "t", "c")

    def part(ctx):
        ctx.table("caption", ("a [m]", "b [s]"), [("1", "2", "3")])

    assert "ValueError" in p.run_part("t", part).error


def test_index_opens_with_a_summary_and_contents_and_shows_tables(tmp_path):
    """Per-paper counts and figure links at the top, a table of contents, a part's table where it
    was recorded, differences in percent, and the link to the notes on the papers."""
    from matplotlib.figure import Figure

    from esail.papers.report import PaperResult, Report, write_report

    p = Paper("X", "A paper", "c")

    def part(ctx):
        ctx.note("first note")
        ctx.table("Derived values", ("case", "value [m]"), [("one", "1.5"), ("two", "2.5")])
        ctx.note("second note")
        ctx.number("Eq. 1", "q", "", "0.7477", 0.74774)
        ctx.number("Eq. 2", "q", "", "0.7477", 0.7478, reason="misprint")
        ctx.invariant("run A", "H", 3e-13, 1e-9)
        ctx.figure("X-fig3", "Fig. 3", "A caption.", Figure())

    result = p.run_part("A part", part)
    assert not result.error, result.error
    out = tmp_path / "rep"
    out.mkdir()
    write_report(Report([PaperResult(p, [result])]), out)
    html = (out / "index.html").read_text()
    summary = html[html.index("id='summary'"):html.index("id='contents'")]
    assert "<a href='#X'>X</a>" in summary and "<a href='#X-fig3'>Fig. 3</a>" in summary
    assert "<td class='num match'>1</td>" in summary and "<td class='num explained'>1</td>" in summary
    assert "<td>1 kept</td>" in summary
    assert "<a href='#X-part1'>A part</a>" in html and "<h3 id='X-part1'>" in html
    assert "<figure id='X-fig3'>" in html and "Reproduces X Fig. 3." in html
    assert html.index("first note") < html.index("Derived values") < html.index("second note")
    assert "<td>two</td><td>2.5</td>" in html
    assert "+0.0053 %" in html and "+0.013 %" in html
    assert "Notes on the papers" in html and "papers-notes" in html
    rows = list(csv.DictReader(open(out / "numbers.csv")))
    assert [r["rel_diff"] for r in rows] == ["5.34974e-05", "0.000133743"]     # the CSV keeps the fraction


@pytest.fixture(scope="module")
def full_report(tmp_path_factory):
    """One full `esail reproduce` for the tests below (the MT transfers alone take ~40 s)."""
    out = tmp_path_factory.mktemp("report") / "rep"
    code = main(["reproduce", "--out", str(out), "--quiet"])
    return code, out


@pytest.mark.slow  # the whole report (its fixture): 4-7 min on two cores; tests/test_report.py::test_reproduce_one_paper runs by default
def test_every_published_number_matches_or_is_explained(full_report):
    code, out = full_report
    assert code == 0, "a report part failed"
    rows = list(csv.DictReader(open(out / "numbers.csv")))
    assert rows, "no published number was recomputed"
    assert {r["paper"] for r in rows} == {"ATT", "MT", "DNKO", "AEP"}
    bad = [r for r in rows if r["verdict"] not in ("match", "explained")]
    assert not bad, bad
    assert all(r["reason"] for r in rows if r["verdict"] == "explained")


@pytest.mark.slow  # the whole report (its fixture): 4-7 min on two cores; tests/test_report.py::test_reproduce_one_paper runs by default
def test_reproduce_writes_the_report(full_report):
    code, out = full_report
    html = (out / "index.html").read_text()
    mt = [f"MT-fig{i}" for i in (3, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18)]
    for fig in mt + ["DNKO-fig1", "DNKO-fig3", "DNKO-fig4", "DNKO-fig5", "DNKO-fig6", "DNKO-fig7", "DNKO-fig8",
                "ATT-fig4", "ATT-fig5", "ATT-fig6", "ATT-fig7", "ATT-fig9"]:
        assert (out / "figures" / f"{fig}.png").stat().st_size > 1000
        assert f"figures/{fig}.png" in html
    assert "Reproduces MT Fig. 3." in html
    rows = list(csv.DictReader(open(out / "numbers.csv")))
    assert rows and set(rows[0]) == {"paper", "ref", "quantity", "unit", "published", "computed", "rel_diff",
                                     "verdict", "reason", "invariant", "drift"}


def test_invariant_verdicts_and_the_drift_beside_a_number(tmp_path):
    from esail.papers.report import PaperResult, Report, write_report

    p = Paper("X", "t", "c")

    def part(ctx):
        ok = ctx.invariant("run A", "H", 3e-13, 1e-9)
        ctx.invariant("run B", "h_z", 2e-6, 1e-9)
        ctx.invariant("run C", "none (controlled)", float("nan"), float("nan"), case="control run above")
        ctx.number("Eq. 1", "q", "", "0.7477", 0.74774, invariant=ok)

    result = p.run_part("t", part)
    assert [i.verdict for i in result.invariants] == ["kept", "EXCEEDED", "no invariant"]
    out = tmp_path / "rep"
    out.mkdir()
    write_report(Report([PaperResult(p, [result])]), out)
    rows = list(csv.DictReader(open(out / "numbers.csv")))
    assert rows[0]["invariant"] == "H" and rows[0]["drift"] == "3.0e-13"
    inv = list(csv.DictReader(open(out / "invariants.csv")))
    assert [r["verdict"] for r in inv] == ["kept", "EXCEEDED", "no invariant"]
    assert inv[1]["drift"] == "2.0e-06" and inv[1]["tol"] == "1.0e-09"
    html = (out / "index.html").read_text()
    assert "class='EXCEEDED'" in html and "1 exceed it" in html


def test_the_csv_files_do_not_depend_on_timings(tmp_path):
    """numbers.csv and invariants.csv hold only what the inputs decide: the same results with
    other part timings give the same bytes (timings are in index.html only)."""
    from esail.papers.report import PaperResult, Report, write_report

    p = Paper("X", "t", "c")

    def part(ctx):
        inv = ctx.invariant("run A", "H", 3.14159e-13, 1e-9)
        ctx.number("Eq. 1", "q", "", "0.7477", 0.74774, invariant=inv)

    outs = []
    for k, seconds in enumerate((0.5, 123.4)):
        result = p.run_part("t", part)
        result.seconds = seconds
        out = tmp_path / f"rep{k}"
        out.mkdir()
        write_report(Report([PaperResult(p, [result])]), out)
        outs.append(out)
    for name in ("numbers.csv", "invariants.csv"):
        assert (outs[0] / name).read_bytes() == (outs[1] / name).read_bytes()
    assert (outs[0] / "index.html").read_text() != (outs[1] / "index.html").read_text()


@pytest.mark.slow  # the whole report (its fixture): 4-7 min on two cores; tests/test_report.py::test_reproduce_one_paper runs by default
def test_every_long_propagation_keeps_its_invariant(full_report):
    """Issue 14, point 5: each paper's long propagations declare their invariant (or that they have
    none, with the control experiment that checks the integration), and every drift is within its
    stated tolerance."""
    code, out = full_report
    rows = list(csv.DictReader(open(out / "invariants.csv")))
    assert {r["paper"] for r in rows if r["verdict"] == "kept"} == {"ATT", "MT", "DNKO", "AEP"}
    assert all(r["verdict"] in ("kept", "no invariant") for r in rows), [r for r in rows if r["verdict"] == "EXCEEDED"]
    assert all(r["case"] for r in rows if r["verdict"] == "no invariant")
    names = " ".join(r["invariant"] for r in rows if r["verdict"] == "kept")
    for inv in ("H (maximised Hamiltonian", "Jacobi constant", "h_z = rho^2 dphi/dt", "angular momentum vector",
                "L_z", "energy"):
        assert inv in names
    numbers = list(csv.DictReader(open(out / "numbers.csv")))
    with_drift = [r for r in numbers if r["invariant"] and r["drift"]]
    assert {r["paper"] for r in with_drift} == {"MT"}        # AEP's numbers come from controlled runs
    assert all(float(r["drift"]) <= 1e-8 for r in with_drift)
    assert any(r["paper"] == "AEP" and r["invariant"] == "none (controlled)" for r in numbers)


def test_reproduce_one_paper(tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["reproduce", "--paper", "dnko", "--out", str(out), "--quiet"]) == 0
    rows = list(csv.DictReader(open(out / "numbers.csv")))
    assert {r["paper"] for r in rows} == {"DNKO"}
