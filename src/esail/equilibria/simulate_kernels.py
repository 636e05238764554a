"""Compiled passes of a constant-wind closed-loop run (:func:`esail.equilibria.simulate`).

* :func:`one_leg_run` -- the samples' distance and lightness number, the times, both Hermite maxima
  and the square-root integral of a one-leg run in one compiled call (the passes of
  :mod:`.kernels` and :mod:`.hermite`, operation for operation).
* :func:`postprocess_one_leg` -- ``sampling.postprocess_legs`` of such a run through that call.
* :func:`lost_reach` -- how far a run's steps can reach from the AEP: the proof that the ``lost``
  event could not have fired on a run integrated without it.
"""

from __future__ import annotations

import math
import threading
import warnings
from functools import lru_cache
from typing import Any

import numpy as np

from ..constants import AU
from . import kernels as kern
from .hermite import _GL_B, _GL_W
from .sampling import scales

__all__ = ["one_leg_run", "postprocess_one_leg", "lost_reach"]

_g_of = kern._g_of_py
_GL = np.vstack((_GL_B, _GL_W))     # the quadrature's basis (rows 0-3) and weights (row 4)


def _one_leg_run_py(y, s, t_unit, base, q_cap, consts, keep, work, offset, gl):  # pragma: no cover  (numba)
    """:func:`_one_leg_py`, the two Hermite maxima and the square-root integral of D^2 of a one-leg
    run in one call: ``keep`` (4, m) rows t = s T (``t[0]`` = 0), distance, beta, beta_nominal;
    ``work`` (4, m) D^2, dD^2/dt, g, dg/dt; ``gl`` (5, n_nodes) the quadrature's basis (rows 0-3)
    and weights (row 4); returns (max D^2, its time, max g, integral of D), the operations of
    ``postprocess_legs`` (each pass the same compiled function)."""
    m = s.shape[0]
    t = keep[0]
    for j in range(m):
        t[j] = s[j] * t_unit
    t[0] = 0.0
    d2, dd2, g, gd = work[0], work[1], work[2], work[3]
    _one_leg_rows(y, base, q_cap[0], q_cap[1], consts, (d2, dd2, keep[1], keep[2], keep[3], g, gd), offset)
    dmax2, t_dmax = _hmax(t, d2[:-1], d2[1:], dd2[:-1], dd2[1:])
    gmax, _ = _hmax(t, g[:-1], g[1:], gd[:-1], gd[1:])
    return dmax2, t_dmax, gmax, _hsqrt(t, d2, dd2, gl[:4], gl[4])


def _one_leg_rows_py(y, base, q, cap, consts, out, offset):  # pragma: no cover  (compiled by numba)
    """:func:`_one_leg_py` without the leg of each sample (all 0): the same operations, in loops
    of one kind each (the square roots and the clips then vectorize)."""
    m, n = y.shape
    nv = n // 2
    b0, k1, k2, x0 = base[1], base[2], base[3], base[4]
    scale, conv, b_ref = consts[:3], consts[3], consts[4]
    d2s, dd2s, dist, beta, bnom, g, gd = out
    sc0, sc1 = scale[0], scale[1]
    for j in range(m):
        dx = y[j, 0] - x0
        dy = y[j, 1]
        s2 = dx * dx + dy * dy
        sd = dx * y[j, nv] + dy * y[j, nv + 1]
        if nv == 3:
            dz = y[j, 2]
            s2 += dz * dz
            sd += dz * y[j, nv + 2]
        d2s[j] = s2 * sc0
        dd2s[j] = sd * sc1
    for j in range(m):
        dist[j] = math.sqrt(d2s[j])
    for j in range(m):
        beta[j], bnom[j], g[j], gd[j] = _g_of(y[j, 0] - x0, y[j, nv], b0, q, cap, k1, k2, conv, b_ref)
    for j in range(m):
        offset[j, 0] = (y[j, 0] - x0) * scale[2]
        offset[j, 1] = y[j, 1] * scale[2]
        offset[j, 2] = (y[j, 2] if nv == 3 else 0.0) * scale[2]


_one_leg_rows = _one_leg_rows_py
_hmax = _hsqrt = None
_COMPILED_RUN: list = []


