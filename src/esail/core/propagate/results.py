"""What a propagation returns: :class:`PropagationResult`, its :class:`PropagationStatus` and the
continuous output :class:`DenseOutput`."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from ...errors import InputError, check_finite

__all__ = [
    "PropagationStatus",
    "DenseOutput",
    "PropagationResult",
    "STATUS_SUCCESS",
    "STATUS_TERMINAL_EVENT",
    "STATUS_NONFINITE",
    "STATUS_STEP_LIMIT",
    "STATUS_SOLVER_FAILED",
]


class PropagationStatus(enum.IntEnum):
    """Why a propagation stopped; ``>= 0`` is a success.

    Attributes
    ----------
    SUCCESS : 0
        Reached ``t1``.
    TERMINAL_EVENT : 1
        Stopped by a terminal event (a success).
    NONFINITE : -1
        The state became NaN or infinite (blow-up, singularity, a degenerate Taylor recurrence).
    STEP_LIMIT : -2
        ``max_steps`` reached before ``t1``.
    SOLVER_FAILED : -3
        The integrator gave up (e.g. DOP853's step-size underflow, a failing ``rhs``).
    """

    SUCCESS = 0
    TERMINAL_EVENT = 1
    NONFINITE = -1
    STEP_LIMIT = -2
    SOLVER_FAILED = -3


STATUS_SUCCESS = PropagationStatus.SUCCESS
STATUS_TERMINAL_EVENT = PropagationStatus.TERMINAL_EVENT
STATUS_NONFINITE = PropagationStatus.NONFINITE
STATUS_STEP_LIMIT = PropagationStatus.STEP_LIMIT
STATUS_SOLVER_FAILED = PropagationStatus.SOLVER_FAILED


class DenseOutput:
    """Continuous output of one run: ``dense(t)`` for ``t`` in ``[t_min, t_max]``.

    Stitched from the pieces a backend records (heyoka: the Taylor polynomials of every step,
    the same polynomials heyoka's own continuous output evaluates; scipy: the per-step DOP853
    interpolants, 7th order), across event stops and legs. A scalar ``t`` gives an
    ``(n_state,)`` array, an array of ``m`` times an ``(m, n_state)`` array. At a leg boundary
    the earlier leg's piece is used (both agree there to rounding).

    Parameters
    ----------
    segments : list of tuple
        ``(t_a, t_b, f)``: ``f(ts)`` evaluates the solution at a 1-D array of times within
        ``[t_a, t_b]`` (either order; time in the system's unit).
    n_state : int
        The number of states.
    rows : bool, optional
        True (default) when ``f`` returns ``(m, n_state)`` rows, False when it returns
        ``(n_state, m)`` columns (scipy's interpolants).
    """

    def __init__(self, segments: list[tuple[float, float, Callable]], n_state: int,
                 rows: bool = True) -> None:
        segs = [(min(a, b), max(a, b), f) for a, b, f in segments]
        segs = sorted([s for s in segs if s[0] != s[1]] or segs[:1], key=lambda s: s[0])
        self._lo = np.array([s[0] for s in segs], dtype=float)
        self._hi = np.array([s[1] for s in segs], dtype=float)
        self._fns = [s[2] for s in segs]
        self._rows = bool(rows)
        self.n_state = n_state

    @classmethod
    def single(cls, t_a: float, t_b: float, f: Callable, n_state: int) -> "DenseOutput":
        """The dense output of one piece ``(t_a, t_b, f)`` (rows), built without the general
        constructor's sorting (~1 us against ~5 us): the same object.

        Parameters
        ----------
        t_a, t_b : float
            The piece's ends (either order; different).
        f : callable
            ``f(ts)`` gives ``(m, n_state)`` rows.
        n_state : int
            The number of states.

        Returns
        -------
        DenseOutput
            The dense output.
        """
        out = object.__new__(cls)
        out._lo = np.array((min(t_a, t_b),))
        out._hi = np.array((max(t_a, t_b),))
        out._fns = [f]
        out._rows = True
        out.n_state = n_state
        return out

    @property
    def pieces(self) -> tuple:
        """The pieces' evaluators ``f``, in time order (the heyoka backend's are
        :class:`~esail.core.propagate.taylor.TaylorSegment` objects: the steps' polynomials)."""
        return tuple(self._fns)

    @property
    def t_min(self) -> float:
        """The earliest time covered (NaN when empty)."""
        return float(self._lo[0]) if len(self._lo) else math.nan

    @property
    def t_max(self) -> float:
        """The latest time covered (NaN when empty)."""
        return float(self._hi[-1]) if len(self._hi) else math.nan

    def __call__(self, t: Any) -> np.ndarray:
        """The state at ``t``.

        Parameters
        ----------
        t : float or array_like
            A time or a 1-D array of times within ``[t_min, t_max]``.

        Returns
        -------
        numpy.ndarray
            ``(n_state,)`` for a scalar ``t``, ``(m, n_state)`` for ``m`` times.

        Raises
        ------
        esail.errors.InputError
            If a time is not finite or outside the range, ``t`` is not 1-D, or the output is
            empty.
        """
        ts = np.asarray(check_finite("t", t), dtype=float)
        scalar = ts.ndim == 0
        ts = np.atleast_1d(ts)
        if ts.ndim != 1:
            raise InputError(f"t has shape {ts.shape}: must be a scalar or a 1-D array")
        if not len(self._fns):
            raise InputError("dense output is empty: the run covered no time")
        bad = (ts < self.t_min) | (ts > self.t_max)
        if np.any(bad):
            raise InputError(
                f"t = {float(ts[bad][0])!r}: outside the dense output's range "
                f"[{self.t_min!r}, {self.t_max!r}]"
            )
        idx = np.clip(np.searchsorted(self._hi, ts, side="left"), 0, len(self._fns) - 1)
        out = np.empty((len(ts), self.n_state))
        for k in np.unique(idx):
            sel = idx == k
            vals = self._fns[k](np.ascontiguousarray(ts[sel]))
            out[sel] = vals if self._rows else np.asarray(vals).T
        return out[0] if scalar else out


@dataclass(frozen=True, eq=False, kw_only=True)
class PropagationResult:
    """Outcome of one propagation.

    On failure ``t_final``/``y_final`` are where the integrator stopped; ``y_final`` may then
    hold NaN (heyoka leaves the non-finite state it detected).

    Parameters
    ----------
    success : bool
        Whether the run reached ``t1`` or a terminal event (``status >= 0``).
    status : PropagationStatus
        Why it stopped.
    message : str
        The same in words, with the time.
    t : numpy.ndarray
        ``(k,)`` output times: the requested grid (only the points reached before a terminal
        event or a failure), or ``[t0, t_final]`` when no grid was asked for.
    y : numpy.ndarray
        ``(k, n_state)`` states at ``t``.
    t_final : float
        The time reached.
    y_final : numpy.ndarray
        ``(n_state,)`` state at ``t_final``.
    terminal_event : str or None
        The name of the terminal event that stopped the run.
    t_events : dict of str to numpy.ndarray
        ``(j,)`` times of the zeros of every event, terminal ones included.
    y_events : dict of str to numpy.ndarray
        ``(j, n_state)`` states at those zeros.
    dense : DenseOutput or None
        The continuous output when asked for.
    n_steps : int
        Integrator steps taken, all legs together.
    backend : str
        The backend's name.
    """

    success: bool
    status: PropagationStatus
    message: str
    t: np.ndarray = field(repr=False)
    y: np.ndarray = field(repr=False)
    t_final: float
    y_final: np.ndarray
    terminal_event: str | None
    t_events: dict[str, np.ndarray] = field(repr=False)
    y_events: dict[str, np.ndarray] = field(repr=False)
    dense: DenseOutput | None = field(repr=False)
    n_steps: int
    backend: str
