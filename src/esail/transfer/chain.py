"""The chain of final orbits: the cold start of the long spirals, as the studies run them.

From next to r0 out (or in) to r1, at each radius the previous solution is continued (flight
time scaled by Eq. 49) beside two cold starts, and the fastest verified extremal goes on; where
a step is lost (the extremals change structure: revolutions, coast arcs) it is halved, the
collocation from the last extremal crosses the change, and where a switch of the followed
family grazes zero (a singular arc is born) the structure continuation of
:mod:`esail.transfer.structures` takes over. The steps are those of the one continuation driver
(:func:`esail.transfer.continuation.follow`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..constants import AU
from . import starts
from .continuation import Path, Step, follow
from .hamiltonian import thrust_scale_nd
from .results import Attempt, Seed
from .search import MultiArcCandidate, Search, coast_mode
from .shooting import ShootingProblem
from .verify import Check

__all__ = ["chain_r1", "singular_branch"]


@dataclass
class _Link:
    """The last solved orbit of the chain: canonical radius, its problem, unknowns and check."""

    r1: float
    problem: ShootingProblem
    z: np.ndarray
    check: Check


@dataclass
class _ChainState:
    """What the chain carries from orbit to orbit: the last seed and link, the trial's search
    and radius, the orbits solved, and the step control's memory around a grazing switch."""

    prev: Seed | None = None
    last: _Link | None = None
    q: Search | None = None
    rk: float = math.nan
    n_ok: int = 0
    tried_singular: bool = False
    step_at_loss: float | None = None


def chain_r1(s: Search, limit: float) -> None:
    """Run the chain of final orbits from r0 to ``s.r1``; the extremals of its last step go to ``s``.

    Parameters
    ----------
    s : Search
        The search.
    limit : float
        Work limit of the chain.
    """
    sc, st = s.scales, s.settings
    ratio = math.log(s.r1 / s.r0)
    step = math.copysign(min(st.chain_step, abs(ratio) / 4), ratio)
    path = Path(0.0, ratio, step, max_step=st.chain_step, min_step=st.chain_step / 16)
    label = f"chain of final orbits from r1 = {s.r0 * math.exp(step) * sc.length / AU:.4g} au"
    c = _ChainState()
    from . import direct

    direct_ok = direct.available()
    why = follow(path, lambda x_new: _chain_step(s, c, path, x_new, label, limit, direct_ok),
                 lambda: "budget" if s.spent > limit else None)
    if why == "budget":
        s.attempts.append(Attempt(label, False, False, math.nan, math.nan, c.n_ok,
                                  f"work budget spent at r1 = {s.r0 * math.exp(path.x) * sc.length / AU:.4g} au"))
        return
    if why == "lost":
        s.attempts.append(Attempt(label, False, False, math.nan, math.nan, c.n_ok,
                                  f"lost at r1 = {c.rk * sc.length / AU:.4g} au"))
        return
    if why != "reached":           # ended by the structure continuation (or lost next to r0)
        return
    label = label.replace("chain of", f"chain of {c.n_ok}")
    for f in c.q.found:
        start = f"{label}; last step: {f.start}"
        s.attempts.append(Attempt(start, True, True, f.check.residual, f.tof, 0, f.check.note))
        f.start = start
        s.found.append(f)


def _chain_step(s: Search, c: _ChainState, path: Path, x_new: float, label: str, limit: float,
                direct_ok: bool) -> Step:
    """One orbit of the chain at ln(r1 / r0) = ``x_new``."""
    sc, st = s.scales, s.settings
    c.rk = rk = s.r1 if x_new == path.x_end else s.r0 * math.exp(x_new)
    c.q = q = s.nested(r1=rk)
    if c.prev is not None:
        starts.from_seed(q, c.prev)
        if not q.found or x_new == path.x_end:          # competing extremals, as in the studies
            starts.cold_start(q, st.effort("neighbour"), limit)
    grazing = _grazing(s, c.last) if not q.found and c.prev is not None and not c.tried_singular else math.inf
    if grazing < st.near_grazing:
        # a switch of the followed family is nearly tangential, so a singular arc may be about
        # to be born: halve the step first; where the family still ends, the structure
        # continuation from the last bang-off extremal, before the full cold starts
        if c.step_at_loss is None:
            c.step_at_loss = path.step
        if abs(path.step) >= path.min_step:
            path.step /= 2.0
            return Step.RETRY
        c.tried_singular = True
        if grazing > st.grazing_rate or not singular_branch(s, c.last, limit):
            path.step = c.step_at_loss
            return Step.RETRY
        s.attempts.insert(len(s.attempts) - 1, Attempt(
            label, False, False, math.nan, math.nan, c.n_ok,
            f"the bang-off family followed to r1 = {c.last.r1 * sc.length / AU:.4g} au, where it ends"))
        return Step.STOP
    if not q.found and c.prev is not None and direct_ok:
        # the collocation started from the last extremal does not care about the switching
        # structure, so it crosses the changes (revolutions, coast arcs) where the followed
        # family ends; its multipliers seed the shooting
        from .outcome import extremal_history

        lk = c.last
        hist = extremal_history(lk.problem, lk.z, lk.check.extremal, 1.0 / lk.check.scale, 401, sc)
        starts.direct_seed(q, q.shooting(), limit, initial=hist, max_iter=st.chain_direct_iter,
                           label=f", from the extremal at r1 = {lk.r1 * sc.length / AU:.4g} au")
    if not q.found:      # next to r0, or the followed family ended: the full cold start, without
        # its last resort (the collocation from the tangential spiral) where the one from the
        # last extremal has just failed
        starts.cold_start(q, st.effort("normal"), limit, spiral_direct=c.prev is None or not direct_ok)
    if not q.found:
        if c.prev is None:
            s.attempts.append(Attempt(label, False, False, math.nan, math.nan, c.n_ok,
                                      f"lost at r1 = {rk * sc.length / AU:.4g} au"))
            return Step.STOP
        return Step.REJECT
    c.n_ok += 1
    c.step_at_loss = None
    best = q.fastest()
    a_si = s.a_c_nd / thrust_scale_nd(1.0, s.law.exponent, sc)
    c.prev = Seed(tuple(float(v) for v in best.z), s.r0 * sc.length, rk * sc.length, a_si, s.law.describe())
    c.last = _Link(rk, best.problem, best.z, best.check)
    return Step.ACCEPT


