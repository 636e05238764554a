"""Tabulations of a thrust model and the pointwise optimal control of its polynomial form.

:class:`ThrustTable` is the result object behind ``esail thrust`` and the thrust-model figures
(Quarta & Mengali 2016, Figs. 3, 5, 10, 11; Niccolai et al. 2018, Fig. 1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from ..constants import DEG
from ..errors import check_range
from .models import ThrustModel

__all__ = ["ThrustTable", "tabulate", "optimal_pitch_numeric", "critical_primer_angle_numeric",
           "OptimalPitchTable", "optimal_pitch_table"]


@dataclass(frozen=True)
class ThrustTable:
    """A thrust model sampled over signed pitch angles (SI: radians, dimensionless thrust).

    Parameters
    ----------
    model : str
        Name of the model.
    label : str
        Its one-line description.
    params : dict of str to float
        Its parameters in SI.
    alpha_n : numpy.ndarray
        Signed pitch angles [rad].
    alpha : numpy.ndarray
        Signed cone angles [rad].
    gamma : numpy.ndarray
        Thrust over its Sun-facing value [-].
    cone_angle_max : float
        Largest cone angle of the model [rad].
    pitch_at_cone_max : float
        Pitch angle of the largest cone angle [rad].
    """

    model: str
    label: str
    params: dict[str, float]
    alpha_n: np.ndarray          # rad, signed pitch angle
    alpha: np.ndarray            # rad, signed cone angle
    gamma: np.ndarray            # -, thrust over its Sun-facing value
    a_r: np.ndarray = field(init=False)       # -, radial thrust / (a_c r_E / r)^exponent
    a_theta: np.ndarray = field(init=False)   # -, transverse thrust, same normalisation
    cone_angle_max: float = 0.0               # rad
    pitch_at_cone_max: float = 0.0            # rad

    def __post_init__(self) -> None:
        object.__setattr__(self, "a_r", self.gamma * np.cos(self.alpha))
        object.__setattr__(self, "a_theta", self.gamma * np.sin(self.alpha))

    def columns(self) -> dict[str, np.ndarray]:
        """Columns for a CSV file, with the units in the names (degrees at this edge)."""
        return {
            "alpha_n_deg": self.alpha_n / DEG,
            "alpha_deg": self.alpha / DEG,
            "gamma": self.gamma,
            "a_r_norm": self.a_r,
            "a_theta_norm": self.a_theta,
        }


def tabulate(model: ThrustModel, alpha_n: Any | None = None, num: int = 181, signed: bool = False) -> ThrustTable:
    """Sample a thrust model at given or evenly spaced pitch angles.

    Parameters
    ----------
    model : ThrustModel
        The model.
    alpha_n : array_like, optional
        Signed pitch angles [rad] in [-pi/2, pi/2]; default ``num`` points on [0, 90] deg, or on
        [-90, 90] deg when ``signed``.
    num : int
        Number of points when ``alpha_n`` is not given, in [2, 100001].
    signed : bool
        Sample [-90, 90] deg instead of [0, 90] deg.

    Returns
    -------
    ThrustTable
        The sampled cone angle and gamma.

    Raises
    ------
    InputError
        A value outside its range.
    """
    if alpha_n is None:
        num = int(check_range("num", num, 2, 100_001))
        alpha_n = np.linspace(-0.5 * math.pi if signed else 0.0, 0.5 * math.pi, num)
    alpha_n = np.atleast_1d(np.asarray(check_range("alpha_n", alpha_n, -0.5 * math.pi, 0.5 * math.pi, unit="rad")))
    return ThrustTable(
        model=model.name,
        label=model.label,
        params=model.params(),
        alpha_n=alpha_n,
        alpha=np.asarray(model.cone_angle(alpha_n)),
        gamma=np.asarray(model.gamma(alpha_n)),
        cone_angle_max=model.cone_angle_max,
        pitch_at_cone_max=model.pitch_at_cone_max,
    )


def _h_alpha_n(model: ThrustModel, alpha_n: float | np.ndarray, delta: float) -> np.ndarray:
    """H'_alpha_n = gamma (cos delta cos alpha + sin delta sin alpha) (Quarta & Mengali 2016, Eq. 24)."""
    a = np.asarray(alpha_n, dtype=float)
    return model._gamma(a) * np.cos(delta - model._cone(a))


