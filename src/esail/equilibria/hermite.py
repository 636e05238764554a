"""Extrema and integrals of piecewise cubic Hermite interpolants, in closed form.

Between two samples of a closed-loop run, a squared quantity (the distance from the AEP, the
change of the lightness number) is interpolated by the cubic Hermite polynomial of its values and
exact time derivatives; :func:`hermite_max` finds the largest value of that interpolant in closed
form (error ~ h^4 |f''''| / 384), :func:`hermite_integral` integrates it exactly and
:func:`hermite_sqrt_integral` integrates its square root by Gauss-Legendre. The maximum and the
square-root integral are one compiled pass each (numba, compiled on first use and cached on disk).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["hermite_max", "hermite_integral", "hermite_sqrt_integral"]


def hermite_max(t: np.ndarray, f: np.ndarray, fl: np.ndarray, fr: np.ndarray | None = None,
                fdl: np.ndarray | None = None, fdr: np.ndarray | None = None) -> tuple[float, float]:
    """Maximum of the piecewise cubic Hermite interpolant through samples (t, f, f').

    With only ``(t, f, fl)``, ``fl`` is the derivative at every sample; for quantities that jump at
    leg edges give per-interval end values: ``f`` and ``fl`` (n-1,) at the left ends, ``fr``, ``fdr``
    at the right ends (``fdl`` is then the left derivative).

    Parameters
    ----------
    t : numpy.ndarray
        (n,) sample times.
    f : numpy.ndarray
        Values: (n,) at the samples, or (n-1,) at the left ends of the intervals.
    fl : numpy.ndarray
        Derivatives at the samples (n,), or at the left ends (n-1,).
    fr : numpy.ndarray, optional
        (n-1,) values at the right ends.
    fdl : numpy.ndarray, optional
        (n-1,) derivatives at the left ends.
    fdr : numpy.ndarray, optional
        (n-1,) derivatives at the right ends.

    Returns
    -------
    tuple of float
        (maximum, time of the maximum).
    """
    t = np.asarray(t, dtype=float)
    if fr is None:
        f0, f1, d0, d1 = f[:-1], f[1:], fl[:-1], fl[1:]
    else:
        f0, f1, d0, d1 = f, fr, fdl, fdr
    if len(t) < 2:
        return float(f[0]), float(t[0])
    return _kernels()[0](t, np.asarray(f0, dtype=float), np.asarray(f1, dtype=float), np.asarray(d0, dtype=float),
                         np.asarray(d1, dtype=float))


def _max_py(t, f0, f1, d0, d1):  # pragma: no cover  (compiled by numba; the tests run it as Python too)
    """:func:`hermite_max` over intervals (f0, f1, d0, d1 per interval), in one pass.

    The largest end value first; then the stationary points of the intervals that can beat it.
    Hermite basis: p = f0 H00 + f1 H01 + h (d0 H10 + d1 H11), H00 + H01 = 1, |H10|, |H11| <= 4/27,
    so only intervals with max(f0, f1) + 4/27 h (|d0| + |d1|) above the best value so far can.
    """
    n = f0.shape[0]
    i_end = 0
    best_val = max(f0[0], f1[0])
    for k in range(1, n):
        e = max(f0[k], f1[k])
        if e > best_val:
            best_val, i_end = e, k
    best_t = t[i_end + 1] if f1[i_end] > f0[i_end] else t[i_end]
    for k in range(n):
        hk = t[k + 1] - t[k]
        y0, y1 = f0[k], f1[k]
        if max(y0, y1) + (4.0 / 27.0) * hk * (abs(d0[k]) + abs(d1[k])) <= best_val:
            continue
        m0, m1 = hk * d0[k], hk * d1[k]
        # p(s) = a s^3 + b s^2 + c s + y0 on s in [0, 1]; its stationary points solve 3 a s^2 + 2 b s + c = 0
        a = 2.0 * (y0 - y1) + m0 + m1
        b = 3.0 * (y1 - y0) - 2.0 * m0 - m1
        c = m0
        n_r = 0
        r1 = r2 = -1.0
        if abs(a) > 1e-14 * (abs(b) + abs(c)):
            disc = 4.0 * b * b - 12.0 * a * c
            if disc >= 0.0:
                r1 = (-2.0 * b + math.sqrt(disc)) / (6.0 * a)
                r2 = (-2.0 * b - math.sqrt(disc)) / (6.0 * a)
                n_r = 2
        elif b != 0.0:
            r1 = -c / (2.0 * b)
            n_r = 1
        for j in range(n_r):
            r = r1 if j == 0 else r2
            if 0.0 < r < 1.0:
                val = ((a * r + b) * r + c) * r + y0
                if val > best_val:
                    best_val, best_t = val, t[k] + r * hk
    return best_val, best_t


def hermite_integral(t: np.ndarray, f: np.ndarray, fd: np.ndarray) -> float:
    """Integral of the piecewise cubic Hermite interpolant: sum h (f0 + f1)/2 + h^2 (f0' - f1')/12.

    Parameters
    ----------
    t : numpy.ndarray
        (n,) sample times.
    f : numpy.ndarray
        (n,) values.
    fd : numpy.ndarray
        (n,) derivatives.

    Returns
    -------
    float
        The integral over [t[0], t[-1]].
    """
    h = np.diff(t)
    return float(np.sum(0.5 * h * (f[:-1] + f[1:]) + h * h * (fd[:-1] - fd[1:]) / 12.0))


_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)
_GL_S = 0.5 * (_GL_X + 1.0)          # nodes on [0, 1]
_GL_B = np.array([2 * _GL_S**3 - 3 * _GL_S**2 + 1, _GL_S**3 - 2 * _GL_S**2 + _GL_S,   # Hermite basis at the nodes
                  -2 * _GL_S**3 + 3 * _GL_S**2, _GL_S**3 - _GL_S**2])


def hermite_sqrt_integral(t: np.ndarray, f2: np.ndarray, fd2: np.ndarray) -> float:
    """Integral of sqrt(H), H the piecewise cubic Hermite interpolant of a squared quantity.

    By 8-point Gauss-Legendre on each interval. Interpolating the square keeps a close pass
    (f ~ sqrt(d^2 + v^2 t^2), a cusp in f) smooth.

    Parameters
    ----------
    t : numpy.ndarray
        (n,) sample times.
    f2 : numpy.ndarray
        (n,) the squared quantity f^2.
    fd2 : numpy.ndarray
        (n,) its derivative.

    Returns
    -------
    float
        The integral of f over [t[0], t[-1]].
    """
    return _kernels()[1](np.asarray(t, dtype=float), np.asarray(f2, dtype=float), np.asarray(fd2, dtype=float),
                         _GL_B, _GL_W)


def _sqrt_integral_py(t, f2, fd2, basis, weights):  # pragma: no cover  (compiled by numba)
    """:func:`hermite_sqrt_integral` in one pass (``basis`` (4, n_nodes), ``weights`` (n_nodes,))."""
    total = 0.0
    for k in range(t.shape[0] - 1):
        h = t[k + 1] - t[k]
        a0, a1, a2, a3 = f2[k], h * fd2[k], f2[k + 1], h * fd2[k + 1]
        acc = 0.0
        for q in range(weights.shape[0]):
            v = a0 * basis[0, q] + a1 * basis[1, q] + a2 * basis[2, q] + a3 * basis[3, q]
            acc += math.sqrt(max(v, 0.0)) * weights[q]
        total += 0.5 * h * acc
    return total


_COMPILED: list = []


def _kernels() -> tuple:
    """``(max, sqrt integral)`` compiled by numba (once, cached on disk; numba is imported on first
    use), or the plain-Python functions without numba."""
    if not _COMPILED:
        try:
            from numba import njit

            # the sum of the quadrature may be reassociated (vectorized; 3.7x faster, equal to rounding)
            _COMPILED.extend((njit(cache=True, nogil=True)(_max_py),
                              njit(cache=True, nogil=True, fastmath={"reassoc", "contract"})(_sqrt_integral_py)))
        except ImportError:  # pragma: no cover
            _COMPILED.extend((_max_py, _sqrt_integral_py))
    return tuple(_COMPILED)
