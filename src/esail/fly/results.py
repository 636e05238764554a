"""The result of flying a transfer: status, histories, arrival miss and flight-time penalty."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import IntEnum
from typing import Any

import numpy as np

from ..constants import AU, DAY, DEG

__all__ = ["FlightStatus", "FlightHistory", "FlightResult", "flight_outcome", "RECOVERED"]

RECOVERED = 0.1 * DEG   # rad: a switch back to thrust is recovered once the pointing error is below this


class FlightStatus(IntEnum):
    """How a flight ended."""

    OK = 0                    #: flown; the law never needed more modulation than the bound
    NOT_FLYABLE = 1           #: somewhere on a thrust arc the law needs more than the bound
    INTEGRATION_FAILED = 2    #: the integrator failed


@dataclass(frozen=True, eq=False, kw_only=True)
class FlightHistory:
    """Samples of a flight (SI, inertial heliocentric frame, transfer plane z = 0).

    Parameters
    ----------
    t : numpy.ndarray
        (n,) times [s].
    position, velocity : numpy.ndarray
        (n, 3) [m], [m/s].
    spin_axis : numpy.ndarray
        (n, 3) the sail's spin axis (unit).
    omega : numpy.ndarray
        (n,) spin rate [rad/s].
    thrust_on : numpy.ndarray
        (n,) whether the sample lies on a thrust arc.
    pointing_error : numpy.ndarray
        (n,) angle between the axis and the commanded normal [rad].
    modulation : numpy.ndarray
        (n,) relative modulation m applied [-].
    modulation_request : numpy.ndarray
        (n,) what the law asked for before the bound [-].
    modulation_needed : numpy.ndarray
        (n,) what the law needs with the axis on the command (feedforward and bending only) [-].
    alpha_n : numpy.ndarray
        (n,) actual pitch angle [rad].
    V_low, V_high : numpy.ndarray
        (n,) the two tether voltages [V].
    """

    t: np.ndarray = field(repr=False)
    position: np.ndarray = field(repr=False)
    velocity: np.ndarray = field(repr=False)
    spin_axis: np.ndarray = field(repr=False)
    omega: np.ndarray = field(repr=False)
    thrust_on: np.ndarray = field(repr=False)
    pointing_error: np.ndarray = field(repr=False)
    modulation: np.ndarray = field(repr=False)
    modulation_request: np.ndarray = field(repr=False)
    modulation_needed: np.ndarray = field(repr=False)
    alpha_n: np.ndarray = field(repr=False)
    V_low: np.ndarray = field(repr=False)
    V_high: np.ndarray = field(repr=False)

    def columns(self) -> dict[str, np.ndarray]:
        """CSV columns with units in the names.

        Returns
        -------
        dict of str to numpy.ndarray
            Column name to values.
        """
        return {"t_days": self.t / DAY, "r_au": np.linalg.norm(self.position, axis=1) / AU,
                "thrust_on": self.thrust_on.astype(int), "pointing_error_deg": self.pointing_error / DEG,
                "alpha_n_deg": self.alpha_n / DEG, "modulation": self.modulation,
                "modulation_request": self.modulation_request, "modulation_needed": self.modulation_needed,
                "V_low_kV": self.V_low / 1e3, "V_high_kV": self.V_high / 1e3, "omega_rad_s": self.omega}


@dataclass(frozen=True, eq=False, kw_only=True)
class FlightResult:
    """A transfer flown by a spinning sail under the steering law (SI).

    Parameters
    ----------
    success : bool
        Flown and within the modulation bound.
    status : FlightStatus
        OK, NOT_FLYABLE or INTEGRATION_FAILED.
    message : str
        What happened.
    m_max : float
        The modulation bound [-].
    coast : str
        ``"hold"`` or ``"actuator"``.
    spin : str
        ``"free"`` or ``"held"`` (an ideal spin-rate actuator).
    spin_ratio : float
        Spin rate at the ideal arrival over the nominal one [-].
    tof_ideal : float
        The transfer's flight time [s].
    tof : float
        When the flown trajectory comes closest to the target orbit [s].
    miss_position : float
        Distance to the target orbit there [m].
    miss_velocity : float
        Velocity difference to the circular motion there [m/s].
    final_position_error, final_velocity_error : float
        Flown minus ideal arrival state at the ideal flight time [m], [m/s].
    max_pointing_error : float
        Largest pointing error on thrust arcs up to the ideal arrival [rad].
    max_modulation : float
        Largest modulation applied [-].
    modulation_needed : float
        Largest modulation the law needs with the axis on the command, on thrust arcs [-].
    switch_errors : tuple of float
        Pointing error at each switch back to thrust [rad].
    recovery_times : tuple of float
        Time after each such switch until the error is below :data:`RECOVERED` (nan: never) [s].
    evaluations : int
        Right-hand-side evaluations.
    history : FlightHistory
        The samples.
    """

    success: bool
    status: FlightStatus
    message: str
    m_max: float
    coast: str
    spin: str
    spin_ratio: float
    tof_ideal: float
    tof: float
    miss_position: float
    miss_velocity: float
    final_position_error: float
    final_velocity_error: float
    max_pointing_error: float
    max_modulation: float
    modulation_needed: float
    switch_errors: tuple
    recovery_times: tuple
    evaluations: int
    history: FlightHistory = field(repr=False)

    @property
    def tof_penalty(self) -> float:
        """tof - tof_ideal [s]."""
        return self.tof - self.tof_ideal

    def summary(self) -> dict[str, Any]:
        """Scalars for tables and JSON (units in the names).

        Returns
        -------
        dict of str to Any
            Name to value.
        """
        return {"success": self.success, "status": int(self.status), "message": self.message, "m_max": self.m_max,
                "coast": self.coast, "spin": self.spin, "spin_ratio": self.spin_ratio, "tof_ideal_days": self.tof_ideal / DAY, "tof_days": self.tof / DAY,
                "tof_penalty_days": self.tof_penalty / DAY, "miss_position_km": self.miss_position / 1e3,
                "miss_velocity_m_s": self.miss_velocity, "max_pointing_error_deg": self.max_pointing_error / DEG,
                "max_modulation": self.max_modulation, "modulation_needed": self.modulation_needed,
                "switch_errors_deg": [e / DEG for e in self.switch_errors],
                "recovery_times_days": [t / DAY for t in self.recovery_times]}


def _spin_ratio(hist: FlightHistory, tof: float) -> float:
    """omega at the ideal arrival over omega at the start."""
    if not len(hist.t):
        return math.nan
    i = int(np.searchsorted(hist.t, tof, side="right")) - 1
    return float(hist.omega[max(i, 0)] / hist.omega[0])


def _miss(sched: Any, y: np.ndarray) -> tuple[float, float]:
    """Distance [m] and velocity difference [m/s] of state ``y`` to the target orbit."""
    return sched.miss(y)


def _closest(sched: Any, dense: Any, lo: float, hi: float) -> float:
    """The time in [lo, hi] of the smallest scaled miss (a grid, then a bounded Brent refinement)."""
    from scipy.optimize import minimize_scalar

    def j(t: float) -> float:
        dp, dv = _miss(sched, dense(t))
        return (dp / sched.r1) ** 2 + (dv / sched.v1) ** 2

    ts = np.linspace(lo, hi, 401)
    i = int(np.argmin([j(t) for t in ts]))
    a, b = ts[max(i - 1, 0)], ts[min(i + 1, len(ts) - 1)]
    res = minimize_scalar(j, bounds=(a, b), method="bounded", options={"xatol": 1e-10 * sched.tof})
    return float(res.x)


def flight_outcome(sched: Any, law: Any, modes: tuple, hist: FlightHistory, run: dict, extra: tuple) -> FlightResult:
    """The :class:`FlightResult` of a propagated flight (``extra``: the search window, the switch errors).

    Parameters
    ----------
    sched : AttitudeSchedule
        The transfer's schedule.
    law : SteeringLaw
        The controller.
    modes : tuple of str
        The coast and spin modes.
    hist : FlightHistory
        The samples.
    run : dict
        The propagation's outcome (``ok``, ``message``, ``dense``, ``nfev``).
    extra : tuple
        (window [-], list of (switch time [s], pointing error [rad])).

    Returns
    -------
    FlightResult
        The result.
    """
    window, switches = extra
    coast, spin = modes
    tof = sched.tof
    on = hist.thrust_on & (hist.t <= tof)
    m_need = float(np.max(hist.modulation_needed[on])) if np.any(on) else 0.0
    nan = math.nan
    if not run["ok"]:
        status, msg = FlightStatus.INTEGRATION_FAILED, run["message"]
        t_star, dp, dv, e_pos, e_vel = nan, nan, nan, nan, nan
    else:
        dense = run["dense"]
        t_star = _closest(sched, dense, max(tof * (1.0 - window), sched.arcs[-1].t0), tof * (1.0 + window))
        dp, dv = _miss(sched, dense(t_star))
        p1, v1 = sched.final_cartesian()
        yt = dense(tof)
        e_pos, e_vel = float(np.linalg.norm(yt[:3] - p1)), float(np.linalg.norm(yt[3:6] - v1))
        if m_need > law.m_max * (1.0 + 1e-9):
            i = int(np.argmax(np.where(on, hist.modulation_needed, -1.0)))
            status = FlightStatus.NOT_FLYABLE
            msg = (f"not flyable within m_max = {law.m_max:g}: the law needs m = {m_need:.4g} at t = "
                   f"{hist.t[i] / DAY:.1f} days")
        else:
            status = FlightStatus.OK
            msg = f"flown within m_max = {law.m_max:g} (needs {m_need:.4g})"
        msg += (f"; flight time {t_star / DAY:.4f} days ({(t_star - tof) / DAY:+.3g}), miss "
                f"{dp / 1e3:.4g} km, {dv:.4g} m/s")
    rec = []
    for t0, _ in switches:
        after = (hist.t >= t0) & (hist.pointing_error < RECOVERED)
        rec.append(float(hist.t[after][0] - t0) if np.any(after) else nan)
    return FlightResult(success=status == FlightStatus.OK, status=status, message=msg, m_max=law.m_max, coast=coast,
                        spin=spin, spin_ratio=_spin_ratio(hist, tof),
                        tof_ideal=tof, tof=t_star, miss_position=dp, miss_velocity=dv, final_position_error=e_pos,
                        final_velocity_error=e_vel,
                        max_pointing_error=float(np.max(hist.pointing_error[on])) if np.any(on) else 0.0,
                        max_modulation=float(np.max(hist.modulation)) if len(hist.t) else 0.0,
                        modulation_needed=m_need, switch_errors=tuple(e for _, e in switches),
                        recovery_times=tuple(rec), evaluations=int(run["nfev"]), history=hist)
