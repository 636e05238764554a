"""Spin-averaged attitude dynamics of a spinning E-sail, valid over months.

For a sail spinning fast compared with the motion of its axis, the angular momentum is
H = I_z omega k to first order in the torque over I_t omega^2 (the nutation at (1 - lambda) omega
averages out), and Euler's equations reduce to the gyroscopic law dH/dt = T, with T the torque
averaged over the spin and over the switching cycle of the tether voltages. The axis moves along
the torque, k' = T_perp / (I_z omega), and the spin changes with the axial torque.

The torques, in the frame in which the Sun line r_hat is given (inertial):

* tether bending, Bassetto, Mengali & Quarta (2019) (ATT), Eqs. (6) and (10):
  T_b = C (k_s x r_hat), C = (1/2) sigma u N q_m with the exact shape integral q_m = M L^2 of the
  sail's tether (docs/attitude.md), k_s = sign(r_hat . k) k the axis on the downstream side;
  C scales as sigma^2 / omega^2 (Eq. 10), i.e. as (r_E/r)^2 (omega0/omega)^2 with the solar-wind
  density falling as 1/r^2 (sigma of Eq. 5 as its square root);
* a two-level voltage modulation sigma (1 +- m), the high half-sail centred on a direction e of
  the sail plane (ATT Sec. 4 puts it on r_hat's projection; any e is allowed here). Averaged over
  the partition cycle (the closed form of the tether-by-tether sum, :mod:`.closed_loop`, with the
  mean 2N/pi of S5) it is
  T_m = m (r_E/r) sigma u (2N/pi) [q_c (r_hat . k)(e x k) + q_x ((e x r_hat) . k) k];
  with e on r_hat's projection and m of the ``"averaged"`` law of :func:`~esail.attitude.torque_removal`
  it cancels T_b.

:func:`averaged_sail` builds the coefficients and refuses a sail whose spin is too slow for the
averaging (:data:`GYROSCOPIC_LIMIT`); the paper's Table 1 sails with I_t = 1000 kg m^2 are such
sails, :func:`with_tether_inertia` adds the tethers' own inertia. :func:`simulate_averaged`
integrates the uncontrolled averaged motion and :func:`compare_averaging` measures its error
against the full model of :func:`~esail.attitude.simulate_attitude` (docs/fly.md).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from enum import IntEnum

import numpy as np

from ..constants import AU
from ..errors import InputError, check_range
from .sail import SpinningSail
from .shape import TetherShape

__all__ = ["GYROSCOPIC_LIMIT", "AveragedSail", "averaged_sail", "with_tether_inertia", "AveragedStatus",
           "AveragedHistory", "simulate_averaged", "AveragingCheck", "compare_averaging", "pointing_angle"]

#: Largest torque / (I_t (1 - lambda)^2 omega^2) (precession over nutation frequency) accepted for
#: the averaging; the error of the averaged axis is of this order times the pitch angle.
GYROSCOPIC_LIMIT = 0.01


@dataclass(frozen=True)
class AveragedSail:
    """The coefficients of the spin-averaged torques of a sail, at 1 au and at its nominal spin.

    Parameters
    ----------
    C1 : float
        Bending-torque coefficient (1/2) sigma u N q_m at 1 au and omega0 [N m].
    G1 : float
        Modulation torque per unit m, sigma u (2N/pi) q_c, at 1 au [N m].
    X1 : float
        Axial modulation torque per unit m, sigma u (2N/pi) q_x, at 1 au [N m].
    I_t : float
        Transverse moment of inertia [kg m^2].
    I_z : float
        Spin-axis moment of inertia [kg m^2].
    omega0 : float
        Nominal spin rate [rad/s].
    V : float
        Nominal tether voltage [V].
    V_w : float
        Solar-wind potential of ATT Eq. (5) [V].
    """

    C1: float
    G1: float
    X1: float
    I_t: float
    I_z: float
    omega0: float
    V: float
    V_w: float

    @property
    def H0(self) -> float:
        """Nominal angular momentum I_z omega0 [N m s]."""
        return self.I_z * self.omega0

    def gyroscopic_ratio(self, torque: float, omega: float | None = None) -> float:
        """torque / (I_t (1 - lambda)^2 omega^2) = torque I_t / (I_z^2 omega^2) [-].

        Parameters
        ----------
        torque : float
            A torque [N m].
        omega : float or None
            Spin rate [rad/s]; default the nominal one.

        Returns
        -------
        float
            The ratio of the precession rate to the nutation frequency.
        """
        w = self.omega0 if omega is None else omega
        return torque * self.I_t / (self.I_z * w) ** 2

    def torque_max(self, r: float, m_max: float) -> float:
        """The largest averaged torque at distance ``r`` with modulation up to ``m_max`` [N m].

        Parameters
        ----------
        r : float
            Sun distance [m].
        m_max : float
            Largest relative modulation [-].

        Returns
        -------
        float
            C (r_E/r)^2 + m_max (G1 + X1) (r_E/r).
        """
        s = AU / r
        return self.C1 * s * s + m_max * (self.G1 + self.X1) * s

    def voltages(self, m: np.ndarray, level: np.ndarray | float = 1.0) -> tuple[np.ndarray, np.ndarray]:
        """The two tether voltages of a relative modulation ``m`` (sigma level (1 -+ m), ATT Eq. 5).

        Parameters
        ----------
        m : numpy.ndarray
            Relative modulation [-].
        level : numpy.ndarray or float
            sigma over its nominal value (0: voltage off, the tethers at V_w) [-].

        Returns
        -------
        tuple of numpy.ndarray
            (V_low, V_high) [V].
        """
        dv = (self.V - self.V_w) * np.asarray(level, dtype=float)
        m = np.asarray(m, dtype=float)
        return self.V_w + (1.0 - m) * dv, self.V_w + (1.0 + m) * dv


def with_tether_inertia(sail: SpinningSail) -> SpinningSail:
    """The sail with its tethers' inertia added to the paper's hub (I_t, I_z = (1 - lam) I_t).

    Each tether (mass rho L, straight to first order) adds rho L^3/3 about the spin axis and half
    of that, summed over the N tethers, about a transverse axis: I_z += N rho L^3/3,
    I_t += N rho L^3/6. ATT's I_t = 1000 kg m^2 leaves them out (docs/attitude.md).

    Parameters
    ----------
    sail : SpinningSail
        The sail.

    Returns
    -------
    SpinningSail
        The same sail with the larger inertia (lambda recomputed).
    """
    if not isinstance(sail, SpinningSail):
        raise InputError(f"sail = {sail!r}: must be a SpinningSail")
    ring = sail.N * sail.rho * sail.L**3
    i_t = sail.I_t + ring / 6.0
    i_z = sail.I_z + ring / 3.0
    return dataclasses.replace(sail, I_t=i_t, lam=(i_t - i_z) / i_t)


def averaged_sail(sail: SpinningSail, shape: TetherShape | None = None, *, m_max: float = 0.05,
                  r_min: float = AU) -> AveragedSail:
    """The averaged-torque coefficients of ``sail``; refuses a spin too slow for the averaging.

    Parameters
    ----------
    sail : SpinningSail
        The sail.
    shape : TetherShape or None
        Its tether's shape; default the logarithmic arc (ATT Eqs. 34-35).
    m_max : float
        The largest relative modulation that will be applied, in (0, 1) [-].
    r_min : float
        The smallest Sun distance at which it will fly [m].

    Returns
    -------
    AveragedSail
        The coefficients.

    Raises
    ------
    InputError
        When the largest torque over I_t (1 - lambda)^2 omega^2 exceeds :data:`GYROSCOPIC_LIMIT`
        (the spin is too slow: the axis nutates as fast as it precesses), or an input is out of range.
    """
    if not isinstance(sail, SpinningSail):
        raise InputError(f"sail = {sail!r}: must be a SpinningSail")
    m_max = float(check_range("m_max", m_max, 0.0, 1.0, lo_open=True, hi_open=True))
    r_min = float(check_range("r_min", r_min, 0.0, 1e3 * AU, lo_open=True, unit="m"))
    ints = (shape or sail.shape()).integrals()
    su, N = sail.sigma * sail.u, sail.N
    avg = AveragedSail(C1=0.5 * su * N * ints.q_m, G1=su * 2.0 * N / math.pi * ints.q_c,
                       X1=su * 2.0 * N / math.pi * ints.q_x, I_t=sail.I_t, I_z=sail.I_z, omega0=sail.omega,
                       V=sail.V, V_w=sail.V_w)
    eps = avg.gyroscopic_ratio(avg.torque_max(r_min, m_max))
    if eps > GYROSCOPIC_LIMIT:
        raise InputError(
            f"sail spin omega = {sail.omega:.4g} rad/s: too slow for the spin averaging; torque / "
            f"(I_t (1 - lambda)^2 omega^2) = {eps:.3g} at r = {r_min / AU:.3g} au and m_max = {m_max:g}, valid range "
            f"[0, {GYROSCOPIC_LIMIT}] (spin faster, a larger inertia, e.g. with_tether_inertia(sail), or the full "
            "model of simulate_attitude)")
    return avg


def pointing_angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle between two lines (unit vectors taken as lines, n and -n the same) [rad], rowwise.

    Parameters
    ----------
    a, b : numpy.ndarray
        (..., 3) unit vectors.

    Returns
    -------
    numpy.ndarray
        The angles, in [0, pi/2].
    """
    c = np.abs(np.sum(np.asarray(a) * np.asarray(b), axis=-1))
    s = np.linalg.norm(np.cross(a, b), axis=-1)
    return np.arctan2(s, c)


