"""Attitude dynamics of a rigid, axially symmetric spinning E-sail under its shape torque.

Bassetto, Mengali & Quarta (2019) (ATT), Sec. 3: kinematics of the 3-1-2 Euler sequence
(Eqs. 11-13), Euler's equations (Eqs. 14-16) with the torque of Eq. (10) (or Eq. 6 with the M of a
given tether shape), pitch and clock angles from the Euler angles (Eqs. 18-20), and the thrust
(Eq. 9, or Eq. 4 with the shape's P) in the inertial frame T_I whose z axis is the Sun line.

* :func:`simulate_attitude` -- integrate the motion (heyoka through :mod:`esail.core.propagate`),
  in quaternions (``form="quaternion"``, no singularity; the default) or in the paper's Euler angles
  (``form="euler312"``, singular where cos(phi) = 0: the run stops with ``success=False`` before).
* The periods of the motion (linearised, exact heavy top, measured) are in :mod:`.periods`.

Why the Euler-angle singularity is not met in the paper's cases: energy and the angular momentum
about the Sun line are conserved, and starting at rest (zero transverse rates) at alpha_n0 the pitch
angle never exceeds alpha_n0 (the transverse kinetic energy is C (cos alpha_n - cos alpha_n0) >= 0);
|sin phi| = |sin alpha_n sin delta_n| <= sin alpha_n0, so |phi| <= 10 deg in Figs. 4-7.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import IntEnum
from typing import Any

import numpy as np

from ..core.propagate import Event, OdeSystem, shared_propagator
from ..errors import InputError, check_choice, check_finite, check_range
from . import frames as fr
from . import kernels as k
from .sail import SpinningSail
from .periods import linear_periods
from .shape import TetherShape

__all__ = ["AttitudeStatus", "SimulationOptions", "AttitudeHistory", "simulate_attitude", "initial_state", "FORMS",
           "TORQUE_MODELS", "default_duration"]

FORMS = ("quaternion", "euler312")
TORQUE_MODELS = ("eq10", "shape", "none")   # "none": the torque-free control case (h = 0)



class AttitudeStatus(IntEnum):
    """How an uncontrolled attitude simulation ended."""

    OK = 0                    #: integrated over the whole span
    INTEGRATION_FAILED = 1    #: the integrator failed (message from the propagation layer)
    EULER_SINGULARITY = 2     #: the 3-1-2 angle phi came next to its singularity (form "euler312")


STATUS_OK = AttitudeStatus.OK
STATUS_INTEGRATION_FAILED = AttitudeStatus.INTEGRATION_FAILED
STATUS_EULER_SINGULARITY = AttitudeStatus.EULER_SINGULARITY
OMEGA0_MAX = 10.0   # rad/s, a guard for the initial transverse rates

_SYSTEMS = {
    "euler312": OdeSystem("att_free_euler312", k.EULER312_STATES, k.FREE_PARS, k.rhs_free_euler312),
    "quaternion": OdeSystem("att_free_quaternion", k.QUAT_STATES, k.FREE_PARS, k.rhs_free_quaternion),
}
_TURNING = {"euler312": k.ev_turning_euler312, "quaternion": k.ev_turning_quaternion}


@dataclass(frozen=True, kw_only=True)
class SimulationOptions:
    """How an attitude simulation is integrated and sampled: the keyword options (``**options``) of
    :func:`simulate_attitude` and :func:`~esail.attitude.simulate_torque_removal`.

    Parameters
    ----------
    num : int
        Output points, uniform in time, in [2, 2000001].
    rtol : float
        Relative tolerance of the propagation layer [-].
    backend : str
        Propagation backend, ``"heyoka"`` or ``"scipy"``.
    label : str
        A name carried by the result (figure legends).
    """

    num: int = 2001
    rtol: float = 1e-12
    backend: str = "heyoka"
    label: str = ""


@dataclass(frozen=True, eq=False, kw_only=True)
class AttitudeHistory:
    """A simulated attitude history (SI; angles in rad, rates in rad/s, thrust in N).

    The torque C k x r_hat (C = h I_t omega0^2; it derives from -C cos alpha_n) is normal to the Sun
    line and to the spin axis, so the energy, the momentum about the Sun line
    (``sun_line_momentum_drift``) and omega (``spin_drift``) are kept in every run; the whole vector
    (``angular_momentum_drift``) only in the torque-free case (``torque="none"``).

    Parameters
    ----------
    success : bool
        Whether the span was integrated.
    status : AttitudeStatus
        OK, INTEGRATION_FAILED or EULER_SINGULARITY.
    message : str
        What happened.
    t : numpy.ndarray
        (n,) sample times [s].
    alpha_n : numpy.ndarray
        (n,) pitch angle [rad].
    delta_n : numpy.ndarray
        (n,) clock angle [rad].
    euler : numpy.ndarray
        (n, 3) (psi, phi, theta) of the 3-1-2 sequence [rad], psi unwrapped.
    rates : numpy.ndarray
        (n, 3) (Omega_x, Omega_y, omega) in T_B [rad/s].
    k_inertial : numpy.ndarray
        (n, 3) the spin axis (k_x, k_y, k_z) in T_I.
    thrust : numpy.ndarray
        (n, 3) (F_x, F_y, F_z) in T_I [N].
    t_alpha_max : numpy.ndarray
        Times of the pitch-angle maxima (turning points, located as events) [s].
    t_alpha_min : numpy.ndarray
        Times of the minima [s].
    k_at_alpha_max : numpy.ndarray
        (m, 3) the spin axis in T_I at the maxima.
    form : str
        ``"quaternion"`` or ``"euler312"``.
    torque_model : str
        ``"eq10"``, ``"shape"`` or ``"none"``.
    h : float
        h of Eq. (17) [-].
    lam : float
        lambda [-].
    omega0 : float
        Initial spin rate [rad/s].
    P : float
        Thrust shape coefficient [-].
    M : float
        Torque shape coefficient [-].
    n_steps : int
        Integrator steps.
    label : str
        A name (figures).
    warnings : tuple of str
        The sail's warnings.
    angular_momentum : numpy.ndarray
        (n, 3) angular momentum in T_I [N m s].
    energy : numpy.ndarray
        (n,) (1/2)(I_t (Omega_x^2 + Omega_y^2) + I_z omega^2) - C cos(alpha_n) [J].
    I_t : float
        The sail's transverse inertia [kg m^2].
    """

    success: bool
    status: AttitudeStatus
    message: str
    t: np.ndarray = field(repr=False)
    alpha_n: np.ndarray = field(repr=False)
    delta_n: np.ndarray = field(repr=False)
    euler: np.ndarray = field(repr=False)
    rates: np.ndarray = field(repr=False)
    k_inertial: np.ndarray = field(repr=False)
    thrust: np.ndarray = field(repr=False)
    t_alpha_max: np.ndarray = field(repr=False)
    t_alpha_min: np.ndarray = field(repr=False)
    k_at_alpha_max: np.ndarray = field(repr=False)
    form: str
    torque_model: str
    h: float
    lam: float
    omega0: float
    P: float
    M: float
    n_steps: int
    label: str = ""
    warnings: tuple[str, ...] = ()
    angular_momentum: np.ndarray = field(default=None, repr=False)   # N m s, (n, 3) in T_I
    energy: np.ndarray = field(default=None, repr=False)             # J, (n,)
    I_t: float = math.nan                                            # kg m^2, the sail's transverse inertia

    @property
    def angular_momentum_drift(self) -> float:
        """max |L(t) - L(0)| / |L(0)|: an invariant of the torque-free motion only."""
        L = self.angular_momentum
        return float(np.max(np.linalg.norm(L - L[0], axis=1)) / np.linalg.norm(L[0])) if len(L) else math.nan

    @property
    def sun_line_momentum_drift(self) -> float:
        """max |L_z(t) - L_z(0)| / |L(0)|, L_z the angular momentum about the Sun line (z of T_I)."""
        L = self.angular_momentum
        return float(np.max(np.abs(L[:, 2] - L[0, 2])) / np.linalg.norm(L[0])) if len(L) else math.nan

    @property
    def energy_drift(self) -> float:
        """max |E(t) - E(0)| over the spin kinetic energy (1/2) I_z omega0^2 plus the potential depth C."""
        e = self.energy
        if not len(e):
            return math.nan
        scale = self.I_t * self.omega0**2 * (0.5 * (1.0 - self.lam) + self.h)
        return float(np.max(np.abs(e - e[0])) / scale)

    @property
    def spin_drift(self) -> float:
        """max |omega(t)/omega0 - 1| (ATT Eq. 16: no torque about the spin axis)."""
        return float(np.max(np.abs(self.omega / self.omega0 - 1.0))) if len(self.t) else math.nan

    @property
    def omega(self) -> np.ndarray:
        """Spin rate [rad/s]."""
        return self.rates[:, 2]

    @property
    def thrust_magnitude(self) -> np.ndarray:
        return np.linalg.norm(self.thrust, axis=1)

    def columns(self) -> dict[str, np.ndarray]:
        """Output columns with units in the names (for CSV)."""
        deg = 180.0 / math.pi
        return {
            "t_s": self.t, "alpha_n_deg": self.alpha_n * deg, "delta_n_deg": self.delta_n * deg,
            "psi_deg": self.euler[:, 0] * deg, "phi_deg": self.euler[:, 1] * deg, "theta_deg": self.euler[:, 2] * deg,
            "Omega_x_rad_s": self.rates[:, 0], "Omega_y_rad_s": self.rates[:, 1], "omega_rad_s": self.rates[:, 2],
            "k_x": self.k_inertial[:, 0], "k_y": self.k_inertial[:, 1], "k_z": self.k_inertial[:, 2],
            "F_x_mN": self.thrust[:, 0] * 1e3, "F_y_mN": self.thrust[:, 1] * 1e3, "F_z_mN": self.thrust[:, 2] * 1e3,
        }


def _coefficients(sail: SpinningSail, torque: str, shape: TetherShape | None) -> tuple[float, float, float]:
    """(h, P, M) for the torque model: Eq. (10)/(17) or Eq. (6) with the shape's M."""
    check_choice("torque", torque, TORQUE_MODELS)
    if torque == "none":
        return 0.0, 1.0, 0.0
    if torque == "eq10":
        return sail.h, 1.0, sail.M_eq8
    ints = (shape or sail.shape()).integrals()
    h = 0.5 * ints.M * sail.N * sail.L**2 * sail.sigma * sail.u / (sail.I_t * sail.omega**2)
    return h, ints.P, ints.M


