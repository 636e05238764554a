"""Singular arcs of the minimum-time problem: the singular throttle and the singular-arc dynamics.

On a singular arc the switching function of a thrust-on mode, phi = k0 . lam + k1 |lam| (the
maximised H' over a_c (r_E/r)^n, see :mod:`esail.transfer.hamiltonian`; refined model: d lam_u
+ R |lam|, Quarta & Mengali 2016 Eq. 40), vanishes identically, so the maximum principle leaves
the throttle tau in (0, 1) undetermined; it follows from d^2 phi / dt^2 = 0. phi depends on
lam_u and lam_v only, whose rates do not contain tau (the thrust term does not depend on u, v),
so d phi/dt = grad phi . f0 =: F1(y) and d^2 phi/dt^2 = grad F1 . f0 + tau grad F1 . f1 with
f = f0 + tau f1 the canonical equations split into their coast part and their thrust part;

    tau_s(y) = -(grad F1 . f0) / (grad F1 . f1).

Both directional derivatives come from forward-mode duals over the one Hamiltonian
(:mod:`esail.core.propagate.dual`), so they run on heyoka expressions (compiled into the Taylor
integrator) and on floats. On the arc the canonical equations are those of the mode with the
thrust scale a_c tau_s(y) held fixed while H is differentiated (dH/dtau = phi = 0 there).
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from . import work
from ..core.propagate.dual import Dual, DualOps, new_tag
from .dynamics import MAX_STEPS_PER_ARC, canonical_rhs
from .hamiltonian import N_STATE, PAR_NAMES, STATE_NAMES

__all__ = ["switching", "switching_rate", "singular_throttle", "singular_rhs", "singular_system", "SINGULAR",
           "MultiArcProblem", "structure_from_direct", "solve_structure", "check_structure"]


def switching(y: Sequence[Any], p: Sequence[Any], ops: Any) -> Any:
    """phi = k0_r lam_u + k0_theta lam_v + k1 |lam| of the mode with parameters ``p``."""
    lam_u, lam_v = y[6], y[7]
    return p[1] * lam_u + p[2] * lam_v + p[3] * ops.sqrt(lam_u * lam_u + lam_v * lam_v)


def _split(y: Sequence[Any], p: Sequence[Any], ops: Any, exponent: float) -> tuple[list, list]:
    """(f0, f1): the canonical equations without thrust and their thrust part at tau = 1."""
    coast = [0.0, *p[1:4]]
    f0 = canonical_rhs(y, coast, ops, exponent)
    f = canonical_rhs(y, list(p[:4]), ops, exponent)
    return f0, [a - b if not (type(b) is float and b == 0.0) else a for a, b in zip(f, f0)]


def switching_rate(y: Sequence[Any], p: Sequence[Any], ops: Any, exponent: float = 1.0) -> Any:
    """d phi / dt (independent of tau)."""
    f0, _ = _split(y, p, ops, exponent)
    lam_u, lam_v = y[6], y[7]
    lam = ops.sqrt(lam_u * lam_u + lam_v * lam_v)
    return (p[1] + p[3] * lam_u / lam) * f0[6] + (p[2] + p[3] * lam_v / lam) * f0[7]


def singular_throttle(y: Sequence[Any], p: Sequence[Any], ops: Any, exponent: float = 1.0) -> Any:
    """tau_s(y) keeping d^2 phi / dt^2 = 0."""
    f0, f1 = _split(y, p, ops, exponent)
    tag = new_tag()
    yd = [Dual(y[i], [f0[i], f1[i]], tag) for i in range(N_STATE)]
    rate = switching_rate(yd, p, DualOps(ops), exponent)
    a, b = rate.d[0], rate.d[1]
    return -a / b


def singular_rhs(y: Sequence[Any], p: Sequence[Any], ops: Any, exponent: float = 1.0) -> list[Any]:
    """dy/dt on the singular arc of the mode with parameters ``p``."""
    tau = singular_throttle(y, p, ops, exponent)
    return canonical_rhs(y, [p[0] * tau, *p[1:4]], ops, exponent)


def singular_system(exponent: float = 1.0):
    """The OdeSystem of a singular arc (states and costates; the mode's parameters)."""
    from ..core.propagate import OdeSystem

    tag = "" if exponent == 1.0 else f"_n{exponent:g}".replace(".", "p")

    def rhs(t, y, p, ops):
        return singular_rhs(y, p, ops, exponent)
    return OdeSystem(f"esail_mintime_singular{tag}", tuple(STATE_NAMES), PAR_NAMES[:4], rhs)


# --------------------------------------------------------------------------------------------
# Multi-arc shooting with a prescribed structure (bang and singular arcs)
# --------------------------------------------------------------------------------------------


SINGULAR = -1          # the mode index of a singular arc in a structure
PAST_CHANGE_STEPS = 3   # steps past a structure change whose repair failed, before halving the step
CANDIDATE_WORK = 2e6    # work units (integration steps, about 8 s here) for the candidate structures of a continuation
_LOCAL = threading.local()


def _singular_propagator(exponent: float, rtol: float):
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
    """An extremal integrated along a prescribed structure (canonical units)."""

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
    """

    def __init__(self, law: Any, a_c_nd: float, r0: float, r1: float, theta_goal: float,
                 target_rate: float, structure: Sequence[int], on_mode: int, rtol: float = 1e-12) -> None:
        from .dynamics import propagator_for

        self.law, self.a_c_nd, self.r0, self.r1 = law, float(a_c_nd), float(r0), float(r1)
        self.theta_goal = None if theta_goal is None else float(theta_goal)
        self.target_rate, self.rtol = float(target_rate), float(rtol)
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
        return math.exp(z[2])

    def times(self, z: np.ndarray) -> list[float]:
        return [0.0, *[float(t) for t in z[4:]], self.t1(z)]

    def initial_state(self, z: np.ndarray) -> np.ndarray:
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
                work.charge(res.n_steps)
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

    def evaluate(self, z: np.ndarray, jacobian: bool = True):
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
    """A structure (mode per arc) and junction times from a direct solution's throttle runs
    ((kind, t_a, t_b), kind 0 off, 1 on, 2 singular). Singular runs shorter than
    ``min_singular`` between two bang runs are the collocation's ramps across a switch and become
    a switch at their middle. None when a singular arc touches t0 or t1."""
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


def _drop_arc(structure: list[int], times: list[float], i: int) -> tuple[list[int], list[float]]:
    """The structure without arc i (its neighbours meet at its middle; equal neighbours merge)."""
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


def solve_structure(law: Any, a_c_nd: float, r0: float, r1: float, theta_goal: float, target_rate: float,
                    structure: Sequence[int], on_mode: int, z0: np.ndarray, rtol: float = 1e-12,
                    tol: float = 1e-10, work_limit: float = math.inf, max_rounds: int = 4):
    """Multi-arc shooting from ``z0``; an arc that shrinks to nothing (shorter than 1e-4 t1:
    the direct solution's structure had a spurious arc, and the degenerate root converges only
    linearly) is dropped and the problem solved again; if that fails, the short bang arcs next
    to a singular arc are dropped one at a time. Returns (problem, ShootResult)."""

    mp, res = _solve_dropping(law, a_c_nd, r0, r1, theta_goal, target_rate, structure, on_mode, z0, rtol,
                              tol, work_limit, max_rounds)
    if res is not None and res.success:
        return mp, res
    # a short bang arc next to a singular arc that the collocation made up: try without it
    edges = [0.0, *[float(t) for t in z0[4:]], math.exp(z0[2])]
    cands = sorted((edges[i + 1] - edges[i], i) for i, m in enumerate(structure)
                   if m != SINGULAR and edges[i + 1] - edges[i] < 0.02 * edges[-1]
                   and SINGULAR in structure[max(i - 1, 0):i + 2])
    for _, i in cands[:2]:
        if work.spent() > work_limit:
            break
        s2, t2 = _drop_arc(list(structure), list(z0[4:]), i)
        if SINGULAR not in s2 or s2[0] == SINGULAR or s2[-1] == SINGULAR:
            continue
        mp2, res2 = _solve_dropping(law, a_c_nd, r0, r1, theta_goal, target_rate, s2, on_mode,
                                    np.concatenate([z0[:4], t2]), rtol, tol, work_limit, max_rounds)
        if res2 is not None and res2.success:
            return mp2, res2
    return mp, res


def _solve_dropping(law, a_c_nd, r0, r1, theta_goal, target_rate, structure, on_mode, z0, rtol, tol,
                    work_limit, max_rounds):
    from .shooting import lm_solve

    s, z = list(structure), np.array(z0, dtype=float)
    res = mp = None
    for _ in range(max_rounds):
        if s[0] == SINGULAR or s[-1] == SINGULAR:
            break
        mp = MultiArcProblem(law, a_c_nd, r0, r1, theta_goal, target_rate, s, on_mode, rtol)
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
        s, t = _drop_arc(s, list(res.z[4:]), short)
        z = np.concatenate([res.z[:4], t])
    return mp, res


def check_structure(mp: MultiArcProblem, z: np.ndarray, n: int = 2001) -> dict[str, Any]:
    """Verification of a multi-arc extremal: boundary residual, H constant along it (with the
    singular throttle on singular arcs), every bang arc's mode equal to the control law's away
    from its ends, phi ~ 0 and 0 <= tau_s <= 1 on the singular arcs, and the sign of
    d/dtau (d^2 phi/dt^2) there (the generalised Legendre-Clebsch condition of a maximum
    principle: >= 0). Returns the samples (t, Y, tau, arc) for the history too."""
    from ..core.propagate import NUMPY_OPS
    from .hamiltonian import hamiltonian

    ex = mp.propagate(z, dense=True)
    out: dict[str, Any] = {"ok": False, "extremal": ex}
    if not ex.success:
        out["note"] = ex.message
        return out
    F = mp.residual(ex, z)
    law, a = mp.law, mp.a_c_nd
    p_on = list(mp._on_pars)
    t1 = mp.t1(z)
    base = np.linspace(0.0, t1, n)
    ts, Ys, taus, arcs, hs = [], [], [], [], []
    structure_ok, glc_ok, tau_ok = True, True, True
    phi_max = 0.0
    for i, (ta, tb, dense) in enumerate(ex.arcs):
        t = np.concatenate([[ta], base[(base > ta) & (base < tb)], [tb]])
        Y = dense(np.clip(t, dense.t_min, dense.t_max))[:, :N_STATE]
        mode = mp.structure[i]
        lam = np.hypot(Y[:, 6], Y[:, 7])
        if mode == SINGULAR:
            tau = np.asarray(singular_throttle(list(Y.T), p_on, NUMPY_OPS, law.exponent), dtype=float)
            pars = [a * tau, *p_on[1:4]]
            phi = np.asarray(switching(list(Y.T), p_on, NUMPY_OPS), dtype=float) / lam
            phi_max = max(phi_max, float(np.max(np.abs(phi))))
            tau_ok &= bool(np.all((tau >= -1e-9) & (tau <= 1 + 1e-9)))
            f0, f1 = _split(list(Y.T), p_on, NUMPY_OPS, law.exponent)
            tag = new_tag()
            yd = [Dual(Y[:, k], [f0[k], f1[k]], tag) for k in range(N_STATE)]
            b = np.asarray(switching_rate(yd, p_on, DualOps(NUMPY_OPS), law.exponent).d[1], dtype=float)
            glc_ok &= bool(np.all(b >= 0.0))
        else:
            tau = np.full(len(t), law.modes[mode].tau)
            pars = law.modes[mode].pars(a)[:4]
            g = law.event_values(Y[:, 6], Y[:, 7])
            inner = slice(1, -1) if len(t) > 2 else slice(0, 0)
            margin = np.abs(g[:, mode])
            structure_ok &= bool(np.all((np.argmax(g, axis=1) == mode)[inner] | (margin[inner] < 1e-6)))
        hs.append(np.asarray(hamiltonian(list(Y.T), pars, NUMPY_OPS, law.exponent), dtype=float)
                  * np.ones(len(t)))
        ts.append(t)
        Ys.append(Y)
        taus.append(tau)
        arcs.append(np.full(len(t), i))
    H = np.concatenate(hs)
    scale = mp.hamiltonian_scale(z)
    drift = float(np.max(np.abs(H / H[0] - 1.0)))
    Y = np.concatenate(Ys)
    resid = float(np.max(np.abs(F)))
    notes = []
    if resid > 1e-8:
        notes.append(f"residual {resid:.2g}")
    if not drift <= 1e-8:
        notes.append(f"H drift {drift:.2g}")
    if not structure_ok:
        notes.append("a bang arc's mode disagrees with the control law")
    if not tau_ok:
        notes.append("the singular throttle leaves [0, 1]")
    if phi_max > 1e-6:
        notes.append(f"phi {phi_max:.2g} on a singular arc")
    if not glc_ok:
        notes.append("the generalised Legendre-Clebsch condition fails on a singular arc")
    if not scale > 0:
        notes.append("H(t0) <= 0")
    if np.min(Y[:, 0]) < 0.05:
        notes.append("dives towards the Sun")
    out.update(ok=not notes, note="; ".join(notes) or "verified", residual=resid, h_drift=drift,
               structure_ok=structure_ok and tau_ok and phi_max <= 1e-6, glc_ok=glc_ok, scale=scale,
               t=np.concatenate(ts), Y=Y, tau=np.concatenate(taus), arc=np.concatenate(arcs), H=H)
    return out


# --------------------------------------------------------------------------------------------
# Continuation in the final radius with structure changes
# --------------------------------------------------------------------------------------------


def insert_arc(structure: Sequence[int], times: Sequence[float], t1: float, i: int, mode: int,
               t_a: float, t_b: float) -> tuple[list[int], list[float]]:
    """The structure with an arc of ``mode`` over [t_a, t_b] inside arc i (times: the m junction
    times). An interval that reaches an end of arc i puts the new arc next to that neighbour
    (or, when the neighbour has the same mode, moves their junction)."""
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
    """(j, thrust mode, |d phi/dt| t1 / |lam|) at each switch j (index into ``switch_t``) between
    a coast and a thrust mode, phi that thrust mode's switching function."""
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
    or more at an ordinary switch."""
    return min((r for _, _, r in coast_switch_rates(law, a_c_nd, extremal, t1)), default=math.inf)


def singular_insertions(law: Any, a_c_nd: float, extremal: Any, t1: float, on_mode: int,
                        width: float = 0.01, n: int = 2001, max_switches: int = 4,
                        max_inner: int = 2, max_rate: float = math.inf,
                        max_phi: float = math.inf) -> list[tuple[list[int], list[float]]]:
    """Candidate structures with one new singular arc for a bang-off extremal (an
    :class:`~esail.transfer.dynamics.Extremal` with dense output) whose family ends where its
    switching function grazes zero: a singular arc of length ``width`` t1 on the boundary of
    ``on_mode`` at each switch between a coast and that mode, most tangential first (|d phi/dt|
    small), then inside each such arc where |phi| is smallest (the first ``max_switches`` and
    ``max_inner`` of each; only switches with |d phi/dt| t1 / |lam| <= ``max_rate`` and inner
    points with |phi| / |lam| <= ``max_phi``)."""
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
    return [(s, tj) for _, s, tj in sorted(cands, key=lambda c: c[0])[:max_switches]] + \
        [(s, tj) for _, s, tj in sorted(inner, key=lambda c: c[0])[:max_inner]]


def structure_repairs(mp: MultiArcProblem, z: np.ndarray, chk: dict[str, Any], off_mode: int,
                      min_width: float = 2e-3) -> list[tuple[list[int], list[float]]]:
    """Candidate structures for a multi-arc solution whose check failed because the singular
    throttle leaves [0, 1] (a coast arc, or a full-thrust arc, starts inside or next to the
    singular arc where tau_s < 0 or > 1) or a bang arc's mode disagrees with the control law
    (the law's mode is inserted where it differs)."""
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
    """Outcome of :func:`continue_in_r1`: the last verified solution (problem, z, check) and
    where the continuation stopped (canonical final radius)."""

    success: bool
    message: str
    problem: MultiArcProblem | None
    z: np.ndarray | None
    check: dict[str, Any] | None
    r1_reached: float
    steps: int
    structures: list[tuple[int, ...]] = field(default_factory=list)


def continue_in_r1(law: Any, a_c_nd: float, r0: float, r1_from: float, r1_to: float,
                   candidates: Sequence[tuple[Sequence[int], np.ndarray]], on_mode: int, off_mode: int,
                   rtol: float = 1e-12, tol: float = 1e-10, work_limit: float = math.inf,
                   first_step: float = 0.005, max_step: float = 0.1, min_step: float = 1e-3,
                   max_solves: int = 400, candidate_work: float = CANDIDATE_WORK,
                   log: Any = None) -> StructureContinuation:
    """Continuation of the free-final-angle multi-arc extremal in ln r1 from ``r1_from`` to
    ``r1_to``, starting from the first of ``candidates`` ((structure, z)) that converges to a
    verified extremal one small step on (within ``candidate_work`` work units, integration steps:
    :mod:`esail.transfer.work`; ``work_limit`` bounds the whole continuation the same way). Each
    step is predicted by the secant through the last
    two solutions of the same structure and halved when it fails; where the check of a
    converged step fails because the structure changed (the singular throttle reaches 0 or 1,
    or a bang arc's switching function crosses zero) the repaired structures of
    :func:`structure_repairs` are solved at the same radius, and arcs that shrink to nothing
    are dropped (:func:`solve_structure`)."""
    x0, x_end = math.log(r1_from), math.log(r1_to)
    sgn = 1.0 if x_end > x0 else -1.0
    solves = 0

    def solve(structure, z, x):
        nonlocal solves
        solves += 1
        try:
            mp, res = solve_structure(law, a_c_nd, r0, math.exp(x), None, 0.0, structure, on_mode, z, rtol,
                                      tol=tol, work_limit=work_limit)
        except ValueError:
            return None, None, None
        if res is None or not res.success:
            return mp, res, None
        return mp, res, check_structure(mp, res.z)

    def solve_repaired(structure, z, x):
        mp, res, chk = solve(structure, z, x)
        if chk is not None and not chk["ok"]:          # converged, but the structure changed
            for s_r, z_r in structure_repairs(mp, res.z, chk, off_mode):
                mp_r, res_r, chk_r = solve(s_r, np.concatenate([res.z[:4], z_r]), x)
                if chk_r is not None and chk_r["ok"]:
                    return mp_r, res_r, chk_r
        return mp, res, chk

    # the first step: the candidate structures
    step = sgn * min(first_step, abs(x_end - x0))
    start = None
    w_cand = min(work_limit, work.spent() + candidate_work)
    for _ in range(2):                   # the first step and a quarter of it
        if start is not None or abs(step) < min_step:
            break
        xn = x0 + step
        for structure, z in candidates:
            if work.spent() > w_cand:
                break
            # repaired too: next to a singular arc a short arc may collapse onto its spurious
            # zero-length root (a neighbour at 2.5 au, 1 mm/s^2, whose coast vanishes at 2.6 au)
            mp, res, chk = solve_repaired(structure, np.asarray(z, dtype=float), xn)
            if chk is not None and chk["ok"]:
                start = (xn, mp, res.z, chk)
                break
        else:
            step /= 4.0
            continue
        break
    if start is None:
        return StructureContinuation(False, "no candidate structure converged to a verified extremal", None,
                                     None, None, r1_from, 0)
    x, mp, z, chk = start
    path = [(x, mp.structure, z)]
    structures = [mp.structure]
    step = sgn * min(abs(step) * 2.0, max_step)
    n_steps = 1
    while abs(x_end - x) > 1e-12:
        if work.spent() > work_limit or solves > max_solves:
            return StructureContinuation(False, "work budget spent" if solves <= max_solves else "too many steps",
                                         mp, z, chk, math.exp(x), n_steps, structures)
        xn = x_end if abs(x_end - x) <= abs(step) * 1.0001 else x + step
        if len(path) >= 2 and path[-2][1] == path[-1][1]:
            (xa, _, za), (xb, _, zb) = path[-2], path[-1]
            zg = zb + (zb - za) * (xn - xb) / (xb - xa)
        else:
            zg = z
        mpn, res, chkn = solve_repaired(mp.structure, zg, xn)
        if chkn is not None and not chkn["ok"] and mpn.structure == mp.structure:
            # the structure changes between x and xn, and its repair failed at xn. Halving the
            # step would only bring the trial closer to where the new arc is born, where it is
            # shortest and its junction least determined (the shooting falls onto its spurious
            # zero-length root, or converges too slowly: which one hangs on the last bits of the
            # guess, so on the machine). So the old structure, which still converges past the
            # change, is followed on and the repair tried where the new arc is longer
            xo, zo = xn, res.z
            for _ in range(PAST_CHANGE_STEPS):
                if abs(x_end - xo) <= 1e-12:
                    break
                xp = x_end if abs(x_end - xo) <= abs(step) * 1.0001 else xo + step
                zp = zo + (zo - z) * (xp - xo) / (xo - x)      # secant through the last solution
                mpo, reso, chko = solve_repaired(mp.structure, zp, xp)
                if chko is not None and chko["ok"]:
                    xn, mpn, res, chkn = xp, mpo, reso, chko
                    break
                if reso is None or not reso.success or mpo.structure != mp.structure:
                    break
                xo, zo = xp, reso.z
        if chkn is None or not chkn["ok"]:
            if abs(step) < min_step:
                note = chkn["note"] if chkn is not None else (res.message if res is not None else "not converged")
                return StructureContinuation(False, f"lost at r1 = {math.exp(xn):.6g} ({note})", mp, z, chk,
                                             math.exp(x), n_steps, structures)
            step /= 2.0
            continue
        x, mp, z, chk = xn, mpn, res.z, chkn
        if log is not None:
            log(f"r1 = {math.exp(x):.6g}: {mp.structure}, t1 = {mp.t1(z):.6g}, junctions "
                f"{np.round(z[4:], 4).tolist()}")
        if mp.structure != structures[-1]:
            structures.append(mp.structure)
        path.append((x, mp.structure, z))
        n_steps += 1
        step = sgn * min(abs(step) * 1.5, max_step)
    return StructureContinuation(True, "reached r1", mp, z, chk, math.exp(x), n_steps, structures)
