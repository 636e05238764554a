"""The Taylor polynomials of heyoka's steps: recording them, and evaluating them in bulk.

A step of heyoka's integrator (Biscani & Izzo 2021, MNRAS 504, 2614, Sec. 2) is the truncated
Taylor series of the solution about the step's start time; with ``write_tc=True`` the integrator
keeps its coefficients. :class:`TaylorRecorder` is a step callback that stores them,
:class:`TaylorSegment` the piecewise polynomial they make, and :func:`evaluate` evaluates it at
many times in one compiled pass (Horner's rule, a merge walk over the sorted times: no Python
work per sample). The backend uses the pass for dense output and for long output grids, where it
costs ~20-30 ns a sample against ~110 ns for heyoka's ``propagate_grid`` (measured, see
docs/propagation.md).

numba compiles the pass on first use (cached on disk); fewer than :data:`COMPILED_MIN` times, or
no numba, go through a numpy version of the same formulas.
"""

from __future__ import annotations

import math
import threading
from typing import Any

import numpy as np

__all__ = ["TaylorRecorder", "TaylorSegment", "evaluate", "evaluate_into", "COMPILED_MIN"]

COMPILED_MIN = 2048
"""Times from which :func:`evaluate` uses the compiled pass; fewer go through numpy (the same
formulas, equal to rounding), so that a short dense-output evaluation does not import numba."""


class TaylorRecorder:
    """heyoka step callback: keeps each step's Taylor coefficients and end time.

    ``propagate_until(c_output=True)`` costs ~0.8 ms more per call in heyoka 7.13; this callback
    ~1 us a step. It holds the integrator's ``tc`` view, taken once (reading the ``tc``
    property on every step costs as much again), and keeps the coefficients as bytes, joined
    into one array at the end (~30 % cheaper than a copy per step; measured). Pass
    :attr:`step` as heyoka's ``callback``: a closure over the bound methods it calls, ~5 % cheaper
    a step than the object's ``__call__`` (measured: 0.68 against 0.72 ms for 477 steps).

    Parameters
    ----------
    ta : heyoka.taylor_adaptive
        The integrator (``write_tc=True`` in the call the recorder serves).
    """

    __slots__ = ("tcs", "ts", "_tc", "step")

    def __init__(self, ta: Any) -> None:
        self.tcs: list[bytes] = []
        self.ts: list[float] = []
        self._tc = ta.tc
        add_tc, add_t, copy = self.tcs.append, self.ts.append, self._tc.tobytes

        def step(ta: Any) -> bool:
            add_tc(copy())
            add_t(ta.time)
            return True

        self.step = step

    def __call__(self, ta: Any) -> bool:
        """Store the step just taken.

        Parameters
        ----------
        ta : heyoka.taylor_adaptive
            The integrator.

        Returns
        -------
        bool
            True (go on).
        """
        self.tcs.append(self._tc.tobytes())
        self.ts.append(ta.time)
        return True

    def drop_last(self) -> None:
        """Forget the last step (heyoka stopped on a non-finite state in it)."""
        if self.tcs:
            self.tcs.pop()
            self.ts.pop()

    def segment(self, t_start: float, drop_last: bool = False, finite: bool = False) -> "TaylorSegment | None":
        """The recorded steps as one piecewise polynomial, cut before a non-finite step.

        Parameters
        ----------
        t_start : float
            The time the first recorded step started from.
        drop_last : bool
            Leave out the last step (heyoka stopped on a non-finite state in it).
        finite : bool
            The caller knows every step finite: heyoka ended the call with a finite time and state
            and no error, so every step's state, the sum of its coefficients times powers of a
            non-zero step, was finite, and with it every coefficient (an infinite or NaN one
            would have made it infinite or NaN). Skips the check (~13 us for 477 steps).

        Returns
        -------
        TaylorSegment or None
            None when no finite step was recorded.
        """
        n = len(self.tcs) - (1 if drop_last else 0)
        if n <= 0:
            return None
        whole = n == len(self.tcs)
        times = np.empty(n + 1)
        times[0] = t_start
        times[1:] = self.ts if whole else self.ts[:n]
        tcs = np.frombuffer(b"".join(self.tcs if whole else self.tcs[:n])).reshape(n, *self._tc.shape)   # read-only
        if not finite and not (math.isfinite(times.sum()) and math.isfinite(tcs.sum())):
            while n > 0 and not (math.isfinite(times[n]) and np.all(np.isfinite(tcs[n - 1]))):
                n -= 1
            if n <= 0:
                return None
        return TaylorSegment(times[: n + 1], tcs[:n])


