"""The flight's plain-float kernels: the refined model's thrust for any spin axis.

Quarta & Mengali (2016), Eqs. (37)-(41): the circle form of the refined model's thrust,
a = a_c (r_E/r)^n [(d + R cos 2 alpha_n) r_hat + R sin 2 alpha_n t_hat] in the plane of the Sun
line and the sail normal, written for any axis k as a = a_c (r_E/r)^n [(d - R) r_hat +
2 R (r_hat . k) k]. Plain floats and tuples: it sits inside the flight's right-hand side, which
DOP853 calls tens of thousands of times per flight.
"""

from __future__ import annotations

__all__ = ["circle_thrust"]


def circle_thrust(f: float, d: float, R: float, r_hat: tuple, k: tuple) -> tuple:
    """The thrust acceleration of the circle form for the spin axis ``k``.

    Parameters
    ----------
    f : float
        a_c (r_E/r)^n times the sigma level [m/s^2].
    d, R : float
        The circle form's centre and radius (MT Eq. 41) [-].
    r_hat : tuple of float
        Sun line (unit).
    k : tuple of float
        Spin axis (unit; its sign does not matter).

    Returns
    -------
    tuple of float
        The acceleration (3,) [m/s^2].
    """
    c = r_hat[0] * k[0] + r_hat[1] * k[1] + r_hat[2] * k[2]
    p, q = f * (d - R), f * 2.0 * R * c
    return (p * r_hat[0] + q * k[0], p * r_hat[1] + q * k[1], p * r_hat[2] + q * k[2])
