"""The attitude a transfer commands: the optimal pitch of a TransferResult, arc by arc, as a function of time.

Quarta & Mengali (2016) (MT): on the refined model's optimal law (Eqs. 37-44, circle form) the sail
normal lies in the orbital plane at the pitch angle alpha_n = delta/2 from the Sun line (signed:
positive towards the direction of motion, MT Eq. 8), and the thrust is off where the switching
function is negative. :func:`attitude_schedule` turns the history of a converged
:class:`~esail.transfer.TransferResult` into a cubic spline of alpha_n per arc (with its
derivative, the feedforward of the tracking law) and the list of thrust and coast arcs.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..constants import GM_SUN
from ..errors import InputError

__all__ = ["Arc", "VectorArc", "AttitudeSchedule", "attitude_schedule", "spatial_schedule", "local_frame"]


@dataclass(frozen=True)
class Arc:
    """One arc of the transfer between two switches, with the spline of its pitch angle.

    Parameters
    ----------
    t0, t1 : float
        Start and end [s].
    on : bool
        Thrust on.
    x : tuple of float
        Spline breakpoints [s].
    c : tuple of tuple
        Cubic coefficients per interval (highest power first) [rad/s^k].
    """

    t0: float
    t1: float
    on: bool
    x: tuple
    c: tuple

    def pitch(self, t: float) -> tuple[float, float]:
        """alpha_n [rad] and its rate [rad/s] at ``t`` (held at the ends outside the arc).

        Parameters
        ----------
        t : float
            Time [s].

        Returns
        -------
        tuple of float
            (alpha_n, d alpha_n / dt).
        """
        if t >= self.t1:
            i, rate = len(self.c) - 1, 0.0
            dt = self.x[-1] - self.x[i]
        else:
            i = min(max(bisect.bisect_right(self.x, t) - 1, 0), len(self.c) - 1)
            dt = t - self.x[i]
            rate = None
        c0, c1, c2, c3 = self.c[i]
        a = ((c0 * dt + c1) * dt + c2) * dt + c3
        if rate is None:
            rate = (3.0 * c0 * dt + 2.0 * c1) * dt + c2
        return a, rate


@dataclass(frozen=True)
class VectorArc:
    """One arc of a 3-D transfer, with the splines of its commanded normal in the local frame.

    The local frame is (r_hat, t_hat, h_hat) with t_hat = z x r_hat / |z x r_hat| (z: the ecliptic
    pole) and h_hat = r_hat x t_hat (:func:`local_frame`); the command is the spline vector
    normalised.

    Parameters
    ----------
    t0, t1 : float
        Start and end [s].
    on : bool
        Thrust on.
    x : tuple of float
        Spline breakpoints [s].
    c : tuple of tuple
        Per interval, the cubic coefficients (highest power first) of the three components [1/s^k].
    """

    t0: float
    t1: float
    on: bool
    x: tuple
    c: tuple

    def normal(self, t: float) -> tuple[tuple, tuple]:
        """The spline vector (components along r_hat, t_hat, h_hat) and its rate [1/s] at ``t``
        (held beyond the end).

        Parameters
        ----------
        t : float
            Time [s].

        Returns
        -------
        tuple of tuple
            (s, ds/dt), each (3,), not normalised.
        """
        hold = t >= self.t1
        i = len(self.c) - 1 if hold else min(max(bisect.bisect_right(self.x, t) - 1, 0), len(self.c) - 1)
        dt = (self.x[-1] if hold else t) - self.x[i]
        v, d = [], []
        for c0, c1, c2, c3 in self.c[i]:
            v.append(((c0 * dt + c1) * dt + c2) * dt + c3)
            d.append(0.0 if hold else (3.0 * c0 * dt + 2.0 * c1) * dt + c2)
        return tuple(v), tuple(d)


def local_frame(position: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The local frame of positions (n, 3): r_hat, t_hat = z x r_hat normalised, h_hat = r_hat x t_hat.

    Parameters
    ----------
    position : numpy.ndarray
        (n, 3) positions [m].

    Returns
    -------
    tuple of numpy.ndarray
        (r_hat, t_hat, h_hat), each (n, 3).
    """
    rh = position / np.linalg.norm(position, axis=1, keepdims=True)
    th = np.column_stack([-rh[:, 1], rh[:, 0], np.zeros(len(rh))]) / np.hypot(rh[:, 0], rh[:, 1])[:, None]
    return rh, th, np.cross(rh, th)


