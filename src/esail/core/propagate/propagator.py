"""The public front of the propagation layer: :class:`Propagator`.

It checks the input, splits a run into legs, hands the integration to a backend (see
:class:`~esail.core.propagate.backend.Backend`) and assembles the :class:`PropagationResult`.
"""

from __future__ import annotations

import os
import threading
from collections import OrderedDict
import time as _time
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Sequence

import numpy as np

from ...errors import InputError, check_finite, check_range
from .backend import Backend, Run, Span, get_backend, lead_in_edges
from .results import STATUS_SUCCESS, DenseOutput, PropagationResult
from .systems import Event, OdeSystem

__all__ = ["Propagator", "shared_propagator"]


def _check_grid(t_eval: Any, t_a: float, t_b: float) -> np.ndarray | None:
    if t_eval is None:
        return None
    g = np.atleast_1d(np.array(check_finite("t_eval", t_eval), dtype=float))   # a private copy
    if g.ndim != 1:
        raise InputError(f"t_eval has shape {g.shape}: must be 1-D")
    lo, hi = min(t_a, t_b), max(t_a, t_b)
    check_range("t_eval", g, lo, hi)
    sgn = 1.0 if t_b >= t_a else -1.0
    if len(g) > 1 and not np.all(sgn * np.diff(g) > 0):
        way = "increasing" if sgn > 0 else "decreasing"
        raise InputError(
            f"t_eval = {g.tolist()[:3]}...: must be strictly {way} (the integration "
            f"direction from {float(t_a)!r} to {t_b!r})"
        )
    return g


def _leg_edges(t_edges: Any) -> np.ndarray:
    edges = np.atleast_1d(np.asarray(check_finite("t_edges", t_edges), dtype=float))
    if edges.ndim != 1 or len(edges) < 2:
        raise InputError(f"t_edges has shape {edges.shape}: must be 1-D with >= 2 times")
    sgn = 1.0 if edges[-1] >= edges[0] else -1.0
    if not np.all(sgn * np.diff(edges) > 0):
        raise InputError(f"t_edges = {edges.tolist()[:4]}...: must be strictly monotonic")
    return edges


