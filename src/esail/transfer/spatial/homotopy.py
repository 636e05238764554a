"""Continuations of moving-target extremals, and what to do where one stalls.

:func:`march` continues the solution of make(0) to make(1) by secant-predicted chord steps. The
3-D single shooting follows a bang-off extremal, whose shooting function is not differentiable
where an arc is born or dies: its Jacobian grows without bound as two switches close in, so a
continuation stalls there however small its steps. Measured on Earth-Venus at 0.5 mm/s^2
(refined model): the phase stage of the cold start stalls on every half-yearly date 2031-2033,
and a continuation in the departure date 10 days after 2032-01-01, where a coast arc is born
near the arrival.

With ``rescue``, a stall is handed on, in turn, to:

1. :func:`leap`: the end solved at once by Levenberg-Marquardt from the last point reached (it
   crosses a vanishing arc when the far side is regular);
2. :func:`smoothed_rest`: the rest of the way on the law with its switch smoothed
   (:meth:`.laws.SpatialLaw.smoothed`: the throttle (1 + S / sqrt(S^2 + eps^2)) / 2 of the switching
   function S), where arcs are born and die smoothly: eps continued up from :data:`EPS_MIN` (from
   :data:`EPS_WORK_MIN` where the smoothed law does not converge at EPS_MIN from the stall: measured
   on Earth-Bennu at 1 mm/s^2, 2032-07-02, the phase stage) to
   :data:`EPS_START` at the stall (or as far as it goes, :data:`EPS_WORK_MIN` at least), the rest of the way at that width, eps continued down again,
   and the sharp law solved from there; where it does not converge (a coast that grazes the
   switching surface), the smoothed extremal's bang-off structure is solved with its switch times
   as unknowns (:mod:`.sharpen`). This is the smoothing homotopy of
   Bertrand & Epenoy (2002) with a hyperbolic instead of a logarithmic barrier; the planar
   solver's spiral seed smooths its switch the same way (:mod:`esail.transfer.spiral_seed`);
3. with ``rescue`` :attr:`Rescue.WALK`: :func:`.fold_walk.walked_rest`, the same on the smoothed law
   followed by pseudo-arclength, through the folds where the smoothed march stalls (measured:
   Earth-Mercury at 0.5 mm/s^2, the stand-in's deformation into the body folds twice).

The end is checked lightly (:func:`light_accept`); the whole extremal is checked once afterwards
by the caller.
"""

from __future__ import annotations

import math
from dataclasses import replace
from enum import IntEnum
from typing import Any, Callable

import numpy as np

from ...errors import InputError
from ...scales import HELIO
from ..results import Attempt
from .shooting import SpatialProblem, chord_solve, newton_solve

__all__ = ["Rescue", "march", "leap", "smoothed_rest", "light_accept", "sharp_end", "newton_lm", "EPS_START",
           "EPS_MIN", "LEAP_ITERATIONS", "SMOOTH_MIN_STEP", "EPS_WORK_MIN"]


class Rescue(IntEnum):
    """How far :func:`march` goes to rescue a stall (False and True are NONE and SMOOTHED)."""

    NONE = 0        #: none: the stall is the answer
    SMOOTHED = 1    #: a leap, then the smoothed rest
    WALK = 2        #: those, then the walk through folds on the smoothed law (:mod:`.fold_walk`)


#: Levenberg-Marquardt iterations of a leap to a stalled continuation's end: measured, 25 on
#: Earth-Venus at 0.5 mm/s^2 (2032-01-01, the phase stage).
LEAP_ITERATIONS = 80
#: The smoothing width the rest of a stalled continuation is followed at (S is of the order of
#: |lam_v(t0)| = 1). Measured on Earth-Venus at 0.5 mm/s^2 from 2032-01-01: 60 days of departure
#: dates in 10 steps at 0.05, where the sharp law stalled after 10.
EPS_START = 0.05
#: The smallest smoothing width of the continuation down in eps; the sharp law is solved from
#: there (measured: Newton converged in 2 iterations from 1e-4 on the case above).
EPS_MIN = 1e-4
#: The smallest smoothing width the rest of the way is followed at, where the continuation up in
#: eps stalls before :data:`EPS_START`.
EPS_WORK_MIN = 1e-3
#: The smallest step of the smoothed continuations (measured: Earth-Mercury at 0.5 mm/s^2 on
#: 2032-01-01, the free-phase stage's eps continuation down stalled with 1/128 and took 43 steps
#: with 1/2048; where a stall is the expected answer, no rescue is asked for).
SMOOTH_MIN_STEP = 1.0 / 2048.0
#: How far back the last rescue of a stall starts (the smoothed rest from the last solved point at
#: least this much short of the stall, when the leap, the smoothed rest and the walk from the stall
#: all failed). Measured on Earth-Mercury at 0.5 mm/s^2 from 2031-07-02: the phase stage stalled at
#: 0.9583 of the way, where the smoothed law does not converge; from 0.9054 its rest gives the
#: 1280.59-day rendezvous (before the lead-in legs of session 11 the stall was at 0.8751, where the
#: smoothed rest worked). Only in a start that walks its stalls (:attr:`Rescue.WALK`, the last cold
#: starts): in an earlier start it ended the search on a longer extremal (Earth-Mercury at 1 mm/s^2 from
#: 2033-07-02: 703.23 days in the second cold start, where the half-way walked start gives 672.06).
BACK_OFF = 0.05


