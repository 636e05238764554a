"""A target ahead of the free-phase arrival point: the departure slips until it is not.

The minimum-time rendezvous with a body that is *ahead* of the free-phase arrival point (the
target reaches the arrival point before the sail would) is not on the bang-off family of the
free-phase extremal: moving the target's phase forward folds a fraction of a degree from it
(docs/transfer.md). The planar solver shows why: the fixed-final-angle optimum there grows a
singular arc, and beyond about +0.3 rad its structure is coast, thrust, singular, coast, thrust,
the goal lengthening only the first coast, at 1/n0 per radian (Quarta & Mengali 2016 posed in
their Sec. 5 units; docs/transfer.md, "Singular arcs"). An initial coast on the departure orbit is
the sail waiting with the departure body: the optimum is, to within the singular arc, *wait, then
leave on the date where the target sits at the free-phase arrival point*.

:func:`slip_search` builds that: the departure date moved on by ``wait`` (the departure body's
ephemeris state then), found by secant steps on the target's lead at the free-phase arrival,
each a Newton solve of the free-phase problem from the last; the lead is brought a fraction of a
degree behind, and the regular phase family (:func:`.rendezvous._phase_family`) closes it. The
result is a verified extremal *from the later date*, and the wait is part of the answer (the
sail stays with the departure body; :class:`.missions.BodyTransferResult` puts it at the start of
the history as a coast). It is a feasible trajectory from the requested date, not the extremal
with the singular arc, so it bounds that minimum from above.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ...scales import HELIO
from ..results import Attempt
from .boundary import OrbitArrival
from .shooting import SpatialProblem

__all__ = ["Shifted", "slip_search", "SLIP_BEHIND", "SLIP_STEPS"]

#: The leads aimed at on the slipped date [rad], in turn: the target a little behind the free-phase
#: arrival point, on the regular side of the phase family; further behind where the stand-in's
#: deformation into the body folds (the body's own free-phase point is not the stand-in's).
SLIP_BEHIND = (math.radians(2.0), math.radians(10.0))
#: How far past the lead aimed at the rendezvous is continued to earlier departures [rad of lead]
#: (it stops where its family folds, the target's own free-phase point).
WALK_PAST = math.radians(3.0)
#: Secant steps on the departure date at most.
SLIP_STEPS = 10


@dataclass(frozen=True)
class Shifted:
    """A trajectory seen from a later time origin: state(t) = inner.state(t + dt) (canonical).

    Parameters
    ----------
    inner : Trajectory
        The trajectory.
    dt : float
        The shift, canonical time.
    """

    inner: Any
    dt: float

    def state(self, t: float) -> np.ndarray:
        """The state (6,) at canonical time ``t`` from the later origin.

        Parameters
        ----------
        t : float
            Canonical time.

        Returns
        -------
        numpy.ndarray
            (6,).
        """
        return self.inner.state(t + self.dt)

    def rate(self, t: float) -> np.ndarray:
        """d(state)/dt (6,) at canonical time ``t`` from the later origin.

        Parameters
        ----------
        t : float
            Canonical time.

        Returns
        -------
        numpy.ndarray
            (6,).
        """
        return self.inner.rate(t + self.dt)


def _rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def slip_search(search: tuple, departure: Any, arrival: Any, Q: np.ndarray, body: Any, free: tuple,
                lead: float) -> tuple[float, Any, np.ndarray] | None:
    """The rendezvous from a later departure date at which the target is just behind the
    free-phase arrival point (module docstring).

    Parameters
    ----------
    search : tuple
        (law, a_nd, meter, attempts).
    departure : HyperbolicDeparture
        The departure on the requested date, with the departure body's ``trajectory``.
    arrival : TargetArrival or FlybyArrival
        The moving target (time from the requested date).
    Q : numpy.ndarray
        The departure's orbit-plane frame (3, 3) on the requested date (the search's frame).
    body : Trajectory
        The target in that frame, time from the requested date.
    free : tuple
        (orbit, z_free, shape, z_circle, fraction): the free-phase arrival orbit in that frame, the
        free-phase unknowns, the arrival orbit's deformation shape(s) from the circle (s = 0) to the
        target's osculating orbit (s = 1), the free-phase unknowns on the circle, and the s of orbit.
    lead : float
        The target's lead over the free-phase arrival point [rad of mean anomaly], positive.

    Returns
    -------
    tuple or None
        (wait (canonical), the slipped departure in the search's frame, the rendezvous
        unknowns in that frame), or None when the slip found no verified extremal.
    """
    from .rendezvous import _departure_at, _elements, _march, rotate_costates, target_lead

    law, a_nd, meter, attempts = search
    orbit, z_free, shape, z_circle, fraction = free
    v_inf = float(getattr(departure, "v_inf", 0.0))
    dep_orbit = _elements(_in_frame(Q, departure.trajectory.state(0.0)))
    rate = (dep_orbit[0].mean_motion - orbit.mean_motion) * HELIO.time if dep_orbit else 0.0   # lead's closing rate
    if rate <= 0.0:
        attempts.append(Attempt("departure slip", False, False, math.inf, math.nan, 0,
                                "the target's orbit is not slower than the departure's: waiting does not close the lead"))
        return None

    def turned(w: float, arr: Any = orbit) -> tuple[SpatialProblem, np.ndarray, np.ndarray]:
        return _turned(search, departure, Q, w, arr)

    z_free = _via_circle(search, turned, (shape, fraction), z_circle, (lead + SLIP_BEHIND[0]) / rate)
    if z_free is None:
        return None
    w_first, z_free = z_free

    margins = list(SLIP_BEHIND)
    behind = margins.pop(0)
    w_cur, z, prev = w_first, np.array(z_free, float), None
    wait = w_first
    for steps in range(1, SLIP_STEPS + 1):
        lo = w_cur
        z_new = z if wait == lo else _march(lambda s: turned(lo + s * (wait - lo))[0], z,
                                            f"departure slipped to {wait * HELIO.time / 86400.0:.2f} days",
                                            attempts, meter, first=1.0, rescue=True)
        if z_new is None:
            return None
        _prob, R, x = turned(wait)
        z_q = rotate_costates(z_new, R)
        gap = target_lead(orbit, z_q, Shifted(body, wait))
        w_cur, z = wait, z_new
        if -2.0 * behind <= gap <= 0.0:
            dep = _departure_at(departure, x, v_inf)
            found = _close(search, dep, arrival, Shifted(body, wait), (orbit, z_q), gap, (wait, steps))
            if found is not None:
                return _walk_back(search, departure, arrival, (Q, body), wait, found, (behind + WALK_PAST) / rate)
            if not margins:
                break
            behind = margins.pop(0)     # the stand-in's deformation into the body folded: further behind
        # secant on the lead against the wait (the first step from the mean motions)
        slope = -rate if prev is None or prev[0] == wait else (gap - prev[1]) / (wait - prev[0])
        prev = (wait, gap)
        wait = max(0.0, wait - (gap + behind) / slope)
    attempts.append(Attempt("departure slip", False, False, math.inf, math.nan, SLIP_STEPS,
                            "no later departure date put the target behind the free-phase arrival point"))
    return None


def _turned(search: tuple, departure: Any, Q: np.ndarray, w: float,
            arr: Any) -> tuple[SpatialProblem, np.ndarray, np.ndarray]:
    """The free-phase problem to ``arr`` leaving ``w`` later, in the frame turned with the departure
    (so the unknowns change little with w): (problem, the turn (3, 3), the departure state in Q)."""
    from .orbits import Orbit
    from .rendezvous import _departure_at

    law, a_nd, meter, _attempts = search
    x = _in_frame(Q, departure.trajectory.state(w))
    turn = math.atan2(x[1], x[0])
    arr = Orbit(arr.a, arr.e, arr.i, arr.raan - turn, arr.argp)
    dep = _departure_at(departure, _in_frame(_rot_z(turn), x), float(getattr(departure, "v_inf", 0.0)))
    return SpatialProblem(law, a_nd, dep, OrbitArrival(arr), meter=meter), _rot_z(turn), x


def _via_circle(search: tuple, turned: Any, shaped: tuple, z_circle: np.ndarray,
                wait: float) -> tuple[float, np.ndarray] | None:
    """The free-phase extremal leaving ``wait`` later: the departure moved on with the arrival
    orbit a circle (in the turned frame that problem hardly changes with the date: measured, a
    376-day slip on the half-deformed orbit cost 946 residual evaluations), then the circle
    deformed as far as the free-phase orbit at the later date (``shaped`` = (shape, its s)):
    (wait, z turned)."""
    from .rendezvous import _march

    shape, fraction = shaped
    law, a_nd, meter, attempts = search
    days = wait * HELIO.time / 86400.0
    z = _march(lambda s: turned(s * wait, shape(0.0))[0], z_circle,
               f"departure slipped {days:.2f} days (arrival circle)", attempts, meter, first=1.0, rescue=True)
    if z is not None and fraction > 0.0:
        z = _march(lambda s: turned(wait, shape(s * fraction))[0], z,
                   "then at that date the circle towards the target's orbit", attempts, meter, rescue=True)
    return None if z is None else (wait, z)


def _close(search: tuple, dep: Any, arrival: Any, body: Any, free: tuple, gap: float,
           done: tuple) -> np.ndarray | None:
    """The phase family from the slipped date's free-phase extremal to the target just behind it."""
    from .rendezvous import _phase_family, mean_anomaly

    orbit, z = free
    wait, steps = done
    t_star = math.exp(z[6])
    m_star = mean_anomaly(orbit.e, float(z[7]))
    search[3].append(Attempt(f"departure slipped {wait * HELIO.time / 86400.0:.2f} days: the target "
                             f"{abs(math.degrees(gap)):.2f} deg behind", True, True, 0.0, t_star * HELIO.time, steps,
                             "verified"))
    shifted = replace(arrival, trajectory=Shifted(arrival.trajectory, wait))
    return _phase_family(search, dep, shifted, body, (orbit, t_star, m_star), gap, z[:7], min_step=1.0 / 32.0,
                         rescue=False)


