"""The work meter of a transfer search: budgets counted in integration steps, a wall-clock guard.

Which stages of :func:`esail.transfer.solve.min_time_transfer` run, in what order, and what each
returns must depend on the inputs only (docs/design.md, "Determinism"). So every budget of the
search (the whole search, each stage's share, a continuation's candidates) is counted in
**work units**: the Taylor steps of the state-costate integrations, a step that also carries
the variational equations of k unknowns counting 1 + k (its cost). The same request spends the
same work on any machine, however fast or busy. The wall clock is only an outer guard: when
it fires, :class:`SearchTimeout` unwinds the search, and the result says so (its own status).

A search owns one :class:`WorkMeter` and passes it explicitly to what it runs (the shooting
problems and their propagators charge it, the solvers read it); an object built without a
meter is not metered and no guard fires.
"""

from __future__ import annotations

import math
import time

__all__ = ["SearchTimeout", "WorkMeter", "spent", "budget", "charge", "seconds_left"]


class SearchTimeout(Exception):
    """The outer wall-clock guard of a search fired.

    Parameters
    ----------
    seconds : float
        Wall-clock time since the search started [s].
    spent : float
        Work units spent by then (integration steps).
    """

    def __init__(self, seconds: float, spent: float) -> None:
        super().__init__(f"the wall-clock guard fired after {seconds:.1f} s ({spent:.0f} work units spent)")
        self.seconds = seconds
        self.spent = spent


class WorkMeter:
    """Work spent by one search, its budget and its wall-clock guard.

    Parameters
    ----------
    max_work : float
        The budget of the search in work units (integration steps).
    time_limit : float
        The wall-clock guard [s] from now.

    Attributes
    ----------
    spent : float
        Work units spent so far.
    deadline : float
        The :func:`time.perf_counter` value at which the guard fires.
    """

    def __init__(self, max_work: float, time_limit: float) -> None:
        self.max_work = float(max_work)
        self.t0 = time.perf_counter()
        self.deadline = self.t0 + float(time_limit)
        self.spent = 0.0

    def charge(self, units: float) -> None:
        """Add work to the meter and check the wall-clock guard.

        Parameters
        ----------
        units : float
            Work units (integration steps) to add.

        Raises
        ------
        SearchTimeout
            If the wall-clock guard has fired.
        """
        self.spent += units
        self.guard()

    def guard(self) -> None:
        """Check the wall-clock guard.

        Raises
        ------
        SearchTimeout
            If the wall clock has run past the deadline.
        """
        now = time.perf_counter()
        if now > self.deadline:
            raise SearchTimeout(now - self.t0, self.spent)

    def seconds_left(self) -> float:
        """Seconds before the guard fires, at least 1e-3.

        For a solver's own wall-clock option (IPOPT's ``max_wall_time``), never a stage budget.

        Returns
        -------
        float
            Seconds left [s].
        """
        return max(self.deadline - time.perf_counter(), 1e-3)


def spent(meter: WorkMeter | None) -> float:
    """Work spent so far on ``meter``.

    Parameters
    ----------
    meter : WorkMeter or None
        The search's meter; None outside a search.

    Returns
    -------
    float
        Work units spent (0 without a meter).
    """
    return 0.0 if meter is None else meter.spent


def budget(meter: WorkMeter | None) -> float:
    """The work budget of ``meter``.

    Parameters
    ----------
    meter : WorkMeter or None
        The search's meter; None outside a search.

    Returns
    -------
    float
        Work units (infinite without a meter).
    """
    return math.inf if meter is None else meter.max_work


def seconds_left(meter: WorkMeter | None) -> float:
    """Seconds before the guard of ``meter`` fires.

    Parameters
    ----------
    meter : WorkMeter or None
        The search's meter; None outside a search.

    Returns
    -------
    float
        Seconds left [s]; 1e6 without a meter.
    """
    return 1e6 if meter is None else meter.seconds_left()


def charge(meter: WorkMeter | None, units: float) -> None:
    """Charge work to ``meter`` (nothing without one).

    Parameters
    ----------
    meter : WorkMeter or None
        The search's meter; None outside a search.
    units : float
        Work units (integration steps).

    Raises
    ------
    SearchTimeout
        If the meter's wall-clock guard has fired.
    """
    if meter is not None:
        meter.charge(units)
