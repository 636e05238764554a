"""The ``"scipy"`` backend: DOP853 of scipy on the numpy ``rhs``, the cross-check of heyoka.

The explicit Runge-Kutta method DOP853 of order 8(5,3) (Hairer, Norsett & Wanner 1993, *Solving
Ordinary Differential Equations I*, 2nd ed.), the solver behind
``scipy.integrate.solve_ivp(method="DOP853")``, stepped by the loop here (not ``solve_ivp``) so
that both backends share one event and output semantics. After each step the event functions
are compared at both ends; a sign change in the requested direction is solved with ``brentq``
on the step's interpolant (``xtol = rtol = 4 eps``, as ``solve_ivp`` does).
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from .backend import Backend, Run, Span
from .ops import NUMPY_OPS
from .results import STATUS_NONFINITE, STATUS_SOLVER_FAILED, STATUS_STEP_LIMIT

__all__ = ["ScipyBackend"]

_EPS = np.finfo(float).eps
_NO_POINTS = np.zeros(0)
_NO_POINTS.flags.writeable = False


class _Interp:
    """The step's interpolant, computed on first use only (it costs three ``rhs`` calls)."""

    __slots__ = ("solver", "f")

    def __init__(self, solver) -> None:
        self.solver, self.f = solver, None

    def __call__(self) -> Callable:
        if self.f is None:
            self.f = self.solver.dense_output()
        return self.f


