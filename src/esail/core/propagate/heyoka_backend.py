"""The ``"heyoka"`` backend: heyoka's adaptive Taylor integrator, compiled from the ``rhs``.

The system and its events are built symbolically (``ops`` = :func:`heyoka_ops`) and compiled
into a ``heyoka.taylor_adaptive`` integrator (Biscani & Izzo 2021, MNRAS 504, 2614, "Revisiting
high-order Taylor methods for astrodynamics and celestial mechanics"), kept in the
compiled-integrator cache. Every event is a heyoka *terminal* event without callback, so the
integrator pickles; the loop here records each stop and, for a non-terminal event, continues.
Dense output is the per-step Taylor coefficients (``write_tc=True`` and a step callback),
evaluated by Horner's rule (:mod:`.taylor`); so is a long output grid (at least
:data:`TAYLOR_GRID_MIN` points in a run), while a short one goes through ``propagate_grid``.
When every event is terminal the legs of a run go through one tight loop (one heyoka call a
leg); anything unusual there falls back to the general loop, which redoes the run. The
single-call fast paths of ``Propagator.advance`` and ``advance_legs`` are in :mod:`.heyoka_fast`.
"""

from __future__ import annotations

import copy
import math
from typing import Any, Sequence

import numpy as np

from ...errors import InputError
from . import cache
from .backend import Backend, Run, Span
from .ops import heyoka_ops, hy
from .results import (
    STATUS_NONFINITE,
    STATUS_SOLVER_FAILED,
    STATUS_STEP_LIMIT,
    STATUS_SUCCESS,
)
from .systems import Event, OdeSystem, as_expr
from .heyoka_fast import TAYLOR_GRID_MIN, FastPaths
from .taylor import TaylorRecorder, TaylorSegment, evaluate

__all__ = ["HeyokaBackend", "TAYLOR_GRID_MIN"]

_DIR = {1: "positive", -1: "negative", 0: "any"}
_HY_OK: tuple = ()
_NF_STATE: Any = None       # heyoka.taylor_outcome.err_nf_state, looked up once
_STEP_LIMIT: Any = None     # heyoka.taylor_outcome.step_limit
_NO_POINTS = np.zeros(0)
_NO_POINTS.flags.writeable = False


def _hy_ok_outcomes(h) -> tuple:
    """heyoka's outcomes of a run that reached its end time (looked up once, with the two
    failure outcomes the loop tells apart)."""
    global _HY_OK, _NF_STATE, _STEP_LIMIT
    _NF_STATE, _STEP_LIMIT = h.taylor_outcome.err_nf_state, h.taylor_outcome.step_limit
    _HY_OK = (h.taylor_outcome.time_limit, h.taylor_outcome.success)
    return _HY_OK


def _event_plan(events: Sequence[Event], exprs: list) -> list[tuple[Any, int, list[int]]]:
    """The heyoka events to compile: ``[(expression, direction, [esail event indices])]``.

    Events with the same expression share heyoka events: heyoka stops at the first of two
    zeros at the same instant and may miss the second on restart (it lies at the very start
    of the next step), so one heyoka event per (expression, direction) reports all of them.
    Same expression, mixed directions: one heyoka event per direction (a crossing is up or
    down, never both), an esail event with direction 0 listening to both.
    """
    groups: dict[str, list[int]] = {}
    for k, e in enumerate(exprs):
        groups.setdefault(str(e), []).append(k)
    plan = []
    for members in groups.values():
        expr = exprs[members[0]]
        dirs = {events[k].direction for k in members}
        if len(dirs) == 1:
            plan.append((expr, dirs.pop(), members))
        else:
            for d in (1, -1):
                plan.append((expr, d, [k for k in members if events[k].direction in (0, d)]))
    return plan


