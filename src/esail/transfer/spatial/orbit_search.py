"""The pure plane change between circular orbits of one size: walks along the symmetric families.

A plane change of a few degrees is a short transfer, and the symmetric half problem
(:mod:`.symmetric`) solves it from Edelbaum-like guesses. A steep one, or one at a low a_c, is a
many-revolution spiral that no guess reaches. It is reached by following a family of symmetric
extremals from a short transfer at a small inclination up to the target's.

The parameter of the walk is the arrival anomaly nu1 of the half problem, with the relative
inclination an unknown (:class:`FreeInclination`): measured at 0.3 mm/s^2 the flight time and
the inclination are not monotone along a family (it snakes: each fold adds half a revolution
to the half arc, and 3 to 5 branches cross one inclination), but nu1 grows monotonically along
it. The walk steps in nu1 (secant predictor, Newton); where the inclination crosses the target's,
the crossing is solved at the target (the half problem, nu1 free), unfolded and verified on the
full problem, and the shortest crossing is kept.

Walked step by step, a turn of nu1 costs some 80 Newton solves at 0.3 mm/s^2, and each solve's
integration grows with the flight time, so the work to the target grows as the square of the
revolutions: the default budget of a pure plane change grows so (:func:`plane_change_budget`), and
the antinode family, which crosses the steep targets at 0.3 mm/s^2, spends most of it (the node
family keeps :attr:`WalkSettings.family_work`). Where a coast arc is born the family has a kink;
the walk detours past it on the smoothed law (:mod:`.orbit_detour`), and where the detours crawl
(dense kinks, tens of revolutions) goes on on the smoothed law (:mod:`.orbit_smooth_walk`).

At a low a_c and a steep inclination nu1 is not monotone after all: measured at 0.5 mm/s^2, the
node family folds in nu1 at 20.275 rad, 38.3 deg (di/dnu1 = 115 and growing), and the 45 deg
crossing lies just behind the fold (nu1 = 20.26). Where the steps in nu1 collapse and the hops
fail, the walk goes on by pseudo-arclength (:mod:`.family_arclength`). The hops past a kink
start from the tangent (the cubic Hermite curve extrapolated from the last, collapsed step, ten
of its lengths ahead, was far off) and try Newton before Levenberg-Marquardt.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...constants import DEG
from ...scales import HELIO
from ..results import Attempt
from ..work import WorkMeter
from . import symmetric as sym
from .laws import SpatialLaw
from .orbits import Orbit
from .shooting import SpatialProblem, newton_solve

__all__ = ["WalkSettings", "FreeInclination", "plane_change_search", "edelbaum_time", "plane_change_budget"]

TOL = 1e-10
BUDGET_REVS = 11.0      # Edelbaum's revolutions up to which a plane change gets the base budget
BUDGET_FACTOR = 5.0     # the largest growth of the default budget


@dataclass(frozen=True)
class WalkSettings:
    """The tuning of the walks along the symmetric families (all in work, none in time).

    Parameters
    ----------
    step, max_step, min_step : float
        First, largest and smallest step of the walk in nu1 [rad].
    newton_iter : int
        Newton iterations per step, where the chord iteration failed.
    chord_iter : int
        Iterations of the chord (Broyden) iteration per step.
    jumps : tuple of float
        The hops in nu1 [rad] tried past a point where the steps collapse.
    jump_iter : int
        Levenberg-Marquardt iterations per hop.
    max_turns : int
        Turns of nu1 walked at most.
    overshoot : float
        The walk stops once the flight time exceeds the best crossing's by this fraction.
    start_incl : float
        The inclination of the short transfer each walk starts from [rad].
    walk_above_revs : float
        Walk only when Edelbaum's time exceeds this many revolutions or no symmetric start converged
        at the target (a short plane change is the symmetric start's).
    direct_below_revs : float
        Try the symmetric starts at the target only below this many revolutions (measured: none
        converges from its guesses at 45 deg, 1 mm/s^2, 3.9 revolutions, and they cost 2e6 work).
    detour_eps : tuple of float
        The smoothing widths (canonical, :meth:`SpatialLaw.smoothed`) of the detour past a stalled
        step (:func:`.orbit_detour.smoothed_detour`): the first stage's, then the second's in turn.
    detour_spans : tuple of float
        The length in nu1 [rad] of the first stage's smoothed walk (the first entry).
    sharpen_at : tuple of float
        The distances in nu1 [rad] past the stalled point where the second stage solves the
        sharp law again, in turn.
    family_work : float
        The work kept for the node family, which the antinode family's walk leaves (the node
        family spends at most twice this) [work units]: measured at 0.3 mm/s^2, the antinode
        family crosses 45 to 90 deg and the node family stalls at a fold first.
    detours : int
        Detours at most per walk.
    detour_step : float
        The first step in nu1 [rad] on the detour, and after the detour's first stage.
    sharpen_iter : tuple of int
        Newton and Levenberg-Marquardt iterations of the detour's second stage.
    sharpen_step : float
        The first step in nu1 [rad] after the detour's second stage.
    """

    step: float = 0.1
    max_step: float = 0.5
    min_step: float = 1e-3
    newton_iter: int = 8
    chord_iter: int = 12
    jumps: tuple = (0.01, 0.03, 0.1)
    jump_iter: int = 30
    max_turns: int = 40
    overshoot: float = 0.1
    start_incl: float = 3.0 * DEG
    walk_above_revs: float = 1.25
    direct_below_revs: float = 2.5
    family_work: float = 1e7
    detour_eps: tuple = (1e-2, 1e-3)
    detour_spans: tuple = (0.5,)
    sharpen_at: tuple = (0.01, 0.1, 0.3, 0.6, 1.0)
    detours: int = 8
    detour_step: float = 0.1
    sharpen_iter: tuple = (20, 60)
    sharpen_step: float = 0.02


def edelbaum_time(law: SpatialLaw, a_nd: float, radius: float, incl: float) -> float:
    """Edelbaum's many-revolution time of a plane change, (pi/2) v i / a_perp, canonical, with
    a_perp the law's largest thrust across the Sun line (Edelbaum 1961).

    Parameters
    ----------
    law : SpatialLaw
        The law.
    a_nd : float
        a_c r_E^n, canonical.
    radius : float
        Orbit radius, canonical.
    incl : float
        Plane change [rad].

    Returns
    -------
    float
        The time, canonical.
    """
    a_perp = max(law.transverse_max, 0.05) * a_nd / radius ** law.exponent
    return 0.5 * math.pi * radius ** -0.5 * incl / a_perp


def plane_change_budget(law: SpatialLaw, a_nd: float, departure: Any, arrival: Any, base: float) -> float:
    """The default work budget of a cold start: ``base``, and for a pure plane change (a free
    phase on a circle to a free phase on an inclined circle of the same size) of more than
    :data:`BUDGET_REVS` of Edelbaum's revolutions (:func:`edelbaum_time`), ``base`` times
    (revolutions / :data:`BUDGET_REVS`) squared, at most :data:`BUDGET_FACTOR` times ``base``.
    A walk's steps along a family grow with its turns in nu1, and each step's integration with
    the flight time, so the work to the target grows as the square of the revolutions.

    Parameters
    ----------
    law : SpatialLaw
        The law.
    a_nd : float
        a_c r_E^n, canonical.
    departure, arrival : Any
        The boundaries (:class:`.OrbitDeparture`, :class:`.OrbitArrival` or others).
    base : float
        The default budget of other transfers [work units].

    Returns
    -------
    float
        The budget [work units].
    """
    from .boundary import OrbitArrival, OrbitDeparture

    if not (isinstance(departure, OrbitDeparture) and isinstance(arrival, OrbitArrival) and departure.nu is None):
        return base
    dep, arr = departure.orbit, arrival.orbit
    if dep.e != 0.0 or arr.e != 0.0 or abs(arr.a / dep.a - 1.0) > 1e-12:
        return base
    incl = math.acos(min(max(float(dep.normal @ arr.normal), -1.0), 1.0))
    radius = dep.a / HELIO.length
    revs = edelbaum_time(law, a_nd, radius, incl) * radius ** -1.5 / (2.0 * math.pi)
    return base * min(max(revs / BUDGET_REVS, 1.0) ** 2, BUDGET_FACTOR)


class FreeInclination:
    """The half problem of a plane change with the arrival anomaly ``nu1`` fixed and the relative
    inclination unknown: unknowns w = (q (3), lam_mid (6), ln tau, i); the derivative of the
    residual in i by a forward difference (one plain propagation).

    Parameters
    ----------
    law : SpatialLaw
        The law.
    a_nd : float
        a_c r_E^n, canonical.
    arr : Orbit
        The arrival orbit in the departure's frame (its inclination unused).
    kind : str
        One of :data:`.symmetric.KINDS`.
    nu1 : float
        The arrival anomaly [rad].
    meter : WorkMeter
        The work meter.
    """

    nd = 3
    n_unknown = 11
    max_step = (0.5,) * 3 + (1.0,) * 6 + (0.25, 0.05)

    def __init__(self, law: SpatialLaw, a_nd: float, arr: Orbit, kind: str, nu1: float, meter: WorkMeter) -> None:
        self.law, self.a_nd, self.arr, self.kind, self.nu1, self.meter = law, a_nd, arr, kind, nu1, meter
        self.nfev = 0

    def half(self, incl: float) -> SpatialProblem:
        """The half problem at inclination ``incl`` (|lam| = 1 at mid-flight)."""
        return sym.half_problem(self.law, self.a_nd, self.arr, incl, self.kind, self.meter, full_norm=True)

    def clip(self, w: np.ndarray) -> np.ndarray:
        """ln tau and i kept in range."""
        w = np.array(w, dtype=float)
        w[9] = min(max(w[9], -8.0), 7.0)
        w[10] = min(max(w[10], 1e-4), math.pi - 1e-4)
        return w

    def evaluate(self, w: np.ndarray, jacobian: bool = True) -> tuple[Any, Any, Any]:
        """(F, J, extremal) at w; F None when the integration failed."""
        self.nfev += 1
        z = np.concatenate([w[:10], [self.nu1]])
        F, J, ex = self.half(w[10]).evaluate(z, jacobian)
        if F is None or not jacobian:
            return F, J, ex
        h = 1e-7
        Fp, _, _ = self.half(w[10] + h).evaluate(z, jacobian=False)
        if Fp is None:
            return None, None, ex
        self.dF_dnu1 = J[:, 10].copy()
        return F, np.hstack([J[:, :10], ((Fp - F) / h)[:, None]]), ex


@dataclass
class _Walk:
    """One walk: the problem's data, the target, the crossings found, the work it may spend."""

    law: SpatialLaw
    a_nd: float
    arr: Orbit
    kind: str
    meter: WorkMeter
    settings: WalkSettings
    full: SpatialProblem
    found: list
    best: float = math.inf
    cap: float = math.inf
    top: float = 0.0
    crossings: bool = True      # solve the crossings of the target (not on a smoothed detour)

    def spent(self) -> bool:
        return self.meter.spent > min(self.meter.max_work, self.cap)

    def tof(self, w: np.ndarray) -> float:
        return 2.0 * math.exp(w[9])

    def done(self, w: np.ndarray) -> bool:
        """Past the target and slower than the best crossing by the overshoot."""
        return w[10] > self.arr.i and self.tof(w) > (1.0 + self.settings.overshoot) * self.best


