"""The reproduction report: one module per paper, each registering its parts.

``run_report(["MT", ...])`` runs them; ``write_report`` writes ``index.html``, ``numbers.csv``
and ``figures/``. See :mod:`esail.papers.base` for how a paper adds a part.
"""

from . import att, mt, dnko, aep  # noqa: F401  (registration)
from .base import PAPER_KEYS, PAPERS, Number, Paper, PartContext
from .report import Report, run_report, write_report

__all__ = ["PAPERS", "PAPER_KEYS", "Number", "Paper", "PartContext", "Report", "run_report", "write_report"]
