"""Forward-mode automatic differentiation over the propagation layer's ``ops`` namespaces.

A function written **once** against ``ops`` is differentiated here by dual numbers, not by hand:
the transfer problem writes its Hamiltonian once (:func:`esail.transfer.hamiltonian.hamiltonian`)
and derives the canonical equations dx/dt = dH/dlambda, dlambda/dt = -dH/dx and their variational
equations from it. The same code runs on heyoka expressions
(:func:`esail.core.propagate.heyoka_ops`: the derivatives become compiled Taylor code) and on
numpy floats (:data:`esail.core.propagate.NUMPY_OPS`: the scipy cross-check backend and the
numeric checks).

A :class:`Dual` is ``v + sum_k d[k] eps_k`` with nilpotent ``eps_k``. Duals nest: a Dual whose
``v`` and ``d`` entries are themselves Duals carries second derivatives. Each Dual has a
``tag``; in an operation between two Duals the one with the higher tag is the outer layer and
the other is a constant of it (the usual guard against perturbation confusion). Structural
zeros (the float ``0.0``) are kept out of the expressions, so a derivative that vanishes
identically (dH/dtheta) is the number 0.0, not a heyoka expression.
"""

from __future__ import annotations

import itertools
from typing import Any, Callable, Sequence

__all__ = ["Dual", "DualOps", "gradient", "new_tag"]

_TAGS = itertools.count(1)


def new_tag() -> int:
    """A fresh tag for an outer layer of duals.

    Returns
    -------
    int
        A tag larger than every tag handed out before.
    """
    return next(_TAGS)


def _zero(x: Any) -> bool:
    return type(x) is float and x == 0.0


def _one(x: Any) -> bool:
    return type(x) is float and x == 1.0


def _add(a: Any, b: Any) -> Any:
    if _zero(a):
        return b
    if _zero(b):
        return a
    return a + b


def _mul(a: Any, b: Any) -> Any:
    if _zero(a) or _zero(b):
        return 0.0
    if _one(a):
        return b
    if _one(b):
        return a
    return a * b


def _neg(a: Any) -> Any:
    return 0.0 if _zero(a) else -a


class Dual:
    """A value with first-order tangents: ``v + sum_k d[k] eps_k`` (see the module docstring).

    Parameters
    ----------
    v : float, heyoka.expression or Dual
        The value (a Dual of a lower tag for nested derivatives).
    d : sequence
        The tangents, one per perturbation ``eps_k`` (the float 0.0 for a structural zero).
    tag : int
        The layer (:func:`new_tag`); the higher tag is the outer layer.
    """

    __slots__ = ("v", "d", "tag")

    def __init__(self, v: Any, d: Sequence[Any], tag: int) -> None:
        self.v = v
        self.d = tuple(d)
        self.tag = tag

    # a constant of this layer: anything that is not a Dual of the same or a higher tag
    def _split(self, other: Any) -> tuple[bool, Any]:
        if isinstance(other, Dual) and other.tag == self.tag:
            return True, other
        if isinstance(other, Dual) and other.tag > self.tag:
            return False, NotImplemented
        return False, other

    def __add__(self, other: Any) -> Any:
        same, o = self._split(other)
        if o is NotImplemented:
            return NotImplemented
        if same:
            return Dual(_add(self.v, o.v), [_add(a, b) for a, b in zip(self.d, o.d)], self.tag)
        return Dual(_add(self.v, o), self.d, self.tag)

    __radd__ = __add__

    def __neg__(self) -> "Dual":
        return Dual(_neg(self.v), [_neg(a) for a in self.d], self.tag)

    def __sub__(self, other: Any) -> Any:
        same, o = self._split(other)
        if o is NotImplemented:
            return NotImplemented
        if same:
            return Dual(_add(self.v, _neg(o.v)), [_add(a, _neg(b)) for a, b in zip(self.d, o.d)],
                        self.tag)
        return Dual(_add(self.v, _neg(o)), self.d, self.tag)

    def __rsub__(self, other: Any) -> Any:
        return (-self).__add__(other)

    def __mul__(self, other: Any) -> Any:
        same, o = self._split(other)
        if o is NotImplemented:
            return NotImplemented
        if same:
            return Dual(_mul(self.v, o.v),
                        [_add(_mul(self.v, b), _mul(a, o.v)) for a, b in zip(self.d, o.d)], self.tag)
        return Dual(_mul(self.v, o), [_mul(a, o) for a in self.d], self.tag)

    __rmul__ = __mul__

    def reciprocal(self) -> "Dual":
        """``1 / self``.

        Returns
        -------
        Dual
            The reciprocal, with tangents ``-d / v**2``.
        """
        inv = 1.0 / self.v
        m = _neg(_mul(inv, inv))
        return Dual(inv, [_mul(m, a) for a in self.d], self.tag)

    def __truediv__(self, other: Any) -> Any:
        same, o = self._split(other)
        if o is NotImplemented:
            return NotImplemented
        if same:
            return self * o.reciprocal()
        inv = 1.0 / o
        return Dual(_mul(self.v, inv), [_mul(a, inv) for a in self.d], self.tag)

    def __rtruediv__(self, other: Any) -> Any:
        return self.reciprocal() * other

    def __pow__(self, n: Any) -> "Dual":
        if isinstance(n, Dual):
            raise TypeError("Dual ** Dual is not supported")
        if isinstance(n, int) and n >= 1:
            out = self
            for _ in range(n - 1):
                out = out * self
            return out
        p = self.v ** (n - 1.0)
        return Dual(_mul(p, self.v), [_mul(_mul(n, p), a) for a in self.d], self.tag)


