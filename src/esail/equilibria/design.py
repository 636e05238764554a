"""The L1-type artificial equilibrium point: lightness number, characteristic acceleration, warning time.

Niccolai, Caruso, Quarta & Mengali (AEP), Sec. II-A: a Sun-facing E-sail at rest in the synodic
frame on the Sun-Earth line at rho_sun0 (in au) from the Sun, between the Sun and the natural L1
point. Eq. (6) is the required acceleration, Eq. (12) the lightness number beta0 (Eq. 11:
a_c0 = beta0 G m_sun / l^2 = 5.93 beta0 mm/s^2).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from ..constants import AU, G_SUN_1AU, MASS_RATIO_SUN_EARTH_MOON, SOLAR_WIND_SPEED
from ..errors import InputError, check_finite, check_range

__all__ = ["Aep", "lightness_number", "natural_l1_distance", "aep_at_distance", "aep_for_acceleration", "RHO_MIN"]


def _check_mass_ratio(mass_ratio: Any) -> float:
    return float(check_range("mass_ratio", mass_ratio, 0.0, 0.5, lo_open=True))


def lightness_number(rho_sun0: Any, mass_ratio: float = MASS_RATIO_SUN_EARTH_MOON) -> Any:
    """beta0 of an L1-type AEP at Sun distance ``rho_sun0`` (AEP Eq. 12).

    Positive between the Sun and the natural L1 point, zero at L1, negative beyond (a thrust
    towards the Sun would be needed there).

    Parameters
    ----------
    rho_sun0 : float or array_like
        Sun-AEP distance over 1 au [-], in [0.001, 1).
    mass_ratio : float
        mu of the Sun-[Earth+Moon] problem [-], in (0, 0.5].

    Returns
    -------
    float or numpy.ndarray
        The lightness number beta0 [-], of the shape of ``rho_sun0``.

    Raises
    ------
    InputError
        When an input is outside its range.
    """
    r = np.asarray(check_range("rho_sun0", rho_sun0, 1e-3, 1.0, hi_open=True))
    mu = _check_mass_ratio(mass_ratio)
    out = 1.0 / r - mu * r / (1.0 - mu) * (r / mu - 1.0 + 1.0 / (1.0 - r) ** 2)
    return float(out) if out.ndim == 0 else out


@lru_cache(maxsize=16)
def natural_l1_distance(mass_ratio: float = MASS_RATIO_SUN_EARTH_MOON) -> float:
    """Sun distance (over 1 au) of the natural L1 point: the zero of Eq. (12) in (0, 1).

    Parameters
    ----------
    mass_ratio : float
        mu of the Sun-[Earth+Moon] problem [-], in (0, 0.5].

    Returns
    -------
    float
        rho_L1 [-].
    """
    from scipy.optimize import brentq

    mu = _check_mass_ratio(mass_ratio)
    hill = (mu / 3.0) ** (1.0 / 3.0)
    return float(brentq(lambda r: lightness_number(r, mu), 1.0 - 3.0 * hill, 1.0 - 0.3 * hill, xtol=1e-15,
                        rtol=1e-15))


@dataclass(frozen=True)
class Aep:
    """An L1-type AEP (AEP Eqs. 3-12). Use :func:`aep_at_distance` or :func:`aep_for_acceleration`.

    Parameters
    ----------
    rho_sun0 : float
        Sun-AEP distance over l = 1 au [-].
    mass_ratio : float
        mu = m_(E+M) / (m_sun + m_(E+M)) [-].
    beta0 : float
        Lightness number of Eq. (12) [-].
    """

    rho_sun0: float          # -, Sun-AEP distance over l = 1 au
    mass_ratio: float        # -, mu = m_(E+M) / (m_sun + m_(E+M))
    beta0: float             # -, lightness number, Eq. (12)

    @property
    def a_c0(self) -> float:
        """Characteristic acceleration [m/s^2] = beta0 G m_sun / l^2 (Eq. 11)."""
        return self.beta0 * G_SUN_1AU

    @property
    def x0(self) -> float:
        """Synodic x of the AEP [canonical] = rho_sun0 - mu (Eq. 4)."""
        return self.rho_sun0 - self.mass_ratio

    @property
    def sun_distance(self) -> float:
        """Sun-AEP distance [m]."""
        return self.rho_sun0 * AU

    @property
    def earth_distance(self) -> float:
        """[Earth+Moon]-AEP distance [m] (Eq. 4)."""
        return (1.0 - self.rho_sun0) * AU

    def warning_time(self, wind_speed: float = SOLAR_WIND_SPEED) -> float:
        """Early-warning time [s]: the solar wind's travel time from the AEP to the Earth (Sec. IV)."""
        u = check_range("wind_speed", wind_speed, 0.0, lo_open=True, unit="m/s")
        return self.earth_distance / float(u)

    def __repr__(self) -> str:
        return (f"Aep(rho_sun0={self.rho_sun0!r}, beta0={self.beta0:.9g}, a_c0={self.a_c0 * 1e3:.6g} mm/s^2, "
                f"mass_ratio={self.mass_ratio!r})")


