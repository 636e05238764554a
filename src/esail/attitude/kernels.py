"""Float kernels of the attitude analysis: tether loads and equations of motion (the frames are in
:mod:`.frames`).

Plain numpy / float code, no validation (the domain modules check their inputs). Sources:
Bassetto, Mengali & Quarta (2019), "Attitude dynamics of an electric sail model with a realistic
shape" (ATT), Eqs. (1)-(3), (11)-(20) and the appendix, Eqs. (43)-(51).

Conventions
-----------
* Body frame T_B = (i, j, k), k the spin axis; tether k at azimuth zeta_k = 2 pi k / N (Eq. 1).
* A tether point at radial abscissa x has position d = x i_k + f(x) k: f > 0 is downstream (the
  solar wind pushes the tethers along +r_hat, which is +k for a Sun-facing sail).
* The Sun-spacecraft unit vector in the body frame is
  r_hat_B = (sin a cos d, sin a sin d, cos a) with a = alpha_n, d = delta_n (Eqs. 2-3), and for the
  3-1-2 sequence psi -> phi -> theta (Eqs. 18-20) r_hat_B = (-sin theta cos phi, sin phi, cos theta cos phi).
* The inertial frame T_I has k_I = r_hat (the Sun line, fixed over an attitude run).
* Quaternions are scalar-first ``(q0, q1, q2, q3)`` and rotate body vectors into T_I.
* Equations of motion are non-dimensional: time tau = omega0 t, rates over omega0, torques over
  I_t omega0^2. They are written once as ``rhs(t, y, p, ops)`` for :mod:`esail.core.propagate`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .frames import rhat_euler312, rhat_quat

__all__ = [
    "tether_loads_direct", "tether_loads_appendix", "shape_integrals", "tether_loads_separable",
    "rhs_free_euler312", "rhs_free_quaternion", "rhs_closed_loop", "ev_turning_euler312",
    "ev_turning_quaternion", "ev_euler312_singularity", "ev_partition", "partition_phase",
    "EULER312_STATES", "QUAT_STATES", "FREE_PARS", "CLOSED_LOOP_PARS",
]

# --------------------------------------------------------------------------------------------
# Tether-by-tether loads (ATT appendix, Eqs. 43-51)
# --------------------------------------------------------------------------------------------


def _direct_loop_py(x, w, f, fp, zeta, sigma_k, r, u, rho_omega2, out):
    """Fused loop over tethers and nodes of :func:`tether_loads_direct` (compiled by numba).

    ``x, w, f, fp`` are (N, n) (rows may be broadcast views); ``out`` (2, N, 3) is filled with the
    force (``out[0]``) and the torque (``out[1]``) of every tether.
    """
    n_t, n_x = x.shape
    for i in range(n_t):
        cz, sz = np.cos(zeta[i]), np.sin(zeta[i])
        f0 = f1 = f2 = t0 = t1 = t2 = 0.0
        cf = 0.0
        for j in range(n_x):
            xj, fj, pj = x[i, j], f[i, j], fp[i, j]
            ds = np.sqrt(1.0 + pj * pj)
            tx, ty, tz = cz / ds, sz / ds, pj / ds             # unit tangent
            dx, dy, dz = xj * cz, xj * sz, fj                  # position d
            rt = tx * r[0] + ty * r[1] + tz * r[2]
            ex, ey, ez = r[0] - rt * tx, r[1] - rt * ty, r[2] - rt * tz   # dF / (sigma u ds)
            wd = w[i, j] * ds
            f0 += ex * wd
            f1 += ey * wd
            f2 += ez * wd
            t0 += (dy * ez - dz * ey) * wd                     # d x dF (Eq. 43)
            t1 += (dz * ex - dx * ez) * wd
            t2 += (dx * ey - dy * ex) * wd
            cf += xj * fj * wd
        su = sigma_k[i] * u
        out[0, i, 0], out[0, i, 1], out[0, i, 2] = su * f0, su * f1, su * f2
        out[1, i, 0] = su * t0 - rho_omega2 * cf * sz
        out[1, i, 1] = su * t1 + rho_omega2 * cf * cz
        out[1, i, 2] = su * t2


_COMPILED: list = []


def _direct_loop():
    """The numba-compiled :func:`_direct_loop_py` (compiled once, cached on disk), or None without numba.

    numba is imported on first use, so that importing the attitude modules stays light."""
    if not _COMPILED:
        try:
            from numba import njit

            _COMPILED.append(njit(cache=True, nogil=True)(_direct_loop_py))
        except ImportError:  # pragma: no cover
            _COMPILED.append(None)
    return _COMPILED[0]


def tether_loads_direct(x: np.ndarray, w: np.ndarray, f: np.ndarray, fp: np.ndarray, zeta: np.ndarray,
                        sigma_k: np.ndarray, r_b: np.ndarray, u: float,
                        rho_omega2: float = 0.0, engine: str = "compiled") -> tuple[np.ndarray, np.ndarray]:
    """Force and torque of every tether in T_B by quadrature along the tether.

    The elementary force is the E-sail law dF = sigma u [r_hat - (r_hat . t_hat) t_hat] ds (t_hat
    the tether tangent, ds the arc element), the elementary torque dT = d x dF (Eq. 43), written as
    3-vectors and crossed, so the component forms of Eqs. (45)-(47) are not used (they are checked
    against this in the tests).

    Parameters
    ----------
    x, w, f, fp : numpy.ndarray
        Quadrature nodes on [0, x_t] [m], weights (in dx) [m], shape [m] and slope [-], each (n,)
        (one shape for all tethers) or (N, n) (one per tether).
    zeta : numpy.ndarray
        (N,) azimuths [rad].
    sigma_k : numpy.ndarray
        (N,) sigma of each tether [kg m^-1 s^-1].
    r_b : numpy.ndarray
        (3,) the Sun line in T_B.
    u : float
        Solar-wind speed [m/s].
    rho_omega2 : float
        rho omega^2 [kg m^-1 s^-2]: adds the moment of the centrifugal load rho omega^2 x i_k ds,
        which the paper keeps in Eqs. (45)-(46); it cancels over a sail of equal tethers.
    engine : str
        ``"compiled"`` (a fused numba loop over tethers and nodes) or ``"numpy"`` (the same
        quadrature on (N, n, 3) arrays; the two agree to rounding).

    Returns
    -------
    tuple of numpy.ndarray
        ``(F_k, T_k)``, each (N, 3) [N], [N m].
    """
    zeta = np.asarray(zeta, dtype=float)[:, None]
    x, w, f, fp = (np.broadcast_to(np.asarray(a, dtype=float), np.broadcast_shapes(
        np.shape(x), np.shape(w), np.shape(f), np.shape(fp), (zeta.shape[0], np.shape(x)[-1])))
        for a in (x, w, f, fp))
    loop = _direct_loop() if engine == "compiled" else None
    if loop is not None:
        out = np.empty((2, zeta.shape[0], 3))
        loop(np.ascontiguousarray(x), np.ascontiguousarray(w), np.ascontiguousarray(f),
                     np.ascontiguousarray(fp), np.ascontiguousarray(zeta[:, 0]),
                     np.ascontiguousarray(np.broadcast_to(np.asarray(sigma_k, dtype=float), zeta.shape[:1])),
                     np.ascontiguousarray(np.asarray(r_b, dtype=float)), float(u), float(rho_omega2), out)
        return out[0], out[1]
    cz, sz = np.cos(zeta), np.sin(zeta)
    # unit tangent and position, each (N, n, 3)
    ds = np.sqrt(1.0 + fp * fp)
    tan = np.stack([cz / ds, sz / ds, fp / ds], axis=-1)
    d = np.stack([x * cz, x * sz, f], axis=-1)
    r = np.asarray(r_b, dtype=float)
    rt = tan @ r                                         # (N, n)
    df = r[None, None, :] - rt[..., None] * tan          # per unit sigma u ds
    dt = np.cross(d, df)
    wds = (w * ds)[..., None]
    s_u = (np.asarray(sigma_k, dtype=float) * u)[:, None]
    force = s_u * np.sum(df * wds, axis=1)
    torque = s_u * np.sum(dt * wds, axis=1)
    if rho_omega2:
        jk = np.concatenate([-sz, cz, np.zeros_like(cz)], axis=-1)     # (N, 3)
        torque = torque + rho_omega2 * np.sum(x * f * w * ds, axis=1)[:, None] * jk
    return force, torque


def tether_loads_appendix(x: np.ndarray, w: np.ndarray, f: np.ndarray, fp: np.ndarray, zeta: np.ndarray,
                          sigma_k: np.ndarray, alpha_n: float, delta_n: float, u: float,
                          rho_omega2: float) -> np.ndarray:
    """Torque components (E_k, F_k, G_k) of every tether from ATT Eqs. (45)-(47) as printed.

    The "+ -" line-break artifacts read as "-" (docs/papers-notes.md#att-eqs-45-47), integrated
    over x (Eqs. 48-49).

    Parameters
    ----------
    x, w, f, fp : numpy.ndarray
        Quadrature nodes [m], weights [m], shape [m] and slope [-].
    zeta : numpy.ndarray
        (N,) azimuths [rad].
    sigma_k : numpy.ndarray
        (N,) sigma of each tether [kg m^-1 s^-1].
    alpha_n : float
        Pitch angle [rad].
    delta_n : float
        Clock angle [rad].
    u : float
        Solar-wind speed [m/s].
    rho_omega2 : float
        rho omega^2 [kg m^-1 s^-2].

    Returns
    -------
    numpy.ndarray
        (N, 3) torques [N m].
    """
    z = np.asarray(zeta, dtype=float)[:, None]
    sz, cz = np.sin(z), np.cos(z)
    sa, ca = math.sin(alpha_n), math.cos(alpha_n)
    su = np.asarray(sigma_k, dtype=float)[:, None] * u
    g = su * (sa * np.cos(delta_n - z) + fp * ca) / (1.0 + fp * fp)
    root = np.sqrt(1.0 + fp * fp) * w
    de = (x * sz * (su * ca - fp * g) - f * sz * (rho_omega2 * x - g) - f * su * sa * math.sin(delta_n)) * root
    dff = (-x * cz * (su * ca - fp * g) + f * cz * (rho_omega2 * x - g) + f * su * sa * math.cos(delta_n)) * root
    dg = su * x * sa * np.sin(delta_n - z) * root
    return np.stack([de.sum(axis=1), dff.sum(axis=1), dg.sum(axis=1)], axis=-1)


def shape_integrals(x: np.ndarray, w: np.ndarray, f: np.ndarray, fp: np.ndarray) -> dict[str, float]:
    """The integrals along one tether that the loads of a sail of identical tethers reduce to.

    With ds = sqrt(1 + f'^2) dx over [0, x_t]: ``arc`` = int ds (the tether length); ``q_pf`` =
    int ds/(1+f'^2) (= P L, the Sun-facing thrust); ``q_r`` = int f' ds/(1+f'^2); ``q_c`` =
    int (x + f f') ds/(1+f'^2) (exact Eq. 37); ``q_f`` = int f ds; ``q_a`` = int (x f' + f f'^2)
    ds/(1+f'^2); ``q_m`` = q_f + q_a (exact Eq. 38, = M L^2); ``q_x`` = int x ds; ``q_xf`` = int x f ds
    (exact Eq. 39).

    Parameters
    ----------
    x, w, f, fp : numpy.ndarray
        Quadrature nodes [m], weights [m], shape [m] and slope [-].

    Returns
    -------
    dict of str to float
        The integrals [m, m^2 or m^3].
    """
    g = 1.0 + fp * fp
    ds = np.sqrt(g) * w
    q = {
        "arc": float(np.sum(ds)),
        "q_pf": float(np.sum(ds / g)),
        "q_r": float(np.sum(ds * fp / g)),
        "q_c": float(np.sum(ds * (x + f * fp) / g)),
        "q_f": float(np.sum(ds * f)),
        "q_a": float(np.sum(ds * (x * fp + f * fp * fp) / g)),
        "q_x": float(np.sum(ds * x)),
        "q_xf": float(np.sum(ds * x * f)),
    }
    q["q_m"] = q["q_f"] + q["q_a"]
    return q


def tether_loads_separable(q: dict[str, float], zeta: np.ndarray, sigma_k: np.ndarray, r_b: np.ndarray,
                           u: float, rho_omega2: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Per-tether force and torque for identical tethers, from :func:`shape_integrals`.

    The integrands of Eq. (43) are linear in sin/cos of (delta_n - zeta_k), so each tether's load is
    a fixed combination of the shape integrals (derived in docs/attitude.md): with a = r_hat . i_k,
    b = r_hat . j_k, c = r_hat . k,
    F_k = sigma_k u [arc r_hat - (a q_pf + c q_r) i_k - (a q_r + c (arc - q_pf)) k],
    T_k = sigma_k u [-b q_f i_k + (a q_a - c q_c) j_k + b q_x k] (+ rho omega^2 q_xf j_k).

    Parameters
    ----------
    q : dict of str to float
        The shape integrals.
    zeta : numpy.ndarray
        (N,) azimuths [rad].
    sigma_k : numpy.ndarray
        (N,) sigma of each tether [kg m^-1 s^-1].
    r_b : numpy.ndarray
        (3,) the Sun line in T_B.
    u : float
        Solar-wind speed [m/s].
    rho_omega2 : float
        rho omega^2 [kg m^-1 s^-2].

    Returns
    -------
    tuple of numpy.ndarray
        ``(F_k, T_k)``, each (N, 3) [N], [N m].
    """
    z = np.asarray(zeta, dtype=float)
    r = np.asarray(r_b, dtype=float)
    ik = np.stack([np.cos(z), np.sin(z), np.zeros_like(z)], axis=-1)
    jk = np.stack([-np.sin(z), np.cos(z), np.zeros_like(z)], axis=-1)
    a, b, c = ik @ r, jk @ r, float(r[2])
    s_u = (np.asarray(sigma_k, dtype=float) * u)[:, None]
    kk = np.array([0.0, 0.0, 1.0])
    force = s_u * (q["arc"] * r[None, :] - (a * q["q_pf"] + c * q["q_r"])[:, None] * ik
                   - (a * q["q_r"] + c * (q["arc"] - q["q_pf"]))[:, None] * kk)
    torque = s_u * ((-b * q["q_f"])[:, None] * ik + (a * q["q_a"] - c * q["q_c"])[:, None] * jk
                    + (b * q["q_x"])[:, None] * kk)
    if rho_omega2:
        torque = torque + rho_omega2 * q["q_xf"] * jk
    return force, torque


# --------------------------------------------------------------------------------------------
# Equations of motion (non-dimensional), written once for heyoka and numpy
# --------------------------------------------------------------------------------------------

EULER312_STATES = ("phi", "theta", "psi", "wx", "wy", "wz")
QUAT_STATES = ("q0", "q1", "q2", "q3", "wx", "wy", "wz")
FREE_PARS = ("h", "lam")
# h_s: sigma-part torque (k x r_hat) coefficient; a_c, a_z: the voltage-modulation torque in the body
# frame (see rhs_closed_loop); sK, cK, K: partition angle; half_n = N/2
CLOSED_LOOP_PARS = ("h_s", "lam", "a_c", "a_z", "sK", "cK", "K", "half_n")


def rhs_free_euler312(t: Any, y: Any, p: Any, ops: Any) -> list:
    """ATT Eqs. (11)-(16): 3-1-2 kinematics and Euler's equations with the torque of Eq. (10).

    State (phi, theta, psi, wx, wy, wz) with rates over omega0, time tau = omega0 t; pars (h, lam)
    of Eq. (17). Singular at cos(phi) = 0 (Eqs. 12-13).

    Parameters
    ----------
    t : float or expression
        Non-dimensional time tau = omega0 t.
    y : sequence
        The state.
    p : sequence
        The parameters.
    ops : module-like
        The operations (numpy's or heyoka's) of :mod:`esail.core.propagate`.

    Returns
    -------
    list
        The derivatives.
    """
    phi, theta, _psi, wx, wy, wz = y
    h, lam = p
    ct, st = ops.cos(theta), ops.sin(theta)
    cp, sp = ops.cos(phi), ops.sin(phi)
    spin = wz * ct - wx * st
    return [
        wx * ct + wz * st,                       # Eq. (11)
        wy - spin * sp / cp,                     # Eq. (12)
        spin / cp,                               # Eq. (13)
        -h * sp + lam * wy * wz,                 # Eq. (14)
        -h * st * cp - lam * wx * wz,            # Eq. (15)
        0.0 * wz,                                # Eq. (16)
    ]


def _quat_kinematics(q0: Any, q1: Any, q2: Any, q3: Any, wx: Any, wy: Any, wz: Any) -> list:
    """q_dot = q (x) (0, w) / 2 for body rates w (R rotates body vectors into T_I)."""
    return [0.5 * (-q1 * wx - q2 * wy - q3 * wz), 0.5 * (q0 * wx + q2 * wz - q3 * wy),
            0.5 * (q0 * wy + q3 * wx - q1 * wz), 0.5 * (q0 * wz + q1 * wy - q2 * wx)]


def rhs_free_quaternion(t: Any, y: Any, p: Any, ops: Any) -> list:
    """The same dynamics as :func:`rhs_free_euler312` with quaternion kinematics (no singularity).

    Parameters
    ----------
    t : float or expression
        Non-dimensional time tau = omega0 t.
    y : sequence
        The state.
    p : sequence
        The parameters.
    ops : module-like
        The operations (numpy's or heyoka's) of :mod:`esail.core.propagate`.

    Returns
    -------
    list
        The derivatives.
    """
    q0, q1, q2, q3, wx, wy, wz = y
    h, lam = p
    rx, ry, _rz = rhat_quat(q0, q1, q2, q3)
    return _quat_kinematics(q0, q1, q2, q3, wx, wy, wz) + [
        -h * ry + lam * wy * wz,      # T = h (k x r_hat), k x r_hat = (-r_y, r_x, 0)
        h * rx - lam * wx * wz,
        0.0 * wz,
    ]


def rhs_closed_loop(t: Any, y: Any, p: Any, ops: Any) -> list:
    """Quaternion dynamics under the tether-by-tether torque with two-half-sail voltages.

    Tethers whose direction i_k has a positive component along r_hat's projection on the sail plane
    (the side of the transverse thrust) carry sigma + Delta, the others sigma - Delta (ATT Sec. 4).
    Between two crossings of the partition plane by tethers the set of high-voltage tethers is fixed
    and the torque of the voltage difference is, in T_B (docs/attitude.md),
    a_c r_z (sin K, -cos K, 0) - a_z (sin K r_x - cos K r_y) k, with K fixed for the leg; the
    equal-voltage part is h_s (k x r_hat). The axial torque changes the spin rate (I_z = (1 - lam) I_t).

    Parameters
    ----------
    t : float or expression
        Non-dimensional time tau = omega0 t.
    y : sequence
        The state.
    p : sequence
        The parameters. (:data:`CLOSED_LOOP_PARS`)
    ops : module-like
        The operations (numpy's or heyoka's) of :mod:`esail.core.propagate`.

    Returns
    -------
    list
        The derivatives.
    """
    q0, q1, q2, q3, wx, wy, wz = y
    h_s, lam, a_c, a_z, s_k, c_k, _k, _half_n = p
    rx, ry, rz = rhat_quat(q0, q1, q2, q3)
    tx = -h_s * ry + a_c * rz * s_k
    ty = h_s * rx - a_c * rz * c_k
    tz = -a_z * (s_k * rx - c_k * ry)
    return _quat_kinematics(q0, q1, q2, q3, wx, wy, wz) + [
        tx + lam * wy * wz, ty - lam * wx * wz, tz / (1.0 - lam)]


def ev_turning_euler312(t: Any, y: Any, p: Any, ops: Any) -> Any:
    """d(cos alpha_n)/dtau: zero at the turning points of the pitch angle (Euler 3-1-2 state).

    Parameters
    ----------
    t : float or expression
        Non-dimensional time tau = omega0 t.
    y : sequence
        The state.
    p : sequence
        The parameters.
    ops : module-like
        The operations (numpy's or heyoka's) of :mod:`esail.core.propagate`.

    Returns
    -------
    float or expression
        The event function.
    """
    rx, ry, _ = rhat_euler312(y[0], y[1], ops)
    return y[4] * rx - y[3] * ry


def ev_turning_quaternion(t: Any, y: Any, p: Any, ops: Any) -> Any:
    """d(cos alpha_n)/dtau = w_y r_x - w_x r_y (r_hat is fixed in T_I), quaternion state.

    Parameters
    ----------
    t : float or expression
        Non-dimensional time tau = omega0 t.
    y : sequence
        The state.
    p : sequence
        The parameters.
    ops : module-like
        The operations (numpy's or heyoka's) of :mod:`esail.core.propagate`.

    Returns
    -------
    float or expression
        The event function.
    """
    rx, ry, _ = rhat_quat(y[0], y[1], y[2], y[3])
    return y[5] * rx - y[4] * ry


EULER312_COS_PHI_MIN = 0.02   # |phi| = 88.85 deg: the 3-1-2 run stops before its singularity


def ev_euler312_singularity(t: Any, y: Any, p: Any, ops: Any) -> Any:
    """Zero where cos(phi) reaches EULER312_COS_PHI_MIN (approach to the singularity of Eqs. 12-13).

    Parameters
    ----------
    t : float or expression
        Non-dimensional time tau = omega0 t.
    y : sequence
        The state.
    p : sequence
        The parameters.
    ops : module-like
        The operations (numpy's or heyoka's) of :mod:`esail.core.propagate`.

    Returns
    -------
    float or expression
        The event function.
    """
    return ops.cos(y[0]) - EULER312_COS_PHI_MIN


def ev_partition(t: Any, y: Any, p: Any, ops: Any) -> Any:
    """cos(N (K - delta_n)/2): positive inside a leg, zero when a tether crosses the partition plane.

    Parameters
    ----------
    t : float or expression
        Non-dimensional time tau = omega0 t.
    y : sequence
        The state.
    p : sequence
        The parameters.
    ops : module-like
        The operations (numpy's or heyoka's) of :mod:`esail.core.propagate`.

    Returns
    -------
    float or expression
        The event function.
    """
    rx, ry, _ = rhat_quat(y[0], y[1], y[2], y[3])
    return ops.cos(p[7] * (p[6] - ops.atan2(ry, rx)))


def partition_phase(delta_n: float, n: int) -> float:
    """Partition phase phi_s = K - delta_n in [-pi/N, pi/N) of the tether set high at ``delta_n``.

    The high-voltage set is {k: cos(zeta_k - delta_n) > 0}; with phi_s = 0 the partition line lies
    midway between two tethers (the configuration of ATT Eq. 33). As the sail spins (omega > 0)
    delta_n decreases and phi_s grows: a set is entered at -pi/N and left at +pi/N, so a start on a
    crossing takes the set being entered.

    Parameters
    ----------
    delta_n : float
        Clock angle [rad].
    n : int
        Number of tethers N.

    Returns
    -------
    float
        phi_s [rad].
    """
    period = 2.0 * math.pi / n
    x = 0.5 * math.pi - math.pi / n - delta_n
    phase = x - period * math.floor((x + 0.5 * period) / period)
    if phase >= 0.5 * period * (1.0 - 1e-9):   # on a crossing to rounding: the set being entered
        phase -= period
    return phase
