"""Families of displaced orbits as curves: Type II, ecliptic and heliostationary (DNKO Figs. 3-6)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..constants import AU, GM_SUN
from ..errors import check_range
from ..thrust import ThrustModel
from . import kernels as k
from .design import HALF_PI, RADIAL_TOL, branches_of, default_model, ecliptic_radius, heliostationary_distance

__all__ = ["Type2Curves", "type2_curves", "EclipticCurves", "ecliptic_curves", "HeliostationaryCurve",
           "heliostationary_curve"]


@dataclass(frozen=True)
class Type2Curves:
    """Required a_c of Type II orbits against psi for each r (DNKO Figs. 3-4).

    Parameters
    ----------
    model : str
        Name of the thrust model.
    r : numpy.ndarray
        Sun distances [m], shape (n_r,).
    psi : numpy.ndarray
        Elevations [rad], shape (n_psi,).
    a_c : numpy.ndarray
        Required a_c [m/s^2], shape (n_branch, n_r, n_psi); NaN where infeasible.
    """

    model: str
    r: np.ndarray
    psi: np.ndarray
    a_c: np.ndarray


def type2_curves(r: Any, psi: Any, model: ThrustModel | None = None) -> Type2Curves:
    """Type II requirement over a grid of distances and elevations (DNKO Figs. 3-4).

    Parameters
    ----------
    r : array_like
        Sun distances [m], > 0.
    psi : array_like
        Elevations [rad], in [0, pi/2].
    model : ThrustModel, optional
        The thrust model; default the refined one.

    Returns
    -------
    Type2Curves
        The required a_c per pitch branch, distance and elevation.

    Raises
    ------
    InputError
        A value outside its range.
    """
    model = default_model() if model is None else model
    r = np.atleast_1d(np.asarray(check_range("r", r, 0.0, lo_open=True, unit="m"), dtype=float))
    psi = np.atleast_1d(np.asarray(check_range("psi", psi, 0.0, HALF_PI, unit="rad"), dtype=float))
    nb = branches_of(model)
    out = np.full((nb, r.size, psi.size), np.nan)
    alpha, f, radial = k.required_thrust(psi, np.ones_like(psi))  # w = 1 (DNKO Eq. 13)
    ok = (radial >= -RADIAL_TOL) & (alpha <= model.cone_angle_max + 1e-12)
    if np.any(ok):
        pitches = model.pitch_angles(np.minimum(alpha[ok], model.cone_angle_max))
        for n in range(nb):
            gam = np.asarray(model.gamma(np.atleast_1d(pitches[n])))
            for i, ri in enumerate(r):
                out[n, i, ok] = GM_SUN / ri**2 * f[ok] * (ri / AU) ** model.exponent / gam
    return Type2Curves(model.name, r, psi, out)


@dataclass(frozen=True)
class EclipticCurves:
    """Radius of ecliptic orbits against a_c for each period (DNKO Fig. 5).

    Parameters
    ----------
    model : str
        Name of the thrust model.
    period : numpy.ndarray
        Periods [s], shape (n_T,).
    a_c : numpy.ndarray
        Characteristic accelerations [m/s^2], shape (n_a,).
    r : numpy.ndarray
        Radii [m], shape (n_T, n_a).
    """

    model: str
    period: np.ndarray
    a_c: np.ndarray
    r: np.ndarray


def ecliptic_curves(a_c: Any, period: Any, model: ThrustModel | None = None) -> EclipticCurves:
    """:func:`~esail.displaced.ecliptic_radius` over a_c values and periods (DNKO Fig. 5).

    Parameters
    ----------
    a_c : array_like
        Characteristic accelerations [m/s^2].
    period : array_like
        Periods [s].
    model : ThrustModel, optional
        The thrust model; default the refined one.

    Returns
    -------
    EclipticCurves
        The radius per period and a_c.
    """
    model = default_model() if model is None else model
    a_c = np.atleast_1d(np.asarray(a_c, dtype=float))
    period = np.atleast_1d(np.asarray(period, dtype=float))
    r = np.array([[ecliptic_radius(float(a), float(T), model) for a in a_c] for T in period])
    return EclipticCurves(model.name, period, a_c, r)


@dataclass(frozen=True)
class HeliostationaryCurve:
    """Heliostationary distance against a_c (DNKO Fig. 6).

    Parameters
    ----------
    model : str
        Name of the thrust model.
    a_c : numpy.ndarray
        Characteristic accelerations [m/s^2].
    r : numpy.ndarray
        Distances [m].
    """

    model: str
    a_c: np.ndarray
    r: np.ndarray


def heliostationary_curve(a_c: Any, model: ThrustModel | None = None) -> HeliostationaryCurve:
    """:func:`~esail.displaced.heliostationary_distance` over a_c values (DNKO Fig. 6).

    Parameters
    ----------
    a_c : array_like
        Characteristic accelerations [m/s^2].
    model : ThrustModel, optional
        The thrust model; default the refined one.

    Returns
    -------
    HeliostationaryCurve
        The distance per a_c.
    """
    model = default_model() if model is None else model
    a_c = np.atleast_1d(np.asarray(a_c, dtype=float))
    return HeliostationaryCurve(model.name, a_c, np.array([heliostationary_distance(float(a), model) for a in a_c]))