def initial_state(form: str, alpha_n0: float, delta_n0: float, psi0: float, rates_nd: tuple[float, float, float]
                  ) -> np.ndarray:
    """Initial state vector of ``form`` for pitch, clock and psi angles and non-dimensional body rates.

    Parameters
    ----------
    form : str
        ``"quaternion"`` or ``"euler312"``.
    alpha_n0 : float
        Pitch angle [rad].
    delta_n0 : float
        Clock angle [rad].
    psi0 : float
        3-1-2 angle psi [rad].
    rates_nd : tuple of float
        Body rates over omega0 [-].

    Returns
    -------
    numpy.ndarray
        The state (6 Euler or 7 quaternion components).
    """
    phi, theta = fr.euler312_from_pitch_clock(alpha_n0, delta_n0)
    if form == "euler312":
        return np.array([phi, theta, psi0, *rates_nd])
    q = fr.quat_from_dcm(fr.dcm_euler312(psi0, phi, theta).T)
    return np.concatenate([q, rates_nd])


def default_duration(sail: SpinningSail) -> float:
    """Default span: four precession periods of the linearised motion (at least ten spin periods).

    Parameters
    ----------
    sail : SpinningSail
        The sail.

    Returns
    -------
    float
        The span [s].
    """
    lp = linear_periods(sail.h, sail.lam, sail.omega)
    return max(4.0 * lp.precession, 10.0 * 2.0 * math.pi / sail.omega)


