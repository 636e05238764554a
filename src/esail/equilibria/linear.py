"""Linear stability of an L1-type AEP with voltage feedback (AEP Sec. III, Eqs. 13-23).

State delta x = [x - x0, y, x_dot, y_dot] (canonical units, Eq. 13); x_dot = A x + B delta beta
(Eqs. 15-20); delta beta = -K x with K = [k1, 0, k2, 0] (Eqs. 21-22); closed loop C = A - B K
(Eq. 23). The out-of-plane motion decouples: z'' = -omega_z^2 z (Sec. III, "oscillating dynamics
along k"), with omega_z from the same linearisation.

The critical gain k* is found by a root finder on det C(k) = a42 (a31 - b3 k1): a real eigenvalue
crosses zero there, whatever the derivative gain, so k* is the same for P and PD control (Fig. 5);
the closed form k* = a31 / b3 is returned beside it as a check.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum
from typing import Any, Sequence

import numpy as np

from ..errors import InputError, check_range
from .design import Aep

__all__ = ["state_matrix", "control_matrix", "gain_matrix", "closed_loop_matrix", "closed_loop_eigenvalues",
           "unstable_eigenvalue", "out_of_plane_frequency", "critical_gain", "CriticalGainStatus", "CriticalGain",
           "EigenvalueCurves", "eigenvalue_curves", "check_gains"]


MAX_GAIN = 1000.0


def check_gains(k1: Any, k2: Any) -> tuple[float, float]:
    """The gains of Eq. (22), checked: finite, >= 0 (AEP Sec. III-A) and at most 1000.

    The paper's are ~5; a gain of 1000 already makes the loop ~30 times faster than the orbital motion.

    Parameters
    ----------
    k1 : float
        Proportional gain [-, canonical units], in [0, 1000].
    k2 : float
        Derivative gain [-, canonical units], in [0, 1000].

    Returns
    -------
    tuple of float
        (k1, k2).

    Raises
    ------
    InputError
        When a gain is outside [0, 1000] or not finite.
    """
    k1 = float(check_range("k1", k1, 0.0, MAX_GAIN))
    k2 = float(check_range("k2", k2, 0.0, MAX_GAIN))
    return k1, k2


def _coefficients(aep: Aep) -> tuple[float, float, float]:
    r, mu = aep.rho_sun0, aep.mass_ratio
    a31 = 2.0 + 2.0 * mu / (1 - r) ** 3 + (1 - mu) / r**3 - mu / r + mu / (r * (1 - r) ** 2)   # Eq. (17)
    a42 = mu / r - mu / (r * (1 - r) ** 3)                                                  # Eq. (18)
    b3 = (1 - mu) / r                                                                       # Eq. (20)
    return a31, a42, b3


def state_matrix(aep: Aep) -> np.ndarray:
    """A of Eq. (16): the linearised planar motion about the AEP.

    Parameters
    ----------
    aep : Aep
        The equilibrium point.

    Returns
    -------
    numpy.ndarray
        (4, 4) in canonical units.
    """
    a31, a42, _ = _coefficients(aep)
    return np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0], [a31, 0.0, 0.0, 2.0], [0.0, a42, -2.0, 0.0]])


def control_matrix(aep: Aep) -> np.ndarray:
    """B of Eq. (20).

    Parameters
    ----------
    aep : Aep
        The equilibrium point.

    Returns
    -------
    numpy.ndarray
        (4, 1) in canonical units.
    """
    return np.array([[0.0], [0.0], [_coefficients(aep)[2]], [0.0]])


def gain_matrix(k1: float, k2: float = 0.0) -> np.ndarray:
    """K of Eq. (22).

    Parameters
    ----------
    k1 : float
        Proportional gain [-, canonical units], in [0, 1000].
    k2 : float
        Derivative gain [-, canonical units], in [0, 1000].

    Returns
    -------
    numpy.ndarray
        (1, 4).
    """
    k1, k2 = check_gains(k1, k2)
    return np.array([[k1, 0.0, k2, 0.0]])


def closed_loop_matrix(aep: Aep, k1: float, k2: float = 0.0) -> np.ndarray:
    """C = A - B K of Eq. (23).

    Parameters
    ----------
    aep : Aep
        The equilibrium point.
    k1 : float
        Proportional gain [-, canonical units], in [0, 1000].
    k2 : float
        Derivative gain [-, canonical units], in [0, 1000].

    Returns
    -------
    numpy.ndarray
        (4, 4) in canonical units.
    """
    return state_matrix(aep) - control_matrix(aep) @ gain_matrix(k1, k2)


def closed_loop_eigenvalues(aep: Aep, k1: float, k2: float = 0.0) -> np.ndarray:
    """The four eigenvalues of C, sorted by decreasing real part.

    Parameters
    ----------
    aep : Aep
        The equilibrium point.
    k1 : float
        Proportional gain [-, canonical units], in [0, 1000].
    k2 : float
        Derivative gain [-, canonical units], in [0, 1000].

    Returns
    -------
    numpy.ndarray
        (4,) complex [per canonical time unit].
    """
    ev = np.linalg.eigvals(closed_loop_matrix(aep, k1, k2))
    return ev[np.lexsort((-ev.imag, -ev.real))]


def unstable_eigenvalue(aep: Aep) -> float:
    """The positive real eigenvalue of the uncontrolled A (Sec. III): the AEP is unstable.

    Parameters
    ----------
    aep : Aep
        The equilibrium point.

    Returns
    -------
    float
        The eigenvalue [per canonical time unit].
    """
    ev = np.linalg.eigvals(state_matrix(aep))
    return float(ev.real.max())


def out_of_plane_frequency(aep: Aep) -> float:
    """omega_z of z'' = -omega_z^2 z at the AEP with beta = beta0.

    omega_z^2 = (1 - mu)/rho^3 + mu/(1 - rho)^3 - beta0 (1 - mu)/rho^2 (positive: an oscillation).

    Parameters
    ----------
    aep : Aep
        The equilibrium point.

    Returns
    -------
    float
        omega_z [per canonical time unit]; -sqrt(-omega_z^2) when the motion is unstable.
    """
    r, mu = aep.rho_sun0, aep.mass_ratio
    w2 = (1 - mu) / r**3 + mu / (1 - r) ** 3 - aep.beta0 * (1 - mu) / r**2
    return math.sqrt(w2) if w2 > 0 else -math.sqrt(-w2)


class CriticalGainStatus(IntEnum):
    """How the search for k* ended."""

    OK = 0               #: k* found
    NO_SIGN_CHANGE = 1   #: det C(k) did not change sign up to k = 2^80


@dataclass(frozen=True)
class CriticalGain:
    """k* (Sec. IV-A): below it the closed loop has a positive real eigenvalue.

    Parameters
    ----------
    success : bool
        Whether k* was found.
    status : CriticalGainStatus
        OK, or NO_SIGN_CHANGE (det C(k) did not change sign).
    message : str
        What happened.
    k_star : float
        k* from the root finder [-].
    k_star_closed_form : float
        a31 / b3, the closed form for P control [-].
    derivative_ratio : float
        k2 / k1 of the gain family searched [-].
    """

    success: bool
    status: CriticalGainStatus
    message: str
    k_star: float          # from the root finder
    k_star_closed_form: float   # a31 / b3
    derivative_ratio: float     # k2 / k1 of the gain family searched


def critical_gain(aep: Aep, derivative_ratio: float = 0.0) -> CriticalGain:
    """The smallest proportional gain k1 that removes the positive real eigenvalue.

    Along the gain family k2 = ``derivative_ratio`` * k1 (0: P control, Fig. 3; 1: k1 = k2 = k, Fig. 5);
    Brent's method on det C(k), which changes sign where the real eigenvalue crosses zero; the bracket
    is doubled from [0, 1] until it changes sign.

    Parameters
    ----------
    aep : Aep
        The equilibrium point.
    derivative_ratio : float
        k2 / k1 [-], in [0, 1000].

    Returns
    -------
    CriticalGain
        k* and the closed form; ``success`` False when no sign change was found.
    """
    from scipy.optimize import brentq

    ratio = float(check_range("derivative_ratio", derivative_ratio, 0.0, 1e3))

    def det(k: float) -> float:
        return float(np.linalg.det(closed_loop_matrix(aep, k, ratio * k)))

    a31, _, b3 = _coefficients(aep)
    lo, hi = 0.0, 1.0
    d_lo = det(lo)
    for _ in range(80):
        if np.sign(det(hi)) != np.sign(d_lo):
            break
        lo, hi = hi, 2.0 * hi
    else:
        return CriticalGain(False, CriticalGainStatus.NO_SIGN_CHANGE, "no sign change of det C(k) up to k = 2^80", math.nan, a31 / b3, ratio)
    k = brentq(det, lo, hi, xtol=1e-14, rtol=1e-15)
    return CriticalGain(True, CriticalGainStatus.OK, f"det C changes sign at k = {k:.12g}", float(k), a31 / b3, ratio)


@dataclass(frozen=True)
class EigenvalueCurves:
    """Closed-loop eigenvalues against the gain, for several AEPs (Figs. 3 and 5).

    Parameters
    ----------
    k : numpy.ndarray
        (n_k,) proportional gain values [-].
    derivative_ratio : float
        k2 = ratio * k [-].
    a_c0 : numpy.ndarray
        (n_aep,) characteristic accelerations [m/s^2].
    rho_sun0 : numpy.ndarray
        (n_aep,) Sun distances over 1 au [-].
    eigenvalues : numpy.ndarray
        (n_aep, n_k, 4) complex, sorted by decreasing real part.
    k_star : numpy.ndarray
        (n_aep,) critical gains [-].
    """

    k: np.ndarray                 # (n_k,) proportional gain values
    derivative_ratio: float       # k2 = ratio * k
    a_c0: np.ndarray              # (n_aep,) [m/s^2]
    rho_sun0: np.ndarray          # (n_aep,)
    eigenvalues: np.ndarray       # (n_aep, n_k, 4) complex, sorted by decreasing real part
    k_star: np.ndarray            # (n_aep,)


def eigenvalue_curves(aeps: Sequence[Aep], k: Any, derivative_ratio: float = 0.0) -> EigenvalueCurves:
    """Eigenvalues of C for each AEP at each gain k (k1 = k, k2 = ratio k).

    Parameters
    ----------
    aeps : sequence of Aep
        The equilibrium points (at least one).
    k : array_like
        Proportional gains [-], in [0, 1000].
    derivative_ratio : float
        k2 / k1 [-].

    Returns
    -------
    EigenvalueCurves
        The eigenvalues and each AEP's k*.

    Raises
    ------
    InputError
        When no AEP is given or a gain is outside its range.
    """
    k = np.atleast_1d(np.asarray(check_range("k", k, 0.0, MAX_GAIN), dtype=float))
    if not len(aeps):
        raise InputError("aeps = []: give at least one AEP")
    ev = np.array([[closed_loop_eigenvalues(a, kk, derivative_ratio * kk) for kk in k] for a in aeps])
    ks = np.array([critical_gain(a, derivative_ratio).k_star for a in aeps])
    return EigenvalueCurves(k, float(derivative_ratio), np.array([a.a_c0 for a in aeps]),
                            np.array([a.rho_sun0 for a in aeps]), ev, ks)
