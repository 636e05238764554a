"""Pseudo-arclength walks along the symmetric plane-change families, through the folds in nu1.

The walks of :mod:`.orbit_search` step in the arrival anomaly nu1 with the inclination free
(:class:`.orbit_search.FreeInclination`). At a low a_c and a steep inclination the family folds
in nu1 too (measured at 0.5 mm/s^2, node family: nu1 = 20.275, i = 38.3 deg, di/dnu1 = 115 and
growing), and a step in nu1 then has no root to converge to. Past such a point the walk goes on
here: the unknowns x = (w, nu1) (12) on the curve F(w; nu1) = 0 (11 residuals), predicted along
its unit tangent (the null vector of [dF/dw, dF/dnu1]) and corrected by Newton on F and the
arclength condition t . (x - x_pred) = 0 (Keller's pseudo-arclength continuation), so nu1 may
turn back. Every crossing of the target inclination between two points is solved at the target
(the half problem, nu1 free), unfolded and verified on the full problem (:func:`.orbit_search.solve_crossing`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from ..results import Attempt

__all__ = ["ArcSettings", "arclength_walk"]

TOL = 1e-10


@dataclass(frozen=True)
class ArcSettings:
    """The tuning of the pseudo-arclength walk (all in work, none in time).

    Parameters
    ----------
    step, max_step, min_step : float
        First, largest and smallest arclength step, in the unscaled unknowns (w, nu1) [-].
    newton_iter : int
        Newton iterations per step.
    max_points : int
        Points walked at most.
    quadratic : bool
        Predict along the quadratic through the last three points (in their chord length) instead
        of along the tangent, once three are known. Measured on the smoothed family at 90 deg,
        0.3 mm/s^2 (75.17 deg): the tangent's prediction 1e-3 ahead is 2.75e-4 off (the null
        vector of the forward-differenced Jacobian is poor there) and 3.8e-3 ahead does not
        converge; the quadratic's is 3.1e-10 off at 1e-3, 5.3e-5 at 0.1, which converges in 7.
    """

    step: float = 0.01
    max_step: float = 0.2
    min_step: float = 1e-5
    newton_iter: int = 8
    max_points: int = 400
    quadratic: bool = False


@dataclass
class _Arc:
    """A point of the curve: x = (w, nu1), the Jacobian [dF/dw, dF/dnu1] there, its unit tangent."""

    x: np.ndarray
    J: np.ndarray
    t: np.ndarray


def _evaluate(walk: Any, x: np.ndarray, jacobian: bool = True) -> tuple[Any, Any]:
    """(F, [dF/dw, dF/dnu1]) at x; F None when the integration failed."""
    from .orbit_search import FreeInclination

    prob = FreeInclination(walk.law, walk.a_nd, walk.arr, walk.kind, float(x[11]), walk.meter)
    F, J, _ = prob.evaluate(prob.clip(x[:11]), jacobian)
    if F is None or not jacobian:
        return F, None
    return F, np.hstack([J, prob.dF_dnu1[:, None]])


def _tangent(J: np.ndarray, t_old: np.ndarray) -> np.ndarray:
    """The unit null vector of the (11, 12) Jacobian, oriented along ``t_old``."""
    t = np.linalg.svd(J)[2][-1]
    return t if t @ t_old >= 0.0 else -t


def _correct(walk: Any, xp: np.ndarray, t: np.ndarray, max_iter: int) -> tuple[Any, Any, int]:
    """Newton on F(x) = 0, t . (x - xp) = 0 from xp: (x, J at x) or (None, None), iterations."""
    x = xp.copy()
    for it in range(max_iter + 1):
        F, J = _evaluate(walk, x)
        if F is None:
            return None, None, it
        norm = float(np.max(np.abs(F)))
        if norm < TOL and abs(t @ (x - xp)) < TOL:
            return x, J, it
        if it == max_iter or walk.spent() or not np.isfinite(norm) or norm > 1e3:
            break
        dx = -np.linalg.solve(np.vstack([J, t]), np.concatenate([F, [t @ (x - xp)]]))
        x = x + dx / max(1.0, float(np.max(np.abs(dx))) / 0.5)
    return None, None, max_iter


def arclength_walk(walk: Any, cur: Any, attempts: list[Attempt], settings: ArcSettings = ArcSettings(),
                   crossing: Callable[[np.ndarray, np.ndarray], bool] | None = None) -> str:
    """Walk the family from the walk's point ``cur`` (a :class:`.orbit_search._Point`: the
    direction is its tangent's, forward in nu1) by pseudo-arclength, solving every crossing of the
    target inclination on the way: "done" (past the target and slower than the best crossing),
    "stalled", "spent", "points walked" or "stopped at a crossing".

    Parameters
    ----------
    walk : orbit_search._Walk
        The walk (problem, target, crossings found, budget).
    cur : orbit_search._Point
        The last point of the walk in nu1.
    attempts : list of Attempt
        Appended with every crossing tried.
    settings : ArcSettings
        The tuning.
    crossing : callable or None
        (x_a, x_b) -> stop, called for each pair of consecutive points (x = (w, nu1)) instead of
        solving their crossing of the target here (the smoothed walk of :mod:`.orbit_smooth_walk`
        solves it on the sharp law); the walk ends where it returns True.

    Returns
    -------
    str
        Why the walk ended.
    """
    x = np.concatenate([cur.w, [cur.nu]])
    F, J = _evaluate(walk, x)
    if F is None:
        return "stalled"
    t = _tangent(J, np.concatenate([cur.t, [1.0]]))
    a, h, last = _Arc(x, J, t), settings.step, [x]
    for _ in range(settings.max_points):
        if walk.spent():
            return "spent"
        xp = _quadratic(last, h) if settings.quadratic and len(last) == 3 else a.x + h * a.t
        xn, Jn, it = _correct(walk, xp, a.t, settings.newton_iter)
        if xn is None:
            h *= 0.5
            if h < settings.min_step:
                return "stalled"
            continue
        b = _Arc(xn, Jn, _tangent(Jn, a.t))
        if crossing is None:
            _check_arc_crossing(walk, a.x, b.x, attempts)
        elif crossing(a.x, b.x):
            return "stopped at a crossing"
        walk.top = max(walk.top, float(xn[10]))
        if walk.done(xn[:11]):
            return "done"
        a, last = b, (last + [xn])[-3:]
        h = min(1.5 * h, settings.max_step) if it <= 3 else (0.7 * h if it > 5 else h)
    return "points walked"


def _quadratic(last: list, h: float) -> np.ndarray:
    """The quadratic through the three points ``last`` (Lagrange, in their chord length),
    ``h`` past the last."""
    s1 = -float(np.linalg.norm(last[2] - last[1]))
    s0 = s1 - float(np.linalg.norm(last[1] - last[0]))
    return (last[0] * (h - s1) * h / ((s0 - s1) * s0) + last[1] * (h - s0) * h / ((s1 - s0) * s1)
            + last[2] * (h - s0) * (h - s1) / (s0 * s1))


def _check_arc_crossing(walk: Any, a: Any, b: Any, attempts: list[Attempt]) -> None:
    """A crossing of the target between two arclength points, solved from their linear
    interpolation (the Hermite curve in nu1 is not defined where nu1 turns back)."""
    from .orbit_search import solve_crossing

    if (a[10] - walk.arr.i) * (b[10] - walk.arr.i) > 0.0 or a[10] == b[10]:
        return
    x = a + (walk.arr.i - a[10]) / (b[10] - a[10]) * (b - a)
    solve_crossing(walk, float(x[11]), x[:11], attempts)