def plane_change_search(law: SpatialLaw, a_nd: float, arr: Orbit, meter: WorkMeter, attempts: list[Attempt],
                        full: SpatialProblem, settings: WalkSettings = WalkSettings()) -> list[tuple[float, str, np.ndarray]]:
    """The verified extremals of a pure plane change (1 au circle to 1 au circle inclined ``arr.i``,
    any radius), as (t1, label, full unknowns), shortest first: the symmetric starts at the
    target, and for a many-revolution change the crossings of the walks along both families.

    Parameters
    ----------
    law : SpatialLaw
        The law.
    a_nd : float
        a_c r_E^n, canonical.
    arr : Orbit
        The circular arrival orbit in the departure's frame.
    meter : WorkMeter
        The work meter.
    attempts : list of Attempt
        Appended with every start and walk.
    full : SpatialProblem
        The full problem (free phases at both ends).
    settings : WalkSettings
        The walks' tuning.

    Returns
    -------
    list
        Sorted by flight time (empty when nothing converged).
    """
    radius = arr.a / HELIO.length
    revs = edelbaum_time(law, a_nd, radius, arr.i) * radius ** -1.5 / (2.0 * math.pi)
    out = []
    if revs <= settings.direct_below_revs:
        out = list(sym.symmetric_candidates(law, a_nd, arr, meter, attempts, full))
    if out and revs <= settings.walk_above_revs:
        return out
    for j, kind in enumerate(sym.KINDS):      # each family its share of what is left of the budget
        if meter.spent > meter.max_work:
            break
        cap = meter.spent + _share(meter.max_work - meter.spent, j, settings.family_work)
        walk = _Walk(law, a_nd, arr, kind, meter, settings, full, out, min((e[0] for e in out), default=math.inf),
                     cap=cap)
        _walk_family(walk, attempts)
    return sorted(out, key=lambda e: e[0])


