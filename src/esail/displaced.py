"""Circular heliocentric displaced non-Keplerian orbits: design, feasibility and stability.

Niccolai, Quarta & Mengali (2018), "Electric sail-based displaced orbits with a refined thrust
model" (DNKO). An orbit is given by its Sun distance ``r`` [m], elevation ``psi`` [rad] (the angle
between the Sun line and the orbit plane, DNKO Eq. 6) and angular rate ``omega`` [rad/s] or period.

* :func:`design_orbit` -- the cone angle (Eq. 9), both pitch angles, gamma and the required a_c
  (Eqs. 10-12) per pitch branch; infeasible requests are results with the reason.
* Families: :func:`type2_orbit` (Eq. 13), :func:`ecliptic_radius` (Eq. 14),
  :func:`heliostationary_distance` (Eq. 15).
* :func:`stability_map` -- the a_ij, b, c, stability and feasibility over (psi, w) (Figs. 7-8), with
  the paper's coefficients and corrected ones (see :mod:`esail.core.displaced`).
* :func:`nonlinear_growth` -- full 3-D propagation from a perturbed nominal orbit, for comparison
  with the linear growth rates.

``w = (omega / omega_tilde)^2`` with omega_tilde = sqrt(mu / r^3) throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .constants import AU, GM_SUN, MM_S2
from .core import displaced as k
from .errors import InputError, check_range
from .thrust import ThrustModel, get_model

__all__ = [
    "PitchBranch", "DisplacedOrbit", "design_orbit", "type2_orbit", "ecliptic_radius",
    "heliostationary_distance", "StabilityMap", "stability_map", "NonlinearGrowth", "nonlinear_growth",
    "branches_of", "default_model", "original_model", "critical_elevation", "linear_growth",
    "characteristic_roots", "hz_drift",
]

HALF_PI = 0.5 * math.pi
STATUS_FEASIBLE = 0
STATUS_SUNWARD = 1          # 1 - w cos^2 psi <= 0: the thrust would need a component towards the Sun
STATUS_CONE = 2             # the cone angle exceeds the model's maximum
# 1 - w cos^2 psi = 0 exactly is the Keplerian orbit (psi = 0, w = 1): no thrust needed, feasible
_RADIAL_TOL = 1e-15
W_MAX = 1.0e6               # largest (omega/omega_tilde)^2 accepted (a rate 1000 times the Keplerian one)
R_RANGE = (1.0e3, 1.0e6 * AU)  # m, accepted Sun distances


def default_model() -> ThrustModel:
    """The refined (Yamaguchi-Yamakawa) model used by DNKO (a_c is a placeholder here)."""
    return get_model("refined", a_c=1.0 * MM_S2)


def original_model() -> ThrustModel:
    """The model of the 2009 analysis: 1/r^(7/6), alpha = alpha_n/2 up to 35 deg (DNKO Sec. 1)."""
    return get_model("classical", a_c=1.0 * MM_S2, alpha_max=math.radians(35.0), exponent=7.0 / 6.0)


def branches_of(model: ThrustModel) -> int:
    """Number of pitch branches: 2 where the cone angle falls again after its maximum, else 1."""
    return 2 if float(model.cone_angle(HALF_PI)) < model.cone_angle_max - 1e-9 else 1


@dataclass(frozen=True)
class PitchBranch:
    branch: int          # 1: smaller pitch angle (larger gamma), 2: larger pitch angle
    alpha_n: float       # rad
    gamma: float         # -
    a_c: float           # m/s^2, required characteristic acceleration


@dataclass(frozen=True)
class DisplacedOrbit:
    """A designed circular displaced orbit (DNKO Sec. 2.1); ``success`` False when infeasible."""

    success: bool
    status: int
    message: str
    model: str
    r: float             # m
    psi: float           # rad
    omega: float         # rad/s
    w: float             # (omega/omega_tilde)^2
    alpha: float         # rad, required cone angle
    f: float             # |a| / (mu / r^2)
    branches: tuple[PitchBranch, ...] = ()

    @property
    def rho(self) -> float:
        """Radius of the displaced orbit [m] (DNKO Eq. 6)."""
        return self.r * math.cos(self.psi)

    @property
    def height(self) -> float:
        """Displacement above the ecliptic [m]."""
        return self.r * math.sin(self.psi)

    @property
    def period(self) -> float:
        """Orbital period [s] (infinite for a heliostationary point)."""
        return 2.0 * math.pi / self.omega if self.omega > 0 else math.inf

    def branch(self, n: int) -> PitchBranch:
        for b in self.branches:
            if b.branch == n:
                return b
        raise InputError(f"branch = {n!r}: this orbit has branches {[b.branch for b in self.branches] or 'none'}")


def _check_orbit(r: Any, psi: Any) -> tuple[float, float]:
    r = check_range("r", r, *R_RANGE, unit="m")
    psi = check_range("psi", psi, 0.0, HALF_PI, unit="rad")
    return float(r), float(psi)


def _omega(r: float, omega: Any, period: Any) -> float:
    if (omega is None) == (period is None):
        raise InputError("give exactly one of omega [rad/s] and period [s]")
    if period is not None:
        T = check_range("period", period, 0.0, lo_open=True, unit="s")
        return 2.0 * math.pi / float(T)
    return float(check_range("omega", omega, 0.0, unit="rad/s"))


def _check_branch(model: ThrustModel, branch: Any) -> int | None:
    if branch is None:
        return None
    nb = branches_of(model)
    if branch not in (1, 2) or branch > nb:
        raise InputError(f"branch = {branch!r}: the {model.name} model has pitch branch(es) "
                         f"{', '.join(str(i) for i in range(1, nb + 1))}")
    return int(branch)


def design_orbit(r: float, psi: float, *, omega: float | None = None, period: float | None = None,
                 model: ThrustModel | None = None, branch: int | None = None) -> DisplacedOrbit:
    """Design the circular displaced orbit (r [m], psi [rad], omega [rad/s] or period [s]).

    Returns the required cone angle and, for each pitch branch of ``model`` (default refined;
    ``branch`` to keep one), the pitch angle, gamma and required a_c (DNKO Eqs. 9-12, written
    without their singularities). An infeasible orbit is a result with ``success=False``:
    status 1 when the thrust would need a component towards the Sun (the paper's a_c < 0),
    status 2 when the cone angle exceeds the model's maximum.
    """
    r, psi = _check_orbit(r, psi)
    om = _omega(r, omega, period)
    model = default_model() if model is None else model
    branch = _check_branch(model, branch)
    w = om * om * r**3 / GM_SUN
    if not w <= W_MAX:
        raise InputError(f"omega = {om:g} rad/s: (omega/omega_tilde)^2 = {w:g} at r = {r:g} m exceeds {W_MAX:g} "
                         f"(a period of {2 * math.pi / om:g} s is far too short)")
    alpha, f, radial = (float(x) for x in k.required_thrust(np.asarray(psi), np.asarray(w)))
    common = dict(model=model.name, r=r, psi=psi, omega=om, w=w, alpha=alpha, f=f)
    if radial < -_RADIAL_TOL:
        return DisplacedOrbit(False, STATUS_SUNWARD,
                              f"infeasible: (omega/omega_tilde)^2 cos^2(psi) = {w * math.cos(psi) ** 2:.4g} >= 1, "
                              "the thrust would need a component towards the Sun (a_c < 0 in DNKO Eq. 10)", **common)
    a_max = model.cone_angle_max
    if alpha > a_max + 1e-12:
        return DisplacedOrbit(False, STATUS_CONE,
                              f"infeasible: the required cone angle {math.degrees(alpha):.3f} deg exceeds the "
                              f"{model.name} model's maximum {math.degrees(a_max):.3f} deg", **common)
    lo, hi = model.pitch_angles(min(alpha, a_max))
    pitches = [(1, lo)] + ([(2, hi)] if branches_of(model) == 2 else [])
    g_mu = GM_SUN / r**2 * f  # |a| [m/s^2]
    out = []
    for n, an in pitches:
        if branch is not None and n != branch:
            continue
        gam = float(model.gamma(an))
        a_c = g_mu * (r / AU) ** model.exponent / gam
        out.append(PitchBranch(n, float(an), gam, a_c))
    return DisplacedOrbit(True, STATUS_FEASIBLE, "feasible", branches=tuple(out), **common)


def type2_orbit(r: float, psi: float, model: ThrustModel | None = None) -> DisplacedOrbit:
    """Type II orbit: the period of a circular Keplerian orbit of radius r (DNKO Eq. 13, alpha = 90 deg - psi)."""
    r, _ = _check_orbit(r, psi)
    return design_orbit(r, psi, omega=math.sqrt(GM_SUN / r**3), model=model)


def _thrust_scale(a_c: float, model: ThrustModel, branch: int) -> float:
    """a_c gamma at alpha = 0 for the branch (gamma_max = 1 or gamma_min)."""
    a_c = float(check_range("a_c", a_c, 0.0, 1.0, lo_open=True, unit="m/s^2"))
    branch = _check_branch(model, branch)
    cache = model.__dict__.setdefault("_radial_gamma_cache", {})
    if branch not in cache:
        cache[branch] = float(model.gamma(model.pitch_angles(0.0)[branch - 1]))
    return a_c * cache[branch]


def ecliptic_radius(a_c: float, period: float, model: ThrustModel | None = None, branch: int = 1) -> float:
    """Radius [m] of the ecliptic circular orbit (psi = 0) of period ``period`` [s] for a_c [m/s^2].

    Solves mu/r^2 - omega^2 r = a_c gamma (r_E/r)^k (DNKO Eq. 14); the left side minus the right
    falls monotonically with r, so the root is unique. Branch 1: gamma = 1 (Sun-facing), branch 2:
    gamma = gamma_min (edge-on).
    """
    from scipy.optimize import brentq

    model = default_model() if model is None else model
    T = float(check_range("period", period, 1.0, 1e12, unit="s"))
    ag = _thrust_scale(a_c, model, branch)
    om2 = (2.0 * math.pi / T) ** 2
    kx = model.exponent

    def g(x: float) -> float:  # x = r / au, in units of mu/au^2
        return 1.0 / x**2 - om2 * AU**3 / GM_SUN * x - ag / (GM_SUN / AU**2) * x ** (-kx)

    hi = (GM_SUN / om2) ** (1 / 3) / AU  # the Keplerian radius: g(hi) = -thrust < 0
    if not R_RANGE[0] / AU < hi < R_RANGE[1] / AU:
        raise InputError(f"period = {T:g} s: its Keplerian radius {hi:g} au lies outside the accepted "
                         f"distances [{R_RANGE[0] / AU:g}, {R_RANGE[1] / AU:g}] au")
    if g(hi) >= 0.0:  # a thrust below the rounding of gravity - centrifugal there: the Keplerian radius
        return hi * AU
    lo = hi * 1e-6  # the 1/r^2 gravity term dominates there (exponent < 2): g(lo) > 0
    while g(lo) <= 0.0:
        lo *= 1e-3
    return brentq(g, lo, hi, xtol=1e-15 * hi, rtol=1e-14) * AU


def heliostationary_distance(a_c: float, model: ThrustModel | None = None, branch: int = 1) -> float:
    """Distance [m] of the heliostationary point over the Sun's pole (DNKO Eq. 15, general exponent)."""
    model = default_model() if model is None else model
    ag = _thrust_scale(a_c, model, branch)
    kx = model.exponent
    r = (GM_SUN / (ag * AU**kx)) ** (1.0 / (2.0 - kx))
    if not r <= R_RANGE[1]:
        raise InputError(f"a_c = {a_c:g} m/s^2: too small, the heliostationary point would lie beyond "
                         f"{R_RANGE[1] / AU:g} au")
    return r


# --- stability and feasibility maps -------------------------------------------------------
@dataclass(frozen=True)
class StabilityMap:
    """Stability and feasibility over a (psi, w) grid (arrays of shape (len(w), len(psi)))."""

    model: str
    psi: np.ndarray              # rad, 1-D
    w: np.ndarray                # (omega/omega_tilde)^2, 1-D
    alpha: np.ndarray            # rad, required cone angle
    status: np.ndarray           # 0 feasible, 1 thrust towards the Sun, 2 cone angle above maximum
    b: dict[str, np.ndarray] = field(default_factory=dict)        # by variant "paper", "corrected"
    c: dict[str, np.ndarray] = field(default_factory=dict)
    stable: dict[str, np.ndarray] = field(default_factory=dict)
    growth: dict[str, np.ndarray] = field(default_factory=dict)   # units of omega_tilde

    @property
    def feasible(self) -> np.ndarray:
        return self.status == STATUS_FEASIBLE

    def admissible(self, variant: str = "corrected") -> np.ndarray:
        """Feasible and linearly stable (DNKO Fig. 8)."""
        return self.feasible & self.stable[variant]

    def critical_elevation(self, variant: str = "corrected") -> float:
        """Largest psi [rad] of the grid with an admissible w (above it every orbit is unstable or infeasible)."""
        cols = np.any(self.admissible(variant), axis=0)
        return float(self.psi[cols].max()) if np.any(cols) else math.nan

    def admissible_w_range(self, variant: str = "corrected") -> tuple[np.ndarray, np.ndarray]:
        """For each psi, the smallest and largest admissible w (NaN where none): DNKO Fig. 8."""
        adm = self.admissible(variant)
        ww = np.where(adm, self.w[:, None], np.nan)
        with np.errstate(all="ignore"):
            lo = np.where(adm.any(axis=0), np.nanmin(np.where(adm, ww, np.inf), axis=0), np.nan)
            hi = np.where(adm.any(axis=0), np.nanmax(np.where(adm, ww, -np.inf), axis=0), np.nan)
        return lo, hi


def stability_map(psi: Any, w: Any, model: ThrustModel | None = None) -> StabilityMap:
    """Stability/feasibility map over the grid ``psi`` [rad] x ``w`` (DNKO Fig. 7), vectorized.

    Both the paper's coefficients (Eqs. 28-31) and the corrected ones are evaluated, in one
    compiled pass (:func:`esail.core.displaced.map_kernel`, numba). The cone angle is held at its
    nominal value (as the paper assumes), so stability does not depend on the pitch branch;
    feasibility uses the model's maximum cone angle.
    """
    model = default_model() if model is None else model
    psi = np.atleast_1d(np.asarray(check_range("psi", psi, 0.0, HALF_PI, unit="rad"), dtype=float))
    w = np.atleast_1d(np.asarray(check_range("w", w, 0.0, 1e6), dtype=float))
    nw, npsi = w.size, psi.size
    alpha = np.empty((nw, npsi))
    status = np.empty((nw, npsi), dtype=np.int8)
    b = np.empty((2, nw, npsi))
    c = np.empty((2, nw, npsi))
    stab = np.empty((2, nw, npsi), dtype=np.bool_)
    growth = np.empty((2, nw, npsi))
    k.map_kernel(psi, w, float(model.cone_angle_max), alpha, status, b, c, stab, growth)
    out = StabilityMap(model.name, psi, w, alpha, status)
    for v, variant in enumerate(("paper", "corrected")):
        out.b[variant], out.c[variant] = b[v], c[v]
        out.stable[variant], out.growth[variant] = stab[v], growth[v]
    return out


def critical_elevation(model: ThrustModel | None = None, variant: str = "corrected",
                       w_max: float = 3.0, levels: int = 4) -> tuple[float, float]:
    """Largest elevation [rad] with a feasible, linearly stable orbit, and the w where it occurs.

    The admissible region narrows to a point at its top (DNKO Fig. 8), so a fixed grid reads the
    tip too low; this zooms in ``levels`` times on a 401 x 401 grid around the best point found.
    """
    model = default_model() if model is None else model
    p_lo, p_hi, w_lo, w_hi = 0.0, HALF_PI, 0.0, float(w_max)
    best = (math.nan, math.nan)
    for _ in range(levels):
        psi = np.linspace(p_lo, p_hi, 401)
        w = np.linspace(w_lo, w_hi, 401)
        m = stability_map(psi, w, model)
        adm = m.admissible(variant)
        if not adm.any():
            break
        j = int(np.where(adm.any(axis=0))[0].max())
        i = int(np.where(adm[:, j])[0].mean().round())
        best = (float(psi[j]), float(w[i]))
        dp, dw = 4 * (psi[1] - psi[0]), 8 * (w[1] - w[0])
        p_lo, p_hi = max(psi[j] - dp, 0.0), min(psi[j] + dp, HALF_PI)
        w_lo, w_hi = max(w[i] - dw, 0.0), w[i] + dw
    return best


def characteristic_roots(psi: float, w: float, variant: str = "corrected") -> np.ndarray:
    """The four roots s [units of omega_tilde] of s^4 + b s^2 + c = 0 at (psi [rad], w) (DNKO Eq. 32)."""
    psi = float(check_range("psi", psi, 0.0, HALF_PI, unit="rad"))
    w = float(check_range("w", w, 0.0, 1e6))
    b, c = k.characteristic(*k.stability_coefficients(np.asarray(psi), np.asarray(w), variant))
    disc = np.sqrt(complex(float(b) ** 2 - 4.0 * float(c)))
    s2 = np.array([(-float(b) + disc) / 2.0, (-float(b) - disc) / 2.0])
    s = np.sqrt(s2)
    return np.concatenate([s, -s])


def linear_growth(psi: float, w: float, variant: str = "corrected") -> float:
    """Largest real part of the characteristic roots [units of omega_tilde] at one (psi, w)."""
    a = k.stability_coefficients(np.asarray(psi), np.asarray(w), variant)
    return float(k.growth_rate(*k.characteristic(*a)))


# --- nonlinear check ----------------------------------------------------------------------
@dataclass(frozen=True)
class NonlinearGrowth:
    """Growth of a small perturbation in the full 3-D motion, with the linear predictions."""

    success: bool
    status: int
    message: str
    psi: float
    w: float
    growth: float                 # measured, units of omega_tilde
    growth_paper: float           # linear, paper's coefficients
    growth_corrected: float       # linear, corrected coefficients
    t: np.ndarray                 # units of 1/omega_tilde
    deviation: np.ndarray         # distance from the nominal orbit in the meridian plane, units of r0
    hz_drift: float = math.nan    # max |h_z(t) - h_z(0)| / h_scale over the samples (see hz_drift)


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
    """Propagate the perturbed nominal orbit (psi [rad], w) and measure the growth rate.

    Canonical units: mu = 1, r0 = 1 (the thrust law 1/r makes the result independent of r0).
    The sail keeps the nominal cone angle relative to the current Sun line, with the thrust in the
    meridian plane, and the nominal K = f. The initial state is the nominal orbit displaced by
    ``perturbation`` (units of r0) along rho and z, at the nominal h_z; the rate is measured by
    :func:`_fit_growth`. The result carries ``hz_drift`` (:func:`hz_drift` of the output samples):
    the thrust lies in the meridian plane, so h_z is kept to the integration tolerance.
    """
    from .core.propagate import OdeSystem, Propagator

    psi = float(check_range("psi", psi, 0.0, HALF_PI, hi_open=True, unit="rad"))
    w = float(check_range("w", w, 0.0, 1e3))
    check_range("perturbation", perturbation, 0.0, 1e-3, lo_open=True)
    alpha, f, radial = (float(v) for v in k.required_thrust(np.asarray(psi), np.asarray(w)))
    g_paper, g_corr = linear_growth(psi, w, "paper"), linear_growth(psi, w, "corrected")
    if radial < -_RADIAL_TOL:
        return NonlinearGrowth(False, STATUS_SUNWARD, "infeasible orbit (thrust towards the Sun)", psi, w,
                               math.nan, g_paper, g_corr, np.zeros(0), np.zeros(0))
    rho0, z0, om = math.cos(psi), math.sin(psi), math.sqrt(w)
    g_est = max(g_paper, g_corr, 0.05)
    T = duration if duration is not None else min(max(25.0 / g_est, 60.0), 400.0)
    prop = Propagator(OdeSystem("dnko_meridian", ("x", "y", "z", "vx", "vy", "vz"),
                                ("K", "cos_alpha", "sin_alpha"), _meridian_rhs), rtol=rtol)
    d0 = perturbation
    # keep h_z = rho^2 phi_dot at its nominal value: a change of h_z would shift the equilibrium
    # (the constant q of DNKO Eq. 26) and bias the measured rate near the stability boundary
    y0 = [rho0 + d0, 0.0, z0 + d0, 0.0, om * rho0**2 / (rho0 + d0), 0.0]
    t = np.linspace(0.0, T, 4001)
    res = prop.propagate(y0, 0.0, T, [f, math.cos(alpha), math.sin(alpha)], t_eval=t)
    if not res.success:
        return NonlinearGrowth(False, 3, f"propagation failed: {res.message}", psi, w, math.nan, g_paper, g_corr,
                               res.t, np.zeros(0))
    rho = np.hypot(res.y[:, 0], res.y[:, 1])
    dev = np.hypot(rho - rho0, res.y[:, 2] - z0)
    growth = _fit_growth(res.t, dev, d0)
    return NonlinearGrowth(True, 0, "ok", psi, w, growth, g_paper, g_corr, res.t, dev, hz_drift(res.y))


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


# --- families as curves (DNKO Figs. 3-6) --------------------------------------------------
@dataclass(frozen=True)
class Type2Curves:
    """Required a_c [m/s^2] of Type II orbits against psi [rad] for each r [m] (NaN: infeasible)."""

    model: str
    r: np.ndarray            # (n_r,)
    psi: np.ndarray          # (n_psi,)
    a_c: np.ndarray          # (n_branch, n_r, n_psi)


def type2_curves(r: Any, psi: Any, model: ThrustModel | None = None) -> Type2Curves:
    """Type II requirement over a grid of distances ``r`` [m] and elevations ``psi`` [rad] (Figs. 3-4)."""
    model = default_model() if model is None else model
    r = np.atleast_1d(np.asarray(check_range("r", r, 0.0, lo_open=True, unit="m"), dtype=float))
    psi = np.atleast_1d(np.asarray(check_range("psi", psi, 0.0, HALF_PI, unit="rad"), dtype=float))
    nb = branches_of(model)
    out = np.full((nb, r.size, psi.size), np.nan)
    alpha, f, radial = k.required_thrust(psi, np.ones_like(psi))  # w = 1 (DNKO Eq. 13)
    ok = (radial >= -_RADIAL_TOL) & (alpha <= model.cone_angle_max + 1e-12)
    if np.any(ok):
        pitches = model.pitch_angles(np.minimum(alpha[ok], model.cone_angle_max))
        for n in range(nb):
            gam = np.asarray(model.gamma(np.atleast_1d(pitches[n])))
            for i, ri in enumerate(r):
                out[n, i, ok] = GM_SUN / ri**2 * f[ok] * (ri / AU) ** model.exponent / gam
    return Type2Curves(model.name, r, psi, out)


@dataclass(frozen=True)
class EclipticCurves:
    """Radius [m] of ecliptic orbits against a_c [m/s^2] for each period [s] (DNKO Fig. 5)."""

    model: str
    period: np.ndarray       # (n_T,)
    a_c: np.ndarray          # (n_a,)
    r: np.ndarray            # (n_T, n_a)


def ecliptic_curves(a_c: Any, period: Any, model: ThrustModel | None = None) -> EclipticCurves:
    model = default_model() if model is None else model
    a_c = np.atleast_1d(np.asarray(a_c, dtype=float))
    period = np.atleast_1d(np.asarray(period, dtype=float))
    r = np.array([[ecliptic_radius(float(a), float(T), model) for a in a_c] for T in period])
    return EclipticCurves(model.name, period, a_c, r)


@dataclass(frozen=True)
class HeliostationaryCurve:
    """Heliostationary distance [m] against a_c [m/s^2] (DNKO Fig. 6)."""

    model: str
    a_c: np.ndarray
    r: np.ndarray


def heliostationary_curve(a_c: Any, model: ThrustModel | None = None) -> HeliostationaryCurve:
    model = default_model() if model is None else model
    a_c = np.atleast_1d(np.asarray(a_c, dtype=float))
    return HeliostationaryCurve(model.name, a_c, np.array([heliostationary_distance(float(a), model) for a in a_c]))


@dataclass(frozen=True)
class GrowthComparison:
    """Measured (nonlinear) against linear growth rates at sample points of the map."""

    psi: np.ndarray
    w: np.ndarray
    measured: np.ndarray
    paper: np.ndarray
    corrected: np.ndarray
    success: np.ndarray
    hz_drift: np.ndarray          # per point, :func:`hz_drift` of its propagation (NaN where infeasible)


def growth_point(psi: float, w: float) -> dict[str, float]:
    """Sweep point function: nonlinear and linear growth rates at (psi [rad], w)."""
    g = nonlinear_growth(psi, w)
    from .sweep import PointResult

    return PointResult({"growth": g.growth, "growth_paper": g.growth_paper, "growth_corrected": g.growth_corrected,
                        "hz_drift": g.hz_drift},
                       success=g.success, status=g.status, message=g.message)


def growth_comparison(psi: Any, w: Any, *, workers: int | None = 1, progress: bool = False,
                      out: Any = None) -> GrowthComparison:
    """Nonlinear growth on the grid ``psi`` [rad] x ``w`` through the sweep layer (serial by default)."""
    from .sweep import grid, run_sweep

    res = run_sweep(growth_point, grid(psi=np.asarray(psi, dtype=float), w=np.asarray(w, dtype=float)),
                    workers=workers, progress=progress, out=out)
    t = res.table
    return GrowthComparison(t["psi"].to_numpy(), t["w"].to_numpy(), t["growth"].to_numpy(),
                            t["growth_paper"].to_numpy(), t["growth_corrected"].to_numpy(),
                            t["success"].to_numpy(bool), t["hz_drift"].to_numpy(dtype=float))
