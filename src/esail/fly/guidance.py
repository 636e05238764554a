"""Closing the loop on the trajectory: re-plan the rest of the transfer from the state actually reached.

At each re-plan time t_k the rest of the optimal pitch schedule is reshaped and re-timed so that the
flight, predicted with the same coupled model (averaged attitude under the steering law, bound and
coast mode included), reaches the target orbit (r = r1, u = 0, v = sqrt(mu/r1)). Three unknowns for
the three conditions: the new arrival time T and a pitch correction b0 f + b1 f^2 growing from zero
(f = (t - t_k)/(T - t_k), so the command does not jump), the ideal schedule's remaining time mapped
linearly onto [t_k, T] (its switches move with it). They are found by Newton's method with
finite-difference derivatives (:class:`GuidanceOptions`). This is a shooting re-plan on the
schedule's shape, not a re-solved optimal control problem: the extra flight time it reports is an
upper bound on what an optimal re-plan would cost.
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
from .schedule import Arc

__all__ = ["GuidanceOptions", "GuidanceStatus", "GuidedFlight", "guided_flight"]


@dataclass(frozen=True)
class GuidanceOptions:
    """When and how the rest of the transfer is re-planned.

    Parameters
    ----------
    replans : tuple of float
        Re-plan times as fractions of the ideal flight time, each in (0, 1) [-]; the switches back
        to thrust are added.
    max_iterations : int
        Newton iterations per re-plan, in [1, 50].
    tol : float
        Residual (relative radius and velocities) accepted, in [1e-12, 1e-3] [-].
    rtol : float
        Relative tolerance of the predictions, in [1e-12, 1e-6] [-].
    """

    replans: tuple = (0.25, 0.5, 0.75, 0.9)
    max_iterations: int = 8
    tol: float = 1e-8
    rtol: float = 1e-10

    def __post_init__(self) -> None:
        reps = tuple(float(check_range("replans", f, 0.0, 1.0, lo_open=True, hi_open=True)) for f in self.replans)
        object.__setattr__(self, "replans", tuple(sorted(reps)))
        if isinstance(self.max_iterations, bool) or not isinstance(self.max_iterations, int) \
                or not 1 <= self.max_iterations <= 50:
            raise InputError(f"max_iterations = {self.max_iterations!r}: must be an integer in [1, 50]")
        object.__setattr__(self, "tol", float(check_range("tol", self.tol, 1e-12, 1e-3)))
        object.__setattr__(self, "rtol", float(check_range("rtol", self.rtol, 1e-12, 1e-6)))


class GuidanceStatus(IntEnum):
    """How a guided flight ended."""

    OK = 0               #: every re-plan converged; the flight reached the target orbit within tol
    NOT_CONVERGED = 1    #: a re-plan did not converge (the flight went on with its best plan)


@dataclass(frozen=True, eq=False, kw_only=True)
class GuidedFlight:
    """A flight with re-plans (SI).

    Parameters
    ----------
    success : bool
        Every re-plan converged.
    status : GuidanceStatus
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
        (time [s], b0 [rad], b1 [rad], T [s], residual [-], iterations) of each re-plan.
    """

    success: bool
    status: GuidanceStatus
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


class _Mapped:
    """An arc of the ideal schedule mapped onto a re-planned time span, with a pitch correction."""

    def __init__(self, arc: Arc, plan: tuple) -> None:
        t_k, tau_k, T, T_ideal, b0, b1 = plan
        self.arc, self.t_k, self.tau_k, self.T, self.b0, self.b1 = arc, t_k, tau_k, T, b0, b1
        self.rate = (T_ideal - tau_k) / (T - t_k)            # schedule time per flight time
        self.on = arc.on
        self.t0 = max(t_k, t_k + (arc.t0 - tau_k) / self.rate)
        self.t1 = t_k + (arc.t1 - tau_k) / self.rate

    def pitch(self, t: float) -> tuple[float, float]:
        """Corrected pitch [rad] and its rate [rad/s] at flight time ``t``."""
        a, ad = self.arc.pitch(self.tau_k + (t - self.t_k) * self.rate)
        span = self.T - self.t_k
        f = (t - self.t_k) / span
        return a + self.b0 * f + self.b1 * f * f, ad * self.rate + (self.b0 + 2.0 * self.b1 * f) / span


def _arcs(fl: _Flight, plan: tuple) -> list:
    tau_k = plan[1]
    return [_Mapped(a, plan) for a in fl.sched.arcs if a.t1 > tau_k]


def _fly(fl: _Flight, arcs: list, t_a: float, y: np.ndarray, t_b: float, rtol: float) -> np.ndarray:
    """The state at ``t_b`` flown from (t_a, y) over the mapped arcs (the last one extended)."""
    from scipy.integrate import solve_ivp

    scale = np.array([fl.sched.r0] * 3 + [math.sqrt(GM_SUN / fl.sched.r0)] * 3 + [fl.avg.H0] * 3)
    for i, arc in enumerate(arcs):
        lo, hi = max(arc.t0, t_a), (t_b if i == len(arcs) - 1 else min(arc.t1, t_b))
        if hi <= lo:
            continue
        fl.arc = arc
        sol = solve_ivp(fl.rhs, (lo, hi), y, method="DOP853", rtol=rtol, atol=rtol * scale)
        y = sol.y[:, -1]
    return y


def _residual(fl: _Flight, y: np.ndarray) -> np.ndarray:
    """(r - r1)/r1, u/v1, (v - v1)/v1 of a state (the target orbit's conditions)."""
    p, v = y[:3], y[3:6]
    r = float(np.linalg.norm(p))
    rh = p / r
    th = np.array([-rh[1], rh[0], 0.0]) / math.hypot(rh[0], rh[1])
    v1 = fl.sched.v1
    return np.array([(r - fl.sched.r1) / fl.sched.r1, float(v @ rh) / v1, (float(v @ th) - v1) / v1])


def _replan(fl: _Flight, t_k: float, tau_k: float, y_k: np.ndarray, guess: np.ndarray, opts: GuidanceOptions
            ) -> tuple[np.ndarray, float, int]:
    """Newton on (b0, b1, T) from the state y_k at t_k; returns the plan, its residual, the iterations."""
    T_ideal = fl.sched.tof

    def res(x: np.ndarray) -> np.ndarray:
        plan = (t_k, tau_k, x[2], T_ideal, x[0], x[1])
        return _residual(fl, _fly(fl, _arcs(fl, plan), t_k, y_k.copy(), x[2], opts.rtol))

    x, f = guess.copy(), res(guess)
    steps = np.array([1e-4, 1e-4, 1e-5 * T_ideal])
    it = 0
    for it in range(1, opts.max_iterations + 1):
        if np.max(np.abs(f)) < opts.tol:
            return x, float(np.max(np.abs(f))), it - 1
        J = np.column_stack([(res(x + np.eye(3)[j] * steps[j]) - f) / steps[j] for j in range(3)])
        try:
            dx = np.linalg.solve(J, -f)
        except np.linalg.LinAlgError:
            break
        lam = 1.0
        while lam > 1e-3:            # halve the step until the residual falls
            xn = x + lam * dx
            if xn[2] > t_k:
                fn = res(xn)
                if np.max(np.abs(fn)) < np.max(np.abs(f)):
                    x, f = xn, fn
                    break
            lam *= 0.5
        else:
            break
    return x, float(np.max(np.abs(f))), it


def guided_flight(transfer: Any, sail: SpinningSail, law: SteeringLaw | None = None,
                  options: FlightOptions | None = None, guidance: GuidanceOptions | None = None) -> GuidedFlight:
    """Fly a transfer with re-plans of the rest of its schedule (see the module docstring).

    Parameters
    ----------
    transfer : TransferResult
        A converged free-angle refined-model transfer.
    sail : SpinningSail
        The sail (fast enough for the averaging).
    law : SteeringLaw or None
        The controller; default ``SteeringLaw()``.
    options : FlightOptions or None
        Coast and spin modes (``rtol``, ``num``, ``window`` are not used here).
    guidance : GuidanceOptions or None
        Re-plan times and Newton settings.

    Returns
    -------
    GuidedFlight
        The arrival miss and the flight time of the last plan.

    Raises
    ------
    InputError
        As :func:`~esail.fly.fly_transfer`.
    """
    opts = FlightOptions() if options is None else options
    gopts = GuidanceOptions() if guidance is None else guidance
    sched, avg, law = _check(transfer, sail, law)
    if sched.target is not None:
        raise InputError("transfer: a 3-D transfer; the guidance re-plans planar transfers only (fly it open "
                         "loop with fly_transfer)")
    fl = _Flight(sched, avg, law, opts)
    T0 = sched.tof
    times = sorted({f * T0 for f in gopts.replans} | {a.t0 for a in sched.arcs if a.on and a.t0 > 0.0})
    a0, _ = sched.arcs[0].pitch(0.0)
    y = np.array([sched.r0, 0.0, 0.0, 0.0, math.sqrt(GM_SUN / sched.r0), 0.0, avg.H0 * math.cos(a0),
                  avg.H0 * math.sin(a0), 0.0])
    plan = (0.0, 0.0, T0, T0, 0.0, 0.0)
    t, log, ok = 0.0, [], True
    for t_k in times:
        if t_k >= plan[2]:
            break
        y = _fly(fl, _arcs(fl, plan), t, y, t_k, gopts.rtol)
        m = _Mapped(sched.arcs[0], plan)
        tau_k = plan[1] + (t_k - plan[0]) * m.rate
        x, r, it = _replan(fl, t_k, tau_k, y, np.array([0.0, 0.0, plan[2]]), gopts)
        ok = ok and r < gopts.tol
        log.append((t_k, float(x[0]), float(x[1]), float(x[2]), r, it))
        plan, t = (t_k, tau_k, float(x[2]), T0, float(x[0]), float(x[1])), t_k
    y = _fly(fl, _arcs(fl, plan), t, y, plan[2], gopts.rtol)
    f = _residual(fl, y)
    v1 = sched.v1
    status = GuidanceStatus.OK if ok else GuidanceStatus.NOT_CONVERGED
    msg = (f"{len(log)} re-plans ({'all converged' if ok else 'not all converged'}); arrival at "
           f"{plan[2] / DAY:.4f} days ({(plan[2] - T0) / DAY:+.4g}), miss {abs(f[0]) * sched.r1 / 1e3:.4g} km, "
           f"{math.hypot(f[1], f[2]) * v1:.4g} m/s")
    return GuidedFlight(success=ok, status=status, message=msg, tof_ideal=T0, tof=plan[2],
                        miss_position=abs(float(f[0])) * sched.r1, miss_velocity=math.hypot(f[1], f[2]) * v1,
                        replans=tuple(log))