def one_leg_run(y: np.ndarray, s: np.ndarray, t_unit: float, base: np.ndarray, q_cap: np.ndarray,
                consts: np.ndarray) -> tuple:
    """The samples' pass of :func:`~esail.equilibria.kernels.circular_leg_samples` for a one-leg
    run (a constant wind without a derivative gain) with the times, both Hermite maxima and the
    square-root integral, in one compiled call: the numbers of ``sampling.postprocess_legs`` with
    one leg, operation for operation (tested bit for bit).

    Parameters
    ----------
    y : numpy.ndarray
        (m, n_state) canonical states, m >= 2.
    s : numpy.ndarray
        (m,) canonical times of the samples.
    t_unit : float
        The time unit T [s] (t = s T).
    base : numpy.ndarray
        (5,) mu, beta0, k1, k2 (0), x0.
    q_cap : numpy.ndarray
        (2,) the feedforward factor and the cap (over beta0).
    consts : numpy.ndarray
        (5,) l^2 [m^2], 2 l^2 / T [m^2/s], l [m], 1 / T [1/s] and the reference beta of the
        variation (:func:`one_leg_consts`).

    Returns
    -------
    keep : numpy.ndarray
        (4, m) times [s] (``t[0]`` = 0), distance [m], beta and beta_nominal.
    offset : numpy.ndarray
        (m, 3) offset from the AEP [m].
    work : numpy.ndarray
        (4, m) D^2 [m^2], dD^2/dt [m^2/s], g and dg/dt: this thread's scratch, valid until its
        next call.
    maxima : tuple of float
        (max D^2 [m^2], its time [s], max g) of the cubic Hermite interpolants, and the integral
        of sqrt(D^2) over [t[0], t[-1]] [m s] (:func:`~esail.equilibria.hermite.hermite_sqrt_integral`).
    """
    if not _COMPILED_RUN:
        _compile_one_leg_run(y, s, base, q_cap, consts)
    m = len(y)
    keep, offset = np.empty((4, m)), np.empty((m, 3))
    work = _scratch(4 * m).reshape(4, m)
    maxima = _COMPILED_RUN[0](y, s, float(t_unit), base, q_cap, consts, keep, work, offset, _GL)
    return keep, offset, work, maxima


@lru_cache(maxsize=16)
def one_leg_consts(mass_ratio: float, beta0: float) -> tuple[float, np.ndarray]:
    """The time unit T [s] and the constants of :func:`one_leg_run` for a problem (kept, read-only).

    Parameters
    ----------
    mass_ratio : float
        mu of the Sun-[Earth+Moon] problem [-].
    beta0 : float
        The reference lightness number of the variation [-].

    Returns
    -------
    t_unit : float
        T [s].
    consts : numpy.ndarray
        (5,) l^2 [m^2], 2 l^2 / T [m^2/s], l [m], 1 / T [1/s], beta0.
    """
    sc = scales(mass_ratio)
    c = np.array([AU**2, 2 * AU**2 / sc.time, AU, 1.0 / sc.time, beta0])
    c.flags.writeable = False
    return sc.time, c


_SCRATCH = threading.local()


def _scratch(size: int) -> np.ndarray:
    """A flat float work array of this thread, reused from call to call (a reshaped prefix is
    C-contiguous; contents overwritten; valid until the next call in the thread)."""
    buf = getattr(_SCRATCH, "buf", None)
    if buf is None or len(buf) < size:
        buf = _SCRATCH.buf = np.empty(max(size, 8192))
    return buf[:size]


