"""The single-call fast paths of the ``"heyoka"`` backend, for the usual outcomes.

:class:`FastPaths` (a base of :class:`~esail.core.propagate.heyoka_backend.HeyokaBackend`) gives
``Propagator.advance`` (without and with a grid) and ``Propagator.advance_legs`` one heyoka call
(or one tight loop over the legs) and a result filled directly, when every event is terminal and
the run reaches its end or stops at an event outside the start window. Anything else (a zero in
that window, a failure, a non-finite state, an exception) gives None: the general loop of the
backend then redoes the run from the same inputs (heyoka is deterministic: the same steps). The
calls are those the general loop makes for the same inputs, so the results equal its own field
for field (tested, ``tests/core/test_trusted_paths.py``).
"""

from __future__ import annotations

import math

import numpy as np

from .results import STATUS_SUCCESS, STATUS_TERMINAL_EVENT, DenseOutput, PropagationResult
from .taylor import TaylorRecorder, evaluate_into

__all__ = ["FastPaths", "TAYLOR_GRID_MIN"]

TAYLOR_GRID_MIN = 2048
"""Grid points of a run from which the grid is evaluated from the recorded Taylor polynomials
instead of ``propagate_grid``: the step callback costs ~1 us a step, ``propagate_grid`` ~0.1 us
a point more than the compiled evaluation, so the polynomials win above ~10 points a step
(measured, docs/propagation.md). The choice depends on the input only (same input, same path)."""

_NEW_RESULT = object.__new__


