"""Frames and attitude parameters of the attitude analysis: pitch and clock angles, the 3-1-2
Euler sequence, direction-cosine matrices and quaternions (plain floats and numpy; the functions
with an ``ops`` argument also take heyoka expressions).

Bassetto, Mengali & Quarta (2019) (ATT), Eqs. (1)-(3) and (18)-(20); the conventions are those of
:mod:`.kernels`: body frame T_B = (i, j, k) with k the spin axis, r_hat_B = (sin a cos d,
sin a sin d, cos a), T_I with k_I = r_hat, quaternions scalar-first rotating body vectors into T_I.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["rhat_body", "pitch_clock", "euler312_from_pitch_clock", "rhat_euler312", "dcm_euler312", "quat_from_dcm",
           "dcm_from_quat", "euler312_from_dcm", "rhat_quat", "k_inertial_quat"]


def rhat_body(alpha_n: Any, delta_n: Any) -> np.ndarray:
    """r_hat in T_B from pitch and clock angles (ATT Eqs. 2-3 inverted).

    Parameters
    ----------
    alpha_n : float or array_like
        Pitch angle [rad].
    delta_n : float or array_like
        Clock angle [rad].

    Returns
    -------
    numpy.ndarray
        (..., 3) unit vectors.
    """
    a, d = np.asarray(alpha_n, dtype=float), np.asarray(delta_n, dtype=float)
    sa = np.sin(a)
    return np.stack(np.broadcast_arrays(sa * np.cos(d), sa * np.sin(d), np.cos(a)), axis=-1)


def pitch_clock(r_b: Any) -> tuple[np.ndarray, np.ndarray]:
    """(alpha_n, delta_n) of r_hat given in T_B (ATT Eqs. 2-3).

    Parameters
    ----------
    r_b : array_like
        (..., 3) r_hat in T_B.

    Returns
    -------
    tuple of numpy.ndarray
        Pitch [rad] and clock angle [rad] in [0, 2 pi).
    """
    r = np.asarray(r_b, dtype=float)
    rho = np.hypot(r[..., 0], r[..., 1])
    alpha = np.arctan2(rho, r[..., 2])
    delta = np.mod(np.arctan2(r[..., 1], r[..., 0]), 2.0 * math.pi)
    return alpha, delta


def euler312_from_pitch_clock(alpha_n: float, delta_n: float) -> tuple[float, float]:
    """(phi, theta) of the 3-1-2 sequence giving pitch ``alpha_n`` and clock ``delta_n`` (Eqs. 18-20).

    Parameters
    ----------
    alpha_n : float
        Pitch angle [rad].
    delta_n : float
        Clock angle [rad].

    Returns
    -------
    tuple of float
        phi [rad], theta [rad].
    """
    r = rhat_body(alpha_n, delta_n)
    phi = math.asin(min(1.0, max(-1.0, float(r[1]))))
    theta = math.atan2(-float(r[0]), float(r[2]))
    return phi, theta


def rhat_euler312(phi: Any, theta: Any, ops: Any = np) -> tuple[Any, Any, Any]:
    """r_hat in T_B for the 3-1-2 angles (ATT Eqs. 18-20); works on floats, arrays or heyoka expressions.

    Parameters
    ----------
    phi : float, array_like or expression
        The second angle [rad].
    theta : float, array_like or expression
        The third angle [rad].
    ops : module-like
        The operations (numpy's or heyoka's) of :mod:`esail.core.propagate`.

    Returns
    -------
    tuple
        (r_x, r_y, r_z).
    """
    cp = ops.cos(phi)
    return -ops.sin(theta) * cp, ops.sin(phi), ops.cos(theta) * cp


def _r1(x: float) -> np.ndarray:
    c, s = math.cos(x), math.sin(x)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def _r2(x: float) -> np.ndarray:
    c, s = math.cos(x), math.sin(x)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def _r3(x: float) -> np.ndarray:
    c, s = math.cos(x), math.sin(x)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def dcm_euler312(psi: float, phi: float, theta: float) -> np.ndarray:
    """Matrix M taking T_I components to T_B: M = R2(theta) R1(phi) R3(psi) (sequence 3-1-2).

    Parameters
    ----------
    psi, phi, theta : float
        The 3-1-2 angles [rad].

    Returns
    -------
    numpy.ndarray
        (3, 3).
    """
    return _r2(theta) @ _r1(phi) @ _r3(psi)


def euler312_from_dcm(m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(psi, phi, theta) from M (T_I -> T_B); psi and theta in (-pi, pi].

    Parameters
    ----------
    m : numpy.ndarray
        (..., 3, 3) matrices.

    Returns
    -------
    tuple of numpy.ndarray
        psi, phi, theta [rad].
    """
    phi = np.arcsin(np.clip(m[..., 1, 2], -1.0, 1.0))
    theta = np.arctan2(-m[..., 0, 2], m[..., 2, 2])
    psi = np.arctan2(-m[..., 1, 0], m[..., 1, 1])
    return psi, phi, theta


