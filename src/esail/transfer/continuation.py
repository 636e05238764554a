"""The one continuation driver of the search, and the continuation in (a_c, r1).

Every continuation of the search follows a solution along one parameter x from x0 to x_end
with adaptive steps: the continuation in a_c and r1 (:func:`continue_ac`), the chain of final
orbits (:mod:`esail.transfer.chain`) and the structure continuation of multi-arc extremals
(:func:`esail.transfer.structures.continue_in_r1`). Each gives :func:`follow` a function that
tries one step and says what happened (:class:`Step`); the driver owns the step control: a step
that lands within ``snap`` of x_end lands on it, an accepted step grows the next by ``grow``
(at most ``max_step``), a rejected one halves it, and the continuation is lost when a rejected
step is already below ``min_step``.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .search import Search
from .shooting import lm_solve

__all__ = ["Step", "Path", "follow", "continue_ac"]


class Step(enum.Enum):
    """What one try of a continuation step did."""

    ACCEPT = "accept"    # solved at the trial x (or at ``Path.accept_at``)
    REJECT = "reject"    # failed: halve the step (lost below min_step)
    RETRY = "retry"      # try again (the step function has changed the step itself)
    STOP = "stop"        # the step function ends the continuation


@dataclass
class Path:
    """The step control of a continuation from ``x`` to ``x_end``.

    Parameters
    ----------
    x : float
        The parameter of the last solution.
    x_end : float
        Where the continuation ends.
    step : float
        The next step (signed).
    max_step : float
        The largest step (absolute).
    min_step : float
        A rejected step below this ends the continuation (absolute).
    grow : float
        Factor of the step after an accepted one.
    snap : float or None
        A trial within ``snap`` steps of x_end lands on it; None: a trial past x_end is clipped.
    tol : float
        The continuation has arrived within this of x_end.
    """

    x: float
    x_end: float
    step: float
    max_step: float
    min_step: float
    grow: float = 1.5
    snap: float | None = 1.0001
    tol: float = 0.0

    @property
    def done(self) -> bool:
        """Whether the last solution is at x_end."""
        return abs(self.x_end - self.x) <= self.tol

    def trial(self) -> float:
        """The parameter of the next try."""
        if self.snap is None:
            x_new = self.x + self.step
            return self.x_end if (x_new - self.x_end) * math.copysign(1.0, self.step) >= 0 else x_new
        return self.x_end if abs(self.x_end - self.x) <= abs(self.step) * self.snap else self.x + self.step

    def accept(self, x_new: float) -> None:
        """Move to ``x_new`` and grow the step."""
        self.x = x_new
        self.step = math.copysign(min(abs(self.step) * self.grow, self.max_step), self.step)

    def reject(self) -> bool:
        """Halve the step; False (lost) when it is already below ``min_step``."""
        if abs(self.step) < self.min_step:
            return False
        self.step /= 2.0
        return True


def follow(path: Path, try_step: Callable[[float], "Step | tuple[Step, float]"],
           exhausted: Callable[[], "str | None"], max_tries: float = math.inf) -> str:
    """Follow a continuation to its end.

    Parameters
    ----------
    path : Path
        The step control (updated in place).
    try_step : callable
        ``try_step(x_new)`` tries one step at ``x_new``; returns a :class:`Step`, or
        ``(Step.ACCEPT, x)`` when it solved further on, at ``x``.
    exhausted : callable
        ``exhausted()`` returns why the continuation must stop before the next try (a budget
        spent), or None.
    max_tries : float
        Tries at most.

    Returns
    -------
    str
        "reached", "lost" (a rejected step below ``min_step``), "stopped" (by ``try_step``),
        "tries" (``max_tries`` spent) or the reason ``exhausted`` gave.
    """
    tries = 0
    while not path.done:
        if tries >= max_tries:
            return "tries"
        why = exhausted()
        if why is not None:
            return why
        tries += 1
        x_new = path.trial()
        out = try_step(x_new)
        if isinstance(out, tuple):
            out, x_new = out
        if out is Step.ACCEPT:
            path.accept(x_new)
        elif out is Step.REJECT:
            if not path.reject():
                return "lost"
        elif out is Step.STOP:
            return "stopped"
    return "reached"


def continue_ac(s: Search, z_seed: np.ndarray, a_from: float, a_to: float, r1_from: float | None = None,
                max_steps: int = 60, limit: float = math.inf) -> np.ndarray | None:
    """Follow a converged extremal from (a_from, r1_from) to (a_to, s.r1) (canonical).

    A straight path in (ln a_c, r1), adaptive steps, the first predictor scaled by Eq. (49) and
    the next ones by the secant through the last two solutions.

    Parameters
    ----------
    s : Search
        The search (its problem is the end of the path).
    z_seed : numpy.ndarray
        The unknowns at the start of the path.
    a_from, a_to : float
        a_c r_E^n at the start and at the end, canonical [-].
    r1_from : float or None
        The final radius at the start, canonical (None: ``s.r1``).
    max_steps : int
        Tries at most.
    limit : float
        Work limit of the continuation.

    Returns
    -------
    numpy.ndarray or None
        The unknowns at the end, or None if the continuation failed.
    """
    r1_from = s.r1 if r1_from is None else r1_from
    la0, la1 = math.log(a_from), math.log(a_to)

    def at(x: float) -> tuple[float, float]:
        return math.exp(la0 + x * (la1 - la0)), r1_from + x * (s.r1 - r1_from)

    def t49(x: float) -> float:
        a, r1 = at(x)
        return abs(math.sqrt(r1) - math.sqrt(s.r0)) / (a * s.law.transverse_max)

    span = max(abs(la1 - la0) / math.log(1.6), abs(s.r1 - r1_from) / 0.08, 1.0)
    path = Path(0.0, 1.0, 1.0 / span, max_step=0.5, min_step=2e-3, snap=None)
    state = {"z": z_seed.copy(), "prev": None}

    def try_step(x_new: float) -> Step:
        z, prev, x = state["z"], state["prev"], path.x
        if prev is None:
            zp = z.copy()
            zp[2] += math.log(t49(x_new) / t49(x))      # flight time scaled by Eq. (49)
        else:   # secant predictor
            zp = z + (x_new - x) / (x - prev[0]) * (z - prev[1])
        a, r1 = at(x_new)
        # one Levenberg-Marquardt run per step (a failed step is halved anyway)
        res = lm_solve(s.shooting(a, r1=r1), zp, tol=s.settings.residual_tol, max_iter=40,
                       work_limit=min(limit, s.budget))
        if not res.success:
            return Step.REJECT
        state["prev"], state["z"] = (x, z), res.z
        return Step.ACCEPT

    why = follow(path, try_step, lambda: "budget" if s.spent > limit else None, max_tries=max_steps)
    return state["z"] if why == "reached" or path.done else None