def _check_start(alpha_n0: Any, delta_n0: Any, psi0: Any, Omega0: Any) -> tuple[float, float, float, np.ndarray]:
    """The checked initial pitch, clock, psi [rad] and transverse rates [rad/s]."""
    a0 = float(check_range("alpha_n0", alpha_n0, 0.0, math.pi, unit="rad"))
    d0 = float(check_finite("delta_n0", delta_n0))
    p0 = float(check_finite("psi0", psi0))
    om = np.asarray(check_finite("Omega0", Omega0), dtype=float)
    if om.shape != (2,):
        raise InputError(f"Omega0 has shape {om.shape}: give the two transverse rates (Omega_x, Omega_y) [rad/s]")
    check_range("Omega0", om, -OMEGA0_MAX, OMEGA0_MAX, unit="rad/s")
    return a0, d0, p0, om


def _check_num(num: Any) -> None:
    if isinstance(num, bool) or not isinstance(num, (int, np.integer)) or not 2 <= num <= 2_000_001:
        raise InputError(f"num = {num!r}: the number of output points must be an integer in [2, 2000001]")


def _outcome(res: Any, duration: float, w0: float) -> tuple[bool, AttitudeStatus, str]:
    if res.terminal_event == "singularity":
        return False, STATUS_EULER_SINGULARITY, (
            f"stopped at t = {res.t_final / w0:.6g} s: the 3-1-2 Euler angle phi reached "
            f"{math.degrees(math.acos(k.EULER312_COS_PHI_MIN)):.2f} deg, next to the singularity of ATT "
            "Eqs. (12)-(13); integrate with form = 'quaternion'")
    if not res.success:
        return False, STATUS_INTEGRATION_FAILED, f"integration failed: {res.message}"
    return True, STATUS_OK, f"integrated {duration:.6g} s ({res.n_steps} steps)"