class TaylorSegment:
    """Piecewise Taylor polynomials: step i covers [times[i], times[i+1]] and is expanded about
    times[i], ``y(t) = sum_k tcs[i, :, k] (t - times[i])**k``.

    Parameters
    ----------
    times : numpy.ndarray
        ``(n_steps + 1,)`` step boundaries, monotonic (either direction).
    tcs : numpy.ndarray
        ``(n_steps, n_state, order + 1)`` coefficients.
    """

    __slots__ = ("times", "tcs")

    def __init__(self, times: np.ndarray, tcs: np.ndarray) -> None:
        self.times, self.tcs = times, tcs

    def __call__(self, ts: np.ndarray) -> np.ndarray:
        """The states at the times ``ts``.

        Parameters
        ----------
        ts : numpy.ndarray
            ``(m,)`` times within the segment, any order.

        Returns
        -------
        numpy.ndarray
            ``(m, n_state)`` states.
        """
        return evaluate(self.times, self.tcs, np.ascontiguousarray(ts, dtype=float))


def _evaluate_py(times, tcs, ts, out):  # pragma: no cover  (compiled by numba)
    """Horner's rule at each time of ``ts`` in the step holding it (``out`` (m, n_state)); returns
    whether every value is finite.

    A time on a boundary takes the step that starts there (h = 0: the recorded state itself).
    Times sorted in the direction of the steps go step by step: the times of one step share its
    coefficients, and their recurrences are independent, so they run side by side (vectorized);
    unsorted times go one by one (:func:`_evaluate_points_py`). The finiteness is checked on each
    block while it is in the cache (v - v is 0 exactly when v is finite).
    """
    n_steps = tcs.shape[0]
    m = ts.shape[0]
    sgn = 1.0 if times[n_steps] >= times[0] else -1.0
    for j in range(m - 1):
        if sgn * (ts[j + 1] - ts[j]) < 0.0:
            _evaluate_points_py(times, tcs, ts, out, sgn)
            for jj in range(m):
                for q in range(tcs.shape[1]):
                    if out[jj, q] - out[jj, q] != 0.0:
                        return False
            return True
    n_state, n_c = tcs.shape[1], tcs.shape[2]
    h = np.empty(m)
    acc = np.empty(m)
    bad = 0
    j_a = 0
    for i in range(n_steps):
        if j_a >= m:
            break
        j_b = j_a                    # the times of step i: [j_a, j_b)
        if i == n_steps - 1:
            j_b = m
        else:
            while j_b < m and sgn * (ts[j_b] - times[i + 1]) < 0.0:
                j_b += 1
        if j_b == j_a:
            continue
        nb = j_b - j_a
        hb, ab = h[:nb], acc[:nb]            # contiguous slices: the recurrences vectorize
        t_i = times[i]
        for b in range(nb):
            hb[b] = ts[j_a + b] - t_i
        for q in range(n_state):
            if n_c == 16:
                # heyoka's order at tol 1e-12 (15): a recurrence of constant length, which LLVM
                # unrolls; the loop over the times then vectorizes with the value in registers
                # (0.17 against 0.28 ms for 18 263 times; the same operations, bit for bit)
                c = tcs[i, q]
                for b in range(nb):
                    x = hb[b]
                    v = c[15]
                    for k in range(14, -1, -1):
                        v = v * x + c[k]
                    ab[b] = v
            else:
                ab[:] = tcs[i, q, n_c - 1]
                for k in range(n_c - 2, -1, -1):
                    ck = tcs[i, q, k]
                    for b in range(nb):
                        ab[b] = ab[b] * hb[b] + ck
            for b in range(nb):
                out[j_a + b, q] = ab[b]
            for b in range(nb):
                bad |= ab[b] - ab[b] != 0.0
        j_a = j_b
    return bad == 0


def _evaluate_points_py(times, tcs, ts, out, sgn):  # pragma: no cover  (compiled by numba)
    """:func:`_evaluate_py` one time after another, for times in any order: a walk that moves
    forward and restarts by bisection when a time lies behind it."""
    n_steps, n_state, n_c = tcs.shape
    i = 0
    for j in range(ts.shape[0]):
        t = ts[j]
        if i > 0 and sgn * (t - times[i]) < 0.0:
            lo, hi = 0, i
            while lo < hi:
                mid = (lo + hi) // 2
                if sgn * (t - times[mid + 1]) >= 0.0:
                    lo = mid + 1
                else:
                    hi = mid
            i = lo
        while i < n_steps - 1 and sgn * (t - times[i + 1]) >= 0.0:
            i += 1
        h = t - times[i]
        for q in range(n_state):
            v = tcs[i, q, n_c - 1]
            for k in range(n_c - 2, -1, -1):
                v = v * h + tcs[i, q, k]
            out[j, q] = v


