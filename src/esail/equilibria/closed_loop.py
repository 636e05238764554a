"""Nonlinear closed-loop propagation near an L1-type AEP: constant wind (circular or elliptic
problem) and a random solar wind with leg-wise voltage (AEP Secs. III-B and IV).

* :func:`simulate` -- P or PD feedback from an insertion error (Eq. 28), circular problem (Figs. 4
  and 6) or the elliptic problem in the pulsating frame (Sec. IV-B, last paragraph).
* :func:`simulate_random_wind` -- one run under a given sequence of leg pressures (Eqs. 24-27).

Both integrate through :mod:`esail.core.propagate` (heyoka, rtol 1e-12 by default) and sample the
solution on a time grid taken from the integrator's continuous (Taylor) output. Extrema and time
means are taken from the continuous solution, not from the samples or the steps alone: between
two samples the squared distance (and the squared lightness-number change) is the cubic Hermite
interpolant of its values and exact time derivatives (from the state and the right-hand side),
whose maximum is found in closed form (error ~ h^4 |f''''| / 384: below 1 m for daily samples;
tested against a Brent search on dense output); the time mean of the distance integrates the square
root of that interpolant by Gauss-Legendre. Leg edges are always sample times, so each
interpolation interval lies inside one leg.

A run that leaves the neighbourhood of the AEP (distance > ``lost_distance``, default a quarter
of the Earth-AEP distance) stops there with ``status`` 1 and says when; an integrator failure is
``status`` 2. Neither raises.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from ..constants import AU, DAY, ECC_EARTH_MOON_BARYCENTRE, YEAR
from ..errors import InputError, check_finite, check_range
from . import dynamics as dyn
from .control import PAPER_PERTURBATION, Feedback, Perturbation, VoltageLaw
from .design import Aep

__all__ = ["ClosedLoopResult", "RandomWindResult", "simulate", "simulate_random_wind", "AnomalyScan", "anomaly_scan",
           "hermite_max", "hermite_integral", "hermite_sqrt_integral", "STATUS_OK", "STATUS_LOST", "STATUS_FAILED",
           "MERGE_CAP", "MAX_LEGS"]

STATUS_OK = 0
STATUS_LOST = 1       # the spacecraft left the neighbourhood: the controller lost the point
STATUS_FAILED = 2     # the integrator failed (message from the propagation layer)
MERGE_CAP = 1.25      # least "safe" shared cap of merged legs, over beta0 (see simulate_random_wind)
MAX_DURATION = 1000.0 * YEAR
MAX_LEGS = 1_000_000
LOST_DISTANCE_MAX = 10.0 * AU   # m; beyond 3 au from the AEP a run near 1 au never goes: "never lost"


# --- Hermite helpers --------------------------------------------------------------------------------
def hermite_max(t: np.ndarray, f: np.ndarray, fl: np.ndarray, fr: np.ndarray | None = None,
                fdl: np.ndarray | None = None, fdr: np.ndarray | None = None) -> tuple[float, float]:
    """Maximum of the piecewise cubic Hermite interpolant through samples (t, f, f').

    With only ``(t, f, fl)``, ``fl`` is the derivative at every sample; for quantities that jump
    at leg edges give per-interval end values: ``f`` and ``fl`` (n-1,) at the left ends,
    ``fr``, ``fdr`` at the right ends (``fdl`` is then the left derivative). Returns (maximum,
    time of the maximum)."""
    t = np.asarray(t, dtype=float)
    if fr is None:
        f0, f1, d0, d1 = f[:-1], f[1:], fl[:-1], fl[1:]
    else:
        f0, f1, d0, d1 = f, fr, fdl, fdr
    h = np.diff(t)
    if len(h) == 0:
        return float(f[0]), float(t[0])
    ends = np.maximum(f0, f1)
    i_end = int(np.argmax(ends))
    best_val = float(ends[i_end])
    best_t = float(t[i_end + 1] if f1[i_end] > f0[i_end] else t[i_end])
    # Hermite basis: p = f0 H00 + f1 H01 + h (d0 H10 + d1 H11), H00 + H01 = 1, |H10|, |H11| <= 4/27,
    # so only intervals with max(f0, f1) + 4/27 h (|d0| + |d1|) above the best end value can beat it
    bound = ends + (4.0 / 27.0) * h * (np.abs(d0) + np.abs(d1))
    cand = np.nonzero(bound > best_val)[0]
    cand = cand[np.argsort(-bound[cand])]
    for k in cand.tolist():      # best bound first, plain floats (a handful of intervals)
        if bound[k] <= best_val:
            break
        y0, y1, hk = float(f0[k]), float(f1[k]), float(h[k])
        m0, m1 = hk * float(d0[k]), hk * float(d1[k])
        # p(s) = a s^3 + b s^2 + c s + y0 on s in [0, 1]; its stationary points solve 3 a s^2 + 2 b s + c = 0
        a = 2.0 * (y0 - y1) + m0 + m1
        b = 3.0 * (y1 - y0) - 2.0 * m0 - m1
        c = m0
        if abs(a) > 1e-14 * (abs(b) + abs(c)):
            disc = 4.0 * b * b - 12.0 * a * c
            roots = () if disc < 0 else ((-2.0 * b + math.sqrt(disc)) / (6.0 * a), (-2.0 * b - math.sqrt(disc)) / (6.0 * a))
        else:
            roots = (-c / (2.0 * b),) if b != 0 else ()
        for r in roots:
            if 0.0 < r < 1.0:
                val = ((a * r + b) * r + c) * r + y0
                if val > best_val:
                    best_val, best_t = val, float(t[k]) + r * hk
    return float(best_val), float(best_t)


def hermite_integral(t: np.ndarray, f: np.ndarray, fd: np.ndarray) -> float:
    """Integral of the piecewise cubic Hermite interpolant: sum h (f0 + f1)/2 + h^2 (f0' - f1')/12."""
    h = np.diff(t)
    return float(np.sum(0.5 * h * (f[:-1] + f[1:]) + h * h * (fd[:-1] - fd[1:]) / 12.0))


_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)
_GL_S = 0.5 * (_GL_X + 1.0)          # nodes on [0, 1]
_GL_B = np.array([2 * _GL_S**3 - 3 * _GL_S**2 + 1, _GL_S**3 - 2 * _GL_S**2 + _GL_S,   # Hermite basis at the nodes
                  -2 * _GL_S**3 + 3 * _GL_S**2, _GL_S**3 - _GL_S**2])


def hermite_sqrt_integral(t: np.ndarray, f2: np.ndarray, fd2: np.ndarray) -> float:
    """Integral of sqrt(H) where H is the piecewise cubic Hermite interpolant of a squared quantity
    (f2 = f^2, fd2 its derivative), by 8-point Gauss-Legendre on each interval. Interpolating the
    square keeps a close pass (f ~ sqrt(d^2 + v^2 t^2), a cusp in f) smooth."""
    h = np.diff(t)
    H = (np.outer(f2[:-1], _GL_B[0]) + np.outer(h * fd2[:-1], _GL_B[1]) + np.outer(f2[1:], _GL_B[2])
         + np.outer(h * fd2[1:], _GL_B[3]))
    return float(np.sum(0.5 * h * (np.sqrt(np.maximum(H, 0.0)) @ _GL_W)))


# --- results ------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class ClosedLoopResult:
    """One closed-loop run. Arrays are at the sample times ``t``; extrema from the continuous solution.

    ``offset`` [m] is the position relative to the AEP along the synodic axes (elliptic problem: the
    pulsating offset times r(f), i.e. a physical length); ``distance`` = |offset| [m]; ``beta`` the
    lightness number applied, ``beta_nominal`` its nominal (feedforward) value; ``max_beta_variation``
    = max |beta - beta0| / beta0 with beta0 of Eq. (12), including any feedforward part.
    ``jacobi_drift`` = max |C(t) - C(0)| / |C(0)| over the samples (:func:`~esail.equilibria.dynamics.jacobi_drift`)
    where the Jacobi constant is an integral: the circular problem without feedback (k1 = k2 = 0,
    constant beta0); NaN otherwise (the feedback does work on the sail; the elliptic problem has
    no such integral).
    """

    success: bool
    status: int
    message: str
    aep: Aep
    feedback: Feedback
    model: str                   # "circular" or "elliptic"
    eccentricity: float
    f0: float                    # rad, true anomaly of the Earth+Moon at t = 0 (elliptic problem)
    feedforward: bool            # elliptic problem: nominal beta0 / r(f) (the pulsating AEP) added
    spatial: bool
    duration: float              # s, requested
    t: np.ndarray = field(repr=False)             # s
    offset: np.ndarray = field(repr=False)        # m, (m, 3)
    distance: np.ndarray = field(repr=False)      # m
    beta: np.ndarray = field(repr=False)          # -
    beta_nominal: np.ndarray = field(repr=False)  # -
    max_distance: float          # m
    t_max_distance: float        # s
    mean_distance: float         # m, time mean over [0, t_end]
    max_beta_variation: float    # -
    t_end: float                 # s, end of the run (duration, or where it stopped)
    t_lost: float                # s, when the run left the neighbourhood (nan if it did not)
    lost_distance: float         # m, radius of the neighbourhood
    n_steps: int
    s_nd: np.ndarray = field(repr=False)          # independent variable at the samples (canonical time or f)
    y_nd: np.ndarray = field(repr=False)          # canonical states (m, n_state)
    jacobi_drift: float = math.nan                # -, see the class docstring

    def last_time_above(self, d: float) -> float:
        """The last sample time [s] at which the distance exceeds ``d`` [m], refined linearly to the
        crossing (nan if never above, 0 if above only at the start)."""
        d = float(check_range("d", d, 0.0, lo_open=True, unit="m"))
        above = np.nonzero(self.distance > d)[0]
        if not len(above):
            return math.nan
        i = int(above[-1])
        if i + 1 >= len(self.t):
            return float(self.t[i])
        d0, d1 = self.distance[i], self.distance[i + 1]
        return float(self.t[i] + (self.t[i + 1] - self.t[i]) * (d0 - d) / (d0 - d1))

    def distance_at(self, t: Any) -> Any:
        """Distance [m] at time(s) ``t`` [s], interpolated linearly between samples."""
        t = check_range("t", t, 0.0, self.t_end, unit="s")
        return np.interp(t, self.t, self.distance)


@dataclass(frozen=True, eq=False)
class RandomWindResult(ClosedLoopResult):
    """A run under leg-wise random pressures (Eqs. 24-27), with the voltage history.

    ``pressures`` [Pa] and ``leg_voltage`` [V] (the feedforward voltage of Eq. 26) per leg;
    ``voltage`` [V] at the samples is the total, V_opt beta / beta0 (feedback included);
    ``saturated`` marks the legs with V_opt > V_max. ``voltage_mean``, ``voltage_std`` and
    ``voltage_low`` are statistics of the leg voltages (each leg weighted by its length) over the
    legs flown; ``voltage_peak`` is the largest total voltage at the samples."""

    law: VoltageLaw = field(default_factory=VoltageLaw)
    leg: float = DAY                              # s
    pressures: np.ndarray = field(default=None, repr=False)
    leg_voltage: np.ndarray = field(default=None, repr=False)
    saturated: np.ndarray = field(default=None, repr=False)
    voltage: np.ndarray = field(default=None, repr=False)
    saturated_fraction: float = 0.0
    voltage_mean: float = math.nan               # V, mean leg voltage
    voltage_std: float = math.nan                # V, standard deviation of the leg voltage
    voltage_peak: float = math.nan               # V, largest total voltage at the samples
    voltage_low: float = math.nan                # V, smallest leg voltage
    n_legs_integrated: int = 0                   # legs after merging equal parameter rows
    merged: bool = True


# --- checks ---------------------------------------------------------------------------------------
def _check_common(aep: Any, feedback: Any, duration: Any, sample_interval: Any, lost_distance: Any,
                  perturbation: Any, spatial: Any) -> tuple[float, float, float, bool]:
    if not isinstance(aep, Aep):
        raise InputError(f"aep = {aep!r}: must be an Aep (esail.equilibria.aep_at_distance or aep_for_acceleration)")
    if not isinstance(feedback, Feedback):
        raise InputError(f"feedback = {feedback!r}: must be a Feedback(k1, k2)")
    if not isinstance(perturbation, Perturbation):
        raise InputError(f"perturbation = {perturbation!r}: must be a Perturbation")
    duration = float(check_range("duration", duration, 0.0, MAX_DURATION, lo_open=True, unit="s"))
    if sample_interval is None:
        sample_interval = min(DAY, duration)
    sample_interval = float(check_range("sample_interval", sample_interval, 0.0, duration, lo_open=True, unit="s"))
    if duration / sample_interval > 2e7:
        raise InputError(f"sample_interval = {sample_interval!r} s: more than 2e7 samples over {duration:g} s")
    if lost_distance is None:
        lost_distance = 0.25 * aep.earth_distance
    lost_distance = float(check_range("lost_distance", lost_distance, 0.0, LOST_DISTANCE_MAX, lo_open=True, unit="m"))
    if spatial is None:
        spatial = perturbation.out_of_plane
    spatial = bool(spatial)
    if perturbation.out_of_plane and not spatial:
        raise InputError("spatial = False: the perturbation has out-of-plane components; use spatial=True")
    if perturbation.size >= lost_distance:
        raise InputError(f"perturbation of {perturbation.size:g} m: must be inside lost_distance = {lost_distance:g} m")
    return duration, sample_interval, lost_distance, spatial


def _initial_state(aep: Aep, perturbation: Perturbation, spatial: bool) -> np.ndarray:
    sc = _scales(aep.mass_ratio)
    dp = np.array(perturbation.position) / AU
    dv = np.array(perturbation.velocity) / sc.velocity
    pos = np.array([aep.x0 + dp[0], dp[1], dp[2]])
    if spatial:
        return np.concatenate([pos, dv])
    return np.array([pos[0], pos[1], dv[0], dv[1]])


def _grid(s_end: float, step: float, extra: np.ndarray | None = None) -> np.ndarray:
    n = int(math.floor(s_end / step + 1e-9))
    g = np.arange(n + 1) * step
    g = g[g < s_end * (1 - 1e-13)]
    g = np.append(g, s_end)
    if extra is not None and len(extra):
        g = np.union1d(g, extra)
    return g


def _outcome(res: Any, s_of: Any, lost_distance: float) -> tuple[int, str, float]:
    """(status, message, t_lost) from a PropagationResult."""
    if res.success and res.terminal_event == "lost":
        t_lost = float(s_of(res.t_final))
        return (STATUS_LOST, f"left the neighbourhood of the AEP (distance {lost_distance / 1e3:.6g} km) at "
                f"t = {t_lost / YEAR:.6g} years: the controller lost the point", t_lost)
    if not res.success:
        return STATUS_FAILED, f"integration failed: {res.message}", math.nan
    return STATUS_OK, "", math.nan


def _samples(res: Any) -> tuple[np.ndarray, np.ndarray]:
    """Grid samples plus the final state when the run stopped between samples."""
    s, y = np.asarray(res.t, dtype=float), np.asarray(res.y, dtype=float)
    if len(s) == 0 or (res.t_final > s[-1] and np.all(np.isfinite(res.y_final))):
        s = np.append(s, res.t_final)
        y = np.vstack([y, res.y_final[None, :]]) if len(y) else res.y_final[None, :]
    return s, y


# --- constant wind ----------------------------------------------------------------------------------
def simulate(aep: Aep, feedback: Feedback = Feedback(), duration: float = 50.0 * YEAR, *,
             perturbation: Perturbation = PAPER_PERTURBATION, elliptic: bool = False,
             eccentricity: float = ECC_EARTH_MOON_BARYCENTRE, f0: float = 0.0, feedforward: bool = False,
             spatial: bool | None = None, sample_interval: float | None = None, lost_distance: float | None = None,
             rtol: float = 1e-12, backend: str = "heyoka") -> ClosedLoopResult:
    """Closed-loop run from the AEP plus ``perturbation`` (AEP Sec. IV-A/B; Figs. 4 and 6).

    ``elliptic``: the pulsating-frame elliptic problem with ``eccentricity`` of the Earth+Moon orbit,
    starting at true anomaly ``f0`` [rad]; ``feedforward`` adds the nominal beta0 / r(f) that makes
    the pulsating AEP an exact equilibrium (default off: the feedback alone, as the paper's numbers
    imply; docs/equilibria.md). The insertion error is applied in canonical units as Eq. (28) does
    (pulsating coordinates and d/df in the elliptic case). ``spatial``: 3-D motion (default: when
    the perturbation has out-of-plane parts). Samples every ``sample_interval`` [s] (default one day,
    or the whole run if shorter).
    """
    duration, h, lost_distance, spatial = _check_common(aep, feedback, duration, sample_interval, lost_distance,
                                                        perturbation, spatial)
    ecc = float(check_range("eccentricity", eccentricity, 0.0, 0.9))
    f0 = float(check_finite("f0", f0))
    sc = _scales(aep.mass_ratio)
    y0 = _initial_state(aep, perturbation, spatial)
    prop = dyn.propagator(elliptic, spatial, rtol, backend)
    tau_end = duration / sc.time
    tau = _grid(tau_end, h / sc.time)
    if elliptic:
        M0 = float(dyn.true_to_mean_anomaly(f0, ecc))
        s_grid = dyn.mean_to_true_anomaly(M0 + tau, ecc)
        s_grid[0] = f0
        pars = np.array([aep.mass_ratio, aep.beta0, feedback.k1, feedback.k2, aep.x0, ecc, float(bool(feedforward)),
                         (lost_distance / AU) ** 2])
        res = prop.propagate(y0, f0, float(s_grid[-1]), pars, t_eval=s_grid)

        def t_of(s: Any) -> Any:
            return (dyn.true_to_mean_anomaly(s, ecc) - M0) * sc.time
    else:
        pars = np.array([aep.mass_ratio, aep.beta0, feedback.k1, feedback.k2, aep.x0, 1.0, dyn.NO_CAP,
                         dyn.NO_EVENT, (lost_distance / AU) ** 2])
        res = prop.propagate(y0, 0.0, tau_end, pars, t_eval=tau)

        def t_of(s: Any) -> Any:
            return np.asarray(s) * sc.time
    status, message, t_lost = _outcome(res, t_of, lost_distance)
    s, y = _samples(res)
    pars_rows = np.broadcast_to(pars, (len(s), len(pars)))
    post = _postprocess(aep, feedback, elliptic, spatial, ecc if elliptic else 0.0, s, y, pars_rows, t_of)
    uncontrolled = not elliptic and feedback.k1 == 0.0 and feedback.k2 == 0.0
    jd = dyn.jacobi_drift(y, aep.beta0, aep.mass_ratio) if uncontrolled else math.nan
    if status == STATUS_OK and uncontrolled:
        message = (f"uncontrolled for {duration / YEAR:.6g} years within {lost_distance / 1e3:.6g} km of the AEP: max "
                   f"distance {post['max_distance'] / 1e3:.6g} km, Jacobi constant kept to {jd:.1e}")
    elif status == STATUS_OK:
        message = (f"held the AEP for {duration / YEAR:.6g} years: max distance {post['max_distance'] / 1e3:.6g} km, "
                   f"max |delta beta|/beta0 {post['max_beta_variation']:.4%}")
    return ClosedLoopResult(
        success=status == STATUS_OK, status=status, message=message, aep=aep, feedback=feedback,
        model="elliptic" if elliptic else "circular", eccentricity=ecc if elliptic else 0.0, f0=f0 if elliptic else 0.0,
        feedforward=bool(feedforward) and elliptic, spatial=spatial, duration=duration, lost_distance=lost_distance,
        t_lost=t_lost, n_steps=res.n_steps, s_nd=s, y_nd=y, jacobi_drift=jd, **post)


@lru_cache(maxsize=8)
def _scales(mass_ratio: float) -> Any:
    return dyn.synodic_scales(mass_ratio)


def _postprocess(aep: Aep, feedback: Feedback, elliptic: bool, spatial: bool, ecc: float, s: np.ndarray,
                 y: np.ndarray, pars_rows: np.ndarray, t_of: Any, interval_pars: np.ndarray | None = None) -> dict:
    """Distances, beta and their extrema from the samples (see the module docstring).

    ``pars_rows`` (m, n_par): the parameters at each sample (for beta at the samples);
    ``interval_pars`` (m-1, n_par): those of the leg holding each interval (default: the samples');
    legs differ only in their feedforward factor and cap (columns 5 and 6)."""
    sc = _scales(aep.mass_ratio)
    n = y.shape[1]
    iv = 3 if spatial else 2
    nv = n // 2
    pos = y[:, :nv].copy()
    pos[:, 0] -= aep.x0
    vel = y[:, nv:]
    t = np.asarray(t_of(s), dtype=float)
    t[0] = 0.0
    if elliptic:
        r = dyn.pulsating_distance_factor(s, ecc)
        dr = (1 - ecc * ecc) * ecc * np.sin(s) / (1 + ecc * np.cos(s)) ** 2
        conv = (1 + ecc * np.cos(s)) ** 2 / (1 - ecc * ecc) ** 1.5 / sc.time   # df / dt [1/s]
        d2_nd = np.sum(pos * pos, axis=1)
        dot = np.sum(pos * vel, axis=1)
        D2 = (r * r * d2_nd) * AU**2
        dD2 = (2 * r * dr * d2_nd + 2 * r * r * dot) * AU**2 * conv
        offset_nd = pos * r[:, None]
    else:
        conv = np.full(len(s), 1.0 / sc.time)
        D2 = np.einsum("ij,ij->i", pos, pos) * AU**2                           # m^2
        dD2 = np.einsum("ij,ij->i", pos, vel) * (2 * AU**2 / sc.time)          # m^2 / s
        offset_nd = pos
    offset = np.zeros((len(s), 3))
    offset[:, :nv] = offset_nd * AU
    distance = np.sqrt(D2)
    need_acc = bool(np.any(pars_rows[:, 3] != 0) or (interval_pars is not None and np.any(interval_pars[:, 3] != 0)))

    def beta_of(idx: Any, p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(beta, beta_nominal, d beta / d t) at the samples ``idx`` (indices or a slice) with
        parameter rows ``p``."""
        yv, sv = y[idx], s[idx]
        b0 = p[:, 1]
        if elliptic:
            rr = dyn.pulsating_distance_factor(sv, p[:, 5])
            bnom = b0 * (1 + p[:, 6] * (1 / rr - 1))
            dbnom = b0 * p[:, 6] * (-p[:, 5] * np.sin(sv)) / (1 - p[:, 5] ** 2)
            cap = dyn.NO_CAP * b0
        else:
            bnom = b0 * p[:, 5]
            dbnom = 0.0
            cap = b0 * p[:, 6]
        bcmd = bnom - p[:, 2] * (yv[:, 0] - p[:, 4]) - p[:, 3] * yv[:, iv]
        dcmd = dbnom - p[:, 2] * yv[:, nv]
        if need_acc:
            acc = dyn.evaluate_rhs(elliptic, spatial, sv, yv, p)
            dcmd = dcmd - p[:, 3] * acc[:, iv]
        beta = np.clip(bcmd, 0.0, cap)
        dbeta = np.where((bcmd > 0) & (bcmd < cap), dcmd, 0.0) * conv[idx]
        return beta, bnom, dbeta

    beta, bnom, dbeta = beta_of(slice(None), pars_rows)
    b_ref = aep.beta0
    g, gd = (beta - b_ref) ** 2, 2 * (beta - b_ref) * dbeta
    if len(s) >= 2:
        dmax2, t_dmax = hermite_max(t, D2, dD2)
        if interval_pars is None:
            gmax, _ = hermite_max(t, g, gd)
        else:   # the ends of an interval take the parameters of the leg holding it
            g_l, gd_l, g_r, gd_r = g[:-1].copy(), gd[:-1].copy(), g[1:].copy(), gd[1:].copy()
            for side, rows, gg, ggd in (("l", pars_rows[:-1], g_l, gd_l), ("r", pars_rows[1:], g_r, gd_r)):
                k = np.nonzero((interval_pars[:, 5] != rows[:, 5]) | (interval_pars[:, 6] != rows[:, 6]))[0]
                if len(k):
                    bb, _, db = beta_of(k if side == "l" else k + 1, interval_pars[k])
                    gg[k], ggd[k] = (bb - b_ref) ** 2, 2 * (bb - b_ref) * db
            gmax, _ = hermite_max(t, g_l, gd_l, g_r, gd_l, gd_r)
        mean_d = hermite_sqrt_integral(t, D2, dD2) / (t[-1] - t[0]) if t[-1] > t[0] else float(distance[0])
    else:
        gmax, dmax2, t_dmax, mean_d = float(g[0]), float(D2[0]), 0.0, float(distance[0])
    return dict(t=t, offset=offset, distance=distance, beta=beta, beta_nominal=bnom,
                max_distance=math.sqrt(max(dmax2, 0.0)), t_max_distance=t_dmax, mean_distance=mean_d,
                max_beta_variation=math.sqrt(max(gmax, 0.0)) / b_ref, t_end=float(t[-1]))


# --- random wind ---------------------------------------------------------------------------------
def simulate_random_wind(aep: Aep, feedback: Feedback, law: VoltageLaw, pressures: Any, leg: float = DAY, *,
                         perturbation: Perturbation = PAPER_PERTURBATION, spatial: bool | None = None,
                         sample_interval: float | None = None, lost_distance: float | None = None, merge_legs: bool = True,
                         rtol: float = 1e-12, backend: str = "heyoka") -> RandomWindResult:
    """One run of the circular problem with the pressure ``pressures[k]`` [Pa] on leg k of length
    ``leg`` [s] (the run lasts len(pressures) legs), the voltage law ``law`` and the feedback.

    On each leg beta_cmd = beta0 q_k - K x with q_k = 1 (``cap="total"``) or min(1, V_max/V_opt)
    (``cap="feedforward"``), and beta = min(beta_cmd, beta0 s_k) with s_k = V_max/V_opt for the
    total cap. Consecutive legs with equal parameters are integrated as one (``merge_legs``; exact:
    the equations are the same); for the total cap, legs with s_k > 1.25 share the cap 1.25 beta0,
    and a terminal event watches beta_cmd reaching it -- should it, the run is repeated leg by leg.
    """
    if not isinstance(law, VoltageLaw):
        raise InputError(f"law = {law!r}: must be a VoltageLaw")
    p = np.atleast_1d(np.asarray(check_finite("pressures", pressures), dtype=float))
    if p.ndim != 1 or p.size < 1:
        raise InputError(f"pressures has shape {p.shape}: give one pressure per leg (1-D, at least one)")
    if np.any(p <= 0):
        raise InputError(f"pressures = {float(p[p <= 0][0])!r} Pa: every pressure must be > 0")
    if p.size > MAX_LEGS:
        raise InputError(f"pressures: {p.size} legs; at most {MAX_LEGS:g} in one run")
    leg = float(check_range("leg", leg, 0.0, MAX_DURATION / p.size, lo_open=True, unit="s"))
    duration = leg * p.size
    duration, h, lost_distance, spatial = _check_common(aep, feedback, duration, sample_interval, lost_distance,
                                                        perturbation, spatial)
    sc = _scales(aep.mass_ratio)
    y0 = _initial_state(aep, perturbation, spatial)
    prop = dyn.propagator(False, spatial, rtol, backend)
    v_opt = law.V0 * np.sqrt(law.p_mean / p)          # Eq. (24); p checked above
    ratio = law.V_max / v_opt
    n = p.size
    if law.cap == "feedforward":
        q, s_cap = np.minimum(1.0, ratio), np.full(n, dyn.NO_CAP)
    else:
        q, s_cap = np.ones(n), ratio
    base = [aep.mass_ratio, aep.beta0, feedback.k1, feedback.k2, aep.x0]
    r_lost2 = (lost_distance / AU) ** 2
    edges = np.arange(n + 1) * (leg / sc.time)

    def run(shared: float | None):
        """Integrate with legs sharing the cap ``shared`` (over beta0) where theirs is above it (None:
        every leg its own parameters), consecutive equal legs merged."""
        sc_ = s_cap if shared is None or law.cap != "total" else np.minimum(s_cap, shared)
        se = dyn.NO_EVENT if shared is None or law.cap != "total" else shared
        keep = np.ones(n, dtype=bool)
        if shared is not None:
            keep[1:] = (q[1:] != q[:-1]) | (sc_[1:] != sc_[:-1])
        idx = np.nonzero(keep)[0]
        m = len(idx)
        rows = np.empty((m, len(dyn.CIRCULAR_PARS)))
        rows[:, :5] = base
        rows[:, 5], rows[:, 6], rows[:, 7], rows[:, 8] = q[idx], sc_[idx], se, r_lost2
        m_edges = np.append(edges[idx], edges[-1])
        grid = _grid(edges[-1], h / sc.time, m_edges)
        return prop.propagate_legs(y0, m_edges, rows, t_eval=grid), m

    # Shared caps, tried in turn: 1.1 beta0 (the guard event fires only if the feedback asks for
    # +10 %), then a cap the proportional term cannot reach before the "lost" event ends the run;
    # a guard event in the last level means the run is done leg by leg.
    safe = max(MERGE_CAP, 1.0 + 1.01 * feedback.k1 * (lost_distance / AU) / aep.beta0 + 0.01)
    levels: list[float | None] = ([1.1, safe] if law.cap == "total" else [dyn.NO_CAP]) if merge_legs else []
    iv = 3 if spatial else 2
    b_start = (aep.beta0 - feedback.k1 * (y0[0] - aep.x0) - feedback.k2 * y0[iv]) / aep.beta0
    levels = [lv for lv in levels if b_start < 0.99 * lv] + [None]
    for shared in levels:
        res, n_int = run(shared)
        if not (res.success and res.terminal_event == "merge"):
            break
    if res.success and res.terminal_event == "merge":   # cannot happen: no guard without shared caps
        raise AssertionError("merge event in a leg-by-leg run")
    merged = n_int < n

    def t_of(s: Any) -> Any:
        return np.asarray(s) * sc.time

    status, message, t_lost = _outcome(res, t_of, lost_distance)
    s, y = _samples(res)
    leg_of = np.clip(np.searchsorted(edges, s, side="right") - 1, 0, n - 1)
    # a sample on a leg edge belongs to the leg before it (as in propagate_legs)
    on_edge = (np.abs(s - edges[leg_of]) <= 1e-12 * max(1.0, edges[-1])) & (leg_of > 0)
    leg_of = np.where(on_edge, leg_of - 1, leg_of)
    mid_leg = np.clip(np.searchsorted(edges, 0.5 * (s[:-1] + s[1:]), side="right") - 1, 0, n - 1)

    def true_rows(idx: np.ndarray) -> np.ndarray:
        r = np.empty((len(idx), len(dyn.CIRCULAR_PARS)))
        r[:, :5] = base
        r[:, 5], r[:, 6], r[:, 7], r[:, 8] = q[idx], s_cap[idx], dyn.NO_EVENT, r_lost2
        return r

    post = _postprocess(aep, feedback, False, spatial, 0.0, s, y, true_rows(leg_of), t_of,
                        interval_pars=true_rows(mid_leg))
    voltage = v_opt[leg_of] * post["beta"] / aep.beta0
    saturated = v_opt > law.V_max
    n_done = int(min(n, math.ceil(post["t_end"] / leg - 1e-9))) if status != STATUS_OK else n
    n_done = max(n_done, 1)
    sat_frac = float(saturated[:n_done].mean())
    v_leg = np.minimum(v_opt, law.V_max)[:n_done]
    if status == STATUS_OK:
        message = (f"held the AEP for {duration / YEAR:.6g} years under a random wind: max distance "
                   f"{post['max_distance'] / 1e3:.6g} km, {sat_frac:.3%} of legs saturated")
    return RandomWindResult(
        success=status == STATUS_OK, status=status, message=message, aep=aep, feedback=feedback, model="circular",
        eccentricity=0.0, f0=0.0, feedforward=False, spatial=spatial, duration=duration,
        lost_distance=lost_distance, t_lost=t_lost, n_steps=res.n_steps, s_nd=s, y_nd=y, **post,
        law=law, leg=leg, pressures=p, leg_voltage=np.minimum(v_opt, law.V_max), saturated=saturated,
        voltage=voltage, saturated_fraction=sat_frac, voltage_mean=float(v_leg.mean()), voltage_std=float(v_leg.std()),
        voltage_peak=float(voltage.max()), voltage_low=float(v_leg.min()), n_legs_integrated=n_int, merged=merged)


# --- the elliptic problem's unknown start -----------------------------------------------------------
@dataclass(frozen=True)
class AnomalyScan:
    """Elliptic-problem runs against the initial true anomaly f0 (not given by the paper)."""

    f0: np.ndarray                    # rad, (n_f0,)
    labels: tuple[str, ...]           # one per feedback
    max_distance: np.ndarray          # m, (n_feedback, n_f0)
    max_beta_variation: np.ndarray    # -, (n_feedback, n_f0)
    feedforward: bool
    eccentricity: float


def anomaly_scan(aep: Aep, feedbacks: Any, f0: Any, duration: float = 50.0 * YEAR, *, feedforward: bool = False,
                 eccentricity: float = ECC_EARTH_MOON_BARYCENTRE, sample_interval: float | None = None) -> AnomalyScan:
    """:func:`simulate` (elliptic) for each feedback and each initial true anomaly ``f0`` [rad]."""
    f0 = np.atleast_1d(np.asarray(check_finite("f0", f0), dtype=float))
    fbs = list(feedbacks)
    if not fbs:
        raise InputError("feedbacks = []: give at least one Feedback")
    dmax = np.full((len(fbs), len(f0)), math.nan)
    bmax = np.full_like(dmax, math.nan)
    for i, fb in enumerate(fbs):
        for j, f in enumerate(f0):
            r = simulate(aep, fb, duration, elliptic=True, eccentricity=eccentricity, f0=float(f),
                         feedforward=feedforward, sample_interval=sample_interval)
            if r.success:
                dmax[i, j], bmax[i, j] = r.max_distance, r.max_beta_variation
    labels = tuple(f"{fb.kind} (k1 = {fb.k1:g}, k2 = {fb.k2:g})" for fb in fbs)
    return AnomalyScan(f0, labels, dmax, bmax, bool(feedforward), float(eccentricity))
