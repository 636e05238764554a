"""A neighbouring date's extremal continued to this date: a march in the departure date.

A launch window's neighbouring dates continue each other (:mod:`.window`). Started directly from
the neighbour's extremal (rotated with the departure's orbit plane), Newton and LM fail where the
family changes along the way: at low a_c a coast arc is born or dies between dates a few days
apart, and then the cold start, which meets the target's phase afresh, fails as well. Measured
on Earth-Mercury at 1 mm/s^2, 13 dates 10 days apart in 2032-01..04: 7 converged, and the six
that did not lay between converged ones.

:func:`march_dates` follows the rendezvous (or flyby) from the neighbour's departure epoch to
this one by :func:`.homotopy.march` (chord steps, the stalls rescued), the problem posed in a
frame turned with the departure body, so that the unknowns hardly change with the date (the
frame of :mod:`.slip`'s walk back).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ...scales import HELIO
from .homotopy import march
from .rendezvous import _Rotated, _departure_at, plane_frame, rotate_costates
from .shooting import SpatialProblem
from .slip import Shifted, _rot_z

__all__ = ["Neighbour", "march_dates", "pack_carry", "unpack_carry"]


@dataclass(frozen=True)
class Neighbour:
    """A converged neighbouring date, as a start for this one.

    Parameters
    ----------
    z : numpy.ndarray
        Its unknowns (lam0, ln t1), ecliptic frame.
    frame : numpy.ndarray
        Its departure's orbit-plane frame (3, 3).
    epoch : float
        Its departure epoch [s TDB past J2000].
    """

    z: np.ndarray
    frame: np.ndarray
    epoch: float


def march_dates(search: tuple, neighbour: Neighbour, bodies: tuple, departure: Any, arrival: Any,
                epoch: float) -> np.ndarray | None:
    """The neighbour's extremal continued in the departure date to ``epoch``.

    Parameters
    ----------
    search : tuple
        (law, a_nd, meter, attempts).
    neighbour : Neighbour
        The converged neighbour.
    bodies : tuple
        (departure body, target body) of :func:`esail.bodies.get_body`.
    departure : HyperbolicDeparture
        This date's departure (its excess speed and label are kept).
    arrival : TargetArrival or FlybyArrival
        This date's arrival (its kind and weight are kept).
    epoch : float
        This date's departure epoch [s TDB past J2000].

    Returns
    -------
    numpy.ndarray or None
        The unknowns at ``epoch`` in the ecliptic frame (light-checked; the caller verifies them),
        or None.
    """
    from ...bodies import BodyTrajectory
    from .missions import _Spanned

    law, a_nd, meter, attempts = search
    dep_traj = _Spanned(BodyTrajectory(bodies[0], neighbour.epoch))
    tgt_traj = _Spanned(BodyTrajectory(bodies[1], neighbour.epoch))
    x0 = dep_traj.state(0.0)
    Q = plane_frame(x0)
    span = (epoch - neighbour.epoch) / HELIO.time
    v_inf = float(getattr(departure, "v_inf", 0.0))

    def turned(w: float) -> tuple[SpatialProblem, np.ndarray]:
        x = dep_traj.state(w)
        xq = np.concatenate([Q.T @ x[:3], Q.T @ x[3:]])
        M = Q @ _rot_z(math.atan2(xq[1], xq[0]))          # the turned frame -> ecliptic
        x_m = np.concatenate([M.T @ x[:3], M.T @ x[3:]])
        arr = replace(arrival, trajectory=_Rotated(Shifted(tgt_traj, w), M.T))
        return SpatialProblem(law, a_nd, _departure_at(departure, x_m, v_inf), arr, meter=meter), M

    M0 = turned(0.0)[1]
    days = span * HELIO.time / 86400.0
    z = march(lambda s: turned(s * span)[0], rotate_costates(neighbour.z, M0.T),
              f"the neighbouring date's extremal continued {days:+.1f} days", attempts, meter, first=1.0,
              rescue=True)
    return None if z is None else rotate_costates(z, turned(span)[1])


def pack_carry(carry: Any) -> list[float] | None:
    """A date's carry (:meth:`.missions.BodyTransferResult.carry`) as a list of floats, for a table
    column: z, the frame's 9 entries, the epoch, and 1 for a slipped departure (0 otherwise).

    Parameters
    ----------
    carry : Neighbour, tuple or None
        The carry.

    Returns
    -------
    list of float or None
        The packed carry.
    """
    if carry is None:
        return None
    if isinstance(carry, Neighbour):
        z, frame, epoch, slipped = carry.z, carry.frame, carry.epoch, 0.0
    else:
        z, frame, epoch = carry
        slipped = 1.0
    return [*map(float, z), *map(float, np.asarray(frame).ravel()), float(epoch), slipped]


def unpack_carry(packed: Any) -> Any:
    """The carry of :func:`pack_carry`'s list (None for None or an empty entry).

    Parameters
    ----------
    packed : sequence of float or None
        The packed carry.

    Returns
    -------
    Neighbour, tuple or None
        The carry.
    """
    if packed is None or (isinstance(packed, float) and math.isnan(packed)) or len(packed) < 11:
        return None
    v = np.asarray(packed, dtype=float)
    z, frame, epoch, slipped = v[:-11], v[-11:-2].reshape(3, 3), float(v[-2]), bool(v[-1])
    return (z, frame, epoch) if slipped else Neighbour(z, frame, epoch)