def _share(left: float, j: int, reserve: float) -> float:
    """The work family ``j`` of two may spend of the ``left`` of the budget: the first, half of it
    or all but ``reserve``, the larger; the second, what is left, at most twice ``reserve`` (a
    budget of up to twice ``reserve`` is shared as halves, the second family getting what the
    first left)."""
    return max(0.5 * left, left - reserve) if j == 0 else min(left, 2.0 * reserve)


# --------------------------------------------------------------------------------------------
# One walk
# --------------------------------------------------------------------------------------------

_ANTINODE_GUESSES = ((1.6, 1.0, 1.0), (2.0, 1.0, 1.0), (2.0, 1.1, 1.0), (2.5, 1.1, 1.0))
_NODE_GUESSES = ((4.0, 1.25, 1.0), (3.4, 1.1, 1.0), (3.4, 1.25, -1.0))     # (tau, rho, primer sign)


def _sub_meter(meter: WorkMeter, cap: float) -> WorkMeter:
    """A meter for one attempt: at most ``cap`` of what is left of ``meter``'s budget."""
    import time

    sub = WorkMeter(min(cap, max(meter.max_work - meter.spent, 0.0)), max(meter.deadline - time.perf_counter(), 0.0))
    return sub


def _start(walk: _Walk) -> tuple[float, np.ndarray, float] | None:
    """A short symmetric transfer at a small inclination: (nu1, w, its inclination), or None.

    The antinode kind starts at :attr:`WalkSettings.start_incl` at every a_c of the grid; the node
    kind has no short transfer there above 0.5 mm/s^2 (measured), so it tries 10 and 20 deg too."""
    radius = walk.arr.a / HELIO.length
    fixed = _ANTINODE_GUESSES if walk.kind == "antinode" else _NODE_GUESSES
    ladder = (walk.settings.start_incl,) if walk.kind == "antinode" else (walk.settings.start_incl, 10 * DEG, 20 * DEG)
    for incl in sorted({min(walk.arr.i, x) for x in ladder}):
        tau_e = 0.5 * edelbaum_time(walk.law, walk.a_nd, radius, incl)
        rho_e = min(1.0 + 1.45 * incl, 2.0)
        for tau, rho, sign in fixed + ((tau_e, rho_e, 1.0), (tau_e, 1.2, 1.0), (max(tau_e, fixed[0][0]), 1.0, 1.0)):
            if walk.spent():
                return None
            sub = _sub_meter(walk.meter, 2e5)
            half = sym.half_problem(walk.law, walk.a_nd, walk.arr, incl, walk.kind, sub)
            ok, z, _n, _it = newton_solve(half, sym.half_guess(walk.kind, incl, walk.arr, rho, tau, 3.0, sign), TOL, 20)
            walk.meter.charge(sub.spent)
            if ok:
                lam = z[3:9] / np.linalg.norm(z[3:9])
                return float(z[10]), np.concatenate([z[:3], lam, [z[9], incl]]), incl
    return None


