"""Multi-arc shooting with a prescribed structure of bang and singular arcs (canonical units).

Where the minimum-time optimum has singular arcs (throttle strictly between 0 and 1, see
:mod:`esail.transfer.singular`), the bang-off shooting of :mod:`esail.transfer.shooting` does
not represent it. :class:`MultiArcProblem` integrates a prescribed sequence of arcs (the law's
modes, :data:`~esail.transfer.singular.SINGULAR` for a singular arc) with the junction times as
unknowns; :func:`solve_structure` solves it (dropping arcs that shrink to nothing) and
:func:`check_structure` verifies the result.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from . import work
from .kernels import MAX_STEPS_PER_ARC
from .hamiltonian import N_STATE, ControlLaw
from .singular import SINGULAR, legendre_clebsch, singular_system, singular_throttle, switching, switching_rate
from .work import WorkMeter

__all__ = ["Leg", "ArcExtremal", "MultiArcProblem", "structure_from_direct", "drop_arc", "solve_structure",
           "check_structure"]

_LOCAL = threading.local()     # the compiled singular-arc propagators, one set per thread


@dataclass(frozen=True)
class Leg:
    """A circle-to-circle problem in canonical units.

    Parameters
    ----------
    law : ControlLaw
        The control law.
    a_c_nd : float
        a_c r_E^n, canonical [-].
    r0, r1 : float
        Initial and final radii, canonical [-].
    theta_goal : float or None
        The total final angle goal [rad] (None: free final angle, lam_theta = 0).
    target_rate : float
        The target's angular rate, canonical (0: a fixed goal).
    rtol : float
        Integration tolerance [-].
    """

    law: ControlLaw
    a_c_nd: float
    r0: float
    r1: float
    theta_goal: float | None = None
    target_rate: float = 0.0
    rtol: float = 1e-12

def _singular_propagator(exponent: float, rtol: float) -> Any:
    """The Propagator of the singular-arc system (one per thread; compiled once)."""
    from ..core.propagate import Propagator

    cache = getattr(_LOCAL, "cache", None)
    if cache is None:
        cache = _LOCAL.cache = {}
    key = (float(exponent), float(rtol))
    if key not in cache:
        cache[key] = Propagator(singular_system(exponent), rtol=rtol, max_steps=MAX_STEPS_PER_ARC)
    return cache[key]


@dataclass
class ArcExtremal:
    """An extremal integrated along a prescribed structure (canonical units).

    Parameters
    ----------
    success : bool
        Whether every arc integrated.
    message : str
        What happened.
    y1 : numpy.ndarray
        The final state and costates.
    junction_y : list of numpy.ndarray
        The state at each junction.
    arcs : list of tuple
        (t_a, t_b, dense output) per arc.
    """

    success: bool
    message: str
    y1: np.ndarray
    junction_y: list[np.ndarray] = field(default_factory=list)
    arcs: list[tuple[float, float, Any]] = field(default_factory=list)   # (t_a, t_b, dense)


class MultiArcProblem:
    """The fixed-final-angle TPBVP with a prescribed arc structure (Quarta & Mengali 2016,
    Eqs. 11-14, 19-22 and 27; singular arcs as in the module docstring).

    ``structure``: the mode index of each arc (:data:`SINGULAR` for a singular arc on the
    boundary of ``on_mode``). Unknowns z = (delta0, lam_r0, ln t1, lam_theta, t_1, ..., t_m),
    the junction times t_j [-] between the arcs. Residuals: the four boundary conditions of
    :class:`~esail.transfer.shooting.ShootingProblem`, then per junction the exit function of
    a bang arc (bang -> bang: one), phi and d phi/dt (bang -> singular: two; the arc is entered
    tangentially), nothing (singular -> bang). Square when every singular arc is interior. The
    Jacobian is by central differences (a handful of arcs; each evaluation is one propagation).

    Parameters
    ----------
    leg : Leg
        The problem (law, a_c, radii, goal, tolerance).
    structure : sequence of int
        The mode index of each arc.
    on_mode : int
        The thrust mode whose boundary the singular arcs lie on.
    meter : WorkMeter or None
        The search's work meter, charged with every integration.

    Raises
    ------
    ValueError
        If a singular arc is the first or the last.
    """

    def __init__(self, leg: Leg, structure: Sequence[int], on_mode: int, meter: WorkMeter | None = None) -> None:
        from .kernels import propagator_for

        law = leg.law
        self.leg, self.meter = leg, meter
        self.law, self.a_c_nd, self.r0, self.r1 = law, float(leg.a_c_nd), float(leg.r0), float(leg.r1)
        self.theta_goal = None if leg.theta_goal is None else float(leg.theta_goal)
        self.target_rate, self.rtol = float(leg.target_rate), float(leg.rtol)
        rtol = self.rtol
        self.structure = tuple(int(s) for s in structure)
        self.on_mode = int(on_mode)
        if self.structure[0] == SINGULAR or self.structure[-1] == SINGULAR:
            raise ValueError("singular arcs must be interior")
        self.v0, self.v1 = 1.0 / math.sqrt(self.r0), 1.0 / math.sqrt(self.r1)
        self.m = len(self.structure) - 1
        self.n_unknown = 4 + self.m
        self.fixed = True
        self.nfev = 0
        self.bang = propagator_for(0, law.exponent, rtol)
        self.sing = _singular_propagator(law.exponent, rtol)
        never = [0.0, 0.0, -1.0]      # an exit event that cannot fire: g = |lam| > 0
        self._bang_pars = [np.array(mo.pars(self.a_c_nd)[:4] + never) for mo in law.modes]
        self._on_pars = np.array(law.modes[self.on_mode].pars(self.a_c_nd))

    # --- unknowns --------------------------------------------------------------------------
    def t1(self, z: np.ndarray) -> float:
        """The flight time, canonical."""
        return math.exp(z[2])

    def times(self, z: np.ndarray) -> list[float]:
        """t0 = 0, the junction times and t1, canonical."""
        return [0.0, *[float(t) for t in z[4:]], self.t1(z)]

    def initial_state(self, z: np.ndarray) -> np.ndarray:
        """The initial state and costates of ``z``."""
        return np.array([self.r0, 0.0, 0.0, self.v0, z[1], z[3], math.cos(z[0]), math.sin(z[0])])

    def clip(self, z: np.ndarray) -> np.ndarray:
        """delta0 wrapped; the junction times kept in order inside (0, t1)."""
        z = np.array(z, dtype=float)
        z[0] = math.remainder(z[0], 2.0 * math.pi)
        t1 = self.t1(z)
        gap = 1e-6 * t1
        lo = gap
        for j in range(4, len(z)):
            z[j] = min(max(z[j], lo), t1 - gap * (len(z) - j))
            lo = z[j] + gap
        return z

    # --- propagation -----------------------------------------------------------------------
    def propagate(self, z: np.ndarray, dense: bool = False) -> ArcExtremal:
        """Integrate the arcs of ``z`` (with dense output if ``dense``)."""
        y = self.initial_state(z)
        ts = self.times(z)
        junction, arcs = [], []
        for i, mode in enumerate(self.structure):
            ta, tb = ts[i], ts[i + 1]
            if mode == SINGULAR:
                prop, pars = self.sing, self._on_pars[:4]
            else:
                prop, pars = self.bang, self._bang_pars[mode]
            if tb > ta:
                res = (prop.propagate(y, ta, tb, pars, dense=True) if dense
                       else prop.advance(y, ta, tb, pars))
                work.charge(self.meter, res.n_steps)
                if not res.success or not np.all(np.isfinite(res.y_final)):
                    return ArcExtremal(False, f"arc {i} failed at t = {res.t_final:.6g}: {res.message}", y,
                                       junction, arcs)
                if dense:
                    arcs.append((ta, tb, res.dense))
                y = res.y_final[:N_STATE].copy()
            if i < self.m:
                junction.append(y.copy())
        return ArcExtremal(True, "reached t1", y, junction, arcs)

    def residual(self, ex: ArcExtremal, z: np.ndarray) -> np.ndarray:
        """The boundary and junction residuals."""
        from ..core.propagate import NUMPY_OPS

        y = ex.y1
        F = [(y[0] - self.r1) / self.r1, y[2] / self.v1, (y[3] - self.v1) / self.v1,
             z[3] if self.theta_goal is None else y[1] - (self.theta_goal + self.target_rate * self.t1(z))]
        p = list(self._on_pars)
        for j, yj in enumerate(ex.junction_y):
            before, after = self.structure[j], self.structure[j + 1]
            lam = math.hypot(yj[6], yj[7])
            if after == SINGULAR:
                F.append(switching(list(yj), p, NUMPY_OPS) / lam)
                F.append(switching_rate(list(yj), p, NUMPY_OPS, self.law.exponent) / lam)
            elif before != SINGULAR:
                e_u, e_v, e_abs = self.law.modes[before].event
                F.append((e_u * yj[6] + e_v * yj[7]) / lam - e_abs)
        return np.array(F)

    def evaluate(self, z: np.ndarray, jacobian: bool = True) -> tuple[Any, Any, ArcExtremal]:
        """(F, J, extremal) at z; F is None when the integration failed."""
        self.nfev += 1
        ex = self.propagate(z)
        if not ex.success:
            return None, None, ex
        F = self.residual(ex, z)
        if len(F) != self.n_unknown:
            raise ValueError(f"structure {self.structure}: {len(F)} residuals for {self.n_unknown} unknowns")
        if not jacobian:
            return F, None, ex
        J = np.empty((len(F), self.n_unknown))
        for k in range(self.n_unknown):
            h = 1e-6 * max(1.0, abs(z[k])) if k < 4 else 1e-6 * self.t1(z)
            cols = []
            for s in (1.0, -1.0):
                zk = np.array(z, dtype=float)
                zk[k] += s * h
                exk = self.propagate(zk)
                if not exk.success:
                    return None, None, ex
                cols.append(self.residual(exk, zk))
            J[:, k] = (cols[0] - cols[1]) / (2 * h)
        return F, J, ex

    def hamiltonian_scale(self, z: np.ndarray) -> float:
        """H(t0) - lam_theta n_T for the normalised costates (must be > 0)."""
        from ..core.propagate import NUMPY_OPS
        from .hamiltonian import hamiltonian

        p = self.law.modes[self.structure[0]].pars(self.a_c_nd)
        h0 = float(hamiltonian(list(self.initial_state(z)), p, NUMPY_OPS, self.law.exponent))
        return h0 - z[3] * self.target_rate


def structure_from_direct(arcs: Sequence[tuple[int, float, float]], min_singular: float,
                          off_mode: int, on_mode: int) -> tuple[list[int], list[float]] | None:
    """A structure (mode per arc) and junction times from a direct solution's throttle runs.

    Singular runs shorter than ``min_singular`` between two bang runs are the collocation's ramps
    across a switch and become a switch at their middle.

    Parameters
    ----------
    arcs : sequence of tuple
        (kind, t_a, t_b) per throttle run, canonical times; kind 0 off, 1 on, 2 singular.
    min_singular : float
        The shortest singular run kept, canonical.
    off_mode, on_mode : int
        The law's coast mode and thrust mode.

    Returns
    -------
    tuple or None
        (modes, junction times), or None when a singular arc touches t0 or t1.
    """
    runs: list[list[float]] = []
    for kind, a, b in arcs:
        if kind == 2 and b - a < min_singular:
            mid = 0.5 * (a + b)
            if runs:
                runs[-1][2] = mid
            kind, a = None, mid
            runs.append([None, a, b])
            continue
        runs.append([kind, a, b])
    # a ramp's second half joins the next run
    merged: list[list[float]] = []
    for r in runs:
        if r[0] is None:
            merged.append(r)
            continue
        if merged and merged[-1][0] is None:
            r = [r[0], merged.pop()[1], r[2]]
        if merged and merged[-1][0] == r[0]:
            merged[-1][2] = r[2]
        else:
            merged.append(r)
    if any(r[0] is None for r in merged):
        return None
    kinds = [int(r[0]) for r in merged]
    if kinds[0] == 2 or kinds[-1] == 2:
        return None
    modes = [SINGULAR if k == 2 else (on_mode if k == 1 else off_mode) for k in kinds]
    return modes, [r[1] for r in merged[1:]]


def drop_arc(structure: list[int], times: list[float], i: int) -> tuple[list[int], list[float]]:
    """The structure without arc i (its neighbours meet at its middle; equal neighbours merge).

    Parameters
    ----------
    structure : list of int
        The mode per arc.
    times : list of float
        The junction times.
    i : int
        The arc to drop.

    Returns
    -------
    tuple of list
        The new structure and junction times.
    """
    s, t = list(structure), list(times)         # t: the m junction times
    edges = [None, *t, None]
    mid = 0.5 * (edges[i] + edges[i + 1]) if 0 < i < len(s) - 1 else None
    del s[i]
    if i == 0:
        del t[0]
    elif i == len(structure) - 1:
        del t[-1]
    else:
        t[i - 1:i + 1] = [mid]
        if s[i - 1] == s[i]:                       # the neighbours are one arc now
            del s[i]
            del t[i - 1]
    return s, t


def solve_structure(leg: Leg, structure: Sequence[int], on_mode: int, z0: np.ndarray, *, tol: float = 1e-10,
                    work_limit: float = math.inf, meter: WorkMeter | None = None,
                    max_rounds: int = 4) -> tuple[MultiArcProblem | None, Any]:
    """Multi-arc shooting from ``z0``, dropping arcs that shrink to nothing.

    An arc shorter than 1e-4 t1 (the direct solution's structure had a spurious arc, and the
    degenerate root converges only linearly) is dropped and the problem solved again; if that
    fails, the short bang arcs next to a singular arc are dropped one at a time.

    Parameters
    ----------
    leg : Leg
        The problem.
    structure : sequence of int
        The mode per arc.
    on_mode : int
        The thrust mode of the singular arcs.
    z0 : numpy.ndarray
        The start (with the junction times).
    tol : float
        Shooting tolerance on |F|_inf [-].
    work_limit : float
        Stop once ``meter`` has spent this much work.
    meter : WorkMeter or None
        The search's work meter.
    max_rounds : int
        Rounds of dropping at most.

    Returns
    -------
    tuple
        (MultiArcProblem, ShootResult) of the last solve.

    Raises
    ------
    ValueError
        If the structure does not give as many residuals as unknowns.
    """
    run = (leg, on_mode, tol, work_limit, meter, max_rounds)
    mp, res = _solve_dropping(run, structure, z0)
    if res is not None and res.success:
        return mp, res
    # a short bang arc next to a singular arc that the collocation made up: try without it
    edges = [0.0, *[float(t) for t in z0[4:]], math.exp(z0[2])]
    cands = sorted((edges[i + 1] - edges[i], i) for i, m in enumerate(structure)
                   if m != SINGULAR and edges[i + 1] - edges[i] < 0.02 * edges[-1]
                   and SINGULAR in structure[max(i - 1, 0):i + 2])
    for _, i in cands[:2]:
        if work.spent(meter) > work_limit:
            break
        s2, t2 = drop_arc(list(structure), list(z0[4:]), i)
        if SINGULAR not in s2 or s2[0] == SINGULAR or s2[-1] == SINGULAR:
            continue
        mp2, res2 = _solve_dropping(run, s2, np.concatenate([z0[:4], t2]))
        if res2 is not None and res2.success:
            return mp2, res2
    return mp, res


def _solve_dropping(run: tuple, structure: Sequence[int], z0: np.ndarray) -> tuple[Any, Any]:
    """Solve, and drop an arc that shrinks to nothing, up to ``max_rounds`` times."""
    from .shooting import lm_solve

    leg, on_mode, tol, work_limit, meter, max_rounds = run
    s, z = list(structure), np.array(z0, dtype=float)
    res = mp = None
    for _ in range(max_rounds):
        if s[0] == SINGULAR or s[-1] == SINGULAR:
            break
        mp = MultiArcProblem(leg, s, on_mode, meter)
        steps = (0.4, 2.0, 0.25, 2.0) + (0.1 * math.exp(z[2]),) * mp.m
        res = lm_solve(mp, z, tol=tol, max_iter=120, max_step=steps, stall=40, work_limit=work_limit)
        edges = mp.times(res.z)
        lengths = np.diff(edges)
        short = int(np.argmin(lengths))
        if lengths[short] >= 1e-4 * edges[-1] or len(s) < 3 or s[short] == SINGULAR:
            if res.success:
                return mp, res
            if lengths[short] >= 1e-3 * edges[-1] or len(s) < 3 or s[short] == SINGULAR:
                return mp, res
        s, t = drop_arc(s, list(res.z[4:]), short)
        z = np.concatenate([res.z[:4], t])
    return mp, res


def check_structure(mp: MultiArcProblem, z: np.ndarray, n: int = 2001) -> dict[str, Any]:
    """Verification of a multi-arc extremal.

    Boundary residual, H constant along it (with the singular throttle on singular arcs), every
    bang arc's mode equal to the control law's away from its ends, phi ~ 0 and 0 <= tau_s <= 1
    on the singular arcs, and the sign of d/dtau (d^2 phi/dt^2) there (the generalised
    Legendre-Clebsch condition of a maximum principle: >= 0).

    Parameters
    ----------
    mp : MultiArcProblem
        The problem.
    z : numpy.ndarray
        Its converged unknowns.
    n : int
        Samples along the extremal (besides both ends of every arc).

    Returns
    -------
    dict of str to Any
        ok, note, extremal, and when it integrated residual, h_drift, structure_ok, glc_ok, scale
        and the samples (t, Y, tau, arc, H) for the history.
    """
    ex = mp.propagate(z, dense=True)
    out: dict[str, Any] = {"ok": False, "extremal": ex}
    if not ex.success:
        out["note"] = ex.message
        return out
    F = mp.residual(ex, z)
    base = np.linspace(0.0, mp.t1(z), n)
    flags = {"structure_ok": True, "glc_ok": True, "tau_ok": True, "phi_max": 0.0}
    ts, Ys, taus, arcs, hs = [], [], [], [], []
    for i, (ta, tb, dense) in enumerate(ex.arcs):
        t = np.concatenate([[ta], base[(base > ta) & (base < tb)], [tb]])
        Y = dense(np.clip(t, dense.t_min, dense.t_max))[:, :N_STATE]
        tau, h = _check_arc(mp, mp.structure[i], t, Y, flags)
        hs.append(h)
        ts.append(t)
        Ys.append(Y)
        taus.append(tau)
        arcs.append(np.full(len(t), i))
    H = np.concatenate(hs)
    scale = mp.hamiltonian_scale(z)
    drift = float(np.max(np.abs(H / H[0] - 1.0)))
    Y = np.concatenate(Ys)
    resid = float(np.max(np.abs(F)))
    notes = _structure_notes(resid, drift, flags, scale, float(np.min(Y[:, 0])))
    structure_ok, tau_ok, phi_max = flags["structure_ok"], flags["tau_ok"], flags["phi_max"]
    out.update(ok=not notes, note="; ".join(notes) or "verified", residual=resid, h_drift=drift,
               structure_ok=structure_ok and tau_ok and phi_max <= 1e-6, glc_ok=flags["glc_ok"], scale=scale,
               t=np.concatenate(ts), Y=Y, tau=np.concatenate(taus), arc=np.concatenate(arcs), H=H)
    return out


def _check_arc(mp: MultiArcProblem, mode: int, t: np.ndarray, Y: np.ndarray,
               flags: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """The throttle and H along one arc's samples; its checks update ``flags``."""
    from ..core.propagate import NUMPY_OPS
    from .hamiltonian import hamiltonian

    law, a = mp.law, mp.a_c_nd
    p_on = list(mp._on_pars)
    if mode == SINGULAR:
        lam = np.hypot(Y[:, 6], Y[:, 7])
        tau = np.asarray(singular_throttle(list(Y.T), p_on, NUMPY_OPS, law.exponent), dtype=float)
        pars = [a * tau, *p_on[1:4]]
        phi = np.asarray(switching(list(Y.T), p_on, NUMPY_OPS), dtype=float) / lam
        flags["phi_max"] = max(flags["phi_max"], float(np.max(np.abs(phi))))
        flags["tau_ok"] &= bool(np.all((tau >= -1e-9) & (tau <= 1 + 1e-9)))
        b = np.asarray(legendre_clebsch(list(Y.T), p_on, NUMPY_OPS, law.exponent), dtype=float)
        flags["glc_ok"] &= bool(np.all(b >= 0.0))
    else:
        tau = np.full(len(t), law.modes[mode].tau)
        pars = law.modes[mode].pars(a)[:4]
        g = law.event_values(Y[:, 6], Y[:, 7])
        inner = slice(1, -1) if len(t) > 2 else slice(0, 0)
        margin = np.abs(g[:, mode])
        flags["structure_ok"] &= bool(np.all((np.argmax(g, axis=1) == mode)[inner] | (margin[inner] < 1e-6)))
    h = np.asarray(hamiltonian(list(Y.T), pars, NUMPY_OPS, law.exponent), dtype=float) * np.ones(len(t))
    return tau, h


def _structure_notes(resid: float, drift: float, flags: dict[str, Any], scale: float, r_min: float) -> list[str]:
    """The failed checks of a multi-arc extremal, in words."""
    notes = []
    if resid > 1e-8:
        notes.append(f"residual {resid:.2g}")
    if not drift <= 1e-8:
        notes.append(f"H drift {drift:.2g}")
    if not flags["structure_ok"]:
        notes.append("a bang arc's mode disagrees with the control law")
    if not flags["tau_ok"]:
        notes.append("the singular throttle leaves [0, 1]")
    if flags["phi_max"] > 1e-6:
        notes.append(f"phi {flags['phi_max']:.2g} on a singular arc")
    if not flags["glc_ok"]:
        notes.append("the generalised Legendre-Clebsch condition fails on a singular arc")
    if not scale > 0:
        notes.append("H(t0) <= 0")
    if r_min < 0.05:
        notes.append("dives towards the Sun")
    return notes
