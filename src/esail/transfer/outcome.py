"""The :class:`~esail.transfer.results.TransferResult` of a search, from its verified candidates.

The fastest verified candidate is returned: a multi-arc extremal (singular arcs) where it is
faster than every bang-off one and agrees with a direct solution within the collocation's
accuracy, else a direct solution (fixed final angle) where it is faster, else the fastest
bang-off extremal; with none, a failed result that says what was tried.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..constants import DAY
from ..scales import Scales
from .kernels import Extremal
from .hamiltonian import N_STATE, CircleLaw
from .results import Seed, TransferHistory, TransferResult, TransferStatus
from .search import Search
from .shooting import ShootingProblem
from .verify import direct_checks, h_values
from .work import SearchTimeout

__all__ = ["Request", "build_result", "timeout_result", "extremal_history", "multiarc_history"]


@dataclass(frozen=True)
class Request:
    """What was asked (SI), for the result.

    Parameters
    ----------
    r0, r1 : float
        Radii [m].
    a_c : float
        Characteristic acceleration [m/s^2].
    theta1 : float or None
        Fixed final angle [rad] (None: free).
    moving_target : bool
        Whether the target moves (rendezvous).
    t_start : float
        :func:`time.perf_counter` at the start of the search [s].
    """

    r0: float
    r1: float
    a_c: float
    theta1: float | None
    moving_target: bool
    t_start: float

    def common(self, s: Search) -> dict[str, Any]:
        """The fields every result of ``s`` shares."""
        return dict(r0=self.r0, r1=self.r1, a_c=self.a_c, law=s.law.describe(), model=s.model,
                    theta1=self.theta1, moving_target=self.moving_target, attempts=tuple(s.attempts),
                    seconds=time.perf_counter() - self.t_start)


_NAN_FIELDS = dict(tof=math.nan, revolutions=math.nan, theta_final=math.nan, switch_times=(), coast_arcs=(),
                   arc_modes=(), delta0=math.nan, lam0=(math.nan,) * 4, h_drift=math.nan, structure_ok=False)


def timeout_result(s: Search, req: Request, exc: SearchTimeout) -> TransferResult:
    """The result of a search cut short by the outer wall-clock guard.

    Parameters
    ----------
    s : Search
        The search.
    req : Request
        What was asked.
    exc : SearchTimeout
        The guard's exception.

    Returns
    -------
    TransferResult
        A failed result with status ``TIME_LIMIT``.
    """
    n_ver = len(s.found) + len(s.found_multi) + len(s.found_direct)
    msg = (f"time limit: {exc}, before the search's work budget was spent (a machine slower than the "
           f"budget assumes, or a larger budget than the guard allows: raise time_limit); "
           f"{n_ver} verified candidate(s) so far, {len(s.attempts)} attempt(s); best residual {s.best_residual:.3g}")
    return TransferResult(success=False, status=TransferStatus.TIME_LIMIT, message=msg, method="none",
                          residual=s.best_residual, work=exc.spent, **_NAN_FIELDS, **req.common(s))


def build_result(s: Search, req: Request) -> TransferResult:
    """The result of a finished search.

    Parameters
    ----------
    s : Search
        The search.
    req : Request
        What was asked.

    Returns
    -------
    TransferResult
        The fastest verified candidate, or a failed result.
    """
    t_ind = min((f.tof for f in s.found), default=math.inf)
    t_multi = min((f.tof for f in s.found_multi), default=math.inf)
    t_dir = min((f.tof for f in s.found_direct), default=math.inf)
    if t_multi < math.inf and t_multi < t_ind * (1 - 1e-9) and t_multi <= t_dir * (1 + 1e-3):
        # an extremal with singular arcs (preferred to a direct solution within its accuracy)
        return _multiarc_result(s, next(f for f in s.found_multi if f.tof == t_multi), req)
    if t_dir < math.inf and t_dir < t_ind * (1 - 1e-9):
        return _direct_result(s, next(f for f in s.found_direct if f.tof == t_dir), req)
    if not s.found:
        return _failed_result(s, req)
    return _extremal_result(s, req)


_KINDS = (("starts", "start "), ("time reversal", "time-reversed"), ("continuation in a_c", "continuation in a_c"),
          ("continuation in r1", "continuation in r1 from r1"), ("chain of final orbits", "chain of"),
          ("singular-arc continuation", "singular-arc continuation"), ("direct collocation", "direct collocation"),
          ("fixed final angle", "final angle"))


def _failed_result(s: Search, req: Request) -> TransferResult:
    """No verified candidate: what was tried and the best residual."""
    attempts = s.attempts
    conv = [a for a in attempts if a.converged]
    status = TransferStatus.NOT_VERIFIED if conv else TransferStatus.NOT_CONVERGED
    what = (f"{len(conv)} extremal(s) converged but failed verification ({conv[0].note})" if conv
            else "no start converged")
    if req.theta1 is not None and any(a.verified for a in attempts):
        fixed = [a for a in attempts if "final angle" in a.start]
        what = ("the free-angle problem converged, but not the fixed final angle: "
                + "; ".join(f"{a.start}: {a.note}" for a in fixed[-3:]))
    kinds = [k for k, key in _KINDS if any(key in a.start for a in attempts)]
    msg = (f"{what}; tried {len(attempts)} attempt(s) ({', '.join(kinds) or 'none'}); best residual "
           f"{s.best_residual:.3g}")
    return TransferResult(success=False, status=status, message=msg, method="none", residual=s.best_residual,
                          **_NAN_FIELDS, **req.common(s))


def _extremal_result(s: Search, req: Request) -> TransferResult:
    """The fastest verified bang-off extremal."""
    best = s.fastest()
    tof, z, chk, sp = best.tof, best.z, best.check, best.problem
    sc = s.scales
    ex = chk.extremal
    c = 1.0 / chk.scale
    # physical costates: lam / (H - lam_theta n_T)
    hist = extremal_history(sp, z, ex, c, s.settings.n_output, sc)
    switch = tuple(float(t) * sc.time for t in ex.switch_t)
    edges = [0.0, *ex.switch_t, sp.t1(z)]
    names = [s.law.modes[m].name for m in ex.modes]
    coasts = tuple((edges[i] * sc.time, edges[i + 1] * sc.time) for i, m in enumerate(ex.modes)
                   if s.law.modes[m].tau == 0.0)
    lam0 = (z[1] * c * sc.time / sc.length, (z[3] if sp.fixed else 0.0) * c * sc.time,
            math.cos(z[0]) * c * sc.time ** 2 / sc.length, math.sin(z[0]) * c * sc.time ** 2 / sc.length)
    n_other = len({round(f.tof / DAY, 3) for f in s.found}) - 1
    method = best.start + (f"; fastest of {len(s.found)} verified extremals "
                           f"({n_other} other distinct flight time{'s' if n_other != 1 else ''})"
                           if len(s.found) > 1 else "")
    msg = (f"converged and verified: {tof / DAY:.2f} days, {len(switch)} switch(es), residual "
           f"{chk.residual:.1e}, H drift {chk.h_drift:.1e}")
    seed = Seed(tuple(float(x) for x in z), req.r0, req.r1, req.a_c, s.law.describe(), sp.theta_goal)
    return TransferResult(success=True, status=TransferStatus.OK, message=msg, method=method, tof=tof,
                          revolutions=float(ex.y1[1]) / (2 * math.pi), theta_final=float(ex.y1[1]),
                          switch_times=switch, coast_arcs=coasts, arc_modes=tuple(names), delta0=float(z[0]),
                          lam0=lam0, residual=chk.residual, h_drift=chk.h_drift, structure_ok=chk.structure_ok,
                          history=hist, seed=seed, **req.common(s))


def _direct_result(s: Search, cand: Any, req: Request) -> TransferResult:
    """A direct solution (fixed final angle with singular arcs): the history at the fine mesh's
    nodes, costates from its multipliers (H = 1 at t0)."""
    fine, coarse = cand.fine, cand.coarse
    L, T = s.scales.length, s.scales.time
    dc = direct_checks(s.law, fine, coarse, s.settings)
    lam = fine.lam_nd
    delta = np.arctan2(lam[3], lam[2])
    ctl = s.law.controls(fine.nu if isinstance(s.law, CircleLaw) else delta)   # refined: nu* = delta
    sw = s.law.controls(delta)["switching"]
    names = {0: "off", 1: "on", 2: "singular"}
    arcs = dc["arcs"]
    hist = TransferHistory(
        t=fine.t, r=fine.r, theta=fine.theta, u=fine.u, v=fine.v,
        lam_r=lam[0] * T / L, lam_theta=lam[1] * T, lam_u=lam[2] * T * T / L, lam_v=lam[3] * T * T / L,
        delta=delta, alpha=fine.alpha, alpha_n=ctl["alpha_n"], gamma=ctl["gamma"], tau=fine.tau,
        switching=sw, h=fine.r * fine.v, hamiltonian=fine.h_nd, arc=dc["arc_index"])
    lam0 = (lam[0, 0] * T / L, lam[1, 0] * T, lam[2, 0] * T * T / L, lam[3, 0] * T * T / L)
    sing = tuple(dc["singular"])
    msg = (f"converged by direct collocation: {fine.tof / DAY:.2f} days, {len(sing)} singular arc(s) "
           f"(throttle strictly between 0 and 1, which the bang-off indirect method does not represent); "
           f"{fine.segments} and {coarse.segments} segments differ by {dc['mesh_difference']:.1e}"
           + ("" if dc["structure_ok"] else "; the multipliers' switching function disagrees with the "
              "throttle at some nodes (a local optimum of the collocation problem is possible)"))
    return TransferResult(success=True, status=TransferStatus.DIRECT, message=msg, method=cand.label, tof=fine.tof,
                          revolutions=float(fine.theta[-1]) / (2 * math.pi), theta_final=float(fine.theta[-1]),
                          switch_times=tuple(a[2] for a in arcs[:-1]),
                          coast_arcs=tuple((a, b) for k, a, b in arcs if k == 0),
                          arc_modes=tuple(names[k] for k, _, _ in arcs), delta0=float(delta[0]), lam0=lam0,
                          residual=dc["residual"], h_drift=dc["h_drift"], structure_ok=dc["structure_ok"],
                          history=hist, seed=None, solver="direct", singular_arcs=sing,
                          mesh_difference=dc["mesh_difference"], **req.common(s))


def extremal_history(sp: ShootingProblem, z: np.ndarray, ex: Extremal, scale: float, n: int,
                     sc: Scales) -> TransferHistory:
    """The SI history of a bang-off extremal.

    Parameters
    ----------
    sp : ShootingProblem
        The problem.
    z : numpy.ndarray
        Its unknowns.
    ex : Extremal
        The extremal with dense output.
    scale : float
        Costate scale (1 / (H - lam_theta n_T)).
    n : int
        Samples (besides both ends of every arc).
    sc : Scales
        The canonical units.

    Returns
    -------
    TransferHistory
        The history.
    """
    t1 = sp.t1(z)
    edges = [0.0, *ex.switch_t, t1]
    ts, arcs = [], []
    base = np.linspace(0.0, t1, n)
    for i in range(len(edges) - 1):
        a, b = edges[i], edges[i + 1]
        seg = np.concatenate([[a], base[(base > a) & (base < b)], [b]])
        ts.append(seg)
        arcs.append(np.full(len(seg), i))
    t = np.concatenate(ts)
    arc = np.concatenate(arcs)
    Y = np.empty((len(t), N_STATE))
    for i in range(len(edges) - 1):
        sel = arc == i
        _, _, dense = ex.arcs[i]
        Y[sel] = dense(np.clip(t[sel], dense.t_min, dense.t_max))[:, :N_STATE]
    modes = np.asarray(ex.modes, dtype=int)[arc]
    H = h_values(sp, Y, modes) * scale
    tau = np.array([m.tau for m in sp.law.modes], dtype=float)[modes]
    return _history_from(sp.law, sc, t, Y, scale, tau, H, arc)


def _history_from(law: Any, sc: Scales, t: np.ndarray, Y: np.ndarray, c: float, tau: np.ndarray,
                  H: np.ndarray, arc: np.ndarray) -> TransferHistory:
    """A TransferHistory from canonical samples ``Y`` with costate scale ``c``."""
    L, T = sc.length, sc.time
    V = L / T
    delta = np.arctan2(Y[:, 7], Y[:, 6])
    ctl = law.controls(delta)
    return TransferHistory(
        t=t * T, r=Y[:, 0] * L, theta=Y[:, 1], u=Y[:, 2] * V, v=Y[:, 3] * V,
        lam_r=Y[:, 4] * c * T / L, lam_theta=Y[:, 5] * c * T,
        lam_u=Y[:, 6] * c * T * T / L, lam_v=Y[:, 7] * c * T * T / L,
        delta=delta, alpha=ctl["alpha"], alpha_n=ctl["alpha_n"], gamma=ctl["gamma"], tau=tau,
        switching=ctl["switching"], h=Y[:, 0] * Y[:, 3] * L * V, hamiltonian=H, arc=arc)


def multiarc_history(s: Search, chk: dict[str, Any]) -> TransferHistory:
    """The SI history of a verified multi-arc extremal from its check's samples.

    Parameters
    ----------
    s : Search
        The search (law and scales).
    chk : dict
        :func:`~esail.transfer.multiarc.check_structure`'s outcome.

    Returns
    -------
    TransferHistory
        The history.
    """
    c = 1.0 / chk["scale"]
    return _history_from(s.law, s.scales, chk["t"], chk["Y"], c, chk["tau"], chk["H"] * c, chk["arc"])


def _multiarc_result(s: Search, cand: Any, req: Request) -> TransferResult:
    """A verified multi-arc extremal (bang and singular arcs)."""
    from .singular import SINGULAR

    mp, z, chk = cand.problem, cand.z, cand.check
    L, T = s.scales.length, s.scales.time
    c = 1.0 / chk["scale"]
    tau, arc = chk["tau"], chk["arc"]
    hist = multiarc_history(s, chk)
    edges = [e * T for e in mp.times(z)]
    is_sing = [m == SINGULAR for m in mp.structure]
    names = tuple("singular" if x else s.law.modes[m].name for x, m in zip(is_sing, mp.structure))
    coasts = tuple((edges[i], edges[i + 1]) for i, m in enumerate(mp.structure)
                   if not is_sing[i] and s.law.modes[m].tau == 0.0)
    sing = tuple((edges[i], edges[i + 1]) for i in range(len(is_sing)) if is_sing[i])
    tau_s = tau[np.isin(arc, [i for i in range(len(is_sing)) if is_sing[i]])]
    lam0 = (z[1] * c * T / L, z[3] * c * T, math.cos(z[0]) * c * T * T / L, math.sin(z[0]) * c * T * T / L)
    tof = edges[-1]
    ex = chk["extremal"]
    # a free-angle extremal passes its structure on (a neighbour continues it in r1)
    seed = (Seed(tuple(float(v) for v in z), req.r0, req.r1, req.a_c, s.law.describe(),
                 structure=tuple(mp.structure), on_mode=mp.on_mode) if mp.theta_goal is None else None)
    msg = (f"converged and verified: {tof / DAY:.2f} days, {len(sing)} singular arc(s) (throttle "
           f"{np.min(tau_s):.3g}-{np.max(tau_s):.3g}), {len(edges) - 2} switch(es), residual "
           f"{chk['residual']:.1e}, H drift {chk['h_drift']:.1e}")
    return TransferResult(success=True, status=TransferStatus.OK, message=msg, method=cand.label, tof=tof,
                          revolutions=float(ex.y1[1]) / (2 * math.pi), theta_final=float(ex.y1[1]),
                          switch_times=tuple(edges[1:-1]), coast_arcs=coasts, arc_modes=names, delta0=float(z[0]),
                          lam0=lam0, residual=chk["residual"], h_drift=chk["h_drift"],
                          structure_ok=chk["structure_ok"], history=hist, seed=seed, solver="indirect",
                          singular_arcs=sing, **req.common(s))