@dataclass
class _Point:
    """A point of a family: nu1, the unknowns w, the Jacobian there and the tangent dw/dnu1."""

    nu: float
    w: np.ndarray
    J: np.ndarray
    t: np.ndarray


def _point(walk: _Walk, nu: float, w: np.ndarray) -> _Point | None:
    """The point at (nu, w) with its Jacobian and tangent (one evaluation with the tangents)."""
    prob = FreeInclination(walk.law, walk.a_nd, walk.arr, walk.kind, nu, walk.meter)
    F, J, _ = prob.evaluate(w)
    if F is None:
        return None
    return _Point(nu, w, J, -np.linalg.lstsq(J, prob.dF_dnu1, rcond=None)[0])


def _hermite(a: _Point, b: _Point, nu: float) -> np.ndarray:
    """The cubic Hermite curve through a and b (values and tangents) at nu (inside or beyond)."""
    h = b.nu - a.nu
    s = (nu - a.nu) / h
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    return h00 * a.w + h10 * h * a.t + h01 * b.w + h11 * h * b.t


def _chord(prob: FreeInclination, w0: np.ndarray, B: np.ndarray, max_iter: int) -> tuple[bool, np.ndarray, int]:
    """Newton's iteration with the Jacobian of the last point, updated by Broyden's rank-one rule:
    each iteration one plain propagation instead of one with the tangents (ten times the work)."""
    w = prob.clip(w0)
    F = prob.evaluate(w, jacobian=False)[0]
    if F is None:
        return False, w, 0
    B = np.array(B, dtype=float)
    lim = np.array(prob.max_step)
    norm = float(np.max(np.abs(F)))
    for it in range(1, max_iter + 1):
        if norm < TOL:
            return True, w, it - 1
        if prob.meter is not None and prob.meter.spent > prob.meter.max_work:
            break
        dw = -np.linalg.lstsq(B, F, rcond=None)[0]
        dw /= max(1.0, float(np.max(np.abs(dw) / lim)))
        wn = prob.clip(w + dw)
        Fn = prob.evaluate(wn, jacobian=False)[0]
        if Fn is None or float(np.max(np.abs(Fn))) > 10.0 * norm:
            break
        step = wn - w
        B += np.outer(Fn - F - B @ step, step) / float(step @ step)
        w, F, norm = wn, Fn, float(np.max(np.abs(Fn)))
    return norm < TOL, w, max_iter


