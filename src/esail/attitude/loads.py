"""Thrust and torque of a spinning E-sail: the compact model and the tether-by-tether sum.

Bassetto, Mengali & Quarta (2019) (ATT):

* compact model, Eqs. (4) and (6): F = (1/2) N L sigma u [(2 - P) r_hat + (3P - 2)(r_hat . k) k],
  T = (1/2) M N L^2 sigma u (k x r_hat), with P, M either from the high-spin approximation of
  Eq. (8) (P = 1, M = ln4 sigma u/(rho omega^2 L), giving Eqs. 9-10) or from a given tether shape;
* tether-by-tether model of the appendix, Eqs. (43)-(51): each tether's force and torque integrated
  numerically along the tether for its shape, attitude (alpha_n, delta_n) and its own sigma_k, then
  summed over the N tethers.

For equal tethers at equal voltage and N >= 3 the sum reduces exactly to the compact form with
P = (1/L) int dx/sqrt(1+f'^2) and M = (1/L^2) int (f + x f' + 2 f f'^2)/sqrt(1+f'^2) dx
(:meth:`esail.attitude.TetherShape.integrals`); Eq. (8) is their small-slope limit for the
logarithmic shape.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from ..errors import InputError, check_finite, check_range
from . import frames as fr
from . import kernels as k
from .sail import SpinningSail
from .shape import TetherShape

__all__ = ["TetherLoads", "tether_loads", "compact_loads", "half_sail_sigma", "tether_azimuths"]


def tether_azimuths(N: int) -> np.ndarray:
    """zeta_k = 2 pi k / N (ATT Eq. 1).

    Parameters
    ----------
    N : int
        Number of tethers.

    Returns
    -------
    numpy.ndarray
        (N,) azimuths [rad].
    """
    return 2.0 * math.pi * np.arange(N) / N


@dataclass(frozen=True, eq=False)
class TetherLoads:
    """Per-tether and total loads in the body frame T_B.

    Parameters
    ----------
    alpha_n : float
        Pitch angle [rad].
    delta_n : float
        Clock angle [rad].
    zeta : numpy.ndarray
        (N,) tether azimuths [rad].
    sigma_k : numpy.ndarray
        (N,) sigma of each tether [kg m^-1 s^-1].
    force_k : numpy.ndarray
        (N, 3) force of each tether [N].
    torque_k : numpy.ndarray
        (N, 3) torque of each tether [N m].
    method : str
        How they were computed (``"direct"``, ``"direct-numpy"``, ``"separable"``).
    """

    alpha_n: float
    delta_n: float
    zeta: np.ndarray = field(repr=False)        # (N,) rad
    sigma_k: np.ndarray = field(repr=False)     # (N,) kg m^-1 s^-1
    force_k: np.ndarray = field(repr=False)     # (N, 3) N
    torque_k: np.ndarray = field(repr=False)    # (N, 3) N m
    method: str = "direct"

    @property
    def force(self) -> np.ndarray:
        """Total thrust (3,) [N] in T_B."""
        return self.force_k.sum(axis=0)

    @property
    def torque(self) -> np.ndarray:
        """Total torque (3,) [N m] in T_B: (E, F, G) of Eqs. (50)-(51)."""
        return self.torque_k.sum(axis=0)

    @property
    def r_hat(self) -> np.ndarray:
        return fr.rhat_body(self.alpha_n, self.delta_n)


def _angles(alpha_n: Any, delta_n: Any) -> tuple[float, float]:
    a = float(check_range("alpha_n", alpha_n, 0.0, math.pi, unit="rad"))
    d = float(check_finite("delta_n", delta_n))
    return a, d


def _sigma_k(sail: SpinningSail, sigma_k: Any) -> np.ndarray:
    if sigma_k is None:
        return np.full(sail.N, sail.sigma)
    s = np.asarray(check_range("sigma_k", sigma_k, 0.0, unit="kg/m/s"), dtype=float)
    if s.ndim == 0:
        return np.full(sail.N, float(s))
    if s.shape != (sail.N,):
        raise InputError(f"sigma_k has shape {s.shape}: must be a scalar or ({sail.N},), one value per tether")
    return s


def _shape_arrays(sail: SpinningSail, shape: TetherShape | Sequence[TetherShape] | None
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, TetherShape | None]:
    if shape is None:
        shape = sail.shape()
    if isinstance(shape, TetherShape):
        return shape.x, shape.w, shape.f, shape.fp, shape
    shapes = list(shape)
    if len(shapes) != sail.N or not all(isinstance(s, TetherShape) for s in shapes):
        raise InputError(f"shape: give one TetherShape or a sequence of {sail.N} (one per tether); got {len(shapes)} items")
    if len({s.n for s in shapes}) != 1:
        raise InputError("shape: the per-tether shapes must have the same number of quadrature points")
    return (np.stack([s.x for s in shapes]), np.stack([s.w for s in shapes]), np.stack([s.f for s in shapes]),
            np.stack([s.fp for s in shapes]), None)


def tether_loads(sail: SpinningSail, alpha_n: float, delta_n: float, *, sigma_k: Any = None,
                 shape: TetherShape | Sequence[TetherShape] | None = None, method: str = "direct",
                 centrifugal: bool = True) -> TetherLoads:
    """Tether-by-tether force and torque (ATT Eqs. 43-51) at pitch ``alpha_n`` and clock ``delta_n``.

    Parameters
    ----------
    sail : SpinningSail
        The sail.
    alpha_n : float
        Pitch angle [rad], in [0, pi].
    delta_n : float
        Clock angle [rad].
    sigma_k : float or array_like, optional
        One sigma per tether (N,) or a scalar [kg m^-1 s^-1]; default the sail's sigma.
    shape : TetherShape or sequence of TetherShape, optional
        One shape for all tethers or one per tether; default the sail's logarithmic arc with its
        exact tip.
    method : str
        ``"direct"`` integrates d x dF along every tether over (tethers x quadrature nodes) in one
        compiled pass; ``"direct-numpy"`` the same with numpy arrays; ``"separable"`` (identical
        tethers only) uses the shape integrals, O(N).
    centrifugal : bool
        Include the moment of the centrifugal load, as Eqs. (45)-(46) do (it sums to zero over
        identical tethers).

    Returns
    -------
    TetherLoads
        The per-tether loads and their sums.

    Raises
    ------
    InputError
        When an input is of the wrong type or outside its range.
    """
    if not isinstance(sail, SpinningSail):
        raise InputError(f"sail = {sail!r}: must be a SpinningSail")
    a, d = _angles(alpha_n, delta_n)
    s = _sigma_k(sail, sigma_k)
    zeta = tether_azimuths(sail.N)
    r_b = fr.rhat_body(a, d)
    rw2 = sail.rho * sail.omega**2 if centrifugal else 0.0
    x, w, f, fp, common = _shape_arrays(sail, shape)
    if method in ("direct", "direct-numpy"):
        engine = "numpy" if method == "direct-numpy" else "compiled"
        force, torque = k.tether_loads_direct(x, w, f, fp, zeta, s, r_b, sail.u, rw2, engine)
    elif method == "separable":
        if common is None:
            raise InputError("method = 'separable' needs one shape for all tethers; use method = 'direct'")
        q = k.shape_integrals(common.x, common.w, common.f, common.fp)
        force, torque = k.tether_loads_separable(q, zeta, s, r_b, sail.u, rw2)
    else:
        raise InputError(f"method = {method!r}: valid values are 'direct', 'direct-numpy' and 'separable'")
    return TetherLoads(a, d, zeta, s, force, torque, method)


def compact_loads(sail: SpinningSail, alpha_n: float, delta_n: float, *, coefficients: str = "eq8",
                  shape: TetherShape | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(F, T) in T_B of the compact model, ATT Eqs. (4) and (6).

    Parameters
    ----------
    sail : SpinningSail
        The sail.
    alpha_n : float
        Pitch angle [rad].
    delta_n : float
        Clock angle [rad].
    coefficients : str
        ``"eq8"``: P = 1 and M of Eq. (8) (i.e. Eqs. 9-10); ``"shape"``: P and M of ``shape``.
    shape : TetherShape, optional
        Default the sail's logarithmic arc with its exact tip.

    Returns
    -------
    tuple of numpy.ndarray
        The force (3,) [N] and the torque (3,) [N m].

    Raises
    ------
    InputError
        When ``coefficients`` is not a valid name or an angle is outside its range.
    """
    a, d = _angles(alpha_n, delta_n)
    if coefficients == "eq8":
        P, M = 1.0, sail.M_eq8
    elif coefficients == "shape":
        ints = (shape or sail.shape()).integrals()
        P, M = ints.P, ints.M
    else:
        raise InputError(f"coefficients = {coefficients!r}: valid values are 'eq8' and 'shape'")
    r = fr.rhat_body(a, d)
    kk = np.array([0.0, 0.0, 1.0])
    base = 0.5 * sail.N * sail.L * sail.sigma * sail.u
    force = base * ((2.0 - P) * r + (3.0 * P - 2.0) * r[2] * kk)
    torque = base * M * sail.L * np.cross(kk, r)
    return force, torque


def half_sail_sigma(sail: SpinningSail, delta_n: float, sigma1: float, sigma2: float) -> np.ndarray:
    """Per-tether sigma of the two-half-sail law (ATT Sec. 4, Fig. 8).

    ``sigma2`` on the tethers on the side of r_hat's projection on the sail plane
    (cos(zeta_k - delta_n) > 0, the side of the transverse thrust F_t), ``sigma1`` on the others.

    Parameters
    ----------
    sail : SpinningSail
        The sail.
    delta_n : float
        Clock angle [rad].
    sigma1 : float
        sigma of the low half-sail [kg m^-1 s^-1], >= 0.
    sigma2 : float
        sigma of the high half-sail [kg m^-1 s^-1], >= 0.

    Returns
    -------
    numpy.ndarray
        (N,) sigma of each tether [kg m^-1 s^-1].
    """
    d = float(check_finite("delta_n", delta_n))
    s1 = float(check_range("sigma1", sigma1, 0.0, unit="kg/m/s"))
    s2 = float(check_range("sigma2", sigma2, 0.0, unit="kg/m/s"))
    side = np.cos(tether_azimuths(sail.N) - d) > 0.0
    return np.where(side, s2, s1)
