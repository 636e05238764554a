"""The backend protocol: what an integrator must provide to run behind :class:`Propagator`.

:class:`Backend` is the one contract (its docstring is the checklist for adding a backend),
:class:`Run` what one run accumulates (grid points, event zeros, dense-output pieces, status) and
the event rules every backend shares, :class:`Span` one leg of a run. The registry maps the
``backend=`` names to backend classes; the built-in ``"heyoka"`` and ``"scipy"`` are imported
only when first used.
"""

from __future__ import annotations

import abc
import importlib
import math
from typing import Any, Callable, ClassVar, Sequence

import numpy as np

from ...errors import InputError, check_choice
from .ops import NUMPY_OPS
from .results import STATUS_SUCCESS, STATUS_TERMINAL_EVENT, PropagationResult, PropagationStatus
from .systems import Event, OdeSystem

__all__ = [
    "Backend",
    "Run",
    "Span",
    "start_window",
    "lead_in_edges",
    "BACKENDS",
    "backend_names",
    "get_backend",
    "register_backend",
    "unregister_backend",
]

BACKENDS = ("heyoka", "scipy")
"""The built-in backends, in the order the cross-checks loop over them."""

_REGISTRY: dict[str, str | type] = {
    "heyoka": "esail.core.propagate.heyoka_backend:HeyokaBackend",
    "scipy": "esail.core.propagate.scipy_backend:ScipyBackend",
}


class Span:
    """One leg to integrate.

    Parameters
    ----------
    t_end : float
        The leg's end time (its start is where the previous leg ended).
    grid : numpy.ndarray or None
        Output times in ``(start, t_end]``, in the direction of integration; None: no grid.
    pars : numpy.ndarray
        ``(n_par,)`` parameters of the leg.
    """

    __slots__ = ("t_end", "grid", "pars")

    def __init__(self, t_end: float, grid: np.ndarray | None, pars: np.ndarray) -> None:
        self.t_end, self.grid, self.pars = t_end, grid, pars


def start_window(t0: float, rtol: float) -> float:
    """The start window of a run from ``t0``: zeros of an event within it of ``t0`` (or of the
    event's previous zero) are not reported (:class:`Run`).

    Parameters
    ----------
    t0 : float
        The run's start time.
    rtol : float
        The propagator's tolerance.

    Returns
    -------
    float
        ``10 rtol max(1, |t0|)``.
    """
    return 10.0 * rtol * max(1.0, abs(t0))


def lead_in_edges(t0: float, t1: float, rtol: float) -> np.ndarray | None:
    """The leg edges ``[t0, t0 +- w, t1]`` (w the :func:`start_window`) of a run whose initial
    state lies exactly on the surface of a directed event (the event function exactly 0 there,
    as at the state of the zero the previous arc stopped at).

    heyoka (7.13.2, measured on a two-state example: tests/core/test_heyoka_zero_start.py) misses
    every zero inside the first step when a directed event is exactly 0 at the step's start. A
    caller that starts an arc on a surface integrates the start window as a leg of its own
    (``advance_legs`` / ``propagate_legs`` with the same parameters on both legs): no zero in the
    window is reported anyway, and the second leg starts off the surface.

    Parameters
    ----------
    t0, t1 : float
        The run's start and end times.
    rtol : float
        The propagator's tolerance.

    Returns
    -------
    numpy.ndarray or None
        ``(3,)`` edges, or None when the run is no longer than the window (nothing to split).
    """
    w = start_window(t0, rtol)
    if abs(t1 - t0) <= w:
        return None
    return np.array((t0, t0 + math.copysign(w, t1 - t0), t1))


