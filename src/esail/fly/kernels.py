"""The flight's plain-float kernels: the refined model's thrust for any spin axis.

Quarta & Mengali (2016), Eqs. (37)-(41): the circle form of the refined model's thrust,
a = a_c (r_E/r)^n [(d + R cos 2 alpha_n) r_hat + R sin 2 alpha_n t_hat] in the plane of the Sun
line and the sail normal, written for any axis k as a = a_c (r_E/r)^n [(d - R) r_hat +
2 R (r_hat . k) k]. Plain floats and tuples: it sits inside the flight's right-hand side, which
DOP853 calls tens of thousands of times per flight, so the planar flight's right-hand side and
its diagnostics are also compiled (:func:`compiled_flight`, numba): the same arithmetic in the
same order as the Python of :mod:`.coupled` (with CPython's hypot and pow), so that a flight is the
same bits either way.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["circle_thrust", "compiled_flight", "PARAMS"]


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


# --------------------------------------------------------------------------------------------
# The planar flight's right-hand side and diagnostics, compiled by numba: the arithmetic of
# esail.fly.coupled._Flight (command, rhs, diagnostics), esail.attitude.steering.steer and
# esail.attitude.averaged.bending_torque, in the same order, so the flights agree to rounding.
# Parameters travel in one float vector (PARAMS); a pitch spline as its breakpoints and (n, 4)
# coefficients (esail.fly.schedule.Arc).
# --------------------------------------------------------------------------------------------

#: The entries of the parameter vector ``p`` of the compiled kernels, in order. ``two`` is 2.0,
#: given at run time: CPython computes x**2 with the C library's pow, which LLVM would fold into
#: x*x for a constant exponent (they differ in the last bit).
PARAMS = ("k_thrust", "exponent", "d", "R", "level", "actuator", "spin_held", "C1", "G1", "X1", "I_z", "omega0",
          "g", "m_max", "t1", "AU", "GM_SUN", "two")


def _two_product(a, b):
    """a * b and its rounding error, exactly (Dekker 1971, the Veltkamp split)."""
    p = a * b
    f = 134217729.0 * a
    ah = f - (f - a)
    al = a - ah
    g = 134217729.0 * b
    bh = g - (g - b)
    bl = b - bh
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


def _hypot(a, b):
    """``math.hypot(a, b)`` of CPython (its correctly rounded vector_norm: a lossless scaled
    sum of squares, a compensated sum, one correction of the square root), bit for bit, where
    the C library's hypot differs in the last bit."""
    a, b = abs(a), abs(b)
    mx = max(a, b)
    if mx == 0.0:
        return mx
    _, e = math.frexp(mx)
    scale = math.ldexp(1.0, -e)
    csum, frac1, frac2 = 1.0, 0.0, 0.0
    for x in (a * scale, b * scale):
        hi, lo = _two_product(x, x)
        s = csum + hi
        frac2 += (csum - s) + hi
        csum = s
        frac1 += lo
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    hi, lo = _two_product(-h, h)
    s = csum + hi
    frac2 += (csum - s) + hi
    csum = s
    frac1 += lo
    h += (csum - 1.0 + (frac1 + frac2)) / (2.0 * h)
    return h / scale


def _pitch(t, x, c, t1):
    """alpha_n and its rate on a spline (esail.fly.schedule.Arc.pitch)."""
    n = c.shape[0]
    if t >= t1:
        i = n - 1
        dt = x[x.shape[0] - 1] - x[i]
        a = ((c[i, 0] * dt + c[i, 1]) * dt + c[i, 2]) * dt + c[i, 3]
        return a, 0.0
    i = min(max(np.searchsorted(x, t, side="right") - 1, 0), n - 1)
    dt = t - x[i]
    a = ((c[i, 0] * dt + c[i, 1]) * dt + c[i, 2]) * dt + c[i, 3]
    return a, (3.0 * c[i, 0] * dt + 2.0 * c[i, 1]) * dt + c[i, 2]


