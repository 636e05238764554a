"""A departure and an arrival both fixed: the smallest characteristic acceleration that makes it.

With both dates fixed a transfer is no longer a minimum-time problem. What a designer asks of it
is whether a given sail can fly it, and with what margin. The minimum flight time T(a_c) of
:func:`.missions.body_transfer` does not increase with a_c: a sail lowers its thrust by lowering
the tether voltage (the throttle tau in [0, 1]), so a larger sail can fly every trajectory of a
smaller one with its throttle scaled by the ratio of the two a_c. The sails that arrive on the date
A after leaving on D are therefore those with a_c >= a_req, where a_req is the root of
T(a_c) = A - D. At a_req the minimum-time transfer arrives exactly on A. The given sail flies that
transfer with its throttle times a_req / a_c. A rendezvous could also arrive earlier and then stay
with the target; a flyby could not.

:func:`required_acceleration` steps from the given a_c by factors of :data:`FACTOR` until
T - (A - D) changes sign. Each solve starts from the converged a_c nearest in ln a_c. It then
closes the bracket by a fixed number of regula falsi (Illinois) steps in ln a_c: the same input
gives the same answer. As in :mod:`.arrival_date`, a change of sign can be a jump of T(a_c) to
another family of extremals, and a root is accepted only to :data:`TOLERANCE`. T(a_c) is that of
the extremals the solver finds, which are local minima (docs/transfer.md), so a_req is too.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...constants import DAY, MM_S2
from ...errors import InputError, check_range
from .arrival_date import TOLERANCE, regula_falsi

__all__ = ["FixedDatesStatus", "FixedDatesResult", "required_acceleration", "FACTOR", "A_C_RANGE"]

#: The bracketing step in a_c (a factor) [-].
FACTOR = 1.5
#: The a_c searched [m/s^2]: the 3-D solver's domain, down to a spiral of a few decades.
A_C_RANGE = (0.02 * MM_S2, 10.0 * MM_S2)


class FixedDatesStatus(enum.IntEnum):
    """The status of a :class:`FixedDatesResult`.

    Attributes
    ----------
    OK : 0
        The given sail can fly it: a_req <= a_c (the transfer at a_req, throttled).
    INSUFFICIENT : 1
        a_req was found and is larger than the given a_c.
    TOO_SHORT : 2
        Even the largest a_c searched (:data:`A_C_RANGE`) arrives after the date.
    BELOW_RANGE : 3
        Even the smallest a_c searched arrives before the date (a_req is below the range).
    JUMP : 4
        T(a_c) crosses the dates' interval only where it jumps (another family of extremals).
    NOT_CONVERGED : 5
        A transfer of the search did not converge.
    """

    OK = 0
    INSUFFICIENT = 1
    TOO_SHORT = 2
    BELOW_RANGE = 3
    JUMP = 4
    NOT_CONVERGED = 5


@dataclass(frozen=True)
class FixedDatesResult:
    """Outcome of :func:`required_acceleration` (SI; epochs in s TDB past J2000).

    Parameters
    ----------
    success : bool
        Whether the given sail can fly the dates (status OK).
    status : FixedDatesStatus
        The outcome's code.
    message : str
        What happened.
    a_c : float
        The given sail's characteristic acceleration [m/s^2].
    a_req : float
        The smallest a_c that arrives on the date [m/s^2] (nan when not found).
    arrival_epoch : float
        The arrival date asked for [s TDB].
    transfer : BodyTransferResult or None
        The minimum-time transfer at ``a_req``, which arrives on the date (None without one).
    accelerations : numpy.ndarray
        The a_c solved, in order [m/s^2] (n,).
    flight_times : numpy.ndarray
        Their minimum flight times [s] (n,) (nan where not converged).
    """

    success: bool
    status: FixedDatesStatus
    message: str
    a_c: float
    a_req: float
    arrival_epoch: float
    transfer: Any
    accelerations: np.ndarray
    flight_times: np.ndarray

    @property
    def throttle(self) -> float:
        """a_req / a_c: the given sail's throttle scale on the transfer (nan without one)."""
        return self.a_req / self.a_c

    @property
    def solves(self) -> int:
        """Transfers solved by the search."""
        return int(self.accelerations.size)


