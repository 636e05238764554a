"""Equations of motion near an L1-type artificial equilibrium point (AEP), written once for heyoka and numpy.

Circular restricted three-body problem, Sun-[Earth+Moon], synodic frame (Niccolai, Caruso, Quarta
& Mengali, AEP Eq. 2): origin at the barycentre, Sun at (-mu, 0, 0), Earth+Moon at (1 - mu, 0, 0),
length unit l = 1 au, time unit 1/omega with omega = sqrt(G (m_sun + m_earth) / l^3). The E-sail
faces the Sun (n_hat = rho_hat, AEP Sec. II-B), so its acceleration is the radial
a = beta (1 - mu) rho_vec / rho^2 of AEP Eqs. (9)-(10). Voltage feedback (AEP Eqs. 21-22) sets

    beta_cmd = beta0 * q - k1 (x - x0) - k2 x_dot,       beta = clip(beta_cmd, 0, beta0 * s)

where ``q`` is the leg's feedforward factor (1, or the saturated fraction of AEP Eq. 27) and
``s`` the leg's voltage cap as a multiple of beta0 (the cap on the total voltage, see
docs/equilibria.md "Decisions"); a thrust cannot point at the Sun, hence the clip at 0.

Elliptic restricted problem: the standard pulsating (rotating, scaled) frame with the true
anomaly f of the Earth+Moon as independent variable (Szebehely 1967, *Theory of Orbits*, Sec. 10.3):
lengths in units of the instantaneous Sun-[Earth+Moon] distance r(f) = a (1 - e^2)/(1 + e cos f),
a = 1 au, and

    x'' - 2 y' = U_x / (1 + e cos f),   y'' + 2 x' = U_y / (1 + e cos f),
    z'' = U_z / (1 + e cos f) - z,      U = (x^2 + y^2 + z^2)/2 + (1 - mu)/rho_s + mu/rho_e.

A physical acceleration A enters as A r^3 / (G M p) with p = a (1 - e^2); for the E-sail (|A| =
a_c r_E / distance) that is (1/(1 + e cos f)) beta r(f) (1 - mu) rho_vec / rho_s^2 with r(f) in au:
the thrust falls as 1/r while gravity falls as 1/r^2, so a constant beta does not keep a point
fixed in this frame. ``feedforward = 1`` adds the nominal beta0 / r(f) that does (the pulsating
AEP); ``feedforward = 0`` keeps beta0 and leaves it to the feedback (what reproduces the paper's
elliptic numbers; see docs/equilibria.md). At e = 0 the equations are those of the circular case.

Events (compiled with each system): ``lost`` -- the distance from the AEP reaches the radius
sqrt(r_lost2) (terminal); ``merge`` (circular only) -- beta_cmd reaches beta0 * s_event
(terminal; guards merged legs, see :mod:`esail.equilibria.closed_loop`). A run without merged
legs (a constant wind) compiles :func:`constant_wind_system` with :func:`constant_wind_lost`, the
same ``lost`` on the right-hand side's own terms. Event functions are kept of
order <= 1 (the merge event as an arctangent): with heyoka 7.13 the error control loosens with
their magnitude (measured here: an event function of size 5e4 halved the number of steps and cost
2 km of accuracy over 50 years; of size 0.5 it changes nothing).
"""

from __future__ import annotations

import math
import threading
from typing import Any

import numpy as np

from ..core.propagate import Event, NUMPY_OPS, OdeSystem

__all__ = ["CIRCULAR_PARS", "CONSTANT_WIND_PARS", "ELLIPTIC_PARS", "NO_CAP", "NO_EVENT", "circular_system",
           "constant_wind_system", "constant_wind_lost", "constant_wind_lost_pars", "elliptic_system", "events_for",
           "evaluate_rhs", "circular_samples", "circular_leg_samples"]

CIRCULAR_PARS = ("mass_ratio", "beta0", "k1", "k2", "x0", "q_ff", "s_cap", "s_event", "r_lost2")
ELLIPTIC_PARS = ("mass_ratio", "beta0", "k1", "k2", "x0", "ecc", "feedforward", "r_lost2")
CONSTANT_WIND_PARS = CIRCULAR_PARS[:7] + ("lost_xe", "lost_c0")
NO_CAP = 1.0e6      # s_cap meaning "no voltage cap"
NO_EVENT = 1.0e6    # s_event meaning "no merged leg to guard"