def _command(t, y, x, c, p):
    """(r_hat, r_E/r, n_c, n_c', r) in the sail's actual local frame, as 14 floats."""
    px, py, pz, vx, vy, vz = y[0], y[1], y[2], y[3], y[4], y[5]
    r = math.sqrt(px * px + py * py + pz * pz)
    rx, ry, rz = px / r, py / r, pz / r
    rho = _hypot(rx, ry)
    tx, ty = -ry / rho, rx / rho
    vr = vx * rx + vy * ry + vz * rz
    dx, dy, dz = (vx - vr * rx) / r, (vy - vr * ry) / r, (vz - vr * rz) / r
    a, ad = _pitch(t, x, c, p[14])
    ca, sa = math.cos(a), math.sin(a)
    n0, n1, n2 = ca * rx + sa * tx, ca * ry + sa * ty, ca * rz
    d0 = ad * (-sa * rx + ca * tx) + ca * dx - sa * dy
    d1 = ad * (-sa * ry + ca * ty) + ca * dy + sa * dx
    d2 = ad * (-sa * rz) + ca * dz
    return rx, ry, rz, p[15] / r, n0, n1, n2, d0, d1, d2, r


def _steer(H, r_hat, s, n_c, nd_c, p):
    """esail.attitude.steering.steer: (dH/dt (3), m, m requested); the vectors as 3-tuples."""
    H0, H1, H2 = H
    rx, ry, rz = r_hat
    nx, ny, nz = n_c
    dx, dy, dz = nd_c
    h = math.sqrt(H0 * H0 + H1 * H1 + H2 * H2)
    kx, ky, kz = H0 / h, H1 / h, H2 / h
    if nx * kx + ny * ky + nz * kz < 0.0:
        nx, ny, nz, dx, dy, dz = -nx, -ny, -nz, -dx, -dy, -dz
    g = p[12]
    cn = nx * kx + ny * ky + nz * kz
    cd = dx * kx + dy * ky + dz * kz
    cb = kx * rx + ky * ry + kz * rz
    q = p[7] * s * s * (p[11] / (h / p[10])) ** p[17] * (1.0 if cb >= 0.0 else -1.0)
    bx, by, bz = q * (ky * rz - kz * ry), q * (kz * rx - kx * rz), q * (kx * ry - ky * rx)
    tx = h * (dx - cd * kx + g * (nx - cn * kx)) - bx
    ty = h * (dy - cd * ky + g * (ny - cn * ky)) - by
    tz = h * (dz - cd * kz + g * (nz - cn * kz)) - bz
    tn = math.sqrt(tx * tx + ty * ty + tz * tz)
    c = rx * kx + ry * ky + rz * kz
    if tn == 0.0:
        return bx, by, bz, 0.0, 0.0
    ux, uy, uz = tx / tn, ty / tn, tz / tn
    authority = s * p[8] * abs(c)
    m_req = tn / authority if authority > 0.0 else math.inf
    m = min(m_req, p[13])
    sg = 1.0 if c >= 0.0 else -1.0
    ta = m * s * p[8] * abs(c)
    ax = -m * s * p[9] * sg * (ux * rx + uy * ry + uz * rz)
    return bx + ta * ux + ax * kx, by + ta * uy + ax * ky, bz + ta * uz + ax * kz, m, m_req


def _rhs(t, y, x, c, p, track):
    """d/dt of (position, velocity, angular momentum) on one arc (esail.fly.coupled._Flight.rhs);
    ``track[0]`` is raised to the modulation requested (inf for a nan), so that it ends as the
    largest request over every evaluation of a flight (esail.fly.coupled.fly_transfers)."""
    rx, ry, rz, s, n0, n1, n2, d0, d1, d2, r = _command(t, y, x, c, p)
    H0, H1, H2 = y[6], y[7], y[8]
    g = -p[16] / r ** p[17]
    level = p[4]
    out = np.empty(9)
    out[0], out[1], out[2] = y[3], y[4], y[5]
    if level > 0.0:
        h0, h1, h2, _, m_req = _steer((H0, H1, H2), (rx, ry, rz), s * level, (n0, n1, n2), (d0, d1, d2), p)
        if m_req != m_req:
            track[0] = math.inf
        elif m_req > track[0]:
            track[0] = m_req
        h = math.sqrt(H0 ** p[17] + H1 ** p[17] + H2 ** p[17])
        kx, ky, kz = H0 / h, H1 / h, H2 / h
        if p[6] > 0.0:
            ax = h0 * kx + h1 * ky + h2 * kz
            h0, h1, h2 = h0 - ax * kx, h1 - ax * ky, h2 - ax * kz
        f = level * p[0] / r ** p[1]
        cc = rx * kx + ry * ky + rz * kz
        pp, qq = f * (p[2] - p[3]), f * 2.0 * p[3] * cc
        out[3], out[4], out[5] = g * rx + (pp * rx + qq * kx), g * ry + (pp * ry + qq * ky), g * rz + (pp * rz + qq * kz)
    else:
        out[3], out[4], out[5] = g * rx, g * ry, g * rz
        h0 = h1 = h2 = 0.0
        if p[5] > 0.0:
            h = math.sqrt(H0 ** p[17] + H1 ** p[17] + H2 ** p[17])
            kx, ky, kz = H0 / h, H1 / h, H2 / h
            sg = 1.0 if n0 * kx + n1 * ky + n2 * kz >= 0.0 else -1.0
            cn = sg * (n0 * kx + n1 * ky + n2 * kz)
            cd = sg * (d0 * kx + d1 * ky + d2 * kz)
            gi = p[12]
            h0 = h * (sg * d0 - cd * kx + gi * (sg * n0 - cn * kx))
            h1 = h * (sg * d1 - cd * ky + gi * (sg * n1 - cn * ky))
            h2 = h * (sg * d2 - cd * kz + gi * (sg * n2 - cn * kz))
    out[6], out[7], out[8] = h0, h1, h2
    return out


