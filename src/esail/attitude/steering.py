"""Attitude control by voltage modulation: a commanded torque, and a controller that tracks a sail normal.

Generalises the two-half-sail law of Bassetto, Mengali & Quarta (2019) (ATT), Sec. 4, Eq. (40):
instead of cancelling the bending torque, the modulation makes a *commanded* transverse torque.
Two voltage levels sigma (1 +- m) over the spin, the high half-sail centred on a direction e of the
sail plane (the partition plane through k and k x e; every tether switches as it crosses it). Its
torque averaged over the partition cycle (:mod:`.averaged`) is

    T_m = m (r_E/r) [G1 |r_hat . k| tau_hat - X1 sign(r_hat . k)(tau_hat . r_hat) k],   e = sign(r_hat . k) k x tau_hat,

so a transverse torque tau (normal to k) is made by e along sign(r_hat . k) k x tau and
m = |tau| / ((r_E/r) G1 |r_hat . k|), bounded by ``m_max`` (default 5%). With tau = -T_b it is the
``"averaged"`` law of :func:`~esail.attitude.torque_removal` (tested). Its axial part changes the spin.

The controller (:class:`SteeringLaw`) asks the spin axis k to move at
k' = P(n_c') + (n_c - (n_c . k) k) / time_constant (P: the part normal to k; n_c taken on k's side,
the sail normal being a line), i.e. the transverse torque |H| k' (gyroscopic, :mod:`.averaged`),
minus the bending torque it must also overcome; beyond ``m_max`` the torque keeps its direction and
the modulation saturates.

* :func:`steer` -- that law in plain floats (the averaged rate dH/dt and the modulation), the kernel
  of the averaged runs and of :mod:`esail.fly`;
* :func:`simulate_steering` -- the closed loop on a fixed command and Sun line, on the averaged
  dynamics or (``model="full"``) on the full rigid-body dynamics with every tether switching as it
  crosses the partition plane, the controller updated at every crossing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import IntEnum
from typing import Any

import numpy as np

from ..constants import AU
from ..core.propagate import Event, OdeSystem, Propagator
from ..errors import InputError, check_choice, check_range
from . import frames as fr
from . import kernels as k
from .averaged import AveragedSail, averaged_sail, bending_torque, pointing_angle
from .sail import SpinningSail

__all__ = ["SteeringLaw", "steer", "commanded_modulation", "SteeringStatus", "SteeringHistory", "simulate_steering",
           "MODELS"]

MODELS = ("averaged", "full")


@dataclass(frozen=True)
class SteeringLaw:
    """The tracking controller's settings.

    Parameters
    ----------
    m_max : float
        Largest relative modulation (sigma1, sigma2 = sigma (1 -+ m)), in (0, 1) [-].
    time_constant : float
        Time constant of the pointing error's decay when unsaturated [s], in (0, 1e8].
    """

    m_max: float = 0.05
    time_constant: float = 86400.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "m_max", float(check_range("m_max", self.m_max, 0.0, 1.0, lo_open=True,
                                                            hi_open=True)))
        object.__setattr__(self, "time_constant", float(check_range("time_constant", self.time_constant, 0.0, 1e8,
                                                                    lo_open=True, unit="s")))


def steer(avg: AveragedSail, law: SteeringLaw, H: Any, r_hat: tuple, s: float, n_c: tuple,
          nd_c: tuple = (0.0, 0.0, 0.0)) -> tuple[tuple, float, float, tuple]:
    """The averaged rate dH/dt under the tracking law, with its modulation (plain floats).

    Parameters
    ----------
    avg : AveragedSail
        The sail's coefficients.
    law : SteeringLaw
        The controller.
    H : sequence of float
        Angular momentum (3,) [N m s].
    r_hat : tuple of float
        Sun line (unit).
    s : float
        r_E / r [-].
    n_c : tuple of float
        Commanded sail normal (unit; its sign is free).
    nd_c : tuple of float
        Its time derivative [1/s] (feedforward).

    Returns
    -------
    tuple
        (dH/dt (3,) [N m], m applied [-], m requested [-], e (3,) centre of the high half-sail).
    """
    h = math.sqrt(H[0] * H[0] + H[1] * H[1] + H[2] * H[2])
    kx, ky, kz = H[0] / h, H[1] / h, H[2] / h
    nx, ny, nz = n_c
    dx, dy, dz = nd_c
    if nx * kx + ny * ky + nz * kz < 0.0:
        nx, ny, nz, dx, dy, dz = -nx, -ny, -nz, -dx, -dy, -dz
    g = 1.0 / law.time_constant
    cn = nx * kx + ny * ky + nz * kz
    cd = dx * kx + dy * ky + dz * kz
    # desired transverse torque |H| k' minus the bending torque it must overcome
    bx, by, bz = bending_torque(avg, (kx, ky, kz), r_hat, s, h / avg.I_z)
    tx = h * (dx - cd * kx + g * (nx - cn * kx)) - bx
    ty = h * (dy - cd * ky + g * (ny - cn * ky)) - by
    tz = h * (dz - cd * kz + g * (nz - cn * kz)) - bz
    tn = math.sqrt(tx * tx + ty * ty + tz * tz)
    c = r_hat[0] * kx + r_hat[1] * ky + r_hat[2] * kz
    if tn == 0.0:
        return (bx, by, bz), 0.0, 0.0, (0.0, 0.0, 0.0)
    ux, uy, uz = tx / tn, ty / tn, tz / tn
    authority = s * avg.G1 * abs(c)
    m_req = tn / authority if authority > 0.0 else math.inf
    m = min(m_req, law.m_max)
    sg = 1.0 if c >= 0.0 else -1.0
    ta = m * s * avg.G1 * abs(c)
    ax = -m * s * avg.X1 * sg * (ux * r_hat[0] + uy * r_hat[1] + uz * r_hat[2])
    e = (sg * (ky * uz - kz * uy), sg * (kz * ux - kx * uz), sg * (kx * uy - ky * ux))
    return (bx + ta * ux + ax * kx, by + ta * uy + ax * ky, bz + ta * uz + ax * kz), m, m_req, e


def commanded_modulation(avg: AveragedSail, k_axis: np.ndarray, r_hat: np.ndarray, torque: np.ndarray,
                         r: float = AU) -> tuple[np.ndarray, float]:
    """The generalised Eq. (40): the half-sail centre e and modulation m making a transverse torque.

    The torque made is the commanded one plus the bending torque cancelled: T_m = torque - T_b
    (so ``torque = 0`` holds the attitude, ATT Sec. 4). No bound is applied.

    Parameters
    ----------
    avg : AveragedSail
        The sail's coefficients.
    k_axis : numpy.ndarray
        (3,) spin axis (unit).
    r_hat : numpy.ndarray
        (3,) Sun line (unit).
    torque : numpy.ndarray
        (3,) commanded net transverse torque, normal to k [N m].
    r : float
        Sun distance [m].

    Returns
    -------
    tuple
        (e (3,) unit, m [-]).

    Raises
    ------
    InputError
        When the torque is not normal to the spin axis or the axis is normal to the Sun line.
    """
    kk = np.asarray(k_axis, dtype=float) / np.linalg.norm(k_axis)
    rh = np.asarray(r_hat, dtype=float) / np.linalg.norm(r_hat)
    tq = np.asarray(torque, dtype=float)
    if abs(tq @ kk) > 1e-9 * max(np.linalg.norm(tq), 1e-300):
        raise InputError("torque: must be normal to the spin axis (the modulation makes a transverse torque)")
    s = AU / float(check_range("r", r, 0.0, lo_open=True, unit="m"))
    c = float(rh @ kk)
    if abs(c) < 1e-12:
        raise InputError("k_axis: normal to the Sun line (alpha_n = 90 deg), where the modulation has no authority")
    tau = tq - np.array(bending_torque(avg, tuple(kk), tuple(rh), s, avg.omega0))
    tn = float(np.linalg.norm(tau))
    if tn == 0.0:
        return np.zeros(3), 0.0
    return math.copysign(1.0, c) * np.cross(kk, tau / tn), tn / (s * avg.G1 * abs(c))


class SteeringStatus(IntEnum):
    """How a closed-loop steering run ended."""

    OK = 0                    #: integrated over the whole span
    INTEGRATION_FAILED = 1    #: the integrator failed


@dataclass(frozen=True, eq=False, kw_only=True)
class SteeringHistory:
    """The closed loop on a fixed command (SI).

    Parameters
    ----------
    success : bool
        Whether the span was integrated.
    status : SteeringStatus
        OK or INTEGRATION_FAILED.
    message : str
        What happened.
    model : str
        ``"averaged"`` or ``"full"``.
    t : numpy.ndarray
        (n,) times [s].
    k : numpy.ndarray
        (n, 3) spin axis in the inertial frame (z: the Sun line).
    pointing_error : numpy.ndarray
        (n,) angle between k and the command [rad].
    modulation : numpy.ndarray
        (n,) relative modulation m applied [-].
    omega : numpy.ndarray
        (n,) spin rate [rad/s].
    """

    success: bool
    status: SteeringStatus
    message: str
    model: str
    t: np.ndarray = field(repr=False)
    k: np.ndarray = field(repr=False)
    pointing_error: np.ndarray = field(repr=False)
    modulation: np.ndarray = field(repr=False)
    omega: np.ndarray = field(repr=False)


def _steering_rhs(t: Any, y: Any, p: Any, ops: Any) -> list:
    """:func:`esail.attitude.kernels.rhs_closed_loop`; p[8:11] (the high half's centre) serve the event."""
    return k.rhs_closed_loop(t, y, p[:8], ops)


def _ev_steering_partition(t: Any, y: Any, p: Any, ops: Any) -> Any:
    """cos(N (K - beta)/2), beta the body azimuth of the inertial direction e = p[8:11]: zero at a crossing."""
    q0, q1, q2, q3 = y[0], y[1], y[2], y[3]
    ex, ey, ez = p[8], p[9], p[10]
    bx = (1 - 2 * (q2 * q2 + q3 * q3)) * ex + 2 * (q1 * q2 + q0 * q3) * ey + 2 * (q1 * q3 - q0 * q2) * ez
    by = 2 * (q1 * q2 - q0 * q3) * ex + (1 - 2 * (q1 * q1 + q3 * q3)) * ey + 2 * (q2 * q3 + q0 * q1) * ez
    return ops.cos(p[7] * (p[6] - ops.atan2(by, bx)))


_STEERING = OdeSystem("att_steering", k.QUAT_STATES, k.CLOSED_LOOP_PARS + ("e_x", "e_y", "e_z"), _steering_rhs)


def _check(sail: Any, duration: Any, n_cmd: Any, k0: Any, model: str) -> tuple[float, np.ndarray, np.ndarray]:
    if not isinstance(sail, SpinningSail):
        raise InputError(f"sail = {sail!r}: must be a SpinningSail")
    check_choice("model", model, MODELS)
    duration = float(check_range("duration", duration, 0.0, 1e7, lo_open=True, unit="s"))
    out = []
    for name, v in (("n_cmd", n_cmd), ("k0", k0)):
        a = np.asarray(v, dtype=float)
        if a.shape != (3,) or not np.all(np.isfinite(a)) or np.linalg.norm(a) == 0.0:
            raise InputError(f"{name} = {v!r}: must be a non-zero vector of 3 finite components")
        out.append(a / np.linalg.norm(a))
    return duration, out[0], out[1]


def simulate_steering(sail: SpinningSail, duration: float, n_cmd: Any, k0: Any, law: SteeringLaw | None = None,
                      *, model: str = "averaged", num: int = 401) -> SteeringHistory:
    """Steer the spin axis from ``k0`` to the fixed normal ``n_cmd`` (Sun line z, 1 au).

    Parameters
    ----------
    sail : SpinningSail
        The sail (its spin must pass :func:`~esail.attitude.averaged.averaged_sail`'s check).
    duration : float
        Span [s].
    n_cmd : array_like
        (3,) commanded sail normal in the inertial frame (z: the Sun line).
    k0 : array_like
        (3,) initial spin axis; the full model starts at rest about it (no transverse rate).
    law : SteeringLaw or None
        The controller; default ``SteeringLaw()``.
    model : str
        ``"averaged"`` (dH/dt = T averaged) or ``"full"`` (rigid body, every tether switching).
    num : int
        Output samples.

    Returns
    -------
    SteeringHistory
        The axis, the pointing error and the modulation.
    """
    law = SteeringLaw() if law is None else law
    if not isinstance(law, SteeringLaw):
        raise InputError(f"law = {law!r}: must be a SteeringLaw")
    duration, n_c, k_0 = _check(sail, duration, n_cmd, k0, model)
    avg = averaged_sail(sail, m_max=law.m_max)
    grid = np.linspace(0.0, duration, int(num))
    run = _run_averaged(avg, law, grid, n_c, k_0) if model == "averaged" else _run_full(sail, avg, law, grid, n_c, k_0)
    t, kk, m, w, ok, msg = run
    status = SteeringStatus.OK if ok else SteeringStatus.INTEGRATION_FAILED
    return SteeringHistory(success=ok, status=status, message=msg, model=model, t=t, k=kk,
                           pointing_error=pointing_angle(kk, n_c[None, :]), modulation=m, omega=w)


def _run_averaged(avg: AveragedSail, law: SteeringLaw, grid: np.ndarray, n_c: np.ndarray, k_0: np.ndarray) -> tuple:
    from scipy.integrate import solve_ivp

    z, nc = (0.0, 0.0, 1.0), tuple(n_c)
    sol = solve_ivp(lambda t, y: steer(avg, law, y, z, 1.0, nc)[0], (0.0, grid[-1]), avg.H0 * k_0,
                    method="DOP853", rtol=1e-10, atol=1e-10 * avg.H0, t_eval=grid)
    hn = np.linalg.norm(sol.y, axis=0)
    m = np.array([steer(avg, law, y, z, 1.0, nc)[1] for y in sol.y.T])
    msg = f"averaged: {grid[-1]:.6g} s ({sol.nfev} evaluations)" if sol.success else sol.message
    return sol.t, (sol.y / hn).T, m, hn / avg.I_z, bool(sol.success), msg


def _leg_pars(sail: SpinningSail, avg: AveragedSail, law: SteeringLaw, y: np.ndarray, n_c: tuple, ints: Any,
              K_left: float | None) -> tuple:
    """The parameters of the next leg: the controller evaluated on the full state, its set of tethers
    (after a crossing, ``K_left`` is the set just left: the same set is not taken again)."""
    w0, N = sail.omega, sail.N
    rot = fr.dcm_from_quat(y[:4])
    # the controller acts on the angular momentum's direction: fed back on the symmetry axis k, a torque
    # along the pointing error would pump the nutation (growth rate 1/time_constant)
    H = rot @ np.array([avg.I_t * y[4], avg.I_t * y[5], avg.I_z * y[6]]) * w0
    _, m, _, e = steer(avg, law, H, (0.0, 0.0, 1.0), 1.0, n_c)
    if m == 0.0:
        e = tuple(rot[:, 0])
    e_b = rot.T @ np.asarray(e)
    beta = math.atan2(e_b[1], e_b[0])
    K = beta + k.partition_phase(beta, N)
    if K_left is not None and abs(math.remainder(K - K_left, 2.0 * math.pi)) < 0.5 * math.pi / N:
        K -= 2.0 * math.pi / N   # the event stopped a hair before the crossing: take the set entered
    chi = sail.sigma * sail.u / (sail.I_t * w0**2)
    g = m * chi * 2.0 / math.sin(math.pi / N)
    h_s = chi * 0.5 * N * ints.q_m
    return [h_s, sail.lam, g * ints.q_c, g * ints.q_x, math.sin(K), math.cos(K), K, 0.5 * N, *e], m, K


def _run_full(sail: SpinningSail, avg: AveragedSail, law: SteeringLaw, grid_s: np.ndarray, n_c: np.ndarray,
              k_0: np.ndarray) -> tuple:
    """Leg by leg between partition crossings; the controller recomputed at the start of every leg."""
    w0, N = sail.omega, sail.N
    prop = Propagator(_STEERING, rtol=1e-12, events=[Event("switch", _ev_steering_partition, terminal=True,
                                                             direction=-1)])
    alpha0 = math.acos(max(-1.0, min(1.0, k_0[2])))
    y = np.concatenate([fr.quat_from_dcm(_frame_of(k_0)), [0.0, 0.0, 1.0]]) if alpha0 > 0 else \
        np.array([1.0, 0, 0, 0, 0, 0, 1.0])
    grid = grid_s * w0
    leg = 2.0 * math.pi / N
    t_cur, ptr, ts, ys, ms, ok, msg, legs = 0.0, 0, [], [], [], True, "", 0
    nc, ints, K_left = tuple(n_c), sail.shape().integrals(), None
    while t_cur < grid[-1]:
        pars, m, K = _leg_pars(sail, avg, law, y, nc, ints, K_left)
        t_stop = min(grid[-1], t_cur + 2.0 * leg)
        j = int(np.searchsorted(grid, t_stop, side="right"))
        # advance: propagate without its input checks (float arrays of the right shapes here), the same run
        res = prop.advance(y, t_cur, t_stop, np.array(pars, dtype=float), t_eval=grid[ptr:j] if j > ptr else None)
        if j > ptr:
            ts.append(res.t)
            ys.append(res.y)
            ms.append(np.full(len(res.t), m))
            ptr += len(res.t)
        if not res.success:
            ok, msg = False, f"integration failed at t = {res.t_final / w0:.6g} s: {res.message}"
            break
        y, t_cur, legs = res.y_final, res.t_final, legs + 1
        K_left = K if res.terminal_event == "switch" else None
    yy = np.vstack(ys) if ys else np.zeros((0, 7))
    rot = fr.dcm_from_quat(yy[:, :4]) if len(yy) else np.zeros((0, 3, 3))
    if ok:
        msg = f"full: {grid_s[-1]:.6g} s, {legs} legs"
    return (np.concatenate(ts) / w0 if ts else np.zeros(0), rot[:, :, 2], np.concatenate(ms) if ms else np.zeros(0),
            yy[:, 6] * w0, ok, msg)


def _frame_of(k_axis: np.ndarray) -> np.ndarray:
    """A body-to-inertial rotation whose third column is ``k_axis`` (first column in the Sun-line plane)."""
    z = np.array([0.0, 0.0, 1.0])
    j = np.cross(k_axis, z)
    j /= np.linalg.norm(j)
    i = np.cross(j, k_axis)
    return np.column_stack([i, j, k_axis])
