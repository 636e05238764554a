"""The reproduction-report framework: papers, their parts, figures and published numbers.

A paper module creates one :class:`Paper` and registers parts on it::

    MT = register_paper(Paper("MT", "Minimum-time trajectories ...", "Quarta & Mengali (2016)"))

    @MT.part("Thrust models (Sec. 2 and 4)")
    def thrust_models(ctx: PartContext) -> None:
        ctx.number("Eq. (29)", "d", "", published="0.7477", computed=d, reason="...")
        ctx.figure("MT-fig3", "Fig. 3", "Cone angle and gamma against pitch angle", fig)
        ctx.invariant("Earth-Mars, a_c = 0.1 mm/s^2", "H", res.h_drift, tol=1e-8)
        ctx.table("Derived parameters", ("sail", "sigma [kg/m/s]"), [("1", "1.2e-9")])

Every long propagation a part reports declares its invariant with :meth:`PartContext.invariant`
(the drift is taken from the result object, never recomputed here); a number computed from that
propagation names it with ``invariant=`` so the drift stands beside it in ``numbers.csv``. A
propagation without an invariant (a controlled run) is declared with ``drift=nan`` and the
control experiment that checks the same integration in the case where one exists.

A paper's further analyses are added as further parts; nothing else changes. The report runs the
papers in the order of :data:`PAPER_KEYS`. A part may leave a costly result for the paper's later
parts of the same run in :attr:`PartContext.shared` (a later part computes it itself where it is
missing, so every part still runs alone).
"""

from __future__ import annotations

import math
import time
import traceback
from dataclasses import dataclass, field
from typing import Any, Callable, Sequence

__all__ = ["Number", "Invariant", "FigureItem", "TableItem", "PartResult", "PartContext", "Paper", "PAPERS",
           "PAPER_KEYS", "register_paper"]


def _paper_keys() -> tuple[str, ...]:
    from ..registry import analyses

    return tuple(key for a in analyses().values() for key in a.papers)


#: The papers of the report, in the report's order: each registered analysis's ``papers``, in the
#: registry's order (the paper module ``esail.papers.<key in lower case>`` registers its parts).
PAPER_KEYS: tuple[str, ...] = _paper_keys()


def _printed_tolerance(published: str) -> float:
    """Half a unit of the last printed digit of ``published`` ("0.7477" -> 5e-5, "110" -> 0.5)."""
    text = published.strip().lower()
    mantissa = text.split("e")[0]
    exponent = int(text.split("e")[1]) if "e" in text else 0
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 0.5 * 10.0 ** (exponent - decimals)


@dataclass(frozen=True)
class Number:
    """A published number beside the value esail computes for it.

    Parameters
    ----------
    paper : str
        Key of the paper (e.g. "MT").
    ref : str
        Equation, figure or section of the paper the number is printed in.
    quantity : str
        What the number is.
    unit : str
        Its unit as printed ("" for a dimensionless number).
    published : str
        The number as printed.
    computed : float
        esail's value [``unit``].
    tol : float
        Absolute tolerance of the comparison [``unit``].
    reason : str
        Why esail's value differs, when it does ("" otherwise).
    invariant : str
        The invariant of the propagation this number comes from ("" if none).
    drift : float
        Its largest relative change along that propagation [-] (NaN if none).
    """

    paper: str
    ref: str
    quantity: str
    unit: str
    published: str
    computed: float
    tol: float
    reason: str = ""
    invariant: str = ""
    drift: float = math.nan

    @property
    def published_value(self) -> float:
        """The printed number as a float [``unit``]."""
        return float(self.published)

    @property
    def abs_diff(self) -> float:
        """esail's value minus the printed one [``unit``]."""
        return self.computed - self.published_value

    @property
    def rel_diff(self) -> float:
        """The difference relative to the printed value [-] (NaN where that is 0)."""
        p = self.published_value
        return self.abs_diff / abs(p) if p != 0 else math.nan

    @property
    def agrees(self) -> bool:
        """Whether the difference is within the tolerance."""
        return abs(self.abs_diff) <= self.tol * (1 + 1e-9)

    @property
    def verdict(self) -> str:
        """"match", "explained" (differs, with a reason) or "MISMATCH" (differs unexplained)."""
        if self.agrees:
            return "match"
        return "explained" if self.reason else "MISMATCH"


