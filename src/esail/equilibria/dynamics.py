"""The closed-loop problem's setting: canonical units, the propagator, the Jacobi integral, anomalies.

The equations themselves (circular and elliptic restricted problems with the Sun-facing E-sail
and its voltage feedback, AEP Eqs. 2, 9-10, 21-22) are written once in :mod:`.kernels`; this
module builds a :class:`~esail.core.propagate.Propagator` from them and holds the functions of
the problem that are not equations of motion: :func:`synodic_scales`, :func:`jacobi_constant`
(the circular problem's integral with a constant-beta sail), and the conversions between true and
mean anomaly used by the elliptic problem, whose independent variable is the true anomaly f.
"""

from __future__ import annotations

import math
import threading
from typing import Any

import numpy as np

from ..constants import AU, GM_SUN
from ..core.propagate import Propagator
from ..scales import Scales
from .kernels import circular_system, constant_wind_lost, constant_wind_system, elliptic_system, events_for

__all__ = ["propagator", "synodic_scales", "jacobi_constant", "jacobi_drift", "pulsating_distance_factor",
           "true_to_mean_anomaly", "mean_to_true_anomaly"]


def synodic_scales(mass_ratio: float) -> Scales:
    """Canonical units of the Sun-[Earth+Moon] problem: 1 au and G (m_sun + m_earth) = GM_sun / (1 - mu).

    One time unit is then 1/(2 pi) of a sidereal year (58.13 days).

    Parameters
    ----------
    mass_ratio : float
        mu of the Sun-[Earth+Moon] problem [-].

    Returns
    -------
    Scales
        The canonical units.
    """
    return Scales(length=AU, gm=GM_SUN / (1.0 - mass_ratio))


_LOCAL = threading.local()


LOST_FREE_MAX_STEPS = 50_000
"""Step limit of a run without the ``lost`` event: a held run of 1000 years takes ~10 000 steps
at k1 = 5; beyond the limit the run is redone with the event (its steps recorded: ~1 kB a step)."""


def propagator(elliptic: bool, spatial: bool, rtol: float = 1e-12, backend: str = "heyoka",
               merge_event: bool = True, lost_event: bool = True) -> Propagator:
    """A Propagator for the system, kept per thread and reused.

    Building one costs ~2 ms from the compiled-code cache; a Monte Carlo run costs less than that.
    A run whose legs share no cap (every constant-wind run) leaves out the ``merge`` event: it
    never fires there, and locating its arctangent costs ~40 % of the integration (measured,
    docs/propagation.md). Events do not change heyoka's steps, so the run is the same.

    Parameters
    ----------
    elliptic : bool
        The elliptic problem (independent variable f) instead of the circular one.
    spatial : bool
        3-D state.
    rtol : float
        Relative tolerance [-].
    backend : str
        ``"heyoka"`` or ``"scipy"``.
    merge_event : bool
        Circular problem: compile the ``merge`` event (the guard of merged legs) with ``lost``;
        False: a constant wind's system and ``lost`` event (parameters
        :data:`~esail.equilibria.kernels.CONSTANT_WIND_PARS`, the event on the right-hand side's
        own terms, :func:`~esail.equilibria.kernels.constant_wind_lost`).
    lost_event : bool
        Circular problem: False for no events at all (the equations' seven parameters, at most
        :data:`LOST_FREE_MAX_STEPS` steps), for a run whose ``lost`` check is done afterwards
        from its steps (:func:`esail.equilibria.simulate_kernels.lost_reach`).

    Returns
    -------
    Propagator
        The propagator with the events of :func:`~esail.equilibria.kernels.events_for`.
    """
    cache = getattr(_LOCAL, "cache", None)
    if cache is None:
        cache = _LOCAL.cache = {}
    merge_event = bool(merge_event) and not elliptic
    lost_event = bool(lost_event) or elliptic
    key = (elliptic, spatial, float(rtol), backend, merge_event and lost_event, lost_event)
    prop = cache.get(key)
    if prop is None:
        if not lost_event:
            prop = cache[key] = Propagator(circular_system(spatial, event_pars=False), rtol=rtol, backend=backend,
                                           max_steps=LOST_FREE_MAX_STEPS)
            return prop
        if not (elliptic or merge_event):      # a constant wind: lost on the right-hand side's terms
            system, events = constant_wind_system(spatial), [constant_wind_lost(spatial)]
        else:
            system = elliptic_system(spatial) if elliptic else circular_system(spatial)
            events = events_for(elliptic, spatial)
        prop = cache[key] = Propagator(system, rtol=rtol, events=events, backend=backend)
    return prop


