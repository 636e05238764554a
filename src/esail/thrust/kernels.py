"""Float kernels of the E-sail thrust models (no validation; callers validate).

Angles in radians, arrays broadcast. The domain objects in :mod:`esail.thrust` validate their
inputs and call these functions.

Sources
-------
* Yamaguchi & Yamakawa polynomial as tabulated by Quarta & Mengali (2016), Table 1, Eqs. (4),
  (6), (9), (10) (= Niccolai, Quarta & Mengali (2018), Table 1, Eqs. (2), (4)).
* Circle form: Quarta & Mengali (2016), Eqs. (29)-(35); optimal control Eqs. (36)-(44).
* In-plane vector construction: Quarta & Mengali (2016), Eq. (7).
"""

from __future__ import annotations

import numpy as np

__all__ = ["B_COEFFS_DEG", "C_COEFFS_DEG", "poly_cone_raw", "poly_cone", "poly_cone_derivative", "poly_gamma",
           "circle_coefficients", "circle_cone", "circle_gamma", "classical_cone", "geometric_cone",
           "geometric_gamma", "shape_components", "in_plane_direction", "optimal_circle_control"]

# Quarta & Mengali (2016) Table 1: alpha and alpha_n in degrees; b_i for alpha, c_i for gamma.
B_COEFFS_DEG = (0.0, 4.853e-1, 3.652e-3, -2.661e-4, 6.322e-6, -8.295e-8, 3.681e-10)
C_COEFFS_DEG = (1.000, 6.904e-5, -1.271e-4, 7.027e-7, -1.261e-8, 1.943e-10, -5.896e-13)

_DEG = np.pi / 180.0


def _horner(coeffs: tuple[float, ...], x: np.ndarray) -> np.ndarray:
    out = np.zeros_like(x) + coeffs[-1]
    for c in coeffs[-2::-1]:
        out = out * x + c
    return out


def poly_cone_raw(alpha_n: np.ndarray) -> np.ndarray:
    """Raw polynomial cone angle of |alpha_n| (QM2016 Eq. 4); may dip below 0 near 90 deg.

    Parameters
    ----------
    alpha_n : numpy.ndarray
        Signed pitch angle [rad].

    Returns
    -------
    numpy.ndarray
        Cone angle [rad].
    """
    a = np.abs(alpha_n) / _DEG
    return _horner(B_COEFFS_DEG, a) * _DEG


def poly_cone(alpha_n: np.ndarray) -> np.ndarray:
    """Signed refined cone angle [rad] (QM2016 Eq. 9), clipped at zero where the fit turns negative.

    The fit crosses zero at |alpha_n| = 89.88 deg and reaches -0.13 deg at 90 deg; the data it
    fits go to zero at 90 deg (QM2016 Sec. 2), so esail holds the cone angle at 0 beyond the
    crossing. The clipped function is continuous and keeps the thrust between r_hat and n_hat.

    Parameters
    ----------
    alpha_n : numpy.ndarray
        Signed pitch angle [rad].

    Returns
    -------
    numpy.ndarray
        Signed cone angle [rad].
    """
    return np.sign(alpha_n) * np.maximum(poly_cone_raw(alpha_n), 0.0)


def poly_cone_derivative(alpha_n: np.ndarray) -> np.ndarray:
    """d(alpha)/d(alpha_n) of the raw polynomial on alpha_n >= 0.

    Parameters
    ----------
    alpha_n : numpy.ndarray
        Signed pitch angle [rad].

    Returns
    -------
    numpy.ndarray
        The derivative [-].
    """
    a = np.abs(alpha_n) / _DEG
    dcoef = tuple(i * c for i, c in enumerate(B_COEFFS_DEG))[1:]
    return _horner(dcoef, a)


def poly_gamma(alpha_n: np.ndarray) -> np.ndarray:
    """Refined dimensionless thrust gamma of |alpha_n| (QM2016 Eqs. 6, 10); even in alpha_n.

    Parameters
    ----------
    alpha_n : numpy.ndarray
        Signed pitch angle [rad].

    Returns
    -------
    numpy.ndarray
        gamma [-].
    """
    a = np.abs(alpha_n) / _DEG
    return _horner(C_COEFFS_DEG, a)


def circle_coefficients(gamma_0: float, gamma_90: float) -> tuple[float, float]:
    """Centre ordinate d and radius R of the thrust circle (QM2016 Eqs. 29-30).

    Parameters
    ----------
    gamma_0 : float
        gamma at 0 deg pitch [-].
    gamma_90 : float
        gamma at 90 deg pitch [-].

    Returns
    -------
    d, R : float
        Centre ordinate and radius [-].
    """
    return 0.5 * (gamma_0 + gamma_90), 0.5 * (gamma_0 - gamma_90)


def circle_cone(alpha_n: np.ndarray, d: float, R: float) -> np.ndarray:
    """Signed cone angle of the circle form, nu = 2 alpha_n (QM2016 Eqs. 34-35).

    Parameters
    ----------
    alpha_n : numpy.ndarray
        Signed pitch angle [rad].
    d, R : float
        Centre ordinate and radius of the thrust circle [-].

    Returns
    -------
    numpy.ndarray
        Signed cone angle [rad].
    """
    nu = 2.0 * alpha_n
    return np.arctan2(R * np.sin(nu), d + R * np.cos(nu))


def circle_gamma(alpha_n: np.ndarray, d: float, R: float) -> np.ndarray:
    """gamma of the circle form (QM2016 Eq. 33 with nu = 2 alpha_n).

    Parameters
    ----------
    alpha_n : numpy.ndarray
        Signed pitch angle [rad].
    d, R : float
        Centre ordinate and radius of the thrust circle [-].

    Returns
    -------
    numpy.ndarray
        gamma [-].
    """
    nu = 2.0 * alpha_n
    return np.sqrt(d * d + R * R + 2.0 * R * d * np.cos(nu))