@dataclass(frozen=True)
class Invariant:
    """The drift of an integral of the motion along one long propagation of the report.

    Parameters
    ----------
    paper : str
        Key of the paper.
    result : str
        Which propagation (e.g. "E-sail 1, 2000 s, quaternions").
    invariant : str
        The integral, e.g. "h_z = rho^2 dphi/dt", "Jacobi constant", "H".
    drift : float
        Its largest relative change over the propagation's samples [-]; NaN: the run has no
        invariant (a controlled one) and ``case`` names the control experiment that checks it.
    tol : float
        The bound the drift must stay under [-], justified by the integration tolerance
        (docs/design.md, "Invariants in the report").
    case : str
        Where the invariant holds, when only in a special case.
    """

    paper: str
    result: str
    invariant: str
    drift: float
    tol: float
    case: str = ""

    @property
    def verdict(self) -> str:
        """"kept", "EXCEEDED" or "no invariant"."""
        if math.isnan(self.drift):
            return "no invariant"
        return "kept" if self.drift <= self.tol else "EXCEEDED"


@dataclass(frozen=True)
class FigureItem:
    """A figure of esail's, reproducing ``paper_figure`` of the paper.

    Parameters
    ----------
    id : str
        File stem and HTML anchor (e.g. "MT-fig3").
    paper_figure : str
        The paper's figure it reproduces (e.g. "Fig. 3"), or where in the paper it belongs.
    caption : str
        The caption.
    figure : matplotlib.figure.Figure
        The figure.
    notes : str
        Further text after the caption.
    """

    id: str
    paper_figure: str
    caption: str
    figure: Any
    notes: str = ""


@dataclass(frozen=True)
class TableItem:
    """A table of derived values in a part (shown in ``index.html``, not in the CSV files).

    Parameters
    ----------
    caption : str
        What the table shows, with the conditions that hold for every row.
    columns : tuple of str
        The column headers, each with its unit.
    rows : tuple of tuple of str
        The cells, formatted.
    position : int
        The number of the part's notes written before it (the table is shown after them).
    """

    caption: str
    columns: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    position: int = 0


@dataclass
class PartResult:
    """What one part of a paper recorded.

    Parameters
    ----------
    title : str
        The part's title.
    numbers : list of Number
        The published numbers it recomputed.
    figures : list of FigureItem
        Its figures.
    notes : list of str
        Its paragraphs (a traceback where it failed).
    invariants : list of Invariant
        The invariants of its long propagations.
    tables : list of TableItem
        Its tables of derived values.
    error : str
        The exception that ended it ("" when it completed).
    seconds : float
        Its run time [s].
    """

    title: str
    numbers: list[Number] = field(default_factory=list)
    figures: list[FigureItem] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    invariants: list[Invariant] = field(default_factory=list)
    tables: list[TableItem] = field(default_factory=list)
    error: str = ""
    seconds: float = 0.0


class PartContext:
    """What a part function receives: collectors for numbers, figures, tables and notes.

    Parameters
    ----------
    paper : Paper
        The paper the part belongs to.
    result : PartResult
        Where the records go.
    shared : dict, optional
        What the paper's earlier parts of this run left for its later ones (one dict per paper
        and run; a fresh one when not given).

    Attributes
    ----------
    shared : dict
        The dict above: a part stores a costly result here under a documented key, and a later
        part reads it, computing it itself where it is missing.
    """

    def __init__(self, paper: "Paper", result: PartResult, shared: dict[str, Any] | None = None) -> None:
        self._paper = paper
        self._result = result
        self.shared: dict[str, Any] = {} if shared is None else shared

    def number(self, ref: str, quantity: str, unit: str, published: str, computed: float,
               tol: float | None = None, reason: str = "", invariant: "Invariant | None" = None) -> Number:
        """Record ``computed`` beside ``published``.

        Parameters
        ----------
        ref : str
            Equation, figure or section of the paper.
        quantity : str
            What the number is.
        unit : str
            Its unit as printed ("" if dimensionless).
        published : str
            The number as printed.
        computed : float
            esail's value [``unit``].
        tol : float, optional
            Absolute tolerance [``unit``]; default half a unit of the last printed digit.
        reason : str
            Why esail's value differs, where it does.
        invariant : Invariant, optional
            The :meth:`invariant` record of the propagation the number comes from (its drift is
            shown beside the number).

        Returns
        -------
        Number
            The record.
        """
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
        """Record a figure.

        Parameters
        ----------
        id : str
            File stem and anchor, unique in the report (e.g. "MT-fig3").
        paper_figure : str
            The paper's figure it reproduces (e.g. "Fig. 3").
        caption : str
            The caption.
        figure : matplotlib.figure.Figure
            The figure.
        notes : str
            Further text after the caption.
        """
        self._result.figures.append(FigureItem(id, paper_figure, caption, figure, notes))

    def note(self, text: str) -> None:
        """Record a paragraph of the part.

        Parameters
        ----------
        text : str
            The paragraph (plain text).
        """
        self._result.notes.append(text)

    def table(self, caption: str, columns: Sequence[str], rows: Sequence[Sequence[str]]) -> None:
        """Record a table of derived values, shown after the notes recorded so far.

        Parameters
        ----------
        caption : str
            What the table shows, with the conditions common to every row.
        columns : sequence of str
            Column headers, each with its unit.
        rows : sequence of sequence of str
            The formatted cells, one sequence per row, as many cells as columns.

        Raises
        ------
        ValueError
            If a row has another number of cells than there are columns.
        """
        cols = tuple(str(c) for c in columns)
        cells = tuple(tuple(str(c) for c in row) for row in rows)
        for row in cells:
            if len(row) != len(cols):
                raise ValueError(f"table {caption!r}: a row has {len(row)} cells for {len(cols)} columns")
        self._result.tables.append(TableItem(caption, cols, cells, len(self._result.notes)))