def jacobi_constant(y: Any, beta: float, mass_ratio: float) -> Any:
    """C = 2 U - v^2 of the circular problem with a constant-beta Sun-facing E-sail.

    The thrust has the potential beta (1 - mu) ln rho_s: U = (x^2 + y^2)/2 + (1 - mu)/rho_s +
    mu/rho_e + beta (1 - mu) ln rho_s.

    Parameters
    ----------
    y : array_like
        Canonical states, (..., 4) planar or (..., 6) spatial.
    beta : float
        The constant lightness number [-].
    mass_ratio : float
        mu [-].

    Returns
    -------
    float or numpy.ndarray
        C at each state [canonical units].
    """
    y = np.asarray(y, dtype=float)
    if y.shape[-1] == 4:
        x, yy, vx, vy = np.moveaxis(y, -1, 0)
        z = vz = 0.0
    else:
        x, yy, z, vx, vy, vz = np.moveaxis(y, -1, 0)
    mu = mass_ratio
    rs = np.sqrt((x + mu) ** 2 + yy**2 + z**2)
    re = np.sqrt((x - 1 + mu) ** 2 + yy**2 + z**2)
    u = 0.5 * (x**2 + yy**2) + (1 - mu) / rs + mu / re + beta * (1 - mu) * np.log(rs)
    return 2 * u - (vx**2 + vy**2 + vz**2)


def jacobi_drift(y: Any, beta: float, mass_ratio: float) -> float:
    """Largest relative change of :func:`jacobi_constant` along samples.

    An integral of the motion only in the circular problem with beta constant (no feedback, no
    cap reached): the uncontrolled run is the case in which esail checks it (docs/equilibria.md,
    "Closed-loop runs").

    Parameters
    ----------
    y : array_like, shape (m, 4) or (m, 6)
        Canonical states of the circular problem, planar or spatial.
    beta : float
        The constant lightness number [-] whose potential beta (1 - mu) ln rho_s enters C.
    mass_ratio : float
        mu of the Sun-[Earth+Moon] problem [-].

    Returns
    -------
    float
        max |C(t) - C(0)| / |C(0)|; NaN for no samples.
    """
    c = np.atleast_1d(jacobi_constant(y, beta, mass_ratio))
    if c.size == 0:
        return math.nan
    return float(np.max(np.abs(c - c[0])) / abs(c[0]))


def pulsating_distance_factor(f: Any, ecc: float) -> Any:
    """r(f) / a = (1 - e^2) / (1 + e cos f): pulsating lengths times this are lengths in au.

    Parameters
    ----------
    f : float or array_like
        True anomaly [rad].
    ecc : float
        Eccentricity [-].

    Returns
    -------
    float or numpy.ndarray
        r(f) / a [-].
    """
    return (1.0 - ecc * ecc) / (1.0 + ecc * np.cos(f))


def true_to_mean_anomaly(f: Any, ecc: float) -> Any:
    """Mean anomaly M(f), continuous across revolutions (f and M advance 2 pi together).

    Parameters
    ----------
    f : float or array_like
        True anomaly [rad].
    ecc : float
        Eccentricity [-], in [0, 1).

    Returns
    -------
    numpy.ndarray
        M [rad].
    """
    f = np.asarray(f, dtype=float)
    k = np.round(f / (2 * math.pi))
    fr = f - 2 * math.pi * k                         # in [-pi, pi]
    E = 2.0 * np.arctan2(math.sqrt(1.0 - ecc) * np.sin(0.5 * fr), math.sqrt(1.0 + ecc) * np.cos(0.5 * fr))
    return 2 * math.pi * k + E - ecc * np.sin(E)


def mean_to_true_anomaly(M: Any, ecc: float) -> Any:
    """True anomaly f(M), continuous (Newton on Kepler's equation E - e sin E = M).

    Parameters
    ----------
    M : float or array_like
        Mean anomaly [rad].
    ecc : float
        Eccentricity [-], in [0, 1).

    Returns
    -------
    numpy.ndarray
        f [rad].
    """
    M = np.asarray(M, dtype=float)
    k = np.round(M / (2 * math.pi))
    Mr = M - 2 * math.pi * k
    E = Mr + ecc * np.sin(Mr)
    for _ in range(50):
        dE = (E - ecc * np.sin(E) - Mr) / (1.0 - ecc * np.cos(E))
        E = E - dE
        if np.all(np.abs(dE) < 1e-15):
            break
    fr = 2.0 * np.arctan2(math.sqrt(1.0 + ecc) * np.sin(0.5 * E), math.sqrt(1.0 - ecc) * np.cos(0.5 * E))
    return 2 * math.pi * k + fr