def dcm_from_quat(q: Any) -> np.ndarray:
    """Rotation matrix R (T_B -> T_I) of unit quaternions, scalar first.

    Parameters
    ----------
    q : array_like
        (..., 4) quaternions (normalised here).

    Returns
    -------
    numpy.ndarray
        (..., 3, 3).
    """
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    q0, q1, q2, q3 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    r = np.empty(q.shape[:-1] + (3, 3))
    r[..., 0, 0] = 1 - 2 * (q2 * q2 + q3 * q3)
    r[..., 0, 1] = 2 * (q1 * q2 - q0 * q3)
    r[..., 0, 2] = 2 * (q1 * q3 + q0 * q2)
    r[..., 1, 0] = 2 * (q1 * q2 + q0 * q3)
    r[..., 1, 1] = 1 - 2 * (q1 * q1 + q3 * q3)
    r[..., 1, 2] = 2 * (q2 * q3 - q0 * q1)
    r[..., 2, 0] = 2 * (q1 * q3 - q0 * q2)
    r[..., 2, 1] = 2 * (q2 * q3 + q0 * q1)
    r[..., 2, 2] = 1 - 2 * (q1 * q1 + q2 * q2)
    return r


def quat_from_dcm(r: np.ndarray) -> np.ndarray:
    """Unit quaternion (scalar first, q0 >= 0) of a rotation matrix R (T_B -> T_I); Shepperd's method.

    Parameters
    ----------
    r : numpy.ndarray
        (3, 3) rotation matrix.

    Returns
    -------
    numpy.ndarray
        (4,) quaternion.
    """
    r = np.asarray(r, dtype=float)
    tr = np.trace(r)
    cands = np.array([tr, r[0, 0], r[1, 1], r[2, 2]])
    i = int(np.argmax(cands))
    if i == 0:
        s = 2.0 * math.sqrt(1.0 + tr)
        q = [0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
    elif i == 1:
        s = 2.0 * math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = [(r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s]
    elif i == 2:
        s = 2.0 * math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = [(r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = [(r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    q /= np.linalg.norm(q)
    return -q if q[0] < 0 else q


def rhat_quat(q0: Any, q1: Any, q2: Any, q3: Any) -> tuple[Any, Any, Any]:
    """r_hat = k_I in T_B (third row of R): floats, arrays or heyoka expressions.

    Parameters
    ----------
    q0, q1, q2, q3 : float, array_like or expression
        The quaternion, scalar first.

    Returns
    -------
    tuple
        (r_x, r_y, r_z).
    """
    return 2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)


def k_inertial_quat(q: np.ndarray) -> np.ndarray:
    """The spin axis k in T_I (third column of R).

    Parameters
    ----------
    q : numpy.ndarray
        (..., 4) quaternions.

    Returns
    -------
    numpy.ndarray
        (..., 3).
    """
    return dcm_from_quat(q)[..., :, 2]
