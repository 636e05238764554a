"""Closing the loop by re-solving: the remaining minimum-time transfer solved again from the flown state.

At each re-plan time t_k the state actually reached (position, velocity) becomes the departure of
a new minimum-time problem to the target orbit, solved by the 3-D indirect method
(:func:`esail.transfer.spatial.min_time_transfer_3d` with a :class:`~esail.transfer.spatial.StateDeparture`;
the planar problem is its zero-inclination case). Each solve starts from the previous extremal's
unknowns carried to t_k: its state and costates propagated from its own departure to t_k, the
costates scaled to |lam_v| = 1, the remaining time and the arrival's true anomaly
(:func:`carried_guess`); where that does not converge, the departure state is continued from the
extremal's own state at t_k to the flown one. The new extremal's optimal pitch (signed in the orbital plane, MT Eq. 8)
becomes the command from t_k on, and the flight goes on with the same coupled model (bound, coast
and spin modes). A solve that does not converge leaves the previous plan in force; the result
says how many did. Compared with :mod:`esail.fly.guidance` (a shooting re-plan of the schedule's
shape), each plan here is again an optimal transfer from where the sail is, so its flight time is
the least the remaining transfer can take.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum
from typing import Any

import numpy as np

from ..attitude.sail import SpinningSail
from ..attitude.steering import SteeringLaw
from ..constants import DAY, GM_SUN
from ..errors import InputError, check_range
from .coupled import FlightOptions, _check, _Flight
from .guidance import _fly, _residual
from .schedule import _arc, switch_pieces

__all__ = ["ResolveOptions", "ResolveStatus", "ResolvedFlight", "resolved_flight", "carried_guess", "planar_arcs"]


@dataclass(frozen=True)
class ResolveOptions:
    """When the remaining transfer is re-solved, and with what budget.

    Parameters
    ----------
    replans : tuple of float
        Re-solve times as fractions of the ideal flight time, each in (0, 1) [-]; the switches back
        to thrust are added.
    max_work : float
        Work budget of each solve (integration steps), in [1e3, 1e9] [-].
    rtol : float
        Relative tolerance of the flight between re-solves, in [1e-12, 1e-6] [-].
    """

    replans: tuple = (0.25, 0.5, 0.75, 0.9)
    max_work: float = 2.0e5
    rtol: float = 1e-10

    def __post_init__(self) -> None:
        reps = tuple(float(check_range("replans", f, 0.0, 1.0, lo_open=True, hi_open=True)) for f in self.replans)
        object.__setattr__(self, "replans", tuple(sorted(reps)))
        object.__setattr__(self, "max_work", float(check_range("max_work", self.max_work, 1e3, 1e9)))
        object.__setattr__(self, "rtol", float(check_range("rtol", self.rtol, 1e-12, 1e-6)))


class ResolveStatus(IntEnum):
    """How a re-solved flight ended."""

    OK = 0               #: every re-solve converged
    NOT_CONVERGED = 1    #: a re-solve did not converge (the previous plan stayed in force)


@dataclass(frozen=True, eq=False, kw_only=True)
class ResolvedFlight:
    """A flight whose remaining transfer is re-solved at intervals (SI).

    Parameters
    ----------
    success : bool
        Every re-solve converged.
    status : ResolveStatus
        OK or NOT_CONVERGED.
    message : str
        What happened.
    tof_ideal : float
        The transfer's flight time [s].
    tof : float
        The arrival time of the last plan [s].
    miss_position : float
        |r - r1| at arrival [m].
    miss_velocity : float
        |(u, v - v1)| at arrival [m/s].
    replans : tuple of tuple
        (time [s], converged, planned arrival [s], work of its solves) of each re-solve.
    """

    success: bool
    status: ResolveStatus
    message: str
    tof_ideal: float
    tof: float
    miss_position: float
    miss_velocity: float
    replans: tuple

    @property
    def tof_penalty(self) -> float:
        """tof - tof_ideal [s]."""
        return self.tof - self.tof_ideal


def carried_guess(extremal: Any, t: float) -> np.ndarray:
    """The unknowns of a state-departure problem at time ``t`` of a converged 3-D extremal.

    Parameters
    ----------
    extremal : SpatialTransferResult
        A converged transfer to an orbit (free arrival phase).
    t : float
        Time from its departure [s], in [0, tof).

    Returns
    -------
    numpy.ndarray
        z = (lam (6) with |lam_v| = 1, ln of the remaining time, arrival true anomaly), canonical.
    """
    return _carried(extremal, t)[0]


def _carried(extremal: Any, t: float) -> tuple[np.ndarray, np.ndarray]:
    """(:func:`carried_guess`, the extremal's own position and velocity at ``t`` [m, m/s])."""
    from ..scales import HELIO
    from ..transfer.hamiltonian import thrust_scale_nd
    from ..transfer.spatial.kernels import SpatialPropagator
    from ..transfer.spatial.laws import spatial_law

    law, a_c = spatial_law(extremal.model, None, extremal.a_c)
    prop = SpatialPropagator(law, thrust_scale_nd(a_c, law.exponent, HELIO))
    h = extremal.history
    y0 = np.concatenate([h.position[0] / HELIO.length, h.velocity[0] / HELIO.velocity, np.asarray(extremal.lam0)])
    y = prop.propagate(y0, t / HELIO.time).y1 if t > 0.0 else y0
    lam = y[6:] / np.linalg.norm(y[9:12])
    z = np.concatenate([lam, [math.log((extremal.tof - t) / HELIO.time), extremal.nu1]])
    return z, np.concatenate([y[:3] * HELIO.length, y[3:6] * HELIO.velocity])


def planar_arcs(extremal: Any, t0: float) -> list:
    """The optimal pitch of a coplanar (z = 0) 3-D extremal as arcs of flight time from ``t0``.

    Parameters
    ----------
    extremal : SpatialTransferResult
        A converged transfer in the plane z = 0.
    t0 : float
        The flight time of its departure [s].

    Returns
    -------
    list of Arc
        Thrust and coast arcs, pitch signed positive towards the motion (MT Eq. 8).
    """
    h = extremal.history
    rh = h.position / np.linalg.norm(h.position, axis=1, keepdims=True)
    th = np.column_stack([-rh[:, 1], rh[:, 0], np.zeros(len(rh))]) / np.hypot(rh[:, 0], rh[:, 1])[:, None]
    n = h.normal * np.where(np.sum(h.normal * rh, axis=1) < 0.0, -1.0, 1.0)[:, None]
    alpha = np.arctan2(np.sum(n * th, axis=1), np.sum(n * rh, axis=1))
    pieces, on = switch_pieces(extremal)
    merged: list[tuple[np.ndarray, bool]] = []          # a switch between two thrusting modes is no cut
    for idx, o in zip(pieces, on):
        if merged and merged[-1][1] == bool(o):
            merged[-1] = (np.concatenate([merged[-1][0], idx[1:]]), bool(o))
        else:
            merged.append((idx, bool(o)))
    return [_arc(t0 + h.t[idx], alpha[idx], o) for idx, o in merged]


def _solve(fl: _Flight, y: np.ndarray, guess: Any, a_c: float, max_work: float) -> Any:
    from ..transfer.spatial import min_time_transfer_3d
    from ..transfer.spatial.boundary import OrbitArrival, StateDeparture
    from ..transfer.spatial.orbits import circular_orbit

    return min_time_transfer_3d(StateDeparture(tuple(y[:3]), tuple(y[3:6])),
                                OrbitArrival(circular_orbit(fl.sched.r1)), a_c, "refined", guess=guess,
                                max_work=max_work)


def _continued(fl: _Flight, y: np.ndarray, prev: Any, dt: float, max_work: float) -> tuple[Any, float]:
    """The re-solve from the flown state ``y``: from the carried guess, else by continuation of the
    departure state from the extremal's own state at ``dt`` (exactly solved by the carried guess)
    to ``y`` (steps grown by 1.5 on success, halved on failure, down to 1/16). Returns the last
    solve and the work of all of them."""
    z, x_ext = _carried(prev, dt)
    res = _solve(fl, y, z, fl.sched.a_c, max_work)
    work = float(res.work)
    if res.success:
        return res, work
    s, step, best = 0.0, 0.5, None
    while s < 1.0 and step >= 1.0 / 16.0:
        s_try = min(1.0, s + step)
        trial = _solve(fl, x_ext + s_try * (y[:6] - x_ext), z, fl.sched.a_c, max_work)
        work += float(trial.work)
        if trial.success:
            s, z, best, step = s_try, np.asarray(trial.z), trial, 1.5 * step
        else:
            step *= 0.5
    return (best if s >= 1.0 else res), work


def _start(fl: _Flight, transfer: Any, max_work: float) -> Any:
    """The ideal transfer as a 3-D extremal (its costates carry the first guess)."""
    from ..transfer.spatial import min_time_transfer_3d
    from ..transfer.spatial.orbits import circular_orbit

    return min_time_transfer_3d(circular_orbit(fl.sched.r0), circular_orbit(fl.sched.r1), fl.sched.a_c, "refined",
                                guess=transfer, max_work=max_work)


def resolved_flight(transfer: Any, sail: SpinningSail, law: SteeringLaw | None = None,
                    options: FlightOptions | None = None, resolve: ResolveOptions | None = None) -> ResolvedFlight:
    """Fly a transfer, re-solving the remaining minimum-time transfer at intervals (module docstring).

    Parameters
    ----------
    transfer : TransferResult
        A converged free-angle refined-model planar transfer.
    sail : SpinningSail
        The sail (fast enough for the averaging).
    law : SteeringLaw or None
        The controller; default ``SteeringLaw()``.
    options : FlightOptions or None
        Coast and spin modes (``rtol``, ``num``, ``window`` are not used here).
    resolve : ResolveOptions or None
        Re-solve times and budget.

    Returns
    -------
    ResolvedFlight
        The arrival miss and the flight time of the last plan.

    Raises
    ------
    InputError
        As :func:`~esail.fly.fly_transfer`, or when the ideal transfer cannot be restated as a 3-D extremal.
    """
    opts = FlightOptions() if options is None else options
    ropts = ResolveOptions() if resolve is None else resolve
    sched, avg, law = _check(transfer, sail, law)
    if sched.target is not None:
        raise InputError("transfer: a 3-D transfer; the guidance re-plans planar transfers only (fly it open "
                         "loop with fly_transfer)")
    fl = _Flight(sched, avg, law, opts)
    prev = _start(fl, transfer, ropts.max_work)
    if not prev.success:
        raise InputError(f"transfer: its 3-D restatement did not converge ({prev.message}); cannot re-solve from it")
    T0 = sched.tof
    times = sorted({f * T0 for f in ropts.replans} | {a.t0 for a in sched.arcs if a.on and a.t0 > 0.0})
    a0, _ = sched.arcs[0].pitch(0.0)
    y = np.array([sched.r0, 0.0, 0.0, 0.0, math.sqrt(GM_SUN / sched.r0), 0.0, avg.H0 * math.cos(a0),
                  avg.H0 * math.sin(a0), 0.0])
    arcs, t, t_prev, T, log = list(sched.arcs), 0.0, 0.0, T0, []
    for t_k in times:
        if t_k >= T:
            break
        y = _fly(fl, arcs, t, y, t_k, ropts.rtol)
        t = t_k
        res, work = _continued(fl, y, prev, t_k - t_prev, ropts.max_work)
        log.append((t_k, bool(res.success), t_k + res.tof if res.success else math.nan, work))
        if res.success:
            prev, t_prev, T = res, t_k, t_k + res.tof
            arcs = planar_arcs(res, t_k)
    y = _fly(fl, arcs, t, y, T, ropts.rtol)
    return _outcome(fl, y, T, log)


def _outcome(fl: _Flight, y: np.ndarray, T: float, log: list) -> ResolvedFlight:
    f = _residual(fl, y)
    v1, T0 = fl.sched.v1, fl.sched.tof
    ok = all(c for _, c, _, _ in log)
    n_ok = sum(c for _, c, _, _ in log)
    msg = (f"{len(log)} re-solves ({n_ok} converged); arrival at {T / DAY:.4f} days ({(T - T0) / DAY:+.4g}), "
           f"miss {abs(f[0]) * fl.sched.r1 / 1e3:.4g} km, {math.hypot(f[1], f[2]) * v1:.4g} m/s")
    return ResolvedFlight(success=ok, status=ResolveStatus.OK if ok else ResolveStatus.NOT_CONVERGED, message=msg,
                          tof_ideal=T0, tof=T, miss_position=abs(float(f[0])) * fl.sched.r1,
                          miss_velocity=math.hypot(f[1], f[2]) * v1, replans=tuple(log))
