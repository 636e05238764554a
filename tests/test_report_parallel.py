"""The report's parts run on a pool of processes (esail.papers.parallel) give the serial report's numbers."""

import pytest

from esail.papers.base import PAPERS, Paper


def _paper_with_a_figure():
    p = Paper("XPAR", "t", "c")

    @p.part("drawn")
    def drawn(ctx):
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots()
        ax.plot([0, 1], [0, ctx.shared.get("slope", 0.0)])
        ctx.figure("XPAR-fig1", "Fig. 1", "a line", fig)
        ctx.number("Eq. (1)", "the slope", "", "2", ctx.shared.get("slope", float("nan")))

    @p.part("alone", independent=True)
    def alone(ctx):
        ctx.note(f"shared here: {sorted(ctx.shared)}")

    p.shares("slope", lambda: 2.0)
    return p


def test_a_part_run_for_the_pool_renders_its_figures_and_sees_the_shared_results(monkeypatch, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    from esail.papers.parallel import PngFigure, _run_one, _shared_results
    from esail.papers.report import PaperResult, Report, write_report

    p = _paper_with_a_figure()
    monkeypatch.setitem(PAPERS, "XPAR", p)
    shared = _shared_results("XPAR", None)
    assert shared == {"slope": 2.0}
    res = _run_one("XPAR", 0, shared)
    assert not res.error, res.error
    (fig,) = res.figures
    assert isinstance(fig.figure, PngFigure) and fig.figure.png.startswith(b"\x89PNG")
    assert res.numbers[0].computed == 2.0 and res.numbers[0].verdict == "match"
    write_report(Report([PaperResult(p, [res])]), tmp_path)
    assert (tmp_path / "figures" / "XPAR-fig1.png").read_bytes() == fig.figure.png
    with pytest.raises(ValueError, match="dpi"):
        fig.figure.savefig(tmp_path / "x.png", dpi=300)
    assert p.independent_parts == {"alone"}        # sent to the pool before the shared result is computed


def test_a_shared_result_that_raises_is_left_to_the_parts(monkeypatch):
    from esail.papers.parallel import _shared_results

    p = Paper("XPAR", "t", "c")
    p.shares("bad", lambda: 1 / 0)
    monkeypatch.setitem(PAPERS, "XPAR", p)
    assert _shared_results("XPAR", None) == {}


@pytest.mark.slow
def test_parallel_report_gives_the_serial_numbers(tmp_path):
    # two worker processes (spawned: each imports esail) against this process, DNKO's parts
    import csv

    from esail.papers.report import run_report, write_report

    rows = []
    for workers, out in ((1, tmp_path / "serial"), (2, tmp_path / "pool")):
        report = run_report(["DNKO"], workers=workers)
        assert not report.failed_parts, report.failed_parts
        out.mkdir()
        write_report(report, out)
        rows.append((out / "numbers.csv").read_text())
    assert rows[0] == rows[1] and len(list(csv.reader(rows[0].splitlines()))) > 5


def test_the_schedule_sends_the_longest_ready_task_first_and_a_shared_result_with_its_parts(monkeypatch):
    from esail.papers.parallel import _Schedule

    p = Paper("XSCH", "t", "c")
    for title, cost, independent in (("short", 1.0, True), ("long", 10.0, True), ("after", 5.0, False),
                                     ("tiny", 0.5, True)):
        p.part(title, independent=independent, cost=cost)(lambda ctx: None)
    p.shares("s", lambda: 1.0, cost=3.0)          # 3 s, and 5 s of a part waiting for it: 8 s
    monkeypatch.setitem(PAPERS, "XSCH", p)
    sch = _Schedule.of(["XSCH"])
    sent = [sch.next() for _ in range(2)]
    assert [(k, shared) for _, _, _, k, shared in sent] == [(1, False), (0, True)]   # long, then the shared result
    assert sch.waiting["XSCH"] == [2]
    sch.shared_back("XSCH", "s", 2.5)
    assert sch.shared["XSCH"] == {"s": 2.5} and sch.waiting["XSCH"] == []
    assert [sch.next()[3] for _ in range(3)] == [2, 0, 3]                           # after, short, tiny
    assert not sch.ready