class Run:
    """What one run accumulates across event stops and legs, and the event rules.

    A backend adds grid points (:meth:`add_grid`), dense-output pieces (``segments``), steps
    (``n_steps``) and event zeros (:meth:`record_event`), and ends the run on a failure with
    :meth:`fail`.

    Parameters
    ----------
    events : sequence of Event
        The propagator's events, in order (index ``k`` in :meth:`record_event`).
    n_state : int
        The number of states.
    t0 : float
        The start time of the run.
    rtol : float
        The tolerance; zeros within ``10 rtol max(1, |t0|)`` of ``t0`` or of the previous zero
        of the same event are not reported (the start lies on the surface).
    n_grid : int, optional
        The number of grid points asked for (the grid's arrays are allocated once).
    """

    def __init__(self, events: Sequence[Event], n_state: int, t0: float, rtol: float,
                 n_grid: int = 0) -> None:
        self.events = events
        self.n_state = n_state
        # the grid points, written in place into arrays sized for the whole grid
        self._gt = np.empty(n_grid)
        self._gy = np.empty((n_grid, n_state))
        self._ng = 0
        self.ev_t: dict[str, list[float]] = {ev.name: [] for ev in events}
        self.ev_y: dict[str, list[np.ndarray]] = {ev.name: [] for ev in events}
        self.segments: list[tuple[float, float, Callable]] = []
        self.n_steps = 0
        self.status = STATUS_SUCCESS
        self.message = ""
        self.terminal: str | None = None
        self.last_good: tuple[float, np.ndarray] | None = None
        self.window = start_window(t0, rtol)
        self.last = [t0] * len(events)     # last reported time of each event

    def add_grid(self, ts: np.ndarray, ys: np.ndarray) -> None:
        """Append grid points, cut before the first non-finite state.

        Parameters
        ----------
        ts : numpy.ndarray
            ``(m,)`` times.
        ys : numpy.ndarray
            ``(m, n_state)`` states (copied).
        """
        ys = np.asarray(ys, dtype=float).reshape(-1, self.n_state)
        self.grid_rows(len(ys))[:] = ys
        self.commit_grid(ts)

    def grid_rows(self, m: int) -> np.ndarray:
        """The next ``m`` rows of the grid's state array, for a backend to write states into
        directly; :meth:`commit_grid` then adds them.

        Parameters
        ----------
        m : int
            The number of points.

        Returns
        -------
        numpy.ndarray
            ``(m, n_state)`` writable view.
        """
        need = self._ng + m
        if need > len(self._gy):                 # more than the grid announced: grow
            size = max(need, 2 * len(self._gy))
            self._gt = np.concatenate((self._gt[:self._ng], np.empty(size - self._ng)))
            self._gy = np.concatenate((self._gy[:self._ng], np.empty((size - self._ng, self.n_state))))
        return self._gy[self._ng:need]

    def commit_grid(self, ts: np.ndarray) -> None:
        """Add the grid points at the times ``ts`` whose states were written into
        :meth:`grid_rows` (``len(ts)`` of them), cut before the first non-finite state.

        Parameters
        ----------
        ts : numpy.ndarray
            ``(m,)`` times.
        """
        m = len(ts)
        ys = self._gy[self._ng:self._ng + m]
        if math.isfinite(ys.sum()):     # a finite sum: every state finite (the common case)
            n = m
        else:
            ok = np.isfinite(ys).all(axis=1)
            n = m if ok.all() else int(np.argmin(ok))   # cut at the first non-finite row
        self._gt[self._ng:self._ng + n] = ts[:n]
        self._ng += n

    def grid(self) -> tuple[np.ndarray, np.ndarray]:
        """The grid points recorded, as views (no copy).

        Returns
        -------
        t : numpy.ndarray
            ``(k,)`` times.
        y : numpy.ndarray
            ``(k, n_state)`` states.
        """
        return self._gt[:self._ng], self._gy[:self._ng]

    def n_grid(self) -> int:
        """The number of grid points recorded so far.

        Returns
        -------
        int
            The count.
        """
        return self._ng

    def fail(self, status: PropagationStatus, message: str) -> bool:
        """End the run as a failure.

        Parameters
        ----------
        status : PropagationStatus
            A negative status.
        message : str
            What happened, with the time.

        Returns
        -------
        bool
            False (so that ``return run.fail(...)`` stops a backend's loop).
        """
        self.status, self.message = status, message
        return False

    def record_event(self, k: int, te: float, ye: np.ndarray) -> bool | None:
        """Record a zero of event ``k``.

        Parameters
        ----------
        k : int
            The index of the event in ``events``.
        te : float
            The time of the zero.
        ye : numpy.ndarray
            ``(n_state,)`` state there.

        Returns
        -------
        bool or None
            None if the zero is suppressed (the start rule), else whether the event is
            terminal (the backend then stops; the first terminal event sets the status).
        """
        if abs(te - self.last[k]) <= self.window:
            return None
        self.last[k] = te
        ev = self.events[k]
        self.ev_t[ev.name].append(float(te))
        self.ev_y[ev.name].append(np.array(ye, dtype=float))
        if ev.terminal and self.terminal is None:
            self.status, self.terminal = STATUS_TERMINAL_EVENT, ev.name
            self.message = f"terminal event '{ev.name}' at t = {float(te)!r}"
        return ev.terminal


