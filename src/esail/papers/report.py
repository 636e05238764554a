"""Run the reproduction parts and write ``index.html``, ``numbers.csv``, ``invariants.csv`` and the figures.

``numbers.csv`` and ``invariants.csv`` hold only what the inputs decide (no timings): two runs of
the same code give the same bytes. Timings are in ``index.html`` only. ``index.html`` opens with
a summary per paper (counts of verdicts, links to the figures) and a table of contents.
"""

from __future__ import annotations

import csv
import html
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

from .. import __version__
from .base import PAPERS, FigureItem, Invariant, Number, Paper, PartResult, TableItem

__all__ = ["PaperResult", "Report", "run_report", "write_report", "percent_text", "NUMBER_COLUMNS",
           "INVARIANT_COLUMNS", "NOTES_PAGE", "NOTES_URL"]

NUMBER_COLUMNS = ("paper", "ref", "quantity", "unit", "published", "computed", "rel_diff",
                  "verdict", "reason", "invariant", "drift")
INVARIANT_COLUMNS = ("paper", "part", "result", "invariant", "drift", "tol", "verdict", "case")
VERDICTS = ("match", "explained", "MISMATCH")
INVARIANT_LABELS = (("kept", "kept"), ("EXCEEDED", "EXCEEDED"), ("no invariant", "none (controlled)"))

# The page that lists the papers' misprints and open inputs with esail's choices. NOTES_URL: its
# address on a published documentation site (empty while there is none: the report then names it).
NOTES_PAGE = "docs/papers-notes.md"
NOTES_URL = ""


@dataclass
class PaperResult:
    """The parts of one paper, as run.

    Parameters
    ----------
    paper : Paper
        The paper.
    parts : list of PartResult
        What each of its parts recorded, in the paper's order.
    """

    paper: Paper
    parts: list[PartResult] = field(default_factory=list)

    @property
    def numbers(self) -> list[Number]:
        """Every published number of the paper's parts, in order."""
        return [n for part in self.parts for n in part.numbers]

    @property
    def figures(self) -> list[FigureItem]:
        """Every figure of the paper's parts, in order."""
        return [f for part in self.parts for f in part.figures]

    def counts(self) -> dict[str, int]:
        """Number of published numbers per verdict.

        Returns
        -------
        dict
            ``{"match": ..., "explained": ..., "MISMATCH": ...}``.
        """
        return _counts(self.numbers)


@dataclass
class Report:
    """The whole reproduction: the papers run, in the report's order.

    Parameters
    ----------
    papers : list of PaperResult
        One entry per paper run.
    """

    papers: list[PaperResult]

    @property
    def numbers(self) -> list[Number]:
        """Every published number, in report order."""
        return [n for p in self.papers for n in p.numbers]

    @property
    def invariants(self) -> list[tuple[str, Invariant]]:
        """(part title, invariant) of every propagation the parts declared, in report order."""
        return [(part.title, i) for p in self.papers for part in p.parts for i in part.invariants]

    @property
    def failed_parts(self) -> list[str]:
        """"paper: part: error" of every part that raised."""
        return [f"{p.paper.key}: {part.title}: {part.error}" for p in self.papers for part in p.parts if part.error]

    def counts(self) -> dict[str, int]:
        """Number of published numbers per verdict.

        Returns
        -------
        dict
            ``{"match": ..., "explained": ..., "MISMATCH": ...}``.
        """
        return _counts(self.numbers)


def _counts(numbers: Sequence[Number]) -> dict[str, int]:
    out = dict.fromkeys(VERDICTS, 0)
    for n in numbers:
        out[n.verdict] += 1
    return out


def run_report(keys: Sequence[str], on_part: Callable[[str, str], None] | None = None,
               workers: int | None = 1, trace: list | None = None) -> Report:
    """Run the parts of the papers ``keys``, in that order.

    Parameters
    ----------
    keys : sequence of str
        Paper keys, e.g. :data:`esail.papers.PAPER_KEYS` for the whole report.
    on_part : callable, optional
        ``on_part(paper_key, text)``, called as each part starts (serial) or finishes
        (parallel), for a progress display.
    workers : int or None
        1: every part in this process, in order; N > 1: on a pool of N processes
        (:func:`esail.papers.parallel.run_parallel`; the same numbers); None: one per core.
    trace : list, optional
        On the pool, where each task's :class:`~esail.papers.parallel.TaskSpan` is appended
        (``bench/bench_reproduce.py``); unused in order.

    Returns
    -------
    Report
        What every part recorded; a part that raised is recorded as failed.
    """
    import os

    n = (os.cpu_count() or 1) if workers is None else int(workers)
    if n > 1:
        from .parallel import run_parallel

        return Report([PaperResult(paper, parts) for paper, parts in run_parallel(keys, n, on_part, trace)])
    results = []
    for key in keys:
        paper = PAPERS[key]
        pr = PaperResult(paper)
        shared: dict = {}          # what the paper's parts leave for its later parts, this run only
        for title, fn in paper.parts:
            if on_part is not None:
                on_part(key, title)
            pr.parts.append(paper.run_part(title, fn, shared))
        results.append(pr)
    return Report(results)