def bending_torque(avg: AveragedSail, k: tuple, r_hat: tuple, s: float, omega: float) -> tuple:
    """T_b = C (r_E/r)^2 (omega0/omega)^2 sign(r_hat . k) (k x r_hat) in floats (ATT Eq. 10)."""
    kx, ky, kz = k
    rx, ry, rz = r_hat
    c = kx * rx + ky * ry + kz * rz
    q = avg.C1 * s * s * (avg.omega0 / omega) ** 2 * (1.0 if c >= 0.0 else -1.0)
    return (q * (ky * rz - kz * ry), q * (kz * rx - kx * rz), q * (kx * ry - ky * rx))


class AveragedStatus(IntEnum):
    """How an averaged attitude run ended."""

    OK = 0                    #: integrated over the whole span
    INTEGRATION_FAILED = 1    #: the integrator failed


@dataclass(frozen=True, eq=False, kw_only=True)
class AveragedHistory:
    """The spin axis and spin rate of an averaged attitude run (SI).

    Parameters
    ----------
    success : bool
        Whether the span was integrated.
    status : AveragedStatus
        OK or INTEGRATION_FAILED.
    message : str
        What happened.
    t : numpy.ndarray
        (n,) times [s].
    k : numpy.ndarray
        (n, 3) spin axis in the inertial frame.
    omega : numpy.ndarray
        (n,) spin rate [rad/s].
    """

    success: bool
    status: AveragedStatus
    message: str
    t: np.ndarray = field(repr=False)
    k: np.ndarray = field(repr=False)
    omega: np.ndarray = field(repr=False)