class FastPaths:
    """The fast paths; the backend sets ``ta`` (the integrator), ``_fast`` (heyoka's outcome code
    of each event -> the names of the esail events it reports; None unless every event is
    terminal), ``_ok`` (heyoka's outcomes of a run that reached its end), ``_ev_names``,
    ``max_steps`` and ``rtol``."""

    def advance(self, y0: np.ndarray, t0: float, t1: float,
                pars: np.ndarray) -> PropagationResult | None:
        """One ``propagate_until`` call and a directly assembled result, for the usual outcomes.

        Taken when every event is terminal: t1 reached, or a stop at an event (the first stop
        ends the run unless its zero lies in the start window). Anything else (a zero in that
        window, a failure, a non-finite state, an exception) gives None: the general loop then
        redoes the run from the same inputs with its full handling (heyoka is deterministic:
        the same steps). The result equals the general loop's field for field; the layer's
        cost per call drops from ~12 us to ~3 us (a shooting residual makes one call per arc).

        Parameters
        ----------
        y0 : numpy.ndarray
            ``(n_state,)`` initial state.
        t0, t1 : float
            Initial and final time (different).
        pars : numpy.ndarray
            ``(n_par,)`` parameters.

        Returns
        -------
        PropagationResult or None
            The result, or None for the general loop.
        """
        if self._fast is None:
            return None
        ta = self._start(y0, t0, pars)
        try:
            out = ta.propagate_until(t1, self.max_steps)     # (t, max_steps)
        except (ValueError, RuntimeError):
            return None
        stop = self._fast_stop(out, t0)
        if stop is None:
            return None
        return self._fast_result(y0, t0, stop, int(out[3]))

    def advance_grid(self, y0: np.ndarray, t0: float, t1: float, pars: np.ndarray,
                     grid: np.ndarray, dense: bool = False) -> PropagationResult | None:
        """:meth:`advance` with an output grid: one heyoka call (``propagate_grid``, or the steps
        recorded for a long grid and evaluated in one pass) and a directly assembled result.

        The same rules as :meth:`advance`: every event terminal, the usual outcomes, else None and
        the general loop redoes the run. The grid path (``propagate_grid`` or the recorded steps)
        is the general loop's for the same grid, so the result equals it field for field.

        Parameters
        ----------
        y0 : numpy.ndarray
            ``(n_state,)`` initial state.
        t0, t1 : float
            Initial and final time (different).
        pars : numpy.ndarray
            ``(n_par,)`` parameters.
        grid : numpy.ndarray
            ``(m,)`` output times within ``[t0, t1]``, strictly monotonic from ``t0`` to ``t1``.
        dense : bool
            Also the dense output: the recorded steps of a long grid (None for a short one).

        Returns
        -------
        PropagationResult or None
            The result, or None for the general loop.
        """
        at_t0 = int(len(grid) > 0 and grid[0] == t0)
        rest = grid[1:] if at_t0 else grid      # the points the integration gives (t0's is y0)
        long = len(rest) >= TAYLOR_GRID_MIN
        if self._fast is None or not len(rest) or (dense and not long):
            return None
        ta = self._start(y0, t0, pars)
        try:
            if long:
                rec = TaylorRecorder(ta)
                out = ta.propagate_until(t1, max_steps=self.max_steps, write_tc=True, callback=rec.step)
            elif at_t0 and rest[-1] == t1:   # the grid from t0 to t1 itself
                out = ta.propagate_grid(grid, max_steps=self.max_steps)
            else:
                m = len(rest)
                g = np.empty(m + 2)
                g[0] = t0
                g[1:m + 1] = rest
                g[m + 1] = t1
                out = ta.propagate_grid(g[:m + 1] if rest[-1] == t1 else g, max_steps=self.max_steps)
        except (ValueError, RuntimeError):
            return None
        stop = self._fast_stop(out, t0)
        if stop is None:
            return None
        if long:
            seg = rec.segment(t0, drop_last=False, finite=True)     # _fast_stop: a finite end, no error
            if seg is None:
                return None
            sgn = 1.0 if t1 >= t0 else -1.0
            t_b = seg.times[-1]
            k = int(np.searchsorted(rest if sgn > 0 else -rest, sgn * t_b,
                                    side="right" if stop[0] == STATUS_SUCCESS else "left"))
            ys = np.empty((k + at_t0, len(y0)))
            if k and not evaluate_into(seg.times, seg.tcs, rest[:k], ys[at_t0:]):
                return None                  # a non-finite grid state: the general loop cuts there
        else:
            states = out[5]
            k = min(len(states) - 1, len(rest))
            ys = states[:k + 1] if at_t0 else states[1:k + 1]
            if not math.isfinite(ys.sum()):      # a non-finite grid state: the general loop cuts there
                return None
        if at_t0:
            ys[0] = y0
        res = self._fast_result(y0, t0, stop, int(out[3]), (np.array(grid[:k + at_t0]), ys))
        if dense:
            res.__dict__["dense"] = DenseOutput.single(t0, seg.times[-1], seg, len(y0))
        return res

    def advance_legs(self, y0: np.ndarray, edges: np.ndarray, pars_per_leg: np.ndarray,
                     grid: np.ndarray | None) -> PropagationResult | None:
        """:meth:`Propagator.advance_legs` for legs whose grid holds every edge (a forward run of
        at least two legs, a grid shorter than :data:`TAYLOR_GRID_MIN` after ``t0``): the tight
        leg loop over slices of the grid itself and a directly assembled result.

        The general loop takes the same calls for these legs (:meth:`_terminal_legs` over the
        joined grid, which is this grid), so the result equals it field for field; anything else
        gives None and the general loop.

        Parameters
        ----------
        y0 : numpy.ndarray
            ``(n_state,)`` initial state at ``edges[0]``.
        edges : numpy.ndarray
            ``(n_legs + 1,)`` increasing leg edges.
        pars_per_leg : numpy.ndarray
            ``(n_legs, n_par)`` parameters.
        grid : numpy.ndarray or None
            Increasing output times from ``edges[0]``.

        Returns
        -------
        PropagationResult or None
            The result, or None for the general loop.
        """
        if self._fast is None or grid is None or len(edges) < 3 or not edges[-1] > edges[0] \
                or grid[0] != edges[0] or len(grid) - 1 >= TAYLOR_GRID_MIN:
            return None
        at = np.searchsorted(grid, edges)
        if at[-1] >= len(grid) or not (grid[at] == edges).all():
            return None                     # an edge off the grid
        ta = self._start(y0, float(edges[0]), pars_per_leg[0])
        pars = ta.pars
        ys = np.empty((len(grid), len(y0)))
        ys[0] = y0
        off, n, bounds = 0, 0, at.tolist()
        try:
            for k in range(len(bounds) - 1):
                pars[:] = pars_per_leg[k]
                out = ta.propagate_grid(grid[bounds[k]:bounds[k + 1] + 1], max_steps=self.max_steps - n)
                states = out[5]
                m = len(states) - 1
                ys[off + 1:off + 1 + m] = states[1:]
                off += m
                n += out[3]
                if out[0] not in self._ok:
                    break
        except (ValueError, RuntimeError):
            return None
        stop = self._fast_stop(out, float(edges[0]))
        if stop is None or not math.isfinite(ys[:off + 1].sum()):
            return None
        return self._fast_result(y0, float(edges[0]), stop, int(n), (np.array(grid[:off + 1]), ys[:off + 1]))

    def _start(self, y0: np.ndarray, t0: float, pars: np.ndarray):
        """The integrator set to ``(t0, y0)`` with ``pars``, its cooldowns reset."""
        ta = self.ta
        ta.time = t0
        ta.state[:] = y0
        ta.pars[:] = pars
        if self._fast:
            ta.reset_cooldowns()
        return ta

    def _fast_stop(self, out: tuple, t0: float) -> tuple | None:
        """``(status, message, terminal, hit, t_fin, y_fin)`` of one heyoka call of the fast paths
        (t1 reached, or a stop at an event outside the start window), or None for the general loop."""
        ta = self.ta
        t_fin = ta.time
        y_fin = ta.state.copy()
        # finite sum => all finite (a NaN or inf propagates); a sum that overflows takes the
        # general loop
        if not (math.isfinite(t_fin) and math.isfinite(sum(y_fin.tolist()))):
            return None
        outcome = out[0]
        if outcome in self._ok:
            return STATUS_SUCCESS, f"reached t1 = {t_fin!r}", None, (), t_fin, y_fin
        hit = self._fast.get(int(outcome))
        if hit is None or abs(t_fin - t0) <= 10.0 * self.rtol * max(1.0, abs(t0)):
            return None
        return STATUS_TERMINAL_EVENT, f"terminal event '{hit[0]}' at t = {t_fin!r}", hit[0], hit, t_fin, y_fin

    def _fast_result(self, y0: np.ndarray, t0: float, stop: tuple, n_steps: int,
                     grid: tuple | None = None) -> PropagationResult:
        """The result of :meth:`advance` (``grid``: the times and states of :meth:`advance_grid`),
        its fields filled directly."""
        status, message, terminal, hit, t_fin, y_fin = stop
        n = len(y_fin)
        t_events: dict[str, np.ndarray] = {}
        y_events: dict[str, np.ndarray] = {}
        for name in self._ev_names:     # every event, in order; those of the stop hold it
            if name in hit:
                t_events[name] = np.array((t_fin,))
                y_events[name] = y_fin.reshape(1, n).copy()
            else:
                t_events[name] = np.empty(0)
                y_events[name] = np.empty((0, n))
        t, y = grid if grid is not None else (np.array((t0, t_fin)), np.array((y0, y_fin), dtype=float))
        # the frozen dataclass's __init__ (object.__setattr__ per field) costs ~1.5 us: fill the
        # instance's fields directly, in field order
        res = _NEW_RESULT(PropagationResult)
        res.__dict__.update(
            success=True, status=status, message=message, t=t, y=y,
            t_final=t_fin, y_final=y_fin, terminal_event=terminal,
            t_events=t_events, y_events=y_events, dense=None, n_steps=n_steps,
            backend="heyoka",
        )
        return res
