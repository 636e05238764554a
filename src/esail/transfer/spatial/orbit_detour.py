"""The detour of a plane-change walk past a kink of its family, on the law with its switch smoothed.

The walks of :mod:`.orbit_search` step in the arrival anomaly nu1 with the inclination free
(:class:`.orbit_search.FreeInclination`). Where a coast arc is born the bang-off shooting function
has a kink, the steps in nu1 collapse and the hops past it fail. The family of the law with the
thrust-coast switch smoothed (:meth:`.SpatialLaw.smoothed`) has no kink there: the stalled point is
solved on it, the smoothed family walked on in nu1 (its points kept, the trail), and the sharp law
solved again from the trail (Newton, then Levenberg-Marquardt); the walk goes on from there.

The detour is progressive, the second stage tried only where the first failed (so a kink that
the first passes gives the same walk as before the second was added):

1. the stalled point by Newton on the law smoothed with the first of
   :attr:`.WalkSettings.detour_eps` (1e-2), walked :attr:`.WalkSettings.detour_spans` on (0.5
   rad), the sharp law solved at the trail's end by Newton and Levenberg-Marquardt of
   2 x :attr:`.WalkSettings.newton_iter` and :attr:`.WalkSettings.jump_iter` iterations; the walk
   goes on with the step :attr:`.WalkSettings.detour_step`;
2. for each smoothing width in turn (1e-2, then 1e-3: closer to the sharp law, so its point is
   found where the wider one's is not), the stalled point solved by Newton, then Newton and
   Levenberg-Marquardt of :attr:`.WalkSettings.sharpen_iter` iterations from it and from the point
   before; the smoothed walk taken to each of :attr:`.WalkSettings.sharpen_at` past the stall in
   turn, and the sharp law solved there by those iterations. The walk goes on from the first that
   converges with the short step :attr:`.WalkSettings.sharpen_step`; a crossing of the target
   between two of this trail's points is solved on the sharp law (the half problem at the target,
   nu1 free) from the trail's Hermite curve.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from ...errors import InputError
from ..results import Attempt
from .shooting import newton_solve

__all__ = ["smoothed_detour"]

TOL = 1e-10


def _trail_crossings(walk: Any, trail: list, start: int, attempts: list[Attempt]) -> int:
    """Solve on the sharp law the crossings of the target between the trail's points from index
    ``start`` on; the number of brackets found."""
    from .orbit_search import _check_crossing

    brackets = 0
    for a, b in zip(trail[max(start - 1, 0):], trail[max(start, 1):]):
        if (a.w[10] - walk.arr.i) * (b.w[10] - walk.arr.i) <= 0.0 and a.w[10] != b.w[10]:
            brackets += 1
            _check_crossing(walk, a, b, attempts, refine=False)
    return brackets


def smoothed_detour(walk: Any, c: Any, attempts: list[Attempt]) -> bool:
    """Past a stalled step of a walk on the smoothed law (the module's two stages); the walk's
    cursor moved to the sharp law's point past the kink. Whether it got past.

    Parameters
    ----------
    walk : orbit_search._Walk
        The walk (problem, target, crossings found, budget, settings).
    c : orbit_search._Cursor
        Its cursor at the stalled point; moved on success.
    attempts : list of Attempt
        Appended with every crossing tried.

    Returns
    -------
    bool
        Whether the walk got past the kink.

    Notes
    -----
    Measured at 45 deg, 0.3 mm/s^2 (refined; antinode family): the steps collapse at
    nu1 = 32.586 (32.03 deg); Newton on the law smoothed with eps 1e-2 fails from the stalled
    point and so does Levenberg-Marquardt (60 iterations, from it and the point before), so the
    first stage fails. With eps 1e-3 Newton converges in 11 iterations, and the sharp law
    converges from the smoothed walk's first point, at nu1 = 32.599, where the hops from the
    tangent (32.596, 32.616, 32.686) had failed.
    """
    s = walk.settings
    if walk.spent():
        return False
    try:
        laws = [walk.law.smoothed(eps) for eps in s.detour_eps]
    except InputError:      # a law of more modes than one thrust mode and a coast
        return False
    if _first_stage(walk, replace(walk, law=laws[0], found=[], crossings=False), c, attempts):
        return True
    for law in laws:
        if walk.spent():
            return False
        if _second_stage(walk, replace(walk, law=law, found=[], crossings=False), c, attempts):
            return True
    return False


def _moved(walk: Any, c: Any, q: Any, h: float, brackets: int, attempts: list[Attempt]) -> bool:
    """The cursor moved to the sharp point q past the kink (the crossing between the stalled
    point and q solved, unless the trail bracketed one), its next step h."""
    from .orbit_search import _check_crossing

    if not brackets:
        _check_crossing(walk, c.cur, q, attempts)
    walk.top = max(walk.top, float(q.w[10]))
    c.prev, c.cur, c.h = None, q, h
    return True


def _first_stage(walk: Any, smooth: Any, c: Any, attempts: list[Attempt]) -> bool:
    """The stalled point by Newton on the smoothed law, walked the first of
    :attr:`.WalkSettings.detour_spans` on, the sharp law solved at the trail's end."""
    from .orbit_search import FreeInclination, _Cursor, _advance, _point, _solve_point

    s = walk.settings
    prob = FreeInclination(smooth.law, walk.a_nd, walk.arr, walk.kind, c.cur.nu, walk.meter)
    ok, w, _n, _it = newton_solve(prob, c.cur.w, TOL, 2 * s.newton_iter)
    p = _point(smooth, c.cur.nu, w) if ok else None
    if p is None:
        return False
    sc = _Cursor(p, None, s.detour_step, trail=[p])
    reached = _advance(smooth, sc, c.cur.nu + s.detour_spans[0], attempts) == "reached"
    q = _solve_point(walk, sc.cur.nu, sc.cur.w, 2 * s.newton_iter) if reached else None
    return q is not None and _moved(walk, c, q, s.detour_step, 0, attempts)


def _second_stage(walk: Any, smooth: Any, c: Any, attempts: list[Attempt]) -> bool:
    """The stalled point on the smoothed law by :func:`_smooth_start`, the smoothed walk to each
    of :attr:`.WalkSettings.sharpen_at` past it in turn and the sharp law solved there (the
    stronger iterations, from the trail's first point at or past it)."""
    from .orbit_search import _Cursor, _advance, _solve_point

    s = walk.settings
    p = _smooth_start(smooth, c)
    if p is None:
        return False
    sc = _Cursor(p, None, s.detour_step, trail=[p])
    brackets, tried = 0, set()
    for offset in s.sharpen_at:
        n_before = len(sc.trail)
        reached = _advance(smooth, sc, c.cur.nu + offset, attempts) == "reached"
        brackets += _trail_crossings(walk, sc.trail, n_before, attempts)
        q = next((x for x in sc.trail if x.nu >= c.cur.nu + offset - 1e-9), sc.trail[-1])
        if id(q) not in tried and q.nu > c.cur.nu and not walk.spent():
            tried.add(id(q))
            r = _solve_point(walk, q.nu, q.w, s.sharpen_iter[0], s.sharpen_iter[1])
            if r is not None:
                return _moved(walk, c, r, s.sharpen_step, brackets, attempts)
        if not reached or walk.spent():
            return False
    return False


def _smooth_start(smooth: Any, c: Any) -> Any:
    """The stalled point on the smoothed law: Newton from the sharp law's point, then (where that
    fails) Newton and Levenberg-Marquardt with the stronger iterations from it and from the point
    before it; None where none converges."""
    from .orbit_search import FreeInclination, _point, _solve_point

    s = smooth.settings
    prob = FreeInclination(smooth.law, smooth.a_nd, smooth.arr, smooth.kind, c.cur.nu, smooth.meter)
    ok, w, _n, _it = newton_solve(prob, c.cur.w, TOL, 2 * s.newton_iter)
    p = _point(smooth, c.cur.nu, w) if ok else None
    for q in (c.cur, c.prev):
        if p is not None or q is None or smooth.spent():
            break
        p = _solve_point(smooth, q.nu, q.w, s.sharpen_iter[0], s.sharpen_iter[1])
    return p