# --- the CSV files -----------------------------------------------------------------------
def _fmt(x: float) -> str:
    if isinstance(x, float) and math.isnan(x):
        return ""
    return f"{x:.6g}"


def _fmt_drift(x: float) -> str:
    """Drifts are orders of magnitude: two significant digits."""
    return "" if math.isnan(x) else f"{x:.1e}"


def _number_row(n: Number) -> dict[str, str]:
    return {"paper": n.paper, "ref": n.ref, "quantity": n.quantity, "unit": n.unit,
            "published": n.published, "computed": _fmt(n.computed), "rel_diff": _fmt(n.rel_diff),
            "verdict": n.verdict, "reason": n.reason, "invariant": n.invariant, "drift": _fmt_drift(n.drift)}


def _invariant_row(part: str, i: Invariant) -> dict[str, str]:
    return {"paper": i.paper, "part": part, "result": i.result, "invariant": i.invariant,
            "drift": _fmt_drift(i.drift), "tol": _fmt_drift(i.tol), "verdict": i.verdict, "case": i.case}


def _write_csv(report: Report, out: Path) -> None:
    with open(out / "numbers.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=NUMBER_COLUMNS)
        w.writeheader()
        for n in report.numbers:
            w.writerow(_number_row(n))
    with open(out / "invariants.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=INVARIANT_COLUMNS)
        w.writeheader()
        for part, i in report.invariants:
            w.writerow(_invariant_row(part, i))


# --- index.html --------------------------------------------------------------------------
_CSS = """
body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;font-size:0.9em;margin:1em 0}th,td{border:1px solid #ccc;padding:3px 6px;text-align:left}
th{background:#f0f0f0}.match,.kept{color:#176117}.EXCEEDED{color:#b00020;font-weight:bold}.explained{color:#8a5a00}.MISMATCH{color:#b00020;font-weight:bold}
td.num{text-align:right;font-variant-numeric:tabular-nums}caption{text-align:left;font-size:0.95em;padding:0 0 3px}
figure{margin:1.5em 0}figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:0.9em;color:#444}
.error{color:#b00020}pre{background:#f7f7f7;padding:0.5em;overflow:auto;font-size:0.8em}
.timing{font-size:0.8em;color:#777}nav ul{margin:0.2em 0}
"""


def _esc(text: str) -> str:
    return html.escape(text)


def percent_text(x: float) -> str:
    """A relative difference as a signed percentage with two significant digits.

    Parameters
    ----------
    x : float
        The relative difference [-] (0.008 for 0.8 %).

    Returns
    -------
    str
        E.g. "+0.80 %", "-0.023 %", "+84 %", "0 %"; below 0.001 % in exponent form ("+1.6e-14 %");
        "" for NaN.
    """
    if math.isnan(x):
        return ""
    p = 100.0 * x
    if p == 0.0:
        return "0 %"
    if abs(p) < 1e-3:
        return f"{p:+.1e} %"
    digits = max(0, 1 - math.floor(math.log10(abs(p))))
    return f"{p:+.{digits}f} %"


def _part_id(paper: Paper, index: int) -> str:
    return f"{paper.key}-part{index + 1}"


def _figure_label(f: FigureItem) -> str:
    """The summary's link text: the paper's figure, or esail's figure id where the paper has none."""
    return f.paper_figure if f.paper_figure.startswith("Fig") else f.id


def _notes_link() -> str:
    name = "Notes on the papers"
    where = (f"<a href='{_esc(NOTES_URL)}'>{name}</a>" if NOTES_URL else
             f"<i>{name}</i> ({NOTES_PAGE} in the esail sources; the page papers-notes/ of the documentation site)")
    return (f"<p>The misprints found in the papers and the inputs they leave open, each with the value esail "
            f"chose and why, are listed in {where}. Every explained difference below states its reason.</p>")


def _overview_html(report: Report) -> list[str]:
    c = report.counts()
    body = [f"<p>{len(report.numbers)} published numbers recomputed: {c['match']} match within the printed digits, "
            f"{c['explained']} differ for a stated reason, {c['MISMATCH']} differ unexplained. "
            f"Every number is computed by this run; nothing is cached. "
            f"<a href='numbers.csv'>numbers.csv</a> has them all.</p>"]
    inv = [i for _, i in report.invariants]
    kept = sum(i.verdict == "kept" for i in inv)
    exceeded = sum(i.verdict == "EXCEEDED" for i in inv)
    body.append(f"<p>{len(inv)} long propagations: {kept} keep their invariant within the stated tolerance, "
                f"{exceeded} exceed it, {len(inv) - kept - exceeded} have none (controlled runs; a control "
                f"experiment checks their integration). <a href='invariants.csv'>invariants.csv</a> has them all.</p>")
    body.append(_notes_link())
    if report.failed_parts:
        body.append("<p class='error'>Failed parts: " + "; ".join(_esc(f) for f in report.failed_parts) + "</p>")
    return body


def _summary_html(report: Report) -> str:
    """One row per paper: verdict counts, invariants, figures (linked) and run time."""
    head = "".join(f"<th>{c}</th>" for c in ("paper", "numbers", "match", "explained", "MISMATCH",
                                             "invariants", "figures", "time"))
    rows = []
    for pr in report.papers:
        p, c = pr.paper, pr.counts()
        inv = [i.verdict for part in pr.parts for i in part.invariants]
        inv_text = ", ".join(f"{inv.count(v)} {label}" for v, label in INVARIANT_LABELS if inv.count(v))
        figs = ", ".join(f"<a href='#{_esc(f.id)}'>{_esc(_figure_label(f))}</a>" for f in pr.figures)
        failed = sum(bool(part.error) for part in pr.parts)
        status = f" <span class='error'>({failed} part(s) failed)</span>" if failed else ""
        cells = [f"<td><a href='#{p.key}'>{p.key}</a>: {_esc(p.title)}{status}</td>",
                 f"<td class='num'>{len(pr.numbers)}</td>"]
        cells += [f"<td class='num {v}'>{c[v]}</td>" for v in VERDICTS]
        cells += [f"<td>{inv_text}</td>", f"<td>{figs}</td>",
                  f"<td class='num'>{sum(part.seconds for part in pr.parts):.0f} s</td>"]
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return f"<h2 id='summary'>Summary</h2><table><tr>{head}</tr>{''.join(rows)}</table>"


def _contents_html(report: Report) -> str:
    items = []
    for pr in report.papers:
        p = pr.paper
        parts = "".join(f"<li><a href='#{_part_id(p, k)}'>{_esc(part.title)}</a></li>"
                        for k, part in enumerate(pr.parts))
        items.append(f"<li><a href='#{p.key}'>{p.key}: {_esc(p.title)}</a>" + (f"<ul>{parts}</ul>" if parts else "")
                     + "</li>")
    return f"<nav><h2 id='contents'>Contents</h2><ul>{''.join(items)}</ul></nav>"


def _numbers_table(numbers: list[Number]) -> str:
    head = "".join(f"<th>{c}</th>" for c in ("ref", "quantity", "unit", "published", "esail", "difference",
                                             "verdict", "invariant drift", "reason"))
    rows = []
    for n in numbers:
        r = _number_row(n)
        drift = f"{r['invariant']}: {r['drift'] or 'none'}" if r["invariant"] else ""
        rows.append(
            "<tr>" + "".join(f"<td>{_esc(r[c])}</td>" for c in ("ref", "quantity", "unit"))
            + f"<td class='num'>{_esc(n.published)}</td><td class='num'>{_esc(r['computed'])}</td>"
            + f"<td class='num'>{_esc(percent_text(n.rel_diff))}</td>"
            + f"<td class='{n.verdict}'>{n.verdict}</td><td>{_esc(drift)}</td><td>{_esc(n.reason)}</td></tr>"
        )
    return f"<table><tr>{head}</tr>{''.join(rows)}</table>"


def _invariants_table(part: str, invariants: list[Invariant]) -> str:
    head = "".join(f"<th>{c}</th>" for c in ("propagation", "invariant", "drift", "tolerance", "verdict",
                                             "case checked"))
    rows = []
    for i in invariants:
        r = _invariant_row(part, i)
        rows.append("<tr>" + "".join(f"<td>{_esc(r[c])}</td>" for c in ("result", "invariant", "drift", "tol"))
                    + f"<td class='{i.verdict}'>{i.verdict}</td><td>{_esc(i.case)}</td></tr>")
    return (f"<p><b>Invariants</b> (largest relative change over the propagation's samples):</p>"
            f"<table><tr>{head}</tr>{''.join(rows)}</table>")


def _table_html(t: TableItem) -> str:
    head = "".join(f"<th>{_esc(c)}</th>" for c in t.columns)
    rows = "".join("<tr>" + "".join(f"<td>{_esc(c)}</td>" for c in row) + "</tr>" for row in t.rows)
    return f"<table><caption>{_esc(t.caption)}</caption><tr>{head}</tr>{rows}</table>"


def _notes_and_tables(part: PartResult) -> list[str]:
    """The part's notes with its tables placed where they were recorded."""
    body = []
    tables = sorted(part.tables, key=lambda t: t.position)
    for k, note in enumerate(part.notes):
        body += [_table_html(t) for t in tables if t.position == k]
        tag = "pre" if "Traceback" in note else "p"
        body.append(f"<{tag}>{_esc(note)}</{tag}>")
    body += [_table_html(t) for t in tables if t.position >= len(part.notes)]
    return body


def _figure_html(paper: Paper, f: FigureItem, figdir: Path) -> str:
    name = f"{f.id}.png"
    f.figure.savefig(figdir / name, dpi=110)
    note = f" {_esc(f.notes)}" if f.notes else ""
    return (f"<figure id='{_esc(f.id)}'><img src='figures/{name}' alt='{_esc(f.id)}'>"
            f"<figcaption><b>Reproduces {paper.key} {_esc(f.paper_figure)}.</b> "
            f"{_esc(f.caption)}{note}</figcaption></figure>")


def _part_html(paper: Paper, index: int, part: PartResult, figdir: Path) -> list[str]:
    body = [f"<h3 id='{_part_id(paper, index)}'>{_esc(part.title)}</h3>"]
    if part.error:
        body.append(f"<p class='error'>This part failed: {_esc(part.error)}</p>")
    body += _notes_and_tables(part)
    if part.numbers:
        body.append(_numbers_table(part.numbers))
    if part.invariants:
        body.append(_invariants_table(part.title, part.invariants))
    body += [_figure_html(paper, f, figdir) for f in part.figures]
    body.append(f"<p class='timing'>computed in {part.seconds:.1f} s</p>")
    return body


def _paper_html(pr: PaperResult, figdir: Path) -> list[str]:
    p, c = pr.paper, pr.counts()
    body = [f"<h2 id='{p.key}'>{p.key}: {_esc(p.title)}</h2><p><i>{_esc(p.citation)}</i></p>",
            f"<p>{len(pr.numbers)} published numbers: {c['match']} match, {c['explained']} explained, "
            f"{c['MISMATCH']} unexplained; {len(pr.figures)} figures.</p>"]
    if p.pending:
        body.append(f"<p><b>Not yet reproduced:</b> {_esc(p.pending)}</p>")
    if not pr.parts:
        body.append("<p>No part of this paper is implemented yet.</p>")
    for k, part in enumerate(pr.parts):
        body += _part_html(p, k, part, figdir)
    return body


def write_report(report: Report, out: Path) -> None:
    """Write the report into a directory.

    Parameters
    ----------
    report : Report
        What :func:`run_report` returned.
    out : pathlib.Path
        A fresh, empty directory; ``index.html``, ``numbers.csv``, ``invariants.csv`` and
        ``figures/`` are written into it.
    """
    figdir = out / "figures"
    figdir.mkdir()
    body = [f"<h1>esail {_esc(__version__)}: reproduction of the four papers</h1>"]
    body += _overview_html(report)
    body += [_summary_html(report), _contents_html(report)]
    for pr in report.papers:
        body += _paper_html(pr, figdir)
    page = (f"<!doctype html><html><head><meta charset='utf-8'><title>esail reproduction report</title>"
            f"<style>{_CSS}</style></head><body>{''.join(body)}</body></html>")
    (out / "index.html").write_text(page, encoding="utf-8")
    _write_csv(report, out)
