"""Structure changes of multi-arc extremals and their continuation in the final radius.

Where the bang-off family of extremals ends because a switch grazes zero (a singular arc is
born), :func:`singular_insertions` proposes structures with a singular arc inserted;
:func:`continue_in_r1` follows a multi-arc extremal in ln r1 with the one continuation driver
(:func:`esail.transfer.continuation.follow`), repairing the structure where it changes
(:func:`structure_repairs`: the singular throttle reaching 0 or 1, a bang arc's switching
function crossing zero).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from . import work
from .continuation import Path, Step, follow
from .multiarc import Leg, MultiArcProblem, check_structure, solve_structure
from .settings import StructureSteps
from .singular import SINGULAR, switching, switching_rate
from .work import WorkMeter

__all__ = ["insert_arc", "coast_switch_rates", "grazing_rate", "singular_insertions", "structure_repairs",
           "StructureContinuation", "continue_in_r1"]




def insert_arc(structure: Sequence[int], times: Sequence[float], t1: float, i: int, mode: int,
               t_a: float, t_b: float) -> tuple[list[int], list[float]]:
    """The structure with an arc of ``mode`` over [t_a, t_b] inside arc i.

    An interval that reaches an end of arc i puts the new arc next to that neighbour (or, when
    the neighbour has the same mode, moves their junction).

    Parameters
    ----------
    structure : sequence of int
        The mode per arc.
    times : sequence of float
        The m junction times.
    t1 : float
        The final time.
    i : int
        The arc the new one goes into.
    mode : int
        The new arc's mode.
    t_a, t_b : float
        Its interval.

    Returns
    -------
    tuple of list
        The new structure and junction times.
    """
    edges = [0.0, *[float(t) for t in times], float(t1)]
    lo, hi = edges[i], edges[i + 1]
    gap = 1e-6 * t1
    t_a, t_b = max(t_a, lo), min(t_b, hi)
    s, t = list(structure), list(edges[1:-1])
    if t_a <= lo + gap:                      # at the start of arc i
        if i > 0 and s[i - 1] == mode:
            t[i - 1] = t_b
            return s, t
        s[i:i] = [mode]
        new = [t_b]
    elif t_b >= hi - gap:                    # at its end
        if i < len(s) - 1 and s[i + 1] == mode:
            t[i] = t_a
            return s, t
        s[i + 1:i + 1] = [mode]
        new = [t_a]
    else:                                    # inside: (.., arc i, new, arc i, ..)
        s[i + 1:i + 1] = [mode, s[i]]
        new = [t_a, t_b]
    return s, sorted(t + new)


def coast_switch_rates(law: Any, a_c_nd: float, extremal: Any, t1: float) -> list[tuple[int, int, float]]:
    """The rate of the switching function at each switch between a coast and a thrust mode.

    Parameters
    ----------
    law : ControlLaw
        The control law.
    a_c_nd : float
        a_c r_E^n, canonical [-].
    extremal : Extremal
        The bang-off extremal with dense output.
    t1 : float
        Its flight time, canonical.

    Returns
    -------
    list of tuple
        (j, thrust mode, |d phi/dt| t1 / |lam|) at each such switch j (index into
        ``switch_t``), phi that thrust mode's switching function.
    """
    from ..core.propagate import NUMPY_OPS

    modes = [int(m) for m in extremal.modes]
    out = []
    for j, t in enumerate(extremal.switch_t):
        a, b = modes[j], modes[j + 1]
        taus = (law.modes[a].tau, law.modes[b].tau)
        if (taus[0] == 0.0) == (taus[1] == 0.0):
            continue
        on = b if taus[1] > 0.0 else a
        yj, _ = extremal.sample(np.array([float(t)]))
        y = list(yj[0])
        rate = float(switching_rate(y, list(law.modes[on].pars(a_c_nd)), NUMPY_OPS, law.exponent))
        out.append((j, on, abs(rate) * t1 / math.hypot(y[6], y[7])))
    return out


def grazing_rate(law: Any, a_c_nd: float, extremal: Any, t1: float) -> float:
    """min over the switches between a coast and a thrust mode of |d phi/dt| t1 / |lam|
    (:func:`coast_switch_rates`): near 0 where the bang-off family is about to end because a
    singular arc is born there (refined, Earth to 1.69 au at 1 mm/s^2: 1e-3; 1.5 au: 0.12), O(1)
    or more at an ordinary switch.

    Parameters
    ----------
    law : ControlLaw
        The control law.
    a_c_nd : float
        a_c r_E^n, canonical [-].
    extremal : Extremal
        The bang-off extremal with dense output.
    t1 : float
        Its flight time, canonical.

    Returns
    -------
    float
        The rate [-] (inf without such a switch).
    """
    return min((r for _, _, r in coast_switch_rates(law, a_c_nd, extremal, t1)), default=math.inf)


MAX_SWITCH_INSERTIONS = 4   # candidates at the switches, most tangential first
MAX_INNER_INSERTIONS = 2    # candidates inside the arcs, smallest |phi| first


def singular_insertions(law: Any, a_c_nd: float, extremal: Any, t1: float, on_mode: int,
                        width: float = 0.01, n: int = 2001, max_rate: float = math.inf,
                        max_phi: float = math.inf) -> list[tuple[list[int], list[float]]]:
    """Candidate structures with one new singular arc for a bang-off extremal.

    The extremal's family ends where its switching function grazes zero: a singular arc of
    length ``width`` t1 on the boundary of ``on_mode`` at each switch between a coast and that
    mode, most tangential first (|d phi/dt| small), then inside each such arc where |phi| is
    smallest (the first :data:`MAX_SWITCH_INSERTIONS` and :data:`MAX_INNER_INSERTIONS` of each).

    Parameters
    ----------
    law : ControlLaw
        The control law.
    a_c_nd : float
        a_c r_E^n, canonical [-].
    extremal : Extremal
        The bang-off extremal with dense output.
    t1 : float
        Its flight time, canonical.
    on_mode : int
        The thrust mode of the singular arc.
    width : float
        The new arc's length in units of t1 [-].
    n : int
        Samples of phi along the extremal.
    max_rate : float
        Only switches with |d phi/dt| t1 / |lam| at most this [-].
    max_phi : float
        Only inner points with |phi| / |lam| at most this [-].

    Returns
    -------
    list of tuple
        (structure, junction times) per candidate.
    """
    from ..core.propagate import NUMPY_OPS

    p = list(law.modes[on_mode].pars(a_c_nd))
    modes = [int(m) for m in extremal.modes]
    edges = [0.0, *[float(t) for t in extremal.switch_t], float(t1)]
    t = np.linspace(0.0, t1, n)
    Y, _ = extremal.sample(t)
    lam = np.hypot(Y[:, 6], Y[:, 7])
    phi = np.asarray(switching(list(Y.T), p, NUMPY_OPS), dtype=float) / lam
    w = width * t1
    off = {i for i, mo in enumerate(law.modes) if mo.tau == 0.0}
    cands: list[tuple[float, list[int], list[float]]] = []
    for js, on, rate in coast_switch_rates(law, a_c_nd, extremal, t1):
        j = js + 1                       # the switch is edges[j]
        if on != on_mode or rate > max_rate:
            continue                     # a singular arc lies between a coast and ``on_mode``
        half = min(0.5 * w, 0.45 * (edges[j] - edges[j - 1]), 0.45 * (edges[j + 1] - edges[j]))
        s = modes[:j] + [SINGULAR] + modes[j:]
        tj = edges[1:j] + [edges[j] - half, edges[j] + half] + edges[j + 1:-1]
        cands.append((rate, s, tj))
    inner: list[tuple[float, list[int], list[float]]] = []
    for i in range(len(modes)):
        if modes[i] != on_mode and modes[i] not in off:
            continue
        m = (t > edges[i] + w) & (t < edges[i + 1] - w)
        if not np.any(m):
            continue
        k = int(np.argmin(np.abs(phi[m])))
        tc = float(t[m][k])
        s, tj = insert_arc(modes, edges[1:-1], t1, i, SINGULAR, tc - 0.5 * w, tc + 0.5 * w)
        if abs(phi[m][k]) <= max_phi:
            inner.append((float(abs(phi[m][k])), s, tj))
    return [(s, tj) for _, s, tj in sorted(cands, key=lambda c: c[0])[:MAX_SWITCH_INSERTIONS]] + \
        [(s, tj) for _, s, tj in sorted(inner, key=lambda c: c[0])[:MAX_INNER_INSERTIONS]]


def structure_repairs(mp: MultiArcProblem, z: np.ndarray, chk: dict[str, Any], off_mode: int,
                      min_width: float = 2e-3) -> list[tuple[list[int], list[float]]]:
    """Candidate structures for a multi-arc solution whose check failed because the singular
    throttle leaves [0, 1] (a coast arc, or a full-thrust arc, starts inside or next to the
    singular arc where tau_s < 0 or > 1) or a bang arc's mode disagrees with the control law
    (the law's mode is inserted where it differs).

    Parameters
    ----------
    mp : MultiArcProblem
        The problem.
    z : numpy.ndarray
        Its converged unknowns.
    chk : dict
        Its failed :func:`~esail.transfer.multiarc.check_structure`.
    off_mode : int
        The law's coast mode.
    min_width : float
        The shortest new arc, in units of t1 [-].

    Returns
    -------
    list of tuple
        (structure, junction times) per candidate.
    """
    if "t" not in chk:
        return []
    t1 = mp.t1(z)
    times = list(z[4:])
    t, tau, arc = chk["t"], chk["tau"], chk["arc"]
    out = []
    law = mp.law
    g = law.event_values(chk["Y"][:, 6], chk["Y"][:, 7])
    law_mode = np.argmax(g, axis=1)
    for i, mode in enumerate(mp.structure):
        m = arc == i
        ti = t[m]
        if mode == SINGULAR:
            lo, hi = float(ti[0]), float(ti[-1])
            for bad, new in ((tau[m] < 0.0, off_mode), (tau[m] > 1.0, mp.on_mode)):
                if not np.any(bad):
                    continue
                ta, tb = float(ti[bad].min()), float(ti[bad].max())
                # the new arc is longer than the run of samples out of range (by about 1.6
                # when it is born at an end of the singular arc): a few lengths are tried,
                # as a short guess converges to the spurious zero-length root
                for k in (1.5, 3.0, 6.0):
                    w = max(k * (tb - ta), min_width * t1)
                    if tb >= hi - 1e-9 * t1:
                        out.append(insert_arc(mp.structure, times, t1, i, new, hi - w, hi))
                    elif ta <= lo + 1e-9 * t1:
                        out.append(insert_arc(mp.structure, times, t1, i, new, lo, lo + w))
                    else:
                        mid = 0.5 * (ta + tb)
                        out.append(insert_arc(mp.structure, times, t1, i, new, mid - 0.5 * w, mid + 0.5 * w))
        else:
            wrong = (law_mode[m] != mode)
            wrong[[0, -1]] = False
            if np.any(wrong):
                ta, tb = float(ti[wrong].min()), float(ti[wrong].max())
                new = int(np.bincount(law_mode[m][wrong]).argmax())
                half = max(0.5 * (tb - ta), 0.5 * min_width * t1)
                out.append(insert_arc(mp.structure, times, t1, i, new, 0.5 * (ta + tb) - half,
                                      0.5 * (ta + tb) + half))
    return out


@dataclass
class StructureContinuation:
    """Outcome of :func:`continue_in_r1`.

    Parameters
    ----------
    success : bool
        Whether it reached the final radius.
    message : str
        Where and why it stopped.
    problem : MultiArcProblem or None
        The last verified solution's problem.
    z : numpy.ndarray or None
        Its unknowns.
    check : dict or None
        Its :func:`~esail.transfer.multiarc.check_structure`.
    r1_reached : float
        The last verified final radius, canonical.
    steps : int
        Steps taken.
    structures : list of tuple of int
        The structures met, in order.
    """

    success: bool
    message: str
    problem: MultiArcProblem | None
    z: np.ndarray | None
    check: dict[str, Any] | None
    r1_reached: float
    steps: int
    structures: list[tuple[int, ...]] = field(default_factory=list)


class _Solver:
    """Multi-arc solves at one radius, counted, with the repairs of a changed structure."""

    def __init__(self, leg: Leg, on_mode: int, off_mode: int, tol: float, work_limit: float,
                 meter: WorkMeter | None) -> None:
        self.leg, self.on_mode, self.off_mode = leg, on_mode, off_mode
        self.tol, self.work_limit, self.meter = tol, work_limit, meter
        self.solves = 0

    def solve(self, structure: Sequence[int], z: np.ndarray, x: float) -> tuple[Any, Any, Any]:
        """(problem, ShootResult, check) at ln r1 = x; check None when not converged."""
        self.solves += 1
        leg = dataclasses.replace(self.leg, r1=math.exp(x), theta_goal=None, target_rate=0.0)
        try:
            mp, res = solve_structure(leg, structure, self.on_mode, z, tol=self.tol, work_limit=self.work_limit,
                                      meter=self.meter)
        except ValueError:
            return None, None, None
        if res is None or not res.success:
            return mp, res, None
        return mp, res, check_structure(mp, res.z)

    def repaired(self, structure: Sequence[int], z: np.ndarray, x: float) -> tuple[Any, Any, Any]:
        """:meth:`solve`, and where it converged but the structure changed, the repairs."""
        mp, res, chk = self.solve(structure, z, x)
        if chk is not None and not chk["ok"]:
            for s_r, z_r in structure_repairs(mp, res.z, chk, self.off_mode):
                mp_r, res_r, chk_r = self.solve(s_r, np.concatenate([res.z[:4], z_r]), x)
                if chk_r is not None and chk_r["ok"]:
                    return mp_r, res_r, chk_r
        return mp, res, chk


def continue_in_r1(leg: Leg, r1_to: float, candidates: Sequence[tuple[Sequence[int], np.ndarray]], on_mode: int,
                   off_mode: int, *, meter: WorkMeter | None = None, work_limit: float = math.inf,
                   tol: float = 1e-10, steps: StructureSteps = StructureSteps(),
                   log: Any = None) -> StructureContinuation:
    """Continuation of the free-final-angle multi-arc extremal in ln r1 from ``leg.r1`` to ``r1_to``.

    It starts from the first of ``candidates`` that converges to a verified extremal one small
    step on (within ``steps.candidate_work`` work units). Each step is predicted by the secant
    through the last two solutions of the same structure and halved when it fails; where the
    check of a converged step fails because the structure changed, the repaired structures of
    :func:`structure_repairs` are solved at the same radius, and arcs that shrink to nothing are
    dropped (:func:`~esail.transfer.multiarc.solve_structure`).

    Parameters
    ----------
    leg : Leg
        The problem at the start (free final angle; ``leg.r1`` the start radius, canonical).
    r1_to : float
        The final radius to reach, canonical.
    candidates : sequence of tuple
        (structure, z) to start from, best first.
    on_mode, off_mode : int
        The law's thrust mode of the singular arcs and its coast mode.
    meter : WorkMeter or None
        The search's work meter.
    work_limit : float
        Work limit of the whole continuation.
    tol : float
        Shooting tolerance [-].
    steps : StructureSteps
        The step control.
    log : callable or None
        Called with a line per accepted step.

    Returns
    -------
    StructureContinuation
        The outcome.
    """
    x0, x_end = math.log(leg.r1), math.log(r1_to)
    sgn = 1.0 if x_end > x0 else -1.0
    sv = _Solver(leg, on_mode, off_mode, tol, work_limit, meter)
    step = sgn * min(steps.first_step, abs(x_end - x0))
    start, step = _first_step(sv, candidates, x0, step, steps)
    if start is None:
        return StructureContinuation(False, "no candidate structure converged to a verified extremal", None,
                                     None, None, leg.r1, 0)
    x, mp, z, chk = start
    st = {"mp": mp, "z": z, "chk": chk, "path": [(x, mp.structure, z)], "structures": [mp.structure],
          "n": 1, "fail": ("", x)}
    path = Path(x, x_end, sgn * min(abs(step) * 2.0, steps.max_step), max_step=steps.max_step,
                min_step=steps.min_step, tol=1e-12)

    def exhausted() -> str | None:
        if work.spent(meter) > work_limit or sv.solves > steps.max_solves:
            return "work budget spent" if sv.solves <= steps.max_solves else "too many steps"
        return None

    why = follow(path, lambda xn: _structure_step(sv, st, path, xn, steps, log), exhausted)
    out = (st["mp"], st["z"], st["chk"], math.exp(path.x), st["n"], st["structures"])
    if why == "reached":
        return StructureContinuation(True, "reached r1", *out)
    if why == "lost":
        note, xn = st["fail"]
        return StructureContinuation(False, f"lost at r1 = {math.exp(xn):.6g} ({note})", *out)
    return StructureContinuation(False, why, *out)


def _first_step(sv: _Solver, candidates: Sequence[tuple[Sequence[int], np.ndarray]], x0: float, step: float,
                steps: StructureSteps) -> tuple[Any, float]:
    """The first step from the candidate structures (and a quarter of it): (start or None, step)."""
    start = None
    w_cand = min(sv.work_limit, work.spent(sv.meter) + steps.candidate_work)
    for _ in range(2):
        if start is not None or abs(step) < steps.min_step:
            break
        xn = x0 + step
        for structure, z in candidates:
            if work.spent(sv.meter) > w_cand:
                break
            # repaired too: next to a singular arc a short arc may collapse onto its spurious
            # zero-length root
            mp, res, chk = sv.repaired(structure, np.asarray(z, dtype=float), xn)
            if chk is not None and chk["ok"]:
                start = (xn, mp, res.z, chk)
                break
        else:
            step /= 4.0
            continue
        break
    return start, step


def _structure_step(sv: _Solver, st: dict[str, Any], path: Path, xn: float, steps: StructureSteps,
                    log: Any) -> Step | tuple[Step, float]:
    """One step of the structure continuation to ln r1 = ``xn``."""
    mp, z, x = st["mp"], st["z"], path.x
    hist = st["path"]
    if len(hist) >= 2 and hist[-2][1] == hist[-1][1]:
        (xa, _, za), (xb, _, zb) = hist[-2], hist[-1]
        zg = zb + (zb - za) * (xn - xb) / (xb - xa)
    else:
        zg = z
    mpn, res, chkn = sv.repaired(mp.structure, zg, xn)
    if chkn is not None and not chkn["ok"] and mpn.structure == mp.structure:
        # the structure changes between x and xn, and its repair failed at xn. Halving the step
        # would only bring the trial closer to where the new arc is born, where it is shortest
        # and its junction least determined (the shooting falls onto its spurious zero-length
        # root, or converges too slowly, depending on the last bits of the guess). So the old
        # structure, which still converges past the change, is followed on and the repair tried
        # where the new arc is longer
        past = _past_change(sv, mp, z, x, xn, res.z, path, steps)
        if past is not None:
            xn, mpn, res, chkn = past
    if chkn is None or not chkn["ok"]:
        note = chkn["note"] if chkn is not None else (res.message if res is not None else "not converged")
        st["fail"] = (note, xn)
        return Step.REJECT
    st["mp"], st["z"], st["chk"] = mpn, res.z, chkn
    if log is not None:
        log(f"r1 = {math.exp(xn):.6g}: {mpn.structure}, t1 = {mpn.t1(res.z):.6g}, junctions "
            f"{np.round(res.z[4:], 4).tolist()}")
    if mpn.structure != st["structures"][-1]:
        st["structures"].append(mpn.structure)
    hist.append((xn, mpn.structure, res.z))
    st["n"] += 1
    return Step.ACCEPT, xn


def _past_change(sv: _Solver, mp: Any, z: np.ndarray, x: float, xn: float, zn: np.ndarray, path: Path,
                 steps: StructureSteps) -> tuple[float, Any, Any, Any] | None:
    """The old structure followed past a change, the repair tried at each step on."""
    xo, zo = xn, zn
    x_end, step = path.x_end, path.step
    for _ in range(steps.past_change_steps):
        if abs(x_end - xo) <= 1e-12:
            break
        xp = x_end if abs(x_end - xo) <= abs(step) * 1.0001 else xo + step
        zp = zo + (zo - z) * (xp - xo) / (xo - x)      # secant through the last solution
        mpo, reso, chko = sv.repaired(mp.structure, zp, xp)
        if chko is not None and chko["ok"]:
            return xp, mpo, reso, chko
        if reso is None or not reso.success or mpo.structure != mp.structure:
            break
        xo, zo = xp, reso.z
    return None