def _beta_clip(ops: Any, b_cmd: Any, cap: Any) -> Any:
    b = ops.select(ops.lt(b_cmd, cap), b_cmd, cap)
    return ops.select(ops.gt(b, 0.0), b, 0.0)


def _primary_distances(ops: Any, x: Any, yy: Any, z: Any, mu: Any, spatial: bool) -> tuple:
    """x offsets from the Sun and the Earth+Moon, their squared distances and distances."""
    xs = x + mu
    xe = x - 1.0 + mu
    rs2 = xs * xs + yy * yy + (z * z if spatial else 0.0)
    re2 = xe * xe + yy * yy + (z * z if spatial else 0.0)
    return xs, xe, rs2, re2, ops.sqrt(rs2), ops.sqrt(re2)


def _circular_rhs(spatial: bool):
    def rhs(t, y, p, ops):
        if spatial:
            x, yy, z, vx, vy, vz = y
        else:
            x, yy, vx, vy = y
            z = 0.0
        mu, beta0, k1, k2, x0, q_ff, s_cap = p[:7]
        xs, xe, rs2, re2, rs, re = _primary_distances(ops, x, yy, z, mu, spatial)
        beta = _beta_clip(ops, beta0 * q_ff - k1 * (x - x0) - k2 * vx, beta0 * s_cap)
        gs = (beta * rs - 1.0) * (1.0 - mu) / (rs2 * rs)     # gravity of the Sun + thrust, over rho_s
        ge = mu / (re2 * re)
        ax = 2.0 * vy + x + gs * xs - ge * xe
        ay = -2.0 * vx + yy + gs * yy - ge * yy
        if spatial:
            return [vx, vy, vz, ax, ay, gs * z - ge * z]
        return [vx, vy, ax, ay]

    return rhs


def _elliptic_rhs(spatial: bool):
    def rhs(f, y, p, ops):
        if spatial:
            x, yy, z, vx, vy, vz = y
        else:
            x, yy, vx, vy = y
            z = 0.0
        mu, beta0, k1, k2, x0, ecc, ff = p[:7]
        c = 1.0 + ecc * ops.cos(f)
        r = (1.0 - ecc * ecc) / c            # r(f) / a
        xs, xe, rs2, re2, rs, re = _primary_distances(ops, x, yy, z, mu, spatial)
        b_nom = beta0 * (1.0 + ff * (1.0 / r - 1.0))
        beta = _beta_clip(ops, b_nom - k1 * (x - x0) - k2 * vx, NO_CAP * beta0)
        gs = (beta * r * rs - 1.0) * (1.0 - mu) / (rs2 * rs)
        ge = mu / (re2 * re)
        ux = x + gs * xs - ge * xe
        uy = yy + gs * yy - ge * yy
        ax = 2.0 * vy + ux / c
        ay = -2.0 * vx + uy / c
        if spatial:
            return [vx, vy, vz, ax, ay, (gs * z - ge * z + z) / c - z]
        return [vx, vy, ax, ay]

    return rhs


def _state_names(spatial: bool) -> tuple[str, ...]:
    return ("x", "y", "z", "vx", "vy", "vz") if spatial else ("x", "y", "vx", "vy")


def circular_system(spatial: bool = False, event_pars: bool = True) -> OdeSystem:
    """The controlled circular problem, written once for heyoka and numpy.

    Parameters
    ----------
    spatial : bool
        3-D (x, y, z, vx, vy, vz) instead of planar (x, y, vx, vy).
    event_pars : bool
        Declare the events' parameters (s_event, r_lost2) after the equations' seven; False for
        an integrator without events (heyoka refuses parameters that nothing uses).

    Returns
    -------
    OdeSystem
        The system, with the parameters :data:`CIRCULAR_PARS` (the first seven without
        ``event_pars``).
    """
    return OdeSystem(f"aep_cr3bp_{'3d' if spatial else '2d'}", _state_names(spatial),
                     CIRCULAR_PARS if event_pars else CIRCULAR_PARS[:7], _circular_rhs(spatial))


