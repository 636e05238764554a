"""Transfers between real bodies on real dates: rendezvous and flyby, leaving with an excess speed.

:func:`body_transfer` is the 3-D solver (:func:`.solve.min_time_transfer_3d`) with the departure
at a body's ephemeris state on a date (:class:`.rendezvous.HyperbolicDeparture`: zero or a given
excess speed, direction optimised) and the arrival at a moving body (rendezvous: position and
velocity; flyby: position), the arrival date free (minimum time). Bodies and dates come from
:mod:`esail.bodies` (DE421, small bodies from elements; ISO dates, TDB inside).

An arrival beyond the ephemeris's span is a result (the search sees the target undefined there),
not an error; a departure date outside it, an unknown body or bad elements are one error.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ...constants import DAY
from ...errors import InputError
from ...scales import HELIO
from ..results import TransferStatus
from .boundary import TargetArrival
from .rendezvous import FlybyArrival, HyperbolicDeparture, plane_frame, rotate_costates
from .results import SpatialTransferResult

__all__ = ["BodyTransferResult", "body_transfer", "departure_epoch", "NearestStart"]


@dataclass(frozen=True)
class BodyTransferResult:
    """A transfer between bodies on real dates (SI; epochs in s TDB past J2000).

    Parameters
    ----------
    transfer : SpatialTransferResult
        The extremal (its history in the heliocentric ecliptic J2000 frame, t from the departure).
    departure_body, target : str
        The bodies' names.
    departure_epoch : float
        The departure [s TDB past J2000].
    flyby : bool
        Position only at arrival (True) or position and velocity (rendezvous).
    v_inf : float
        The departure excess speed [m/s].
    target_state : numpy.ndarray
        The target's ephemeris state at the arrival [m, m/s] (6,) (nan when not converged).
    frame : numpy.ndarray
        The departure's orbit-plane frame (3, 3): a neighbouring date's guess is rotated with it.
    """

    transfer: SpatialTransferResult
    departure_body: str
    target: str
    departure_epoch: float
    flyby: bool
    v_inf: float
    target_state: np.ndarray
    frame: np.ndarray

    def carry(self) -> Any:
        """What a neighbouring date starts from, or None.

        Returns
        -------
        Neighbour, tuple or None
            A :class:`.date_march.Neighbour` (the unknowns, the departure frame and epoch) when
            converged; (z, identity, the later departure epoch) for a slipped departure
            (:mod:`.slip`), whose extremal is posed in the ecliptic.
        """
        from .date_march import Neighbour

        if not self.success or self.transfer.z is None:
            return None
        z = np.array(self.transfer.z, float)
        if self.transfer.wait > 0.0:        # a slipped departure: the extremal leaves on a later date
            return z, np.eye(3), self.departure_epoch + self.transfer.wait
        return Neighbour(z, self.frame, float(self.departure_epoch))

    @property
    def success(self) -> bool:
        """Whether a verified extremal was found."""
        return self.transfer.success

    @property
    def status(self) -> TransferStatus:
        """The transfer's status."""
        return self.transfer.status

    @property
    def message(self) -> str:
        """What happened, in words."""
        return self.transfer.message

    @property
    def tof(self) -> float:
        """Flight time [s] (nan when not converged)."""
        return self.transfer.tof

    @property
    def tof_days(self) -> float:
        """Flight time [days]."""
        return self.transfer.tof / DAY

    @property
    def arrival_epoch(self) -> float:
        """The arrival [s TDB past J2000] (nan when not converged)."""
        return self.departure_epoch + self.transfer.tof

    def departure_dates(self) -> np.ndarray:
        """The departure date as a numpy datetime (UTC, to the second), in an array of one.

        Returns
        -------
        numpy.ndarray
            datetime64[s] (1,).
        """
        from .window import utc_datetimes

        return utc_datetimes([self.departure_epoch])

    def miss(self) -> tuple[float, float]:
        """(|position - target's|, |velocity - target's|) at the arrival [m, m/s]; the velocity
        difference of a flyby is its arrival relative speed.

        Returns
        -------
        tuple of float
            The two differences (nan when not converged).
        """
        h = self.transfer.history
        if not self.success or h is None:
            return math.nan, math.nan
        return (float(np.linalg.norm(h.position[-1] - self.target_state[:3])),
                float(np.linalg.norm(h.velocity[-1] - self.target_state[3:])))

    def summary(self) -> dict[str, object]:
        """The result as plain values (for summary.json).

        Returns
        -------
        dict
            The transfer's summary with the bodies, dates and arrival differences
            (``thrust_start_date``: the departure date plus a slip's wait, :mod:`.slip`).
        """
        from ...bodies import format_date

        miss_r, miss_v = self.miss()
        out = dict(self.transfer.summary())
        out.update({"departure_body": self.departure_body, "target": self.target, "flyby": self.flyby,
                    "v_inf_km_s": self.v_inf / 1e3, "departure_date": format_date(self.departure_epoch),
                    "departure_epoch_tdb_s": self.departure_epoch,
                    "thrust_start_date": format_date(self.departure_epoch + self.transfer.wait) if self.success else None,
                    "arrival_date": format_date(self.arrival_epoch) if self.success else None,
                    "arrival_epoch_tdb_s": self.arrival_epoch if self.success else None,
                    "arrival_position_difference_m": miss_r if self.success else None,
                    "arrival_velocity_difference_m_s": miss_v if self.success else None})
        return out