def _evaluate_numpy(times: np.ndarray, tcs: np.ndarray, ts: np.ndarray, out: np.ndarray) -> None:
    """The numpy version of :func:`_evaluate_py` (without numba)."""
    n_steps = len(tcs)
    if times[-1] >= times[0]:
        idx = np.searchsorted(times, ts, side="right") - 1
    else:
        idx = len(times) - 1 - np.searchsorted(times[::-1], ts, side="left")
    idx = np.clip(idx, 0, n_steps - 1)
    h = (ts - times[idx])[:, None]
    # one (n_steps, n_state) table per order, gathered by row at each Horner step: the same
    # operations as gathering tcs[idx] whole, without its (m, n_state, order + 1) copy
    by_order = np.ascontiguousarray(np.moveaxis(tcs, 2, 0))
    val = by_order[-1].take(idx, axis=0)
    ck = np.empty_like(val)
    for k in range(tcs.shape[2] - 2, -1, -1):     # in place: no temporaries per order
        np.multiply(val, h, out=val)
        by_order[k].take(idx, axis=0, out=ck)
        np.add(val, ck, out=val)
    out[:] = val
    return bool(np.isfinite(val).all())


_COMPILED: list = []
_COMPILE_LOCK = threading.Lock()


def _kernel():
    """The compiled :func:`_evaluate_py` (numba, compiled once and cached on disk; imported on
    first use so that importing the propagation layer stays light), or the numpy version."""
    if not _COMPILED:
        with _COMPILE_LOCK:     # threads of an ensemble may ask at once
            if not _COMPILED:
                try:
                    from numba import njit
                except ImportError:  # pragma: no cover
                    _COMPILED.append(_evaluate_numpy)
                    return _COMPILED[0]
                # contract: multiply-adds may fuse (FMA), the one liberty taken with IEEE rounding
                jit = njit(cache=True, nogil=True, fastmath={"contract"})
                global _evaluate_points_py   # compiled first: _evaluate_py calls it
                _evaluate_points_py = jit(_evaluate_points_py)
                _COMPILED.append(jit(_evaluate_py))
    return _COMPILED[0]


def evaluate(times: np.ndarray, tcs: np.ndarray, ts: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """The piecewise Taylor polynomial ``(times, tcs)`` at the times ``ts``, in one compiled pass.

    Parameters
    ----------
    times : numpy.ndarray
        ``(n_steps + 1,)`` step boundaries, monotonic.
    tcs : numpy.ndarray
        ``(n_steps, n_state, order + 1)`` Taylor coefficients of each step about its start.
    ts : numpy.ndarray
        ``(m,)`` float times within ``[times[0], times[-1]]`` (fastest when sorted in the direction
        of the steps); from :data:`COMPILED_MIN` of them the compiled pass, else numpy.
    out : numpy.ndarray, optional
        ``(m, n_state)`` float array to write into.

    Returns
    -------
    numpy.ndarray
        ``(m, n_state)`` states (``out`` when given).
    """
    if out is None:
        out = np.empty((len(ts), tcs.shape[1]))
    evaluate_into(times, tcs, ts, out)
    return out


def evaluate_into(times: np.ndarray, tcs: np.ndarray, ts: np.ndarray, out: np.ndarray) -> bool:
    """:func:`evaluate` into ``out``, and whether every value is finite (checked in the same
    pass, ~20 us less for 18 000 samples than a separate ``out.sum()``).

    Parameters
    ----------
    times : numpy.ndarray
        ``(n_steps + 1,)`` step boundaries, monotonic.
    tcs : numpy.ndarray
        ``(n_steps, n_state, order + 1)`` Taylor coefficients of each step about its start.
    ts : numpy.ndarray
        ``(m,)`` float times within ``[times[0], times[-1]]``.
    out : numpy.ndarray
        ``(m, n_state)`` float array to write into.

    Returns
    -------
    bool
        True when every value written is finite.
    """
    if len(ts) >= COMPILED_MIN:
        return bool(_kernel()(times, tcs, ts, out))
    if len(ts):       # a few times: numpy (numba's import alone costs ~0.5 s)
        return _evaluate_numpy(times, tcs, ts, out)
    return True
