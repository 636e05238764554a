"""Float kernels of circular displaced non-Keplerian orbits (no validation; callers validate).

Niccolai, Quarta & Mengali (2018) (DNKO): Eqs. (7)-(12) in a form without the singularities of
Eqs. (9) and (11) at psi = 90 deg and omega = 0, and the linear stability of Eqs. (24)-(34),
as printed ("paper") and re-derived ("corrected"; see :func:`stability_coefficients`).

``w`` is (omega / omega_tilde)^2 with omega_tilde = sqrt(mu / r^3) (DNKO Eq. 12). Arrays broadcast.
"""

from __future__ import annotations

import numpy as np

__all__ = ["required_thrust", "stability_coefficients", "characteristic", "growth_rate", "stable", "map_kernel"]


def required_thrust(psi: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cone angle alpha [rad], f = |a| / (mu/r^2), and the radial part (a . r_hat)/(mu/r^2).

    From the balance a = (mu/r^2) r_hat - omega^2 rho rho_hat (DNKO Eqs. 7-8):
    a . r_hat = (mu/r^2)(1 - w cos^2 psi) and the component towards the orbit axis side is
    (mu/r^2) w sin psi cos psi, so alpha = atan2(w s c, 1 - w c^2) (Eq. 9) and
    f = sqrt((1 - w c^2)^2 + (w s c)^2) (Eq. 11, whose printed form changes sign where
    1 - w c^2 < 0: the paper's "a_c < 0", a thrust that would have to point towards the Sun).

    Parameters
    ----------
    psi : numpy.ndarray
        Elevation [rad].
    w : numpy.ndarray
        (omega / omega_tilde)^2 [-].

    Returns
    -------
    alpha : numpy.ndarray
        Cone angle [rad].
    f : numpy.ndarray
        |a| / (mu/r^2) [-].
    radial : numpy.ndarray
        (a . r_hat) / (mu/r^2) [-]; negative where the thrust would point towards the Sun.
    """
    c, s = np.cos(psi), np.sin(psi)
    radial = 1.0 - w * c * c
    transverse = w * s * c
    return np.arctan2(transverse, radial), np.hypot(radial, transverse), radial


def stability_coefficients(psi: np.ndarray, w: np.ndarray, variant: str = "corrected") -> tuple[np.ndarray, ...]:
    """The a_ij of the linearised in-meridian motion, in units of omega_tilde^2 (DNKO Eqs. 26-31).

    ``variant="paper"``: Eqs. (28)-(31) as printed. They follow from Eq. (24) with the centrifugal
    term h^2/(r^2 rho) at constant h = |r x v|, the magnitude of the total angular momentum.

    ``variant="corrected"``: with the thrust in the plane of the Sun line and the orbit axis there
    is no force along phi_hat, so the quantity a perturbed sail keeps is h_z = rho^2 phi_dot, the
    axial component; the centrifugal term is h_z^2 / rho^3, whose derivatives change a_11 and a_12
    to a_11 = 3 cos^2 psi - 1 - 3 w - cos(alpha + 2 psi) f and a_12 = 3 cos psi sin psi - sin(alpha + 2 psi) f
    (a_21 and a_22 are unchanged). Both variants reduce to Eqs. (18) and (22) at psi = 90 and 0 deg.

    Parameters
    ----------
    psi : numpy.ndarray
        Elevation [rad].
    w : numpy.ndarray
        (omega / omega_tilde)^2 [-].
    variant : str
        ``"paper"`` or ``"corrected"``.

    Returns
    -------
    a11, a12, a21, a22 : numpy.ndarray
        The coefficients [units of omega_tilde^2].
    """
    alpha, f, _ = required_thrust(psi, w)
    c, s = np.cos(psi), np.sin(psi)
    ca, sa = np.cos(alpha + 2.0 * psi), np.sin(alpha + 2.0 * psi)
    a21 = 3.0 * c * s - sa * f
    a22 = 3.0 * s * s - 1.0 + ca * f
    if variant == "paper":
        a11 = 3.0 * c * c - 1.0 - w * (2.0 * c * c + 1.0) - ca * f
        a12 = 3.0 * c * s - w * np.sin(2.0 * psi) - sa * f
    else:
        a11 = 3.0 * c * c - 1.0 - 3.0 * w - ca * f
        a12 = 3.0 * c * s - sa * f
    return a11, a12, a21, a22


def characteristic(a11: np.ndarray, a12: np.ndarray, a21: np.ndarray, a22: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """b and c of s^4 + b s^2 + c = 0 (DNKO Eqs. 32-34).

    Parameters
    ----------
    a11, a12, a21, a22 : numpy.ndarray
        The a_ij of :func:`stability_coefficients` [units of omega_tilde^2].

    Returns
    -------
    b, c : numpy.ndarray
        The coefficients [units of omega_tilde^2 and omega_tilde^4].
    """
    return -(a11 + a22), a11 * a22 - a12 * a21


def growth_rate(b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Largest real part of the four roots s of s^4 + b s^2 + c = 0 (units of omega_tilde).

    Real arithmetic only: with D = b^2 - 4c >= 0 the roots s^2 = (-b +- sqrt(D))/2 are real and the
    rate is sqrt(max(s^2, 0)); with D < 0 they are complex conjugates of modulus sqrt(c), and
    Re(sqrt(s^2)) = sqrt((sqrt(c) - b/2)/2).

    Parameters
    ----------
    b, c : numpy.ndarray
        Coefficients of the characteristic equation.

    Returns
    -------
    numpy.ndarray
        The growth rate [units of omega_tilde], >= 0.
    """
    b = np.asarray(b, dtype=float)
    c = np.asarray(c, dtype=float)
    disc = b * b - 4.0 * c
    with np.errstate(invalid="ignore"):
        s2_max = 0.5 * (-b + np.sqrt(np.where(disc >= 0.0, disc, 0.0)))
        real_case = np.sqrt(np.maximum(s2_max, 0.0))
        complex_case = np.sqrt(np.maximum(0.5 * (np.sqrt(np.maximum(c, 0.0)) - 0.5 * b), 0.0))
    return np.where(disc >= 0.0, real_case, complex_case)


def stable(b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Linear stability: b > 0, c > 0 and b^2 - 4c >= 0 (all roots s imaginary; DNKO Sec. 4).

    The paper writes b^2 - 4c > 0; the equality (a double pair s = +-i sqrt(b/2)) is kept as stable,
    with a rounding allowance, because it is where the ecliptic Type II orbit (psi = 0, w = 1) lies:
    there a_12 = a_21 = 0, the two modes decouple and both oscillate at the same frequency.

    Parameters
    ----------
    b, c : numpy.ndarray
        Coefficients of the characteristic equation.

    Returns
    -------
    numpy.ndarray
        Boolean, True where linearly stable.
    """
    return (b > 0.0) & (c > 0.0) & (b * b - 4.0 * c >= -1e-12 * b * b)


def _map_kernel_py(psi, w, alpha_max, out_alpha, out_status, out_b, out_c, out_stable, out_growth):  # pragma: no cover
    """One pass over the (w, psi) grid: everything of :func:`esail.displaced.stability_map` without temporaries.

    Compiled by numba (``map_kernel``); the same formulas as the numpy functions above, which the
    tests use as the reference. The status codes are those of :class:`esail.displaced.OrbitStatus`.

    Parameters
    ----------
    psi : numpy.ndarray
        Elevations [rad], shape (n_psi,).
    w : numpy.ndarray
        (omega / omega_tilde)^2 [-], shape (n_w,).
    alpha_max : float
        Largest cone angle of the model [rad].
    out_alpha : numpy.ndarray
        Output, cone angle [rad], shape (n_w, n_psi).
    out_status : numpy.ndarray
        Output, int8 status 0 feasible, 1 thrust towards the Sun, 2 cone angle too large.
    out_b, out_c : numpy.ndarray
        Output, characteristic coefficients, shape (2, n_w, n_psi): 0 paper, 1 corrected.
    out_stable : numpy.ndarray
        Output, linear stability, shape (2, n_w, n_psi).
    out_growth : numpy.ndarray
        Output, growth rate [units of omega_tilde], shape (2, n_w, n_psi).
    """
    nw, npsi = w.shape[0], psi.shape[0]
    for j in range(npsi):
        c = np.cos(psi[j])
        s = np.sin(psi[j])
        c2p = np.cos(2.0 * psi[j])
        s2p = np.sin(2.0 * psi[j])
        for i in range(nw):
            wi = w[i]
            radial = 1.0 - wi * c * c
            transverse = wi * s * c
            alpha = np.arctan2(transverse, radial)
            f = np.hypot(radial, transverse)
            out_alpha[i, j] = alpha
            if radial < -1e-15:
                out_status[i, j] = 1
            elif alpha > alpha_max + 1e-12:
                out_status[i, j] = 2
            else:
                out_status[i, j] = 0
            ca = np.cos(alpha) * c2p - np.sin(alpha) * s2p
            sa = np.sin(alpha) * c2p + np.cos(alpha) * s2p
            a21 = 3.0 * c * s - sa * f
            a22 = 3.0 * s * s - 1.0 + ca * f
            for v in range(2):
                if v == 0:
                    a11 = 3.0 * c * c - 1.0 - wi * (2.0 * c * c + 1.0) - ca * f
                    a12 = 3.0 * c * s - wi * s2p - sa * f
                else:
                    a11 = 3.0 * c * c - 1.0 - 3.0 * wi - ca * f
                    a12 = 3.0 * c * s - sa * f
                b = -(a11 + a22)
                cc = a11 * a22 - a12 * a21
                disc = b * b - 4.0 * cc
                out_b[v, i, j] = b
                out_c[v, i, j] = cc
                out_stable[v, i, j] = (b > 0.0) and (cc > 0.0) and (disc >= -1e-12 * b * b)
                if disc >= 0.0:
                    s2 = 0.5 * (-b + np.sqrt(disc))
                    out_growth[v, i, j] = np.sqrt(s2) if s2 > 0.0 else 0.0
                else:
                    q = 0.5 * (np.sqrt(max(cc, 0.0)) - 0.5 * b)
                    out_growth[v, i, j] = np.sqrt(q) if q > 0.0 else 0.0


try:  # numba compiles the map kernel once (cached on disk); plain Python if numba is missing
    from numba import njit

    map_kernel = njit(cache=True, nogil=True)(_map_kernel_py)
except ImportError:  # pragma: no cover
    map_kernel = _map_kernel_py
