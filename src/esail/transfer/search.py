"""The state of one transfer search: its canonical problem, budget and the candidates it found.

A :class:`Search` is passed explicitly to every stage of the search (starts, continuations,
the fixed-angle search): it holds the problem in canonical units, the settings, the work meter
(:class:`~esail.transfer.work.WorkMeter`, shared by the nested searches of a chain or a
time-reversed start), the list of attempts and the verified candidates, each a small dataclass
(:class:`Candidate`, :class:`MultiArcCandidate`, :class:`DirectCandidate`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import work
from .hamiltonian import ControlLaw
from .results import Attempt
from .settings import SearchSettings
from .shooting import ShootingProblem, ShootResult, lm_solve
from .verify import Check, check_extremal
from .work import WorkMeter

__all__ = ["Search", "Candidate", "MultiArcCandidate", "DirectCandidate", "consider", "lm_both"]


@dataclass
class Candidate:
    """A verified bang-off extremal.

    Parameters
    ----------
    tof : float
        Flight time [s].
    z : numpy.ndarray
        The canonical unknowns.
    start : str
        How it was found.
    check : Check
        Its verification (with the dense extremal).
    problem : ShootingProblem
        The problem it solves.
    """

    tof: float
    z: np.ndarray
    start: str
    check: Check
    problem: ShootingProblem


@dataclass
class MultiArcCandidate:
    """A verified multi-arc extremal (bang and singular arcs).

    Parameters
    ----------
    tof : float
        Flight time [s].
    problem : MultiArcProblem
        The problem on its structure.
    z : numpy.ndarray
        The canonical unknowns (with the junction times).
    check : dict
        :func:`~esail.transfer.multiarc.check_structure`'s outcome.
    label : str
        How it was found.
    """

    tof: float
    problem: Any
    z: np.ndarray
    check: dict
    label: str


@dataclass
class DirectCandidate:
    """A fixed-angle optimum found by direct collocation only.

    Parameters
    ----------
    tof : float
        Flight time [s].
    fine, coarse : DirectResult
        The solutions on the fine and the coarse mesh.
    label : str
        How it was found.
    """

    tof: float
    fine: Any
    coarse: Any
    label: str


@dataclass
class Search:
    """One search in canonical units and what it collects.

    Parameters
    ----------
    law : ControlLaw
        The control law.
    model : str
        The law's name ("refined" or "classical").
    r0, r1 : float
        Initial and final radii, canonical [-].
    a_c_nd : float
        a_c r_E^n, canonical [-].
    settings : SearchSettings
        Options and tuning constants.
    meter : WorkMeter or None
        The work meter of the whole search.
    chain : bool
        Whether the cold start may run a chain of final orbits (not in a nested search).
    attempts : list of Attempt
        Everything tried, in order.
    found : list of Candidate
        The verified bang-off extremals.
    found_direct : list of DirectCandidate
        The fixed-angle optima of the direct method only.
    found_multi : list of MultiArcCandidate
        The verified multi-arc extremals.
    best_residual : float
        The best boundary residual reached [-].
    """

    law: ControlLaw
    model: str
    r0: float
    r1: float
    a_c_nd: float
    settings: SearchSettings
    meter: WorkMeter | None = None
    chain: bool = True
    attempts: list[Attempt] = field(default_factory=list)
    found: list[Candidate] = field(default_factory=list)
    found_direct: list[DirectCandidate] = field(default_factory=list)
    found_multi: list[MultiArcCandidate] = field(default_factory=list)
    best_residual: float = math.inf

    @property
    def scales(self) -> Any:
        """The canonical units."""
        return self.settings.scales

    @property
    def rtol(self) -> float:
        """The integration tolerance."""
        return self.settings.rtol

    def nested(self, r0: float | None = None, r1: float | None = None, chain: bool = False) -> "Search":
        """A search of a neighbouring problem on the same meter and settings, collecting its own."""
        return Search(self.law, self.model, self.r0 if r0 is None else r0, self.r1 if r1 is None else r1,
                      self.a_c_nd, self.settings, self.meter, chain)

    def shooting(self, a_c_nd: float | None = None, theta_goal: float | None = None,
                 target_rate: float = 0.0, r1: float | None = None, lam_theta: float = 0.0) -> ShootingProblem:
        """The shooting problem of this search (or of a neighbour in a_c, r1 or the goal)."""
        return ShootingProblem(self.law, self.a_c_nd if a_c_nd is None else a_c_nd, self.r0,
                               self.r1 if r1 is None else r1, theta_goal, target_rate, self.rtol,
                               lam_theta=lam_theta, meter=self.meter)

    def t49(self, a_c_nd: float | None = None) -> float:
        """The Eq. (49) flight time, canonical."""
        a = self.a_c_nd if a_c_nd is None else a_c_nd
        return abs(math.sqrt(self.r1) - math.sqrt(self.r0)) / (a * self.law.transverse_max)

    # --- the budget ------------------------------------------------------------------------
    @property
    def spent(self) -> float:
        """Work units spent so far by the whole search."""
        return work.spent(self.meter)

    @property
    def budget(self) -> float:
        """The work budget of the whole search."""
        return work.budget(self.meter)

    def share(self, limit: float, frac: float) -> float:
        """The work limit of a stage that may spend ``frac`` of the work left before ``limit``."""
        now = self.spent
        return limit if not math.isfinite(limit) else now + frac * max(limit - now, 0.0)

    def ipopt_iterations(self, max_iter: int, limit: float) -> int:
        """IPOPT's iteration limit: ``max_iter``, or fewer where the work left before ``limit`` is less."""
        left = min(limit, self.budget) - self.spent
        w = self.settings.direct_iter_work
        return int(max(1, min(max_iter, left / w))) if math.isfinite(left) else max_iter

    def seconds_left(self) -> float:
        """Seconds before the wall-clock guard fires (for IPOPT's own ``max_wall_time``)."""
        return work.seconds_left(self.meter)

    def charge_direct(self, d: Any) -> None:
        """Charge a direct collocation's IPOPT iterations (and fire the guard if it is past)."""
        work.charge(self.meter, max(int(d.iterations), 0) * self.settings.direct_iter_work)

    # --- records ---------------------------------------------------------------------------
    def failed(self, start: str, note: str, iterations: int = 0, residual: float = math.nan) -> None:
        """Record an attempt that did not converge."""
        self.attempts.append(Attempt(start, False, False, residual, math.nan, iterations, note))

    def fastest(self) -> Candidate:
        """The fastest verified extremal; among equal times the first found."""
        t_min = min(f.tof for f in self.found)
        return next(f for f in self.found if f.tof <= t_min * (1 + 1e-7))