def classical_cone(alpha_n: np.ndarray, alpha_max: float) -> np.ndarray:
    """Cone angle alpha = alpha_n / 2 limited to alpha_max, signed (QM2016 Sec. 2, Eqs. 2-3).

    Parameters
    ----------
    alpha_n : numpy.ndarray
        Signed pitch angle [rad].
    alpha_max : float
        Largest cone angle [rad].

    Returns
    -------
    numpy.ndarray
        Signed cone angle [rad].
    """
    return np.sign(alpha_n) * np.minimum(0.5 * np.abs(alpha_n), alpha_max)


def geometric_cone(alpha_n: np.ndarray) -> np.ndarray:
    """Cone angle of a = r_hat + (r_hat.n_hat) n_hat: tan(alpha) = c s / (1 + c^2), signed.

    Parameters
    ----------
    alpha_n : numpy.ndarray
        Signed pitch angle [rad].

    Returns
    -------
    numpy.ndarray
        Signed cone angle [rad].
    """
    c, s = np.cos(alpha_n), np.sin(alpha_n)
    return np.arctan2(c * s, 1.0 + c * c)


def geometric_gamma(alpha_n: np.ndarray) -> np.ndarray:
    """|r_hat + (r_hat.n_hat) n_hat| / 2 = sqrt(1 + 3 cos^2 alpha_n) / 2.

    Parameters
    ----------
    alpha_n : numpy.ndarray
        Signed pitch angle [rad].

    Returns
    -------
    numpy.ndarray
        gamma [-].
    """
    c = np.cos(alpha_n)
    return 0.5 * np.sqrt(1.0 + 3.0 * c * c)


def shape_components(alpha_n: np.ndarray, P: float) -> tuple[np.ndarray, np.ndarray]:
    """Radial and transverse parts of [(2-P) r_hat + (3P-2) c k_hat] / (2P) (Bassetto et al. 2019, Eq. 4).

    Normalised by its Sun-facing magnitude 2P, so that the Sun-facing value is 1.

    Parameters
    ----------
    alpha_n : numpy.ndarray
        Signed pitch angle [rad].
    P : float
        Thrust shape coefficient [-], in [2/3, 1].

    Returns
    -------
    radial, transverse : numpy.ndarray
        The two components [-].
    """
    c, s = np.cos(alpha_n), np.sin(alpha_n)
    radial = (2.0 - P + (3.0 * P - 2.0) * c * c) / (2.0 * P)
    transverse = (3.0 * P - 2.0) * c * s / (2.0 * P)
    return radial, transverse


def in_plane_direction(
    r_hat: np.ndarray, n_hat: np.ndarray, alpha: np.ndarray
) -> np.ndarray:
    """Unit vector at cone angle alpha from r_hat, towards n_hat, in their plane (QM2016 Eq. 7).

    Written as cos(alpha) r_hat + sin(alpha) t_hat with t_hat = (n_hat - cos(alpha_n) r_hat)/sin(alpha_n),
    which equals Eq. (7) and has no 0/0 at alpha_n = 0 (there alpha = 0 and t_hat is not needed).

    Parameters
    ----------
    r_hat : numpy.ndarray
        Unit Sun-spacecraft directions, shape (..., 3).
    n_hat : numpy.ndarray
        Unit sail normals (away from the Sun), shape (..., 3).
    alpha : numpy.ndarray
        Cone angles [rad], shape (...).

    Returns
    -------
    numpy.ndarray
        Unit thrust directions, shape (..., 3).
    """
    c = np.sum(r_hat * n_hat, axis=-1, keepdims=True)
    t = n_hat - c * r_hat
    t_norm = np.linalg.norm(t, axis=-1, keepdims=True)
    safe = t_norm > 1e-15
    t_hat = np.where(safe, t / np.where(safe, t_norm, 1.0), 0.0)
    a = np.asarray(alpha)[..., None]
    return np.cos(a) * r_hat + np.sin(a) * t_hat


def optimal_circle_control(delta: np.ndarray, d: float, R: float) -> dict[str, np.ndarray]:
    """Minimum-time control of the circle form for primer cone angle delta (QM2016 Eqs. 37-44).

    Eq. (41) is applied with |delta| (as Eq. 26 is written): the thrust is on when
    |delta| <= arccos(-R/d). Returns nu, alpha_n, alpha, gamma, tau and the thrust components
    a_r, a_theta normalised by a_c (r_E/r).

    Parameters
    ----------
    delta : numpy.ndarray
        Primer cone angle [rad], in [-pi, pi].
    d, R : float
        Centre ordinate and radius of the thrust circle [-].

    Returns
    -------
    dict of str to numpy.ndarray
        ``nu``, ``alpha_n``, ``alpha`` [rad], ``gamma``, ``tau``, ``a_r``, ``a_theta`` and
        ``h_max`` [-].
    """
    delta = np.asarray(delta, dtype=float)
    off = np.arccos(-R / d)
    tau = (np.abs(delta) <= off).astype(float)
    alpha = np.arctan2(R * np.sin(delta), d + R * np.cos(delta))
    gamma = np.sqrt(d * d + R * R + 2.0 * R * d * np.cos(delta))
    return {
        "nu": delta,
        "alpha_n": 0.5 * delta,
        "alpha": alpha,
        "gamma": gamma,
        "tau": tau,
        "a_r": tau * (d + R * np.cos(delta)),
        "a_theta": tau * R * np.sin(delta),
        "h_max": d * np.cos(delta) + R,
    }
