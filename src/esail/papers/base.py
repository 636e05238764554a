"""The reproduction-report framework: papers, their parts, figures and published numbers.

A paper module creates one :class:`Paper` and registers parts on it::

    MT = register_paper(Paper("MT", "Minimum-time trajectories ...", "Quarta & Mengali (2016)"))

    @MT.part("Thrust models (Sec. 2 and 4)")
    def thrust_models(ctx: PartContext) -> None:
        ctx.number("Eq. (29)", "d", "", published="0.7477", computed=d, reason="...")
        ctx.figure("MT-fig3", "Fig. 3", "Cone angle and gamma against pitch angle", fig)
        ctx.invariant("Earth-Mars, a_c = 0.1 mm/s^2", "H", res.h_drift, tol=1e-8)

Every long propagation a part reports declares its invariant with :meth:`PartContext.invariant`
(the drift is taken from the result object, never recomputed here); a number computed from that
propagation names it with ``invariant=`` so the drift stands beside it in ``numbers.csv``. A
propagation without an invariant (a controlled run) is declared with ``drift=nan`` and the
control experiment that checks the same integration in the case where one exists.

A later issue adds its paper's analyses as further parts; nothing else changes.
"""

from __future__ import annotations

import math
import time
import traceback
from dataclasses import dataclass, field
from typing import Any, Callable

__all__ = ["Number", "Invariant", "FigureItem", "PartResult", "PartContext", "Paper", "PAPERS", "register_paper"]


def _printed_tolerance(published: str) -> float:
    """Half a unit of the last printed digit of ``published`` ("0.7477" -> 5e-5, "110" -> 0.5)."""
    text = published.strip().lower()
    mantissa = text.split("e")[0]
    exponent = int(text.split("e")[1]) if "e" in text else 0
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 0.5 * 10.0 ** (exponent - decimals)


@dataclass(frozen=True)
class Number:
    """A published number beside the value esail computes for it."""

    paper: str
    ref: str            # equation, figure or section of the paper
    quantity: str
    unit: str
    published: str      # as printed
    computed: float
    tol: float          # absolute tolerance in ``unit``
    reason: str = ""    # why esail's value differs, when it does
    invariant: str = "" # the invariant of the propagation this number comes from ("" if none)
    drift: float = math.nan   # its largest relative change along that propagation

    @property
    def published_value(self) -> float:
        return float(self.published)

    @property
    def abs_diff(self) -> float:
        return self.computed - self.published_value

    @property
    def rel_diff(self) -> float:
        p = self.published_value
        return self.abs_diff / abs(p) if p != 0 else math.nan

    @property
    def agrees(self) -> bool:
        return abs(self.abs_diff) <= self.tol * (1 + 1e-9)

    @property
    def verdict(self) -> str:
        if self.agrees:
            return "match"
        return "explained" if self.reason else "MISMATCH"


@dataclass(frozen=True)
class Invariant:
    """The drift of an integral of the motion along one long propagation of the report.

    ``drift`` is the largest relative change over the propagation's samples (NaN: the run has no
    invariant, e.g. a controlled one, and ``case`` names the control experiment that checks it);
    ``tol`` the bound it must stay under, justified by the integration tolerance (docs/design.md,
    "Invariants in the report").
    """

    paper: str
    result: str         # which propagation (e.g. "E-sail 1, 2000 s, quaternions")
    invariant: str      # e.g. "h_z = rho^2 dphi/dt", "Jacobi constant", "H"
    drift: float
    tol: float
    case: str = ""      # where the invariant holds, when only in a special case

    @property
    def verdict(self) -> str:
        if math.isnan(self.drift):
            return "no invariant"
        return "kept" if self.drift <= self.tol else "EXCEEDED"


@dataclass(frozen=True)
class FigureItem:
    """A figure of esail's, reproducing ``paper_figure`` of the paper."""

    id: str
    paper_figure: str   # e.g. "Fig. 3"
    caption: str
    figure: Any         # matplotlib Figure
    notes: str = ""


@dataclass
class PartResult:
    title: str
    numbers: list[Number] = field(default_factory=list)
    figures: list[FigureItem] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    invariants: list[Invariant] = field(default_factory=list)
    error: str = ""
    seconds: float = 0.0


class PartContext:
    """What a part function receives: collectors for numbers, figures and notes."""

    def __init__(self, paper: "Paper", result: PartResult) -> None:
        self._paper = paper
        self._result = result

    def number(self, ref: str, quantity: str, unit: str, published: str, computed: float,
               tol: float | None = None, reason: str = "", invariant: "Invariant | None" = None) -> Number:
        """Record ``computed`` beside ``published`` (a string as printed). ``tol`` defaults to
        half a unit of the last printed digit. ``invariant``: the :meth:`invariant` record of the
        propagation the number comes from (its drift is shown beside the number)."""
        inv_name, drift = ("", math.nan) if invariant is None else (invariant.invariant, invariant.drift)
        n = Number(self._paper.key, ref, quantity, unit, published, float(computed),
                   _printed_tolerance(published) if tol is None else float(tol), reason, inv_name, float(drift))
        self._result.numbers.append(n)
        return n

    def invariant(self, result: str, invariant: str, drift: float, tol: float, case: str = "") -> Invariant:
        """Record the drift of an invariant along one propagation of the part.

        Parameters
        ----------
        result : str
            Which propagation (shown in the report), e.g. "E-sail 1, 2000 s, quaternions".
        invariant : str
            The integral, e.g. "h_z = rho^2 dphi/dt", or "none (controlled)".
        drift : float
            Its largest relative change over the propagation's samples [-], taken from the
            result object; NaN where the run has no integral.
        tol : float
            The bound the drift must stay under [-] (NaN with no integral).
        case : str
            Where the invariant holds, or the control experiment that checks a run without one.

        Returns
        -------
        Invariant
            The record, to pass as ``invariant=`` to :meth:`number`.
        """
        inv = Invariant(self._paper.key, result, invariant, float(drift), float(tol), case)
        self._result.invariants.append(inv)
        return inv

    def figure(self, id: str, paper_figure: str, caption: str, figure: Any, notes: str = "") -> None:
        self._result.figures.append(FigureItem(id, paper_figure, caption, figure, notes))

    def note(self, text: str) -> None:
        self._result.notes.append(text)


PartFn = Callable[[PartContext], None]


@dataclass
class Paper:
    key: str
    title: str
    citation: str
    pending: str = ""   # what is not implemented yet (shown in the report)
    parts: list[tuple[str, PartFn]] = field(default_factory=list)

    def part(self, title: str) -> Callable[[PartFn], PartFn]:
        """Decorator registering a part of this paper's reproduction."""

        def deco(fn: PartFn) -> PartFn:
            self.parts.append((title, fn))
            return fn

        return deco

    def run_part(self, title: str, fn: PartFn) -> PartResult:
        """Run one part; an exception is recorded in the result, not raised."""
        result = PartResult(title)
        t0 = time.perf_counter()
        try:
            fn(PartContext(self, result))
        except Exception as exc:  # a failing part must not lose the rest of the report
            result.error = f"{type(exc).__name__}: {exc}"
            result.notes.append(traceback.format_exc(limit=4))
        result.seconds = time.perf_counter() - t0
        return result


PAPERS: dict[str, Paper] = {}


def register_paper(paper: Paper) -> Paper:
    PAPERS[paper.key] = paper
    return paper