@dataclass(frozen=True)
class _Spanned:
    """A body trajectory that is nan (not an error) outside the ephemeris: the search then treats
    the point as a failed evaluation."""

    inner: Any

    def state(self, t: float) -> np.ndarray:
        try:
            return self.inner.state(t)
        except InputError:
            return np.full(6, math.nan)

    def rate(self, t: float) -> np.ndarray:
        try:
            return self.inner.rate(t)
        except InputError:
            return np.full(6, math.nan)


def departure_epoch(date: Any) -> float:
    """A departure date as an epoch [s TDB past J2000]: an ISO string (bare: UTC) or a float epoch.

    Parameters
    ----------
    date : str, datetime or float
        The date.

    Returns
    -------
    float
        The epoch.
    """
    if isinstance(date, (int, float)) and not isinstance(date, bool):
        return float(date)
    from ...bodies import parse_date

    return float(parse_date(date, name="departure date"))


def body_transfer(departure_body: Any, target: Any, date: Any, a_c: float, model: Any = "refined", *,
                  v_inf: float = 0.0, flyby: bool = False, guess: Any = None, **options: Any) -> BodyTransferResult:
    """Minimum-time transfer from a body on a date to a rendezvous (or flyby) with another body.

    Parameters
    ----------
    departure_body : str or body
        Where the sail leaves (a name of :func:`esail.bodies.body_names` or a body object).
    target : str or body
        The body to meet (a name, or e.g. an :class:`esail.bodies.SmallBody` from elements).
    date : str or float
        The departure date: ISO 8601 (a bare date is UTC; "... TDB" names the scale) or an epoch
        [s TDB past J2000].
    a_c : float
        Characteristic acceleration [m/s^2].
    model : str or ThrustModel
        The thrust model (as :func:`.solve.min_time_transfer_3d`).
    v_inf : float
        Hyperbolic excess speed at the departure [m/s] (direction optimised), in [0, 10 km/s].
    flyby : bool
        Match the position only (True) or position and velocity (False: rendezvous).
    guess : SpatialTransferResult, BodyTransferResult, sequence or None
        A neighbouring date's result (or its unknowns) to start from.
    **options
        ``alpha_max``, ``max_work``, ``time_limit``, ``samples`` of :func:`.solve.min_time_transfer_3d`.

    Returns
    -------
    BodyTransferResult
        The transfer; ``success`` False with the reason when no verified extremal was found
        (an arrival beyond the ephemeris included).

    Raises
    ------
    InputError
        For an unknown body, a malformed date, a departure outside the ephemeris's span, or
        out-of-range inputs.
    """
    from ...bodies import BodyTrajectory, get_body
    from .solve import min_time_transfer_3d

    epoch = departure_epoch(date)
    dep_body, tgt_body = get_body(departure_body), get_body(target)
    x0 = BodyTrajectory(dep_body, epoch).state_si(0.0)
    BodyTrajectory(tgt_body, epoch).state_si(0.0)        # the target is defined at the departure
    dep_name, tgt_name = str(getattr(dep_body, "name", dep_body)), str(getattr(tgt_body, "name", tgt_body))
    if dep_body is tgt_body or dep_name == tgt_name:
        raise InputError(f"target = {tgt_name!r}: the same body as the departure")
    dep_traj = BodyTrajectory(dep_body, epoch)
    departure = HyperbolicDeparture(tuple(x0[:3]), tuple(x0[3:]), v_inf, dep_name, trajectory=_Spanned(dep_traj))
    traj = _Spanned(BodyTrajectory(tgt_body, epoch))
    arrival = FlybyArrival(traj, tgt_name) if flyby else TargetArrival(traj, tgt_name)
    scale = np.array([HELIO.length] * 3 + [HELIO.velocity] * 3)
    frame = plane_frame(x0 / scale)
    if isinstance(guess, BodyTransferResult):
        guess = guess.carry()
    if isinstance(guess, tuple) and len(guess) == 3:      # a slipped neighbour: its later departure too
        res = _slipped_from(guess, (dep_traj, departure, arrival, epoch), a_c, model, options)
        if res is not None:
            return _body_result(res, (dep_traj, traj), (dep_name, tgt_name), epoch, (flyby, v_inf), frame)
        guess = None
    marched = 0.0
    if hasattr(guess, "epoch"):       # a converged neighbour: continued in the date, else its rotated guess
        guess, marched = _from_neighbour(guess, (dep_body, tgt_body), (departure, arrival, epoch, frame),
                                         (a_c, model), options)
    if isinstance(guess, tuple) and len(guess) == 2:      # (z, its departure frame): rotated to this one
        guess = rotate_costates(guess[0], frame @ np.asarray(guess[1]).T)
    res = min_time_transfer_3d(departure, arrival, a_c, model, guess=guess, **options)
    if marched:
        res = replace(res, work=res.work + marched)
    return _body_result(res, (dep_traj, traj), (dep_name, tgt_name), epoch, (flyby, v_inf), frame)


