"""The equations: an :class:`OdeSystem` written once for every evaluator, and its :class:`Event`\\ s."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Sequence

import numpy as np

from ...errors import InputError, check_finite
from .ops import NUMPY_OPS, heyoka_ops, hy

__all__ = ["OdeSystem", "Event"]


def _check_names(param: str, names: Sequence[str], allow_empty: bool) -> tuple[str, ...]:
    names = tuple(names)
    if not names and not allow_empty:
        raise InputError(f"{param} = (): must name at least one state")
    for n in names:
        if not isinstance(n, str) or not n.isidentifier():
            raise InputError(f"{param} contains {n!r}: every name must be a Python identifier")
    if len(set(names)) != len(names):
        raise InputError(f"{param} = {names!r}: names must be unique")
    return names


@dataclass(frozen=True)
class OdeSystem:
    """A first-order system ``dy/dt = rhs(t, y, p, ops)`` written once for both evaluators.

    ``rhs`` receives ``y`` and ``p`` as sequences (of heyoka expressions or of floats) and
    returns a list of ``len(state_names)`` derivatives. ``name`` identifies the system in the
    compiled-code cache key (with its printed symbolic expressions, so two different
    functions under one name cannot collide).

    Parameters
    ----------
    name : str
        A non-empty name (file names of the disk cache start with it).
    state_names : sequence of str
        The states, Python identifiers, unique, at least one, not ``"t"``.
    par_names : sequence of str
        The runtime parameters (``p[i]``), Python identifiers, unique; may be empty.
    rhs : callable
        ``rhs(t, y, p, ops)``: the derivatives in the units of the states per unit of time.

    Raises
    ------
    esail.errors.InputError
        If a name is invalid or repeated, a state is called ``t``, or ``rhs`` is not callable.
    """

    name: str
    state_names: tuple[str, ...]
    par_names: tuple[str, ...]
    rhs: Callable

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError(f"name = {self.name!r}: must be a non-empty string")
        states = _check_names("state_names", self.state_names, False)
        object.__setattr__(self, "state_names", states)
        object.__setattr__(self, "par_names", _check_names("par_names", self.par_names, True))
        if "t" in self.state_names:
            raise InputError("state_names contains 't': reserved for time in heyoka expressions")
        if not callable(self.rhs):
            raise InputError(f"rhs = {self.rhs!r}: must be callable as rhs(t, y, p, ops)")

    @property
    def n_state(self) -> int:
        """The number of states."""
        return len(self.state_names)

    @property
    def n_par(self) -> int:
        """The number of runtime parameters."""
        return len(self.par_names)

    def evaluate(self, t: float, y: Any, p: Any = ()) -> np.ndarray:
        """Numeric right-hand side with numpy.

        Parameters
        ----------
        t : float
            Time, in the system's time unit.
        y : array_like
            State, shape ``(n_state,)``, or ``(n_state, m)`` for m states at once.
        p : array_like, optional
            Parameters, shape ``(n_par,)``.

        Returns
        -------
        numpy.ndarray
            The derivatives, of the shape of ``y``.

        Raises
        ------
        esail.errors.InputError
            If an input is not finite or has the wrong shape, or ``rhs`` returns the wrong
            number of derivatives.
        """
        t = check_finite("t", t)
        y = np.asarray(check_finite("y", y), dtype=float)
        p = np.asarray(check_finite("p", p), dtype=float)
        p = p.reshape(1) if p.ndim == 0 else p
        if y.shape[:1] != (self.n_state,) or y.ndim > 2:
            raise InputError(
                f"y has shape {y.shape}: must be ({self.n_state},) or ({self.n_state}, m) "
                f"for the states {self.state_names}"
            )
        if p.shape != (self.n_par,):
            raise InputError(f"p has shape {p.shape}: must be ({self.n_par},) for {self.par_names}")
        with np.errstate(all="ignore"):
            out = self.rhs(t, list(y), list(p), NUMPY_OPS)
        out = list(out)
        if len(out) != self.n_state:
            raise InputError(f"rhs returned {len(out)} derivatives: the system has {self.n_state}")
        if y.ndim == 2:
            return np.array(np.broadcast_arrays(*[np.asarray(o, dtype=float) for o in out]))
        return np.array([float(o) for o in out])

    def symbolic(self) -> list:
        """The heyoka system, variables named after the states.

        Returns
        -------
        list of tuple
            ``[(variable, expression), ...]``, one pair per state.

        Raises
        ------
        esail.errors.InputError
            If ``rhs`` returns the wrong number of derivatives or something that is neither an
            expression nor a number.
        """
        h = hy()
        xs = h.make_vars(*self.state_names)
        if self.n_state == 1:
            xs = [xs]
        ps = [h.par[i] for i in range(self.n_par)]
        out = list(self.rhs(h.time, list(xs), ps, heyoka_ops()))
        if len(out) != self.n_state:
            raise InputError(f"rhs returned {len(out)} derivatives: the system has {self.n_state}")
        return [(x, as_expr(e)) for x, e in zip(xs, out)]


def as_expr(e: Any):
    """``e`` as a heyoka expression (a number becomes a constant); InputError otherwise."""
    h = hy()
    if isinstance(e, h.expression):
        return e
    try:
        return h.expression(float(e))
    except (TypeError, ValueError):
        raise InputError(f"rhs/event returned {e!r}: not an expression or a number") from None


@dataclass(frozen=True)
class Event:
    """A zero of ``fn(t, y, p, ops)`` to locate.

    Parameters
    ----------
    name : str
        A non-empty name, unique among the events of one propagator (the key of
        ``t_events``).
    fn : callable
        ``fn(t, y, p, ops)``, written like ``rhs``; keep its magnitude of order one or less.
    terminal : bool, optional
        Stop the run at the zero (``status`` 1, :attr:`PropagationStatus.TERMINAL_EVENT`);
        else record it and continue. Default False.
    direction : {0, 1, -1}, optional
        +1 upward crossings only (``d fn / dt > 0``), -1 downward only, 0 both (default),
        whatever the direction of integration.

    Raises
    ------
    esail.errors.InputError
        If ``name`` is empty, ``fn`` is not callable or ``direction`` is not -1, 0 or +1.
    """

    name: str
    fn: Callable
    terminal: bool = False
    direction: int = 0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError(f"Event name = {self.name!r}: must be a non-empty string")
        if not callable(self.fn):
            raise InputError(f"Event fn = {self.fn!r}: must be callable as fn(t, y, p, ops)")
        if self.direction not in (-1, 0, 1):
            raise InputError(f"direction = {self.direction!r}: must be -1, 0 or +1")
