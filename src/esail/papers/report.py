"""Run the reproduction parts and write ``index.html``, ``numbers.csv``, ``invariants.csv`` and the figures.

``numbers.csv`` and ``invariants.csv`` hold only what the inputs decide (no timings): two runs of
the same code give the same bytes. Timings are in ``index.html`` only.
"""

from __future__ import annotations

import csv
import html
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

from .. import __version__
from .base import PAPERS, Invariant, Number, Paper, PartResult

__all__ = ["PaperResult", "Report", "run_report", "write_report", "NUMBER_COLUMNS", "INVARIANT_COLUMNS"]

NUMBER_COLUMNS = ("paper", "ref", "quantity", "unit", "published", "computed", "rel_diff",
                  "verdict", "reason", "invariant", "drift")
INVARIANT_COLUMNS = ("paper", "part", "result", "invariant", "drift", "tol", "verdict", "case")


@dataclass
class PaperResult:
    paper: Paper
    parts: list[PartResult] = field(default_factory=list)


@dataclass
class Report:
    papers: list[PaperResult]

    @property
    def numbers(self) -> list[Number]:
        return [n for p in self.papers for part in p.parts for n in part.numbers]

    @property
    def invariants(self) -> list[tuple[str, Invariant]]:
        """(part title, invariant) of every propagation the parts declared, in report order."""
        return [(part.title, i) for p in self.papers for part in p.parts for i in part.invariants]

    @property
    def failed_parts(self) -> list[str]:
        return [f"{p.paper.key}: {part.title}: {part.error}" for p in self.papers for part in p.parts if part.error]

    def counts(self) -> dict[str, int]:
        out = {"match": 0, "explained": 0, "MISMATCH": 0}
        for n in self.numbers:
            out[n.verdict] += 1
        return out


def run_report(keys: Sequence[str], on_part: Callable[[str, str], None] | None = None) -> Report:
    """Run the parts of the papers ``keys`` (in that order); ``on_part(paper, part)`` is told of each start."""
    results = []
    for key in keys:
        paper = PAPERS[key]
        pr = PaperResult(paper)
        for title, fn in paper.parts:
            if on_part is not None:
                on_part(key, title)
            pr.parts.append(paper.run_part(title, fn))
        results.append(pr)
    return Report(results)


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


_CSS = """
body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;font-size:0.9em;margin:1em 0}th,td{border:1px solid #ccc;padding:3px 6px;text-align:left}
th{background:#f0f0f0}.match,.kept{color:#176117}.EXCEEDED{color:#b00020;font-weight:bold}.explained{color:#8a5a00}.MISMATCH{color:#b00020;font-weight:bold}
figure{margin:1.5em 0}figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:0.9em;color:#444}
.error{color:#b00020}pre{background:#f7f7f7;padding:0.5em;overflow:auto;font-size:0.8em}
"""


def _numbers_table(numbers: list[Number]) -> str:
    head = "".join(f"<th>{c}</th>" for c in ("ref", "quantity", "unit", "published", "esail", "rel. diff", "verdict",
                                             "invariant drift", "reason"))
    rows = []
    for n in numbers:
        r = _number_row(n)
        drift = f"{r['invariant']}: {r['drift'] or 'none'}" if r["invariant"] else ""
        rows.append(
            "<tr>" + "".join(f"<td>{html.escape(r[c])}</td>" for c in ("ref", "quantity", "unit", "published", "computed", "rel_diff"))
            + f"<td class='{n.verdict}'>{n.verdict}</td><td>{html.escape(drift)}</td><td>{html.escape(n.reason)}</td></tr>"
        )
    return f"<table><tr>{head}</tr>{''.join(rows)}</table>"


def _invariants_table(part: str, invariants: list[Invariant]) -> str:
    head = "".join(f"<th>{c}</th>" for c in ("propagation", "invariant", "drift", "tolerance", "verdict",
                                             "case checked"))
    rows = []
    for i in invariants:
        r = _invariant_row(part, i)
        rows.append("<tr>" + "".join(f"<td>{html.escape(r[c])}</td>" for c in ("result", "invariant", "drift", "tol"))
                    + f"<td class='{i.verdict}'>{i.verdict}</td><td>{html.escape(i.case)}</td></tr>")
    return (f"<p><b>Invariants</b> (largest relative change over the propagation's samples):</p>"
            f"<table><tr>{head}</tr>{''.join(rows)}</table>")


def write_report(report: Report, out: Path) -> None:
    """Write the report into the (fresh, empty) directory ``out``."""
    figdir = out / "figures"
    figdir.mkdir()
    body = [f"<h1>esail {html.escape(__version__)}: reproduction of the four papers</h1>"]
    c = report.counts()
    body.append(
        f"<p>{len(report.numbers)} published numbers recomputed: {c['match']} match within the printed digits, "
        f"{c['explained']} differ for a stated reason, {c['MISMATCH']} differ unexplained. "
        f"Every number is computed by this run; nothing is cached. "
        f"<a href='numbers.csv'>numbers.csv</a> has them all.</p>"
    )
    inv = [i for _, i in report.invariants]
    kept = sum(i.verdict == "kept" for i in inv)
    exceeded = sum(i.verdict == "EXCEEDED" for i in inv)
    body.append(f"<p>{len(inv)} long propagations: {kept} keep their invariant within the stated tolerance, "
                f"{exceeded} exceed it, {len(inv) - kept - exceeded} have none (controlled runs; a control "
                f"experiment checks their integration). <a href='invariants.csv'>invariants.csv</a> has them all.</p>")
    if report.failed_parts:
        body.append("<p class='error'>Failed parts: " + "; ".join(html.escape(f) for f in report.failed_parts) + "</p>")
    for pr in report.papers:
        p = pr.paper
        body.append(f"<h2 id='{p.key}'>{p.key}: {html.escape(p.title)}</h2><p><i>{html.escape(p.citation)}</i></p>")
        if p.pending:
            body.append(f"<p><b>Not yet reproduced:</b> {html.escape(p.pending)}</p>")
        if not pr.parts:
            body.append("<p>No part of this paper is implemented yet.</p>")
        for part in pr.parts:
            body.append(f"<h3>{html.escape(part.title)}</h3>")
            if part.error:
                body.append(f"<p class='error'>This part failed: {html.escape(part.error)}</p>")
            for note in part.notes:
                tag = "pre" if "Traceback" in note else "p"
                body.append(f"<{tag}>{html.escape(note)}</{tag}>")
            if part.numbers:
                body.append(_numbers_table(part.numbers))
            if part.invariants:
                body.append(_invariants_table(part.title, part.invariants))
            for f in part.figures:
                name = f"{f.id}.png"
                f.figure.savefig(figdir / name, dpi=110)
                note = f" {html.escape(f.notes)}" if f.notes else ""
                body.append(
                    f"<figure><img src='figures/{name}' alt='{html.escape(f.id)}'>"
                    f"<figcaption><b>Reproduces {p.key} {html.escape(f.paper_figure)}.</b> "
                    f"{html.escape(f.caption)}{note}</figcaption></figure>"
                )
            body.append(f"<p style='font-size:0.8em;color:#777'>computed in {part.seconds:.1f} s</p>")
    page = (f"<!doctype html><html><head><meta charset='utf-8'><title>esail reproduction report</title>"
            f"<style>{_CSS}</style></head><body>{''.join(body)}</body></html>")
    (out / "index.html").write_text(page, encoding="utf-8")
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