def _compile_one_leg_run(y: np.ndarray, s: np.ndarray, base: np.ndarray, q_cap: np.ndarray, consts: np.ndarray) -> None:
    """Compile :func:`_one_leg_run_py` (numba, cached on disk) with the compiled passes it calls:
    the Hermite maximum and square-root integral of :mod:`.hermite` (the same compiled functions,
    so the same operations) and the leg pass's ``_g_of``."""
    from .hermite import _kernels as hermite_kernels

    global _one_leg_rows, _hmax, _hsqrt, _g_of
    try:
        from numba import njit
    except ImportError:  # pragma: no cover
        _hmax, _hsqrt = hermite_kernels()
        _COMPILED_RUN.append(_one_leg_run_py)
        return
    kern.circular_leg_samples(y[:2], s[:2], s[:2], base, q_cap.reshape(2, 1), (consts[:3], consts[3], consts[4]),
                              False)   # compiles _g_of
    _g_of = kern._g_of
    _hmax, _hsqrt = hermite_kernels()
    _one_leg_rows = njit(nogil=True)(_one_leg_rows_py)
    run = njit(cache=True, nogil=True)(_one_leg_run_py)
    if not _agrees(run):
        # numba's disk cache is invalidated by this file's changes only, so a cached copy may hold
        # older versions of the passes it calls from hermite.py and kernels.py: compile afresh
        # (~1.4 s) for this process
        warnings.warn("esail.equilibria.simulate_kernels: the cached one-leg pass disagrees with the passes it "
                      "calls (a stale numba cache); compiled afresh", RuntimeWarning, stacklevel=2)
        run = njit(nogil=True)(_one_leg_run_py)
    _COMPILED_RUN.append(run)


def _agrees(run: Any) -> bool:
    """Whether the compiled :func:`_one_leg_run_py` gives, bit for bit, the numbers of the passes
    it stands for called one by one (``kernels.circular_leg_samples`` with one leg and the Hermite
    maximum and integral, each compiled and cached from its own file), on a small random run."""
    from .hermite import hermite_max, hermite_sqrt_integral

    rng = np.random.default_rng(0)
    m = 300
    y = rng.normal(scale=3e-3, size=(m, 4))
    y[:, 0] += 0.98
    s = np.cumsum(rng.uniform(0.01, 0.03, m))
    s[0] = 0.0
    t_unit, base, q_cap = 5.0e6, np.array([3e-6, 0.05, 5.0, 0.0, 0.98]), np.array([0.97, 1.01])
    consts = np.array([2.2e22, 8.0e15, 1.5e11, 2.0e-7, 0.05])
    keep, work, offset = np.empty((4, m)), np.empty((4, m)), np.empty((m, 3))
    got = run(y, s, t_unit, base, q_cap, consts, keep, work, offset, _GL)
    rows, off, _, _ = kern.circular_leg_samples(y, s, s[[0, -1]], base, q_cap.reshape(2, 1),
                                                (consts[:3], consts[3], consts[4]), False)
    t = s * t_unit
    t[0] = 0.0
    ref = (*hermite_max(t, rows[0], rows[1]), hermite_max(t, rows[5], rows[6])[0],
           hermite_sqrt_integral(t, rows[0], rows[1]))
    same_rows = all(np.array_equal(a, b) for a, b in
                    zip((keep[0], keep[1], keep[2], keep[3], work[0], work[1], work[2], work[3], offset),
                        (t, rows[2], rows[3], rows[4], rows[0], rows[1], rows[5], rows[6], off)))
    return tuple(got) == ref and same_rows


def postprocess_one_leg(aep: Any, s: np.ndarray, y: np.ndarray, pars: np.ndarray) -> dict[str, Any]:
    """``sampling.postprocess_legs`` of a circular run of one leg without a derivative gain (a
    constant wind), with ``t_of`` = s T: the samples' pass, the times, both maxima and the
    square-root integral in one compiled call (:func:`one_leg_run`); the same numbers, bit for bit
    (tested).

    Parameters
    ----------
    aep : Aep
        The equilibrium point.
    s : numpy.ndarray
        (m,) canonical times of the samples, increasing, m >= 2.
    y : numpy.ndarray
        (m, n_state) canonical states at the samples.
    pars : numpy.ndarray
        The run's parameter row (:data:`~esail.equilibria.kernels.CIRCULAR_PARS`; k2 = 0).

    Returns
    -------
    dict
        The fields of ``sampling.postprocess``.
    """
    t_unit, consts = one_leg_consts(aep.mass_ratio, aep.beta0)
    keep, offset, _, (dmax2, t_dmax, gmax, d_int) = one_leg_run(
        np.ascontiguousarray(y, dtype=float), s, t_unit, pars[:5], pars[5:7], consts)
    t, distance = keep[0], keep[1]
    mean_d = d_int / (t[-1] - t[0]) if t[-1] > t[0] else float(distance[0])
    return dict(t=t, offset=offset, distance=distance, beta=keep[2], beta_nominal=keep[3],
                max_distance=math.sqrt(max(dmax2, 0.0)), t_max_distance=t_dmax, mean_distance=mean_d,
                max_beta_variation=math.sqrt(max(gmax, 0.0)) / aep.beta0, t_end=float(t[-1]))