def simulate_averaged(avg: AveragedSail, duration: float, k0: np.ndarray, *, r_hat: tuple = (0.0, 0.0, 1.0),
                      r: float = AU, num: int = 401, rtol: float = 1e-10) -> AveragedHistory:
    """The uncontrolled averaged motion dH/dt = T_b under a fixed Sun line (hours to days).

    Parameters
    ----------
    avg : AveragedSail
        The sail's coefficients.
    duration : float
        Span [s].
    k0 : numpy.ndarray
        (3,) initial spin axis (normalised here).
    r_hat : tuple of float
        The Sun line (unit) in the same frame.
    r : float
        Sun distance [m].
    num : int
        Output samples.
    rtol : float
        Relative tolerance of DOP853.

    Returns
    -------
    AveragedHistory
        The axis and the spin rate.
    """
    from scipy.integrate import solve_ivp

    duration = float(check_range("duration", duration, 0.0, 1e10, lo_open=True, unit="s"))
    k0 = np.asarray(k0, dtype=float)
    h0 = avg.H0 * k0 / np.linalg.norm(k0)
    s = AU / float(check_range("r", r, 0.0, lo_open=True, unit="m"))
    rh = tuple(float(x) for x in np.asarray(r_hat) / np.linalg.norm(r_hat))

    def rhs(t: float, y: np.ndarray) -> tuple:
        h = math.sqrt(y[0] ** 2 + y[1] ** 2 + y[2] ** 2)
        return bending_torque(avg, (y[0] / h, y[1] / h, y[2] / h), rh, s, h / avg.I_z)

    t_eval = np.linspace(0.0, duration, int(num))
    sol = solve_ivp(rhs, (0.0, duration), h0, method="DOP853", rtol=rtol, atol=rtol * avg.H0, t_eval=t_eval)
    hn = np.linalg.norm(sol.y, axis=0)
    status = AveragedStatus.OK if sol.success else AveragedStatus.INTEGRATION_FAILED
    msg = f"integrated {duration:.6g} s ({sol.nfev} evaluations)" if sol.success else f"integration failed: {sol.message}"
    return AveragedHistory(success=bool(sol.success), status=status, message=msg, t=sol.t, k=(sol.y / hn).T,
                           omega=hn / avg.I_z)