@dataclass(frozen=True)
class AttitudeSchedule:
    """The optimal attitude of a transfer, its arcs and its boundary conditions (SI).

    Parameters
    ----------
    arcs : tuple of Arc
        Thrust and coast arcs in time order.
    tof : float
        Flight time [s].
    r0, r1 : float
        Initial and final orbit radii [m].
    a_c : float
        Characteristic acceleration [m/s^2].
    d, R : float
        The refined model's circle form (MT Eq. 41) [-].
    exponent : float
        The thrust's fall-off (r_E/r)^exponent [-].
    final_state : tuple of float
        The ideal arrival (r, theta, u, v) [m, rad, m/s, m/s] of a planar transfer.
    start : tuple
        A 3-D transfer's departure (position (3,) [m], velocity (3,) [m/s]); empty when planar
        (the circular orbit r0 at theta = 0).
    final : tuple
        A 3-D transfer's ideal arrival (position, velocity); empty when planar.
    target : Orbit or None
        A 3-D transfer's target orbit (the osculating orbit of its ideal arrival); None when
        planar (the circular orbit r1 in the plane z = 0).
    """

    arcs: tuple
    tof: float
    r0: float
    r1: float
    a_c: float
    d: float
    R: float
    exponent: float
    final_state: tuple
    start: tuple = ()
    final: tuple = ()
    target: Any = None

    def final_cartesian(self) -> tuple[np.ndarray, np.ndarray]:
        """The ideal arrival position [m] and velocity [m/s] in the transfer plane (z = 0).

        Returns
        -------
        tuple of numpy.ndarray
            (position (3,), velocity (3,)).
        """
        if self.final:
            return np.asarray(self.final[0], dtype=float), np.asarray(self.final[1], dtype=float)
        r, th, u, v = self.final_state
        rh, tv = np.array([math.cos(th), math.sin(th), 0.0]), np.array([-math.sin(th), math.cos(th), 0.0])
        return r * rh, u * rh + v * tv

    def miss(self, y: np.ndarray) -> tuple[float, float]:
        """Distance [m] and velocity difference [m/s] of a state to the target orbit.

        Parameters
        ----------
        y : numpy.ndarray
            Position and velocity (first six entries) [m], [m/s].

        Returns
        -------
        tuple of float
            For a planar transfer, to the circular motion on r1 above the state; for a 3-D one, to
            the point of the target orbit closest in position over r1 and velocity over v1.
        """
        p, v = np.asarray(y[:3], dtype=float), np.asarray(y[3:6], dtype=float)
        if self.target is None:
            rho = math.hypot(p[0], p[1])
            q = self.r1 * np.array([p[0] / rho, p[1] / rho, 0.0])
            vc = self.v1 * np.array([-p[1] / rho, p[0] / rho, 0.0])
            return float(np.linalg.norm(p - q)), float(np.linalg.norm(v - vc))
        return _orbit_miss(self.target, p, v, self.r1, self.v1)

    @property
    def v1(self) -> float:
        """Circular speed on the target orbit [m/s]."""
        return math.sqrt(GM_SUN / self.r1)


