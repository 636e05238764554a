"""The reproduction report: one module per paper, each registering its parts.

``run_report(["MT", ...])`` runs them; ``write_report`` writes ``index.html``, ``numbers.csv``
and ``figures/``. See :mod:`esail.papers.base` for how a paper adds a part. The papers are
those of the registered analyses (:attr:`esail.registry.Analysis.papers`), in the registry's order.
"""

import importlib

from .base import PAPER_KEYS, PAPERS, Number, Paper, PartContext
from .report import Report, run_report, write_report

for _key in PAPER_KEYS:  # each paper module registers its parts (esail.papers.att, .mt, ...)
    importlib.import_module(f"{__name__}.{_key.lower()}")
del _key

__all__ = ["PAPERS", "PAPER_KEYS", "Number", "Paper", "PartContext", "Report", "run_report", "write_report"]