def simulate_attitude(sail: SpinningSail, duration: float | None = None, *, alpha_n0: float = math.radians(10.0),
                      delta_n0: float = math.radians(90.0), psi0: float = 0.0, Omega0: tuple[float, float] = (0.0, 0.0),
                      form: str = "quaternion", torque: str = "eq10", shape: TetherShape | None = None,
                      **options: Any) -> AttitudeHistory:
    """Integrate the uncontrolled attitude motion (ATT Eqs. 11-17) of a spinning sail.

    The spin rate starts at ``sail.omega``. Never raises for an integration failure: the result
    says ``success=False`` with the reason (status 1: integration failed; 2: Euler singularity).

    Parameters
    ----------
    sail : SpinningSail
        The sail.
    duration : float or None
        Simulated time [s]; default :func:`default_duration`.
    alpha_n0 : float
        Initial pitch angle [rad], in [0, pi] (the paper: 10 deg).
    delta_n0 : float
        Initial clock angle [rad] (the paper: 90 deg).
    psi0 : float
        Initial 3-1-2 angle psi [rad]; the paper does not give it: it only turns the k_x, k_y
        curves about the Sun line.
    Omega0 : tuple of float
        Initial transverse rates (Omega_x, Omega_y) [rad/s] (the paper: at rest).
    form : str
        ``"quaternion"`` (no singularity; default) or ``"euler312"`` (the paper's Euler angles,
        singular where cos(phi) = 0: the run stops before).
    torque : str
        ``"eq10"`` the paper's Eq. (10) with the thrust of Eq. (9); ``"shape"`` P and M of ``shape``;
        ``"none"`` no torque (h = 0): the control case in which the whole angular momentum is kept.
    shape : TetherShape or None
        Tether shape for ``torque="shape"``; default the sail's logarithmic arc.
    **options
        :class:`SimulationOptions`: ``num`` output points (uniform in time), ``rtol``, ``backend``,
        ``label``.

    Returns
    -------
    AttitudeHistory
        The history with its invariants and turning points.

    Raises
    ------
    InputError
        When an input is of the wrong type or outside its range.
    """
    opts = SimulationOptions(**options)
    if not isinstance(sail, SpinningSail):
        raise InputError(f"sail = {sail!r}: must be a SpinningSail")
    check_choice("form", form, FORMS)
    h, P, M = _coefficients(sail, torque, shape)
    w0 = sail.omega
    if duration is None:
        duration = default_duration(sail)
    duration = float(check_range("duration", duration, 0.0, 1e9, lo_open=True, unit="s"))
    a0, d0, p0, om = _check_start(alpha_n0, delta_n0, psi0, Omega0)
    _check_num(opts.num)
    if form == "euler312" and math.cos(fr.euler312_from_pitch_clock(a0, d0)[0]) <= 2 * k.EULER312_COS_PHI_MIN:
        raise InputError(f"alpha_n0 = {a0!r}, delta_n0 = {d0!r}: the 3-1-2 angle phi starts next to its singularity "
                         "(|phi| near 90 deg); use form = 'quaternion'")
    y0 = initial_state(form, a0, d0, p0, (om[0] / w0, om[1] / w0, 1.0))
    events = [Event("alpha_max", _TURNING[form], direction=+1), Event("alpha_min", _TURNING[form], direction=-1)]
    if form == "euler312":
        events.append(Event("singularity", k.ev_euler312_singularity, terminal=True, direction=-1))
    prop = shared_propagator(_SYSTEMS[form], rtol=opts.rtol, events=events, backend=opts.backend)
    tau1 = duration * w0
    res = prop.propagate(y0, 0.0, tau1, [h, sail.lam], t_eval=np.linspace(0.0, tau1, int(opts.num)))
    return _history(sail, res, duration, form, torque, (h, P, M), opts.label)