def consider(s: Search, sp: ShootingProblem, res: ShootResult, start: str) -> bool:
    """Record an LM run; verify and keep a converged one.

    Parameters
    ----------
    s : Search
        The search.
    sp : ShootingProblem
        The problem ``res`` solves.
    res : ShootResult
        The shooting's outcome.
    start : str
        How it was started.

    Returns
    -------
    bool
        Whether it was verified.
    """
    s.best_residual = min(s.best_residual, res.residual)
    if not res.success:
        s.attempts.append(Attempt(start, False, False, res.residual, math.nan, res.iterations, res.message))
        return False
    twin = _twin(s, sp, res.z)
    if twin is not None:        # the same extremal as one verified already: its checks hold
        s.attempts.append(Attempt(start, True, True, twin.check.residual, twin.tof, res.iterations,
                                  f"verified (the extremal of {twin.start})"))
        s.found.append(Candidate(twin.tof, twin.z.copy(), start, twin.check, sp))
        return True
    chk = check_extremal(sp, res.z, s.settings)
    tof = math.exp(res.z[2]) * s.scales.time
    s.attempts.append(Attempt(start, True, chk.ok, chk.residual, tof, res.iterations, chk.note))
    if chk.ok:
        s.found.append(Candidate(tof, res.z.copy(), start, chk, sp))
    return chk.ok


def _twin(s: Search, sp: ShootingProblem, z: np.ndarray) -> Candidate | None:
    """The verified extremal of the same problem whose unknowns equal z to 1e-8, or None."""
    for f in s.found:
        if f.problem is sp and float(np.max(np.abs(f.z - z))) <= 1e-8 * max(1.0, float(np.max(np.abs(z)))):
            return f
    return None


def known_roots(s: Search, sp: ShootingProblem) -> tuple[np.ndarray, ...]:
    """The unknowns of the verified extremals of ``sp`` (for :func:`lm_solve`'s ``known``).

    Parameters
    ----------
    s : Search
        The search.
    sp : ShootingProblem
        The problem.

    Returns
    -------
    tuple of numpy.ndarray
        Their unknowns, in the order found.
    """
    return tuple(f.z for f in s.found if f.problem is sp)


def lm_both(s: Search, sp: ShootingProblem, z0: np.ndarray, max_iter: int, limit: float | None = None) -> ShootResult:
    """Levenberg-Marquardt with relative damping, then with strong damping if that fails.

    Parameters
    ----------
    s : Search
        The search (its tolerance and budget).
    sp : ShootingProblem
        The problem.
    z0 : numpy.ndarray
        The start.
    max_iter : int
        Iterations of each run at most.
    limit : float or None
        Work limit (None: the whole budget).

    Returns
    -------
    ShootResult
        The converged run, else the one with the smaller residual.
    """
    limit = s.budget if limit is None else min(limit, s.budget)
    tol = s.settings.residual_tol
    known = known_roots(s, sp)
    res = lm_solve(sp, z0, tol=tol, max_iter=max_iter, work_limit=limit, known=known)
    if res.success:
        return res
    res2 = lm_solve(sp, z0, tol=tol, max_iter=max_iter, damping="strong", work_limit=limit, known=known)
    return res2 if res2.success or res2.residual < res.residual else res


def coast_mode(law: ControlLaw) -> int:
    """The index of the law's thrust-off mode.

    Parameters
    ----------
    law : ControlLaw
        The control law.

    Returns
    -------
    int
        The mode index.
    """
    return next(i for i, m in enumerate(law.modes) if m.tau == 0.0)