# --- how far the steps of a run can reach from the AEP (the ``lost`` event without the event) -------
def _lost_reach_py(times, tcs, x0, n_pos):  # pragma: no cover  (compiled by numba)
    """The largest ``sum_q (sum_k |a_qk| H^k)^2`` over the steps (see :func:`lost_reach`); inf
    when on some step a bound of the event series' top two coefficients exceeds the largest
    state coefficient of that order."""
    n_steps, n_state, n_c = tcs.shape
    worst = 0.0
    for i in range(n_steps):
        big_h = abs(times[i + 1] - times[i]) * (1.0 + 1e-9)
        tot = 0.0
        for q in range(n_pos):
            a = abs(tcs[i, q, n_c - 1])
            for k in range(n_c - 2, 0, -1):
                a = a * big_h + abs(tcs[i, q, k])
            a = a * big_h + abs(tcs[i, q, 0] - (x0 if q == 0 else 0.0))
            tot += a * a
        if tot != tot:              # NaN: nothing is proved
            return tot
        worst = max(worst, tot)
        for k in range(n_c - 2, n_c):
            conv = 0.0
            for q in range(n_pos):
                for j in range(k + 1):
                    aj = abs(tcs[i, q, j] - (x0 if q == 0 and j == 0 else 0.0))
                    ak = abs(tcs[i, q, k - j] - (x0 if q == 0 and k == j else 0.0))
                    conv += aj * ak
            top = 0.0
            for q in range(n_state):
                top = max(top, abs(tcs[i, q, k]))
            if not conv <= top:
                return math.inf
    return worst


_COMPILED_REACH: list = []


def lost_reach(times: np.ndarray, tcs: np.ndarray, x0: float, n_pos: int) -> float:
    """An upper bound of the squared distance from the AEP that heyoka's ``lost`` event
    polynomial can reach on any step of a run (circular problem, canonical units).

    On step i (length h, expanded about its start) heyoka's event polynomial is the Taylor
    series of g = (x - x0)^2 + y^2 [+ z^2] - r_lost2 truncated at the integrator's order n
    (written as r_e^2 + 2 c xe + c^2 - r_lost2 in :func:`~esail.equilibria.kernels.constant_wind_lost`:
    the same truncated series, the convolution being bilinear):
    g_k = sum_{j <= k} (a_j a_{k-j} + b_j b_{k-j} [+ ...]) for k >= 1, with a_j, b_j the
    coefficients of x - x0 and y (Biscani & Izzo 2021, Sec. 4: events are the roots of the
    series of g on the step). For 0 <= tau <= h each truncated convolution is bounded by the
    full product of the absolute series, so g(tau) + r_lost2 <= A(h)^2 + B(h)^2 [+ C(h)^2],
    A(h) = |a_0| + sum_k |a_k| h^k. The step length is enlarged by 1e-9 relative (the step's
    recorded end is a rounded time); the sums of non-negative terms carry a relative rounding
    error below 1e-13, which the caller's margin covers.

    Also checked on every step, for the orders n - 1 and n: the same convolution bound of the
    event series' coefficient is at most the largest state coefficient of that order; otherwise
    the result is infinite (nothing proved; see :func:`~esail.equilibria.closed_loop._circular_run`
    for why it matters).

    Parameters
    ----------
    times : numpy.ndarray
        ``(n_steps + 1,)`` step boundaries (canonical time).
    tcs : numpy.ndarray
        ``(n_steps, n_state, order + 1)`` the steps' Taylor coefficients.
    x0 : float
        The AEP's x (canonical).
    n_pos : int
        2 (planar) or 3 (spatial): the position states, first in the state.

    Returns
    -------
    float
        The bound (canonical length squared); NaN or infinite when a coefficient is, or when the
        top-order check fails.
    """
    if not _COMPILED_REACH:
        try:
            from numba import njit

            _COMPILED_REACH.append(njit(cache=True, nogil=True)(_lost_reach_py))
        except ImportError:  # pragma: no cover
            _COMPILED_REACH.append(_lost_reach_py)
    return float(_COMPILED_REACH[0](times, tcs, float(x0), int(n_pos)))
