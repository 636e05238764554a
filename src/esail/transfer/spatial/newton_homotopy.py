"""A start far from its root brought to it: a Newton homotopy on the law with its switch smoothed.

A collocation's optimum seeds the shooting unknowns (:mod:`.polish`), but over several
revolutions the seed can be far from the extremal: measured on the plane change 1 au to 1 au
inclined 45 deg at 1 mm/s^2 (refined), the 401-node collocation reaches 1532.46 days, its seeds
start at |F| = 1.9 and 2.4, and Levenberg-Marquardt stalls at |F| = 0.13 from both, on the sharp
law and on the smoothed one alike. The Newton (or global) homotopy F(z) - (1 - s) F(z0) = 0, s
from 0 to 1, starts at the seed itself and ends at a root of F (Allgower & Georg 1990, Sec. 1.1;
the "fixed-point" form of Watson 1979): followed on the law with its thrust-coast switch
smoothed (:meth:`.laws.SpatialLaw.smoothed`), where no arc is born or dies on the way, it ends
on the smoothed extremal; the smoothing width is then continued down and the sharp law solved
from there, as in :func:`.homotopy.smoothed_rest`.

Measured on that case (the multipliers' seed, chord steps, load 2-3): eps = 0.05, 3.6e6 work
units and 66 s of CPU to a verified extremal of 1538.3418 days (the walk's: 1864.50), which the
collocation started from it confirms (201 nodes: +5.2e-6). The path on the sharp law gets there
too, but the birth of coast arcs along it takes 1.34e7 units; at eps = 0.02 it takes 4.9e6, at
0.1 the path stalls at s = 0.99; from the control's seed, or from the 101-node optimum's
multipliers, it stalls at s = 0.99 (and Levenberg-Marquardt from there does not finish it).
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from ...errors import InputError
from ...scales import HELIO
from ..results import Attempt
from ..work import WorkMeter
from .shooting import SpatialProblem

__all__ = ["newton_homotopy", "HOMOTOPY_EPS", "HOMOTOPY_WORK", "HOMOTOPY_MIN_STEP"]

#: The smoothing width the homotopy path is followed at (canonical; S ~ |lam_v(t0)| = 1).
HOMOTOPY_EPS = 0.05
#: The work units one homotopy may spend at most (measured: 3.6e6 on the case above).
HOMOTOPY_WORK = 8.0e6
#: The smallest step in s before the path counts as stalled (measured on the case above: with
#: 1/2048 it stalls at s = 0.84, with 1e-4 it gets through).
HOMOTOPY_MIN_STEP = 1e-4


class _Offset:
    """The homotopy's problem at s: the residual F(z) - (1 - s) F0, the Jacobian F's."""

    def __init__(self, prob: SpatialProblem, F0: np.ndarray, s: float) -> None:
        self.prob, self.F0, self.s = prob, F0, s
        self.max_step, self.meter = prob.max_step, prob.meter

    def clip(self, z: np.ndarray) -> np.ndarray:
        return self.prob.clip(z)

    def evaluate(self, z: np.ndarray, jacobian: bool = True) -> tuple[Any, Any, Any]:
        F, J, ex = self.prob.evaluate(z, jacobian)
        return (None if F is None else F - (1.0 - self.s) * self.F0), J, ex


def newton_homotopy(prob: SpatialProblem, z0: np.ndarray, label: str, attempts: list[Attempt], meter: WorkMeter,
                    eps: float = HOMOTOPY_EPS, max_work: float = HOMOTOPY_WORK) -> np.ndarray | None:
    """The verified sharp extremal of ``prob`` reached from a distant start ``z0`` by the Newton
    homotopy on the smoothed law (module docstring), or None.

    Parameters
    ----------
    prob : SpatialProblem
        The problem (sharp law: one thrust mode and a coast).
    z0 : numpy.ndarray
        The start (e.g. a collocation's seed).
    label : str
        The attempt's name.
    attempts : list of Attempt
        Appended with the outcome (and the sharp solve's).
    meter : WorkMeter
        The search's work meter, charged with what the homotopy spends.
    eps : float
        The smoothing width of the path.
    max_work : float
        Work units at most for the path and the continuation down in eps.

    Returns
    -------
    numpy.ndarray or None
        The verified unknowns, or None (a law that cannot be smoothed, a path that stalls, a
        sharp solve that does not converge or verify).
    """
    from .homotopy import EPS_MIN, SMOOTH_MIN_STEP, march
    from .solve import _try

    try:
        law_s = prob.law.smoothed(eps)
    except InputError:      # the classical cone limit, the photon sail
        return None
    sub = WorkMeter(min(max_work, max(meter.max_work - meter.spent, 0.0)), meter.seconds_left())   # the same guard
    smooth = replace(prob, law=law_s, meter=sub)
    F0 = smooth.evaluate(np.asarray(z0, float), jacobian=False)[0]
    z = None
    if F0 is not None:
        steps: list = []
        z = march(lambda s: smooth if s >= 1.0 else _Offset(smooth, F0, s), z0, f"{label}: path at eps {eps:g}",
                  steps, sub, first=0.05, min_step=HOMOTOPY_MIN_STEP)
        if z is not None:
            z = march(lambda u: replace(smooth, law=prob.law.smoothed(eps * (EPS_MIN / eps) ** u)), z,
                      f"{label}: eps {eps:g} -> {EPS_MIN:g}", steps, sub, first=0.1, min_step=SMOOTH_MIN_STEP)
        why = next((a.note for a in steps if not a.converged), "")
    meter.charge(sub.spent)
    if z is None:
        attempts.append(Attempt(label, False, False, math.inf, math.nan, 0,
                                f"Newton homotopy on the smoothed law: {why or 'the start does not integrate'}"))
        return None
    z = _try(prob, z, f"{label}, the sharp law", attempts, newton_first=True)
    if z is not None:
        attempts.append(Attempt(label, True, True, 0.0, math.exp(z[prob.nd + 6]) * HELIO.time, 0,
                                f"Newton homotopy at eps {eps:g}, then eps down: verified"))
    return z