class Propagator:
    """Integrate an :class:`OdeSystem` with events, grid or dense output, legs and ensembles.

    The backend's integrator is built (or fetched from the cache) here; ``setup_source`` says
    from where ("compiled", "memory", "disk"; "none" for scipy) and ``setup_time`` [s] how
    long it took. One Propagator is not safe to share between threads: use
    :meth:`ensemble` or one Propagator per thread.

    Parameters
    ----------
    system : OdeSystem
        The equations.
    rtol : float, optional
        Error tolerance per step, in (0, 1e-3]; default 1e-12 (see the package docstring).
    events : sequence of Event, optional
        The events to locate (names unique).
    backend : str, optional
        ``"heyoka"`` (Taylor, compiled; default), ``"scipy"`` (DOP853, numpy RHS) or the name
        of a registered backend (:func:`~esail.core.propagate.register_backend`).
    max_steps : int, optional
        Step limit of one run (all legs together); exceeding it gives ``status`` -2
        (:attr:`PropagationStatus.STEP_LIMIT`). Default 10 000 000.
    compact_mode : bool, optional
        heyoka option: compact mode compiles large systems faster. Default False.
    high_accuracy : bool, optional
        heyoka option: compensated summation. Default False.

    Raises
    ------
    esail.errors.InputError
        If ``system`` is not an OdeSystem, ``rtol`` is outside (0, 1e-3], ``backend`` is
        unknown, an event is not an Event or two share a name, ``max_steps < 1``, or the
        backend cannot build the system (e.g. an unused trailing parameter for heyoka).
    """

    def __init__(self, system: OdeSystem, *, rtol: float = 1e-12,
                 events: Sequence[Event] = (), backend: str = "heyoka",
                 max_steps: int = 10_000_000, compact_mode: bool = False,
                 high_accuracy: bool = False) -> None:
        if not isinstance(system, OdeSystem):
            raise InputError(f"system = {system!r}: must be an OdeSystem")
        self.system = system
        self.rtol = check_range("rtol", rtol, 0.0, 1e-3, lo_open=True)
        cls = get_backend(backend)
        self.backend = backend
        self.events = tuple(events)
        for ev in self.events:
            if not isinstance(ev, Event):
                raise InputError(f"events contains {ev!r}: must be Event objects")
        names = [ev.name for ev in self.events]
        if len(set(names)) != len(names):
            raise InputError(f"events have names {names}: names must be unique")
        if isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)) \
                or max_steps < 1:
            raise InputError(f"max_steps = {max_steps!r}: must be an integer >= 1")
        self.max_steps = int(max_steps)
        self.options = {"compact_mode": bool(compact_mode), "high_accuracy": bool(high_accuracy)}
        t_start = _time.perf_counter()
        self._integrator: Backend = cls(system, self.events, rtol=self.rtol,
                                        max_steps=self.max_steps, options=self.options)
        self.setup_source = self._integrator.setup_source
        self.setup_time = _time.perf_counter() - t_start

    @property
    def _ta(self):
        """The heyoka integrator of the heyoka backend (None for others), for benchmarks."""
        return getattr(self._integrator, "ta", None)

    # ---- input checks -------------------------------------------------------------------

    def _check_y0(self, y0: Any, name: str = "y0") -> np.ndarray:
        y = np.asarray(check_finite(name, y0), dtype=float)
        if y.shape != (self.system.n_state,):
            raise InputError(
                f"{name} has shape {y.shape}: must be ({self.system.n_state},) for the states "
                f"{self.system.state_names}"
            )
        return y

    def _check_pars(self, pars: Any, name: str = "pars") -> np.ndarray:
        p = np.asarray(check_finite(name, pars), dtype=float)
        if p.ndim == 0:
            p = p.reshape(1)
        if p.shape != (self.system.n_par,):
            raise InputError(
                f"{name} has shape {np.shape(pars)}: must be ({self.system.n_par},) for the "
                f"parameters {self.system.par_names}"
            )
        return p

    def _check_leg_pars(self, pars_per_leg: Any, n_legs: int) -> np.ndarray:
        pl = np.asarray(pars_per_leg, dtype=float)
        if self.system.n_par == 0 and pl.size == 0:
            pl = np.zeros((n_legs, 0))
        pl = np.asarray(check_finite("pars_per_leg", pl), dtype=float)
        if pl.shape != (n_legs, self.system.n_par):
            raise InputError(
                f"pars_per_leg has shape {pl.shape}: must be ({n_legs}, {self.system.n_par}) "
                f"(one row per leg, columns {self.system.par_names})"
            )
        return pl

    # ---- public API ---------------------------------------------------------------------

    def propagate(self, y0: Any, t0: float, t1: float, pars: Any = (), t_eval: Any = None,
                  dense: bool = False) -> PropagationResult:
        """Integrate from ``(t0, y0)`` to ``t1`` (``t1 < t0`` integrates backward).

        ``t1 == t0`` returns the initial state (success, no steps).

        Parameters
        ----------
        y0 : array_like
            ``(n_state,)`` initial state, in the system's units.
        t0 : float
            Initial time, in the system's time unit.
        t1 : float
            Final time.
        pars : array_like, optional
            ``(n_par,)`` parameters (empty for a system without parameters).
        t_eval : array_like, optional
            Output times within [t0, t1], strictly monotonic in the direction of integration;
            None (default): only the initial and final states.
        dense : bool, optional
            Also return a continuous output (default False).

        Returns
        -------
        PropagationResult
            The run; a failure of the integration is a result with ``success=False``.

        Raises
        ------
        esail.errors.InputError
            If an input is not finite or has the wrong shape, or ``t_eval`` is outside
            [t0, t1] or not strictly monotonic.
        """
        y0 = self._check_y0(y0)
        t0 = check_finite("t0", t0)
        t1 = check_finite("t1", t1)
        p = self._check_pars(pars)
        grid = _check_grid(t_eval, t0, t1)
        return self._run(self._integrator, y0, t0, [Span(t1, grid, p)], grid, bool(dense))

    def advance(self, y0: np.ndarray, t0: float, t1: float, pars: np.ndarray,
                t_eval: np.ndarray | None = None, dense: bool = False) -> PropagationResult:
        """:meth:`propagate` without the input checks.

        For inner loops (a shooting residual integrates one arc per call) and analyses whose
        inputs are float arrays of the right shapes by construction (a sample grid they built).
        Same integration, events, statuses and result; a non-finite ``y0`` comes back as a
        failure result. With ``dense`` the result is :meth:`propagate`'s with ``dense=True`` (the
        grid from the dense output); for a long grid (at least ``TAYLOR_GRID_MIN`` points after
        ``t0``) that is also the result without it, and the heyoka backend's single call gives the
        steps it recorded for the grid as the dense output, at no extra cost.

        Parameters
        ----------
        y0 : numpy.ndarray
            ``(n_state,)`` float initial state.
        t0, t1 : float
            Initial and final time.
        pars : numpy.ndarray
            ``(n_par,)`` float parameters.
        t_eval : numpy.ndarray, optional
            Float output times within ``[t0, t1]``, strictly monotonic in the direction of
            integration (not checked; not modified).
        dense : bool, optional
            Also return a continuous output (default False).

        Returns
        -------
        PropagationResult
            The run, as :meth:`propagate` gives it.
        """
        t0, t1 = float(t0), float(t1)
        if t1 != t0:
            if t_eval is None:
                res = None if dense else self._integrator.advance(y0, t0, t1, pars)
            elif dense:
                res = self._integrator.advance_grid(y0, t0, t1, pars, t_eval, dense=True)
            else:
                res = self._integrator.advance_grid(y0, t0, t1, pars, t_eval)
            if res is not None:
                return res
        return self._run(self._integrator, y0, t0, [Span(t1, t_eval, pars)], t_eval, bool(dense))

    def event_zero(self, y0: np.ndarray, t0: float, pars: np.ndarray, event: int = 0) -> bool:
        """Whether an event's function is exactly 0 at ``(t0, y0)`` as the backend itself
        evaluates it: for heyoka the constant term of the event's Taylor polynomial, which can
        differ in the last bit from the same expression evaluated with numpy (measured: on
        ~1500 arc starts of the 3-D transfer kernels, a third of heyoka's zeros were not numpy
        zeros and as many numpy zeros were not heyoka's).

        A run from a state where a directed event is exactly 0 to heyoka misses that event's
        zeros in the first step (:func:`~esail.core.propagate.lead_in_edges`; then run it with
        :meth:`advance_from_surface`). Costs one step of a twin integrator (compiled on first use).

        Parameters
        ----------
        y0 : numpy.ndarray
            ``(n_state,)`` float state (not checked).
        t0 : float
            Time.
        pars : numpy.ndarray
            ``(n_par,)`` float parameters (not checked).
        event : int, optional
            The event's index in ``events`` (default 0).

        Returns
        -------
        bool
            True where the backend's value is exactly 0.0.
        """
        return self._integrator.event_zero(y0, t0, pars, event)

    def advance_from_surface(self, y0: np.ndarray, t0: float, t1: float, pars: np.ndarray,
                             dense: bool = False) -> PropagationResult:
        """:meth:`advance` (parameters and result as there; ``pars`` for both legs) of a run whose
        initial state lies exactly on a directed event's surface: the start window is a leg of its
        own (:func:`~esail.core.propagate.lead_in_edges`; heyoka misses every zero of the first step
        of a directed event that starts at exactly 0).
        """
        edges = lead_in_edges(t0, t1, self.rtol)
        if edges is None:
            return self.propagate(y0, t0, t1, pars, dense=True) if dense else self.advance(y0, t0, t1, pars)
        legs = np.stack((pars, pars))
        return self.propagate_legs(y0, edges, legs, dense=True) if dense else self.advance_legs(y0, edges, legs)

    def advance_legs(self, y0: np.ndarray, t_edges: np.ndarray, pars_per_leg: np.ndarray,
                     t_eval: np.ndarray | None = None) -> PropagationResult:
        """:meth:`propagate_legs` without the input checks and the dense output.

        For analyses whose legs and grid are float arrays of the right shapes by construction
        (a Monte Carlo run's legs and samples). Same integration, events, statuses and result.

        Parameters
        ----------
        y0 : numpy.ndarray
            ``(n_state,)`` float initial state at ``t_edges[0]``.
        t_edges : numpy.ndarray
            ``(n_legs + 1,)`` float times, strictly monotonic (not checked).
        pars_per_leg : numpy.ndarray
            ``(n_legs, n_par)`` float parameters, one row per leg.
        t_eval : numpy.ndarray, optional
            Float output times within the edges, strictly monotonic in the direction of
            integration (not checked; not modified).

        Returns
        -------
        PropagationResult
            The run, as :meth:`propagate_legs` gives it.
        """
        res = self._integrator.advance_legs(y0, t_edges, pars_per_leg, t_eval)
        return res if res is not None else self._legs(y0, t_edges, pars_per_leg, t_eval)

    def propagate_legs(self, y0: Any, t_edges: Any, pars_per_leg: Any, t_eval: Any = None,
                       dense: bool = False) -> PropagationResult:
        """Integrate across legs ``[t_edges[k], t_edges[k+1]]`` with parameters ``pars_per_leg[k]``.

        Piecewise-constant parameters (e.g. daily solar-wind pressure): the same compiled
        integrator is used for every leg (parameters are runtime values: nothing is
        recompiled). Events keep their state across edges (no event is reported twice at an
        edge).

        Parameters
        ----------
        y0 : array_like
            ``(n_state,)`` initial state at ``t_edges[0]``.
        t_edges : array_like
            ``(n_legs + 1,)`` strictly monotonic times.
        pars_per_leg : array_like
            ``(n_legs, n_par)`` parameters, one row per leg.
        t_eval : array_like, optional
            Output times within the edges, strictly monotonic in the direction of integration.
        dense : bool, optional
            Also return a continuous output covering all legs (default False).

        Returns
        -------
        PropagationResult
            One concatenated run.

        Raises
        ------
        esail.errors.InputError
            If an input is not finite or has the wrong shape, the edges are not strictly
            monotonic, or ``t_eval`` is outside them or not strictly monotonic.
        """
        y0 = self._check_y0(y0)
        edges = _leg_edges(t_edges)
        pl = self._check_leg_pars(pars_per_leg, len(edges) - 1)
        grid = _check_grid(t_eval, edges[0], edges[-1])
        return self._legs(y0, edges, pl, grid, bool(dense))

    def _legs(self, y0: np.ndarray, edges: np.ndarray, pl: np.ndarray, grid: np.ndarray | None,
              dense: bool = False) -> PropagationResult:
        """The legs of checked (or trusted) inputs as spans, and the run."""
        n_legs = len(edges) - 1
        ends = edges.tolist()
        if grid is None:
            spans = [Span(ends[k + 1], None, pl[k]) for k in range(n_legs)]
        else:
            # leg k takes the grid points in (edge_k, edge_k+1] (the first leg also edge_0 itself);
            # the grid is monotonic in the direction of integration, so split it by bisection
            sgn = 1.0 if ends[-1] >= ends[0] else -1.0
            key, cuts = (grid, edges) if sgn > 0 else (-grid, -edges)
            bounds = np.searchsorted(key, cuts, side="right").tolist()
            bounds[0] = int(np.searchsorted(key, cuts[0], side="left"))
            spans = [Span(ends[k + 1], grid[bounds[k]:bounds[k + 1]], pl[k]) for k in range(n_legs)]
        return self._run(self._integrator, y0, ends[0], spans, grid, dense)

    def ensemble(self, y0s: Any, t0: float, t1: float, pars: Any = (), t_eval: Any = None,
                 dense: bool = False, max_workers: int | None = None) -> list[PropagationResult]:
        """Many runs from ``y0s`` with ``pars`` per member or one row for all.

        A backend whose copies may run in threads (heyoka: it releases the GIL while
        integrating) runs in a thread pool, one copy of the compiled integrator per worker
        thread, the same loop as :meth:`propagate` for every member, so the results equal
        individual runs (the scheme of heyoka's ``ensemble_propagate_*``, thread algorithm,
        with esail's event semantics). Others (scipy: the numpy RHS holds the GIL) run a
        serial loop.

        Parameters
        ----------
        y0s : array_like
            ``(n, n_state)`` initial states.
        t0, t1 : float
            Initial and final time, the same for every member.
        pars : array_like, optional
            ``(n, n_par)`` parameters, or one ``(n_par,)`` row for all.
        t_eval : array_like, optional
            Output times, as in :meth:`propagate`.
        dense : bool, optional
            Also return continuous outputs (default False).
        max_workers : int, optional
            Threads at most (default: the number of CPUs).

        Returns
        -------
        list of PropagationResult
            ``n`` results, in order.

        Raises
        ------
        esail.errors.InputError
            If an input is not finite or has the wrong shape, or ``max_workers < 1``.
        """
        y0s = np.asarray(check_finite("y0s", y0s), dtype=float)
        if y0s.ndim != 2 or y0s.shape[1] != self.system.n_state:
            raise InputError(f"y0s has shape {y0s.shape}: must be (n, {self.system.n_state})")
        n = y0s.shape[0]
        pa = np.asarray(pars, dtype=float)
        if pa.ndim <= 1:
            pa = np.tile(self._check_pars(pa), (n, 1))
        pa = np.asarray(check_finite("pars", pa), dtype=float) if pa.size else pa
        if pa.shape != (n, self.system.n_par):
            raise InputError(f"pars has shape {pa.shape}: must be ({n}, {self.system.n_par}) "
                             f"or ({self.system.n_par},)")
        t0 = check_finite("t0", t0)
        t1 = check_finite("t1", t1)
        grid = _check_grid(t_eval, t0, t1)
        dense = bool(dense)
        if max_workers is not None and (not isinstance(max_workers, int) or max_workers < 1):
            raise InputError(f"max_workers = {max_workers!r}: must be an integer >= 1 or None")
        if n == 0:
            return []

        def member(integrator, i):
            return self._run(integrator, y0s[i], t0, [Span(t1, grid, pa[i])], grid, dense)

        return self._map(member, n, max_workers)

    def _map(self, member, n: int, max_workers: int | None) -> list[PropagationResult]:
        """``member(integrator, i)`` for i < n, in a thread pool when the backend allows it."""
        if not self._integrator.threads:
            return [member(self._integrator, i) for i in range(n)]
        workers = min(max_workers or os.cpu_count() or 1, n)
        if workers == 1:
            return [member(self._integrator, i) for i in range(n)]
        local = threading.local()

        def job(i):
            integrator = getattr(local, "integrator", None)
            if integrator is None:
                integrator = local.integrator = self._integrator.clone()
            return member(integrator, i)

        with ThreadPoolExecutor(max_workers=workers) as pool:
            return list(pool.map(job, range(n)))

    # ---- engine -------------------------------------------------------------------------

    def _run(self, integrator: Backend, y0: np.ndarray, t0: float, spans: list[Span],
             grid: np.ndarray | None, dense: bool) -> PropagationResult:
        """One run: the trivial cases here, the integration by ``integrator``, then the result."""
        run = Run(self.events, self.system.n_state, t0, self.rtol, 0 if grid is None else len(grid))
        t_last = spans[-1].t_end
        if t_last == t0:
            run.message = "t1 == t0: nothing to integrate"
            if grid is not None and len(grid):
                run.add_grid(grid, np.tile(y0, (len(grid), 1)))
            const = (lambda ts, _y=y0.copy(): np.tile(_y, (len(ts), 1)))
            dense_out = DenseOutput([(t0, t0, const)], self.system.n_state) if dense else None
            return self._result(run, t0, (t0, y0.copy()), grid, dense_out, y0)
        # a grid point at t0 is the initial state
        for sp in spans[:1]:
            if sp.grid is not None and len(sp.grid) and sp.grid[0] == t0:
                run.add_grid(sp.grid[:1], y0[None, :])
                sp.grid = sp.grid[1:]
        t_fin, y_fin = integrator.integrate(run, y0, t0, spans, dense)
        dense_out = None
        if dense:
            dense_out = DenseOutput(run.segments, self.system.n_state, integrator.dense_rows)
            if grid is not None and len(grid) and len(run.segments):
                rest = grid[run.n_grid():]     # after the t0 point, if any
                lo, hi = dense_out.t_min, dense_out.t_max
                rest = rest[(rest >= lo) & (rest <= hi)]
                if run.status != STATUS_SUCCESS:   # stop at the final time reached
                    sgn = 1.0 if t_last > t0 else -1.0
                    rest = rest[sgn * rest <= sgn * t_fin]
                if len(rest):
                    run.add_grid(rest, dense_out(rest))
        if not run.message:
            run.message = f"reached t1 = {float(t_fin)!r}"
        return self._result(run, t0, (t_fin, y_fin), grid, dense_out, y0)

    def _result(self, run: Run, t0: float, final: tuple, grid: np.ndarray | None,
                dense_out: DenseOutput | None, y0: np.ndarray) -> PropagationResult:
        t_fin, y_fin = final
        n = self.system.n_state
        if grid is None:
            t = np.array([t0, t_fin])
            y = np.empty((2, n))
            y[0], y[1] = y0, y_fin
        else:
            t, y = run.grid()
        t_events, y_events = {}, {}
        for k, v in run.ev_t.items():
            t_events[k] = np.array(v, dtype=float)
            yv = run.ev_y[k]
            y_events[k] = np.array(yv, dtype=float) if yv else np.zeros((0, n))
        return PropagationResult(
            success=run.status >= 0, status=run.status, message=run.message, t=t, y=y,
            t_final=float(t_fin), y_final=np.array(y_fin, dtype=float),
            terminal_event=run.terminal, t_events=t_events, y_events=y_events,
            dense=dense_out, n_steps=int(run.n_steps), backend=self.backend,
        )