class Backend(abc.ABC):
    """Base class of the integrators behind :class:`~esail.core.propagate.Propagator`.

    :class:`Propagator` checks the input, splits a run into legs (:class:`Span`), handles
    ``t1 == t0`` and a grid point at ``t0``, fills the remaining grid from the dense output
    when both are asked for, and assembles the :class:`PropagationResult`. A backend only
    integrates. To add a backend:

    1. Subclass :class:`Backend` and set the class attribute ``name`` (the ``backend=``
       string, a Python identifier).
    2. The constructor takes ``(system, events, *, rtol, max_steps, options)``; call
       ``super().__init__(...)`` with them (it stores them as attributes of the same names),
       then build the integrator (compile, or fetch it from :mod:`esail.core.propagate.cache`)
       and set ``setup_source`` (``"compiled"``, ``"memory"``, ``"disk"`` or ``"none"``).
       Ignore the ``options`` that do not apply to it; raise :class:`esail.errors.InputError`
       for a system or event it cannot handle.
    3. Implement :meth:`integrate` ``(run, y0, t0, spans, dense)``: integrate from ``(t0, y0)``
       through every span in order with that span's parameters, and return
       ``(t_final, y_final)``. Along the way:

       a. count the steps in ``run.n_steps`` and stop with ``run.fail(STATUS_STEP_LIMIT, ...)``
          once they reach ``max_steps`` (all spans together);
       b. when ``dense`` is false, add the span's ``grid`` points with ``run.add_grid`` (or write
          them into ``run.grid_rows(m)`` and call ``run.commit_grid(ts)``); when
          true, append ``(t_a, t_b, f)`` pieces to ``run.segments`` covering the run, ``f(ts)``
          returning ``(m, n_state)`` rows (set ``dense_rows = False`` for ``(n_state, m)``);
       c. for every zero of ``events[k]`` in its ``direction`` (the sign of ``d fn / dt``,
          whatever the direction of integration) call ``run.record_event(k, t, y)``; when it
          returns True the run ends there (a terminal event): return that time and state;
       d. on a non-finite state or a solver failure call ``run.fail`` with
          ``STATUS_NONFINITE`` or ``STATUS_SOLVER_FAILED`` and a message that gives the time,
          and return the last good time and state. Never raise for a failure of the
          integration itself.

    4. Optionally: set ``threads = True`` and implement :meth:`clone` when copies can run in
       threads (:meth:`Propagator.ensemble` then uses a pool); implement :meth:`advance`,
       :meth:`advance_grid` and :meth:`advance_legs` for fast paths of :meth:`Propagator.advance`
       (without and with a grid) and :meth:`Propagator.advance_legs`.
    5. Register it: :func:`register_backend` (or add it to the built-ins in
       ``esail.core.propagate.backend``), then ``Propagator(system, backend=name)``.
    6. Test it through :class:`Propagator` against an analytic solution and the other backends
       (``tests/core/test_backend_example.py`` is a minimal example: fixed-step RK4).

    Parameters
    ----------
    system : OdeSystem
        The equations.
    events : sequence of Event
        The events to locate (names unique).
    rtol : float
        Error tolerance per step, in (0, 1e-3] (checked by :class:`Propagator`).
    max_steps : int
        Step limit of one run, all legs together.
    options : dict
        Backend options (``compact_mode``, ``high_accuracy`` for heyoka).

    Attributes
    ----------
    name : str
        The ``backend=`` name (class attribute).
    dense_rows : bool
        Whether dense pieces return ``(m, n_state)`` rows (class attribute, default True).
    threads : bool
        Whether :meth:`clone` copies may run in threads (class attribute, default False).
    setup_source : str
        Where the integrator came from: ``"compiled"``, ``"memory"``, ``"disk"``, ``"none"``.
    """

    name: ClassVar[str] = ""
    dense_rows: ClassVar[bool] = True
    threads: ClassVar[bool] = False

    def __init__(self, system: OdeSystem, events: Sequence[Event], *, rtol: float,
                 max_steps: int, options: dict) -> None:
        self.system = system
        self.events = tuple(events)
        self.rtol = rtol
        self.max_steps = max_steps
        self.options = dict(options)
        self.setup_source = "none"

    @abc.abstractmethod
    def integrate(self, run: Run, y0: np.ndarray, t0: float, spans: list[Span],
                  dense: bool) -> tuple[float, np.ndarray]:
        """Integrate one run (see the checklist in the class docstring, step 3).

        Parameters
        ----------
        run : Run
            Where grid points, dense pieces, steps, event zeros and failures go.
        y0 : numpy.ndarray
            ``(n_state,)`` initial state (do not modify).
        t0 : float
            Initial time, in the system's unit.
        spans : list of Span
            The legs, in order; ``t_end`` differs from the start of the leg.
        dense : bool
            Whether to record dense-output pieces (then ignore the grids).

        Returns
        -------
        tuple of (float, numpy.ndarray)
            The final time and ``(n_state,)`` state.
        """

    def event_zero(self, y0: np.ndarray, t0: float, pars: np.ndarray, k: int) -> bool:
        """Whether event ``k``'s function is exactly 0 at ``(t0, y0)``, as this backend evaluates
        it (:meth:`Propagator.event_zero`). The default evaluates the event with numpy.

        Parameters
        ----------
        y0 : numpy.ndarray
            ``(n_state,)`` state.
        t0 : float
            Time.
        pars : numpy.ndarray
            ``(n_par,)`` parameters.
        k : int
            The event's index.

        Returns
        -------
        bool
            True where the value is exactly 0.0.
        """
        return float(self.events[k].fn(t0, y0, pars, NUMPY_OPS)) == 0.0

    def clone(self) -> "Backend":
        """A copy for another thread (only used when ``threads`` is True).

        Returns
        -------
        Backend
            The same backend by default.
        """
        return self

    def advance(self, y0: np.ndarray, t0: float, t1: float,
                pars: np.ndarray) -> PropagationResult | None:
        """Fast path of :meth:`Propagator.advance` (``t1 != t0``, no grid, no dense output).

        Parameters
        ----------
        y0 : numpy.ndarray
            ``(n_state,)`` initial state.
        t0, t1 : float
            Initial and final time.
        pars : numpy.ndarray
            ``(n_par,)`` parameters.

        Returns
        -------
        PropagationResult or None
            The result, equal field for field to the general loop's; None (the default) to let
            the general loop run.
        """
        return None

    def advance_legs(self, y0: np.ndarray, edges: np.ndarray, pars_per_leg: np.ndarray,
                     grid: np.ndarray | None) -> PropagationResult | None:
        """Fast path of :meth:`Propagator.advance_legs`.

        Parameters
        ----------
        y0 : numpy.ndarray
            ``(n_state,)`` initial state at ``edges[0]``.
        edges : numpy.ndarray
            ``(n_legs + 1,)`` strictly monotonic leg edges.
        pars_per_leg : numpy.ndarray
            ``(n_legs, n_par)`` parameters.
        grid : numpy.ndarray or None
            Output times within the edges, or None.

        Returns
        -------
        PropagationResult or None
            The result, equal field for field to the general loop's; None (the default) to let
            the general loop run.
        """
        return None

    def advance_grid(self, y0: np.ndarray, t0: float, t1: float, pars: np.ndarray,
                     grid: np.ndarray, dense: bool = False) -> PropagationResult | None:
        """Fast path of :meth:`Propagator.advance` with an output grid (``t1 != t0``).

        Parameters
        ----------
        y0 : numpy.ndarray
            ``(n_state,)`` initial state.
        t0, t1 : float
            Initial and final time.
        pars : numpy.ndarray
            ``(n_par,)`` parameters.
        grid : numpy.ndarray
            ``(m,)`` output times within ``[t0, t1]``, strictly monotonic.
        dense : bool
            Also the continuous output (return None when the fast path cannot give it).

        Returns
        -------
        PropagationResult or None
            The result, equal field for field to the general loop's; None (the default) to let
            the general loop run.
        """
        return None


