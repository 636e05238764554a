"""From the samples of a closed-loop run to its distances, lightness numbers and their extrema.

The sample grid (:func:`sample_grid`, leg edges included), the samples of a propagation
(:func:`samples`) and :func:`postprocess`: the distance from the AEP and the lightness number at
the samples, with the maxima and the time mean of the continuous solution from the cubic Hermite
interpolants of :mod:`.hermite` (see :mod:`.closed_loop`).
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

import numpy as np

from ..constants import AU
from . import dynamics as dyn
from . import kernels as kern
from .design import Aep
from .hermite import hermite_max, hermite_sqrt_integral

__all__ = ["sample_grid", "shared_grid", "samples", "postprocess", "postprocess_legs", "scales"]


def sample_grid(s_end: float, step: float, extra: np.ndarray | None = None) -> np.ndarray:
    """Uniform sample grid on [0, s_end] with its end point, merged with the points ``extra``.

    Parameters
    ----------
    s_end : float
        End of the grid (canonical time).
    step : float
        Spacing (canonical time).
    extra : numpy.ndarray, optional
        Points added to the grid (leg edges).

    Returns
    -------
    numpy.ndarray
        The sorted grid.
    """
    n = int(math.floor(s_end / step + 1e-9))
    g = np.empty(n + 2)
    u = g[:n + 1]
    u[:] = np.arange(n + 1.0)
    u *= step                               # = np.arange(n + 1) * step
    k = int(np.searchsorted(u, s_end * (1 - 1e-13), side="left"))   # the points below the end (u increases)
    g[k] = s_end
    g = g[:k + 1]
    if extra is not None and len(extra):
        # np.union1d(g, extra), without its layers of Python (~20 us of a Monte Carlo run): the
        # sorted concatenation, each value once
        g = np.concatenate((g, np.ravel(extra)))
        g.sort()
        keep = np.empty(len(g), dtype=bool)
        keep[0] = True
        np.not_equal(g[1:], g[:-1], out=keep[1:])
        g = g[keep]
    return g


def shared_grid(s_end: float, step: float) -> np.ndarray:
    """:func:`sample_grid` without extra points, read-only and kept (the last 16 of up to 200 000
    points; longer ones are built each time): a scan calls :func:`~esail.equilibria.simulate` again
    and again with the same grid, and the propagation layer copies the points it returns.

    Parameters
    ----------
    s_end : float
        End of the grid (canonical time).
    step : float
        Spacing (canonical time).

    Returns
    -------
    numpy.ndarray
        The grid (read-only).
    """
    if s_end / step > 200_000:
        g = sample_grid(s_end, step)
        g.flags.writeable = False
        return g
    return _kept_grid(s_end, step)


@lru_cache(maxsize=16)
def _kept_grid(s_end: float, step: float) -> np.ndarray:
    g = sample_grid(s_end, step)
    g.flags.writeable = False
    return g


def samples(res: Any) -> tuple[np.ndarray, np.ndarray]:
    """Grid samples plus the final state when the run stopped between samples.

    Parameters
    ----------
    res : PropagationResult
        The propagation layer's result.

    Returns
    -------
    s : numpy.ndarray
        Independent variable at the samples.
    y : numpy.ndarray
        Canonical states at the samples, (m, n_state).
    """
    s, y = np.asarray(res.t, dtype=float), np.asarray(res.y, dtype=float)
    if len(s) == 0 or (res.t_final > s[-1] and np.all(np.isfinite(res.y_final))):
        s = np.append(s, res.t_final)
        y = np.vstack([y, res.y_final[None, :]]) if len(y) else res.y_final[None, :]
    return s, y


@lru_cache(maxsize=8)
def scales(mass_ratio: float) -> Any:
    """:func:`~esail.equilibria.synodic_scales`, cached.

    Parameters
    ----------
    mass_ratio : float
        mu of the Sun-[Earth+Moon] problem [-].

    Returns
    -------
    Scales
        The canonical units.
    """
    return dyn.synodic_scales(mass_ratio)


def _beta_at(problem: tuple[bool, bool, float], s: np.ndarray, y: np.ndarray, p: np.ndarray, conv: np.ndarray,
             need_acc: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(beta, beta_nominal, d beta / d t) at samples (s, y) with parameter rows ``p``; ``conv`` is
    d(independent variable)/dt [1/s] at those samples; ``need_acc``: the derivative gain is used
    somewhere in the run, so d beta / dt needs the acceleration."""
    elliptic, spatial, _ = problem
    nv = y.shape[1] // 2
    iv = 3 if spatial else 2
    b0 = p[:, 1]
    if elliptic:
        rr = dyn.pulsating_distance_factor(s, p[:, 5])
        bnom = b0 * (1 + p[:, 6] * (1 / rr - 1))
        dbnom = b0 * p[:, 6] * (-p[:, 5] * np.sin(s)) / (1 - p[:, 5] ** 2)
        cap = kern.NO_CAP * b0
    else:
        bnom = b0 * p[:, 5]
        dbnom = 0.0
        cap = b0 * p[:, 6]
    bcmd = bnom - p[:, 2] * (y[:, 0] - p[:, 4]) - p[:, 3] * y[:, iv]
    dcmd = dbnom - p[:, 2] * y[:, nv]
    if need_acc:
        acc = kern.evaluate_rhs(elliptic, spatial, s, y, p)
        dcmd = dcmd - p[:, 3] * acc[:, iv]
    beta = np.clip(bcmd, 0.0, cap)
    dbeta = np.where((bcmd > 0) & (bcmd < cap), dcmd, 0.0) * conv
    return beta, bnom, dbeta