_SHARED = threading.local()
_SHARED_MAX = 32


def shared_propagator(system: OdeSystem, *, rtol: float = 1e-12, events: Sequence[Event] = (),
                      backend: str = "heyoka", max_steps: int = 10_000_000) -> Propagator:
    """A :class:`Propagator` kept per thread and reused by the calls that ask for the same one.

    Building a Propagator costs ~2-3 ms even from the compiled-code cache (the symbolic system,
    the cache key, a copy of the integrator), more than a short run; an analysis that builds one
    per call gets it here instead. The key is the system and the events themselves (frozen
    dataclasses: their functions compare by identity, so write them at module level), the
    tolerance, the backend and the step limit; the last 32 are kept per thread.

    Parameters
    ----------
    system : OdeSystem
        The equations.
    rtol : float, optional
        Error tolerance per step (see :class:`Propagator`).
    events : sequence of Event, optional
        The events.
    backend : str, optional
        The backend's name.
    max_steps : int, optional
        Step limit of one run.

    Returns
    -------
    Propagator
        The propagator (the same object on the next call with equal arguments, in this thread).

    Raises
    ------
    esail.errors.InputError
        As :class:`Propagator`.
    """
    cache = getattr(_SHARED, "cache", None)
    if cache is None:
        cache = _SHARED.cache = OrderedDict()
    key = (system, tuple(events), float(rtol), backend, max_steps)
    prop = cache.get(key)
    if prop is None:
        prop = cache[key] = Propagator(system, rtol=rtol, events=events, backend=backend, max_steps=max_steps)
        while len(cache) > _SHARED_MAX:
            cache.popitem(last=False)
    else:
        cache.move_to_end(key)
    return prop