def _walk_back(search: tuple, departure: Any, arrival: Any, frame: tuple, wait: float, z: np.ndarray,
               span: float) -> tuple[float, Any, np.ndarray]:
    """The rendezvous continued to earlier departures, by up to ``span``, until its family folds
    (the target's own free-phase point): the flight time plus the wait falls all the way.
    (wait, departure in the search's frame, z in that frame) of the earliest one converged."""
    from .rendezvous import _Rotated, _departure_at, _march, rotate_costates

    law, a_nd, meter, attempts = search
    Q, body = frame
    v_inf = float(getattr(departure, "v_inf", 0.0))

    def turned(w: float) -> tuple[SpatialProblem, np.ndarray, np.ndarray]:
        x = _in_frame(Q, departure.trajectory.state(w))
        R = _rot_z(math.atan2(x[1], x[0]))
        arr = replace(arrival, trajectory=_Rotated(Shifted(body, w), R.T))
        return SpatialProblem(law, a_nd, _departure_at(departure, _in_frame(R, x), v_inf), arr, meter=meter), R, x

    R0 = turned(wait)[1]
    reached: list = [0.0, rotate_costates(z, R0.T)]
    _march(lambda s: turned(wait - s * span)[0], reached[1], "the rendezvous continued to earlier departures",
           attempts, meter, first=0.5, min_step=1.0 / 16.0, reached=reached)
    w = wait - reached[0] * span
    _p, R, x = turned(w)
    return w, _departure_at(departure, x, v_inf), rotate_costates(reached[1], R)


def _in_frame(Q: np.ndarray, x: np.ndarray) -> np.ndarray:
    return np.concatenate([Q.T @ x[:3], Q.T @ x[3:]])
