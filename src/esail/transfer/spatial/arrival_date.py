"""An arrival date fixed, the departure free in a window: the latest departure whose minimum-time
transfer arrives on that date.

For a sail the flight time is the minimum one: a later departure arrives later unless its flight
is shorter by more than the delay. So the departures that arrive on a given date A are the roots
of f(d) = d + T(d) - A over the window, T(d) the minimum flight time of
:func:`.missions.body_transfer`. The last root is the latest departure that still arrives on A
(leaving earlier, the sail would arrive before A; leaving later, after it). :func:`arrival_on`
scans the window at evenly spaced dates (each from its neighbour's extremal), takes the last
change of sign of f, and closes it by a fixed number of regula falsi (Illinois) steps, each
solve from the nearest converged date: the same input gives the same answer.

A change of sign can also be a jump of T(d) (the cold start reaching another family, see
docs/transfer.md, "Known limitation"); the root is then accepted only where |f| is within
:data:`TOLERANCE`, otherwise the result says that the flight time jumps there.

A departure *and* an arrival both fixed are :mod:`.fixed_dates` (the smallest a_c that makes
them).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from ...constants import DAY
from ...errors import InputError, check_range

__all__ = ["ArrivalDateStatus", "ArrivalDateResult", "arrival_on", "regula_falsi", "TOLERANCE"]

#: The largest |departure + flight time - arrival date| of an accepted root [s] (one minute).
TOLERANCE = 60.0


class ArrivalDateStatus(enum.IntEnum):
    """The status of an :class:`ArrivalDateResult`.

    Attributes
    ----------
    OK : 0
        A departure in the window arrives on the date (to :data:`TOLERANCE`).
    TOO_EARLY : 1
        Even the window's first departure arrives after the date.
    TOO_LATE : 2
        Even the window's last departure arrives before the date (a later window is needed).
    JUMP : 3
        The arrival crosses the date only where the flight time jumps (another family).
    NOT_CONVERGED : 4
        Too few dates of the scan converged to bracket the date.
    """

    OK = 0
    TOO_EARLY = 1
    TOO_LATE = 2
    JUMP = 3
    NOT_CONVERGED = 4


@dataclass(frozen=True)
class ArrivalDateResult:
    """Outcome of :func:`arrival_on` (epochs in s TDB past J2000).

    Parameters
    ----------
    success : bool
        Whether a departure arriving on the date was found.
    status : ArrivalDateStatus
        The outcome's code.
    message : str
        What happened.
    arrival_epoch : float
        The arrival date asked for [s TDB].
    transfer : BodyTransferResult or None
        The transfer from the latest departure that arrives on the date (None without one).
    epochs : numpy.ndarray
        The scanned departures [s TDB] (n,).
    arrivals : numpy.ndarray
        Their minimum-time arrivals [s TDB] (n,) (nan where not converged).
    solves : int
        Transfers solved (the scan and the root's steps).
    """

    success: bool
    status: ArrivalDateStatus
    message: str
    arrival_epoch: float
    transfer: Any
    epochs: np.ndarray
    arrivals: np.ndarray
    solves: int

    @property
    def departure_epoch(self) -> float:
        """The departure found [s TDB] (nan without one)."""
        return self.transfer.departure_epoch if self.transfer is not None else math.nan


def arrival_on(departure_body: Any, target: Any, arrival_date: Any, start: Any, end: Any, a_c: float,
               model: str = "refined", *, dates: int = 9, steps: int = 16, **transfer: Any) -> ArrivalDateResult:
    """The latest departure in [start, end] whose minimum-time transfer arrives on ``arrival_date``.

    Parameters
    ----------
    departure_body, target : str or body
        The bodies (as :func:`.missions.body_transfer`).
    arrival_date : str or float
        The arrival: an ISO date (bare: UTC) or an epoch [s TDB past J2000].
    start, end : str or float
        The departure window, before the arrival date.
    a_c : float
        Characteristic acceleration [m/s^2].
    model : str
        The thrust model.
    dates : int
        Departure dates of the scan that brackets the root, in [2, 1000].
    steps : int
        Regula falsi steps at most on the bracket, in [1, 100].
    **transfer
        Options of :func:`.missions.body_transfer` (``v_inf``, ``flyby``, ``max_work``, ``alpha_max``).

    Returns
    -------
    ArrivalDateResult
        The departure and its transfer, or ``success`` False with the reason.

    Raises
    ------
    InputError
        For a malformed date, a window that is empty or ends after the arrival date, or the
        inputs :func:`.missions.body_transfer` refuses.
    """
    from .missions import departure_epoch

    check_range("dates", dates, 2, 1000)
    check_range("steps", steps, 1, 100)
    t_a, t_s, t_e = (departure_epoch(x) for x in (arrival_date, start, end))
    if not t_e > t_s:
        raise InputError(f"window end = {end!r}: must come after the start ({start!r})")
    if not t_e < t_a:
        raise InputError(f"window end = {end!r}: must come before the arrival date ({arrival_date!r})")
    solver = _Solver(departure_body, target, a_c, model, transfer, t_a)
    epochs = np.linspace(t_s, t_e, int(dates))
    arrivals = np.array([solver.arrival(e) for e in epochs])
    found = _latest_bracket(epochs, arrivals - t_a)
    if isinstance(found, ArrivalDateStatus):
        return _failure(found, t_a, epochs, arrivals, solver.solves)
    d = regula_falsi(lambda e: solver.arrival(e) - t_a, *found, steps)
    best = solver.near(d)
    f = best.arrival_epoch - t_a if best is not None else math.inf
    if best is None or abs(f) > TOLERANCE:
        return _failure(ArrivalDateStatus.JUMP, t_a, epochs, arrivals, solver.solves, f)
    from ...bodies.dates import format_date

    msg = (f"leave on {format_date(best.departure_epoch, precision=0)}: {best.tof_days:.3f} days, arriving on "
           f"the date to {abs(f):.2g} s")
    return ArrivalDateResult(True, ArrivalDateStatus.OK, msg, t_a, best, epochs, arrivals, solver.solves)


class _Solver:
    """The arrival epochs of body transfers by departure epoch, each from the nearest converged one."""

    def __init__(self, departure_body: Any, target: Any, a_c: float, model: str, opts: dict, t_a: float) -> None:
        from .missions import NearestStart

        self.starts, self.t_a = NearestStart(departure_body, target, a_c, model, **opts), t_a

    @property
    def solves(self) -> int:
        return self.starts.solves

    def near(self, e: float) -> Any:
        return self.starts.near(e)

    def arrival(self, e: float) -> float:
        res = self.starts.solve(e)
        return res.arrival_epoch if res.success else math.nan


def _latest_bracket(epochs: np.ndarray, f: np.ndarray) -> tuple | ArrivalDateStatus:
    """(d_lo, f_lo, d_hi, f_hi) of the last change of sign of f over the converged dates."""
    ok = np.isfinite(f)
    if ok.sum() < 2:
        return ArrivalDateStatus.NOT_CONVERGED
    e, g = epochs[ok], f[ok]
    if np.all(g > 0.0):
        return ArrivalDateStatus.TOO_EARLY
    if np.all(g < 0.0):
        return ArrivalDateStatus.TOO_LATE
    for i in range(len(g) - 1, 0, -1):
        if g[i - 1] <= 0.0 <= g[i] or g[i - 1] >= 0.0 >= g[i]:
            return e[i - 1], g[i - 1], e[i], g[i]
    return ArrivalDateStatus.NOT_CONVERGED


def regula_falsi(f: Callable[[float], float], a: float, fa: float, b: float, fb: float, steps: int,
                 tol: float = TOLERANCE) -> float:
    """Regula falsi with the Illinois modification on a bracket, a fixed number of steps at most.

    Parameters
    ----------
    f : callable
        The function (nan where it cannot be evaluated: the search stops there).
    a, fa, b, fb : float
        The bracket's ends and f there (opposite signs).
    steps : int
        Evaluations of f at most.
    tol : float
        |f| at which a point is accepted.

    Returns
    -------
    float
        The last point: a root to ``tol`` unless the steps ran out or f could not be evaluated.
    """
    side = 0
    c = a if abs(fa) < abs(fb) else b
    for _ in range(steps):
        if abs(fa) <= tol or abs(fb) <= tol or fa == fb:
            return a if abs(fa) <= abs(fb) else b
        c = (a * fb - b * fa) / (fb - fa)
        fc = f(c)
        if not math.isfinite(fc) or abs(fc) <= tol:
            return c
        if (fc > 0.0) == (fb > 0.0):
            b, fb = c, fc
            if side == -1:
                fa *= 0.5
            side = -1
        else:
            a, fa = c, fc
            if side == 1:
                fb *= 0.5
            side = 1
    return c


def _failure(status: ArrivalDateStatus, t_a: float, epochs: np.ndarray, arrivals: np.ndarray, solves: int,
             f: float = math.nan) -> ArrivalDateResult:
    why = {ArrivalDateStatus.TOO_EARLY: "even the window's first departure arrives after the date",
           ArrivalDateStatus.TOO_LATE: "even the window's last departure arrives before the date: a later window "
                                       "reaches it",
           ArrivalDateStatus.JUMP: f"the arrival crosses the date only where the flight time jumps (off by "
                                   f"{abs(f) / DAY:.3g} days): another family of extremals there",
           ArrivalDateStatus.NOT_CONVERGED: "too few departure dates converged to bracket the date"}[status]
    n = int(np.isfinite(arrivals).sum())
    return ArrivalDateResult(False, status, f"no departure found: {why} ({n} of {len(epochs)} dates converged)",
                             t_a, None, epochs, arrivals, solves)