def _grazing(s: Search, last: _Link) -> float:
    """The grazing rate of the last extremal's switches (:func:`~esail.transfer.structures.grazing_rate`)."""
    from .structures import grazing_rate

    return grazing_rate(s.law, s.a_c_nd, last.check.extremal, last.problem.t1(last.z))


def singular_branch(s: Search, last: Any, limit: float) -> bool:
    """The structure continuation from the last bang-off extremal of the chain.

    Where the chain loses the bang-off family (its switching function grazes zero, so a singular
    arc is born: outward beyond about 1.7 au at 1 mm/s^2), the multi-arc extremal with a
    singular arc inserted at each candidate place is continued on to r1 with the structure
    changes it meets (a coast arc shrinking to nothing, the singular throttle reaching 0 or 1).

    Parameters
    ----------
    s : Search
        The search (a verified extremal goes to ``s.found_multi``).
    last : _Link
        The last solved orbit of the chain.
    limit : float
        Work limit.

    Returns
    -------
    bool
        Whether a verified multi-arc extremal reached r1.
    """
    from . import structures as sg
    from .multiarc import Leg
    from .singular import SINGULAR

    sc, st = s.scales, s.settings
    off = coast_mode(s.law)
    t1 = last.problem.t1(last.z)
    ex = last.check.extremal
    z = last.z
    # the thrust modes next to a coast arc (refined: "on"; classical: the clipped ones): the
    # singular arc lies on the boundary between the coast and one of them
    ons = list(dict.fromkeys(on for _, on, _ in sg.coast_switch_rates(s.law, s.a_c_nd, ex, t1))) or \
        [m for m in dict.fromkeys(int(m) for m in ex.modes) if s.law.modes[m].tau > 0.0]
    label = (f"singular-arc continuation in r1 from the bang-off extremal at r1 = "
             f"{last.r1 * sc.length / AU:.4g} au")
    leg = Leg(s.law, s.a_c_nd, s.r0, last.r1, rtol=s.rtol)
    c = None
    for on in ons:
        # a grazing switch only (far outward, |d phi/dt| t1 ~ 1e-3; a fold of the family has 6
        # or more): else the search costs ~10 s for nothing
        cands = [(sx, np.concatenate([z[:3], [0.0], tj]))
                 for sx, tj in sg.singular_insertions(s.law, s.a_c_nd, ex, t1, on, max_rate=st.grazing_rate,
                                                      max_phi=st.grazing_phi)]
        if not cands:
            continue
        c = sg.continue_in_r1(leg, s.r1, cands, on, off, meter=s.meter, work_limit=limit,
                              tol=st.residual_tol, steps=st.structure)
        if c.success:
            break
    if c is None or not c.success:
        where = (f"; last verified at r1 = {c.r1_reached * sc.length / AU:.4g} au"
                 if c is not None and c.problem is not None else "")
        s.attempts.append(Attempt(label, False, False, math.nan, math.nan, 0 if c is None else c.steps,
                                  ("no grazing switch next to a coast arc" if c is None else c.message) + where))
        return False
    names = " -> ".join("(" + ", ".join("singular" if m == SINGULAR else s.law.modes[m].name for m in x) + ")"
                        for x in c.structures)
    keep_structure(s, c, label + f" ({c.steps} steps; structures {names})")
    return True


def keep_structure(s: Search, c: Any, label: str) -> None:
    """Record the verified multi-arc extremal of a successful structure continuation ``c``.

    Parameters
    ----------
    s : Search
        The search.
    c : StructureContinuation
        The successful continuation.
    label : str
        How it was found.
    """
    tof = c.problem.t1(c.z) * s.scales.time
    s.attempts.append(Attempt(label, True, True, c.check["residual"], tof, c.steps, c.check["note"]))
    s.found_multi.append(MultiArcCandidate(tof, c.problem, c.z.copy(), c.check, label))