def _from_neighbour(near: Any, bodies: tuple, problem: tuple, sail: tuple, options: dict) -> tuple[Any, float]:
    """A neighbouring date's extremal as this date's start: continued in the departure date
    (:func:`.date_march.march_dates`), or, where that fails, (z, its frame) to be rotated; and
    the work the march spent."""
    from ..hamiltonian import thrust_scale_nd
    from ..work import SearchTimeout, WorkMeter
    from .date_march import march_dates
    from .laws import spatial_law
    from .solve import DEFAULT_MAX_WORK, DEFAULT_TIME_LIMIT

    departure, arrival, epoch, frame = problem
    a_c, model = sail
    law, a = spatial_law(model, options.get("alpha_max"), a_c)
    meter = WorkMeter(float(options.get("max_work", DEFAULT_MAX_WORK)) / 4.0,
                      float(options.get("time_limit", DEFAULT_TIME_LIMIT)))
    try:
        z = march_dates((law, thrust_scale_nd(a, law.exponent, HELIO), meter, []), near, bodies, departure,
                        arrival, epoch)
    except SearchTimeout:       # the wall-clock guard: the date's own search says so if it fires again
        z = None
    return (z if z is not None else (near.z, near.frame)), meter.spent


def _slipped_from(guess: tuple, problem: tuple, a_c: float, model: Any, options: dict) -> Any:
    """The neighbour's slipped extremal as this date's, when its later departure is not before
    this date (the same later date: the target's lead closes at the same one); else None."""
    from .slip import Shifted
    from .solve import min_time_transfer_3d

    z, _frame, launch = guess
    dep_traj, departure, arrival, epoch = problem
    wait = float(launch) - epoch
    if wait < 0.0:
        return None
    x = dep_traj.state_si(wait / HELIO.time)
    dep = replace(departure, position=tuple(x[:3]), velocity=tuple(x[3:]), trajectory=None, wait=wait)
    arr = replace(arrival, trajectory=Shifted(arrival.trajectory, wait / HELIO.time))
    res = min_time_transfer_3d(dep, arr, a_c, model, guess=z, **options)
    first = res.attempts[0] if res.attempts else None
    return res if res.success and first is not None and first.verified and first.start == "the guess given" else None


