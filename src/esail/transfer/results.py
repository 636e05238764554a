"""The results of a transfer search: status, attempts, seeds, time histories and the result.

Every outcome of :func:`esail.transfer.min_time_transfer` is a :class:`TransferResult`; its
``status`` is a :class:`TransferStatus` (an ``IntEnum``, so it compares equal to the integers of
the CSV and JSON outputs), ``success`` and ``message`` say whether and why.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..constants import AU, DAY, DEG, MM_S2

__all__ = ["TransferStatus", "TransferResult", "TransferHistory", "Attempt", "Seed", "STATUS_OK",
           "STATUS_NOT_CONVERGED", "STATUS_NOT_VERIFIED", "STATUS_DIRECT", "STATUS_TIME_LIMIT"]


class TransferStatus(enum.IntEnum):
    """The status of a :class:`TransferResult`.

    Attributes
    ----------
    OK : 0
        Converged and verified (an extremal of the indirect method).
    NOT_CONVERGED : 1
        No start converged.
    NOT_VERIFIED : 2
        Extremals converged but none passed verification.
    DIRECT : 3
        A success: a fixed-final-angle optimum found by direct collocation only (it has singular
        arcs that the shooting on its structure did not solve).
    TIME_LIMIT : 4
        The outer wall-clock guard fired before the work budget was spent (the one outcome that
        depends on the machine).
    """

    OK = 0
    NOT_CONVERGED = 1
    NOT_VERIFIED = 2
    DIRECT = 3
    TIME_LIMIT = 4


STATUS_OK = TransferStatus.OK
STATUS_NOT_CONVERGED = TransferStatus.NOT_CONVERGED
STATUS_NOT_VERIFIED = TransferStatus.NOT_VERIFIED
STATUS_DIRECT = TransferStatus.DIRECT
STATUS_TIME_LIMIT = TransferStatus.TIME_LIMIT


@dataclass(frozen=True)
class Seed:
    """What a neighbouring solution passes on: the canonical unknowns and its problem.

    A free-angle extremal with singular arcs passes its arc ``structure`` (the law's mode per
    arc, :data:`esail.transfer.singular.SINGULAR` for a singular arc on the boundary of
    ``on_mode``); ``z`` then holds (delta0, lam_r0, ln t1, lam_theta, junction times), the
    unknowns of :class:`~esail.transfer.multiarc.MultiArcProblem`.

    Parameters
    ----------
    z : tuple of float
        The canonical unknowns (delta0 [rad], lam_r0 [-], ln t1 [-], ...).
    r0, r1 : float
        Initial and final orbit radii [m].
    a_c : float
        Characteristic acceleration [m/s^2].
    law : str
        The description of the control law (:meth:`ControlLaw.describe`).
    theta_goal : float or None
        Canonical total angle goal of a fixed-angle problem [rad].
    structure : tuple of int or None
        The mode per arc of a multi-arc extremal.
    on_mode : int or None
        The thrust mode whose boundary a singular arc lies on.
    """

    z: tuple[float, ...]
    r0: float       # m
    r1: float       # m
    a_c: float      # m/s^2
    law: str
    theta_goal: float | None = None   # canonical total angle goal (fixed-angle problems)
    structure: tuple[int, ...] | None = None
    on_mode: int | None = None


@dataclass(frozen=True)
class Attempt:
    """One start: where it came from, whether it converged and verified, and to what.

    Parameters
    ----------
    start : str
        What was tried.
    converged : bool
        Whether the shooting converged.
    verified : bool
        Whether the converged extremal passed verification.
    residual : float
        The boundary residual reached [-].
    tof : float
        Flight time [s] (nan when it did not converge).
    iterations : int
        Solver iterations (or continuation steps).
    note : str
        Why it failed, or "verified" ("verified (the extremal of START)" when it converged to
        an extremal verified already, whose checks it shares).
    """

    start: str
    converged: bool
    verified: bool
    residual: float
    tof: float           # s (nan when it did not converge)
    iterations: int
    note: str = ""


@dataclass(frozen=True)
class TransferHistory:
    """Time histories along the extremal (SI; angles in rad).

    ``arc`` numbers the arcs between switches (samples at both ends of every arc, so a switch
    time appears twice).

    Parameters
    ----------
    t : numpy.ndarray
        Time [s].
    r : numpy.ndarray
        Radius [m].
    theta : numpy.ndarray
        Polar angle [rad].
    u, v : numpy.ndarray
        Radial and transverse velocity [m/s].
    lam_r : numpy.ndarray
        Costate of r [s/m].
    lam_theta : numpy.ndarray
        Costate of theta [s/rad].
    lam_u, lam_v : numpy.ndarray
        Costates of u and v [s^2/m].
    delta : numpy.ndarray
        Primer cone angle (Eq. 23) [rad].
    alpha : numpy.ndarray
        Cone angle [rad].
    alpha_n : numpy.ndarray
        Pitch angle [rad].
    gamma : numpy.ndarray
        Thrust over its Sun-facing value [-].
    tau : numpy.ndarray
        Throttle: 1 thrust on, 0 off, in between on a singular arc [-].
    switching : numpy.ndarray
        max H' over |lam| a_c (r_E/r)^n: thrust on where > 0 [-].
    h : numpy.ndarray
        Angular momentum r v (Eq. 45) [m^2/s].
    hamiltonian : numpy.ndarray
        H (1 on an extremal of the minimum-time problem) [-].
    arc : numpy.ndarray
        Arc index.
    """

    t: np.ndarray            # s
    r: np.ndarray            # m
    theta: np.ndarray        # rad
    u: np.ndarray            # m/s, radial velocity
    v: np.ndarray            # m/s, transverse velocity
    lam_r: np.ndarray        # s/m
    lam_theta: np.ndarray    # s/rad
    lam_u: np.ndarray        # s^2/m
    lam_v: np.ndarray        # s^2/m
    delta: np.ndarray        # rad, primer cone angle (Eq. 23)
    alpha: np.ndarray        # rad, cone angle
    alpha_n: np.ndarray      # rad, pitch angle
    gamma: np.ndarray        # -, thrust over its Sun-facing value
    tau: np.ndarray          # -, 1 thrust on, 0 off
    switching: np.ndarray    # -, max H' over |lam| a_c (r_E/r)^n: thrust on where > 0
    h: np.ndarray            # m^2/s, angular momentum r v (Eq. 45)
    hamiltonian: np.ndarray  # -, H (1 on an extremal of the minimum-time problem)
    arc: np.ndarray          # arc index

    def columns(self) -> dict[str, np.ndarray]:
        """CSV columns with units in the names.

        Returns
        -------
        dict of str to numpy.ndarray
            Column name (with its unit) to values.
        """
        return {"t_days": self.t / DAY, "r_au": self.r / AU, "theta_deg": self.theta / DEG,
                "u_km_s": self.u / 1e3, "v_km_s": self.v / 1e3, "lam_r_s_m": self.lam_r,
                "lam_theta_s": self.lam_theta, "lam_u_s2_m": self.lam_u, "lam_v_s2_m": self.lam_v,
                "delta_deg": self.delta / DEG, "alpha_deg": self.alpha / DEG,
                "alpha_n_deg": self.alpha_n / DEG, "gamma": self.gamma, "tau": self.tau,
                "switching": self.switching, "h_m2_s": self.h, "H": self.hamiltonian,
                "arc": self.arc}


@dataclass(frozen=True, kw_only=True)
class TransferResult:
    """A minimum-time circle-to-circle transfer (SI).

    ``success``/``status`` (:class:`TransferStatus`)/``message``: 0 converged and verified; 1 not
    converged; 2 converged but not verified; 3 (success) a fixed-final-angle optimum found by direct collocation only,
    ``solver = "direct"``: it has singular arcs (``singular_arcs``, throttle strictly between 0
    and 1) that the bang-off indirect method does not represent; it is checked by mesh
    refinement (``mesh_difference``) and H from the multipliers (``h_drift``), its costates
    are multiplier estimates; 4 the outer wall-clock guard (``time_limit``) fired before the work
    budget was spent, so the search was cut short (the one outcome that depends on the machine).
    ``method`` says how the returned extremal was found, ``attempts`` lists every start, ``work``
    the work units the search spent (integration steps: the same on every machine). On failure
    the numbers are NaN except ``residual`` (the best one reached).

    Parameters
    ----------
    success : bool
        Whether a verified solution was found.
    status : TransferStatus
        The outcome.
    message : str
        What happened, in words.
    method : str
        How the returned solution was found ("none" on failure).
    r0, r1 : float
        Initial and final orbit radii [m].
    a_c : float
        Characteristic acceleration [m/s^2].
    law : str
        Description of the control law / thrust model.
    model : str
        "refined" or "classical".
    theta1 : float or None
        Fixed final angle [rad] (None: free).
    moving_target : bool
        Whether the target moves on the final orbit.
    tof : float
        Flight time [s].
    revolutions : float
        theta(t1) / (2 pi) [-].
    theta_final : float
        Final polar angle [rad].
    switch_times : tuple of float
        Switch times [s].
    coast_arcs : tuple of tuple
        (start, end) of each thrust-off arc [s].
    arc_modes : tuple of str
        The law's mode on each arc.
    delta0 : float
        Initial primer cone angle [rad].
    lam0 : tuple of float
        Initial costates (lam_r [s/m], lam_theta [s], lam_u, lam_v [s^2/m]).
    residual : float
        Boundary residual |F|_inf (relative radius and velocities) [-].
    h_drift : float
        max |H(t)/H(t0) - 1| along the extremal [-].
    structure_ok : bool
        Every sample's control-law mode agrees with its arc.
    attempts : tuple of Attempt
        Every start.
    seconds : float
        Wall-clock time of the search [s].
    history : TransferHistory or None
        Time histories.
    seed : Seed or None
        What a neighbour continues from.
    solver : str
        "indirect" (shooting, verified extremal) or "direct" (collocation).
    singular_arcs : tuple of tuple
        Arcs with tau strictly in (0, 1) [s].
    mesh_difference : float
        Direct: relative flight-time change coarse -> fine mesh [-].
    work : float
        Work units the search spent (integration steps).
    """

    success: bool
    status: TransferStatus
    message: str
    method: str
    r0: float                 # m
    r1: float                 # m
    a_c: float                # m/s^2
    law: str                  # description of the control law / thrust model
    model: str                # "refined" or "classical"
    theta1: float | None      # rad, fixed final angle (None: free)
    moving_target: bool
    tof: float                # s
    revolutions: float        # -, theta(t1) / (2 pi)
    theta_final: float        # rad
    switch_times: tuple[float, ...]            # s
    coast_arcs: tuple[tuple[float, float], ...]   # s, (start, end) of each thrust-off arc
    arc_modes: tuple[str, ...]                 # the law's mode on each arc
    delta0: float             # rad, initial primer cone angle
    lam0: tuple[float, ...]   # initial costates (lam_r [s/m], lam_theta [s], lam_u, lam_v [s^2/m])
    residual: float           # -, boundary residual |F|_inf (relative radius and velocities)
    h_drift: float            # -, max |H(t)/H(t0) - 1| along the extremal
    structure_ok: bool        # every sample's control-law mode agrees with its arc
    attempts: tuple[Attempt, ...]
    seconds: float
    history: TransferHistory | None = field(default=None, repr=False)
    seed: Seed | None = field(default=None, repr=False)
    solver: str = "indirect"  # "indirect" (shooting, verified extremal) or "direct" (collocation)
    singular_arcs: tuple[tuple[float, float], ...] = ()   # s, arcs with tau strictly in (0, 1)
    mesh_difference: float = math.nan   # -, direct: relative flight-time change coarse -> fine mesh
    work: float = math.nan    # work units the search spent (integration steps, esail.transfer.work)

    @property
    def tof_days(self) -> float:
        """The flight time [days]."""
        return self.tof / DAY

    @property
    def n_switches(self) -> int:
        """The number of switches."""
        return len(self.switch_times)

    @property
    def best_residual(self) -> float:
        """The boundary residual (the best one reached on failure) [-]."""
        return self.residual

    def summary(self) -> dict[str, Any]:
        """Scalars for tables and JSON (units in the names).

        Returns
        -------
        dict of str to Any
            Field name (with its unit) to value; ``status`` as an int.
        """
        return {"success": self.success, "status": int(self.status), "message": self.message,
                "method": self.method, "model": self.model, "law": self.law,
                "r0_au": self.r0 / AU, "r1_au": self.r1 / AU, "a_c_mm_s2": self.a_c / MM_S2,
                "theta1_deg": None if self.theta1 is None else self.theta1 / DEG,
                "moving_target": self.moving_target, "tof_days": self.tof_days,
                "revolutions": self.revolutions, "n_switches": self.n_switches,
                "switch_times_days": [t / DAY for t in self.switch_times],
                "coast_arcs_days": [[a / DAY, b / DAY] for a, b in self.coast_arcs],
                "arc_modes": list(self.arc_modes), "delta0_deg": self.delta0 / DEG,
                "residual": self.residual, "h_drift": self.h_drift,
                "structure_ok": self.structure_ok, "seconds": self.seconds, "solver": self.solver,
                "singular_arcs_days": [[a / DAY, b / DAY] for a, b in self.singular_arcs],
                "mesh_difference": self.mesh_difference, "work": self.work,
                "attempts": [a.__dict__ for a in self.attempts]}