@dataclass(frozen=True, eq=False, kw_only=True)
class AveragingCheck:
    """The averaged axis against the full rigid-body model over the same span.

    Parameters
    ----------
    success : bool
        Whether both runs were integrated.
    status : AveragedStatus
        OK or INTEGRATION_FAILED.
    message : str
        What happened.
    t : numpy.ndarray
        (n,) times [s].
    k_full : numpy.ndarray
        (n, 3) spin axis of the full model.
    k_averaged : numpy.ndarray
        (n, 3) spin axis of the averaged model.
    error : numpy.ndarray
        (n,) angle between the two [rad].
    turn : float
        Largest angle the full model's axis turned from its start [rad].
    gyroscopic_ratio : float
        C sin(alpha_n0) / (I_t (1 - lambda)^2 omega^2) of the run [-].
    """

    success: bool
    status: AveragedStatus
    message: str
    t: np.ndarray = field(repr=False)
    k_full: np.ndarray = field(repr=False)
    k_averaged: np.ndarray = field(repr=False)
    error: np.ndarray = field(repr=False)
    turn: float
    gyroscopic_ratio: float

    @property
    def max_error(self) -> float:
        """Largest angle between the two axes [rad]."""
        return float(np.max(self.error)) if len(self.error) else math.nan


def compare_averaging(sail: SpinningSail, duration: float, *, alpha_n0: float = math.radians(30.0),
                      num: int = 2001) -> AveragingCheck:
    """The uncontrolled averaged motion against :func:`~esail.attitude.simulate_attitude` (torque "shape").

    Both start with the axis at ``alpha_n0`` from the Sun line (delta_n0 = 90 deg); the full model
    starts at rest (ATT Eqs. 21-22), so it nutates about the averaged motion.

    Parameters
    ----------
    sail : SpinningSail
        The sail (its spin must pass :func:`averaged_sail`'s check).
    duration : float
        Span [s].
    alpha_n0 : float
        Initial pitch angle [rad].
    num : int
        Output samples.

    Returns
    -------
    AveragingCheck
        The two axes and the angle between them.
    """
    from .dynamics import simulate_attitude

    avg = averaged_sail(sail, m_max=1e-12)
    full = simulate_attitude(sail, duration, alpha_n0=alpha_n0, torque="shape", num=num)
    mean = simulate_averaged(avg, duration, full.k_inertial[0], num=num)
    ok = full.success and mean.success
    err = pointing_angle(full.k_inertial, mean.k) if ok else np.zeros(0)
    turn = float(np.max(pointing_angle(full.k_inertial, full.k_inertial[0]))) if ok else math.nan
    eps = avg.gyroscopic_ratio(avg.C1 * math.sin(alpha_n0))
    msg = (f"{duration:.6g} s: largest difference {math.degrees(err.max()):.3g} deg over a turn of "
           f"{math.degrees(turn):.3g} deg" if ok else f"full: {full.message}; averaged: {mean.message}")
    return AveragingCheck(success=ok, status=AveragedStatus.OK if ok else AveragedStatus.INTEGRATION_FAILED,
                          message=msg, t=full.t, k_full=full.k_inertial, k_averaged=mean.k if ok else np.zeros((0, 3)),
                          error=err, turn=turn, gyroscopic_ratio=eps)