def _compile(system: OdeSystem, sym: list, ev_exprs: list, rtol: float, options: dict):
    """Build the ``taylor_adaptive`` integrator (every event terminal, no callback)."""
    h = hy()
    t_events = [h.t_event(e, direction=getattr(h.event_direction, _DIR[d])) for e, d in ev_exprs]
    try:
        return h.taylor_adaptive(sym, [0.0] * system.n_state, pars=[0.0] * system.n_par, tol=rtol,
                                 t_events=t_events, **options)
    except ValueError as exc:
        if "number of parameter" not in str(exc):
            raise
        # heyoka sizes the parameter array by the highest par[i] the expressions use
        raise InputError(
            f"par_names = {system.par_names}: the last parameter(s) appear in neither the right-hand "
            f"side nor an event of system {system.name!r}; drop them or use them ({exc})"
        ) from None


def _get_integrator(system: OdeSystem, events: Sequence[Event], rtol: float,
                    options: dict) -> tuple[Any, str, list[list[int]]]:
    """A heyoka integrator for (system, events, rtol), from memory, disk or compiled.

    Returns (integrator, source, members): ``members[i]`` lists the esail events that heyoka
    event ``i`` reports.
    """
    h = hy()
    sym = system.symbolic()
    xs = [v for v, _ in sym]
    ps = [h.par[i] for i in range(system.n_par)]
    exprs = [as_expr(ev.fn(h.time, list(xs), ps, heyoka_ops())) for ev in events]
    plan = _event_plan(events, exprs)
    members = [m for _, _, m in plan]
    ev_exprs = [(e, d) for e, d, _ in plan]
    key = cache.cache_key(
        h.__version__, system.name, system.state_names, system.par_names,
        [(str(v), str(e)) for v, e in sym], [(str(e), d) for e, d in ev_exprs],
        float(rtol).hex(), sorted(options.items()))
    ta, source = cache.fetch(key, system.name,
                             lambda: _compile(system, sym, ev_exprs, rtol, options))
    return ta, source, members


def _taylor_grid(run: Run, seg: TaylorSegment, grid: np.ndarray, reached: bool) -> None:
    """Add the points of ``grid`` that the recorded steps ``seg`` cover, evaluated in one
    pass: all of them up to the run's end when it was ``reached``, else those before the time
    it stopped at."""
    t_a, t_b = seg.times[0], seg.times[-1]
    sgn = 1.0 if t_b >= t_a else -1.0
    k = int(np.searchsorted(sgn * grid, sgn * t_b, side="right" if reached else "left"))
    if k:
        evaluate(seg.times, seg.tcs, grid[:k], out=run.grid_rows(k))
        run.commit_grid(grid[:k])


def _joined_grid(t0: float, spans: list[Span]) -> np.ndarray | None:
    """``t0`` and the legs' grids in one array when every leg's grid ends at the leg's end (leg k
    then integrates over one slice of it), else None."""
    for sp in spans:
        g = sp.grid
        if g is None or not len(g) or g[-1] != sp.t_end:
            return None
    return np.concatenate([np.array((t0,))] + [sp.grid for sp in spans])