def optimal_pitch_numeric(model: ThrustModel, delta: Any) -> tuple[np.ndarray, np.ndarray]:
    """Pitch angle maximising H'_alpha_n for primer cone angle(s) ``delta`` [rad], and the maximum.

    Quarta & Mengali (2016), Eq. (25), solved as the paper does: a bounded search by golden
    section and parabolic interpolation (Brent), started from the best point of a coarse grid.
    Used to check the analytical result alpha_n* = delta/2 (QM2016 Eq. 37 with Eq. 35).

    Parameters
    ----------
    model : ThrustModel
        The model.
    delta : array_like
        Primer cone angle(s) [rad], in [-pi, pi].

    Returns
    -------
    alpha_n_star : numpy.ndarray
        The maximising pitch angles [rad].
    h_max : numpy.ndarray
        The maxima of H'_alpha_n [-].
    """
    deltas = np.atleast_1d(np.asarray(check_range("delta", delta, -math.pi, math.pi, unit="rad"), dtype=float))
    grid = np.linspace(-0.5 * math.pi, 0.5 * math.pi, 361)
    step = grid[1] - grid[0]
    best_x = np.empty_like(deltas)
    best_h = np.empty_like(deltas)
    for i, dl in enumerate(deltas):
        j = int(np.argmax(_h_alpha_n(model, grid, dl)))
        lo, hi = max(grid[j] - step, grid[0]), min(grid[j] + step, grid[-1])
        res = minimize_scalar(lambda x: -float(_h_alpha_n(model, x, dl)), bounds=(lo, hi),
                              method="bounded", options={"xatol": 1e-10})
        best_x[i], best_h[i] = res.x, -res.fun
    return best_x, best_h


def critical_primer_angle_numeric(model: ThrustModel) -> float:
    """Primer cone angle above which max H'_alpha_n < 0 (the delta-tilde of QM2016 Eq. 26).

    Parameters
    ----------
    model : ThrustModel
        The model.

    Returns
    -------
    float
        The angle [rad], in (pi/2, pi).
    """
    return float(brentq(lambda d: float(optimal_pitch_numeric(model, d)[1][0]), 0.5 * math.pi, math.pi, xtol=1e-12))


@dataclass(frozen=True)
class OptimalPitchTable:
    """Pointwise minimum-time pitch angle of a model against the primer cone angle delta.

    ``alpha_n_star`` and ``h_max`` come from the numerical maximisation of H'_alpha_n (Quarta &
    Mengali 2016, Eq. 25, Fig. 6); ``delta_tilde`` is where ``h_max`` changes sign (Eq. 26).

    Parameters
    ----------
    model : str
        Name of the model.
    delta : numpy.ndarray
        Primer cone angles [rad].
    alpha_n_star : numpy.ndarray
        Optimal pitch angles [rad].
    h_max : numpy.ndarray
        Maxima of H'_alpha_n [-].
    delta_tilde : float
        Primer cone angle where ``h_max`` changes sign [rad].
    """

    model: str
    delta: np.ndarray          # rad
    alpha_n_star: np.ndarray   # rad
    h_max: np.ndarray          # -
    delta_tilde: float         # rad


def optimal_pitch_table(model: ThrustModel, num: int = 181) -> OptimalPitchTable:
    """:func:`optimal_pitch_numeric` over delta in (-180, 180) deg with ``num`` points.

    Parameters
    ----------
    model : ThrustModel
        The model.
    num : int
        Number of primer cone angles, in [3, 100001].

    Returns
    -------
    OptimalPitchTable
        The optimal pitch against delta and delta-tilde.
    """
    num = int(check_range("num", num, 3, 100_001))
    delta = np.linspace(-math.pi, math.pi, num + 2)[1:-1]  # +-180 deg: +-90 deg pitch tie (one attitude)
    x, h = optimal_pitch_numeric(model, delta)
    return OptimalPitchTable(model.name, delta, x, h, critical_primer_angle_numeric(model))
