"""The result of a 3-D minimum-time transfer and its sampled history (SI units)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...constants import AU, DAY
from ..results import Attempt, TransferStatus

__all__ = ["SpatialTransferResult", "SpatialHistory"]


@dataclass(frozen=True)
class SpatialHistory:
    """The transfer sampled in time (heliocentric ecliptic J2000 unless the problem says
    otherwise; SI).

    Parameters
    ----------
    t : numpy.ndarray
        Time from the departure [s] (m,).
    position : numpy.ndarray
        Position [m] (m, 3).
    velocity : numpy.ndarray
        Velocity [m/s] (m, 3).
    primer : numpy.ndarray
        The primer vector lam_v, normalised to |lam_v(t0)| = 1 [-] (m, 3).
    delta : numpy.ndarray
        Primer cone angle [rad] (m,).
    tau : numpy.ndarray
        Throttle, 1 on, 0 off (m,).
    cone : numpy.ndarray
        Thrust cone angle from the Sun line [rad] (m,).
    pitch : numpy.ndarray
        Sail pitch angle (normal from the Sun line) [rad] (m,).
    acceleration : numpy.ndarray
        Thrust acceleration [m/s^2] (m, 3).
    normal : numpy.ndarray
        Unit sail normal [-] (m, 3), in the plane of the Sun line and the primer.
    hamiltonian : numpy.ndarray
        H along the extremal (1 on a minimum-time extremal) [-] (m,).
    """

    t: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    primer: np.ndarray
    delta: np.ndarray
    tau: np.ndarray
    cone: np.ndarray
    pitch: np.ndarray
    acceleration: np.ndarray
    normal: np.ndarray
    hamiltonian: np.ndarray

    @property
    def radius(self) -> np.ndarray:
        """Solar distance [m] (m,)."""
        return np.linalg.norm(self.position, axis=1)

    def columns(self) -> dict[str, np.ndarray]:
        """The history as named columns with units in the names (for history.csv).

        Returns
        -------
        dict
            Column name -> array.
        """
        out = {"t_days": self.t / DAY}
        for i, c in enumerate("xyz"):
            out[f"{c}_au"] = self.position[:, i] / AU
        for i, c in enumerate("xyz"):
            out[f"v{c}_km_s"] = self.velocity[:, i] / 1e3
        out["r_au"] = self.radius / AU
        out["tau"] = self.tau
        out["delta_deg"] = np.degrees(self.delta)
        out["cone_deg"] = np.degrees(self.cone)
        out["pitch_deg"] = np.degrees(self.pitch)
        for i, c in enumerate("xyz"):
            out[f"a{c}_mm_s2"] = self.acceleration[:, i] * 1e3
        for i, c in enumerate("xyz"):
            out[f"n{c}"] = self.normal[:, i]
        out["hamiltonian"] = self.hamiltonian
        return out


@dataclass(frozen=True)
class SpatialTransferResult:
    """A 3-D minimum-time transfer: flight time, switches, checks and the history.

    Parameters
    ----------
    success : bool
        Converged and verified.
    status : TransferStatus
        The outcome (OK, NOT_CONVERGED, NOT_VERIFIED, TIME_LIMIT).
    message : str
        What happened, in words.
    model : str
        The thrust model's name.
    law : str
        The control law in words.
    a_c : float
        Characteristic acceleration [m/s^2].
    departure : str
        The departure condition in words.
    arrival : str
        The arrival condition in words.
    tof : float
        Flight time [s] (nan when not converged).
    nu0 : float
        Departure true anomaly [rad] (nan when the departure is a state).
    nu1 : float
        Arrival true anomaly on the arrival orbit [rad] (nan when not an orbit).
    switch_times : tuple of float
        Times of the thrust-mode switches [s].
    arc_modes : tuple of str
        The law's mode on each arc.
    lam0 : tuple of float
        Initial costates, canonical, scaled so that H - lam . dX_T/dt = 1.
    residual : float
        Boundary residual |F|_inf (canonical) [-].
    h_drift : float
        Largest relative change of H along the extremal [-].
    structure_ok : bool
        Every sample's law mode agrees with its arc.
    min_radius : float
        Smallest solar distance along the transfer [m].
    attempts : tuple of Attempt
        The starts tried.
    work : float
        Integration work spent (steps times systems).
    seconds : float
        Wall time [s] (information only; the outcome depends on the work budget).
    history : SpatialHistory or None
        The sampled transfer.
    z : tuple of float
        The canonical unknowns of the converged problem (a guess for a neighbour).
    method : str
        How it was found (the start that converged).
    solver : str
        "indirect".
    wait : float
        Time at the departure state before the extremal starts [s]: a departure slipped to a later
        date (:mod:`.slip`; the extremal leaves ``wait`` after the requested date), 0 otherwise.
    """

    success: bool
    status: TransferStatus
    message: str
    model: str
    law: str
    a_c: float
    departure: str
    arrival: str
    tof: float
    nu0: float
    nu1: float
    switch_times: tuple[float, ...]
    arc_modes: tuple[str, ...]
    lam0: tuple[float, ...]
    residual: float
    h_drift: float
    structure_ok: bool
    min_radius: float
    attempts: tuple[Attempt, ...]
    work: float
    seconds: float
    history: SpatialHistory | None = field(default=None, repr=False)
    z: tuple[float, ...] = ()
    method: str = ""
    solver: str = "indirect"
    wait: float = 0.0

    @property
    def tof_days(self) -> float:
        """Flight time [days]."""
        return self.tof / DAY

    @property
    def tof_years(self) -> float:
        """Flight time [Julian years]."""
        return self.tof / (365.25 * DAY)

    @property
    def coast_arcs(self) -> tuple[tuple[float, float], ...]:
        """(start, end) [s] of each thrust-off arc."""
        edges = (0.0, *self.switch_times, self.tof)
        return tuple((edges[i], edges[i + 1]) for i, m in enumerate(self.arc_modes) if m == "off")

    def summary(self) -> dict[str, object]:
        """The scalar outcome for summary.json (units in the key names).

        Returns
        -------
        dict
            Key -> JSON-ready value.
        """
        nan = float("nan")
        return {"success": self.success, "status": self.status.name, "message": self.message,
                "model": self.model, "law": self.law, "a_c_mm_s2": self.a_c * 1e3,
                "departure": self.departure, "arrival": self.arrival,
                "tof_days": self.tof_days, "tof_years": self.tof_years,
                "nu0_deg": float(np.degrees(self.nu0)) if self.nu0 == self.nu0 else nan,
                "nu1_deg": float(np.degrees(self.nu1)) if self.nu1 == self.nu1 else nan,
                "switch_times_days": [s / DAY for s in self.switch_times], "arc_modes": list(self.arc_modes),
                "residual": self.residual, "h_drift": self.h_drift, "structure_ok": self.structure_ok,
                "min_radius_au": self.min_radius / AU, "method": self.method, "solver": self.solver,
                "work": self.work, "seconds": self.seconds, "wait_days": self.wait / DAY,
                "attempts": [{"start": a.start, "converged": a.converged, "verified": a.verified,
                              "residual": a.residual, "tof_days": a.tof / DAY, "note": a.note} for a in self.attempts]}
