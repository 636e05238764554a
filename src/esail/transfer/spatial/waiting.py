"""The waiting bound of a rendezvous: the free-phase time plus one synodic period.

A rendezvous cold start (:mod:`.rendezvous`) records, for its free-phase extremal of time T*, the
bound T* + one synodic period of the departure and target orbits: waiting for the next alignment
and then flying about T* takes no longer than that, so an extremal longer than the bound is a
local one (the target taken the long way round). Such a cold start is run again with other
free-phase orbits (:func:`.rendezvous.moving_target_search`), and a result still longer than its
bound says so in its message.
"""

from __future__ import annotations

from ...scales import HELIO
from ..results import Attempt

__all__ = ["WAITING_BOUND", "longer_than_waiting", "last_bound", "found_tof"]

#: The attempt that records the free-phase time plus one synodic period (:func:`longer_than_waiting`).
WAITING_BOUND = "waiting bound"


def longer_than_waiting(attempts: list, tof: float) -> str:
    """A note for the result's message where the extremal found is longer than the free-phase time
    plus one synodic period ("" else): then waiting for the next alignment and flying about the
    free-phase time would be shorter, so the extremal is a local one (measured: Earth-Mars at
    0.5 mm/s^2 on 2031-01-01 went the long way round, 2116.85 days, where this bound is about
    1780 days).

    Parameters
    ----------
    attempts : list of Attempt
        The search's attempts.
    tof : float
        The returned extremal's flight time [s].

    Returns
    -------
    str
        The note (starting with "; "), or "".
    """
    from ...constants import DAY

    bound = [a.tof for a in attempts if a.start == WAITING_BOUND]     # the last cold start's (the one that
    if not bound or not tof > bound[-1]:                              # found the extremal)
        return ""
    return (f"; a local extremal: it is longer than the free-phase time plus one synodic period "
            f"({bound[-1] / DAY:.0f} days), so waiting for the next alignment would be shorter")


def found_tof(found: tuple) -> float:
    """The flight time of a cold start's extremal.

    Parameters
    ----------
    found : tuple
        (problem, z, identity), as :func:`.rendezvous.moving_target_search` returns.

    Returns
    -------
    float
        The flight time [s].
    """
    return found[0].split(found[1])[2] * HELIO.time


def last_bound(attempts: list) -> Attempt | None:
    """The last waiting bound recorded.

    Parameters
    ----------
    attempts : list of Attempt
        The search's attempts.

    Returns
    -------
    Attempt or None
        The last attempt named :data:`WAITING_BOUND`, or None.
    """
    return next((a for a in reversed(attempts) if a.start == WAITING_BOUND), None)