def constant_wind_system(spatial: bool = False) -> OdeSystem:
    """The circular problem of a run without merged legs (a constant wind): the equations of
    :func:`circular_system`, the parameters :data:`CONSTANT_WIND_PARS` (the ``lost`` event of
    :func:`constant_wind_lost` after the equations' seven).

    Parameters
    ----------
    spatial : bool
        3-D instead of planar.

    Returns
    -------
    OdeSystem
        The system.
    """
    return OdeSystem(f"aep_cr3bp_{'3d' if spatial else '2d'}", _state_names(spatial), CONSTANT_WIND_PARS,
                     _circular_rhs(spatial))


def constant_wind_lost(spatial: bool = False) -> Event:
    """The ``lost`` event of :func:`constant_wind_system`, on the right-hand side's own terms.

    With c = 1 - mu - x0 and xe = x - 1 + mu (the offset from the Earth+Moon), the squared
    distance from the AEP is D^2 = (xe + c)^2 + y^2 [+ z^2] = r_e^2 + 2 c xe + c^2, so
    D^2 - r_lost^2 = r_e^2 + lost_xe xe + lost_c0 with lost_xe = 2 c, lost_c0 = c^2 - r_lost^2
    (:func:`constant_wind_lost_pars`). r_e^2 and xe are subexpressions of the right-hand side,
    so heyoka's decomposition shares them and the event adds no product of series (measured:
    ``propagate_grid`` of the 10-day, 50-year run 0.580 against 0.603 ms with (x - x0)^2 + y^2,
    0.538 without an event). The terms are ~4e-4 (the Earth is 0.0195 au away) against
    r_lost^2 ~ 2e-5: the zero is located to the same few units of rounding.

    Parameters
    ----------
    spatial : bool
        3-D state.

    Returns
    -------
    Event
        The terminal event, upward (the distance growing through r_lost).
    """
    def lost(t, y, p, ops):
        z = y[2] if spatial else 0.0
        _, xe, _, re2, _, _ = _primary_distances(ops, y[0], y[1], z, p[0], spatial)
        return re2 + p[7] * xe + p[8]

    return Event("lost", lost, terminal=True, direction=1)


def constant_wind_lost_pars(mass_ratio: float, x0: float, r_lost2: float) -> tuple[float, float]:
    """``lost_xe`` and ``lost_c0`` of :func:`constant_wind_lost`.

    Parameters
    ----------
    mass_ratio : float
        mu [-].
    x0 : float
        The AEP's x (canonical).
    r_lost2 : float
        The squared radius of the neighbourhood (canonical).

    Returns
    -------
    tuple of float
        (2 c, c^2 - r_lost2), c = 1 - mu - x0.
    """
    c = 1.0 - mass_ratio - x0
    return 2.0 * c, c * c - r_lost2


def elliptic_system(spatial: bool = False) -> OdeSystem:
    """The controlled elliptic problem in the pulsating frame; the independent variable is f.

    Parameters
    ----------
    spatial : bool
        3-D instead of planar.

    Returns
    -------
    OdeSystem
        The system, with the parameters :data:`ELLIPTIC_PARS`.
    """
    return OdeSystem(f"aep_er3bp_{'3d' if spatial else '2d'}", _state_names(spatial), ELLIPTIC_PARS,
                     _elliptic_rhs(spatial))