def _diagnostics(ts, ys, x, c, p, out):
    """esail.fly.coupled._Flight.diagnostics at every sample of one arc, into the rows of ``out``."""
    for j in range(ts.shape[0]):
        y = ys[j]
        rx, ry, rz, s, n0, n1, n2, d0, d1, d2, r = _command(ts[j], y, x, c, p)
        H0, H1, H2 = y[6], y[7], y[8]
        h = math.sqrt(H0 * H0 + H1 * H1 + H2 * H2)
        kx, ky, kz = H0 / h, H1 / h, H2 / h
        cx, cy, cz = ky * n2 - kz * n1, kz * n0 - kx * n2, kx * n1 - ky * n0
        out[j, 0] = math.atan2(math.sqrt(cx * cx + cy * cy + cz * cz), abs(kx * n0 + ky * n1 + kz * n2))
        out[j, 4] = math.acos(min(1.0, abs(kx * rx + ky * ry + kz * rz)))
        level = p[4]
        if level == 0.0:
            out[j, 1], out[j, 2], out[j, 3], out[j, 5] = 0.0, 0.0, 0.0, 0.0
            continue
        _, _, _, m, m_req = _steer((H0, H1, H2), (rx, ry, rz), s * level, (n0, n1, n2), (d0, d1, d2), p)
        sg = 1.0 if n0 * kx + n1 * ky + n2 * kz >= 0 else -1.0
        m0, m1, m2 = n0 * sg, n1 * sg, n2 * sg
        _, _, _, _, m_need = _steer((h * m0, h * m1, h * m2), (rx, ry, rz), s * level, (m0, m1, m2), (d0, d1, d2), p)
        out[j, 1], out[j, 2], out[j, 3], out[j, 5] = m, m_req, m_need, level


_COMPILED: list = []


def compiled_flight():
    """The compiled (right-hand side, diagnostics) of a planar flight's arc, or None without numba.

    ``rhs(t, y, x, c, p, track)`` returns d/dt of the state (9,) [m, m/s, N m s] and raises
    ``track[0]`` (a (1,) float array) to the modulation it requested; ``diagnostics(ts, ys, x,
    c, p, out)`` fills ``out`` (n, 6) with the pointing error [rad], m, m requested, m needed on the
    command [-], alpha_n [rad] and the sigma level [-] at the samples ``ts`` (n,), ``ys`` (n, 9).
    ``x`` (k + 1,) and ``c`` (k, 4) are the arc's pitch spline, ``p`` the floats of :data:`PARAMS`.
    Compiled on first use, cached on disk.

    Returns
    -------
    tuple of callable or None
        (rhs, diagnostics).
    """
    if not _COMPILED:
        try:
            from numba import njit
        except ImportError:  # pragma: no cover
            _COMPILED.append(None)
            return None
        jit = njit(cache=True, nogil=True)
        g = globals()
        for name in ("_two_product", "_hypot", "_pitch", "_command", "_steer"):
            g[name] = jit(g[name])
        _COMPILED.append((jit(_rhs), jit(_diagnostics)))
    return _COMPILED[0]
