"""Periods of the uncontrolled attitude motion: linearised, exact (heavy top) and measured.

Bassetto, Mengali & Quarta (2019) (ATT), Sec. 3. :func:`linear_periods` -- the two modes of the
linearised equations, the pitch (nutation) oscillation and the precession of the spin axis about
the Sun line; :func:`heavy_top_periods` -- the exact nutation period and mean precession rate: the
torque of Eq. (10) derives from the potential -C cos(alpha_n), so the motion is Lagrange's heavy top
and both reduce to quadratures; :func:`measure_periods` -- both measured on a simulated history.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum
from typing import TYPE_CHECKING

import numpy as np

from ..errors import check_range

if TYPE_CHECKING:
    from .dynamics import AttitudeHistory

__all__ = ["LinearPeriods", "linear_periods", "HeavyTopPeriods", "heavy_top_periods", "PeriodStatus",
           "PeriodMeasurement", "measure_periods"]


@dataclass(frozen=True)
class LinearPeriods:
    """Modes of the equations linearised about the Sun-facing attitude.

    With z = phi + i theta the linearised Eqs. (11)-(15) give, in T_I, k_x + i k_y a sum of two
    circular modes at the angular rates Omega_+- = (omega/2)[(1 - lam) +- sqrt((1 - lam)^2 + 4h)]:
    a fast nutation and a slow retrograde precession; the pitch angle oscillates at their difference.

    Parameters
    ----------
    pitch : float
        2 pi / (omega sqrt((1 - lam)^2 + 4h)) [s].
    nutation_inertial : float
        2 pi / Omega_+ [s].
    precession : float
        2 pi / |Omega_-| [s].
    omega_plus : float
        Omega_+ [rad/s].
    omega_minus : float
        Omega_- [rad/s].
    """

    pitch: float
    nutation_inertial: float
    precession: float
    omega_plus: float
    omega_minus: float


def linear_periods(h: float, lam: float, omega: float) -> LinearPeriods:
    """:class:`LinearPeriods` for h, lambda of ATT Eq. (17) and the spin rate.

    Parameters
    ----------
    h : float
        h of Eq. (17) [-].
    lam : float
        lambda [-].
    omega : float
        Spin rate [rad/s].

    Returns
    -------
    LinearPeriods
        The two modes and the pitch period.
    """
    h = float(check_range("h", h, 0.0, lo_open=True))
    lam = float(check_range("lam", lam, -1.0, 1.0, hi_open=True))
    omega = float(check_range("omega", omega, 0.0, lo_open=True, unit="rad/s"))
    root = math.sqrt((1.0 - lam) ** 2 + 4.0 * h)
    wp = 0.5 * omega * ((1.0 - lam) + root)
    wm = 0.5 * omega * ((1.0 - lam) - root)
    return LinearPeriods(2 * math.pi / (omega * root), 2 * math.pi / wp, 2 * math.pi / abs(wm), wp, wm)


@dataclass(frozen=True)
class HeavyTopPeriods:
    """Exact nutation period and mean precession from rest at alpha_n0.

    Parameters
    ----------
    nutation : float
        Nutation (pitch) period [s].
    precession_per_nutation : float
        Change of the azimuth of k about r_hat over one nutation period [rad].
    precession : float
        2 pi / |mean precession rate| [s].
    alpha_min : float
        Smallest pitch angle reached [rad].
    """

    nutation: float            # period of alpha_n(t)
    precession_per_nutation: float   # change of the azimuth of k about r_hat over one nutation period
    precession: float          # 2 pi / |mean precession rate|
    alpha_min: float           # smallest pitch angle reached [rad]


def heavy_top_periods(h: float, lam: float, omega: float, alpha_n0: float) -> HeavyTopPeriods:
    """Exact periods of the motion of ATT Eqs. (11)-(17) started at rest at ``alpha_n0``.

    The torque C (k x r_hat) derives from V = -C cos(alpha_n); with u = cos(alpha_n), tau = omega t
    and conserved energy and angular momentum about r_hat, u'^2 = (u - u0)[2h(1 - u^2) - (1-lam)^2 (u - u0)]
    (Lagrange's top). The nutation period is 4 K(m)/sqrt(2h(u1 - u2)), m = (u1 - u0)/(u1 - u2), u1, u2
    the other roots; the azimuth of k advances by int chi' dtau with chi' = -(1-lam)(u - u0)/(1 - u^2).
    Evaluated in w = 1 - u so that small amplitudes keep their digits.

    Parameters
    ----------
    h : float
        h of Eq. (17) [-], > 0.
    lam : float
        lambda [-].
    omega : float
        Spin rate [rad/s].
    alpha_n0 : float
        Initial pitch angle [rad], in (0, pi).

    Returns
    -------
    HeavyTopPeriods
        The exact periods.
    """
    from scipy.integrate import quad
    from scipy.special import ellipk

    h = float(check_range("h", h, 0.0, lo_open=True))
    lam = float(check_range("lam", lam, -1.0, 1.0, hi_open=True))
    omega = float(check_range("omega", omega, 0.0, lo_open=True, unit="rad/s"))
    a0 = float(check_range("alpha_n0", alpha_n0, 0.0, math.pi, lo_open=True, hi_open=True, unit="rad"))
    # in w = 1 - cos(alpha_n) (no cancellation near the Sun line): u'^2 = 2h (w0 - w)(w - w1)(w2 - w)
    g = (1.0 - lam) ** 2
    w0 = 2.0 * math.sin(0.5 * a0) ** 2
    b = 4.0 * h + g
    w2 = (b + math.sqrt(b * b - 8.0 * h * g * w0)) / (4.0 * h)
    w1 = g * w0 / (2.0 * h * w2)          # product of the roots, w1 <= w0
    m = (w0 - w1) / (w2 - w1)
    t_nut = 4.0 * float(ellipk(m)) / math.sqrt(2.0 * h * (w2 - w1))

    def integrand(s: float) -> float:
        w = w1 + (w0 - w1) * math.sin(s) ** 2
        chi_dot = -(1.0 - lam) * (w0 - w1) * math.cos(s) ** 2 / (w * (2.0 - w))
        return chi_dot * 2.0 / math.sqrt(2.0 * h * (w2 - w))

    dchi = 2.0 * quad(integrand, 0.0, 0.5 * math.pi, epsabs=0.0, epsrel=1e-12, limit=200)[0]
    t_nut_s = t_nut / omega
    prec = 2.0 * math.pi * t_nut_s / abs(dchi) if dchi != 0 else math.inf
    return HeavyTopPeriods(t_nut_s, dchi, prec, 2.0 * math.asin(math.sqrt(0.5 * w1)))


class PeriodStatus(IntEnum):
    """How a period measurement ended (:class:`PeriodMeasurement`)."""

    OK = 0                 #: measured over whole nutation cycles
    TOO_FEW_MAXIMA = 1     #: fewer than two pitch maxima in the run
    GRID_TOO_COARSE = 2    #: the output grid cannot follow the azimuth of k


@dataclass(frozen=True, kw_only=True)
class PeriodMeasurement:
    """Nutation and precession periods measured on a simulated history.

    Parameters
    ----------
    success : bool
        Whether at least two pitch maxima were found.
    message : str
        What happened.
    nutation : float
        Mean spacing of the pitch maxima [s].
    precession : float
        2 pi / mean azimuth rate of k about the Sun line [s].
    cycles : int
        Whole nutation cycles used.
    alpha_min : float
        Smallest pitch angle of the history [rad].
    alpha_max : float
        Largest pitch angle [rad].
    status : PeriodStatus
        OK, TOO_FEW_MAXIMA or GRID_TOO_COARSE.
    """

    success: bool
    message: str
    nutation: float
    precession: float
    cycles: int
    alpha_min: float
    alpha_max: float
    status: PeriodStatus = PeriodStatus.OK


def measure_periods(history: AttitudeHistory) -> PeriodMeasurement:
    """Both periods measured on a history, over its whole nutation cycles.

    Nutation period = mean spacing of the pitch maxima; precession period = 2 pi / mean rate of the
    azimuth of k about the Sun line.

    Parameters
    ----------
    history : AttitudeHistory
        A simulated history.

    Returns
    -------
    PeriodMeasurement
        The periods; ``success`` False with fewer than two pitch maxima.
    """
    te = history.t_alpha_max
    if len(te) < 2:
        return PeriodMeasurement(success=False, message="fewer than two pitch maxima in the run: make it longer",
                                 nutation=math.nan, precession=math.nan, cycles=0,
                                 alpha_min=float(np.min(history.alpha_n)), alpha_max=float(np.max(history.alpha_n)),
                                 status=PeriodStatus.TOO_FEW_MAXIMA)
    cycles = len(te) - 1
    t_nut = float((te[-1] - te[0]) / cycles)
    chi = np.unwrap(np.arctan2(history.k_inertial[:, 1], history.k_inertial[:, 0]))
    ok = bool(np.all(np.abs(np.diff(chi)) < 0.5 * math.pi))
    est = np.interp(te, history.t, chi)
    exact = np.arctan2(history.k_at_alpha_max[:, 1], history.k_at_alpha_max[:, 0])
    chi_e = exact + 2.0 * math.pi * np.round((est - exact) / (2.0 * math.pi))
    rate = (chi_e[-1] - chi_e[0]) / (te[-1] - te[0])
    prec = 2.0 * math.pi / abs(rate) if rate != 0 else math.inf
    msg = f"{cycles} nutation cycles" if ok else (
        "the output grid is too coarse to follow the azimuth of k (steps above 90 deg): raise num")
    return PeriodMeasurement(success=ok, message=msg, nutation=t_nut, precession=float(prec), cycles=cycles,
                             alpha_min=float(np.min(history.alpha_n)), alpha_max=float(np.max(history.alpha_n)),
                             status=PeriodStatus.OK if ok else PeriodStatus.GRID_TOO_COARSE)