def events_for(elliptic: bool, spatial: bool) -> list[Event]:
    """The events compiled with a system (see the module docstring).

    Parameters
    ----------
    elliptic : bool
        The elliptic problem (only ``lost``) or the circular one (``lost`` and ``merge``).
    spatial : bool
        3-D state.

    Returns
    -------
    list of Event
        The terminal events.
    """
    iz = 2 if spatial else None

    def d2(y, p):
        out = (y[0] - p[4]) * (y[0] - p[4]) + y[1] * y[1]
        return out + y[iz] * y[iz] if iz is not None else out

    if elliptic:
        def lost(f, y, p, ops):
            r = (1.0 - p[5] * p[5]) / (1.0 + p[5] * ops.cos(f))
            return r * r * d2(y, p) - p[7]

        return [Event("lost", lost, terminal=True, direction=1)]

    def lost_c(t, y, p, ops):
        return d2(y, p) - p[8]

    iv = 3 if spatial else 2

    def merge(t, y, p, ops):
        b_cmd = p[1] * p[5] - p[2] * (y[0] - p[4]) - p[3] * y[iv]
        return 0.5 * ops.atan(b_cmd / p[1] - p[7])    # bounded by pi/4, same zero

    return [Event("lost", lost_c, terminal=True, direction=1),
            Event("merge", merge, terminal=True, direction=1)]


def evaluate_rhs(elliptic: bool, spatial: bool, s: np.ndarray, y: np.ndarray, pars: np.ndarray) -> np.ndarray:
    """The right-hand side evaluated by numpy at many states.

    Parameters
    ----------
    elliptic : bool
        The elliptic problem.
    spatial : bool
        3-D state.
    s : numpy.ndarray
        (m,) independent variable (canonical time or f).
    y : numpy.ndarray
        (m, n_state) canonical states.
    pars : array_like
        (m, n_par) or (n_par,) parameters.

    Returns
    -------
    numpy.ndarray
        (m, n_state) derivatives.
    """
    rhs = _elliptic_rhs(spatial) if elliptic else _circular_rhs(spatial)
    pars = np.broadcast_to(np.asarray(pars, dtype=float), (len(y), np.shape(pars)[-1]))
    with np.errstate(all="ignore"):
        out = rhs(s, list(y.T), list(pars.T), NUMPY_OPS)
    return np.array(np.broadcast_arrays(*[np.asarray(o, dtype=float) for o in out])).T


# --- compiled pass over the samples of a circular-problem run --------------------------------------
def _circular_samples_py(y, p, acc, scale, conv, b_ref, out, offset):  # pragma: no cover  (compiled by numba)
    """Distance and lightness number at every sample of a circular run, in one pass.

    The formulas of :func:`esail.equilibria.sampling._distance_squared` and ``_beta_at`` (the
    numpy versions, which stay the reference): with the offset d = (x - x0, y[, z]) from the AEP,
    D^2 = |d|^2 l^2, dD^2/dt = 2 (d . v) l^2 / T; beta_cmd = beta0 q - k1 (x - x0) - k2 vx, clipped
    to [0, beta0 s_cap], and d beta / dt = -(k1 vx + k2 ax) / T inside the clip (0 outside).

    Parameters
    ----------
    y : numpy.ndarray
        (m, n_state) canonical states.
    p : numpy.ndarray
        (m, n_par) parameter rows (:data:`CIRCULAR_PARS`).
    acc : numpy.ndarray
        (m, n_state) right-hand side at the samples, or (0, n_state) when k2 is 0 everywhere.
    scale : numpy.ndarray
        (3,) l^2 [m^2], 2 l^2 / T [m^2/s] and l [m] (l = 1 au, T the time unit).
    conv : float
        1 / T [1/s].
    b_ref : float
        The beta the variation g is measured from.
    out : numpy.ndarray
        (7, m) output rows: D^2 [m^2], dD^2/dt [m^2/s], distance [m], beta, beta_nominal,
        g = (beta - b_ref)^2 and dg/dt [1/s].
    offset : numpy.ndarray
        (m, 3) output, the offset from the AEP [m].
    """
    m, n = y.shape
    nv = n // 2
    with_acc = acc.shape[0] > 0
    for j in range(m):
        dx = y[j, 0] - p[j, 4]
        dy = y[j, 1]
        dz = y[j, 2] if nv == 3 else 0.0
        s2 = dx * dx + dy * dy
        sd = dx * y[j, nv] + dy * y[j, nv + 1]
        if nv == 3:
            s2 += dz * dz
            sd += dz * y[j, nv + 2]
        d2 = s2 * scale[0]
        out[0, j] = d2
        out[1, j] = sd * scale[1]
        offset[j, 0] = dx * scale[2]
        offset[j, 1] = dy * scale[2]
        offset[j, 2] = dz * scale[2]
        out[2, j] = math.sqrt(d2)
        b0 = p[j, 1]
        bnom = b0 * p[j, 5]
        cap = b0 * p[j, 6]
        bcmd = bnom - p[j, 2] * dx - p[j, 3] * y[j, nv]
        dcmd = 0.0 - p[j, 2] * y[j, nv]
        if with_acc:
            dcmd = dcmd - p[j, 3] * acc[j, nv]
        beta = min(max(bcmd, 0.0), cap)
        dbeta = dcmd * conv if (bcmd > 0.0 and bcmd < cap) else 0.0
        out[3, j] = beta
        out[4, j] = bnom
        out[5, j] = (beta - b_ref) ** 2
        out[6, j] = 2.0 * (beta - b_ref) * dbeta


