"""Extrema and integrals of piecewise cubic Hermite interpolants, in closed form.

Between two samples of a closed-loop run, a squared quantity (the distance from the AEP, the
change of the lightness number) is interpolated by the cubic Hermite polynomial of its values and
exact time derivatives; :func:`hermite_max` finds the largest value of that interpolant in closed
form (error ~ h^4 |f''''| / 384), :func:`hermite_integral` integrates it exactly and
:func:`hermite_sqrt_integral` integrates its square root by Gauss-Legendre.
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
    h = np.diff(t)
    if len(h) == 0:
        return float(f[0]), float(t[0])
    ends = np.maximum(f0, f1)
    i_end = int(np.argmax(ends))
    best_val = float(ends[i_end])
    best_t = float(t[i_end + 1] if f1[i_end] > f0[i_end] else t[i_end])
    # Hermite basis: p = f0 H00 + f1 H01 + h (d0 H10 + d1 H11), H00 + H01 = 1, |H10|, |H11| <= 4/27,
    # so only intervals with max(f0, f1) + 4/27 h (|d0| + |d1|) above the best end value can beat it
    bound = ends + (4.0 / 27.0) * h * (np.abs(d0) + np.abs(d1))
    cand = np.nonzero(bound > best_val)[0]
    cand = cand[np.argsort(-bound[cand])]
    for k in cand.tolist():      # best bound first, plain floats (a handful of intervals)
        if bound[k] <= best_val:
            break
        y0, y1, hk = float(f0[k]), float(f1[k]), float(h[k])
        m0, m1 = hk * float(d0[k]), hk * float(d1[k])
        # p(s) = a s^3 + b s^2 + c s + y0 on s in [0, 1]; its stationary points solve 3 a s^2 + 2 b s + c = 0
        a = 2.0 * (y0 - y1) + m0 + m1
        b = 3.0 * (y1 - y0) - 2.0 * m0 - m1
        c = m0
        if abs(a) > 1e-14 * (abs(b) + abs(c)):
            disc = 4.0 * b * b - 12.0 * a * c
            roots = () if disc < 0 else ((-2.0 * b + math.sqrt(disc)) / (6.0 * a), (-2.0 * b - math.sqrt(disc)) / (6.0 * a))
        else:
            roots = (-c / (2.0 * b),) if b != 0 else ()
        for r in roots:
            if 0.0 < r < 1.0:
                val = ((a * r + b) * r + c) * r + y0
                if val > best_val:
                    best_val, best_t = val, float(t[k]) + r * hk
    return float(best_val), float(best_t)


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
    h = np.diff(t)
    H = (np.outer(f2[:-1], _GL_B[0]) + np.outer(h * fd2[:-1], _GL_B[1]) + np.outer(f2[1:], _GL_B[2])
         + np.outer(h * fd2[1:], _GL_B[3]))
    return float(np.sum(0.5 * h * (np.sqrt(np.maximum(H, 0.0)) @ _GL_W)))
