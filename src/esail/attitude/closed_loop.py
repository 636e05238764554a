"""Torque removal in closed loop: the attitude integrated with the voltages switching tether by tether.

Bassetto, Mengali & Quarta (2019) (ATT), Sec. 4. Under the law's voltages (sigma1, sigma2 of
:func:`~esail.attitude.torque_removal`), each tether switches when it crosses the partition plane
through k and k x r_hat; the crossings are located as events and each leg between two crossings
is integrated with its own, fixed, high-voltage set (:func:`simulate_torque_removal`). The drift
that remains is predicted by averaging over the partition cycle (docs/attitude.md), and
:func:`zero_drift_clock_angle` gives the start that leaves no switching-ripple drift.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import IntEnum
from typing import Any

import numpy as np

from ..core.propagate import Event, OdeSystem, Propagator
from ..errors import InputError, check_choice, check_finite, check_range
from . import frames as fr
from . import kernels as k
from .control import LAWS, TorqueRemoval, _pitch, law_ratio, torque_removal
from .dynamics import SimulationOptions, initial_state
from .sail import SpinningSail
from .shape import ShapeIntegrals, TetherShape

__all__ = ["modulated_loads", "TorqueRemovalStatus", "ClosedLoopHistory", "simulate_torque_removal",
           "zero_drift_clock_angle"]

_CLOSED_LOOP = OdeSystem("att_closed_loop", k.QUAT_STATES, k.CLOSED_LOOP_PARS, k.rhs_closed_loop)


def modulated_loads(sail: SpinningSail, ints: ShapeIntegrals, r_b: np.ndarray, K: np.ndarray,
                    delta_ratio: float) -> tuple[np.ndarray, np.ndarray]:
    """Total (F, T) in T_B of identical tethers at sigma +- Delta, for many Sun lines.

    The high set is fixed by the partition angle K (see :func:`esail.attitude.kernels.rhs_closed_loop`).
    Closed form of the tether-by-tether sum (docs/attitude.md), checked against the quadrature in
    the tests.

    Parameters
    ----------
    sail : SpinningSail
        The sail.
    ints : ShapeIntegrals
        Its tether's shape integrals.
    r_b : numpy.ndarray
        (n, 3) Sun lines in T_B.
    K : numpy.ndarray
        (n,) partition angles [rad].
    delta_ratio : float
        Delta/sigma [-].

    Returns
    -------
    tuple of numpy.ndarray
        F (n, 3) [N] and T (n, 3) [N m].
    """
    r = np.atleast_2d(r_b)
    K = np.broadcast_to(np.asarray(K, dtype=float), r.shape[:1])
    rx, ry, rz = r[:, 0], r[:, 1], r[:, 2]
    N, su = sail.N, sail.sigma * sail.u
    kk = np.array([0.0, 0.0, 1.0])
    f_eq = su * N * ((ints.arc - 0.5 * ints.q_pf) * r + (1.5 * ints.q_pf - ints.arc) * rz[:, None] * kk)
    t_eq = su * 0.5 * N * ints.q_m * np.stack([-ry, rx, np.zeros_like(rx)], axis=-1)
    g = delta_ratio * su * 2.0 / math.sin(math.pi / N)
    sK, cK = np.sin(K), np.cos(K)
    f_mod = -g * ints.q_r * np.stack([rz * cK, rz * sK, cK * rx + sK * ry], axis=-1)
    t_mod = g * np.stack([ints.q_c * rz * sK, -ints.q_c * rz * cK, -ints.q_x * (sK * rx - cK * ry)], axis=-1)
    return f_eq + f_mod, t_eq + t_mod


class TorqueRemovalStatus(IntEnum):
    """How a closed-loop torque-removal run ended."""

    OK = 0                    #: integrated over the whole span
    INTEGRATION_FAILED = 1    #: the integrator failed (message from the propagation layer)


@dataclass(frozen=True, eq=False, kw_only=True)
class ClosedLoopHistory:
    """The attitude under two-half-sail voltage modulation (SI), with drift measures over the whole run.

    Predictions come from the partition-cycle average (``residual_fraction``) and a linear model of
    the motion about the equilibrium cone (docs/attitude.md).

    Parameters
    ----------
    success : bool
        Whether the span was integrated.
    status : TorqueRemovalStatus
        OK or INTEGRATION_FAILED.
    message : str
        What happened.
    law : str
        The voltage law.
    N : int
        Number of tethers.
    omega0 : float
        Initial spin rate [rad/s].
    alpha_target : float
        The pitch to hold, alpha_n* [rad].
    sigma1_ratio, sigma2_ratio : float
        The law's sigma1 / sigma and sigma2 / sigma [-].
    start_phase : float
        Partition phase at t = 0 [rad], in [-pi/N, pi/N).
    t : numpy.ndarray
        (n,) sample times [s].
    alpha_n : numpy.ndarray
        (n,) pitch angle [rad].
    k_inertial : numpy.ndarray
        (n, 3) spin axis in T_I.
    rates : numpy.ndarray
        (n, 3) body rates [rad/s].
    thrust : numpy.ndarray
        (n, 3) thrust in T_I [N].
    thrust_equal : numpy.ndarray
        (n, 3) thrust of the same attitude with equal voltages [N].
    switches : int
        Partition crossings.
    residual_fraction : float
        Cycle-averaged residual torque fraction of the law [-].
    pitch_offset : float
        mean(alpha_n) - alpha_n* [rad].
    pitch_range : float
        Peak-to-peak of alpha_n [rad].
    drift_rate : float
        Mean rate of the azimuth of k about the Sun line [rad/s] (the transverse thrust turns with it).
    thrust_change : float
        max | |F| / |F_equal| - 1 | [-].
    spin_change : float
        max |omega/omega0 - 1| [-].
    predicted_pitch_offset : float
        Predicted mean pitch offset [rad].
    predicted_drift_rate : float
        Predicted azimuth drift [rad/s].
    predicted_drift_residual : float
        Its part due to the cycle-averaged residual torque [rad/s].
    predicted_drift_ripple : float
        Its part due to the switching ripple and the start phase [rad/s].
    alpha_equilibrium : float
        Pitch of the equilibrium cone of the averaged torque [rad].
    warnings : tuple of str
        The law's and the sail's warnings.
    label : str
        A name (figures).
    """

    success: bool
    status: TorqueRemovalStatus
    message: str
    law: str
    N: int
    omega0: float             # rad/s, initial spin rate
    alpha_target: float
    sigma1_ratio: float
    sigma2_ratio: float
    start_phase: float        # partition phase at t = 0 [rad], in [-pi/N, pi/N)
    t: np.ndarray = field(repr=False)
    alpha_n: np.ndarray = field(repr=False)
    k_inertial: np.ndarray = field(repr=False)
    rates: np.ndarray = field(repr=False)
    thrust: np.ndarray = field(repr=False)
    thrust_equal: np.ndarray = field(repr=False)
    switches: int
    residual_fraction: float
    pitch_offset: float
    pitch_range: float
    drift_rate: float
    thrust_change: float
    spin_change: float
    predicted_pitch_offset: float
    predicted_drift_rate: float
    predicted_drift_residual: float   # part due to the cycle-averaged residual torque [rad/s]
    predicted_drift_ripple: float     # part due to the switching ripple and the start phase [rad/s]
    alpha_equilibrium: float
    warnings: tuple[str, ...] = ()
    label: str = ""

    @property
    def azimuth(self) -> np.ndarray:
        """Azimuth of k about the Sun line in T_I, unwrapped [rad] (the direction of the transverse thrust)."""
        return np.unwrap(np.arctan2(self.k_inertial[:, 1], self.k_inertial[:, 0]))

    def columns(self) -> dict[str, np.ndarray]:
        deg = 180.0 / math.pi
        return {"t_s": self.t, "alpha_n_deg": self.alpha_n * deg, "azimuth_deg": self.azimuth * deg,
                "k_x": self.k_inertial[:, 0], "k_y": self.k_inertial[:, 1], "k_z": self.k_inertial[:, 2], "omega_rad_s": self.rates[:, 2],
                "F_x_mN": self.thrust[:, 0] * 1e3, "F_y_mN": self.thrust[:, 1] * 1e3, "F_z_mN": self.thrust[:, 2] * 1e3,
                "F_equal_mN": np.linalg.norm(self.thrust_equal, axis=1) * 1e3}


@dataclass(frozen=True)
class _Removal:
    """The validated set-up of a closed-loop run: pitch to hold, start clock angle, span, the law's
    voltages and the coefficients of the equations (non-dimensional, see kernels.rhs_closed_loop)."""

    alpha: float
    delta0: float
    duration: float
    rem: TorqueRemoval
    dr: float
    ints: ShapeIntegrals
    coefficients: tuple[float, float, float]    # h_s, a_c, a_z


def _removal_setup(sail: SpinningSail, duration: Any, alpha_n: Any, delta_n0: Any, law: str, shape: Any,
                   num: Any) -> _Removal:
    """Check the inputs of :func:`simulate_torque_removal` and compute its coefficients."""
    if not isinstance(sail, SpinningSail):
        raise InputError(f"sail = {sail!r}: must be a SpinningSail")
    a = _pitch(alpha_n)
    if a == 0.0:
        raise InputError("alpha_n = 0: nothing to hold (a Sun-facing sail has no torque)")
    d0 = float(check_finite("delta_n0", delta_n0))
    check_choice("law", law, LAWS)
    w0 = sail.omega
    spin_period = 2.0 * math.pi / w0
    duration = 20.0 * spin_period if duration is None else float(
        check_range("duration", duration, 0.0, 1e8, lo_open=True, unit="s"))
    if isinstance(num, bool) or not isinstance(num, (int, np.integer)) or not 2 <= num <= 2_000_001:
        raise InputError(f"num = {num!r}: the number of output points must be an integer in [2, 2000001]")
    n_legs_est = duration / spin_period * sail.N
    if n_legs_est > 5e6:
        raise InputError(f"duration = {duration:g} s: {n_legs_est:.3g} partition crossings; at most 5e6 "
                         "(shorten the run or use fewer tethers)")
    shp = shape or sail.shape()
    ints = shp.integrals()
    rem = torque_removal(sail, a, law, shp)
    dr = law_ratio(sail, a, law, shp)
    N = sail.N
    chi = sail.sigma * sail.u / (sail.I_t * w0**2)
    g = dr * chi * 2.0 / math.sin(math.pi / N)
    return _Removal(a, d0, duration, rem, dr, ints, (chi * 0.5 * N * ints.q_m, g * ints.q_c, g * ints.q_x))


def _switching_run(sail: SpinningSail, setup: _Removal, y: np.ndarray, grid: np.ndarray, K: float,
                   options: SimulationOptions) -> dict[str, Any]:
    """Integrate leg by leg between partition crossings (located as events), switching the
    high-voltage set at each; returns the samples, the partition angle at each, counts and outcome."""
    N, w0 = sail.N, sail.omega
    h_s, a_c, a_z = setup.coefficients
    prop = Propagator(_CLOSED_LOOP, rtol=options.rtol, events=[Event("switch", k.ev_partition, terminal=True,
                                                                       direction=-1)], backend=options.backend)
    tau_end = grid[-1]
    leg = 2.0 * math.pi / N
    t_cur, ptr, switches, steps = 0.0, 0, 0, 0
    ts, ys, ks = [], [], []
    ok, message = True, ""
    while t_cur < tau_end:
        t_stop = min(tau_end, t_cur + 2.0 * leg)
        j = int(np.searchsorted(grid, t_stop, side="right"))
        pars = np.array([h_s, sail.lam, a_c, a_z, math.sin(K), math.cos(K), K, 0.5 * N])
        # advance: propagate without its input checks (float arrays of the right shapes here), the same run
        res = prop.advance(y, t_cur, t_stop, pars, t_eval=grid[ptr:j] if j > ptr else None)
        if j > ptr:
            ts.append(res.t)
            ys.append(res.y)
            ks.append(np.full(len(res.t), K))
            ptr += len(res.t)
        steps += res.n_steps
        if not res.success:
            ok, message = False, f"integration failed at t = {res.t_final / w0:.6g} s: {res.message}"
            break
        y, t_cur = res.y_final, res.t_final
        rx, ry, _ = fr.rhat_quat(*y[:4])
        delta = math.atan2(ry, rx)
        if res.terminal_event == "switch":
            K += -leg if math.sin(0.5 * N * (K - delta)) > 0 else leg
            switches += 1
        phase = math.remainder(K - delta, 2.0 * math.pi)
        if abs(phase) > 0.5 * leg * (1.0 + 1e-6):   # a crossing missed (cannot happen with events; a guard)
            K = delta + k.partition_phase(delta, N)
    return {"t": np.concatenate(ts) / w0 if ts else np.zeros(0), "y": np.vstack(ys) if ys else np.zeros((0, 7)),
            "K": np.concatenate(ks) if ks else np.zeros(0), "switches": switches, "steps": steps, "ok": ok,
            "message": message}


def simulate_torque_removal(sail: SpinningSail, duration: float | None = None, *,
                            alpha_n: float = math.radians(10.0), delta_n0: float = math.radians(90.0),
                            law: str = "eq40", shape: TetherShape | None = None,
                            **options: Any) -> ClosedLoopHistory:
    """Integrate the attitude held by two-half-sail voltage modulation, in closed loop (ATT Sec. 4).

    From rest at ``alpha_n`` (the pitch to hold) under the voltages of ``law``
    (:func:`torque_removal`, fixed sigma1, sigma2), the tether-by-tether torque of ``shape`` and the
    switching of every tether as it crosses the partition plane through k and k x r_hat (located
    as events; each leg between two crossings is integrated with its own, fixed, high-voltage set).

    Parameters
    ----------
    sail : SpinningSail
        The sail.
    duration : float or None
        Simulated time [s]; default 20 spin periods.
    alpha_n : float
        Pitch angle to hold [rad], in (0, 90) deg.
    delta_n0 : float
        Initial clock angle [rad]: it sets the partition phase at which the modulation starts,
        which decides the drift the switching ripple leaves (:func:`zero_drift_clock_angle`
        removes it).
    law : str
        ``"eq40"``, ``"exact"`` or ``"averaged"`` (:func:`torque_removal`).
    shape : TetherShape or None
        Tether shape of the torque; default the sail's logarithmic arc, exact tip.
    **options
        :class:`~esail.attitude.dynamics.SimulationOptions`: ``num`` output points (uniform in
        time), ``rtol``, ``backend``, ``label``.

    Returns
    -------
    ClosedLoopHistory
        The history and its drift measures; ``success`` False when the integration failed.

    Raises
    ------
    InputError
        When an input is of the wrong type or outside its range.
    """
    opts = SimulationOptions(**options)
    setup = _removal_setup(sail, duration, alpha_n, delta_n0, law, shape, opts.num)
    w0, N = sail.omega, sail.N
    y = initial_state("quaternion", setup.alpha, setup.delta0, 0.0, (0.0, 0.0, 1.0))
    r0 = fr.rhat_quat(*y[:4])
    delta_start = math.atan2(r0[1], r0[0])
    start_phase = k.partition_phase(delta_start, N)
    grid = np.linspace(0.0, setup.duration * w0, int(opts.num))
    run = _switching_run(sail, setup, y, grid, delta_start + start_phase, opts)
    return _history(sail, setup, run, start_phase, law, opts.label)


def _history(sail: SpinningSail, setup: _Removal, run: dict[str, Any], start_phase: float, law: str,
             label: str) -> ClosedLoopHistory:
    """The :class:`ClosedLoopHistory` of a switching run: loads, thrust and drift measures."""
    t, yy, kv = run["t"], run["y"], run["K"]
    w0, a, ints, dr = sail.omega, setup.alpha, setup.ints, setup.dr
    rot = fr.dcm_from_quat(yy[:, :4]) if len(yy) else np.zeros((0, 3, 3))
    r_b = np.swapaxes(rot, -1, -2)[:, :, 2]
    alpha = np.arctan2(np.hypot(r_b[:, 0], r_b[:, 1]), r_b[:, 2])
    f_b, _ = modulated_loads(sail, ints, r_b, kv, dr)
    f_eq, _ = modulated_loads(sail, ints, r_b, kv, 0.0)
    thrust = np.einsum("nij,nj->ni", rot, f_b)
    thrust_eq = np.einsum("nij,nj->ni", rot, f_eq)
    k_i = rot[:, :, 2]
    rates = yy[:, 4:] * w0
    azim = np.unwrap(np.arctan2(k_i[:, 1], k_i[:, 0]))
    drift = float(np.polyfit(t, azim, 1)[0]) if len(t) > 2 else math.nan
    fmag, femag = np.linalg.norm(thrust, axis=1), np.linalg.norm(thrust_eq, axis=1)
    pred = _ring_prediction(sail, ints, a, dr, start_phase)
    rem = setup.rem
    ok, message = run["ok"], run["message"]
    if ok:
        spin_period = 2.0 * math.pi / w0
        message = (f"{setup.duration:.6g} s ({setup.duration / spin_period:.3g} spin periods), {run['switches']} "
                   f"partition crossings, {run['steps']} steps")
    return ClosedLoopHistory(
        success=ok, status=TorqueRemovalStatus.OK if ok else TorqueRemovalStatus.INTEGRATION_FAILED,
        message=message, law=law, N=sail.N, omega0=w0, alpha_target=a, sigma1_ratio=rem.sigma1_ratio,
        sigma2_ratio=rem.sigma2_ratio, start_phase=start_phase, t=t, alpha_n=alpha, k_inertial=k_i, rates=rates,
        thrust=thrust, thrust_equal=thrust_eq, switches=run["switches"], residual_fraction=pred["residual_fraction"],
        pitch_offset=float(np.mean(alpha) - a) if len(t) else math.nan,
        pitch_range=float(np.ptp(alpha)) if len(t) else math.nan, drift_rate=drift,
        thrust_change=float(np.max(np.abs(fmag / femag - 1.0))) if len(t) else math.nan,
        spin_change=float(np.max(np.abs(rates[:, 2] / w0 - 1.0))) if len(t) else math.nan,
        predicted_pitch_offset=pred["pitch_offset"], predicted_drift_rate=pred["drift_rate"],
        predicted_drift_residual=pred["drift_residual"], predicted_drift_ripple=pred["drift_ripple"],
        alpha_equilibrium=pred["alpha_equilibrium"], warnings=tuple(x for x in (rem.warning, *sail.warnings) if x),
        label=label)


def zero_drift_clock_angle(N: int, near: float = 0.5 * math.pi) -> float:
    """Clock angle delta_n0 nearest ``near`` at which starting the modulation from rest leaves no drift.

    The partition phase -arccos((N/pi) sin(pi/N)) ~ -pi/(sqrt(3) N) gives no switching-ripple drift
    (docs/attitude.md).

    Parameters
    ----------
    N : int
        Number of tethers.
    near : float
        The clock angle to start near [rad].

    Returns
    -------
    float
        delta_n0 [rad].
    """
    phase = -math.acos(N / math.pi * math.sin(math.pi / N))
    base = 0.5 * math.pi - math.pi / N - phase
    period = 2.0 * math.pi / N
    return base + period * round((near - base) / period)


def _ring_prediction(sail: SpinningSail, ints: ShapeIntegrals, alpha: float, dr: float,
                     start_phase: float) -> dict[str, float]:
    """Mean pitch offset and azimuth drift predicted by averaging over the partition cycle.

    Non-dimensional (tau = omega0 t, torques over I_t omega0^2). The averaged torque along k x r_hat is
    h_s sin(a) - a_m cos(a) (a_m = the mean modulation torque), zero on the cone alpha_eq; near it
    the motion is xi'' + g eta' + K xi = 0, eta'' - g xi' = 0 (xi = alpha - alpha_eq, eta the azimuthal
    displacement, g = 1 - lam, K = h_s / cos(alpha_eq)). Started at rest at alpha with xi0 = alpha -
    alpha_eq and the azimuthal rate v that the switching ripple leaves on average
    (v = B [cos(phi_0) - (N/pi) sin(pi/N)], B = a_c cos(alpha), phi_0 the start phase), the means are
    <alpha> - alpha = -(K xi0 + g v)/(K + g^2) and <eta'> = K (v - g xi0)/(K + g^2).
    """
    N = sail.N
    w0 = sail.omega
    chi = sail.sigma * sail.u / (sail.I_t * w0**2)
    h_s = chi * 0.5 * N * ints.q_m
    a_c = dr * chi * 2.0 / math.sin(math.pi / N) * ints.q_c
    sinc = N / math.pi * math.sin(math.pi / N)
    a_m = a_c * sinc
    alpha_eq = math.atan(a_m / h_s)
    K = h_s / math.cos(alpha_eq)
    g = 1.0 - sail.lam
    xi0 = alpha - alpha_eq
    v0 = a_c * math.cos(alpha) * (math.cos(start_phase) - sinc)
    sa = math.sin(alpha)
    res_rate = -g * K * xi0 / (K + g * g) / sa
    rip_rate = K * v0 / (K + g * g) / sa
    nu = 1.0
    for _ in range(5):   # the legs shorten as the axis precesses: delta_n' = -(1 - chi' cos alpha)
        nu = 1.0 - (res_rate + rip_rate / nu) * math.cos(alpha)
    v = v0 / nu
    return {"residual_fraction": 1.0 - dr / (0.25 * math.pi * math.tan(alpha) * ints.q_m / ints.q_c),
            "alpha_equilibrium": alpha_eq, "pitch_offset": -(K * xi0 + g * v) / (K + g * g),
            "drift_residual": res_rate * w0, "drift_ripple": rip_rate / nu * w0,
            "drift_rate": (res_rate + rip_rate / nu) * w0}