_COMPILED: list = []


def circular_samples(y: np.ndarray, p: np.ndarray, acc: np.ndarray, scale: np.ndarray, conv: float,
                     b_ref: float) -> tuple[np.ndarray, np.ndarray]:
    """The distance and lightness number at the samples of a circular run (see
    :func:`_circular_samples_py`), compiled by numba on first use (cached on disk).

    Parameters
    ----------
    y : numpy.ndarray
        (m, n_state) canonical states.
    p : numpy.ndarray
        (m, n_par) parameter rows.
    acc : numpy.ndarray
        (m, n_state) right-hand side, or (0, n_state) when no derivative gain is used.
    scale : numpy.ndarray
        (3,) l^2 [m^2], 2 l^2 / T [m^2/s], l [m].
    conv : float
        1 / T [1/s].
    b_ref : float
        The reference beta of the variation.

    Returns
    -------
    rows : numpy.ndarray
        (7, m): D^2 [m^2], dD^2/dt [m^2/s], distance [m], beta, beta_nominal, (beta - b_ref)^2
        and its time derivative [1/s].
    offset : numpy.ndarray
        (m, 3) offset from the AEP [m].
    """
    if not _COMPILED:
        try:
            from numba import njit

            _COMPILED.append(njit(cache=True, nogil=True)(_circular_samples_py))
        except ImportError:  # pragma: no cover
            _COMPILED.append(_circular_samples_py)
    out, offset = np.empty((7, len(y))), np.empty((len(y), 3))
    _COMPILED[0](y, p, acc, scale, float(conv), float(b_ref), out, offset)
    return out, offset


# --- the same pass for a run of legs that differ in q and s_cap only (the random wind) ---------------
def _g_of_py(x_off, vx, b0, q, cap, k1, k2, conv, b_ref):  # pragma: no cover  (compiled by numba)
    """beta, beta_nominal, g = (beta - b_ref)^2 and dg/dt of one sample with a leg's q and cap
    (no derivative gain's acceleration term): the formulas and operation order of
    :func:`_circular_samples_py`."""
    bnom = b0 * q
    c = b0 * cap
    bcmd = bnom - k1 * x_off - k2 * vx
    dcmd = 0.0 - k1 * vx
    beta = min(max(bcmd, 0.0), c)
    dbeta = dcmd * conv if (bcmd > 0.0 and bcmd < c) else 0.0
    return beta, bnom, (beta - b_ref) ** 2, 2.0 * (beta - b_ref) * dbeta


_g_of = _g_of_py


