"""Design of one circular displaced orbit and the special families (DNKO Secs. 2.1 and 3).

Niccolai, Quarta & Mengali (2018), "Electric sail-based displaced orbits with a refined thrust
model" (DNKO). An orbit is given by its Sun distance ``r`` [m], elevation ``psi`` [rad] (the angle
between the Sun line and the orbit plane, DNKO Eq. 6) and angular rate ``omega`` [rad/s] or
period. ``w = (omega / omega_tilde)^2`` with omega_tilde = sqrt(mu / r^3) throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum
from typing import Any

import numpy as np

from ..constants import AU, GM_SUN, MM_S2
from ..errors import InputError, check_range
from ..thrust import ThrustModel, get_model
from . import kernels as k

__all__ = [
    "OrbitStatus", "PitchBranch", "DisplacedOrbit", "design_orbit", "type2_orbit", "ecliptic_radius",
    "heliostationary_distance", "branches_of", "default_model", "original_model",
]

HALF_PI = 0.5 * math.pi


class OrbitStatus(IntEnum):
    """Feasibility of a displaced orbit (:class:`DisplacedOrbit` and the map's ``status`` array)."""

    FEASIBLE = 0
    SUNWARD = 1     #: 1 - w cos^2 psi < 0: the thrust would need a component towards the Sun
    CONE = 2        #: the required cone angle exceeds the model's maximum


# 1 - w cos^2 psi = 0 exactly is the Keplerian orbit (psi = 0, w = 1): no thrust needed, feasible
RADIAL_TOL = 1e-15
W_MAX = 1.0e6               # largest (omega/omega_tilde)^2 accepted (a rate 1000 times the Keplerian one)
R_RANGE = (1.0e3, 1.0e6 * AU)  # m, accepted Sun distances


def default_model() -> ThrustModel:
    """The refined (Yamaguchi-Yamakawa) model used by DNKO.

    Returns
    -------
    ThrustModel
        The refined model; its a_c (1 mm/s^2) is a placeholder, the design computes the a_c needed.
    """
    return get_model("refined", a_c=1.0 * MM_S2)


def original_model() -> ThrustModel:
    """The model of the 2009 analysis: 1/r^(7/6), alpha = alpha_n/2 up to 35 deg (DNKO Sec. 1).

    Returns
    -------
    ThrustModel
        The classical model with alpha_max = 35 deg and exponent 7/6 (a_c a placeholder).
    """
    return get_model("classical", a_c=1.0 * MM_S2, alpha_max=math.radians(35.0), exponent=7.0 / 6.0)


def branches_of(model: ThrustModel) -> int:
    """Number of pitch branches of a model (DNKO Sec. 2.1).

    Parameters
    ----------
    model : ThrustModel
        The thrust model.

    Returns
    -------
    int
        2 where the cone angle falls again after its maximum, else 1.
    """
    return 2 if float(model.cone_angle(HALF_PI)) < model.cone_angle_max - 1e-9 else 1


@dataclass(frozen=True)
class PitchBranch:
    """One pitch-angle solution of a displaced orbit (DNKO Eqs. 10-12).

    Parameters
    ----------
    branch : int
        1: the smaller pitch angle (larger gamma), 2: the larger pitch angle.
    alpha_n : float
        Pitch angle [rad].
    gamma : float
        Dimensionless thrust at that pitch angle [-].
    a_c : float
        Required characteristic acceleration [m/s^2].
    """

    branch: int
    alpha_n: float
    gamma: float
    a_c: float


@dataclass(frozen=True, kw_only=True)
class DisplacedOrbit:
    """A designed circular displaced orbit (DNKO Sec. 2.1); ``success`` False when infeasible.

    Parameters
    ----------
    success : bool
        Whether the model can keep the orbit.
    status : OrbitStatus
        FEASIBLE, SUNWARD or CONE.
    message : str
        One line saying why.
    model : str
        Name of the thrust model.
    r : float
        Sun distance [m].
    psi : float
        Elevation [rad].
    omega : float
        Angular rate [rad/s].
    w : float
        (omega / omega_tilde)^2 [-].
    alpha : float
        Required cone angle [rad].
    f : float
        Required thrust over the local gravity, |a| / (mu / r^2) [-].
    branches : tuple of PitchBranch
        The pitch solutions (empty when infeasible).
    """

    success: bool
    status: OrbitStatus
    message: str
    model: str
    r: float
    psi: float
    omega: float
    w: float
    alpha: float
    f: float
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
        """The pitch branch numbered ``n``.

        Parameters
        ----------
        n : int
            1 or 2.

        Returns
        -------
        PitchBranch
            The branch.

        Raises
        ------
        InputError
            When the orbit has no such branch.
        """
        for b in self.branches:
            if b.branch == n:
                return b
        raise InputError(f"branch = {n!r}: this orbit has branches {[b.branch for b in self.branches] or 'none'}")


def _check_orbit(r: Any, psi: Any) -> tuple[float, float]:
    """Validated Sun distance [m] and elevation [rad] of an orbit."""
    r = check_range("r", r, *R_RANGE, unit="m")
    psi = check_range("psi", psi, 0.0, HALF_PI, unit="rad")
    return float(r), float(psi)


def _omega(omega: Any, period: Any) -> float:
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
    """Design the circular displaced orbit of distance ``r``, elevation ``psi`` and rate or period.

    The required cone angle and, for each pitch branch of ``model``, the pitch angle, gamma and
    required a_c (DNKO Eqs. 9-12, written without their singularities). An infeasible orbit is a
    result with ``success=False``: status SUNWARD when the thrust would need a component towards
    the Sun (the paper's a_c < 0), status CONE when the cone angle exceeds the model's maximum.

    Parameters
    ----------
    r : float
        Sun distance [m], in [1e3, 1e6 au].
    psi : float
        Elevation [rad], in [0, pi/2].
    omega : float, optional
        Angular rate [rad/s], >= 0; give exactly one of ``omega`` and ``period``.
    period : float, optional
        Orbital period [s], > 0.
    model : ThrustModel, optional
        The thrust model; default the refined one (:func:`default_model`).
    branch : int, optional
        Keep only this pitch branch (1 or 2, as the model has).

    Returns
    -------
    DisplacedOrbit
        The design, or the reason it is infeasible.

    Raises
    ------
    InputError
        An input outside its range, both or neither of ``omega`` and ``period``, an unknown
        branch, or a rate above 1000 times the Keplerian one.
    """
    r, psi = _check_orbit(r, psi)
    om = _omega(omega, period)
    model = default_model() if model is None else model
    branch = _check_branch(model, branch)
    w = om * om * r**3 / GM_SUN
    if not w <= W_MAX:
        raise InputError(f"omega = {om:g} rad/s: (omega/omega_tilde)^2 = {w:g} at r = {r:g} m exceeds {W_MAX:g} "
                         f"(a period of {2 * math.pi / om:g} s is far too short)")
    alpha, f, radial = (float(x) for x in k.required_thrust(np.asarray(psi), np.asarray(w)))
    common = dict(model=model.name, r=r, psi=psi, omega=om, w=w, alpha=alpha, f=f)
    if radial < -RADIAL_TOL:
        return DisplacedOrbit(success=False, status=OrbitStatus.SUNWARD,
                              message=f"infeasible: (omega/omega_tilde)^2 cos^2(psi) = {w * math.cos(psi) ** 2:.4g} >= 1, "
                              "the thrust would need a component towards the Sun (a_c < 0 in DNKO Eq. 10)", **common)
    a_max = model.cone_angle_max
    if alpha > a_max + 1e-12:
        return DisplacedOrbit(success=False, status=OrbitStatus.CONE,
                              message=f"infeasible: the required cone angle {math.degrees(alpha):.3f} deg exceeds the "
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
    return DisplacedOrbit(success=True, status=OrbitStatus.FEASIBLE, message="feasible", branches=tuple(out),
                          **common)


def type2_orbit(r: float, psi: float, model: ThrustModel | None = None) -> DisplacedOrbit:
    """Type II orbit: the period of a circular Keplerian orbit of radius r (DNKO Eq. 13).

    Its cone angle is 90 deg - psi.

    Parameters
    ----------
    r : float
        Sun distance [m].
    psi : float
        Elevation [rad].
    model : ThrustModel, optional
        The thrust model; default the refined one.

    Returns
    -------
    DisplacedOrbit
        The design, as :func:`design_orbit`.

    Raises
    ------
    InputError
        An input outside its range.
    """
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
    """Radius of the ecliptic circular orbit (psi = 0) of a given period (DNKO Eq. 14).

    Solves mu/r^2 - omega^2 r = a_c gamma (r_E/r)^k; the left side minus the right falls
    monotonically with r, so the root is unique.

    Parameters
    ----------
    a_c : float
        Characteristic acceleration [m/s^2], in (0, 1].
    period : float
        Orbital period [s], in [1, 1e12].
    model : ThrustModel, optional
        The thrust model; default the refined one.
    branch : int
        1: gamma = 1 (Sun-facing), 2: gamma = gamma_min (edge-on).

    Returns
    -------
    float
        The orbit radius [m].

    Raises
    ------
    InputError
        An input outside its range, or a period whose Keplerian radius lies outside the accepted distances.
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
    """Distance of the heliostationary point over the Sun's pole (DNKO Eq. 15, general exponent).

    Parameters
    ----------
    a_c : float
        Characteristic acceleration [m/s^2], in (0, 1].
    model : ThrustModel, optional
        The thrust model; default the refined one.
    branch : int
        1: gamma = 1 (Sun-facing), 2: gamma = gamma_min.

    Returns
    -------
    float
        The distance [m].

    Raises
    ------
    InputError
        An input outside its range, or an a_c so small the point lies beyond 1e6 au.
    """
    model = default_model() if model is None else model
    ag = _thrust_scale(a_c, model, branch)
    kx = model.exponent
    r = (GM_SUN / (ag * AU**kx)) ** (1.0 / (2.0 - kx))
    if not r <= R_RANGE[1]:
        raise InputError(f"a_c = {a_c:g} m/s^2: too small, the heliostationary point would lie beyond "
                         f"{R_RANGE[1] / AU:g} au")
    return r