def _arc(t: np.ndarray, alpha: np.ndarray, on: bool) -> Arc:
    from scipy.interpolate import CubicSpline

    keep = np.concatenate([[True], np.diff(t) > 0.0])
    t, alpha = t[keep], alpha[keep]
    if len(t) < 2:
        return Arc(float(t[0]), float(t[0]), on, (float(t[0]), float(t[0])), ((0.0, 0.0, 0.0, float(alpha[0])),))
    cs = CubicSpline(t, alpha) if len(t) > 2 else CubicSpline(t, alpha, bc_type="natural")
    return Arc(float(t[0]), float(t[-1]), on, tuple(float(x) for x in cs.x),
               tuple(tuple(float(v) for v in cs.c[:, i]) for i in range(cs.c.shape[1])))


def attitude_schedule(transfer: Any) -> AttitudeSchedule:
    """The :class:`AttitudeSchedule` of a converged refined-model transfer.

    Parameters
    ----------
    transfer : TransferResult or SpatialTransferResult
        A result of :func:`esail.transfer.min_time_transfer` with ``success`` and a history, or a
        3-D one (:func:`spatial_schedule`).

    Returns
    -------
    AttitudeSchedule
        Its arcs and pitch splines.

    Raises
    ------
    InputError
        When the transfer did not converge, has no history, is not of the refined model, has a
        singular arc or a fixed final angle.
    """
    from ..transfer import TransferResult
    from ..transfer.hamiltonian import law_for
    from ..transfer.spatial import SpatialTransferResult

    if isinstance(transfer, SpatialTransferResult):
        return spatial_schedule(transfer)
    if not isinstance(transfer, TransferResult):
        raise InputError(f"transfer = {transfer!r}: must be a TransferResult of esail.transfer.min_time_transfer "
                         "or a SpatialTransferResult of esail.transfer.spatial.min_time_transfer_3d")
    if not transfer.success:
        raise InputError(f"transfer: did not converge (status {transfer.status.name}: {transfer.message}); "
                         "only a converged transfer has an attitude to fly")
    if transfer.history is None:
        raise InputError("transfer: has no history (the optimal attitude over time)")
    if transfer.model != "refined":
        raise InputError(f"transfer.model = {transfer.model!r}: the flight flies the refined model's law "
                         "(MT Eqs. 37-44); valid value 'refined'")
    if transfer.theta1 is not None:
        raise InputError("transfer.theta1: a fixed final angle; the arrival is measured against the target "
                         "orbit, so only free-angle transfers are flown")
    h = transfer.history
    if np.any((h.tau > 1e-9) & (h.tau < 1.0 - 1e-9)):
        raise InputError("transfer: has singular arcs (throttle strictly between 0 and 1); not flown")
    law = law_for("refined")[0]
    arcs = tuple(_arc(h.t[h.arc == a], h.alpha_n[h.arc == a], bool(np.mean(h.tau[h.arc == a]) > 0.5))
                 for a in np.unique(h.arc))
    return AttitudeSchedule(arcs=arcs, tof=float(transfer.tof), r0=float(transfer.r0), r1=float(transfer.r1),
                            a_c=float(transfer.a_c), d=law.d, R=law.R, exponent=float(law.exponent),
                            final_state=(float(h.r[-1]), float(h.theta[-1]), float(h.u[-1]), float(h.v[-1])))



