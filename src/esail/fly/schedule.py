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

__all__ = ["Arc", "AttitudeSchedule", "attitude_schedule"]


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
        The ideal arrival (r, theta, u, v) [m, rad, m/s, m/s].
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

    def final_cartesian(self) -> tuple[np.ndarray, np.ndarray]:
        """The ideal arrival position [m] and velocity [m/s] in the transfer plane (z = 0).

        Returns
        -------
        tuple of numpy.ndarray
            (position (3,), velocity (3,)).
        """
        r, th, u, v = self.final_state
        rh, tv = np.array([math.cos(th), math.sin(th), 0.0]), np.array([-math.sin(th), math.cos(th), 0.0])
        return r * rh, u * rh + v * tv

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
    transfer : TransferResult
        A result of :func:`esail.transfer.min_time_transfer` with ``success`` and a history.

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

    if not isinstance(transfer, TransferResult):
        raise InputError(f"transfer = {transfer!r}: must be a TransferResult of esail.transfer.min_time_transfer")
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

