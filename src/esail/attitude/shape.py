"""Tether shapes: the curve f(x) a tether takes in its plane (i_k, k), with its quadrature.

A shape is given on the radial abscissa x in [0, x_t] (x_t: radial distance of the tip); f is the
distance from the (x_B, y_B) plane, positive downstream. The tether's arc length is L.

* :meth:`TetherShape.log_arc` -- the natural-logarithm arc f = b_l L ln(1 + x/L) of
  Bassetto, Mengali & Quarta (2019), Eqs. (34)-(35); the tip either where the arc length is L
  (``tip="arc"``, exact) or at x_t = L (``tip="L"``, the paper's approximation).
* :meth:`TetherShape.from_function` -- any user shape f(x) [m] (and optionally f'(x)).
* :meth:`TetherShape.flat` -- a straight tether in the sail plane (no torque: M = 0, P = 1).

The shape integrals (:meth:`TetherShape.integrals`) give the compact coefficients
P = (1/L) int dx / sqrt(1 + f'^2) and M = (1/L^2) int (f + x f' + 2 f f'^2) / sqrt(1 + f'^2) dx of
Eqs. (4) and (6) for this shape, with no small-slope approximation (docs/attitude.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from ..errors import InputError, check_range
from . import kernels as k

__all__ = ["TetherShape", "ShapeIntegrals", "QUADRATURE_POINTS"]

QUADRATURE_POINTS = 32   # Gauss-Legendre nodes; the log arc converges to rounding with about 16


@dataclass(frozen=True)
class ShapeIntegrals:
    """Integrals along one tether (see :func:`esail.attitude.kernels.shape_integrals`).

    Parameters
    ----------
    L : float
        Tether length [m].
    arc : float
        int ds, the arc length of the sampled shape [m].
    q_pf : float
        int ds/(1+f'^2) = P L [m] (the Sun-facing thrust).
    q_r : float
        int f' ds/(1+f'^2) [m].
    q_c : float
        int (x + f f') ds/(1+f'^2) [m^2] (exact Eq. 37).
    q_f : float
        int f ds [m^2].
    q_a : float
        int (x f' + f f'^2) ds/(1+f'^2) [m^2].
    q_m : float
        q_f + q_a = M L^2 [m^2] (exact Eq. 38).
    q_x : float
        int x ds [m^2].
    q_xf : float
        int x f ds [m^3] (exact Eq. 39).
    """

    L: float
    arc: float
    q_pf: float
    q_r: float
    q_c: float
    q_f: float
    q_a: float
    q_m: float
    q_x: float
    q_xf: float

    @property
    def P(self) -> float:
        """Thrust shape coefficient P = q_pf / L (ATT Eq. 4; the Sun-facing thrust is P N L sigma u)."""
        return self.q_pf / self.L

    @property
    def M(self) -> float:
        """Torque shape coefficient M = q_m / L^2 (ATT Eq. 6)."""
        return self.q_m / self.L**2

    def as_dict(self) -> dict[str, float]:
        return {name: getattr(self, name) for name in
                ("arc", "q_pf", "q_r", "q_c", "q_f", "q_a", "q_m", "q_x", "q_xf")}


def _gauss(n: int, x_t: float) -> tuple[np.ndarray, np.ndarray]:
    xg, wg = np.polynomial.legendre.leggauss(n)
    return 0.5 * x_t * (xg + 1.0), 0.5 * x_t * wg


def _check_n(n: Any) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 4 <= n <= 4096:
        raise InputError(f"n = {n!r}: the number of quadrature points must be an integer in [4, 4096]")
    return int(n)


@dataclass(frozen=True, eq=False)
class TetherShape:
    """One tether's shape sampled at Gauss-Legendre nodes on [0, x_t].

    Parameters
    ----------
    L : float
        Tether length [m].
    x_t : float
        Radial distance of the tip [m].
    x : numpy.ndarray
        Quadrature nodes [m].
    w : numpy.ndarray
        Weights (in dx) [m].
    f : numpy.ndarray
        The shape at the nodes [m].
    fp : numpy.ndarray
        Its slope [-].
    label : str
        A name (figures).
    fn : callable or None
        The shape function f(x) [m] (for plotting and re-sampling).
    fpn : callable or None
        Its derivative.
    """

    L: float
    x_t: float
    x: np.ndarray = field(repr=False)
    w: np.ndarray = field(repr=False)
    f: np.ndarray = field(repr=False)
    fp: np.ndarray = field(repr=False)
    label: str = "shape"
    fn: Callable[[np.ndarray], np.ndarray] | None = field(default=None, repr=False, compare=False)
    fpn: Callable[[np.ndarray], np.ndarray] | None = field(default=None, repr=False, compare=False)

    # ---- constructors -----------------------------------------------------------------------

    @classmethod
    def log_arc(cls, L: float, b_l: float, tip: str = "arc", n: int = QUADRATURE_POINTS) -> "TetherShape":
        """f = b_l L ln(1 + x/L) (ATT Eq. 34). ``tip="arc"``: x_t where the arc length is L;
        ``tip="L"``: x_t = L, the paper's approximation below Eq. (35)."""
        L = float(check_range("L", L, 0.0, 1e6, lo_open=True, unit="m"))
        b_l = float(check_range("b_l", b_l, 0.0, 10.0))
        n = _check_n(n)

        def fn(x: np.ndarray) -> np.ndarray:
            return b_l * L * np.log1p(np.asarray(x, dtype=float) / L)

        def fpn(x: np.ndarray) -> np.ndarray:
            return b_l / (1.0 + np.asarray(x, dtype=float) / L)

        x_t = _tip(L, fpn, tip, n)
        return cls._sample(L, x_t, fn, fpn, n, f"log arc b_l = {b_l:.5g}")

    @classmethod
    def flat(cls, L: float, n: int = QUADRATURE_POINTS) -> "TetherShape":
        """A straight tether in the sail plane (f = 0)."""
        L = float(check_range("L", L, 0.0, 1e6, lo_open=True, unit="m"))

        def zero(x: np.ndarray) -> np.ndarray:
            return np.zeros_like(np.asarray(x, dtype=float))

        return cls._sample(L, L, zero, zero, _check_n(n), "flat")

    @classmethod
    def from_function(cls, L: float, f: Callable[[np.ndarray], Any], fprime: Callable[[np.ndarray], Any] | None = None,
                      x_t: float | None = None, n: int = 64, label: str = "user shape") -> "TetherShape":
        """A user shape ``f(x)`` [m] on [0, L] (vectorised over numpy arrays of x [m]).

        ``fprime`` gives f'(x); without it the slope comes from a degree-64 Chebyshev interpolant of
        f on [0, L]. ``x_t`` [m]: radial distance of the tip; by default the x where the arc length
        reaches L. A shape that is not finite (NaN, infinity, or a value of the wrong shape) raises
        :class:`InputError`.
        """
        L = float(check_range("L", L, 0.0, 1e6, lo_open=True, unit="m"))
        n = _check_n(n)
        if not callable(f):
            raise InputError(f"f = {f!r}: the shape must be a callable f(x) returning metres")
        fn = _checked(f, "f", L)
        if fprime is None:
            cheb = np.polynomial.Chebyshev.interpolate(fn, 64, domain=[0.0, L])
            dcheb = cheb.deriv()

            def fpn(x: np.ndarray) -> np.ndarray:
                return dcheb(np.asarray(x, dtype=float))
        else:
            if not callable(fprime):
                raise InputError(f"fprime = {fprime!r}: must be a callable f'(x) (dimensionless)")
            fpn = _checked(fprime, "fprime", L)
        if x_t is None:
            x_tip = _tip(L, fpn, "arc", n)
        else:
            x_tip = float(check_range("x_t", x_t, 0.0, L, lo_open=True, unit="m"))
        return cls._sample(L, x_tip, fn, fpn, n, label)

    @classmethod
    def _sample(cls, L: float, x_t: float, fn: Callable, fpn: Callable, n: int, label: str) -> "TetherShape":
        x, w = _gauss(n, x_t)
        f = np.asarray(fn(x), dtype=float)
        fp = np.asarray(fpn(x), dtype=float)
        return cls(L, x_t, x, w, f, fp, label, fn, fpn)

    # ---- derived ------------------------------------------------------------------------------

    @property
    def n(self) -> int:
        return int(self.x.shape[-1])

    @property
    def arc_length(self) -> float:
        """Arc length of the sampled tether [m] (= L for ``tip="arc"``)."""
        return float(np.sum(self.w * np.sqrt(1.0 + self.fp**2)))

    def integrals(self) -> ShapeIntegrals:
        """The shape integrals (exact for this shape, to quadrature accuracy)."""
        return ShapeIntegrals(self.L, **k.shape_integrals(self.x, self.w, self.f, self.fp))

    @property
    def P(self) -> float:
        return self.integrals().P

    @property
    def M(self) -> float:
        return self.integrals().M

    def tip_height(self) -> float:
        """f(x_t) [m]."""
        return float(self.fn(np.array([self.x_t]))[0]) if self.fn is not None else math.nan


def _checked(fun: Callable, name: str, L: float) -> Callable[[np.ndarray], np.ndarray]:
    """Wrap a user function so that it returns a finite float array of the input's shape."""
    probe = np.linspace(0.0, L, 257)

    def call(x: np.ndarray) -> np.ndarray:
        xa = np.asarray(x, dtype=float)
        try:
            with np.errstate(all="ignore"):
                out = np.asarray(fun(xa), dtype=float)
        except (TypeError, ValueError, ArithmeticError) as exc:
            raise InputError(f"{name}(x) failed on an array of x in [0, {L:g}] m: {exc}") from None
        out = np.broadcast_to(out, xa.shape) if out.shape != xa.shape and out.size in (1,) else out
        if out.shape != xa.shape:
            raise InputError(f"{name}(x) returned shape {out.shape} for x of shape {xa.shape}: "
                             "it must be vectorised (one value per x)")
        if not np.all(np.isfinite(out)):
            bad = xa[~np.isfinite(out)].ravel()[0]
            raise InputError(f"{name}(x) is not finite at x = {bad:g} m: the tether shape must be finite on [0, L]")
        return out

    call(probe)
    return call


def _tip(L: float, fpn: Callable, tip: str, n: int) -> float:
    """Radial distance of the tip: x_t = L (``"L"``) or the x where int_0^x sqrt(1+f'^2) = L (``"arc"``)."""
    if tip == "L":
        return L
    if tip != "arc":
        raise InputError(f"tip = {tip!r}: valid values are 'arc' (arc length L) and 'L' (x_t = L)")
    from scipy.optimize import brentq

    def excess(x_t: float) -> float:
        x, w = _gauss(n, x_t)
        return float(np.sum(w * np.sqrt(1.0 + np.asarray(fpn(x), dtype=float) ** 2))) - L

    if excess(L) <= 0.0:      # a flat tether (or one folding back): the tip is at L
        return L
    return float(brentq(excess, 1e-9 * L, L, xtol=1e-15 * L, rtol=4 * np.finfo(float).eps))