def _resolve(name: str) -> type:
    entry = _REGISTRY[name]
    if isinstance(entry, str):
        module, cls = entry.split(":")
        entry = _REGISTRY[name] = getattr(importlib.import_module(module), cls)
    return entry


def backend_names() -> tuple[str, ...]:
    """The names ``Propagator(backend=...)`` accepts.

    Returns
    -------
    tuple of str
        The built-in backends first, then the registered ones, in order of registration.
    """
    return tuple(_REGISTRY)


def get_backend(name: Any) -> type:
    """The backend class registered under ``name``.

    Parameters
    ----------
    name : str
        A backend name.

    Returns
    -------
    type
        The :class:`Backend` subclass.

    Raises
    ------
    esail.errors.InputError
        If no backend has that name (the message lists the names).
    """
    check_choice("backend", name, backend_names())
    return _resolve(name)


def register_backend(backend: type) -> type:
    """Make a backend available as ``Propagator(backend=backend.name)``.

    Parameters
    ----------
    backend : type
        A subclass of :class:`Backend` whose ``name`` is a new Python identifier.

    Returns
    -------
    type
        ``backend`` (so the function can decorate the class).

    Raises
    ------
    esail.errors.InputError
        If ``backend`` is not a :class:`Backend` subclass, its name is not an identifier, or the
        name is taken.
    """
    if not (isinstance(backend, type) and issubclass(backend, Backend)):
        raise InputError(f"backend = {backend!r}: must be a subclass of esail.core.propagate.Backend")
    name = backend.name
    if not isinstance(name, str) or not name.isidentifier():
        raise InputError(f"{backend.__name__}.name = {name!r}: must be a Python identifier")
    if name in _REGISTRY:
        raise InputError(f"{backend.__name__}.name = {name!r}: a backend of that name exists")
    _REGISTRY[name] = backend
    return backend


def unregister_backend(name: str) -> None:
    """Remove a registered backend (the built-in ones stay).

    Parameters
    ----------
    name : str
        The name given to :func:`register_backend`.

    Raises
    ------
    esail.errors.InputError
        If ``name`` is a built-in backend or not registered.
    """
    if name in BACKENDS or name not in _REGISTRY:
        raise InputError(f"name = {name!r}: not a registered (non-built-in) backend")
    del _REGISTRY[name]