def _body_result(res: SpatialTransferResult, trajs: tuple, names: tuple, epoch: float, kind: tuple,
                 frame: np.ndarray) -> BodyTransferResult:
    """The body transfer from the 3-D result (a slipped one counted from the requested date)."""
    dep_traj, traj = trajs
    dep_name, tgt_name = names
    flyby, v_inf = kind
    scale = np.array([HELIO.length] * 3 + [HELIO.velocity] * 3)
    if res.success and res.wait > 0.0:
        res = _with_wait(res, dep_traj, dep_name)
    x1 = traj.state(res.tof / HELIO.time) if res.success else np.full(6, math.nan)
    return BodyTransferResult(res, dep_name, tgt_name, epoch, bool(flyby), float(v_inf), x1 * scale, frame)


def _with_wait(res: SpatialTransferResult, dep_traj: Any, dep_name: str) -> SpatialTransferResult:
    """The slipped transfer counted from the requested date: the sail with the departure body
    (its ephemeris, thrust off) for ``res.wait``, then the extremal (:mod:`.slip`)."""
    from .results import SpatialHistory

    wait, h = res.wait, res.history
    t = np.linspace(0.0, wait, max(2, min(200, int(wait / DAY) + 1)), endpoint=False)
    x = np.array([dep_traj.state_si(ti / HELIO.time) for ti in t])
    nan3, n = np.full((t.size, 3), math.nan), t.size
    head = SpatialHistory(t, x[:, :3], x[:, 3:], nan3, np.full(n, math.nan), np.zeros(n), np.zeros(n),
                          np.full(n, math.nan), np.zeros((n, 3)), nan3, np.full(n, math.nan))
    hist = SpatialHistory(*(np.concatenate([getattr(head, f), getattr(h, f) + (wait if f == "t" else 0.0)])
                            for f in SpatialHistory.__dataclass_fields__))
    modes, switches = res.arc_modes, tuple(s + wait for s in res.switch_times)
    if modes and modes[0] != "off":
        modes, switches = ("off", *modes), (wait, *switches)
    return replace(res, tof=res.tof + wait, history=hist, arc_modes=modes, switch_times=switches,
                   min_radius=min(res.min_radius, float(np.min(hist.radius))),
                   message=f"{res.message}; the departure slips {wait / DAY:.2f} days (the sail waits with "
                           f"{dep_name}: the target was ahead of the free-phase arrival point)")


class NearestStart:
    """Body transfers by departure epoch, each started from the converged one nearest in date
    (kept as they converge): the 1-D searches over the departure date use it.

    Parameters
    ----------
    departure_body, target : str or body
        The bodies.
    a_c : float
        Characteristic acceleration [m/s^2].
    model : str
        The thrust model.
    **options
        Options of :func:`body_transfer` (``v_inf``, ``flyby``, ``max_work``, ``alpha_max``).
    """

    def __init__(self, departure_body: Any, target: Any, a_c: float, model: Any, **options: Any) -> None:
        self.bodies, self.a_c, self.model, self.options = (departure_body, target), a_c, model, options
        self.solved: dict[float, BodyTransferResult] = {}
        self.solves = 0

    def near(self, epoch: float) -> BodyTransferResult | None:
        """The converged transfer whose departure is nearest ``epoch``.

        Parameters
        ----------
        epoch : float
            A departure [s TDB past J2000].

        Returns
        -------
        BodyTransferResult or None
            None before any converged.
        """
        return min(self.solved.values(), key=lambda r: abs(r.departure_epoch - epoch), default=None)

    def solve(self, epoch: float, guess: Any = None) -> BodyTransferResult:
        """The transfer leaving at ``epoch``, from ``guess`` or the nearest converged one (or a cold start).

        Parameters
        ----------
        epoch : float
            The departure [s TDB past J2000].
        guess : object or None
            A carry to start from (:meth:`BodyTransferResult.carry`); None: the nearest's.

        Returns
        -------
        BodyTransferResult
            The transfer (kept when it converged).
        """
        near = self.near(epoch)
        if guess is None and near is not None:
            guess = near.carry()
        res = body_transfer(*self.bodies, float(epoch), self.a_c, self.model, guess=guess, **self.options)
        self.solves += 1
        if res.success:
            self.solved[float(epoch)] = res
        return res