def _distance_squared(aep: Aep, problem: tuple[bool, bool, float], s: np.ndarray,
                      y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(D^2 [m^2], d D^2 / dt [m^2/s], offset [m] (m, 3), d(independent variable)/dt [1/s])."""
    elliptic, _, ecc = problem
    sc = scales(aep.mass_ratio)
    nv = y.shape[1] // 2
    pos = y[:, :nv].copy()
    pos[:, 0] -= aep.x0
    vel = y[:, nv:]
    if elliptic:
        r = dyn.pulsating_distance_factor(s, ecc)
        dr = (1 - ecc * ecc) * ecc * np.sin(s) / (1 + ecc * np.cos(s)) ** 2
        conv = (1 + ecc * np.cos(s)) ** 2 / (1 - ecc * ecc) ** 1.5 / sc.time   # df / dt [1/s]
        d2_nd = np.sum(pos * pos, axis=1)
        dot = np.sum(pos * vel, axis=1)
        D2 = (r * r * d2_nd) * AU**2
        dD2 = (2 * r * dr * d2_nd + 2 * r * r * dot) * AU**2 * conv
        offset_nd = pos * r[:, None]
    else:
        conv = np.full(len(s), 1.0 / sc.time)
        D2 = np.einsum("ij,ij->i", pos, pos) * AU**2                           # m^2
        dD2 = np.einsum("ij,ij->i", pos, vel) * (2 * AU**2 / sc.time)          # m^2 / s
        offset_nd = pos
    offset = np.zeros((len(s), 3))
    offset[:, :nv] = offset_nd * AU
    return D2, dD2, offset, conv


def _any_nonzero(col: np.ndarray) -> bool:
    """Whether a column has a non-zero entry (one look for a broadcast column: stride 0)."""
    return bool(col[0] != 0) if col.strides[0] == 0 else bool(np.any(col != 0))


def _circular_pass(aep: Aep, s: np.ndarray, y: np.ndarray, pars_rows: np.ndarray, need_acc: bool) -> tuple:
    """:func:`_distance_squared` and :func:`_beta_at` of the circular problem in one compiled pass
    (:func:`esail.equilibria.kernels.circular_samples`): D^2, dD^2/dt, distance, beta,
    beta_nominal, g = (beta - beta0)^2, dg/dt and the offset."""
    sc = scales(aep.mass_ratio)
    acc = kern.evaluate_rhs(False, y.shape[1] == 6, s, y, pars_rows) if need_acc else np.empty((0, y.shape[1]))
    rows, offset = kern.circular_samples(np.ascontiguousarray(y, dtype=float), pars_rows, acc,
                                         np.array([AU**2, 2 * AU**2 / sc.time, AU]), 1.0 / sc.time, aep.beta0)
    return (*rows, offset)


def _interval_ends(aep: Aep, problem: tuple[bool, bool, float], s: np.ndarray, y: np.ndarray, pars_rows: np.ndarray,
                   interval_pars: np.ndarray, g_gd: tuple[np.ndarray, np.ndarray], need_acc: bool,
                   beta_of: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(beta - beta0)^2 and its derivative at the left and right end of every interval, with the
    parameters of the leg holding the interval: the circular problem's compiled pass at both ends,
    else the samples' values where the leg's parameters are the sample's and ``beta_of`` elsewhere."""
    g, gd = g_gd
    if not problem[0]:
        sc = scales(aep.mass_ratio)
        scale = np.array([AU**2, 2 * AU**2 / sc.time, AU])
        ends = []
        for ys, ss in ((y[:-1], s[:-1]), (y[1:], s[1:])):
            acc = kern.evaluate_rhs(False, problem[1], ss, ys, interval_pars) if need_acc else np.empty((0, y.shape[1]))
            rows, _ = kern.circular_samples(np.ascontiguousarray(ys), interval_pars, acc, scale, 1.0 / sc.time,
                                            aep.beta0)
            ends.append((rows[5], rows[6]))
        return ends[0][0], ends[0][1], ends[1][0], ends[1][1]
    b_ref = aep.beta0
    g_l, gd_l, g_r, gd_r = g[:-1].copy(), gd[:-1].copy(), g[1:].copy(), gd[1:].copy()
    for side, rows, gg, ggd in (("l", pars_rows[:-1], g_l, gd_l), ("r", pars_rows[1:], g_r, gd_r)):
        k = np.nonzero((interval_pars[:, 5] != rows[:, 5]) | (interval_pars[:, 6] != rows[:, 6]))[0]
        if len(k):
            bb, _, db = beta_of(k if side == "l" else k + 1, interval_pars[k])
            gg[k], ggd[k] = (bb - b_ref) ** 2, 2 * (bb - b_ref) * db
    return g_l, gd_l, g_r, gd_r


def postprocess(aep: Aep, problem: tuple[bool, bool, float], s: np.ndarray, y: np.ndarray, pars_rows: np.ndarray,
                t_of: Any, interval_pars: np.ndarray | None = None) -> dict[str, Any]:
    """Distances, beta and their extrema from the samples (see the module docstring).

    Parameters
    ----------
    aep : Aep
        The equilibrium point.
    problem : tuple
        ``(elliptic, spatial, eccentricity)``.
    s : numpy.ndarray
        Independent variable at the samples.
    y : numpy.ndarray
        Canonical states at the samples, (m, n_state).
    pars_rows : numpy.ndarray
        The parameters at each sample, (m, n_par) (for beta at the samples).
    t_of : callable
        Time [s] of the independent variable.
    interval_pars : numpy.ndarray, optional
        The parameters of the leg holding each interval, (m-1, n_par) (default: the samples');
        legs differ only in their feedforward factor and cap (columns 5 and 6).

    Returns
    -------
    dict
        The fields ``t``, ``offset``, ``distance``, ``beta``, ``beta_nominal``, ``max_distance``,
        ``t_max_distance``, ``mean_distance``, ``max_beta_variation`` and ``t_end`` of a
        :class:`ClosedLoopResult`.
    """
    need_acc = _any_nonzero(pars_rows[:, 3]) or (interval_pars is not None and _any_nonzero(interval_pars[:, 3]))
    if not problem[0] and not need_acc and interval_pars is None and pars_rows.strides[0] == 0 and len(s) >= 2:
        # one parameter row for every sample (a constant wind): the run is one leg
        p = pars_rows[0]
        return postprocess_legs(aep, s, y, t_of, p[:5], (np.array([s[0], s[-1]]), p[5:7].reshape(2, 1)), False)[0]
    t = np.asarray(t_of(s), dtype=float)
    t[0] = 0.0
    b_ref = aep.beta0
    if problem[0]:      # elliptic: numpy
        D2, dD2, offset, conv = _distance_squared(aep, problem, s, y)
        distance = np.sqrt(D2)
        beta, bnom, dbeta = _beta_at(problem, s, y, pars_rows, conv, need_acc)
        g, gd = (beta - b_ref) ** 2, 2 * (beta - b_ref) * dbeta
    else:               # circular: one compiled pass
        conv = None
        D2, dD2, distance, beta, bnom, g, gd, offset = _circular_pass(aep, s, y, pars_rows, need_acc)

    def beta_of(idx: Any, p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        c = conv[idx] if conv is not None else 1.0 / scales(aep.mass_ratio).time
        return _beta_at(problem, s[idx], y[idx], p, c, need_acc)

    if len(s) >= 2:
        dmax2, t_dmax = hermite_max(t, D2, dD2)
        if interval_pars is None:
            gmax, _ = hermite_max(t, g, gd)
        else:   # the ends of an interval take the parameters of the leg holding it
            g_l, gd_l, g_r, gd_r = _interval_ends(aep, problem, s, y, pars_rows, interval_pars, (g, gd),
                                                  need_acc, beta_of)
            gmax, _ = hermite_max(t, g_l, gd_l, g_r, gd_l, gd_r)
        mean_d = hermite_sqrt_integral(t, D2, dD2) / (t[-1] - t[0]) if t[-1] > t[0] else float(distance[0])
    else:
        gmax, dmax2, t_dmax, mean_d = float(g[0]), float(D2[0]), 0.0, float(distance[0])
    return dict(t=t, offset=offset, distance=distance, beta=beta, beta_nominal=bnom,
                max_distance=math.sqrt(max(dmax2, 0.0)), t_max_distance=t_dmax, mean_distance=mean_d,
                max_beta_variation=math.sqrt(max(gmax, 0.0)) / b_ref, t_end=float(t[-1]))


def postprocess_legs(aep: Aep, s: np.ndarray, y: np.ndarray, t_of: Any, base: np.ndarray, legs: tuple,
                     interval_ends: bool = True) -> tuple[dict[str, Any], np.ndarray]:
    """:func:`postprocess` of a circular-problem run of legs that differ in q and s_cap only,
    without a derivative gain (k2 = 0), through one compiled pass
    (:func:`esail.equilibria.kernels.circular_leg_samples`): the same numbers as
    :func:`postprocess` with the legs' parameter rows (tested).

    Parameters
    ----------
    aep : Aep
        The equilibrium point.
    s : numpy.ndarray
        (m,) canonical times of the samples, increasing, m >= 2.
    y : numpy.ndarray
        (m, n_state) canonical states at the samples.
    t_of : callable
        Time [s] of the canonical time.
    base : numpy.ndarray
        (5,) the parameter columns every leg shares: mu, beta0, k1, k2 (0), x0.
    legs : tuple
        ``(edges, q_cap)``: (n_leg + 1,) leg edges and (2, n_leg) the feedforward factor and the cap
        (over beta0) of each leg.
    interval_ends : bool
        Take g at the ends of each interval with the parameters of the leg holding it (legs that
        differ); False: the samples' own (one leg).

    Returns
    -------
    post : dict
        The fields of :func:`postprocess`.
    leg_of : numpy.ndarray
        (m,) the leg of each sample (one on an edge: the leg before it).
    """
    edges, q_cap = legs
    sc = scales(aep.mass_ratio)
    t = np.asarray(t_of(s), dtype=float)
    t[0] = 0.0
    rows, offset, leg_of, ends = kern.circular_leg_samples(
        np.ascontiguousarray(y, dtype=float), s, edges, np.asarray(base, dtype=float), q_cap,
        (np.array([AU**2, 2 * AU**2 / sc.time, AU]), 1.0 / sc.time, aep.beta0), interval_ends)
    D2, dD2, distance = rows[0], rows[1], rows[2]    # D2, dD2 and g are scratch: used here only
    dmax2, t_dmax = hermite_max(t, D2, dD2)
    if interval_ends:
        gmax, _ = hermite_max(t, ends[0], ends[1], ends[2], ends[1], ends[3])
    else:
        gmax, _ = hermite_max(t, rows[5], rows[6])
    mean_d = hermite_sqrt_integral(t, D2, dD2) / (t[-1] - t[0]) if t[-1] > t[0] else float(distance[0])
    post = dict(t=t, offset=offset, distance=distance, beta=rows[3], beta_nominal=rows[4],
                max_distance=math.sqrt(max(dmax2, 0.0)), t_max_distance=t_dmax, mean_distance=mean_d,
                max_beta_variation=math.sqrt(max(gmax, 0.0)) / aep.beta0, t_end=float(t[-1]))
    return post, leg_of