@dataclass
class _Cursor:
    """The walk's last two points and its step in nu1."""

    cur: _Point
    prev: _Point | None
    h: float
    trail: list | None = None       # every point walked, where kept (the detour's)


def _advance(walk: _Walk, c: _Cursor, nu_b: float, attempts: list[Attempt]) -> str:
    """Walk from the cursor to nu1 = nu_b, solving every crossing of the target on the way:
    "reached", "done" (past the target and slower than the best crossing), "stalled" or "spent"."""
    s = walk.settings
    while c.cur.nu < nu_b - 1e-12:
        if walk.spent():
            return "spent"
        nu = min(c.cur.nu + c.h, nu_b)
        pred = _hermite(c.prev, c.cur, nu) if c.prev is not None else c.cur.w + (nu - c.cur.nu) * c.cur.t
        prob = FreeInclination(walk.law, walk.a_nd, walk.arr, walk.kind, nu, walk.meter)
        ok, w, it = _chord(prob, pred, c.cur.J, s.chord_iter)
        if not ok:
            ok, w, _n, _it = newton_solve(prob, pred, TOL, s.newton_iter)
            it = s.chord_iter
        p = _point(walk, nu, w) if ok else None
        if p is None:
            c.h *= 0.5
            if c.h >= s.min_step:
                continue
            p = _jump(walk, c)
            if p is None:
                return "stalled"
            c.h = p.nu - c.cur.nu
        _check_crossing(walk, c.cur, p, attempts)
        walk.top = max(walk.top, float(w[10]))
        c.prev, c.cur = c.cur, p
        if c.trail is not None:
            c.trail.append(p)
        c.h = min(1.5 * c.h, s.max_step) if it <= 8 else (0.7 * c.h if it > 10 else c.h)
        if walk.done(w):
            return "done"
    return "reached"