def _orbit_states(orbit: Any, nu: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Positions and velocities (n, 3) on a Keplerian orbit at true anomalies ``nu``."""
    p = orbit.a * (1.0 - orbit.e**2)
    r = p / (1.0 + orbit.e * np.cos(nu))
    f = orbit.frame()
    w = math.sqrt(GM_SUN / p)
    pos = (r * np.cos(nu))[:, None] * f[:, 0] + (r * np.sin(nu))[:, None] * f[:, 1]
    vel = (-w * np.sin(nu))[:, None] * f[:, 0] + (w * (orbit.e + np.cos(nu)))[:, None] * f[:, 1]
    return pos, vel


def _orbit_miss(orbit: Any, p: np.ndarray, v: np.ndarray, r1: float, v1: float) -> tuple[float, float]:
    """The scaled-closest point of ``orbit`` to (p, v): a 720-point grid in nu, then two finer grids
    around the best point, each closed by the vertex of the parabola through its three best points."""
    def cost(nu: np.ndarray) -> np.ndarray:
        q, w = _orbit_states(orbit, nu)
        return np.sum((q - p) ** 2, axis=1) / r1**2 + np.sum((w - v) ** 2, axis=1) / v1**2

    nu = np.linspace(0.0, 2.0 * math.pi, 720, endpoint=False)
    best, step = float(nu[int(np.argmin(cost(nu)))]), float(nu[1])
    for _ in range(3):                       # spacing 8.7e-3, 4.4e-4, 2.2e-5 rad, then the vertex
        grid = best + step * np.linspace(-1.0, 1.0, 41)
        c = cost(grid)
        i = min(max(int(np.argmin(c)), 1), 39)
        den = c[i - 1] - 2.0 * c[i] + c[i + 1]
        h = grid[1] - grid[0]
        best = float(grid[i] + (0.5 * h * (c[i - 1] - c[i + 1]) / den if den > 0.0 else 0.0))
        step = 2.0 * h
    q, w = _orbit_states(orbit, np.array([best]))
    return float(np.linalg.norm(q[0] - p)), float(np.linalg.norm(w[0] - v))


def _orbit_of(p: np.ndarray, v: np.ndarray) -> Any:
    """The osculating Keplerian orbit (an ellipse) of a heliocentric state (classical elements)."""
    from ..transfer.spatial.orbits import Orbit

    h = np.cross(p, v)
    r = float(np.linalg.norm(p))
    e_vec = np.cross(v, h) / GM_SUN - p / r
    e = float(np.linalg.norm(e_vec))
    a = 1.0 / (2.0 / r - float(v @ v) / GM_SUN)
    if not (a > 0.0 and e < 0.95):
        raise InputError(f"transfer: its arrival is not on a closed orbit (e = {e:.3g}); only transfers to an "
                         "orbit are flown (not escapes)")
    hn = float(np.linalg.norm(h))
    i = math.acos(max(-1.0, min(1.0, h[2] / hn)))
    node = np.array([-h[1], h[0], 0.0])
    nn = float(np.linalg.norm(node))
    raan = math.atan2(node[1], node[0]) if nn > 1e-12 * hn else 0.0
    n_hat = np.array([math.cos(raan), math.sin(raan), 0.0])
    m_hat = np.cross(h / hn, n_hat)
    ref = e_vec if e > 1e-10 else p
    argp = math.atan2(float(ref @ m_hat), float(ref @ n_hat)) if e > 1e-10 else 0.0
    return Orbit(a, e if e > 1e-10 else 0.0, i, raan, argp)


def _vector_arc(t: np.ndarray, comps: np.ndarray, on: bool) -> VectorArc:
    from scipy.interpolate import CubicSpline

    keep = np.concatenate([[True], np.diff(t) > 0.0])
    t, comps = t[keep], comps[keep]
    if len(t) < 2:
        c = tuple((0.0, 0.0, 0.0, float(x)) for x in comps[0])
        return VectorArc(float(t[0]), float(t[0]), on, (float(t[0]), float(t[0])), (c,))
    cs = CubicSpline(t, comps, axis=0) if len(t) > 2 else CubicSpline(t, comps, axis=0, bc_type="natural")
    coeffs = tuple(tuple(tuple(float(cs.c[k, i, j]) for k in range(4)) for j in range(3)) for i in range(cs.c.shape[1]))
    return VectorArc(float(t[0]), float(t[-1]), on, tuple(float(x) for x in cs.x), coeffs)


def switch_pieces(transfer: Any) -> tuple[list[np.ndarray], np.ndarray]:
    """A 3-D transfer's history cut at its exact switch times.

    The sample at a switch belongs to both arcs; which mode the history gives that sample is not
    used (cutting at the first sample of the new mode puts the switch a sample late where the
    history labels it with the old one).

    Parameters
    ----------
    transfer : SpatialTransferResult
        A converged transfer with a history.

    Returns
    -------
    pieces : list of numpy.ndarray
        The sample indices of each arc.
    on : numpy.ndarray
        Whether each arc thrusts (bool).
    """
    h = transfer.history
    bounds = [0.0, *transfer.switch_times, float(transfer.tof)]
    eps = 1e-9 * float(transfer.tof)
    pieces = [np.flatnonzero((h.t >= a - eps) & (h.t <= b + eps)) for a, b in zip(bounds[:-1], bounds[1:])]
    on = np.array([bool(np.mean(h.tau[idx[1:-1] if len(idx) > 2 else idx]) > 0.5) for idx in pieces])
    return pieces, on


def spatial_schedule(transfer: Any) -> AttitudeSchedule:
    """The :class:`AttitudeSchedule` of a converged 3-D transfer to an orbit (refined model).

    Parameters
    ----------
    transfer : SpatialTransferResult
        A result of :func:`esail.transfer.spatial.min_time_transfer_3d` with ``success``.

    Returns
    -------
    AttitudeSchedule
        Its arcs (the commanded normal in the local frame, :class:`VectorArc`), departure, ideal
        arrival and target orbit (the osculating orbit of the arrival).

    Raises
    ------
    InputError
        When the transfer did not converge, has no history, is not of the refined model, has
        singular arcs, or does not end on a closed orbit (an escape).
    """
    from ..transfer.hamiltonian import law_for

    if not transfer.success:
        raise InputError(f"transfer: did not converge (status {transfer.status.name}: {transfer.message}); "
                         "only a converged transfer has an attitude to fly")
    h = transfer.history
    if h is None:
        raise InputError("transfer: has no history (the optimal attitude over time)")
    if transfer.model != "refined":
        raise InputError(f"transfer.model = {transfer.model!r}: the flight flies the refined model's law "
                         "(MT Eqs. 37-44); valid value 'refined'")
    if np.any((h.tau > 1e-9) & (h.tau < 1.0 - 1e-9)):
        raise InputError("transfer: has singular arcs (throttle strictly between 0 and 1); not flown")
    target = _orbit_of(h.position[-1], h.velocity[-1])
    rh, th, hh = local_frame(h.position)
    n = h.normal * np.where(np.sum(h.normal * rh, axis=1) < 0.0, -1.0, 1.0)[:, None]
    comps = np.column_stack([np.sum(n * rh, axis=1), np.sum(n * th, axis=1), np.sum(n * hh, axis=1)])
    pieces, on = switch_pieces(transfer)
    for k, idx in enumerate(pieces):        # a coast's command: the blend of the thrust normals around it
        if not on[k]:
            a = comps[pieces[k - 1][-1]] if k > 0 else comps[pieces[k + 1][0]] if k + 1 < len(pieces) else comps[idx[0]]
            b = comps[pieces[k + 1][0]] if k + 1 < len(pieces) else a
            f = (h.t[idx] - h.t[idx[0]]) / max(h.t[idx[-1]] - h.t[idx[0]], 1e-300)
            comps[idx] = (1.0 - f)[:, None] * a + f[:, None] * b
    arcs = tuple(_vector_arc(h.t[idx], comps[idx], bool(on[k])) for k, idx in enumerate(pieces))
    law = law_for("refined")[0]
    r1 = float(np.linalg.norm(h.position[-1]))
    return AttitudeSchedule(arcs=arcs, tof=float(transfer.tof), r0=float(np.linalg.norm(h.position[0])), r1=r1,
                            a_c=float(transfer.a_c), d=law.d, R=law.R, exponent=float(law.exponent),
                            final_state=(r1, math.nan, math.nan, math.nan),
                            start=(tuple(h.position[0]), tuple(h.velocity[0])),
                            final=(tuple(h.position[-1]), tuple(h.velocity[-1])), target=target)