PartFn = Callable[[PartContext], None]


@dataclass
class Paper:
    """One paper of the report and its parts.

    Parameters
    ----------
    key : str
        Short key (e.g. "MT"), one of :data:`PAPER_KEYS`.
    title : str
        The paper's title.
    citation : str
        Authors, journal, volume, year, pages.
    pending : str
        What is not implemented yet (shown in the report); "" when all is.
    parts : list of (str, callable)
        The registered parts, (title, function), in the report's order.
    shared_results : list of (str, callable)
        The costly results several parts use, (``shared`` key, function of no argument): when
        the parts run in parallel (:func:`esail.papers.parallel.run_parallel`) each is computed
        once, before the paper's parts, which find it in ``ctx.shared``.
    independent_parts : set of str
        The titles of the parts that use none of them (registered with ``independent=True``).
    costs : dict of str to float
        The declared cost of a part (by title) or shared result (by key): its CPU seconds on the
        reference machine, the parallel report's scheduling hint (the longest first; 1 s where
        none is declared). It changes no number.
    """

    key: str
    title: str
    citation: str
    pending: str = ""
    parts: list[tuple[str, PartFn]] = field(default_factory=list)
    shared_results: list[tuple[str, Callable[[], Any]]] = field(default_factory=list)
    independent_parts: set[str] = field(default_factory=set)
    costs: dict[str, float] = field(default_factory=dict)

    def shares(self, key: str, fn: Callable[[], Any], cost: float = 1.0) -> None:
        """Declare a result several of the paper's parts use (see ``shared_results``).

        A part still finds it missing when run alone (or in the serial report, where the first
        part that needs it stores it), and computes it itself.

        Parameters
        ----------
        key : str
            The key in ``ctx.shared``.
        fn : callable
            ``fn()`` computes it (in a worker of the parallel report: a module-level function).
        cost : float
            Its CPU seconds, for the schedule (see ``costs``).
        """
        self.shared_results.append((key, fn))
        self.costs[key] = float(cost)

    def part(self, title: str, independent: bool = False, cost: float = 1.0) -> Callable[[PartFn], PartFn]:
        """Decorator registering a part of this paper's reproduction.

        Parameters
        ----------
        title : str
            The part's title in the report.
        independent : bool
            The part uses none of the paper's ``shared_results``: the parallel report runs it
            without waiting for them (it is listed in ``independent_parts``).
        cost : float
            Its CPU seconds, for the schedule (see ``costs``).

        Returns
        -------
        callable
            The decorator; it returns the function unchanged.
        """

        def deco(fn: PartFn) -> PartFn:
            self.parts.append((title, fn))
            self.costs[title] = float(cost)
            if independent:
                self.independent_parts.add(title)
            return fn

        return deco

    def run_part(self, title: str, fn: PartFn, shared: dict[str, Any] | None = None) -> PartResult:
        """Run one part; an exception is recorded in the result, not raised.

        Parameters
        ----------
        title : str
            The part's title.
        fn : callable
            The part function, called with a :class:`PartContext`.
        shared : dict, optional
            The paper's :attr:`PartContext.shared` of this run (a fresh one when not given).

        Returns
        -------
        PartResult
            What the part recorded, with its run time and, if it raised, the error.
        """
        result = PartResult(title)
        t0 = time.perf_counter()
        try:
            fn(PartContext(self, result, shared))
        except Exception as exc:  # a failing part must not lose the rest of the report
            result.error = f"{type(exc).__name__}: {exc}"
            result.notes.append(traceback.format_exc(limit=4))
        result.seconds = time.perf_counter() - t0
        return result


PAPERS: dict[str, Paper] = {}


def register_paper(paper: Paper) -> Paper:
    """Add ``paper`` to :data:`PAPERS` under its key.

    Parameters
    ----------
    paper : Paper
        The paper.

    Returns
    -------
    Paper
        The same paper, for ``MT = register_paper(Paper(...))``.
    """
    PAPERS[paper.key] = paper
    return paper