def _jump(walk: _Walk, c: _Cursor) -> _Point | None:
    """Past a point where the steps collapse: a switching function grazing its threshold, where
    a coast or thrust arc is born and the family has a kink (measured: the antinode family at
    1 mm/s^2, 25.5 deg, delta - delta_off = -1e-4 at a maximum). Levenberg-Marquardt from the
    predictions a little further on, the first that converges."""
    for hop in walk.settings.jumps:
        p = _solve_point(walk, c.cur.nu + hop, c.cur.w + hop * c.cur.t, walk.settings.jump_iter // 2)
        if p is not None:
            return p
    return None


def _solve_point(walk: _Walk, nu: float, pred: np.ndarray, newton_iter: int,
                 lm_iter: int | None = None) -> _Point | None:
    """The walk's point at ``nu`` from ``pred``: Newton (``newton_iter`` iterations), then
    Levenberg-Marquardt (``lm_iter``, by default :attr:`WalkSettings.jump_iter`); None where
    neither converges."""
    from ..shooting import lm_solve

    prob = FreeInclination(walk.law, walk.a_nd, walk.arr, walk.kind, nu, walk.meter)
    ok, w, _n, _it = newton_solve(prob, pred, TOL, newton_iter)
    if not ok:
        res = lm_solve(prob, pred, tol=TOL, max_iter=lm_iter or walk.settings.jump_iter, max_step=prob.max_step,
                       work_limit=walk.meter.max_work)
        ok, w = res.success, res.z
    return _point(walk, nu, w) if ok else None


def _check_crossing(walk: _Walk, a: _Point, b: _Point, attempts: list[Attempt], refine: bool = True) -> None:
    """Solve the crossing of the target inclination between the walk's points a and b, if any:
    located on their Hermite curve, then Newton on the half problem at the target."""
    target = walk.arr.i
    if not walk.crossings or (a.w[10] - target) * (b.w[10] - target) > 0.0 or a.w[10] == b.w[10]:
        return
    lo, hi = a.nu, b.nu
    for _ in range(40):         # bisection on the curve's inclination
        mid = 0.5 * (lo + hi)
        if (_hermite(a, b, mid)[10] - target) * (a.w[10] - target) > 0.0:
            lo = mid
        else:
            hi = mid
    nu = 0.5 * (lo + hi)
    closer = refine and b.nu - a.nu > 4.0 * walk.settings.min_step
    if solve_crossing(walk, nu, _hermite(a, b, nu), attempts, record=not closer):
        return
    if closer:      # bracket it closer
        c = _Cursor(a, None, 0.25 * (b.nu - a.nu))
        while c.cur.nu < b.nu - 1e-12 and not walk.spent():
            prob = FreeInclination(walk.law, walk.a_nd, walk.arr, walk.kind, min(c.cur.nu + c.h, b.nu), walk.meter)
            good, w2, _n, _it = newton_solve(prob, c.cur.w, TOL, walk.settings.newton_iter)
            p = _point(walk, prob.nu1, w2) if good else None
            if p is None:
                return
            _check_crossing(walk, c.cur, p, attempts, refine=False)
            c.cur = p


def solve_crossing(walk: _Walk, nu: float, w: np.ndarray, attempts: list[Attempt], record: bool = True) -> bool:
    """Newton on the half problem at the target inclination (nu1 free) from (w, nu), the root
    unfolded and verified on the full problem, the result recorded (a failure only with
    ``record``); whether it converged."""
    half = sym.half_problem(walk.law, walk.a_nd, walk.arr, walk.arr.i, walk.kind, walk.meter, full_norm=True)
    ok, z, norm, it = newton_solve(half, np.concatenate([w[:10], [nu]]), TOL, 12)
    label = f"walk along the {walk.kind} family, crossing at nu1 = {nu:.4g}"
    if not ok:
        if record:
            attempts.append(Attempt(label, False, False, norm, math.nan, it, f"not converged (|F| = {norm:.3g})"))
        return False
    zf, _c = sym.unfold(half, z)
    good, zf, note = _verify(walk.full, zf)
    t1 = math.exp(zf[7])
    attempts.append(Attempt(label, True, good, norm, t1 * HELIO.time, it, note))
    if good:
        walk.found.append((t1, label, zf))
        walk.best = min(walk.best, t1)
    return True


def _verify(full: SpatialProblem, zf: np.ndarray) -> tuple[bool, np.ndarray, str]:
    """Accept the unfolded root on the full problem, after a Newton polish when only its boundary
    residual fails (the unfolding of a long half arc loses a digit or two), then, where that
    fails, :func:`.orbit_smooth_walk.plain_polish`."""
    from .verify import accept

    good, note = accept(full, zf)
    if not good and note.startswith("boundary residual"):
        ok, z, _n, _it = newton_solve(full, zf, TOL, 6)
        if ok:
            good, note = accept(full, z)
            zf = z if good else zf
    if not good and note.startswith("boundary residual"):      # a long arc: 90 deg at 0.3 mm/s^2
        from .orbit_smooth_walk import plain_polish

        good, zf, note = plain_polish(full, zf, note)
    return good, zf, note


def _walk_family(walk: _Walk, attempts: list[Attempt]) -> None:
    """Walk one family from its start until it is past the target and slower than the best
    crossing, stalls, or has walked :attr:`WalkSettings.max_turns` turns of nu1."""
    s = walk.settings
    start = _start(walk)
    label = f"walk along the {walk.kind} family"
    if start is None:
        attempts.append(Attempt(label, False, False, math.inf, math.nan, 0,
                                "no short symmetric transfer converged to start from"))
        return
    nu0, w0, incl = start
    n_found = len(walk.found)
    p0 = _point(walk, nu0, w0)
    why = "the start does not integrate again"
    if p0 is not None and incl >= walk.arr.i:      # the start is at the target
        eps = _Point(nu0 - 1e-9, w0 - 1e-9 * p0.t, p0.J, p0.t)
        eps.w[10] = incl - 1e-12
        _check_crossing(walk, eps, p0, attempts)
        why = "started at the target"
    elif p0 is not None:
        c = _Cursor(p0, None, s.step)
        nu_end = nu0 + 2.0 * math.pi * s.max_turns
        why = _advance(walk, c, nu_end, attempts)
        if why == "stalled":        # past kinks by detours, where they crawl on the smoothed law
            from .orbit_smooth_walk import past_kinks

            why = past_kinks(walk, c, nu_end, attempts)
        if why == "stalled":        # a fold in nu1: on by pseudo-arclength
            from .family_arclength import arclength_walk

            why = f"stalled in nu1 at {c.cur.nu:.4g}, then by arclength: {arclength_walk(walk, c.cur, attempts)}"
        why = f"{s.max_turns} turns walked" if why == "reached" else why
    found = walk.found[n_found:]
    attempts.append(Attempt(label, bool(found), bool(found), 0.0 if found else math.inf,
                            min((f[0] for f in found), default=math.nan) * HELIO.time, len(found),
                            f"{len(found)} verified crossings of {walk.arr.i / DEG:.4g} deg; reached "
                            f"{walk.top / DEG:.4g} deg from {incl / DEG:.3g} deg; {why}"))
