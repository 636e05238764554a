"""The nonlinear check: full 3-D propagation from a perturbed displaced orbit (DNKO Sec. 4).

The measured growth rate of a small perturbation is compared with the linear predictions of
both coefficient variants (:mod:`esail.displaced.stability`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum
from typing import Any

import numpy as np

from ..errors import check_range
from . import kernels as k
from .design import HALF_PI, RADIAL_TOL
from .stability import linear_growth

__all__ = ["GrowthStatus", "NonlinearGrowth", "nonlinear_growth", "hz_drift", "GrowthComparison",
           "growth_point", "growth_comparison"]


class GrowthStatus(IntEnum):
    """How a nonlinear growth measurement ended (:class:`NonlinearGrowth`)."""

    OK = 0
    INFEASIBLE = 1           #: the nominal orbit needs a thrust towards the Sun
    PROPAGATION_FAILED = 3   #: the integrator stopped before the end


@dataclass(frozen=True, kw_only=True)
class NonlinearGrowth:
    """Growth of a small perturbation in the full 3-D motion, with the linear predictions.

    Parameters
    ----------
    success : bool
        Whether the propagation ran to its end.
    status : GrowthStatus
        OK, INFEASIBLE or PROPAGATION_FAILED.
    message : str
        One line saying what happened.
    psi : float
        Elevation [rad].
    w : float
        (omega / omega_tilde)^2 [-].
    growth : float
        Measured growth rate [units of omega_tilde].
    growth_paper : float
        Linear rate with the paper's coefficients [units of omega_tilde].
    growth_corrected : float
        Linear rate with the corrected coefficients [units of omega_tilde].
    t : numpy.ndarray
        Sample times [units of 1/omega_tilde].
    deviation : numpy.ndarray
        Distance from the nominal orbit in the meridian plane [units of r0].
    hz_drift : float
        max |h_z(t) - h_z(0)| / h_scale over the samples (see :func:`hz_drift`) [-].
    """

    success: bool
    status: GrowthStatus
    message: str
    psi: float
    w: float
    growth: float
    growth_paper: float
    growth_corrected: float
    t: np.ndarray
    deviation: np.ndarray
    hz_drift: float = math.nan


def hz_drift(y: np.ndarray) -> float:
    """Largest change of the axial angular momentum h_z = x v_y - y v_x = rho^2 dphi/dt along samples.

    A thrust in the meridian plane (the plane of the Sun line and the orbit axis) has no component
    along phi_hat, so its torque about the axis vanishes and h_z is an integral of the motion
    (docs/design.md, "The Eq. (24) question").

    Parameters
    ----------
    y : array_like, shape (m, 6)
        Canonical states (x, y, z, v_x, v_y, v_z), mu = 1, r0 = 1.

    Returns
    -------
    float
        max |h_z(t) - h_z(0)| relative to |h_z(0)|, or to the circular-orbit value sqrt(mu r0) = 1
        where h_z(0) = 0 (a heliostationary start); NaN for no samples or a wrong shape.
    """
    y = np.asarray(y, dtype=float)
    if y.ndim != 2 or y.shape[1] != 6 or len(y) == 0:
        return math.nan
    hz = y[:, 0] * y[:, 4] - y[:, 1] * y[:, 3]
    scale = abs(hz[0]) if hz[0] != 0.0 else 1.0
    return float(np.max(np.abs(hz - hz[0])) / scale)


def _meridian_rhs(t: Any, y: Any, p: Any, ops: Any) -> list[Any]:
    """3-D heliocentric motion, canonical units (mu = 1, r0 = 1), thrust K/r at elevation psi + alpha
    in the meridian plane (p = [K, cos alpha, sin alpha])."""
    x, yy, z, vx, vy, vz = y
    K, ca, sa = p[0], p[1], p[2]
    rho = ops.sqrt(x * x + yy * yy)
    r = ops.sqrt(rho * rho + z * z)
    r3 = r * r * r
    # unit thrust direction: cos(psi+alpha) rho_hat + sin(psi+alpha) k_hat, psi = atan2(z, rho)
    c_t = (rho * ca - z * sa) / r
    s_t = (z * ca + rho * sa) / r
    A = K / r
    return [vx, vy, vz,
            -x / r3 + A * c_t * x / rho,
            -yy / r3 + A * c_t * yy / rho,
            -z / r3 + A * s_t]


def nonlinear_growth(psi: float, w: float, perturbation: float = 1e-7, duration: float | None = None,
                     rtol: float = 1e-12) -> NonlinearGrowth:
    """Propagate the perturbed nominal orbit (psi, w) and measure the growth rate.

    Canonical units: mu = 1, r0 = 1 (the thrust law 1/r makes the result independent of r0).
    The sail keeps the nominal cone angle relative to the current Sun line, with the thrust in the
    meridian plane, and the nominal K = f. The initial state is the nominal orbit displaced by
    ``perturbation`` along rho and z, at the nominal h_z; the rate is the slope of the log of the
    running-maximum envelope of the deviation. The result carries ``hz_drift``
    (:func:`hz_drift` of the output samples): the thrust lies in the meridian plane, so h_z is
    kept to the integration tolerance.

    Parameters
    ----------
    psi : float
        Elevation [rad], in [0, pi/2).
    w : float
        (omega / omega_tilde)^2 [-], in [0, 1000].
    perturbation : float
        Initial displacement along rho and z [units of r0], in (0, 1e-3].
    duration : float, optional
        Propagated time [units of 1/omega_tilde]; default from the linear rates, in [60, 400].
    rtol : float
        Relative tolerance of the integrator.

    Returns
    -------
    NonlinearGrowth
        The measured and linear rates (``success`` False for an infeasible orbit or a failed run).

    Raises
    ------
    InputError
        A value outside its range.
    """
    from ..core.propagate import OdeSystem, shared_propagator

    psi = float(check_range("psi", psi, 0.0, HALF_PI, hi_open=True, unit="rad"))
    w = float(check_range("w", w, 0.0, 1e3))
    check_range("perturbation", perturbation, 0.0, 1e-3, lo_open=True)
    alpha, f, radial = (float(v) for v in k.required_thrust(np.asarray(psi), np.asarray(w)))
    g_paper, g_corr = linear_growth(psi, w, "paper"), linear_growth(psi, w, "corrected")
    linear = dict(psi=psi, w=w, growth_paper=g_paper, growth_corrected=g_corr)
    if radial < -RADIAL_TOL:
        return NonlinearGrowth(success=False, status=GrowthStatus.INFEASIBLE,
                               message="infeasible orbit (thrust towards the Sun)", growth=math.nan,
                               t=np.zeros(0), deviation=np.zeros(0), **linear)
    rho0, z0, om = math.cos(psi), math.sin(psi), math.sqrt(w)
    g_est = max(g_paper, g_corr, 0.05)
    T = duration if duration is not None else min(max(25.0 / g_est, 60.0), 400.0)
    prop = shared_propagator(OdeSystem("dnko_meridian", ("x", "y", "z", "vx", "vy", "vz"),
                                       ("K", "cos_alpha", "sin_alpha"), _meridian_rhs), rtol=rtol)
    d0 = perturbation
    # keep h_z = rho^2 phi_dot at its nominal value: a change of h_z would shift the equilibrium
    # (the constant q of DNKO Eq. 26) and bias the measured rate near the stability boundary
    y0 = [rho0 + d0, 0.0, z0 + d0, 0.0, om * rho0**2 / (rho0 + d0), 0.0]
    t = np.linspace(0.0, T, 4001)
    res = prop.propagate(y0, 0.0, T, [f, math.cos(alpha), math.sin(alpha)], t_eval=t)
    if not res.success:
        return NonlinearGrowth(success=False, status=GrowthStatus.PROPAGATION_FAILED,
                               message=f"propagation failed: {res.message}", growth=math.nan, t=res.t,
                               deviation=np.zeros(0), **linear)
    rho = np.hypot(res.y[:, 0], res.y[:, 1])
    dev = np.hypot(rho - rho0, res.y[:, 2] - z0)
    growth = _fit_growth(res.t, dev, d0)
    return NonlinearGrowth(success=True, status=GrowthStatus.OK, message="ok", growth=growth, t=res.t, deviation=dev,
                           hz_drift=hz_drift(res.y), **linear)


def _fit_growth(t: np.ndarray, dev: np.ndarray, d0: float) -> float:
    """Growth rate from the running-maximum envelope of ``dev``: the slope of its logarithm from
    where it passes 30 d0 (the growing mode then dominates the initial mixture of modes) to where
    it reaches 1e-3 (before nonlinear terms matter). An envelope that never passes 30 d0 is
    taken as bounded: rate 0."""
    env = np.maximum.accumulate(np.maximum(dev, 1e-300))
    start = int(np.searchsorted(env, 30.0 * d0))
    stop = int(np.searchsorted(env, 1e-3))
    if start >= len(t) - 1:
        return 0.0
    stop = max(min(stop, len(t)), start + 2)
    slope = np.polyfit(t[start:stop], np.log(env[start:stop]), 1)[0]
    return float(max(slope, 0.0))


@dataclass(frozen=True)
class GrowthComparison:
    """Measured (nonlinear) against linear growth rates at sample points of the map.

    Parameters
    ----------
    psi : numpy.ndarray
        Elevations [rad].
    w : numpy.ndarray
        (omega / omega_tilde)^2 [-].
    measured : numpy.ndarray
        Measured growth rates [units of omega_tilde].
    paper : numpy.ndarray
        Linear rates, paper's coefficients [units of omega_tilde].
    corrected : numpy.ndarray
        Linear rates, corrected coefficients [units of omega_tilde].
    success : numpy.ndarray
        Per point, whether the propagation succeeded.
    hz_drift : numpy.ndarray
        Per point, :func:`hz_drift` of its propagation (NaN where infeasible) [-].
    """

    psi: np.ndarray
    w: np.ndarray
    measured: np.ndarray
    paper: np.ndarray
    corrected: np.ndarray
    success: np.ndarray
    hz_drift: np.ndarray


def growth_point(psi: float, w: float) -> Any:
    """Sweep point function: nonlinear and linear growth rates at one (psi, w).

    Parameters
    ----------
    psi : float
        Elevation [rad].
    w : float
        (omega / omega_tilde)^2 [-].

    Returns
    -------
    esail.sweep.PointResult
        ``growth``, ``growth_paper``, ``growth_corrected`` and ``hz_drift``, with the outcome.
    """
    g = nonlinear_growth(psi, w)
    from ..sweep import PointResult

    return PointResult({"growth": g.growth, "growth_paper": g.growth_paper, "growth_corrected": g.growth_corrected,
                        "hz_drift": g.hz_drift},
                       success=g.success, status=g.status, message=g.message)


def growth_comparison(psi: Any, w: Any, *, workers: int | None = 1, progress: bool = False,
                      out: Any = None) -> GrowthComparison:
    """Nonlinear growth on the grid ``psi`` x ``w`` through the sweep layer (serial by default).

    Parameters
    ----------
    psi : array_like
        Elevations [rad].
    w : array_like
        Values of (omega / omega_tilde)^2 [-].
    workers : int or None
        Worker processes (1: in this process; None: one per core).
    progress : bool
        Show a progress bar.
    out : path-like, optional
        Directory for the sweep's table and parts.

    Returns
    -------
    GrowthComparison
        The rates at every grid point.
    """
    from ..sweep import grid, run_sweep

    res = run_sweep(growth_point, grid(psi=np.asarray(psi, dtype=float), w=np.asarray(w, dtype=float)),
                    workers=workers, progress=progress, out=out)
    t = res.table
    return GrowthComparison(t["psi"].to_numpy(), t["w"].to_numpy(), t["growth"].to_numpy(),
                            t["growth_paper"].to_numpy(), t["growth_corrected"].to_numpy(),
                            t["success"].to_numpy(bool), t["hz_drift"].to_numpy(dtype=float))