def march(make: Callable[[float], SpatialProblem], z0: np.ndarray, label: str, attempts: list, meter: Any,
          first: float = 0.25, min_step: float = 1.0 / 1024.0, reached: list | None = None, chord: bool = True,
          rescue: bool | Rescue = False) -> np.ndarray | None:
    """Continue the solution ``z0`` of make(0) to make(1) by chord steps (:func:`.shooting.chord_solve`;
    Newton's with ``chord`` False) from secant predictions (grown by 1.5 on success, at most 0.5;
    halved on failure), the end checked by :func:`light_accept`.

    Newton alone, without the Levenberg-Marquardt fallback of :func:`.solve._follow`: a failed step
    here is cheap (measured: a failed step with the fallback costs about 55 residual evaluations,
    most of a cold start's work), and a smaller step is what a failure needs. The H drift and the
    structure are checked once, on the extremal posed in the ecliptic (each full check is a dense
    propagation and some 500 evaluations of H: measured, a tenth of a warm cold start).

    Parameters
    ----------
    make : callable
        s in [0, 1] -> the problem at s (the unknowns (lam0, ln t1, ...): no departure parameter).
    z0 : numpy.ndarray
        The solution at s = 0.
    label : str
        The stage's name in the attempts.
    attempts : list of Attempt
        Appended with the stage's outcome.
    meter : WorkMeter
        The search's work meter.
    first : float
        The first step in s.
    min_step : float
        The step below which the continuation has stalled.
    reached : list or None
        Updated to [s, z] of the last solved step.
    chord : bool
        Chord steps (True) or Newton's.
    rescue : bool or Rescue
        Hand a stall on to :func:`leap`, then to :func:`smoothed_rest` (module docstring; True is
        :attr:`Rescue.SMOOTHED`); :attr:`Rescue.WALK`: a stall that :func:`smoothed_rest` does not
        pass is then walked through its folds on the smoothed law (:func:`.fold_walk.walked_rest`).
        Where all of them fail (:attr:`Rescue.WALK` only), :func:`smoothed_rest` from the last solved
        point at least :data:`BACK_OFF` short of the stall.

    Returns
    -------
    numpy.ndarray or None
        The solution at s = 1, or None.
    """
    s_cur, z_cur, prev, h, steps = 0.0, np.asarray(z0, float), None, first, 0
    history: list = []
    while s_cur < 1.0:
        if meter.spent > meter.max_work:
            attempts.append(Attempt(label, False, False, math.inf, math.nan, steps, "work budget spent"))
            return None
        s_new = min(1.0, s_cur + h)
        pred = z_cur if prev is None else z_cur + (z_cur - prev[1]) * (s_new - s_cur) / (s_cur - prev[0])
        prob = make(s_new)
        ok, z, norm, _it = chord_solve(prob, pred, 1e-10) if chord else newton_solve(prob, pred, 1e-10, 12)
        steps += 1
        verdict = light_accept(prob, z) if ok and s_new >= 1.0 else (ok, "")
        if verdict[0]:
            prev, s_cur, z_cur, h = (s_cur, z_cur), s_new, z, min(0.5, 1.5 * h)
            history.append((s_cur, z_cur))
            if reached is not None:
                reached[:] = [s_cur, z_cur]
            continue
        h *= 0.5
        if h >= min_step:
            continue
        saved = _rescued(make, s_cur, z_cur, history, label, attempts, meter, rescue) if rescue else None
        if saved is not None:
            return saved
        why = f" (last: {verdict[1]})" if verdict[1] else ""
        attempts.append(Attempt(label, False, False, norm, math.nan, steps,
                                f"continuation stalled at {s_cur:.4f} of the way{why}"))
        return None
    attempts.append(Attempt(label, True, True, 0.0, math.exp(z_cur[6]) * HELIO.time, steps, "verified"))
    return z_cur