def _one_leg_py(y, base, q, cap, consts, leg_of, out, offset):  # pragma: no cover  (compiled by numba)
    """:func:`_leg_samples_py` of a run of one leg (a constant wind), the same operations: the
    offsets in a loop of their own and the leg's parameters hoisted, so that the main loop
    runs ~40 % faster (measured)."""
    m, n = y.shape
    nv = n // 2
    b0, k1, k2, x0 = base[1], base[2], base[3], base[4]
    scale, conv, b_ref = consts[:3], consts[3], consts[4]
    for j in range(m):
        leg_of[j] = 0
        dx = y[j, 0] - x0
        dy = y[j, 1]
        s2 = dx * dx + dy * dy
        sd = dx * y[j, nv] + dy * y[j, nv + 1]
        if nv == 3:
            dz = y[j, 2]
            s2 += dz * dz
            sd += dz * y[j, nv + 2]
        d2 = s2 * scale[0]
        out[0][j] = d2
        out[1][j] = sd * scale[1]
        out[2][j] = math.sqrt(d2)
        out[3][j], out[4][j], out[5][j], out[6][j] = _g_of(dx, y[j, nv], b0, q, cap, k1, k2, conv, b_ref)
    for j in range(m):
        offset[j, 0] = (y[j, 0] - x0) * scale[2]
        offset[j, 1] = y[j, 1] * scale[2]
        offset[j, 2] = (y[j, 2] if nv == 3 else 0.0) * scale[2]


_one_leg = _one_leg_py


def _leg_samples_py(y, s, edges, base, legs, consts, leg_of, out, offset, ends):  # pragma: no cover  (numba)
    """:func:`_circular_samples_py` for a run of legs (``base`` = mu, beta0, k1, k2, x0; leg k has
    q = ``legs[0, k]``, s_cap = ``legs[1, k]``; ``consts`` = l^2, 2 l^2 / T, l, 1 / T, the reference
    beta and the tolerance of "on a leg edge"), without a derivative gain's acceleration term, and in the same
    pass the leg of each sample (``leg_of``: a sample on a leg edge belongs to the leg before it,
    as in ``propagate_legs``) and, when ``ends`` has rows, g and dg/dt at both ends of every
    interval with the parameters of the leg holding it (the leg of its midpoint): ``ends`` (4,
    m - 1) = g and dg/dt at the left ends, then at the right ends. ``out`` (7, m) has the rows of
    :func:`circular_samples` (each row may be a separate array: the caller keeps rows 2-4). Returns
    False (nothing written) when the sample times decrease somewhere."""
    m, n = y.shape
    nv = n // 2
    n_leg = edges.shape[0] - 1
    b0, k1, k2, x0 = base[1], base[2], base[3], base[4]
    q_leg, cap_leg = legs[0], legs[1]
    scale, conv, b_ref, edge_tol = consts[:3], consts[3], consts[4], consts[5]
    for j in range(m - 1):
        if s[j + 1] < s[j]:
            return False          # the walks below need samples that do not decrease
    if n_leg == 1 and ends.shape[0] == 0:
        _one_leg(y, base, q_leg[0], cap_leg[0], consts, leg_of, out, offset)
        return True
    # np.searchsorted(edges, s[j], side="right"), the number of edges <= s[j], by a walk
    i = 0
    for j in range(m):
        while i <= n_leg and edges[i] <= s[j]:
            i += 1
        lg = min(max(i - 1, 0), n_leg - 1)
        if lg > 0 and abs(s[j] - edges[lg]) <= edge_tol:
            lg -= 1
        leg_of[j] = lg
        dx = y[j, 0] - x0
        dy = y[j, 1]
        dz = y[j, 2] if nv == 3 else 0.0
        s2 = dx * dx + dy * dy
        sd = dx * y[j, nv] + dy * y[j, nv + 1]
        if nv == 3:
            s2 += dz * dz
            sd += dz * y[j, nv + 2]
        d2 = s2 * scale[0]
        out[0][j] = d2
        out[1][j] = sd * scale[1]
        offset[j, 0] = dx * scale[2]
        offset[j, 1] = dy * scale[2]
        offset[j, 2] = dz * scale[2]
        out[2][j] = math.sqrt(d2)
        out[3][j], out[4][j], out[5][j], out[6][j] = _g_of(dx, y[j, nv], b0, q_leg[lg], cap_leg[lg], k1, k2, conv,
                                                          b_ref)
    if ends.shape[0] == 0:
        return True
    i = 0
    for k in range(m - 1):
        mid = 0.5 * (s[k] + s[k + 1])
        while i <= n_leg and edges[i] <= mid:
            i += 1
        lg = min(max(i - 1, 0), n_leg - 1)
        q, c = q_leg[lg], cap_leg[lg]
        _, _, ends[0, k], ends[1, k] = _g_of(y[k, 0] - x0, y[k, nv], b0, q, c, k1, k2, conv, b_ref)
        _, _, ends[2, k], ends[3, k] = _g_of(y[k + 1, 0] - x0, y[k + 1, nv], b0, q, c, k1, k2, conv, b_ref)
    return True


