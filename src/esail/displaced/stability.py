"""Linear stability and feasibility of displaced orbits over (psi, w) (DNKO Sec. 4, Figs. 7-8).

Both the paper's coefficients (DNKO Eqs. 28-31) and corrected ones are evaluated (see
:func:`esail.displaced.kernels.stability_coefficients` and docs/papers-notes.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import check_range
from ..thrust import ThrustModel
from . import kernels as k
from .design import HALF_PI, OrbitStatus, default_model

__all__ = ["StabilityMap", "stability_map", "critical_elevation", "characteristic_roots", "linear_growth"]


@dataclass(frozen=True)
class StabilityMap:
    """Stability and feasibility over a (psi, w) grid (arrays of shape (len(w), len(psi))).

    Parameters
    ----------
    model : str
        Name of the thrust model.
    psi : numpy.ndarray
        Elevations [rad], 1-D.
    w : numpy.ndarray
        (omega / omega_tilde)^2 [-], 1-D.
    alpha : numpy.ndarray
        Required cone angle [rad].
    status : numpy.ndarray
        :class:`~esail.displaced.OrbitStatus` values (int8): 0 feasible, 1 thrust towards the
        Sun, 2 cone angle above the maximum.
    b, c : dict of str to numpy.ndarray
        Coefficients of s^4 + b s^2 + c = 0 (units of omega_tilde^2 and ^4), by variant
        ``"paper"`` and ``"corrected"``.
    stable : dict of str to numpy.ndarray
        Linear stability, by variant.
    growth : dict of str to numpy.ndarray
        Largest real part of the roots [units of omega_tilde], by variant.
    """

    model: str
    psi: np.ndarray
    w: np.ndarray
    alpha: np.ndarray
    status: np.ndarray
    b: dict[str, np.ndarray] = field(default_factory=dict)
    c: dict[str, np.ndarray] = field(default_factory=dict)
    stable: dict[str, np.ndarray] = field(default_factory=dict)
    growth: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def feasible(self) -> np.ndarray:
        """Where the model can keep the orbit (status FEASIBLE)."""
        return self.status == OrbitStatus.FEASIBLE

    def admissible(self, variant: str = "corrected") -> np.ndarray:
        """Feasible and linearly stable (DNKO Fig. 8).

        Parameters
        ----------
        variant : str
            ``"paper"`` or ``"corrected"`` coefficients.

        Returns
        -------
        numpy.ndarray
            Boolean array of the grid's shape.
        """
        return self.feasible & self.stable[variant]

    def critical_elevation(self, variant: str = "corrected") -> float:
        """Largest psi of the grid with an admissible w (above it every orbit is unstable or infeasible).

        Parameters
        ----------
        variant : str
            ``"paper"`` or ``"corrected"`` coefficients.

        Returns
        -------
        float
            The elevation [rad]; NaN where no point is admissible.
        """
        cols = np.any(self.admissible(variant), axis=0)
        return float(self.psi[cols].max()) if np.any(cols) else math.nan

    def admissible_w_range(self, variant: str = "corrected") -> tuple[np.ndarray, np.ndarray]:
        """For each psi, the smallest and largest admissible w (DNKO Fig. 8).

        Parameters
        ----------
        variant : str
            ``"paper"`` or ``"corrected"`` coefficients.

        Returns
        -------
        lo, hi : numpy.ndarray
            Per psi, the bounds of the admissible w [-] (NaN where none).
        """
        adm = self.admissible(variant)
        ww = np.where(adm, self.w[:, None], np.nan)
        with np.errstate(all="ignore"):
            lo = np.where(adm.any(axis=0), np.nanmin(np.where(adm, ww, np.inf), axis=0), np.nan)
            hi = np.where(adm.any(axis=0), np.nanmax(np.where(adm, ww, -np.inf), axis=0), np.nan)
        return lo, hi


def stability_map(psi: Any, w: Any, model: ThrustModel | None = None) -> StabilityMap:
    """Stability/feasibility map over the grid ``psi`` x ``w`` (DNKO Fig. 7), vectorized.

    Both the paper's coefficients (Eqs. 28-31) and the corrected ones are evaluated, in one
    compiled pass (:func:`esail.displaced.kernels.map_kernel`, numba). The cone angle is held at
    its nominal value (as the paper assumes), so stability does not depend on the pitch branch;
    feasibility uses the model's maximum cone angle.

    Parameters
    ----------
    psi : array_like
        Elevations [rad], in [0, pi/2].
    w : array_like
        (omega / omega_tilde)^2 [-], in [0, 1e6].
    model : ThrustModel, optional
        The thrust model; default the refined one.

    Returns
    -------
    StabilityMap
        The map over (w, psi).

    Raises
    ------
    InputError
        A value outside its range.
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
    """Largest elevation with a feasible, linearly stable orbit, and the w where it occurs.

    The admissible region narrows to a point at its top (DNKO Fig. 8), so a fixed grid reads the
    tip too low; this zooms in ``levels`` times on a 401 x 401 grid around the best point found.

    Parameters
    ----------
    model : ThrustModel, optional
        The thrust model; default the refined one.
    variant : str
        ``"paper"`` or ``"corrected"`` coefficients.
    w_max : float
        Upper end of the first grid in w [-].
    levels : int
        Number of zoom levels.

    Returns
    -------
    psi, w : float
        The elevation [rad] and w [-] of the tip (NaN, NaN where nothing is admissible).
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
    """The four roots s of s^4 + b s^2 + c = 0 at one (psi, w) (DNKO Eq. 32).

    Parameters
    ----------
    psi : float
        Elevation [rad], in [0, pi/2].
    w : float
        (omega / omega_tilde)^2 [-], in [0, 1e6].
    variant : str
        ``"paper"`` or ``"corrected"`` coefficients.

    Returns
    -------
    numpy.ndarray
        Four complex roots [units of omega_tilde].

    Raises
    ------
    InputError
        A value outside its range.
    """
    psi = float(check_range("psi", psi, 0.0, HALF_PI, unit="rad"))
    w = float(check_range("w", w, 0.0, 1e6))
    b, c = k.characteristic(*k.stability_coefficients(np.asarray(psi), np.asarray(w), variant))
    disc = np.sqrt(complex(float(b) ** 2 - 4.0 * float(c)))
    s2 = np.array([(-float(b) + disc) / 2.0, (-float(b) - disc) / 2.0])
    s = np.sqrt(s2)
    return np.concatenate([s, -s])


def linear_growth(psi: float, w: float, variant: str = "corrected") -> float:
    """Largest real part of the characteristic roots at one (psi, w).

    Parameters
    ----------
    psi : float
        Elevation [rad].
    w : float
        (omega / omega_tilde)^2 [-].
    variant : str
        ``"paper"`` or ``"corrected"`` coefficients.

    Returns
    -------
    float
        The growth rate [units of omega_tilde].
    """
    a = k.stability_coefficients(np.asarray(psi), np.asarray(w), variant)
    return float(k.growth_rate(*k.characteristic(*a)))