def _rescued(make: Callable[[float], SpatialProblem], s_cur: float, z_cur: np.ndarray, history: list, label: str,
             attempts: list, meter: Any, rescue: bool | Rescue) -> np.ndarray | None:
    """The rescues of a stall at ``s_cur`` in :func:`march`'s order; the solution at s = 1, or None."""
    saved = leap(make, s_cur, z_cur, label, attempts)
    if saved is None:
        saved = smoothed_rest(make, s_cur, z_cur, label, attempts, meter)
    if saved is None and rescue >= Rescue.WALK:
        from .fold_walk import walked_rest

        saved = walked_rest(make, s_cur, z_cur, label, attempts, meter)
    if saved is not None or rescue < Rescue.WALK:
        return saved
    back = [p for p in history if p[0] <= s_cur - BACK_OFF]     # the smoothed rest from further back
    return smoothed_rest(make, back[-1][0], back[-1][1], label, attempts, meter) if back else None


def leap(make: Callable[[float], SpatialProblem], s_cur: float, z_cur: np.ndarray, label: str,
         attempts: list) -> np.ndarray | None:
    """The end of a stalled continuation solved at once by Levenberg-Marquardt from the last point
    reached.

    Measured on Earth-Venus at 0.5 mm/s^2 (2032-01-01): the phase march stalls at 0.698 of the
    way with a 2.4-day coast arc before the arrival; from there the end converges in 25
    iterations, to an extremal without that arc, while every intermediate point tried within 0.1
    of the stall went to LM's local minima.

    Parameters
    ----------
    make : callable
        s -> the problem at s.
    s_cur : float
        Where the continuation stalled.
    z_cur : numpy.ndarray
        The solution there.
    label : str
        The stage's name.
    attempts : list of Attempt
        Appended with the outcome.

    Returns
    -------
    numpy.ndarray or None
        The solution at s = 1 (checked by :func:`light_accept`), or None.
    """
    from .solve import _solve

    prob = make(1.0)
    sol = _solve(prob, z_cur, LEAP_ITERATIONS)
    ok, why = light_accept(prob, sol.z) if sol.success else (False, sol.message)
    note = f"leapt from {s_cur:.4f} of the way to its end" + ("" if ok else f": {why}")
    attempts.append(Attempt(label + ", the rest at once", sol.success, ok, sol.residual,
                            math.exp(sol.z[6]) * HELIO.time if ok else math.nan, sol.iterations, note))
    return sol.z if ok else None


def smoothed_rest(make: Callable[[float], SpatialProblem], s_cur: float, z_cur: np.ndarray, label: str,
                  attempts: list, meter: Any) -> np.ndarray | None:
    """The rest of a stalled continuation on the smoothed law, then eps down and the sharp law
    (module docstring).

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
        Appended with each step's outcome.
    meter : WorkMeter
        The search's work meter.

    Returns
    -------
    numpy.ndarray or None
        The sharp solution at s = 1 (checked by :func:`light_accept`), or None; None at once for a
        law that cannot be smoothed (the classical cone limit, the photon sail).
    """
    try:
        make(s_cur).law.smoothed(EPS_START)
    except InputError:
        return None

    def smooth(s: float, eps: float) -> SpatialProblem:
        prob = make(s)
        return replace(prob, law=prob.law.smoothed(eps))

    where = f"{label}: smoothed from {s_cur:.4f} of the way"
    for eps_lo in (EPS_MIN, EPS_WORK_MIN):      # a wider smoothing where the narrow one fails from the stall
        z, ok, norm, it = newton_lm(smooth(s_cur, eps_lo), z_cur)
        if ok:
            break
    if not ok:
        attempts.append(Attempt(where, False, False, norm, math.nan, it, "the smoothed law did not converge"))
        return None
    reached: list = [0.0, z]      # eps up as far as the smoothed family goes (measured: Earth-Mercury
    march(lambda u: smooth(s_cur, eps_lo * (EPS_START / eps_lo) ** u), z,     # stalled at eps 0.02)
          f"{where}: eps {eps_lo:g} -> {EPS_START:g}", attempts, meter, first=0.1, min_step=SMOOTH_MIN_STEP,
          reached=reached)
    eps = eps_lo * (EPS_START / eps_lo) ** reached[0]
    z = reached[1] if eps >= EPS_WORK_MIN else None
    if z is not None:
        z = march(lambda u: smooth(s_cur + u * (1.0 - s_cur), eps), z, f"{where} (eps = {eps:.3g})",
                  attempts, meter, first=0.25, min_step=SMOOTH_MIN_STEP)
    if z is not None:
        z = march(lambda u: smooth(1.0, eps * (EPS_MIN / eps) ** u), z,
                  f"{where}: eps {eps:.3g} -> {EPS_MIN:g}", attempts, meter, first=0.1, min_step=SMOOTH_MIN_STEP)
    return None if z is None else sharp_end(make(1.0), smooth(1.0, EPS_MIN), z, where, attempts)


