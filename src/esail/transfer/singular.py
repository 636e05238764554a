"""Singular arcs of the minimum-time problem: the singular throttle and the singular-arc dynamics.

On a singular arc the switching function of a thrust-on mode, phi = k0 . lam + k1 |lam| (the
maximised H' over a_c (r_E/r)^n, see :mod:`esail.transfer.hamiltonian`; refined model: d lam_u
+ R |lam|, Quarta & Mengali 2016 Eq. 40), vanishes identically, so the maximum principle leaves
the throttle tau in (0, 1) undetermined; it follows from d^2 phi / dt^2 = 0. phi depends on
lam_u and lam_v only, whose rates do not contain tau (the thrust term does not depend on u, v),
so d phi/dt = grad phi . f0 =: F1(y) and d^2 phi/dt^2 = grad F1 . f0 + tau grad F1 . f1 with
f = f0 + tau f1 the canonical equations split into their coast part and their thrust part;

    tau_s(y) = -(grad F1 . f0) / (grad F1 . f1).

Both directional derivatives come from forward-mode duals over the one Hamiltonian
(:mod:`esail.core.propagate.dual`), so they run on heyoka expressions (compiled into the Taylor
integrator) and on floats. On the arc the canonical equations are those of the mode with the
thrust scale a_c tau_s(y) held fixed while H is differentiated (dH/dtau = phi = 0 there).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from ..core.propagate.dual import Dual, DualOps, new_tag
from .kernels import canonical_rhs
from .hamiltonian import N_STATE, PAR_NAMES, STATE_NAMES

__all__ = ["switching", "switching_rate", "singular_throttle", "singular_rhs", "singular_system", "SINGULAR",
           "split_rhs", "legendre_clebsch"]

SINGULAR = -1          # the mode index of a singular arc in a structure


def switching(y: Sequence[Any], p: Sequence[Any], ops: Any) -> Any:
    """The switching function phi = k0_r lam_u + k0_theta lam_v + k1 |lam| of a mode.

    Parameters
    ----------
    y : sequence
        States and costates (canonical; floats, arrays or heyoka expressions).
    p : sequence
        The mode's parameters (a_c, k0_r, k0_theta, k1).
    ops : object
        The operations of the propagation layer (``NUMPY_OPS``, heyoka's, or duals).

    Returns
    -------
    Any
        phi (canonical), of the type of ``y``.
    """
    lam_u, lam_v = y[6], y[7]
    return p[1] * lam_u + p[2] * lam_v + p[3] * ops.sqrt(lam_u * lam_u + lam_v * lam_v)


def split_rhs(y: Sequence[Any], p: Sequence[Any], ops: Any, exponent: float) -> tuple[list, list]:
    """The canonical equations split into their coast part f0 and their thrust part f1 at tau = 1.

    Parameters
    ----------
    y : sequence
        States and costates (canonical).
    p : sequence
        The mode's parameters.
    ops : object
        The operations of the propagation layer.
    exponent : float
        The thrust's exponent n of (r_E/r)^n.

    Returns
    -------
    tuple of list
        (f0, f1).
    """
    coast = [0.0, *p[1:4]]
    f0 = canonical_rhs(y, coast, ops, exponent)
    f = canonical_rhs(y, list(p[:4]), ops, exponent)
    return f0, [a - b if not (type(b) is float and b == 0.0) else a for a, b in zip(f, f0)]


def switching_rate(y: Sequence[Any], p: Sequence[Any], ops: Any, exponent: float = 1.0) -> Any:
    """d phi / dt (independent of tau).

    Parameters
    ----------
    y : sequence
        States and costates (canonical).
    p : sequence
        The mode's parameters.
    ops : object
        The operations of the propagation layer.
    exponent : float
        The thrust's exponent n.

    Returns
    -------
    Any
        d phi / dt (canonical).
    """
    f0, _ = split_rhs(y, p, ops, exponent)
    lam_u, lam_v = y[6], y[7]
    lam = ops.sqrt(lam_u * lam_u + lam_v * lam_v)
    return (p[1] + p[3] * lam_u / lam) * f0[6] + (p[2] + p[3] * lam_v / lam) * f0[7]


def _rate_derivatives(y: Sequence[Any], p: Sequence[Any], ops: Any, exponent: float) -> tuple[Any, Any]:
    """(grad F1 . f0, grad F1 . f1), F1 = d phi/dt, by forward-mode duals."""
    f0, f1 = split_rhs(y, p, ops, exponent)
    tag = new_tag()
    yd = [Dual(y[i], [f0[i], f1[i]], tag) for i in range(N_STATE)]
    rate = switching_rate(yd, p, DualOps(ops), exponent)
    return rate.d[0], rate.d[1]


def singular_throttle(y: Sequence[Any], p: Sequence[Any], ops: Any, exponent: float = 1.0) -> Any:
    """The singular throttle tau_s(y) keeping d^2 phi / dt^2 = 0.

    Parameters
    ----------
    y : sequence
        States and costates (canonical).
    p : sequence
        The mode's parameters.
    ops : object
        The operations of the propagation layer.
    exponent : float
        The thrust's exponent n.

    Returns
    -------
    Any
        tau_s [-].
    """
    a, b = _rate_derivatives(y, p, ops, exponent)
    return -a / b


def legendre_clebsch(y: Sequence[Any], p: Sequence[Any], ops: Any, exponent: float = 1.0) -> Any:
    """d/dtau (d^2 phi/dt^2) = grad F1 . f1, which the generalised Legendre-Clebsch condition
    of a maximum principle requires to be >= 0 on a singular arc.

    Parameters
    ----------
    y : sequence
        States and costates (canonical).
    p : sequence
        The mode's parameters.
    ops : object
        The operations of the propagation layer.
    exponent : float
        The thrust's exponent n.

    Returns
    -------
    Any
        grad F1 . f1 (canonical).
    """
    return _rate_derivatives(y, p, ops, exponent)[1]


def singular_rhs(y: Sequence[Any], p: Sequence[Any], ops: Any, exponent: float = 1.0) -> list[Any]:
    """dy/dt on the singular arc of the mode with parameters ``p``.

    Parameters
    ----------
    y : sequence
        States and costates (canonical).
    p : sequence
        The mode's parameters.
    ops : object
        The operations of the propagation layer.
    exponent : float
        The thrust's exponent n.

    Returns
    -------
    list
        dy/dt (canonical), 8 entries.
    """
    tau = singular_throttle(y, p, ops, exponent)
    return canonical_rhs(y, [p[0] * tau, *p[1:4]], ops, exponent)


def singular_system(exponent: float = 1.0) -> Any:
    """The OdeSystem of a singular arc (states and costates; the mode's parameters).

    Parameters
    ----------
    exponent : float
        The thrust's exponent n.

    Returns
    -------
    esail.core.propagate.OdeSystem
        The system.
    """
    from ..core.propagate import OdeSystem

    tag = "" if exponent == 1.0 else f"_n{exponent:g}".replace(".", "p")

    def rhs(t, y, p, ops):
        return singular_rhs(y, p, ops, exponent)
    return OdeSystem(f"esail_mintime_singular{tag}", tuple(STATE_NAMES), PAR_NAMES[:4], rhs)
