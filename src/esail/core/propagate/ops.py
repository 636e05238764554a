"""The ``ops`` namespaces: the elementary functions an equation of motion is written against.

An ``rhs(t, y, p, ops)`` or event function uses arithmetic and the functions of ``ops`` only, so
that the one function is evaluated numerically (:data:`NUMPY_OPS`: floats and numpy arrays) and
symbolically (:func:`heyoka_ops`: heyoka expressions, compiled into a Taylor integrator). The
forward-mode dual numbers of :mod:`esail.core.propagate.dual` wrap either namespace.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from ...errors import InputError

__all__ = ["Ops", "NUMPY_OPS", "heyoka_ops"]


@dataclass(frozen=True)
class Ops:
    """Elementary functions an ``rhs`` or event function may use, one namespace per evaluator.

    Arithmetic (``+ - * / **``) works on both heyoka expressions and floats and needs no entry.
    Comparisons ``lt gt lte gte`` return 1.0 or 0.0, ``select(c, a, b)`` is ``a`` where ``c``
    is non-zero else ``b`` (heyoka's semantics). heyoka-style aliases ``asin acos atan asinh
    acosh atanh`` exist beside the numpy names. There is no ``abs``: write ``sqrt(x**2)`` or,
    better, an event where the sign changes.

    Parameters
    ----------
    sqrt, exp, expm1, log, log1p : callable
        Square root, exponential, ``exp(x) - 1``, natural logarithm, ``log(1 + x)``.
    sin, cos, tan, arcsin, arccos, arctan : callable
        Circular functions and their inverses (angles in rad).
    atan2 : callable
        ``atan2(y, x)``, the angle of the point ``(x, y)`` in (-pi, pi] rad.
    sinh, cosh, tanh, arcsinh, arccosh, arctanh : callable
        Hyperbolic functions and their inverses.
    erf, sigmoid : callable
        The error function and the logistic function ``1 / (1 + exp(-x))``.
    select : callable
        ``select(c, a, b)``: ``a`` where ``c`` is non-zero, else ``b``.
    lt, gt, lte, gte : callable
        Comparisons ``a < b``, ``a > b``, ``a <= b``, ``a >= b`` as 1.0 or 0.0.
    sum : callable
        The sum of a sequence of terms (heyoka's balanced ``sum`` symbolically).
    pi : float or heyoka.expression
        The number pi in this namespace.
    """

    sqrt: Callable
    exp: Callable
    expm1: Callable
    log: Callable
    log1p: Callable
    sin: Callable
    cos: Callable
    tan: Callable
    arcsin: Callable
    arccos: Callable
    arctan: Callable
    atan2: Callable
    sinh: Callable
    cosh: Callable
    tanh: Callable
    arcsinh: Callable
    arccosh: Callable
    arctanh: Callable
    erf: Callable
    sigmoid: Callable
    select: Callable
    lt: Callable
    gt: Callable
    lte: Callable
    gte: Callable
    sum: Callable
    pi: Any

    @staticmethod
    def powi(x: Any, n: int) -> Any:
        """``x**n`` for an integer ``n >= 1`` as repeated products.

        Use it for powers of a quantity that can be zero: heyoka's Taylor recurrence for
        ``x**a`` divides by ``x`` (``x**2`` excepted), which stalls or breaks the integrator
        where ``x`` is 0.

        Parameters
        ----------
        x : float, numpy.ndarray or heyoka.expression
            The base, in any unit.
        n : int
            The exponent, an integer >= 1.

        Returns
        -------
        float, numpy.ndarray or heyoka.expression
            ``x * x * ... * x`` (``n`` factors).

        Raises
        ------
        esail.errors.InputError
            If ``n`` is not an integer >= 1.
        """
        if int(n) != n or n < 1:
            raise InputError(f"n = {n!r}: powi needs an integer >= 1")
        out = x
        for _ in range(int(n) - 1):
            out = out * x
        return out

    @property
    def asin(self) -> Callable:
        """Alias of :attr:`arcsin` (heyoka's name)."""
        return self.arcsin

    @property
    def acos(self) -> Callable:
        """Alias of :attr:`arccos` (heyoka's name)."""
        return self.arccos

    @property
    def atan(self) -> Callable:
        """Alias of :attr:`arctan` (heyoka's name)."""
        return self.arctan

    @property
    def asinh(self) -> Callable:
        """Alias of :attr:`arcsinh` (heyoka's name)."""
        return self.arcsinh

    @property
    def acosh(self) -> Callable:
        """Alias of :attr:`arccosh` (heyoka's name)."""
        return self.arccosh

    @property
    def atanh(self) -> Callable:
        """Alias of :attr:`arctanh` (heyoka's name)."""
        return self.arctanh


def _np_cmp(op: Callable) -> Callable:
    return lambda a, b: np.asarray(op(a, b), dtype=float) * 1.0


def _scipy_erf():
    from scipy.special import erf

    return erf


NUMPY_OPS = Ops(
    sqrt=np.sqrt, exp=np.exp, expm1=np.expm1, log=np.log, log1p=np.log1p,
    sin=np.sin, cos=np.cos, tan=np.tan,
    arcsin=np.arcsin, arccos=np.arccos, arctan=np.arctan, atan2=np.arctan2,
    sinh=np.sinh, cosh=np.cosh, tanh=np.tanh,
    arcsinh=np.arcsinh, arccosh=np.arccosh, arctanh=np.arctanh,
    erf=lambda x: _scipy_erf()(x),
    sigmoid=lambda x: 1.0 / (1.0 + np.exp(-x)),
    select=lambda c, a, b: np.where(np.asarray(c) != 0, a, b),
    lt=_np_cmp(np.less), gt=_np_cmp(np.greater),
    lte=_np_cmp(np.less_equal), gte=_np_cmp(np.greater_equal),
    sum=lambda terms: sum(terms[1:], terms[0]),
    pi=math.pi,
)
"""The numpy namespace: evaluates an ``rhs`` on floats or arrays."""

_HEYOKA_OPS: Ops | None = None


def hy():
    """heyoka, imported on first use (keeps ``import esail`` fast for scipy-only work)."""
    import heyoka

    return heyoka


def heyoka_ops() -> Ops:
    """The heyoka namespace: evaluates an ``rhs`` symbolically (heyoka expressions).

    Returns
    -------
    Ops
        heyoka's functions under the names of :class:`Ops` (built once, on first use).
    """
    global _HEYOKA_OPS
    if _HEYOKA_OPS is None:
        h = hy()
        _HEYOKA_OPS = Ops(
            sqrt=h.sqrt, exp=h.exp, expm1=h.expm1, log=h.log, log1p=h.log1p,
            sin=h.sin, cos=h.cos, tan=h.tan,
            arcsin=h.asin, arccos=h.acos, arctan=h.atan, atan2=h.atan2,
            sinh=h.sinh, cosh=h.cosh, tanh=h.tanh,
            arcsinh=h.asinh, arccosh=h.acosh, arctanh=h.atanh,
            erf=h.erf, sigmoid=h.sigmoid, select=h.select,
            lt=h.lt, gt=h.gt, lte=h.lte, gte=h.gte,
            sum=lambda terms: h.sum(list(terms)),
            pi=h.pi,
        )
    return _HEYOKA_OPS