def sharp_end(prob: SpatialProblem, smooth: SpatialProblem, z_smooth: np.ndarray, where: str,
              attempts: list) -> np.ndarray | None:
    """The sharp law's extremal from the end of a march on the smoothed law: Newton, then LM
    (:func:`newton_lm`); where that fails or is not accepted (:func:`light_accept`), the smoothed
    extremal's arcs with their switch times as unknowns (:func:`.sharpen.sharpen`).

    Parameters
    ----------
    prob : SpatialProblem
        The problem on the sharp law.
    smooth : SpatialProblem
        The same on the smoothed law at :data:`EPS_MIN`, where ``z_smooth`` solves it.
    z_smooth : numpy.ndarray
        The smoothed extremal's unknowns.
    where : str
        The stage's name; the attempt is recorded as "WHERE: the sharp law".
    attempts : list of Attempt
        Appended with the outcome.

    Returns
    -------
    numpy.ndarray or None
        The accepted sharp solution, or None.
    """
    z, ok, norm, it = newton_lm(prob, z_smooth)
    verdict = light_accept(prob, z) if ok else (False, "Newton and Levenberg-Marquardt did not converge")
    if not verdict[0]:
        z, verdict, it, norm = _multi_arc(prob, smooth, z_smooth, it, verdict[1], norm)
    attempts.append(Attempt(f"{where}: the sharp law", ok or verdict[0], verdict[0], norm,
                            math.exp(z[6]) * HELIO.time if verdict[0] else math.nan, it,
                            ("verified" if ok else f"verified ({verdict[1]})") if verdict[0] else verdict[1]))
    return z if verdict[0] else None


def newton_lm(prob: SpatialProblem, z0: np.ndarray) -> tuple[np.ndarray, bool, float, int]:
    """Newton from z0 (20 iterations), then Levenberg-Marquardt (:data:`LEAP_ITERATIONS`) if it
    fails: between the sharp law and the smoothed one at eps_min a short arc's ends move, and LM is
    more patient there (measured: Earth-Venus at 0.5 mm/s^2 on 2031-01-01, Newton diverged and LM
    converged in 52 iterations).

    Parameters
    ----------
    prob : SpatialProblem
        The problem.
    z0 : numpy.ndarray
        The start.

    Returns
    -------
    tuple
        (z, converged, residual norm, iterations of both solvers).
    """
    from .solve import _solve

    ok, z, norm, it = newton_solve(prob, z0, 1e-10, 20)
    if ok:
        return z, ok, norm, it
    sol = _solve(prob, z0, LEAP_ITERATIONS)
    return sol.z, bool(sol.success), float(sol.residual), it + int(sol.iterations)


def _multi_arc(prob: SpatialProblem, smooth: SpatialProblem, z_smooth: np.ndarray, it: int, why: str,
               norm: float) -> tuple[np.ndarray, tuple[bool, str], int, float]:
    """Where the sharp law does not converge from the smoothed end: the smoothed extremal's
    structure solved with its switch times as unknowns (:func:`.sharpen.sharpen`), its result
    checked as the sharp solve's would be."""
    from .sharpen import sharpen

    res = sharpen(prob, smooth, z_smooth)
    it += res.iterations
    if not res.success:
        return z_smooth, (False, f"{why}; multi-arc sharpening: {res.message}"), it, norm
    verdict = light_accept(prob, res.z)
    note = f"multi-arc sharpening: {res.message}"
    return res.z, (verdict[0], note if verdict[0] else f"{note}; {verdict[1]}"), it, res.residual


def light_accept(prob: SpatialProblem, z: np.ndarray) -> tuple[bool, str]:
    """The boundary residual and the sign of the costates' scale at a stage's end.

    Parameters
    ----------
    prob : SpatialProblem
        The problem.
    z : numpy.ndarray
        The unknowns.

    Returns
    -------
    tuple
        (accepted, why).
    """
    from .verify import RESIDUAL_TOL

    F, _, ex = prob.evaluate(z, jacobian=False)
    if F is None or float(np.max(np.abs(F))) > RESIDUAL_TOL:
        return False, "boundary residual"
    if prob.costate_scale(z, ex.y1) <= 0.0:
        return False, "H - lam . dX_T/dt <= 0: a maximum-time extremal"
    return True, "residual and costate scale checked"