class HeyokaBackend(FastPaths, Backend):
    """heyoka's adaptive Taylor integrator (compiled; the default backend).

    ``options``: ``compact_mode`` (compiles large systems faster) and ``high_accuracy``
    (compensated summation), passed to ``heyoka.taylor_adaptive``.

    Parameters
    ----------
    system : OdeSystem
        The equations.
    events : sequence of Event
        The events to locate.
    rtol : float
        heyoka's ``tol``: the local error of each step is kept below ``rtol`` times
        ``max(1, ||state||_inf)``.
    max_steps : int
        Step limit of one run, all legs together.
    options : dict
        ``compact_mode`` and ``high_accuracy`` (bool).

    Raises
    ------
    esail.errors.InputError
        If a declared parameter appears in neither the right-hand side nor an event, or the
        right-hand side or an event returns something that is not an expression.
    """

    name = "heyoka"
    dense_rows = True
    threads = True      # propagate_until releases the GIL

    def __init__(self, system: OdeSystem, events: Sequence[Event], *, rtol: float,
                 max_steps: int, options: dict) -> None:
        super().__init__(system, events, rtol=rtol, max_steps=max_steps, options=options)
        self.ta, self.setup_source, self._members = _get_integrator(
            system, self.events, rtol, self.options)
        # advance()'s single-call path (every event terminal): heyoka's outcome code of each of
        # its events -> the names of the esail events that event reports, in order
        self._ev_names = tuple(ev.name for ev in self.events)
        self._fast: dict[int, tuple[str, ...]] | None = None
        self._twin: tuple[Any, dict[int, list[int]]] | None = None    # for event_zero, built on first use
        if all(ev.terminal for ev in self.events):
            if not _HY_OK:
                _hy_ok_outcomes(hy())
            self._fast = {-(i + 1): tuple(self.events[k].name for k in m)
                          for i, m in enumerate(self._members)}
            self._ok = _HY_OK

    def clone(self) -> "HeyokaBackend":
        """A copy with its own deep copy of the integrator, for another thread.

        Returns
        -------
        HeyokaBackend
            The copy.
        """
        other = copy.copy(self)
        other.ta = copy.deepcopy(self.ta)
        other._twin = copy.deepcopy(self._twin)
        return other

    def event_zero(self, y0: np.ndarray, t0: float, pars: np.ndarray, k: int) -> bool:
        """Whether heyoka's own value of event ``k`` at ``(t0, y0)`` (the constant term of the
        event's Taylor polynomial) is exactly 0; parameters and return as :meth:`Backend.event_zero`.

        Asked of a twin integrator (the same system and event expressions, compiled once, every
        event undirected): one step from ``(t0, y0)`` stops at the zero at the step's very start,
        a step of exactly 0, only where that constant term is 0 (a zero 1e-17 later gives a step
        of 1e-17, whatever ``t0``).
        """
        if self._twin is None:
            undirected = [Event(ev.name, ev.fn, terminal=True, direction=0) for ev in self.events]
            ta, _, members = _get_integrator(self.system, undirected, self.rtol, self.options)
            self._twin = (ta, dict(enumerate(members)))
        ta, members = self._twin
        ta.time = t0
        ta.state[:] = y0
        ta.pars[:] = pars
        ta.reset_cooldowns()
        outcome, h = ta.step(max_delta_t=1.0)
        code = int(outcome)
        return h == 0.0 and code < 0 and -code - 1 in members and k in members[-code - 1]

    def integrate(self, run: Run, y0: np.ndarray, t0: float, spans: list[Span],
                  dense: bool) -> tuple[float, np.ndarray]:
        """Integrate one run (see :meth:`Backend.integrate`).

        Parameters
        ----------
        run : Run
            The run's accumulator.
        y0 : numpy.ndarray
            ``(n_state,)`` initial state.
        t0 : float
            Initial time.
        spans : list of Span
            The legs.
        dense : bool
            Whether to record the Taylor coefficients for dense output.

        Returns
        -------
        tuple of (float, numpy.ndarray)
            The final time and state (the last good ones after a degenerate step).
        """
        if not _HY_OK:
            _hy_ok_outcomes(hy())
        ta = self.ta
        ta.time = t0
        ta.state[:] = y0
        if self._members:
            ta.reset_cooldowns()
        grids = [sp.grid for sp in spans if sp.grid is not None and len(sp.grid)] if not dense else []
        n_pts = sum(len(g) for g in grids)
        # the steps' Taylor coefficients are recorded for dense output, and for a long grid
        # (then evaluated at the end in one pass)
        rec = TaylorRecorder(ta) if dense or n_pts >= TAYLOR_GRID_MIN else None
        fast = self._fast is not None
        if not (fast and self._terminal_legs(run, t0, spans, rec)):
            if fast:                # the general loop, from the start (the same steps)
                rec = TaylorRecorder(ta) if rec is not None else None
                ta.time = t0
                ta.state[:] = y0
                if self._members:
                    ta.reset_cooldowns()
            for sp in spans:
                ta.pars[:] = sp.pars
                if not self._span(run, sp, _NO_POINTS if rec is not None or dense else sp.grid, rec):
                    break
        if rec is not None:
            seg = rec.segment(t0, drop_last=False)
            if seg is not None and dense:
                run.segments.append((seg.times[0], seg.times[-1], seg))
            elif seg is not None:
                _taylor_grid(run, seg, grids[0] if len(grids) == 1 else np.concatenate(grids),
                             run.status == STATUS_SUCCESS)
        if not math.isfinite(ta.time):    # a degenerate step: report the last good state
            return run.last_good
        return float(ta.time), ta.state.copy()

    def _terminal_legs(self, run: Run, t0: float, spans: list[Span], rec: TaylorRecorder | None) -> bool:
        """The legs in one tight loop, for the usual outcomes, when every event is terminal: each
        leg one heyoka call (steps recorded by ``rec``, or the leg's grid through
        ``propagate_grid``), until the last edge or a stop at an event. Anything else (a zero in
        the start window, a failure, a non-finite state, an exception) gives False before
        ``run`` is touched: the general loop then redoes the run (heyoka is deterministic: the
        same steps). ~10 us a leg less than the general loop (measured on a 10-year Monte Carlo
        run, ~15 legs)."""
        ta = self.ta
        n, out, done_ts = 0, None, []
        n_pts = sum(len(sp.grid) for sp in spans if sp.grid is not None) if rec is None else 0
        rows = run.grid_rows(n_pts) if n_pts else None    # written here, committed on success
        off = 0
        pars = ta.pars          # the view, taken once (each property read builds a new one)
        full = _joined_grid(t0, spans) if n_pts and len(spans) > 1 else None
        try:
            if full is not None:    # every leg ends on a grid point: each call takes a view of one array
                for sp in spans:
                    pars[:] = sp.pars
                    out = ta.propagate_grid(full[off:off + len(sp.grid) + 1], max_steps=self.max_steps - n)
                    states = out[5]
                    k = len(states) - 1
                    rows[off:off + k] = states[1:]
                    off += k
                    n += out[3]
                    if out[0] not in _HY_OK:
                        break
                if off:
                    done_ts.append(full[1:off + 1])
                spans = ()
            for sp in spans:
                pars[:] = sp.pars
                left = self.max_steps - n
                gr = sp.grid
                if rec is not None:
                    out = ta.propagate_until(sp.t_end, max_steps=left, write_tc=True, callback=rec.step)
                elif gr is not None and len(gr):
                    m = len(gr)
                    g = np.empty(m + 2)
                    g[0] = ta.time
                    g[1:m + 1] = gr
                    g[m + 1] = sp.t_end
                    out = ta.propagate_grid(g[:m + 1] if gr[-1] == sp.t_end else g, max_steps=left)
                    k = min(len(out[5]) - 1, m)
                    rows[off:off + k] = out[5][1:k + 1]
                    off += k
                    done_ts.append(gr[:k])
                else:
                    out = ta.propagate_until(sp.t_end, max_steps=left)
                n += out[3]
                if out[0] not in _HY_OK:
                    break
        except (ValueError, RuntimeError):
            return False
        t_fin = ta.time
        if out is None or not (math.isfinite(t_fin) and math.isfinite(sum(ta.state.tolist()))):
            return False
        if out[0] not in _HY_OK:
            hit = self._fast.get(int(out[0]))
            if hit is None or abs(t_fin - t0) <= run.window:
                return False
            ye = ta.state.copy()
            for k in self._members[-int(out[0]) - 1]:
                run.record_event(k, t_fin, ye)
        if off:
            run.commit_grid(done_ts[0] if len(done_ts) == 1 else np.concatenate(done_ts))
        run.n_steps = int(n)
        return True

    def _span(self, run: Run, sp: Span, pts: np.ndarray | None, rec: TaylorRecorder | None) -> bool:
        """Integrate one leg, its grid ``pts`` through ``propagate_grid`` or the steps recorded
        by ``rec``; False when the run must stop (terminal event or failure)."""
        ta = self.ta
        pts = _NO_POINTS if pts is None else pts
        gi = 0
        while True:
            left = self.max_steps - run.n_steps
            if left <= 0:
                return run.fail(STATUS_STEP_LIMIT, f"step limit max_steps = {self.max_steps} "
                                f"reached at t = {float(ta.time)!r}")
            t_cur = float(ta.time)
            state = ta.state
            run.last_good = (t_cur, state.copy())
            while gi < len(pts) and pts[gi] == t_cur:      # grid point at an event stop
                run.add_grid(pts[gi:gi + 1], ta.state[None, :])
                gi += 1
            try:
                out, gi = self._call(run, sp, pts, gi, rec, left)
            except (ValueError, RuntimeError) as exc:   # e.g. a NaN time left by a bad step
                return run.fail(STATUS_SOLVER_FAILED, f"heyoka failed after t = "
                                f"{t_cur!r}: {exc}")
            if rec is not None and out[0] == _NF_STATE:
                rec.drop_last()
            done = self._outcome(run, out, t_cur)
            if done is not None:
                return done

    def _call(self, run: Run, sp: Span, pts: np.ndarray, gi: int, rec: TaylorRecorder | None,
              left: int) -> tuple[tuple, int]:
        """One heyoka call up to the leg's end, the next event or ``left`` steps: with the
        steps' Taylor coefficients recorded by ``rec``, through ``propagate_grid`` (the grid
        ``pts`` from ``gi``), or plain. Returns heyoka's outcome tuple and the next grid index."""
        ta = self.ta
        if rec is not None:
            return ta.propagate_until(sp.t_end, max_steps=left, write_tc=True, callback=rec.step), gi
        if gi < len(pts):
            rest = pts[gi:]
            g = np.concatenate(([float(ta.time)], rest, [sp.t_end] if rest[-1] != sp.t_end else []))
            out = ta.propagate_grid(g, max_steps=left)
            rows = np.asarray(out[5])[1:]
            k = min(len(rows), len(rest))
            run.add_grid(rest[:k], rows[:k])
            return out, gi + k
        return ta.propagate_until(sp.t_end, max_steps=left), gi

    def _outcome(self, run: Run, out: tuple, t_cur: float) -> bool | None:
        """Handle one call's outcome: True leg done, False stop, None continue (an event)."""
        ta = self.ta
        outcome, n_steps = out[0], out[3]
        run.n_steps += int(n_steps)
        if not (math.isfinite(ta.time) and np.isfinite(ta.state).all()) \
                and outcome != _NF_STATE:
            return run.fail(STATUS_NONFINITE, f"non-finite time or state in a step after "
                            f"t = {t_cur!r} (a Taylor recurrence degenerated: see "
                            "Ops.powi)")
        if outcome in _HY_OK:
            return True
        code = int(outcome)
        if -len(self._members) <= code <= -1:
            te, ye = float(ta.time), ta.state.copy()
            hits = [run.record_event(k, te, ye) for k in self._members[-code - 1]]
            return False if any(hits) else None
        if outcome == _NF_STATE:
            where = (f"near t = {float(ta.time)!r}" if math.isfinite(ta.time)
                     else f"in a step after t = {t_cur!r}")
            return run.fail(STATUS_NONFINITE, f"non-finite state detected {where} (the "
                            "solution blew up or hit a singularity, or a Taylor recurrence "
                            "degenerated: see Ops.powi)")
        if outcome == _STEP_LIMIT:
            stalled = " (no progress: zero step sizes)" if ta.time == t_cur else ""
            return run.fail(STATUS_STEP_LIMIT, f"step limit max_steps = {self.max_steps} "
                            f"reached at t = {float(ta.time)!r}{stalled}")
        return run.fail(STATUS_SOLVER_FAILED, f"heyoka stopped with outcome {outcome!r} "
                        f"at t = {float(ta.time)!r}")