def _history(sail: SpinningSail, res: Any, duration: float, form: str, torque: str, coefficients: tuple,
             label: str) -> AttitudeHistory:
    """The :class:`AttitudeHistory` of a propagation (``coefficients``: h, P, M)."""
    h, P, M = coefficients
    w0 = sail.omega
    success, status, message = _outcome(res, duration, w0)
    y = res.y
    euler, r_b, k_i = _attitude_of(form, y)
    alpha, delta = fr.pitch_clock(r_b)
    _, _, k_ev = _attitude_of(form, res.y_events["alpha_max"]) if len(res.t_events["alpha_max"]) else (None, None, np.zeros((0, 3)))
    energy = sail.I_t * w0**2 * (0.5 * (y[:, -3] ** 2 + y[:, -2] ** 2 + (1.0 - sail.lam) * y[:, -1] ** 2)
                                 - h * np.cos(alpha))
    return AttitudeHistory(
        success=success, status=status, message=message, t=res.t / w0, alpha_n=alpha, delta_n=delta, euler=euler,
        rates=y[:, -3:] * w0, k_inertial=k_i, thrust=_thrust_inertial(sail, k_i, P),
        t_alpha_max=res.t_events["alpha_max"] / w0, t_alpha_min=res.t_events["alpha_min"] / w0, k_at_alpha_max=k_ev,
        form=form, torque_model=torque, h=h, lam=sail.lam, omega0=w0, P=P, M=M, n_steps=res.n_steps,
        label=label, warnings=tuple(sail.warnings),
        angular_momentum=_inertial_momentum(form, y, sail.lam) * (sail.I_t * w0), energy=energy, I_t=sail.I_t)


def _inertial_momentum(form: str, y: np.ndarray, lam: float) -> np.ndarray:
    """Angular momentum in T_I over I_t omega0, (n, 3), of non-dimensional states (n, n_state)."""
    y = np.atleast_2d(y)
    if form == "euler312":
        rot = np.array([fr.dcm_euler312(ps, ph, th).T for ph, th, ps in y[:, :3]]).reshape(-1, 3, 3)
    else:
        rot = fr.dcm_from_quat(y[:, :4]) if len(y) else np.zeros((0, 3, 3))
    hb = np.stack([y[:, -3], y[:, -2], (1.0 - lam) * y[:, -1]], axis=-1)
    return np.einsum("nij,nj->ni", rot, hb)


def _attitude_of(form: str, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(euler (n,3) = psi, phi, theta; r_hat in T_B (n,3); k in T_I (n,3)) of states (n, n_state)."""
    y = np.atleast_2d(y)
    if form == "euler312":
        phi, theta, psi = y[:, 0], y[:, 1], y[:, 2]
        rx, ry, rz = fr.rhat_euler312(phi, theta)
        r_b = np.stack([rx, ry, rz], axis=-1)
        sp, cp, st, ct, ss, cs = np.sin(phi), np.cos(phi), np.sin(theta), np.cos(theta), np.sin(psi), np.cos(psi)
        k_i = np.stack([st * cs + ct * sp * ss, st * ss - ct * sp * cs, ct * cp], axis=-1)
        euler = np.stack([psi, phi, theta], axis=-1)
        return euler, r_b, k_i
    rot = fr.dcm_from_quat(y[:, :4])          # T_B -> T_I
    m = np.swapaxes(rot, -1, -2)             # T_I -> T_B
    psi, phi, theta = fr.euler312_from_dcm(m)
    euler = np.stack([np.unwrap(psi) if len(psi) > 1 else psi, phi, theta], axis=-1)
    return euler, m[:, :, 2], rot[:, :, 2]


def _thrust_inertial(sail: SpinningSail, k_i: np.ndarray, P: float) -> np.ndarray:
    """ATT Eq. (4) in T_I, r_hat = (0, 0, 1): (1/2) N L sigma u [(2-P) r_hat + (3P-2) k_z k]."""
    base = 0.5 * sail.N * sail.L * sail.sigma * sail.u
    out = (3.0 * P - 2.0) * k_i[:, 2:3] * k_i
    out[:, 2] += 2.0 - P
    return base * out