class DualOps:
    """An ``ops`` namespace that differentiates: wraps a base namespace (numpy or heyoka).

    Only what the transfer equations use is differentiable here (``sqrt`` and arithmetic);
    ``select``, comparisons and the like pass through for non-dual arguments only.

    Parameters
    ----------
    base : Ops or DualOps
        The namespace of the values (:data:`~esail.core.propagate.NUMPY_OPS` or
        :func:`~esail.core.propagate.heyoka_ops`).
    """

    def __init__(self, base: Any) -> None:
        self.base = base
        self.pi = base.pi

    def sqrt(self, x: Any) -> Any:
        """Square root, differentiable.

        Parameters
        ----------
        x : float, heyoka.expression or Dual
            The argument.

        Returns
        -------
        float, heyoka.expression or Dual
            ``sqrt(x)``, with tangents ``d / (2 sqrt(v))`` for a Dual.
        """
        if not isinstance(x, Dual):
            return self.base.sqrt(x)
        s = self.sqrt(x.v)
        half_inv = 0.5 / s
        return Dual(s, [_mul(a, half_inv) for a in x.d], x.tag)

    def powi(self, x: Any, n: int) -> Any:
        """``x**n`` for an integer ``n >= 1`` as repeated products (see :meth:`Ops.powi`).

        Parameters
        ----------
        x : float, heyoka.expression or Dual
            The base.
        n : int
            The exponent, >= 1.

        Returns
        -------
        float, heyoka.expression or Dual
            ``x * ... * x`` (``n`` factors).
        """
        out = x
        for _ in range(int(n) - 1):
            out = out * x
        return out

    def __getattr__(self, name: str) -> Callable:
        fn = getattr(self.base, name)

        def plain_only(*args: Any) -> Any:
            if any(isinstance(a, Dual) for a in args):
                raise TypeError(f"ops.{name} is not differentiable in esail.core.propagate.dual")
            return fn(*args)

        return plain_only


def gradient(fn: Callable[[list, Any], Any], y: Sequence[Any], ops: Any) -> list[Any]:
    """The gradient of the scalar ``fn(y, ops)`` with respect to every entry of ``y``.

    Parameters
    ----------
    fn : callable
        ``fn(y, ops)``, a scalar written against ``ops``.
    y : sequence
        The point; entries may be plain values or Duals of lower tags (a variational layer).
    ops : Ops or DualOps
        The base namespace (numpy or heyoka), or a :class:`DualOps` already.

    Returns
    -------
    list
        ``d fn / d y[i]`` for every ``i`` (Duals of the lower layers where ``y`` holds them;
        the float 0.0 where ``fn`` does not depend on ``y[i]``).
    """
    tag = new_tag()
    n = len(y)
    seeded = [Dual(y[i], [1.0 if j == i else 0.0 for j in range(n)], tag) for i in range(n)]
    dops = ops if isinstance(ops, DualOps) else DualOps(ops)
    out = fn(seeded, dops)
    if not isinstance(out, Dual) or out.tag != tag:
        return [0.0] * n
    return list(out.d)