_COMPILED_LEGS: list = []


def circular_leg_samples(y: np.ndarray, s: np.ndarray, edges: np.ndarray, base: np.ndarray, legs: np.ndarray,
                         consts: tuple, interval_ends: bool) -> tuple:
    """:func:`circular_samples` for a run of legs differing in q and s_cap only, with the leg of
    each sample and g at the ends of the intervals, in one compiled pass (see
    :func:`_leg_samples_py`); for runs without a derivative gain (k2 = 0, so no acceleration term).

    Parameters
    ----------
    y : numpy.ndarray
        (m, n_state) canonical states.
    s : numpy.ndarray
        (m,) canonical times of the samples, not decreasing (else ValueError).
    edges : numpy.ndarray
        (n_leg + 1,) leg edges (canonical time), increasing.
    base : numpy.ndarray
        (5,) mu, beta0, k1, k2, x0.
    legs : numpy.ndarray
        (2, n_leg) feedforward factor and cap (over beta0) of each leg.
    consts : tuple
        (scale, conv, b_ref): (3,) l^2 [m^2], 2 l^2 / T [m^2/s], l [m]; 1 / T [1/s]; the reference
        beta of the variation.
    interval_ends : bool
        Also g and dg/dt at the ends of each interval with the parameters of its leg.

    Returns
    -------
    rows : numpy.ndarray
        (7, m) as :func:`circular_samples`.
    offset : numpy.ndarray
        (m, 3) offset from the AEP [m].
    leg_of : numpy.ndarray
        (m,) the leg of each sample.
    ends : numpy.ndarray
        (4, m - 1) g and dg/dt at the left, then the right ends ((0, m - 1) without ``interval_ends``).

    Raises
    ------
    ValueError
        When the sample times decrease somewhere.
    """
    if not _COMPILED_LEGS:
        try:
            from numba import njit

            global _g_of, _one_leg
            _g_of = njit(inline="always")(_g_of_py)
            _one_leg = njit(nogil=True)(_one_leg_py)
            _COMPILED_LEGS.append(njit(cache=True, nogil=True)(_leg_samples_py))
        except ImportError:  # pragma: no cover
            _COMPILED_LEGS.append(_leg_samples_py)
    m = len(y)
    scale, conv, b_ref = consts
    # rows 2-4 (distance, beta, beta_nominal) go to the caller's result; the others, and the
    # interval ends, are scratch kept per thread (fresh pages cost ~0.5 us each: measured
    # ~470 page faults a call for a 50-year daily run before)
    work = _scratch(8 if interval_ends else 4, m)
    keep = np.empty((3, m))
    out = (work[0], work[1], keep[0], keep[1], keep[2], work[2], work[3])
    ends = work[4:8, :max(m - 1, 0)] if interval_ends else work[4:4, :max(m - 1, 0)]
    offset, leg_of = np.empty((m, 3)), np.empty(m, dtype=np.int64)
    c = np.array([scale[0], scale[1], scale[2], conv, b_ref, 1e-12 * max(1.0, float(edges[-1]))], dtype=float)
    if not _COMPILED_LEGS[0](y, s, edges, base, legs, c, leg_of, out, offset, ends):
        raise ValueError("circular_leg_samples: the sample times must not decrease")
    return out, offset, leg_of, ends


_SCRATCH = threading.local()


def _scratch(rows: int, m: int) -> np.ndarray:
    """A (rows, m) float work array of this thread, reused from call to call (its contents are
    overwritten; valid until the next call in the thread)."""
    buf = getattr(_SCRATCH, "buf", None)
    if buf is None or buf.shape[0] < rows or buf.shape[1] < m:
        buf = _SCRATCH.buf = np.empty((max(rows, 8), max(m, 1024)))
    return buf[:rows, :m]