RHO_MIN = 0.01   # au: two solar radii; nothing nearer the Sun is an AEP worth computing


def aep_at_distance(rho_sun0: float, mass_ratio: float = MASS_RATIO_SUN_EARTH_MOON) -> Aep:
    """The AEP at Sun distance ``rho_sun0`` (over 1 au).

    An E-sail pushes away from the Sun only, so it cannot hold a point between L1 and the Earth,
    where beta0 < 0.

    Parameters
    ----------
    rho_sun0 : float
        Sun-AEP distance over 1 au [-], in [0.01, rho_L1).
    mass_ratio : float
        mu of the Sun-[Earth+Moon] problem [-], in (0, 0.5].

    Returns
    -------
    Aep
        The equilibrium point.

    Raises
    ------
    InputError
        When ``rho_sun0`` is not a number below the natural L1 point (or below 0.01).
    """
    rho = check_finite("rho_sun0", rho_sun0)
    if np.ndim(rho) != 0:
        raise InputError(f"rho_sun0 = {rho_sun0!r}: must be a number")
    rho = float(rho)
    mu = _check_mass_ratio(mass_ratio)
    l1 = natural_l1_distance(mu)
    if not RHO_MIN <= rho < l1:
        extra = (" (between L1 and the Earth the point needs a thrust towards the Sun)"
                 if l1 <= rho < 1.0 else "")
        raise InputError(f"rho_sun0 = {rho!r}: outside the valid range [{RHO_MIN:g}, {l1:.9f}) "
                         f"(the Sun distance over 1 au, below the natural L1 point){extra}")
    return Aep(rho, mu, float(lightness_number(rho, mu)))


def aep_for_acceleration(a_c0: float, mass_ratio: float = MASS_RATIO_SUN_EARTH_MOON) -> Aep:
    """The AEP held by a characteristic acceleration ``a_c0``: the inverse of Eq. (12).

    Parameters
    ----------
    a_c0 : float
        Characteristic acceleration [m/s^2], positive, at most that of an AEP at 0.01 au.
    mass_ratio : float
        mu of the Sun-[Earth+Moon] problem [-], in (0, 0.5].

    Returns
    -------
    Aep
        The equilibrium point.

    Raises
    ------
    InputError
        When an input is outside its range.
    """
    from scipy.optimize import brentq

    mu = _check_mass_ratio(mass_ratio)
    a_max = float(lightness_number(RHO_MIN, mu)) * G_SUN_1AU
    a_c0 = float(check_range("a_c0", a_c0, 0.0, a_max, lo_open=True, unit="m/s^2"))
    l1 = natural_l1_distance(mu)
    beta = a_c0 / G_SUN_1AU
    # beta0 falls monotonically from +inf (rho -> 0) to 0 (rho = L1): d beta0/d rho = -1/rho^2
    # - [2 rho - mu + mu/(1 - rho)^2 + 2 mu rho/(1 - rho)^3]/(1 - mu) < 0; and beta0(rho) ~ 1/rho
    # for small rho; a_c0 <= a_max puts the root in [RHO_MIN, L1)
    lo = RHO_MIN
    rho = max(RHO_MIN, brentq(lambda r: lightness_number(r, mu) - beta, lo, l1, xtol=1e-15, rtol=1e-15, maxiter=200))
    return aep_at_distance(float(rho), mu)

