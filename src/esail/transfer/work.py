"""The work meter of a transfer search: budgets counted in integration steps, a wall-clock guard.

Which stages of :func:`esail.transfer.solve.min_time_transfer` run, in what order, and what each
returns must depend on the inputs only (docs/design.md, "Determinism"). So every budget of the
search (the whole search, each stage's share, a continuation's candidates) is counted in
**work units**: the Taylor steps of the state-costate integrations, a step that also carries
the variational equations of k unknowns counting 1 + k (its cost). The same request spends the
same work on any machine, however fast or busy. The wall clock is only an outer guard: when
it fires, :class:`SearchTimeout` unwinds the search, and the result says so (its own status).

The meter of the search in progress is thread-local (each worker thread of a sweep runs its own
search); outside a search nothing is counted and no guard fires.
"""

from __future__ import annotations

import math
import threading
import time
from contextlib import contextmanager
from typing import Iterator

__all__ = ["SearchTimeout", "WorkMeter", "metering", "charge", "spent", "limit", "guard", "seconds_left"]


class SearchTimeout(Exception):
    """The outer wall-clock guard of a search fired (``seconds`` past its start)."""

    def __init__(self, seconds: float, spent: float) -> None:
        super().__init__(f"the wall-clock guard fired after {seconds:.1f} s ({spent:.0f} work units spent)")
        self.seconds = seconds
        self.spent = spent


class WorkMeter:
    """Work spent by one search (``spent``, work units), its budget (``max_work``) and its
    wall-clock guard (``deadline``, a :func:`time.perf_counter` value)."""

    def __init__(self, max_work: float, time_limit: float) -> None:
        self.max_work = float(max_work)
        self.t0 = time.perf_counter()
        self.deadline = self.t0 + float(time_limit)
        self.spent = 0.0

    def charge(self, units: float) -> None:
        """Add ``units`` of work; raise :class:`SearchTimeout` if the wall-clock guard has fired."""
        self.spent += units
        self.guard()

    def guard(self) -> None:
        now = time.perf_counter()
        if now > self.deadline:
            raise SearchTimeout(now - self.t0, self.spent)


_LOCAL = threading.local()


def _meter() -> WorkMeter | None:
    return getattr(_LOCAL, "meter", None)


@contextmanager
def metering(max_work: float, time_limit: float) -> Iterator[WorkMeter]:
    """Run a search under a fresh meter (nested searches keep their own and restore the outer)."""
    outer = _meter()
    m = _LOCAL.meter = WorkMeter(max_work, time_limit)
    try:
        yield m
    finally:
        _LOCAL.meter = outer


def charge(units: float) -> None:
    """Charge the search in progress (no-op outside one)."""
    m = _meter()
    if m is not None:
        m.charge(units)


def guard() -> None:
    """Raise :class:`SearchTimeout` if the search in progress has run past its wall-clock guard."""
    m = _meter()
    if m is not None:
        m.guard()


def spent() -> float:
    """Work spent so far by the search in progress (0 outside one)."""
    m = _meter()
    return 0.0 if m is None else m.spent


def limit() -> float:
    """The work budget of the search in progress (infinite outside one)."""
    m = _meter()
    return math.inf if m is None else m.max_work


def seconds_left() -> float:
    """Seconds before the wall-clock guard of the search in progress fires (for a solver's own
    wall-clock option, IPOPT's ``max_wall_time``; never a stage budget); 1e6 outside a search."""
    m = _meter()
    return 1e6 if m is None else max(m.deadline - time.perf_counter(), 1e-3)
