"""The rest of a plane-change walk on the smoothed law, where the sharp law's kinks are dense.

At a low a_c a steep plane change lasts tens of revolutions, with two coast arcs or more per
revolution, and the sharp (bang-off) law's family in nu1 is piecewise smooth on very short pieces:
a coast arc is born or dies every few hundredths of a radian. The walks of :mod:`.orbit_search`
then stall at every piece's end, and each detour of :mod:`.orbit_detour` gets a few hundredths of
a radian on. On the law with its thrust-coast switch smoothed (:meth:`.SpatialLaw.smoothed`) the
family is smooth but for genuine folds, so here the walk goes on there by pseudo-arclength
(:func:`.family_arclength.arclength_walk`: measured, the steps in nu1 stall on the smoothed law
too, where the family turns steeply in nu1); each crossing of the target inclination is solved on
the smoothed law (the half problem at the target, nu1 free), the smoothing width continued down
to :data:`EPS_SHARP` at the target (a geometric ladder of widths, Newton from the last, the step
halved where it fails), the sharp
law solved from there (Newton, Levenberg-Marquardt, then the multi-arc sharpening of
:mod:`.sharpen` with the smoothed extremal's switches as unknowns), and the sharp root unfolded
and verified on the full problem as every crossing is (:func:`.orbit_search.solve_crossing`).
This is the smoothing homotopy of Bertrand & Epenoy (2002), taken along the family first and down
in eps at the target only.

Measured at 0.3 mm/s^2 (refined; antinode family): the sharp walk toward 60 or 90 deg stalls at
nu1 = 45.093 (44.3 deg), 45.275, 45.300 and 45.321 (56.4 deg), the last three detours each
getting 0.02-0.03 rad on; the smoothed walk (eps 1e-3) starts at nu1 = 45.342 (56.73 deg) after
4.30e7 work units. Its family folds in the inclination too (63.45 deg at nu1 = 45.39, back to
59.6 deg at nu1 = 45.11, then up again) and crosses 60 deg at nu1 = 45.433, where the crossing
solved on the sharp law is the 9125.97-day extremal the sharp arclength found (1.1e5 work units
for the eps ladder and the sharp solve). Along the tangent its steps shrank to about 1e-3 in
(w, nu1) from 74 deg on (75.17 deg after 6.57e7 units in all); along the quadratic through the
last three points (:attr:`.ArcSettings.quadratic`) it goes from the stall at nu1 = 45.300
(55.2 deg) to the 90-deg crossing at nu1 = 45.0996 in 2.33e7 units (662 s of CPU at load 3):
there the sharp half problem converges (14611.68 days, |F| 4.8e-11) but its unfolding leaves a
boundary residual of 4.5e-5 on the full problem that the 6-iteration polish does not remove
(:func:`plain_polish` does: the crossing verifies, 14611.6725 days).
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from ...errors import InputError
from ..results import Attempt
from .shooting import newton_solve

__all__ = ["past_kinks", "smoothed_walk", "sharp_crossing", "plain_polish", "EPS_SHARP", "CRAWL", "CRAWL_DETOURS",
           "WALK_EPS"]

TOL = 1e-10
#: The smallest smoothing width of the continuation down in eps at the target; the sharp law is
#: solved from there.
EPS_SHARP = 1e-5
#: The smallest ratio of one step of the continuation down in eps (log-eps steps halved on failure).
MIN_LOG_STEP = 1.0 / 64.0
#: The points of the smoothed walk's pseudo-arclength at most (measured at 0.3 mm/s^2 toward
#: 90 deg: 540 points from 56.7 to 75.2 deg, the family folding once in the inclination).
ARC_POINTS = 2000
#: A detour crawls when the walk stalls again less than this far [rad in nu1] past its stall.
CRAWL = 0.05
#: After this many crawling detours in a row the walk goes on on the smoothed law.
CRAWL_DETOURS = 3
#: Newton iterations at most of :func:`plain_polish` (measured: 9 at the 90-deg crossing).
POLISH_ITER = 20
#: Steps at most of :func:`plain_polish` on the plain propagator's residual (measured: 1 there).
PLAIN_STEPS = 3
#: The smoothing widths of the smoothed walk, tried in turn where the stalled point has no root.
WALK_EPS = (1e-3, 1e-2)


def past_kinks(walk: Any, c: Any, nu_end: float, attempts: list[Attempt]) -> str:
    """On from the walk's stalled cursor: detours past single kinks (:func:`.orbit_detour.smoothed_detour`,
    at most :attr:`.WalkSettings.detours`), each followed by the sharp walk; after
    :data:`CRAWL_DETOURS` detours in a row that each got less than :data:`CRAWL` on, the rest on
    the smoothed law (:func:`smoothed_walk`, each of :data:`WALK_EPS` in turn where the one before
    found no point at the stall). Why the walk ended: "stalled" where it is to go on by the sharp
    law's pseudo-arclength (also where the smoothed walk stalled or stopped at a crossing it could
    not solve on the sharp law, before any new verified crossing).

    Parameters
    ----------
    walk : orbit_search._Walk
        The walk.
    c : orbit_search._Cursor
        Its cursor at the stalled point; moved by the detours.
    nu_end : float
        Where the walk ends in nu1 [rad].
    attempts : list of Attempt
        Appended with every crossing tried.

    Returns
    -------
    str
        "stalled", "done", "spent", "reached", or the smoothed walk's account.
    """
    from .orbit_detour import smoothed_detour
    from .orbit_search import _advance

    why, detours, crawls = "stalled", 0, 0
    while why == "stalled" and crawls < CRAWL_DETOURS and detours < walk.settings.detours:
        stall = c.cur.nu
        if not smoothed_detour(walk, c, attempts):
            return why
        detours += 1            # past a kink on the smoothed law, then on in nu1
        why = _advance(walk, c, nu_end, attempts)
        crawls = crawls + 1 if c.cur.nu - stall < CRAWL else 0
    if why != "stalled" or crawls < CRAWL_DETOURS:
        return why
    n_found = len(walk.found)
    for eps in WALK_EPS:
        account = smoothed_walk(walk, c, attempts, eps)
        if not account.startswith("no smoothed point"):      # no new crossing: the sharp arclength
            ended = account.endswith("stalled") or account.endswith("stopped at a crossing")
            return "stalled" if ended and len(walk.found) == n_found else account
    return why


def smoothed_walk(walk: Any, c: Any, attempts: list[Attempt], eps: float) -> str:
    """Walk the family on from the walk's stalled cursor on the law smoothed with ``eps``, by
    pseudo-arclength (:func:`.family_arclength.arclength_walk`, at most :data:`ARC_POINTS`
    points), solving each crossing of the target on the sharp law (:func:`sharp_crossing`), until
    past the target and slower than the best crossing by the walk's overshoot.

    Parameters
    ----------
    walk : orbit_search._Walk
        The walk (problem, target, crossings found, budget, settings).
    c : orbit_search._Cursor
        Its cursor at the stalled point (not moved).
    attempts : list of Attempt
        Appended with every crossing tried.
    eps : float
        The smoothing width (canonical, :meth:`.SpatialLaw.smoothed`).

    Returns
    -------
    str
        Why the smoothed walk ended: "no smoothed point at the stall", or an account that ends
        with the arclength walk's "done", "stalled", "spent", "points walked" or "stopped at a
        crossing" (the first crossing whose sharp extremal was not found or not verified: the
        caller goes on by the sharp law's arclength from its stall, as without the smoothed walk).

    Notes
    -----
    Measured at 90 deg, 0.3 mm/s^2 (refined; antinode family), from the sharp walk's stall at
    nu1 = 45.300 (55.2 deg): on the law smoothed with eps 1e-3 the steps in nu1 stall too, after
    0.02 rad, while the pseudo-arclength goes on (55.2 to 59.2 deg in 1.4e6 work units). Raising
    eps to 1e-2 at a fixed nu1 there (75.17 deg) fails at the first step (1.6e-3).
    """
    from .family_arclength import ArcSettings, arclength_walk
    from .orbit_detour import _smooth_start

    try:
        smooth = replace(walk, law=walk.law.smoothed(eps), found=[], crossings=False)
    except InputError:      # a law of more modes than one thrust mode and a coast
        return "the law cannot be smoothed"
    p = _smooth_start(smooth, c)
    if p is None:
        return "no smoothed point at the stall"

    def crossing(xa: np.ndarray, xb: np.ndarray) -> bool:       # stop where one fails
        if (xa[10] - walk.arr.i) * (xb[10] - walk.arr.i) > 0.0 or xa[10] == xb[10]:
            return False
        x = xa + (walk.arr.i - xa[10]) / (xb[10] - xa[10]) * (xb - xa)
        good = sharp_crossing(walk, smooth, float(x[11]), x[:11], attempts)
        smooth.best = walk.best
        return not good

    why = arclength_walk(smooth, p, attempts, ArcSettings(max_points=ARC_POINTS, quadratic=True), crossing)
    walk.top = max(walk.top, smooth.top)
    return f"on the law smoothed with eps {eps:g} from nu1 = {c.cur.nu:.4g} by arclength: {why}"


def sharp_crossing(walk: Any, smooth: Any, nu: float, w: np.ndarray, attempts: list[Attempt]) -> bool:
    """The crossing of the target near (nu, w) of the smoothed family, on the sharp law: solved on
    the smoothed law at the target (nu1 free), eps continued down to :data:`EPS_SHARP`, the sharp
    law solved, unfolded and verified (:func:`.orbit_search.solve_crossing`). Whether a verified
    crossing was found.

    Parameters
    ----------
    walk : orbit_search._Walk
        The sharp walk (its crossings found are appended).
    smooth : orbit_search._Walk
        The smoothed walk (its law's eps is the ladder's top).
    nu : float
        The guess of the crossing's nu1 [rad].
    w : numpy.ndarray
        The guess of its unknowns (11: the last, the inclination, unused).
    attempts : list of Attempt
        Appended with the outcome.

    Returns
    -------
    bool
        Whether the crossing converged and was verified.
    """
    from . import symmetric as sym
    from .orbit_search import solve_crossing

    target, eps_top = walk.arr.i, _eps_of(smooth.law)

    def half(eps: float | None) -> Any:
        law = walk.law if eps is None else walk.law.smoothed(eps)
        return sym.half_problem(law, walk.a_nd, walk.arr, target, walk.kind, walk.meter, full_norm=True)

    label = f"walk along the {walk.kind} family on the smoothed law, crossing at nu1 = {nu:.4g}"
    ok, z, norm, _it = newton_solve(half(eps_top), np.concatenate([w[:10], [nu]]), TOL, 12)
    if not ok:
        attempts.append(Attempt(label, False, False, norm, math.nan, 0, f"smoothed: not converged (|F| = {norm:.3g})"))
        return False
    z, eps = _eps_down(half, z, eps_top, walk)
    if z is None:
        attempts.append(Attempt(label, False, False, math.inf, math.nan, 0, f"eps continuation stalled at {eps:.3g}"))
        return False
    zs, why = _sharp(half, z, walk)
    if zs is None:
        attempts.append(Attempt(label, False, False, math.inf, math.nan, 0, f"eps {EPS_SHARP:g}, then sharp: {why}"))
        return False
    n_found = len(walk.found)
    solve_crossing(walk, float(zs[10]), np.concatenate([zs[:10], [target]]), attempts)
    return len(walk.found) > n_found


def _eps_of(law: Any) -> float:
    """The smoothing width of a smoothed law (:meth:`.SpatialLaw.smoothed` keeps it in its one
    mode's ``k0_p``)."""
    return float(law.modes[0].k0_p)


def _eps_down(half: Any, z: np.ndarray, eps_top: float, walk: Any) -> tuple[np.ndarray | None, float]:
    """eps continued from ``eps_top`` down to :data:`EPS_SHARP` at the target by Newton from the
    last root (steps in log eps, halved on failure, grown by 1.5 on success): (root, eps) or
    (None, the eps reached)."""
    span = math.log(EPS_SHARP / eps_top)
    u, h, prev = 0.0, 0.25, None
    while u < 1.0:
        if walk.spent():
            return None, eps_top * math.exp(u * span)
        un = min(1.0, u + h)
        pred = z if prev is None else z + (z - prev[1]) * (un - u) / (u - prev[0])
        ok, zn, _n, _it = newton_solve(half(eps_top * math.exp(un * span)), pred, TOL, 10)
        if ok:
            prev, u, z, h = (u, z), un, zn, min(0.5, 1.5 * h)
            continue
        h *= 0.5
        if h < MIN_LOG_STEP:
            return None, eps_top * math.exp(u * span)
    return z, EPS_SHARP


def _sharp(half: Any, z: np.ndarray, walk: Any) -> tuple[np.ndarray | None, str]:
    """The sharp law's root at the target from the smoothed one at :data:`EPS_SHARP`: Newton,
    Levenberg-Marquardt, then the multi-arc sharpening; (root, "") or (None, why)."""
    from ..shooting import lm_solve
    from .sharpen import sharpen

    sharp = half(None)
    ok, zs, _n, _it = newton_solve(sharp, z, TOL, 20)
    if ok:
        return zs, ""
    res = lm_solve(sharp, z, tol=TOL, max_iter=60, max_step=sharp.max_step, work_limit=walk.meter.max_work)
    if res.success:
        return res.z, ""
    mult = sharpen(sharp, half(EPS_SHARP), z)
    return (mult.z, "") if mult.success else (None, mult.message)


def plain_polish(full: Any, z0: np.ndarray, note: str) -> tuple[bool, np.ndarray, str]:
    """The fallback of :func:`.orbit_search._verify` where its polish leaves a boundary residual:
    Newton on the full problem (:data:`POLISH_ITER` iterations at most), then at most
    :data:`PLAIN_STEPS` Newton steps on the residual of the propagator without the tangents (the
    one :func:`.verify.accept` checks), each with the Jacobian of the one with them, until
    ``accept`` verifies. On a long arc the two propagators' step sequences differ, and so do
    their residuals by more than :data:`.verify.RESIDUAL_TOL`.

    Measured at the 90-deg crossing of the plane change at 0.3 mm/s^2 (refined; 33 revolutions,
    14611.67 days): the unfolded half root leaves 4.46e-5 (the arrival's match and transversality;
    the same at rtol 1e-11 and 1e-13, so not integration error); the full Jacobian's condition is
    7.8e8 (singular values 6.7e6 to 8.6e-3). Newton reaches 3.6e-10 in 6 iterations and 4.1e-11
    in 9, 1.0e-9 from the start, but there the plain residual is 6.1e-8; one step on it gives
    1.9e-9 and the crossing verifies (H, structure), the flight time unchanged to 4e-14, for
    7.8e4 work units (1 s of CPU) in all. Levenberg-Marquardt (60 iterations, weak or relative
    damping) and Newton with its steps scaled by 0.5 or 0.25 (40 iterations) stop at 1e-10 to
    5e-8 on the tangent propagator's residual. Since the lead-in legs of session 11
    (:func:`~esail.core.propagate.lead_in_edges`) Newton no longer reaches TOL there: 4.1e-10 after
    12 iterations, 1.3e-9 after 20 (the plain residual 6.4e-8, as before); so the plain steps start
    from any Newton end below :data:`.verify.RESIDUAL_TOL`, and ``accept`` still decides.

    Parameters
    ----------
    full : SpatialProblem
        The full problem.
    z0 : numpy.ndarray
        The unfolded root.
    note : str
        Why it was not verified so far.

    Returns
    -------
    tuple
        (verified, the unknowns (``z0`` where not verified), note).
    """
    from .verify import RESIDUAL_TOL, accept

    ok, z, n, _it = newton_solve(full, z0, TOL, POLISH_ITER)
    if not (ok or n < RESIDUAL_TOL):    # short of TOL, but where the plain steps can still verify
        return False, z0, note
    for _ in range(PLAIN_STEPS):
        good, note = accept(full, z)
        if good:
            return True, z, note
        spent = full.meter is not None and full.meter.spent > full.meter.max_work
        if spent or not note.startswith("boundary residual"):
            break
        F = full.evaluate(z, jacobian=False)[0]
        J = full.evaluate(z)[1]
        if F is None or J is None:
            break
        z = full.clip(z + np.linalg.lstsq(J, -F, rcond=None)[0])
    good, note = accept(full, z)
    return (True, z, note) if good else (False, z0, note)
