"""Fly a transfer: the orbit under the thrust of the sail's actual attitude, the attitude under the steering law.

The orbit is propagated in heliocentric Cartesian coordinates (the transfer's plane is z = 0)
with the refined model's thrust for the *actual* spin axis k (the circle form of Quarta & Mengali
2016, Eqs. 37-41, written for any axis: a = a_c (r_E/r)^n [(d - R) r_hat + 2 R (r_hat . k) k], which
is (d + R cos 2 alpha_n) r_hat + R sin 2 alpha_n t_hat in the plane of r_hat and k). The attitude
follows the spin-averaged dynamics dH/dt = T of :mod:`esail.attitude.averaged` under the tracking
law of :mod:`esail.attitude.steering`, whose command is the transfer's optimal pitch
(:mod:`.schedule`) in the sail's actual local frame, with its rate as feedforward.

On coast arcs the voltage is off: no thrust, no bending torque, no control torque; with
``coast="hold"`` (the default) the spin axis keeps its inertial direction and the local frame turns
under it, so the thrust resumes with a pointing error that the law then removes. With
``coast="actuator"`` the user allows another actuator that keeps the axis on the command during the
coast (an ideal one: the torque the law asks for, unbounded, no thrust). With ``coast="low-voltage"``
the tethers stay at a fraction ``coast_level`` of sigma (V = V_w + level (V - V_w)) on the coasts: the
thrust falls by that fraction, the bending torque by its square and the modulation's authority by
it, and the same law steers the axis, at the price of the thrust the ideal transfer did not have.

:func:`fly_transfer` returns a :class:`~esail.fly.results.FlightResult`: pointing error, modulation and
voltage histories, the arrival miss and the flight-time penalty against the ideal law. The flight
time of the flown trajectory is where it comes closest to the target orbit (position and velocity
scaled by r1 and its circular speed), searched within ``window`` of the ideal flight time with the
last commanded pitch held beyond it.

The modulation's torque has an axial part, -m (r_E/r) X1 sign(r_hat . k)(tau_hat . r_hat): a torque
that turns the axis towards or away from the Sun line also spins the sail up or down. Following the
optimal law the command turns with the local frame, and the spin changes by orders of magnitude
over a transfer (docs/fly.md). ``spin="free"`` (default) keeps that in the model; ``spin="held"``
assumes an ideal spin-rate actuator that removes it (the model then says so: FlightResult.spin).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Sequence

import numpy as np

from ..attitude.averaged import AveragedSail, averaged_sail
from ..attitude.sail import SpinningSail
from ..attitude.steering import SteeringLaw, steer
from ..constants import AU, GM_SUN
from ..errors import InputError, check_choice, check_range
from .kernels import PARAMS, circle_thrust, compiled_flight
from .quantities import COAST_MODES, SPIN_MODES
from .results import FlightHistory, FlightResult, flight_outcome
from .schedule import Arc, AttitudeSchedule, VectorArc, attitude_schedule

__all__ = ["FlightOptions", "fly_transfer", "fly_transfers", "COAST_MODES", "SPIN_MODES"]


@dataclass(frozen=True)
class FlightOptions:
    """How a flight is integrated and sampled.

    Parameters
    ----------
    coast : str
        ``"hold"`` (voltage off: the axis keeps its direction), ``"actuator"`` (another actuator
        keeps it on the command during coasts) or ``"low-voltage"`` (sigma at ``coast_level`` on coasts).
    rtol : float
        Relative tolerance of DOP853, in [1e-13, 1e-6] [-].
    num : int
        Output samples over the flight, in [10, 1000001].
    window : float
        Half-width of the search for the flown flight time, over the ideal one, in (0, 0.5] [-].
    spin : str
        ``"free"`` (the modulation's axial torque changes the spin) or ``"held"`` (an ideal spin-rate
        actuator cancels it: the spin stays at its nominal value).
    coast_level : float
        sigma on the coasts over its nominal value with ``coast="low-voltage"``, in (0, 1] [-].
    """

    coast: str = "hold"
    rtol: float = 1e-11
    num: int = 2001
    window: float = 0.1
    spin: str = "free"
    coast_level: float = 0.01

    def __post_init__(self) -> None:
        check_choice("coast", self.coast, COAST_MODES)
        check_choice("spin", self.spin, SPIN_MODES)
        object.__setattr__(self, "coast_level", float(check_range("coast_level", self.coast_level, 0.0, 1.0,
                                                                  lo_open=True)))
        object.__setattr__(self, "rtol", float(check_range("rtol", self.rtol, 1e-13, 1e-6)))
        if isinstance(self.num, bool) or not isinstance(self.num, (int, np.integer)) or not 10 <= self.num <= 1_000_001:
            raise InputError(f"num = {self.num!r}: the number of samples must be an integer in [10, 1000001]")
        object.__setattr__(self, "window", float(check_range("window", self.window, 0.0, 0.5, lo_open=True)))


class _Flight:
    """The right-hand side of one flight and its diagnostics (plain floats)."""

    def __init__(self, sched: AttitudeSchedule, avg: AveragedSail, law: SteeringLaw, opts: FlightOptions) -> None:
        self.sched, self.avg, self.law, self.coast = sched, avg, law, opts.coast
        self.spin_held = opts.spin == "held"
        self.coast_level = opts.coast_level if opts.coast == "low-voltage" else 0.0
        self.arc: Arc = sched.arcs[0]
        self.k_thrust = sched.a_c * AU ** sched.exponent
        planar = all(type(a) is Arc for a in sched.arcs)
        self.kernels = compiled_flight() if planar else None
        # the largest modulation requested over every evaluation of the compiled right-hand side
        # (unknown, inf, on the Python one): fly_transfers shares a flight with a lower bound by it
        self.track = np.full(1, -math.inf if self.kernels is not None else math.inf)

    def arc_kernels(self, arc: Arc) -> tuple:
        """The compiled kernels' arguments for ``arc``: its spline and the floats of
        :data:`~esail.fly.kernels.PARAMS`."""
        law, avg = self.law, self.avg
        level = 1.0 if arc.on else self.coast_level
        p = np.array([self.k_thrust, self.sched.exponent, self.sched.d, self.sched.R, level,
                      float(self.coast == "actuator"), float(self.spin_held), avg.C1, avg.G1, avg.X1, avg.I_z,
                      avg.omega0, 1.0 / law.time_constant, law.m_max, arc.t1, AU, GM_SUN, 2.0])
        return np.array(arc.x, float), np.array(arc.c, float).reshape(-1, 4), p

    def arc_rhs(self, arc: Arc) -> Any:
        """The right-hand side ``f(t, y)`` on ``arc``: compiled where the kernels are, else :meth:`rhs`."""
        self.arc = arc
        if self.kernels is None:
            return self.rhs
        rhs, (x, c, p), track = self.kernels[0], self.arc_kernels(arc), self.track
        return lambda t, y: rhs(t, y, x, c, p, track)

    def command(self, t: float, y: Any) -> tuple:
        """(r_hat, r_E/r, n_c, n_c', r) of the schedule in the sail's actual local frame."""
        if isinstance(self.arc, VectorArc):
            return self._command_3d(t, y)
        px, py, pz, vx, vy, vz = y[0], y[1], y[2], y[3], y[4], y[5]
        r = math.sqrt(px * px + py * py + pz * pz)
        rx, ry, rz = px / r, py / r, pz / r
        rho = math.hypot(rx, ry)
        tx, ty = -ry / rho, rx / rho                       # theta_hat = z x r_hat (normalised)
        vr = vx * rx + vy * ry + vz * rz
        dx, dy, dz = (vx - vr * rx) / r, (vy - vr * ry) / r, (vz - vr * rz) / r   # d r_hat / dt
        a, ad = self.arc.pitch(t)
        ca, sa = math.cos(a), math.sin(a)
        n_c = (ca * rx + sa * tx, ca * ry + sa * ty, ca * rz)
        nd = (ad * (-sa * rx + ca * tx) + ca * dx - sa * dy, ad * (-sa * ry + ca * ty) + ca * dy + sa * dx,
              ad * (-sa * rz) + ca * dz)
        return (rx, ry, rz), AU / r, n_c, nd, r

    def _command_3d(self, t: float, y: Any) -> tuple:
        """The command of a :class:`VectorArc`: the spline normal in the actual (r_hat, t_hat, h_hat)
        (plain floats: this is inside the right-hand side)."""
        px, py, pz, vx, vy, vz = y[0], y[1], y[2], y[3], y[4], y[5]
        r = math.sqrt(px * px + py * py + pz * pz)
        rh = (px / r, py / r, pz / r)
        vr = vx * rh[0] + vy * rh[1] + vz * rh[2]
        rd = ((vx - vr * rh[0]) / r, (vy - vr * rh[1]) / r, (vz - vr * rh[2]) / r)    # d r_hat / dt
        rho = math.hypot(rh[0], rh[1])
        th = (-rh[1] / rho, rh[0] / rho, 0.0)                                      # z x r_hat, normalised
        ex, ey = -rd[1], rd[0]
        te = th[0] * ex + th[1] * ey
        thd = ((ex - te * th[0]) / rho, (ey - te * th[1]) / rho, 0.0)
        hh, hhd = _cross(rh, th), _add(_cross(rd, th), _cross(rh, thd))
        sv, sd = self.arc.normal(t)
        m = math.sqrt(sv[0] ** 2 + sv[1] ** 2 + sv[2] ** 2)
        c = (sv[0] / m, sv[1] / m, sv[2] / m)
        cs = c[0] * sd[0] + c[1] * sd[1] + c[2] * sd[2]
        cd = ((sd[0] - cs * c[0]) / m, (sd[1] - cs * c[1]) / m, (sd[2] - cs * c[2]) / m)
        n_c = tuple(c[0] * rh[i] + c[1] * th[i] + c[2] * hh[i] for i in range(3))
        nd = tuple(cd[0] * rh[i] + cd[1] * th[i] + cd[2] * hh[i] + c[0] * rd[i] + c[1] * thd[i] + c[2] * hhd[i]
                   for i in range(3))
        return rh, AU / r, n_c, nd, r

    def rhs(self, t: float, y: Any) -> list:
        """d/dt of (position, velocity, angular momentum)."""
        rh, s, n_c, nd, r = self.command(t, y)
        H = (y[6], y[7], y[8])
        g = -GM_SUN / r**2
        level = 1.0 if self.arc.on else self.coast_level
        if level > 0.0:
            dh, _, _, _ = steer(self.avg, self.law, H, rh, s * level, n_c, nd)
            h = math.sqrt(H[0] ** 2 + H[1] ** 2 + H[2] ** 2)
            kx, ky, kz = H[0] / h, H[1] / h, H[2] / h
            if self.spin_held:
                ax = dh[0] * kx + dh[1] * ky + dh[2] * kz
                dh = (dh[0] - ax * kx, dh[1] - ax * ky, dh[2] - ax * kz)
            f = level * self.k_thrust / r ** self.sched.exponent
            a = circle_thrust(f, self.sched.d, self.sched.R, rh, (kx, ky, kz))
            acc = (g * rh[0] + a[0], g * rh[1] + a[1], g * rh[2] + a[2])
        else:
            dh = self._coast_torque(H, n_c, nd)
            acc = (g * rh[0], g * rh[1], g * rh[2])
        return [y[3], y[4], y[5], acc[0], acc[1], acc[2], dh[0], dh[1], dh[2]]

    def _coast_torque(self, H: tuple, n_c: tuple, nd: tuple) -> tuple:
        """Torque on a coast: none (``"hold"``), or what the law asks for, unbounded (``"actuator"``)."""
        if self.coast == "hold":
            return (0.0, 0.0, 0.0)
        h = math.sqrt(H[0] ** 2 + H[1] ** 2 + H[2] ** 2)
        k = (H[0] / h, H[1] / h, H[2] / h)
        sg = 1.0 if n_c[0] * k[0] + n_c[1] * k[1] + n_c[2] * k[2] >= 0.0 else -1.0
        cn = sg * (n_c[0] * k[0] + n_c[1] * k[1] + n_c[2] * k[2])
        cd = sg * (nd[0] * k[0] + nd[1] * k[1] + nd[2] * k[2])
        g = 1.0 / self.law.time_constant
        return tuple(h * (sg * nd[i] - cd * k[i] + g * (sg * n_c[i] - cn * k[i])) for i in range(3))

    def diagnostics(self, t: float, y: np.ndarray) -> tuple:
        """(pointing error [rad], m, m requested, m needed on the command, alpha_n actual [rad], sigma level)."""
        rh, s, n_c, nd, r = self.command(t, y)
        H = y[6:9]
        # the sums written out in the compiled kernel's order: np.dot and np.linalg.norm of
        # 3-vectors go to BLAS, whose kernels round differently by CPU (an AVX-512 host's OpenBLAS
        # differed by up to 1e-11 relative here)
        h = math.sqrt(H[0] * H[0] + H[1] * H[1] + H[2] * H[2])
        kx, ky, kz = H[0] / h, H[1] / h, H[2] / h
        n0, n1, n2 = n_c
        cx, cy, cz = ky * n2 - kz * n1, kz * n0 - kx * n2, kx * n1 - ky * n0
        err = math.atan2(math.sqrt(cx * cx + cy * cy + cz * cz), abs(kx * n0 + ky * n1 + kz * n2))
        alpha = math.acos(min(1.0, abs(kx * rh[0] + ky * rh[1] + kz * rh[2])))
        level = 1.0 if self.arc.on else self.coast_level
        if level == 0.0:
            return err, 0.0, 0.0, 0.0, alpha, 0.0
        _, m, m_req, _ = steer(self.avg, self.law, H, rh, s * level, n_c, nd)
        nc = np.array(n_c) * (1.0 if n0 * kx + n1 * ky + n2 * kz >= 0 else -1.0)
        _, _, m_need, _ = steer(self.avg, self.law, h * nc, rh, s * level, tuple(nc), nd)
        return err, m, m_req, m_need, alpha, level


def _cross(a: tuple, b: tuple) -> tuple:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _add(a: tuple, b: tuple) -> tuple:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def _check(transfer: Any, sail: Any, law: Any) -> tuple[AttitudeSchedule, AveragedSail, SteeringLaw]:
    sched = attitude_schedule(transfer)
    law = SteeringLaw() if law is None else law
    if not isinstance(law, SteeringLaw):
        raise InputError(f"law = {law!r}: must be a SteeringLaw")
    if not isinstance(sail, SpinningSail):
        raise InputError(f"sail = {sail!r}: must be a SpinningSail")
    h = transfer.history
    r_min = float(np.min(h.r if hasattr(h, "r") else h.radius))
    return sched, averaged_sail(sail, m_max=law.m_max, r_min=r_min), law


def _pieces(arcs: Sequence[Any], t_end: float) -> list[tuple[Any, float, float, bool]]:
    """(arc, start, end, last piece) of each integration: the arcs, the last one to ``t_end``; where
    ``t_end`` is beyond the last arc's end, its held pitch (rate 0) from there is a piece of its own,
    so that no step straddles the kink of the command (a sample at the end was off by 5e-8 rad)."""
    out = [(arc, arc.t0, arc.t1, False) for arc in arcs[:-1]]
    last = arcs[-1]
    if last.t0 < last.t1 < t_end:
        return out + [(last, last.t0, last.t1, False), (last, last.t1, t_end, True)]
    return out + [(last, last.t0, t_end, True)]


def _joined(a: Callable, b: Callable, t_split: float) -> Callable:
    """The dense output ``a`` up to ``t_split`` and ``b`` after it."""
    return lambda t: a(t) if t <= t_split else b(t)


def _propagate(fl: _Flight, y0: np.ndarray, grid: np.ndarray, t_end: float, rtol: float) -> dict[str, Any]:
    """Arc by arc to ``t_end`` (the last arc extended with its pitch held); samples on ``grid``."""
    from scipy.integrate import solve_ivp

    sched = fl.sched
    scale = np.array([sched.r0] * 3 + [math.sqrt(GM_SUN / sched.r0)] * 3 + [fl.avg.H0] * 3)
    ts, ys, ons, dense, nfev, y = [], [], [], None, 0, y0
    ok, msg = True, ""
    starts = []
    for arc, t0, t1, last in _pieces(sched.arcs, t_end):
        if t1 <= t0:
            continue
        fun = fl.arc_rhs(arc)
        if t0 == arc.t0:
            starts.append((t0, y.copy()))
        sel = grid[(grid >= t0) & ((grid <= t1) if last else (grid < t1))]
        extra = not (len(sel) and sel[-1] == t1)
        sol = solve_ivp(fun, (t0, t1), y, method="DOP853", rtol=rtol, atol=rtol * scale,
                        t_eval=np.append(sel, t1) if extra else sel, dense_output=arc is sched.arcs[-1])
        nfev += sol.nfev
        if not sol.success:
            ok, msg = False, f"integration failed at t = {sol.t[-1] / 86400.0:.6g} days: {sol.message}"
            break
        n = len(sol.t) - 1 if extra else len(sol.t)
        ts.append(sol.t[:n])
        ys.append(sol.y.T[:n])
        ons.append(np.full(n, arc.on))
        dense, y = _joined(dense, sol.sol, t0) if t0 > arc.t0 else sol.sol, sol.y[:, -1]
    return {"t": np.concatenate(ts) if ts else np.zeros(0), "y": np.vstack(ys) if ys else np.zeros((0, 9)),
            "on": np.concatenate(ons) if ons else np.zeros(0, bool), "dense": dense, "nfev": nfev, "ok": ok,
            "message": msg, "starts": starts}


def fly_transfer(transfer: Any, sail: SpinningSail, law: SteeringLaw | None = None,
                 options: FlightOptions | None = None) -> FlightResult:
    """Fly a converged minimum-time transfer (planar, or 3-D to an orbit) with a real spinning sail.

    See the module docstring; a 3-D transfer's command is its normal history in the local frame
    (:func:`~esail.fly.schedule.spatial_schedule`) and its arrival is measured against the orbit
    it ends on.

    Parameters
    ----------
    transfer : TransferResult or SpatialTransferResult
        A converged free-angle transfer of the refined model (:func:`esail.transfer.min_time_transfer`),
        or a converged 3-D one to an orbit (:func:`esail.transfer.spatial.min_time_transfer_3d`).
    sail : SpinningSail
        The sail; its spin must pass the averaging check of
        :func:`~esail.attitude.averaged.averaged_sail` at the transfer's smallest radius (a Table 1
        sail of ATT needs its tethers' inertia: :func:`~esail.attitude.averaged.with_tether_inertia`).
    law : SteeringLaw or None
        The controller (modulation bound, time constant); default ``SteeringLaw()`` (5%, 1 day).
    options : FlightOptions or None
        Coast mode, tolerance, samples, flight-time window.

    Returns
    -------
    FlightResult
        Histories, arrival miss, flight-time penalty; ``status`` NOT_FLYABLE when the law needs more
        modulation than the bound somewhere on a thrust arc even with the axis on the command.

    Raises
    ------
    InputError
        When the transfer did not converge (or is not of the refined model, has a fixed final angle),
        the spin is too slow for the averaging, or the modulation bound is outside (0, 1).
    """
    return fly_transfers(transfer, sail, [(law, options)])[0]


def fly_transfers(transfer: Any, sail: SpinningSail,
                  cases: Sequence[tuple[SteeringLaw | None, FlightOptions | None]]) -> tuple[FlightResult, ...]:
    """:func:`fly_transfer` for each (law, options) of ``cases``, a flight shared where it is provably the same.

    A case is flown only when no earlier case's flight is its own: that is, when the right-hand
    side differed at some evaluation. Two cases of a planar flight (the compiled right-hand side)
    are the same flight when their parameters agree on every arc except the modulation bound,
    and the coast flag where no arc coasts, and the earlier flight never asked for more
    modulation than the smaller bound (``min(m, m_max)`` then takes m in both). The shared
    case's samples are evaluated with its own law, so every result is what its own flight gives,
    bit for bit (tests/fly/test_fly_shared.py). At 0.1 mm/s^2 (no coast, a need under 5%) the
    ideal path and the 5% flight of a sail are one flight.

    Parameters
    ----------
    transfer : TransferResult or SpatialTransferResult
        As :func:`fly_transfer`.
    sail : SpinningSail
        As :func:`fly_transfer`.
    cases : sequence of (SteeringLaw or None, FlightOptions or None)
        The flights; None as in :func:`fly_transfer`.

    Returns
    -------
    tuple of FlightResult
        One per case, in order.

    Raises
    ------
    InputError
        As :func:`fly_transfer`, for any case.
    """
    flights = [_case(transfer, sail, law, options) for law, options in cases]
    flown: list[tuple[_Flight, FlightOptions, dict]] = []
    out = []
    for fl, opts in flights:
        run = next((r for f, o, r in flown if _same_flight(f, o, fl, opts, r)), None)
        if run is None:
            run = _propagate(fl, initial_state(fl), np.linspace(0.0, fl.sched.tof, int(opts.num)),
                             fl.sched.tof * (1.0 + opts.window), opts.rtol)
            flown.append((fl, opts, run))
        out.append(_outcome(fl, opts, run))
    return tuple(out)


def _case(transfer: Any, sail: SpinningSail, law: Any, options: Any) -> tuple[_Flight, FlightOptions]:
    """The checked flight of one case (its own schedule: the schedules of a transfer are equal)."""
    opts = FlightOptions() if options is None else options
    if not isinstance(opts, FlightOptions):
        raise InputError(f"options = {options!r}: must be a FlightOptions")
    sched, avg, law = _check(transfer, sail, law)
    return _Flight(sched, avg, law, opts), opts


def _same_flight(a: _Flight, oa: FlightOptions, b: _Flight, ob: FlightOptions, run: dict) -> bool:
    """Whether ``b``'s flight is ``a``'s, flown (``run``): the same right-hand side at every evaluation."""
    if a.kernels is None or b.kernels is None or not run["ok"] or (oa.rtol, oa.num, oa.window) != (ob.rtol, ob.num, ob.window):
        return False
    if a.avg.H0 != b.avg.H0 or not a.track[0] <= min(a.law.m_max, b.law.m_max):
        return False
    if len(a.sched.arcs) != len(b.sched.arcs) or a.sched.tof != b.sched.tof:
        return False
    for arc_a, arc_b in zip(a.sched.arcs, b.sched.arcs):
        (xa, ca, pa), (xb, cb, pb) = a.arc_kernels(arc_a), b.arc_kernels(arc_b)
        used = np.ones(len(pa), bool)
        used[PARAMS.index("m_max")] = False                  # no evaluation asked for more than either bound
        used[PARAMS.index("actuator")] = pa[PARAMS.index("level")] == 0.0     # read on a coast only
        if (arc_a.t0, arc_a.on) != (arc_b.t0, arc_b.on) or not (
                np.array_equal(xa, xb) and np.array_equal(ca, cb) and np.array_equal(pa[used], pb[used])):
            return False
    return True


def _outcome(fl: _Flight, opts: FlightOptions, run: dict) -> FlightResult:
    """The result of a flight from its propagation: the samples' diagnostics under ``fl``'s law."""
    sched, avg, law = fl.sched, fl.avg, fl.law
    diag = _diagnostics(fl, run["t"], run["y"])
    v_lo, v_hi = avg.voltages(diag[:, 1], diag[:, 5]) if len(diag) else (np.zeros(0), np.zeros(0))
    off = diag[:, 5] == 0.0 if len(diag) else np.zeros(0, bool)
    v_lo, v_hi = np.where(off, 0.0, v_lo), np.where(off, 0.0, v_hi)      # voltage off
    hist = FlightHistory(t=run["t"], position=run["y"][:, :3], velocity=run["y"][:, 3:6],
                         spin_axis=run["y"][:, 6:9] / np.linalg.norm(run["y"][:, 6:9], axis=1, keepdims=True),
                         omega=np.linalg.norm(run["y"][:, 6:9], axis=1) / avg.I_z, thrust_on=run["on"],
                         pointing_error=diag[:, 0], modulation=diag[:, 1], modulation_request=diag[:, 2],
                         modulation_needed=diag[:, 3], alpha_n=diag[:, 4], V_low=v_lo, V_high=v_hi)
    switches = [(t0, _diag(fl, t0, y)[0]) for (t0, y), arc in zip(run["starts"], sched.arcs) if arc.on and t0 > 0.0]
    return flight_outcome(sched, law, (opts.coast, opts.spin), hist, run, (opts.window, switches))


def initial_state(fl: _Flight) -> np.ndarray:
    """Position, velocity and angular momentum at t = 0, the spin axis on the command.

    Parameters
    ----------
    fl : _Flight
        The flight (its schedule and sail).

    Returns
    -------
    numpy.ndarray
        (9,) [m, m/s, N m s].
    """
    sched = fl.sched
    if sched.start:
        y = np.concatenate([np.asarray(sched.start[0], float), np.asarray(sched.start[1], float), np.zeros(3)])
    else:
        y = np.array([sched.r0, 0.0, 0.0, 0.0, math.sqrt(GM_SUN / sched.r0), 0.0, 0.0, 0.0, 0.0])
    fl.arc = sched.arcs[0]
    n_c = np.array(fl.command(0.0, y)[2])
    y[6:9] = fl.avg.H0 * n_c
    return y


def _diagnostics(fl: _Flight, t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The diagnostics (n, 6) of :meth:`_Flight.diagnostics` at the samples, compiled arc by arc where
    the kernels are."""
    if fl.kernels is None or not len(t):
        return np.array([_diag(fl, ti, yi) for ti, yi in zip(t, y)]) if len(t) else np.zeros((0, 6))
    arcs = fl.sched.arcs
    which = np.full(len(t), len(arcs) - 1)
    for i in range(len(arcs) - 1, -1, -1):         # the first arc with t0 <= t < t1, else the last
        which[(arcs[i].t0 <= t) & (t < arcs[i].t1)] = i
    out = np.empty((len(t), 6))
    for i in np.unique(which):
        sel = which == i
        res = np.empty((int(sel.sum()), 6))
        fl.kernels[1](t[sel], np.ascontiguousarray(y[sel]), *fl.arc_kernels(arcs[i]), res)
        out[sel] = res
    return out


def _diag(fl: _Flight, t: float, y: np.ndarray) -> tuple:
    fl.arc = next((a for a in fl.sched.arcs if a.t0 <= t < a.t1), fl.sched.arcs[-1])
    return fl.diagnostics(t, y)