def required_acceleration(departure_body: Any, target: Any, departure_date: Any, arrival_date: Any, a_c: float,
                          model: str = "refined", *, steps: int = 16, **transfer: Any) -> FixedDatesResult:
    """The smallest a_c whose minimum-time transfer leaving on one date arrives on another.

    Parameters
    ----------
    departure_body, target : str or body
        The bodies (as :func:`.missions.body_transfer`).
    departure_date, arrival_date : str or float
        ISO dates (bare: UTC) or epochs [s TDB past J2000]; the arrival after the departure.
    a_c : float
        The given sail's characteristic acceleration [m/s^2], where the search starts, in
        :data:`A_C_RANGE`.
    model : str
        The thrust model.
    steps : int
        Regula falsi steps at most on the bracket, in [1, 100].
    **transfer
        Options of :func:`.missions.body_transfer` (``v_inf``, ``flyby``, ``max_work``, ``alpha_max``).

    Returns
    -------
    FixedDatesResult
        a_req, its transfer and whether the given sail can fly it; the reason when not found.

    Raises
    ------
    InputError
        For a malformed date, an arrival not after the departure, an a_c outside
        :data:`A_C_RANGE`, or the inputs :func:`.missions.body_transfer` refuses.
    """
    from .missions import departure_epoch

    check_range("steps", steps, 1, 100)
    check_range("a_c", a_c, *A_C_RANGE, unit="m/s^2")
    t_d, t_a = departure_epoch(departure_date), departure_epoch(arrival_date)
    if not t_a > t_d:
        raise InputError(f"arrival_date = {arrival_date!r}: must come after the departure date ({departure_date!r})")
    search = _Search(departure_body, target, t_d, model, transfer, t_a - t_d)
    found = search.bracket(float(a_c))
    if isinstance(found, FixedDatesStatus):
        return search.result(found, a_c, t_a)
    x = regula_falsi(search.excess, *found, steps)
    best = search.at(x)
    if best is None or not best.success or abs(best.tof - search.span) > TOLERANCE:
        return search.result(FixedDatesStatus.JUMP, a_c, t_a, best)
    a_req = math.exp(x)
    return search.result(FixedDatesStatus.OK if a_req <= a_c else FixedDatesStatus.INSUFFICIENT, a_c, t_a, best,
                         a_req)


class _Search:
    """Minimum flight times by a_c on fixed dates, each solve from the converged a_c nearest in ln a_c."""

    def __init__(self, departure_body: Any, target: Any, t_d: float, model: str, opts: dict, span: float) -> None:
        self.bodies, self.t_d, self.model, self.opts, self.span = (departure_body, target), t_d, model, opts, span
        self.solved: dict[float, Any] = {}       # ln a_c -> converged transfer
        self.log: list[tuple[float, float]] = []

    def at(self, x: float) -> Any:
        return self.solved.get(x)

    def excess(self, x: float) -> float:
        """T(e^x) - (A - D) [s] (nan when not converged)."""
        from .missions import body_transfer

        near = min(self.solved, key=lambda k: abs(k - x), default=None)
        guess = self.solved[near].carry() if near is not None else None
        res = body_transfer(*self.bodies, self.t_d, math.exp(x), self.model, guess=guess, **self.opts)
        self.log.append((math.exp(x), res.tof if res.success else math.nan))
        if not res.success:
            return math.nan
        self.solved[x] = res
        return res.tof - self.span

    def bracket(self, a_c: float) -> tuple[float, float, float, float] | FixedDatesStatus:
        """(x_lo, g_lo, x_hi, g_hi) with a change of sign of g = T - span, stepping from a_c."""
        x, g = math.log(a_c), self.excess(math.log(a_c))
        if not math.isfinite(g):
            return FixedDatesStatus.NOT_CONVERGED
        if abs(g) <= TOLERANCE:
            return x, g, x, g
        up = g > 0.0                      # arrives late: a larger sail is needed
        lo, hi = (math.log(b) for b in A_C_RANGE)
        while True:
            x_n = x + (1.0 if up else -1.0) * math.log(FACTOR)
            if x_n > hi + 1e-12 or x_n < lo - 1e-12:
                x_n = hi if up else lo
                if x_n == x:
                    return FixedDatesStatus.TOO_SHORT if up else FixedDatesStatus.BELOW_RANGE
            g_n = self.excess(x_n)
            if not math.isfinite(g_n):
                return FixedDatesStatus.NOT_CONVERGED
            if (g_n > 0.0) != (g > 0.0) or abs(g_n) <= TOLERANCE:
                return (x, g, x_n, g_n) if x < x_n else (x_n, g_n, x, g)
            x, g = x_n, g_n

    def result(self, status: FixedDatesStatus, a_c: float, t_a: float, best: Any = None,
               a_req: float = math.nan) -> FixedDatesResult:
        acc = np.array([a for a, _ in self.log])
        tof = np.array([t for _, t in self.log])
        span = f"{self.span / DAY:.3f} days"
        why = {FixedDatesStatus.OK: f"a_c = {a_req / MM_S2:.5g} mm/s^2 arrives on the date (the {a_c / MM_S2:g} "
                                    f"mm/s^2 sail flies it at throttle {a_req / a_c:.4f})",
               FixedDatesStatus.INSUFFICIENT: f"needs a_c = {a_req / MM_S2:.5g} mm/s^2, more than the given "
                                              f"{a_c / MM_S2:g} mm/s^2",
               FixedDatesStatus.TOO_SHORT: f"even a_c = {A_C_RANGE[1] / MM_S2:g} mm/s^2 needs more than {span}",
               FixedDatesStatus.BELOW_RANGE: f"even a_c = {A_C_RANGE[0] / MM_S2:g} mm/s^2 arrives before the date "
                                             f"(a_req is below the range searched)",
               FixedDatesStatus.JUMP: "the flight time crosses the dates' interval only where it jumps (another "
                                      "family of extremals there)",
               FixedDatesStatus.NOT_CONVERGED: "a transfer of the search did not converge"}[status]
        msg = f"{why}; dates {span} apart, {len(acc)} transfers solved"
        ok = status == FixedDatesStatus.OK
        keep = best if status in (FixedDatesStatus.OK, FixedDatesStatus.INSUFFICIENT) else None
        return FixedDatesResult(ok, status, msg, float(a_c), float(a_req), t_a, keep, acc, tof)