class ScipyBackend(Backend):
    """DOP853 of ``scipy.integrate`` on the numpy ``rhs`` (no compilation).

    The tolerance is ``rtol = atol = rtol`` (per component ``rtol (1 + |y_i|)``), the nearest
    mixed control DOP853 offers to heyoka's; ``rtol`` below ``100 eps`` is raised to that
    (scipy's floor). ``options`` are ignored.

    Parameters
    ----------
    system : OdeSystem
        The equations.
    events : sequence of Event
        The events to locate.
    rtol : float
        Relative and absolute tolerance of DOP853.
    max_steps : int
        Step limit of one run, all legs together.
    options : dict
        Ignored.
    """

    name = "scipy"
    dense_rows = False      # scipy's interpolants return (n_state, m)
    threads = False         # the numpy rhs holds the GIL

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
            Whether to record the step interpolants for dense output.

        Returns
        -------
        tuple of (float, numpy.ndarray)
            The final time and state.
        """
        t_cur, y_cur = t0, y0.copy()
        with np.errstate(all="ignore"):
            for sp in spans:
                ok, t_cur, y_cur = self._span(run, t_cur, y_cur, sp, dense)
                if not ok:
                    break
        return t_cur, y_cur

    def _start(self, run: Run, t_a: float, y_a: np.ndarray, sp: Span):
        """The DOP853 solver of one leg and the event functions on floats; None on failure."""
        from scipy.integrate import DOP853

        rhs = self.system.rhs
        plist = list(np.asarray(sp.pars, dtype=float))   # numpy scalars: numpy semantics
        ops = NUMPY_OPS                                   # (1/0 = inf, not an exception)

        def fun(t, y):
            return np.asarray(rhs(t, list(y), plist, ops), dtype=float)

        gfns = [(lambda t, y, _f=ev.fn: float(_f(t, list(y), plist, ops))) for ev in self.events]
        rtol = max(self.rtol, 100 * _EPS)   # scipy's floor
        try:
            solver = DOP853(fun, t_a, y_a, sp.t_end, rtol=rtol, atol=rtol)
        except Exception as exc:  # the RHS failed at the initial state
            run.fail(STATUS_SOLVER_FAILED, f"DOP853 could not start at t = {float(t_a)!r}: {exc}")
            return None
        if not np.all(np.isfinite(solver.f)):
            run.fail(STATUS_NONFINITE, "non-finite derivative at the initial state "
                     f"t = {float(t_a)!r}")
            return None
        return solver, gfns

    def _span(self, run: Run, t_a: float, y_a: np.ndarray, sp: Span,
              dense: bool) -> tuple[bool, float, np.ndarray]:
        """Integrate one leg: (whether the run goes on, final time, final state)."""
        started = self._start(run, t_a, y_a, sp)
        if started is None:
            return False, t_a, y_a
        solver, gfns = started
        pts = sp.grid if (sp.grid is not None and not dense) else _NO_POINTS
        gi = 0
        sgn = 1.0 if sp.t_end > t_a else -1.0
        g_old = [g(t_a, y_a) for g in gfns]
        while solver.status == "running":
            if run.n_steps >= self.max_steps:
                run.fail(STATUS_STEP_LIMIT, f"step limit max_steps = {self.max_steps} reached "
                         f"at t = {float(solver.t)!r}")
                return False, solver.t, solver.y.copy()
            t_prev, y_prev = solver.t, solver.y.copy()
            if not self._step(run, solver, t_prev):
                return False, t_prev, y_prev
            t_new, y_new = solver.t, solver.y
            interp = _Interp(solver)
            t_hi, y_hi, stop = t_new, y_new.copy(), False
            if self.events:
                g_new = [g(t_new, y_new) for g in gfns]
                t_hi, y_hi, stop = self._events(run, (gfns, g_old, g_new), interp,
                                                (t_prev, t_new, sgn), y_hi)
                g_old = g_new
            gi = self._grid(run, pts, gi, interp, (t_hi, t_new, sgn), y_new)
            if dense:
                run.segments.append((t_prev, t_hi, interp()))
            if stop:
                return False, t_hi, y_hi
        return True, solver.t, solver.y.copy()

    def _step(self, run: Run, solver, t_prev: float) -> bool:
        """One DOP853 step; False (and the run failed) if it fails or leaves a non-finite state."""
        try:
            msg = solver.step()
        except ArithmeticError as exc:  # e.g. OverflowError inside a user's rhs
            return run.fail(STATUS_SOLVER_FAILED, f"DOP853 step failed after t = "
                            f"{float(t_prev)!r}: {exc!r}")
        if solver.status == "failed":
            return run.fail(STATUS_SOLVER_FAILED, f"DOP853 failed at t = {float(t_prev)!r}: {msg}")
        run.n_steps += 1
        if not (np.all(np.isfinite(solver.y)) and np.all(np.isfinite(solver.f))):
            return run.fail(STATUS_NONFINITE, f"non-finite state detected near t = "
                            f"{float(solver.t)!r} (the solution blew up or hit a singularity)")
        return True

    def _events(self, run: Run, g: tuple, interp: _Interp, times: tuple,
                y_hi: np.ndarray) -> tuple[float, np.ndarray, bool]:
        """Locate and record the zeros in one step: (end time, end state, stopped)."""
        from scipy.optimize import brentq

        gfns, g_old, g_new = g
        t_prev, t_new, sgn = times
        roots = []
        for k, ev in enumerate(self.events):
            # a, b: the values at the earlier and the later time (direction is the sign of
            # dg/dt, whichever way the integration runs, as in heyoka)
            a, b = (g_old[k], g_new[k]) if sgn > 0 else (g_new[k], g_old[k])
            up, down = a <= 0.0 <= b, a >= 0.0 >= b
            if (ev.direction >= 0 and up) or (ev.direction <= 0 and down):
                if a == b == 0.0:
                    continue
                f, fk = interp(), gfns[k]
                root = brentq(lambda s: fk(s, f(s)), t_prev, t_new, xtol=4 * _EPS, rtol=4 * _EPS)
                roots.append((sgn * root, k, root))
        t_hi, stop = t_new, False
        for _, k, root in sorted(roots):
            if stop and root != t_hi:      # zeros at the terminal instant all count
                break
            y_r = interp()(root)
            if run.record_event(k, root, y_r) and not stop:
                t_hi, y_hi, stop = root, y_r, True
        return t_hi, y_hi, stop

    @staticmethod
    def _grid(run: Run, pts: np.ndarray, gi: int, interp: _Interp, times: tuple,
              y_new: np.ndarray) -> int:
        """Add the grid points the step covers (up to ``t_hi``); the next grid index."""
        t_hi, t_new, sgn = times
        j = gi
        while j < len(pts) and sgn * pts[j] <= sgn * t_hi:
            j += 1
        if j > gi:
            ts = pts[gi:j]
            ys = interp()(ts).T
            if ts[-1] == t_new:
                ys[-1] = y_new
            run.add_grid(ts, ys)
            gi = j
        return gi
