"""Pseudo-arclength continuation of a moving-target extremal on the smoothed law, through folds.

:func:`.homotopy.march` steps in its parameter s and so cannot pass a point where the family
turns back in s (a fold: the Jacobian dF/dz is singular there and the next s has no root
nearby). Its smoothed rescue (:func:`.homotopy.smoothed_rest`) marches too; measured on
Earth-Mercury at 0.5 mm/s^2, the continuation up in eps stops at some width and the march in s at
that width stalls at once (0.0000-0.0005 of the way), and walked at eps = 1e-2 the same stage turns
back in s twice (an S). Here the curve F(z; p) = 0 is followed in (z, p) instead (Keller's
pseudo-arclength continuation, as :mod:`.family_arclength` walks the plane-change families):
predicted along its unit tangent, the null vector of [dF/dz, dF/dp] (dF/dp by central
differences, two plain integrations), corrected by Newton on F and t . (x - x_pred) = 0, so p may
turn back and come again. :func:`walked_rest` does so on the law smoothed at
:attr:`WalkSettings.eps` (there the switches are born and die smoothly): eps up at the stall, the
rest of the way in s, eps down, then the sharp law, as :func:`.homotopy.smoothed_rest`.
All counted in integration work (the meter) and in points walked, never in time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, Callable

import numpy as np

from ...errors import InputError
from ...scales import HELIO
from ..results import Attempt
from .shooting import SpatialProblem

__all__ = ["WalkSettings", "walk", "walked_rest"]


@dataclass(frozen=True)
class WalkSettings:
    """The tuning of the walk (work and points, never time).

    Parameters
    ----------
    eps : float
        The smoothing width the walk in s is made at (canonical; S is of the order of 1).
    step, max_step, min_step : float
        First, largest and smallest arclength step in (z, p) [-].
    newton_iter : int
        Newton iterations of one correction.
    max_points : int
        Steps tried at most in one leg (a step halved after a failed correction counts again).
    fd_step : float
        The central-difference step of dF/dp [-].
    """

    eps: float = 1e-2
    step: float = 0.02
    max_step: float = 0.2
    min_step: float = 1e-6
    newton_iter: int = 10
    max_points: int = 200
    fd_step: float = 1e-6


def _evaluate(make: Callable[[float], SpatialProblem], x: np.ndarray, h: float) -> tuple[Any, Any]:
    """(F, [dF/dz, dF/dp]) at x = (z, p); (None, None) where an integration failed."""
    z, p = x[:-1], float(x[-1])
    F, J, _ = make(p).evaluate(z)
    if F is None:
        return None, None
    hi, _, _ = make(p + h).evaluate(z, jacobian=False)
    lo, _, _ = make(p - h).evaluate(z, jacobian=False)
    if hi is None or lo is None:
        return None, None
    return F, np.column_stack([J, (hi - lo) / (2.0 * h)])


def _tangent(A: np.ndarray, t_old: np.ndarray) -> np.ndarray:
    """The unit null vector of A (n, n + 1), oriented along ``t_old``."""
    t = np.linalg.svd(A)[2][-1]
    return -t if float(t @ t_old) < 0.0 else t


def _correct(make: Callable[[float], SpatialProblem], xp: np.ndarray, t: np.ndarray,
             st: WalkSettings) -> tuple[np.ndarray | None, Any]:
    """Newton on (F, t . (x - xp)) from the prediction xp: (x, A) or (None, None)."""
    x = xp.copy()
    for _ in range(st.newton_iter):
        F, A = _evaluate(make, x, st.fd_step)
        if F is None:
            return None, None
        G = np.concatenate([F, [float(t @ (x - xp))]])
        if float(np.max(np.abs(G))) < 1e-10:
            return x, A
        dx = np.linalg.solve(np.vstack([A, t]), -G)
        if not np.all(np.isfinite(dx)) or float(np.max(np.abs(dx))) > 0.5:
            return None, None
        x = x + dx
    return None, None


def walk(make: Callable[[float], SpatialProblem], z0: np.ndarray, label: str, attempts: list, meter: Any,
         settings: WalkSettings = WalkSettings()) -> np.ndarray | None:
    """Follow the curve F(z; p) = 0 of make(p) from the solution ``z0`` at p = 0 to p = 1, through folds
    (module docstring); the point at p = 1 solved by Newton from the walk's two points about it.

    Parameters
    ----------
    make : callable
        p -> the problem at p (p may leave [0, 1] on the way).
    z0 : numpy.ndarray
        The solution at p = 0.
    label : str
        The leg's name in the attempts.
    attempts : list of Attempt
        Appended with the outcome.
    meter : WorkMeter
        The search's work meter.
    settings : WalkSettings
        The tuning.

    Returns
    -------
    numpy.ndarray or None
        The solution at p = 1, or None (the walk stalled, left the way, or spent its points or budget).
    """
    from .shooting import newton_solve

    st = settings
    x = np.concatenate([np.asarray(z0, float), [0.0]])
    F, A = _evaluate(make, x, st.fd_step)
    if F is None:
        return None
    e_p = np.zeros(x.size)
    e_p[-1] = 1.0
    t, ds, folds = _tangent(A, e_p), st.step, 0
    for point in range(st.max_points):
        if meter.spent > meter.max_work:
            return _failed(attempts, label, point, "work budget spent")
        xn, An = _correct(make, x + ds * t, t, st)
        if xn is None:
            ds *= 0.5
            if ds < st.min_step:
                return _failed(attempts, label, point, f"stalled at p = {x[-1]:.4f}")
            continue
        tn = _tangent(An, t)
        folds += int(tn[-1] * t[-1] < 0.0)
        if xn[-1] >= 1.0:        # the end between x and xn: Newton from the chord's point at p = 1
            w = (1.0 - x[-1]) / (xn[-1] - x[-1])
            prob = make(1.0)
            ok, z, norm, _ = newton_solve(prob, x[:-1] + w * (xn[:-1] - x[:-1]), 1e-10, 20)
            if not ok:
                return _failed(attempts, label, point, f"the end did not converge (|F| = {norm:.2g})")
            attempts.append(Attempt(label, True, True, 0.0, math.exp(z[6]) * HELIO.time, point + 1,
                                    f"verified; {folds} fold(s) passed"))
            return z
        if xn[-1] < -1.0:
            return _failed(attempts, label, point, "the curve left the way (p < -1)")
        x, t, ds = xn, tn, min(st.max_step, 1.5 * ds)
    return _failed(attempts, label, st.max_points, f"{st.max_points} points walked, at p = {x[-1]:.4f}")


def _failed(attempts: list, label: str, points: int, why: str) -> None:
    attempts.append(Attempt(label, False, False, math.inf, math.nan, points, f"arclength walk: {why}"))
    return None


def walked_rest(make: Callable[[float], SpatialProblem], s_cur: float, z_cur: np.ndarray, label: str,
                attempts: list, meter: Any, settings: WalkSettings = WalkSettings()) -> np.ndarray | None:
    """The rest of a stalled continuation walked on the smoothed law: eps up from
    :data:`.homotopy.EPS_MIN` to ``settings.eps`` at ``s_cur``, s from ``s_cur`` to 1, eps down again
    (each by :func:`walk`), then the sharp law (Newton, Levenberg-Marquardt, the multi-arc
    sharpening: as :func:`.homotopy.smoothed_rest`).

    Parameters
    ----------
    make : callable
        s -> the problem at s (sharp law).
    s_cur : float
        Where the continuation stalled.
    z_cur : numpy.ndarray
        The sharp solution there.
    label : str
        The stage's name.
    attempts : list of Attempt
        Appended with each leg's outcome.
    meter : WorkMeter
        The search's work meter.
    settings : WalkSettings
        The tuning.

    Returns
    -------
    numpy.ndarray or None
        The sharp solution at s = 1 (checked by :func:`.homotopy.light_accept`), or None; None at
        once for a law that cannot be smoothed.
    """
    from .homotopy import EPS_MIN, newton_lm, sharp_end

    try:
        make(s_cur).law.smoothed(settings.eps)
    except InputError:
        return None

    def smooth(s: float, eps: float) -> SpatialProblem:
        prob = make(s)
        return replace(prob, law=prob.law.smoothed(eps))

    eps, where = settings.eps, f"{label}: walked from {s_cur:.4f} of the way"
    z, ok, norm, it = newton_lm(smooth(s_cur, EPS_MIN), z_cur)
    if not ok:
        attempts.append(Attempt(where, False, False, norm, math.nan, it, "the smoothed law did not converge"))
    legs = ((lambda u: smooth(s_cur, EPS_MIN * (eps / EPS_MIN) ** u), f"eps {EPS_MIN:g} -> {eps:g}"),
            (lambda u: smooth(s_cur + u * (1.0 - s_cur), eps), f"eps = {eps:g}"),
            (lambda u: smooth(1.0, eps * (EPS_MIN / eps) ** u), f"eps {eps:g} -> {EPS_MIN:g}"))
    for leg, name in legs:
        if not ok:
            break
        z = walk(leg, z, f"{where}, {name}", attempts, meter, settings)
        ok = z is not None
    return sharp_end(make(1.0), smooth(1.0, EPS_MIN), z, where, attempts) if ok else None
