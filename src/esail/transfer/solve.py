"""Minimum-time circle-to-circle transfers: the public solver, its cold start and its checks.

:func:`min_time_transfer` takes SI inputs, solves the TPBVP in canonical units
(:data:`esail.scales.HELIO`) and returns a :class:`TransferResult` in SI. No guess is needed:

1. **Starts** (the adjoint-control transformation: the unknowns are the initial primer cone
   angle delta0, lam_r0 and ln t1): a spiral start with delta0 = +-90 deg (largest transverse
   thrust, Quarta & Mengali 2016 Sec. 5), d(delta)/dt = 0 at t0 and t1 from Eq. (49), and a
   fixed list of variations of it (other delta0, primer rates and flight times), each solved by
   Levenberg-Marquardt with the exact Jacobian (:mod:`esail.transfer.shooting`).
2. **Continuation in a_c** when no start converges: the spiral start is best where the thrust is
   small against gravity, so the problem is solved at a_c / 2, a_c / 4, ... until a start
   converges there, then followed back up to a_c (adaptive steps, secant predictor).
3. A **guess** (a neighbouring :class:`TransferResult`, e.g. the previous point of a sweep
   chain) is tried first when given, with its flight time rescaled by Eq. (49).

The problem has competing local extremals (different numbers of revolutions and switches), so
every converged extremal is verified (:func:`verify`) and the fastest verified one is kept;
``attempts`` lists what was tried, ``method`` says how the returned one was found. A transfer
that could not be converged is a result with ``success=False``, its status, the best residual
and the list of attempts: never an exception and never a wrong number.

Fixed final polar angle (``theta1``): two revolution counts are tried (theta1 + 2 pi m below and
above the free solution's final angle) and the faster is kept. For each, the free solution is
continued in lam_theta (bang-off extremals, initial coast arcs allowed); where that family ends,
direct collocation continued in the goal gives the arc structure, including singular arcs
(throttle strictly between 0 and 1), and multi-arc shooting (:mod:`esail.transfer.singular`)
solves the extremal on it; failing that, the direct solution is returned (status 3). With
``moving_target`` the target moves on the final orbit (polar angle theta1 at t0, mean motion of
the final orbit: rendezvous), and the transversality condition becomes H(t1) - lam_theta n_T = 1.
"""

from __future__ import annotations

import math
import time
import dataclasses
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..constants import AU, DAY, DEG, MM_S2
from ..errors import InputError, check_finite, check_range
from ..scales import HELIO, Scales
from . import work
from .dynamics import Extremal, ExtremalPropagator
from .hamiltonian import N_STATE, CircleLaw, ControlLaw, law_for, thrust_scale_nd
from .shooting import ShootingProblem, ShootResult, lm_solve

__all__ = ["TransferResult", "TransferHistory", "Attempt", "Seed", "min_time_transfer", "verify",
           "eq49_flight_time", "STATUS_OK", "STATUS_NOT_CONVERGED", "STATUS_NOT_VERIFIED", "STATUS_DIRECT",
           "STATUS_TIME_LIMIT", "EFFORTS", "DEFAULT_MAX_WORK", "DEFAULT_TIME_LIMIT"]

STATUS_OK = 0
STATUS_NOT_CONVERGED = 1
STATUS_NOT_VERIFIED = 2
STATUS_DIRECT = 3          # converged by direct collocation only (fixed final angle, singular arcs)
STATUS_TIME_LIMIT = 4      # the outer wall-clock guard fired: the search was cut short (machine-dependent)
EFFORTS = ("quick", "normal", "thorough")
# the budget of a search, in work units (integration steps, :mod:`esail.transfer.work`), so that
# the search is the same on every machine: the longest cold start of the surveys (classical, Earth
# to 0.3 au at 0.1 mm/s^2: a chain of 25 final orbits over a 22-revolution spiral) spends 2.27e7
# (fails with 1.5e7); about 150 s here, 1-2e5 units a second (docs/design.md, "Determinism")
DEFAULT_MAX_WORK = 3.0e7
# the outer wall-clock guard [s]: only a safety net against a machine far slower than expected
# (or a bug); a result cut short by it says so (STATUS_TIME_LIMIT). 600 s was too tight: loaded to
# an average of 7, this machine spends the whole budget in about 600 s (5e4 units a second)
DEFAULT_TIME_LIMIT = 1800.0
# an IPOPT iteration of the direct collocation, charged in work units: 80 segments take 32-59 ms
# an iteration here, about the time of this many integration steps (2e5 per second)
DIRECT_ITER_WORK = 8000.0
# IPOPT iterations of the chain's collocation from the last extremal (it had 10 s of wall clock,
# about 250 iterations here) and of the cold start's collocation seed (30 s)
CHAIN_DIRECT_ITER = 250
SEED_DIRECT_ITER = 750

# verification thresholds (canonical units; see docs/transfer.md, "Decisions")
RESIDUAL_TOL = 1e-10        # shooting tolerance on |F|_inf (relative radius and velocities)
RESIDUAL_ACCEPT = 1e-8      # a verified extremal: boundary residual at most this
H_DRIFT_ACCEPT = 1e-8       # |H(t)/H(t0) - 1| along the extremal at most this
R_MIN = 0.05                # au: an extremal diving closer to the Sun is rejected


@dataclass(frozen=True)
class Seed:
    """What a neighbouring solution passes on: the canonical unknowns and its problem.

    A free-angle extremal with singular arcs passes its arc ``structure`` (the law's mode per
    arc, :data:`esail.transfer.singular.SINGULAR` for a singular arc on the boundary of
    ``on_mode``); ``z`` then holds (delta0, lam_r0, ln t1, lam_theta, junction times), the
    unknowns of :class:`~esail.transfer.singular.MultiArcProblem`."""

    z: tuple[float, ...]
    r0: float       # m
    r1: float       # m
    a_c: float      # m/s^2
    law: str
    theta_goal: float | None = None   # canonical total angle goal (fixed-angle problems)
    structure: tuple[int, ...] | None = None
    on_mode: int | None = None


@dataclass(frozen=True)
class Attempt:
    """One start: where it came from, whether it converged and verified, and to what."""

    start: str
    converged: bool
    verified: bool
    residual: float
    tof: float           # s (nan when it did not converge)
    iterations: int
    note: str = ""


@dataclass(frozen=True)
class TransferHistory:
    """Time histories along the extremal (SI; angles in rad). ``arc`` numbers the arcs between
    switches (samples at both ends of every arc, so a switch time appears twice)."""

    t: np.ndarray            # s
    r: np.ndarray            # m
    theta: np.ndarray        # rad
    u: np.ndarray            # m/s, radial velocity
    v: np.ndarray            # m/s, transverse velocity
    lam_r: np.ndarray        # s/m
    lam_theta: np.ndarray    # s/rad
    lam_u: np.ndarray        # s^2/m
    lam_v: np.ndarray        # s^2/m
    delta: np.ndarray        # rad, primer cone angle (Eq. 23)
    alpha: np.ndarray        # rad, cone angle
    alpha_n: np.ndarray      # rad, pitch angle
    gamma: np.ndarray        # -, thrust over its Sun-facing value
    tau: np.ndarray          # -, 1 thrust on, 0 off
    switching: np.ndarray    # -, max H' over |lam| a_c (r_E/r)^n: thrust on where > 0
    h: np.ndarray            # m^2/s, angular momentum r v (Eq. 45)
    hamiltonian: np.ndarray  # -, H (1 on an extremal of the minimum-time problem)
    arc: np.ndarray          # arc index

    def columns(self) -> dict[str, np.ndarray]:
        """CSV columns with units in the names."""
        return {"t_days": self.t / DAY, "r_au": self.r / AU, "theta_deg": self.theta / DEG,
                "u_km_s": self.u / 1e3, "v_km_s": self.v / 1e3, "lam_r_s_m": self.lam_r,
                "lam_theta_s": self.lam_theta, "lam_u_s2_m": self.lam_u, "lam_v_s2_m": self.lam_v,
                "delta_deg": self.delta / DEG, "alpha_deg": self.alpha / DEG,
                "alpha_n_deg": self.alpha_n / DEG, "gamma": self.gamma, "tau": self.tau,
                "switching": self.switching, "h_m2_s": self.h, "H": self.hamiltonian,
                "arc": self.arc}


@dataclass(frozen=True)
class TransferResult:
    """A minimum-time circle-to-circle transfer (SI).

    ``success``/``status``/``message``: 0 converged and verified; 1 not converged; 2 converged
    but not verified; 3 (success) a fixed-final-angle optimum found by direct collocation only,
    ``solver = "direct"``: it has singular arcs (``singular_arcs``, throttle strictly between 0
    and 1) that the bang-off indirect method does not represent; it is checked by mesh
    refinement (``mesh_difference``) and H from the multipliers (``h_drift``), its costates
    are multiplier estimates; 4 the outer wall-clock guard (``time_limit``) fired before the work
    budget was spent, so the search was cut short (the one outcome that depends on the machine).
    ``method`` says how the returned extremal was found, ``attempts`` lists every start, ``work``
    the work units the search spent (integration steps: the same on every machine). On failure
    the numbers are NaN except ``residual`` (the best one reached).
    """

    success: bool
    status: int
    message: str
    method: str
    r0: float                 # m
    r1: float                 # m
    a_c: float                # m/s^2
    law: str                  # description of the control law / thrust model
    model: str                # "refined" or "classical"
    theta1: float | None      # rad, fixed final angle (None: free)
    moving_target: bool
    tof: float                # s
    revolutions: float        # -, theta(t1) / (2 pi)
    theta_final: float        # rad
    switch_times: tuple[float, ...]            # s
    coast_arcs: tuple[tuple[float, float], ...]   # s, (start, end) of each thrust-off arc
    arc_modes: tuple[str, ...]                 # the law's mode on each arc
    delta0: float             # rad, initial primer cone angle
    lam0: tuple[float, ...]   # initial costates (lam_r [s/m], lam_theta [s], lam_u, lam_v [s^2/m])
    residual: float           # -, boundary residual |F|_inf (relative radius and velocities)
    h_drift: float            # -, max |H(t)/H(t0) - 1| along the extremal
    structure_ok: bool        # every sample's control-law mode agrees with its arc
    attempts: tuple[Attempt, ...]
    seconds: float
    history: TransferHistory | None = field(default=None, repr=False)
    seed: Seed | None = field(default=None, repr=False)
    solver: str = "indirect"  # "indirect" (shooting, verified extremal) or "direct" (collocation)
    singular_arcs: tuple[tuple[float, float], ...] = ()   # s, arcs with tau strictly in (0, 1)
    mesh_difference: float = math.nan   # -, direct: relative flight-time change coarse -> fine mesh
    work: float = math.nan    # work units the search spent (integration steps, esail.transfer.work)

    @property
    def tof_days(self) -> float:
        return self.tof / DAY

    @property
    def n_switches(self) -> int:
        return len(self.switch_times)

    @property
    def best_residual(self) -> float:
        return self.residual

    def summary(self) -> dict[str, Any]:
        """Scalars for tables and JSON (units in the names)."""
        return {"success": self.success, "status": self.status, "message": self.message,
                "method": self.method, "model": self.model, "law": self.law,
                "r0_au": self.r0 / AU, "r1_au": self.r1 / AU, "a_c_mm_s2": self.a_c / MM_S2,
                "theta1_deg": None if self.theta1 is None else self.theta1 / DEG,
                "moving_target": self.moving_target, "tof_days": self.tof_days,
                "revolutions": self.revolutions, "n_switches": self.n_switches,
                "switch_times_days": [t / DAY for t in self.switch_times],
                "coast_arcs_days": [[a / DAY, b / DAY] for a, b in self.coast_arcs],
                "arc_modes": list(self.arc_modes), "delta0_deg": self.delta0 / DEG,
                "residual": self.residual, "h_drift": self.h_drift,
                "structure_ok": self.structure_ok, "seconds": self.seconds, "solver": self.solver,
                "singular_arcs_days": [[a / DAY, b / DAY] for a, b in self.singular_arcs],
                "mesh_difference": self.mesh_difference, "work": self.work,
                "attempts": [a.__dict__ for a in self.attempts]}


# --------------------------------------------------------------------------------------------
# Eq. (49)
# --------------------------------------------------------------------------------------------


def eq49_flight_time(r0: float, r1: float, a_c: float, gamma_bar: float | None = None,
                     alpha_bar: float | None = None, law: ControlLaw | None = None,
                     gm: float = HELIO.gm) -> float:
    """Approximate minimum flight time [s] of a slow spiral (Quarta & Mengali 2016, Eq. 49):
    dt = |sqrt(mu r1) - sqrt(mu r0)| / (a_c r_E gamma_bar sin(alpha_bar)).

    ``gamma_bar``, ``alpha_bar`` [rad]: the mean thrust; default the law's largest transverse
    thrust (R for the refined model, the pitch alpha_n = 45 deg of the paper; sin(alpha_max)
    for the classical). The paper's sign change of alpha_bar for r1 < r0 is the absolute value.
    """
    r0 = check_range("r0", r0, 0.0, lo_open=True, unit="m")
    r1 = check_range("r1", r1, 0.0, lo_open=True, unit="m")
    a_c = check_range("a_c", a_c, 0.0, lo_open=True, unit="m/s^2")
    if gamma_bar is None or alpha_bar is None:
        if law is None:
            law = law_for("refined")[0]
        k = law.transverse_max
    else:
        k = check_range("gamma_bar", gamma_bar, 0.0, 1.0, lo_open=True) * math.sin(
            abs(check_finite("alpha_bar", alpha_bar)))
    return abs(math.sqrt(gm * r1) - math.sqrt(gm * r0)) / (a_c * AU * k)


# --------------------------------------------------------------------------------------------
# The solver
# --------------------------------------------------------------------------------------------


@dataclass
class _Problem:
    """The canonical problem and what the search collects."""

    law: ControlLaw
    model: str
    r0: float          # canonical
    r1: float
    a_c_nd: float
    scales: Scales
    rtol: float
    attempts: list[Attempt] = field(default_factory=list)
    found: list[tuple[float, np.ndarray, str, "_Check", ShootingProblem]] = field(default_factory=list)
    # fixed-angle optima found by direct collocation only: (tof [s], fine, coarse, label)
    found_direct: list[tuple[float, Any, Any, str]] = field(default_factory=list)
    # fixed-angle extremals with singular arcs: (tof [s], MultiArcProblem, z, check, label)
    found_multi: list[tuple[float, Any, np.ndarray, dict, str]] = field(default_factory=list)
    best_residual: float = math.inf
    chain: bool = True     # whether the cold start may run a chain of final orbits (not nested)

    def shooting(self, a_c_nd: float | None = None, theta_goal: float | None = None,
                 target_rate: float = 0.0, r1: float | None = None) -> ShootingProblem:
        return ShootingProblem(self.law, self.a_c_nd if a_c_nd is None else a_c_nd, self.r0,
                               self.r1 if r1 is None else r1, theta_goal, target_rate, self.rtol)

    def t49(self, a_c_nd: float | None = None) -> float:
        a = self.a_c_nd if a_c_nd is None else a_c_nd
        return abs(math.sqrt(self.r1) - math.sqrt(self.r0)) / (a * self.law.transverse_max)


def _spiral_start(p: _Problem, a_c_nd: float, dd: float = 0.0, rate: float = 0.0,
                  tf: float = 1.0) -> np.ndarray:
    """delta0 = +-(90 deg + dd), d(delta)/dt(t0) = rate x the initial mean motion, t1 = tf x Eq. (49).

    From Eqs. (21)-(22) at t0 (u = 0, lam_theta = 0, |lam| = 1):
    d(delta)/dt = lam_r sin(delta) - omega0 (1 + cos^2 delta).
    """
    sgn = 1.0 if p.r1 > p.r0 else -1.0
    d0 = sgn * (0.5 * math.pi + dd)
    w0 = p.r0 ** -1.5
    lam_r0 = (w0 * (1.0 + math.cos(d0) ** 2) + rate * w0) / math.sin(d0)
    return np.array([d0, lam_r0, math.log(tf * p.t49(a_c_nd))])


# the lists of starts: (delta0 offset [rad], primer rate [n0], flight time factor). The
# classical law keeps its direction fixed while delta stays in a clipped arc, so its starts
# need primer rates that carry delta across the arcs (else the Jacobian has zero columns).
_STARTS = {
    "refined": (
        (0.0, 0.0, 1.0), (-0.35, 0.0, 0.9), (0.2, 0.0, 1.0), (-0.7, 0.5, 0.8), (0.0, 0.5, 0.7),
        (0.0, -0.5, 1.2), (-0.35, -0.5, 1.1), (0.35, 0.5, 0.8), (-1.0, 0.0, 1.0), (-0.5, 1.0, 0.9),
    ),
    "classical": (
        (-0.7, 0.5, 0.8), (0.0, -1.0, 0.9), (-0.4, 1.0, 1.1), (0.2, -2.0, 0.7), (-1.0, 2.0, 1.0),
        (-0.2, -0.6, 0.9), (0.2, -1.5, 1.2), (-1.2, 0.8, 0.7), (-0.6, 2.8, 1.1), (-0.1, 0.7, 1.0),
    ),
}
_N_STARTS = {"quick": 10, "normal": 4, "thorough": 10, "neighbour": 2, "starts": 4}


def _to_si_tof(p: _Problem, z: np.ndarray) -> float:
    return math.exp(z[2]) * p.scales.time


def _consider(p: _Problem, sp: ShootingProblem, res: ShootResult, start: str) -> bool:
    """Record an LM run; verify and keep a converged one. Returns whether it was verified."""
    p.best_residual = min(p.best_residual, res.residual)
    if not res.success:
        p.attempts.append(Attempt(start, False, False, res.residual, math.nan, res.iterations, res.message))
        return False
    chk = _check(sp, res.z)
    tof = _to_si_tof(p, res.z)
    p.attempts.append(Attempt(start, True, chk.ok, chk.residual, tof, res.iterations, chk.note))
    if chk.ok:
        p.found.append((tof, res.z.copy(), start, chk, sp))
    return chk.ok


@dataclass
class _Check:
    ok: bool
    residual: float
    h_drift: float
    structure_ok: bool
    scale: float
    note: str
    extremal: Extremal | None = None


def _check(sp: ShootingProblem, z: np.ndarray, n: int = 2001) -> _Check:
    """Verify an extremal: boundary residual, H constant, switching structure, H scale > 0,
    no Sun dive (see :func:`verify`)."""
    prop = ExtremalPropagator(sp.law, sp.a_c_nd, k=0, rtol=sp.rtol)
    t1 = sp.t1(z)
    ex = prop.propagate(sp.initial_state(z), t1, dense=True)
    if not ex.success:
        return _Check(False, math.inf, math.inf, False, math.nan, ex.message)
    F = sp.residual(ex, z)
    resid = float(np.max(np.abs(F)))
    scale = sp.hamiltonian_scale(z)
    ts = np.unique(np.concatenate([np.linspace(0.0, t1, n), ex.switch_t]))
    Y, modes = ex.sample(ts)
    h = _h_values(sp, Y, modes)
    h0 = h[0]
    drift = float(np.max(np.abs(h / h0 - 1.0))) if h0 != 0 else math.inf
    # switching structure: away from the switches, the arc's mode is the law's mode at delta
    g = sp.law.event_values(Y[:, 6], Y[:, 7])
    margin = np.abs(g[np.arange(len(modes)), modes])
    structure_ok = bool(np.all((np.argmax(g, axis=1) == modes) | (margin < 1e-7)))
    notes = []
    if resid > RESIDUAL_ACCEPT:
        notes.append(f"boundary residual {resid:.2g} > {RESIDUAL_ACCEPT:g}")
    if not drift <= H_DRIFT_ACCEPT:
        notes.append(f"H drift {drift:.2g} > {H_DRIFT_ACCEPT:g}")
    if not structure_ok:
        notes.append("switching structure inconsistent with the control law")
    if not scale > 0:
        notes.append("H(t0) <= 0: the costates describe a maximum-time extremal")
    if np.min(Y[:, 0]) < R_MIN:
        notes.append(f"the extremal dives to r = {np.min(Y[:, 0]):.3g} au")
    ok = not notes
    return _Check(ok, resid, drift, structure_ok, scale, "; ".join(notes) or "verified", ex)


def _h_values(sp: ShootingProblem, Y: np.ndarray, modes: np.ndarray) -> np.ndarray:
    from ..core.propagate import NUMPY_OPS
    from .hamiltonian import hamiltonian

    pars = np.array([sp.law.modes[m].pars(sp.a_c_nd)[:4] for m in modes]).T
    return np.asarray(hamiltonian(list(Y.T), list(pars), NUMPY_OPS, sp.law.exponent), dtype=float)


def _continue_ac(p: _Problem, z_seed: np.ndarray, a_from: float, a_to: float, label: str = "",
                 r1_from: float | None = None, max_steps: int = 60,
                 limit: float = math.inf) -> np.ndarray | None:
    """Follow a converged extremal from (a_from, r1_from) to (a_to, p.r1) (canonical) along a
    straight path in (ln a_c, r1), with adaptive steps and a secant predictor; None if it fails."""
    r1_from = p.r1 if r1_from is None else r1_from
    la0, la1 = math.log(a_from), math.log(a_to)

    def at(s: float) -> tuple[float, float]:
        return math.exp(la0 + s * (la1 - la0)), r1_from + s * (p.r1 - r1_from)

    def t49(s: float) -> float:
        a, r1 = at(s)
        return abs(math.sqrt(r1) - math.sqrt(p.r0)) / (a * p.law.transverse_max)

    z, s = z_seed.copy(), 0.0
    prev: tuple[float, np.ndarray] | None = None
    span = max(abs(la1 - la0) / math.log(1.6), abs(p.r1 - r1_from) / 0.08, 1.0)
    ds = 1.0 / span
    for _ in range(max_steps):
        if s >= 1.0:
            return z
        if work.spent() > limit:
            return None
        s_next = min(1.0, s + ds)
        if prev is None:
            zp = z.copy()
            zp[2] += math.log(t49(s_next) / t49(s))      # flight time scaled by Eq. (49)
        else:   # secant predictor
            zp = z + (s_next - s) / (s - prev[0]) * (z - prev[1])
        a, r1 = at(s_next)
        # one Levenberg-Marquardt run per step, without the strongly damped second one of
        # _lm_both: a failed step is halved anyway, and on the long spirals the second run
        # rescued 9 of 157 failed steps for 14 s (classical Earth to 0.3 au at 0.1 mm/s^2)
        res = lm_solve(p.shooting(a, r1=r1), zp, tol=RESIDUAL_TOL, max_iter=40,
                       work_limit=min(limit, work.limit()))
        if res.success:
            prev, z, s = (s, z), res.z, s_next
            ds = min(ds * 1.5, 0.5)
        else:
            ds *= 0.5
            if ds < 1e-3:
                return None
    return z if s >= 1.0 else None


def _lm_both(sp: ShootingProblem, z0: np.ndarray, max_iter: int, limit: float | None = None) -> ShootResult:
    """Levenberg-Marquardt with relative damping, then with strong damping if that fails."""
    limit = work.limit() if limit is None else min(limit, work.limit())
    res = lm_solve(sp, z0, tol=RESIDUAL_TOL, max_iter=max_iter, work_limit=limit)
    if res.success:
        return res
    res2 = lm_solve(sp, z0, tol=RESIDUAL_TOL, max_iter=max_iter, damping="strong", work_limit=limit)
    return res2 if res2.success or res2.residual < res.residual else res


def _cold_start(p: _Problem, effort: str, limit: float, spiral_direct: bool = True) -> None:
    sp = p.shooting()
    starts = _STARTS[p.law.name]
    # the starts get a share of the work too: on a decade-long transfer (Earth to 10 au at
    # 1 mm/s^2) one iteration takes seconds and three starts used the whole budget
    d_st = _share(limit, STAGE_SHARES[0]) if p.chain else limit
    for i, (dd, rate, tf) in enumerate(starts[:_N_STARTS[effort]]):
        if work.spent() > d_st:
            break
        z0 = _spiral_start(p, p.a_c_nd, dd, rate, tf)
        res = _lm_both(sp, z0, 50, d_st)
        ok = _consider(p, sp, res, f"start {i + 1}: delta0 = {math.degrees(z0[0]):.0f} deg, "
                                   f"primer rate {rate:+.1f} n0, t1 = {tf:.2f} x Eq. (49)")
        if ok and effort == "quick":
            return
    if (p.found and effort != "thorough") or effort in ("neighbour", "starts"):
        return
    # the continuations below get shares of the work left, so that the chain of final orbits
    # (the stage that reaches the long spirals) keeps one (Earth to 5.2 au at 0.2 mm/s^2, refined:
    # the continuations took 40 s of the 60 without converging, the chain alone 24 s)
    d_ac = _share(limit, STAGE_SHARES[0]) if p.chain else limit
    # continuation in a_c: seeds at a_c x 2^-k and 2^k (the spiral start is best at small a_c
    # for outward transfers, other starts at larger a_c), followed back to a_c
    for k in (-1, 1, -2, 2, -3, 3):
        if work.spent() > d_ac:
            break
        a_seed = p.a_c_nd * 2.0 ** k
        sps = p.shooting(a_seed)
        f = f"x {2 ** k}" if k > 0 else f"/ {2 ** -k}"
        label = f"continuation in a_c from a_c {f}"
        for i, (dd, rate, tf) in enumerate(starts[:4]):
            res = lm_solve(sps, _spiral_start(p, a_seed, dd, rate, tf), tol=RESIDUAL_TOL, max_iter=40,
                           work_limit=d_ac)
            if res.success:
                z = _continue_ac(p, res.z, a_seed, p.a_c_nd, limit=d_ac)
                if z is None:
                    p.attempts.append(Attempt(f"{label} (start {i + 1} there)", False, False, math.nan, math.nan, 0,
                                              "the continuation stalled"))
                else:
                    res2 = lm_solve(sp, z, tol=RESIDUAL_TOL, max_iter=20)
                    if _consider(p, sp, res2, f"{label} (start {i + 1} there)"):
                        if effort != "thorough":
                            return
                break
        else:
            p.attempts.append(Attempt(label, False, False, math.nan, math.nan, 0, "no start converged there"))
    # continuation in r1 from a closer final orbit, r0 (r1/r0)^(1/2^k)
    d_r1 = _share(limit, STAGE_SHARES[1]) if p.chain else limit
    for k in (1, 2, 3):
        if p.found or work.spent() > d_r1:
            break
        r1_s = p.r0 * (p.r1 / p.r0) ** (0.5 ** k)
        sps = p.shooting(r1=r1_s)
        label = f"continuation in r1 from r1 = {r1_s * p.scales.length / AU:.4g} au"
        for i, (dd, rate, tf) in enumerate(starts[:4]):
            q = _Problem(p.law, p.model, p.r0, r1_s, p.a_c_nd, p.scales, p.rtol)
            res = _lm_both(sps, _spiral_start(q, p.a_c_nd, dd, rate, tf), 40)
            if res.success:
                z = _continue_ac(p, res.z, p.a_c_nd, p.a_c_nd, r1_from=r1_s, limit=d_r1)
                if z is None:
                    p.attempts.append(Attempt(f"{label} (start {i + 1} there)", False, False, math.nan, math.nan, 0,
                                              "the continuation stalled"))
                else:
                    res2 = lm_solve(sp, z, tol=RESIDUAL_TOL, max_iter=20)
                    _consider(p, sp, res2, f"{label} (start {i + 1} there)")
                break
        else:
            p.attempts.append(Attempt(label, False, False, math.nan, math.nan, 0, "no start converged there"))
    if p.found or work.spent() >= limit:
        return
    if p.r1 < p.r0 and p.chain:
        if _time_reversed(p, limit) and effort != "thorough":
            return
    if p.chain:
        _chain_r1(p, limit)
    if p.found or p.found_multi or work.spent() >= limit or not spiral_direct:
        return
    _direct_seed(p, sp, limit)


STAGE_SHARES = (0.35, 0.3)    # of the work left: the starts and the continuation in a_c each, then in r1


def _share(limit: float, frac: float) -> float:
    """The work limit of a stage that may spend ``frac`` of the work left before ``limit``."""
    now = work.spent()
    return limit if not math.isfinite(limit) else now + frac * max(limit - now, 0.0)


def _time_reversed(p: _Problem, limit: float) -> bool:
    """An inward transfer from the outward one r1 -> r0 (its own cold start): reversing time and
    mirroring the polar angle maps an extremal of one onto an extremal of the other with the
    same flight time (the thrust sets are symmetric in a_theta). The mirror image starts with
    delta(0) = -delta*(T) and d(delta)/dt(0) = d(delta*)/dt(T), which give delta0 and lam_r0 by
    MT Eqs. (21)-(22) at t0 (see :func:`_spiral_start`); the shooting then converges in a few
    iterations (the mapping is exact: |F| ~ 1e-9 before the first)."""
    q = _Problem(p.law, p.model, p.r1, p.r0, p.a_c_nd, p.scales, p.rtol, chain=False)
    _cold_start(q, "starts", limit)      # its starts only (cheap; the chain comes next here)
    label = "time-reversed solution of the outward problem r1 -> r0"
    if not q.found:
        p.attempts.append(Attempt(label, False, False, math.nan, math.nan, 0, "the outward problem did not converge"))
        return False
    sp = p.shooting()
    ok = False
    w0 = p.r0 ** -1.5
    for tof, z, start, chk, sq in sorted(q.found, key=lambda f: f[0])[:3]:
        t1 = sq.t1(z)
        Y, modes = chk.extremal.sample(np.array([t1]))
        y = Y[0]
        f = sq.prop0.f(y, int(modes[0]))
        rate = (y[6] * f[7] - y[7] * f[6]) / (y[6] ** 2 + y[7] ** 2)
        d0 = -math.atan2(y[7], y[6])
        if abs(math.sin(d0)) < 1e-6:
            continue
        lr0 = (rate + w0 * (1.0 + math.cos(d0) ** 2)) / math.sin(d0)
        res = lm_solve(sp, np.array([d0, lr0, math.log(t1)]), tol=RESIDUAL_TOL, max_iter=20)
        ok |= _consider(p, sp, res, f"{label} ({start})")
    return ok


CHAIN_STEP = math.log(1.06)   # largest step of ln r1 in the chain of final orbits


def _chain_r1(p: _Problem, limit: float) -> None:
    """A chain of final orbits from next to r0 out (or in) to r1, as the studies run them: at
    each radius the previous solution is continued (flight time scaled by Eq. 49) beside two
    cold starts, and the fastest verified extremal goes on; where a step is lost (the
    extremals change structure: revolutions, coast arcs) it is halved. The cold start of a long
    inward spiral of the classical model needs this."""
    sc = p.scales
    ratio = math.log(p.r1 / p.r0)
    a_si = p.a_c_nd / thrust_scale_nd(1.0, p.law.exponent, sc)
    step = math.copysign(min(CHAIN_STEP, abs(ratio) / 4), ratio)
    x = 0.0                        # ln(r / r0) of the last solved orbit
    prev: Seed | None = None
    label = f"chain of final orbits from r1 = {p.r0 * math.exp(step) * sc.length / AU:.4g} au"
    n_ok = 0
    q = None
    last = None                    # (r1, ShootingProblem, z, check) of the last solved orbit
    tried_singular = False
    step_at_loss = None
    from . import direct
    direct_ok = direct.available()
    while True:
        if work.spent() > limit:
            p.attempts.append(Attempt(label, False, False, math.nan, math.nan, n_ok,
                                      f"work budget spent at r1 = {p.r0 * math.exp(x) * sc.length / AU:.4g} au"))
            return
        x_new = ratio if abs(ratio - x) <= abs(step) * 1.0001 else x + step
        rk = p.r1 if x_new == ratio else p.r0 * math.exp(x_new)
        q = _Problem(p.law, p.model, p.r0, rk, p.a_c_nd, sc, p.rtol, chain=False)
        if prev is not None:
            _from_seed(q, prev)
            if not q.found or x_new == ratio:          # competing extremals, as in the studies
                _cold_start(q, "neighbour", limit)
        grazing = _grazing(p, last) if not q.found and prev is not None and not tried_singular else math.inf
        if grazing < NEAR_GRAZING:
            # a switch of the followed family is nearly tangential, so a singular arc may be
            # about to be born (refined, outward beyond 1.7 au at 1 mm/s^2): halve the step
            # first; where the family still ends, the structure continuation from the last
            # bang-off extremal, before the full cold starts of the steps as before
            if step_at_loss is None:
                step_at_loss = step
            if abs(step) >= CHAIN_STEP / 16:
                step /= 2.0
                continue
            tried_singular = True
            if grazing > GRAZING_RATE or not _singular_branch(p, *last, limit):
                step = step_at_loss
                continue
            else:
                p.attempts.insert(len(p.attempts) - 1, Attempt(
                    label, False, False, math.nan, math.nan, n_ok,
                    f"the bang-off family followed to r1 = {last[0] * sc.length / AU:.4g} au, where it ends"))
                return
        if not q.found and prev is not None and direct_ok:
            # the collocation started from the last extremal does not care about the switching
            # structure, so it crosses the changes (revolutions, coast arcs) where the followed
            # family ends; its multipliers seed the shooting (2-5 s against ~30 s of a failing
            # full cold start on the classical inward spirals)
            rl, spl, zl, chkl = last
            hist = _history(spl, zl, chkl.extremal, 1.0 / chkl.scale, 401, sc)
            _direct_seed(q, q.shooting(), limit, initial=hist, max_iter=CHAIN_DIRECT_ITER,
                         label=f", from the extremal at r1 = {rl * sc.length / AU:.4g} au")
        if not q.found:      # next to r0, or the followed family ended: the full cold start
            # without its last resort, the collocation from the tangential spiral, where the one
            # from the last extremal has just failed (on the long inward spirals it cost 2-9 s at
            # each lost step and never succeeded: classical Earth to 0.3 au at 0.1 mm/s^2)
            _cold_start(q, "normal", limit, spiral_direct=prev is None or not direct_ok)
        if not q.found:
            if prev is None or abs(step) < CHAIN_STEP / 16:
                p.attempts.append(Attempt(label, False, False, math.nan, math.nan, n_ok,
                                          f"lost at r1 = {rk * sc.length / AU:.4g} au"))
                return
            step /= 2.0
            continue
        n_ok += 1
        step_at_loss = None
        t_min = min(f[0] for f in q.found)
        best = next(f for f in q.found if f[0] <= t_min * (1 + 1e-7))
        prev = Seed(tuple(float(v) for v in best[1]), p.r0 * sc.length, rk * sc.length, a_si, p.law.describe())
        last = (rk, best[4], best[1], best[3])
        if x_new == ratio:
            break
        x = x_new
        step = math.copysign(min(CHAIN_STEP, abs(step) * 1.5), ratio)
    label = label.replace("chain of", f"chain of {n_ok}")
    for tof, z, start, chk, sp in q.found:
        p.attempts.append(Attempt(f"{label}; last step: {start}", True, True, chk.residual, tof, 0, chk.note))
        p.found.append((tof, z, f"{label}; last step: {start}", chk, sp))


GRAZING_RATE = 0.05    # largest |d phi/dt| t1 / |lam| at a switch where a singular arc is sought
GRAZING_PHI = 1e-3     # largest |phi| / |lam| inside an arc where one is sought
NEAR_GRAZING = 0.2     # the chain halves its step before any cold start below this rate


def _grazing(p: _Problem, last: tuple) -> float:
    from .singular import grazing_rate

    _, sp, z, chk = last
    return grazing_rate(p.law, p.a_c_nd, chk.extremal, sp.t1(z))


def _singular_branch(p: _Problem, r_last: float, sp: ShootingProblem, z: np.ndarray, chk: "_Check",
                     limit: float) -> bool:
    """Where the chain of final orbits loses the bang-off family (its switching function grazes
    zero, so a singular arc is born: outward beyond about 1.7 au at 1 mm/s^2), the structure
    continuation of :mod:`esail.transfer.singular` goes on from the last bang-off extremal with a
    singular arc inserted at each candidate place, and on to r1 with the structure changes it
    meets (a coast arc shrinking to nothing, the singular throttle reaching 0 or 1)."""
    from . import singular as sg

    sc = p.scales
    off = _coast_mode(p.law)
    t1 = sp.t1(z)
    # the thrust modes next to a coast arc (refined: "on"; classical: the clipped ones): the
    # singular arc lies on the boundary between the coast and one of them
    ons = list(dict.fromkeys(on for _, on, _ in sg.coast_switch_rates(p.law, p.a_c_nd, chk.extremal, t1))) or \
        [m for m in dict.fromkeys(int(m) for m in chk.extremal.modes) if p.law.modes[m].tau > 0.0]
    label = (f"singular-arc continuation in r1 from the bang-off extremal at r1 = "
             f"{r_last * sc.length / AU:.4g} au")
    c = None
    for on in ons:
        # a grazing switch only (far outward, |d phi/dt| t1 ~ 1e-3; a fold of the family, as on
        # the classical inward spirals, has 6 or more): else the search costs ~10 s for nothing
        cands = [(s, np.concatenate([z[:3], [0.0], tj]))
                 for s, tj in sg.singular_insertions(p.law, p.a_c_nd, chk.extremal, t1, on,
                                                     max_rate=GRAZING_RATE, max_phi=GRAZING_PHI)]
        if not cands:
            continue
        c = sg.continue_in_r1(p.law, p.a_c_nd, p.r0, r_last, p.r1, cands, on, off, p.rtol, tol=RESIDUAL_TOL,
                              work_limit=limit)
        if c.success:
            break
    if c is None or not c.success:
        where = (f"; last verified at r1 = {c.r1_reached * sc.length / AU:.4g} au"
                 if c is not None and c.problem is not None else "")
        p.attempts.append(Attempt(label, False, False, math.nan, math.nan, 0 if c is None else c.steps,
                                  ("no grazing switch next to a coast arc" if c is None else c.message) + where))
        return False
    names = " -> ".join("(" + ", ".join("singular" if m == sg.SINGULAR else p.law.modes[m].name for m in s) + ")"
                        for s in c.structures)
    _keep_structure(p, c, label + f" ({c.steps} steps; structures {names})")
    return True


def _coast_mode(law: ControlLaw) -> int:
    """The index of the law's thrust-off mode."""
    return next(i for i, m in enumerate(law.modes) if m.tau == 0.0)


def _keep_structure(p: _Problem, c: Any, label: str) -> None:
    """Record the verified multi-arc extremal of a successful structure continuation ``c``."""
    tof = c.problem.t1(c.z) * p.scales.time
    p.attempts.append(Attempt(label, True, True, c.check["residual"], tof, c.steps, c.check["note"]))
    p.found_multi.append((tof, c.problem, c.z.copy(), c.check, label))


def _direct_seed(p: _Problem, sp: ShootingProblem, limit: float = math.inf, initial: Any = None,
                 label: str = "", max_iter: int = SEED_DIRECT_ITER) -> None:
    """Last resort: a coarse direct collocation from the tangential spiral (or from ``initial``,
    a neighbouring extremal's TransferHistory); its multipliers give the initial costates
    (direction) and its flight time t1."""
    from . import direct

    if not direct.available():
        p.attempts.append(Attempt("direct collocation seed", False, False, math.nan, math.nan, 0,
                                  "skipped: CasADi is not installed"))
        return
    sc = p.scales
    d = direct.direct_transfer(p.r0 * sc.length, p.r1 * sc.length, p.a_c_nd / thrust_scale_nd(1.0, p.law.exponent, sc),
                               p.law,
                               segments=80, tol=1e-7, max_iter=_iters(max_iter, limit), scales=sc, initial=initial,
                               max_wall_time=work.seconds_left())
    _charge_direct(d)
    name = "direct collocation seed" + label
    if not d.success or d.lam0_nd is None or not np.all(np.isfinite(d.lam0_nd)):
        p.attempts.append(Attempt(name, False, False, math.nan, math.nan, d.iterations, d.message))
        return
    lam = d.lam0_nd
    norm = math.hypot(lam[2], lam[3])
    z0 = np.array([math.atan2(lam[3], lam[2]), lam[0] / norm, math.log(d.tof / sc.time)])
    res = lm_solve(sp, z0, tol=RESIDUAL_TOL, max_iter=60)
    _consider(p, sp, res, f"seeded by direct collocation (80 segments{label}, {d.tof_days:.1f} days)")


def _from_seed(p: _Problem, seed: Seed) -> None:
    if seed.law.split(" (")[0] != p.law.name:   # a seed of the same family of laws only
        return
    old = _Problem(p.law, p.model, seed.r0 / p.scales.length, seed.r1 / p.scales.length,
                   thrust_scale_nd(seed.a_c, p.law.exponent, p.scales), p.scales, p.rtol)
    if (p.r1 > p.r0) != (old.r1 > old.r0) or abs(old.r0 - p.r0) > 1e-12 * p.r0:
        return
    label = (f"continued from the neighbour r1 = {seed.r1 / AU:.4g} au, "
             f"a_c = {seed.a_c / MM_S2:.4g} mm/s^2")
    if seed.structure is not None:
        _from_structure_seed(p, old, seed, label)
        return
    z0 = np.array(seed.z[:3], dtype=float)
    z0[2] += math.log(p.t49() / old.t49())           # rescale the flight time by Eq. (49)
    sp = p.shooting()
    res = _lm_both(sp, z0, 50)
    if res.success:
        _consider(p, sp, res, label)
        return
    # a path of small steps from the neighbour's problem to this one
    z = _continue_ac(p, np.array(seed.z[:3], dtype=float), old.a_c_nd, p.a_c_nd, r1_from=old.r1)
    if z is None:
        _consider(p, sp, res, label)
        return
    res = lm_solve(sp, z, tol=RESIDUAL_TOL, max_iter=20)
    _consider(p, sp, res, label + " in small steps")


def _from_structure_seed(p: _Problem, old: _Problem, seed: Seed, label: str) -> None:
    """A neighbour with singular arcs (far outward, free final angle): its multi-arc extremal
    continued in r1 to this problem (:func:`~esail.transfer.singular.continue_in_r1`, with the
    structure changes it meets), or solved again at the same radius."""
    from . import singular as sg

    label = label.replace("continued", "structure continuation")
    if abs(old.a_c_nd - p.a_c_nd) > 1e-12 * p.a_c_nd:
        p.attempts.append(Attempt(label, False, False, math.nan, math.nan, 0,
                                  "skipped: the structure continuation runs in r1 at the neighbour's a_c only"))
        return
    off = _coast_mode(p.law)
    z = np.array(seed.z, dtype=float)
    dx = abs(math.log(p.r1 / old.r1))
    if dx < 1e-12:
        mp, res = sg.solve_structure(p.law, p.a_c_nd, p.r0, p.r1, None, 0.0, seed.structure, seed.on_mode, z,
                                     p.rtol, tol=RESIDUAL_TOL, work_limit=work.limit())
        chk = sg.check_structure(mp, res.z) if res is not None and res.success else None
        c = sg.StructureContinuation(chk is not None and chk["ok"], "solved again" if chk else "not converged",
                                     mp, None if res is None else res.z, chk, p.r1, 1, [mp.structure])
    else:
        c = sg.continue_in_r1(p.law, p.a_c_nd, p.r0, old.r1, p.r1, [(seed.structure, z)], seed.on_mode, off,
                              p.rtol, tol=RESIDUAL_TOL, work_limit=work.limit(), first_step=min(0.005, dx))
    if not c.success:
        note = c.message if c.check is None or c.check.get("ok") else c.check.get("note", c.message)
        p.attempts.append(Attempt(label, False, False, math.nan, math.nan, c.steps, note))
        return
    _keep_structure(p, c, label + f" ({c.steps} step(s))")


def _fixed_angle(p: _Problem, z_free: np.ndarray | None, theta1: float, moving: bool, limit: float,
                 free_history: Any = None) -> None:
    """Fixed final angle: two revolution counts are tried, theta1 + 2 pi m just below and just
    above the free solution's final angle. For each, the bang-off extremals are followed in
    lam_theta from the free solution (:func:`_fixed_goal_indirect`); where that family ends
    (the optimum grows a singular arc, or the goal is out of its reach), direct collocation
    continued in the goal takes over (:func:`_fixed_goal_direct`)."""
    rate = p.r1 ** -1.5 if moving else 0.0
    if free_history is not None:          # (with singular arcs: the direct search only)
        base = float(free_history.theta[-1]) - rate * float(free_history.t[-1]) / p.scales.time
    else:
        ex = p.shooting().evaluate(z_free, jacobian=False)[2]
        base = float(ex.y1[1]) - rate * math.exp(z_free[2])
    m_lo = math.floor((base - theta1) / (2 * math.pi))
    for m in (m_lo, m_lo + 1):
        goal = theta1 + 2 * math.pi * m
        label = f"free solution followed to the final angle theta1 + {m} x 360 deg"
        if work.spent() > limit:
            p.attempts.append(Attempt(label, False, False, math.nan, math.nan, 0, "work budget spent"))
            continue
        if free_history is not None:
            _fixed_goal_direct(p, None, base, goal, rate, limit, label, free_history=free_history)
        elif not _fixed_goal_indirect(p, z_free, base, goal, rate, limit, label):
            _fixed_goal_direct(p, z_free, base, goal, rate, limit, label)


def _fixed_goal_indirect(p: _Problem, z_free: np.ndarray, base: float, goal: float, rate: float,
                         limit: float, label: str) -> bool:
    """lam_theta is followed from 0 (the free solution) with the three-unknown problem solved at
    each value, until the final angle minus the goal changes sign; Brent's method then finds
    lam_theta (a 1-D root, robust where the four-unknown Newton step is not: the fixed-angle
    extremals are very sensitive to delta0). Returns whether a verified extremal was found."""
    from scipy.optimize import brentq

    cache: dict[float, np.ndarray] = {0.0: z_free.copy()}

    def solve3(lt: float) -> tuple[np.ndarray, float] | None:
        near = min(cache, key=lambda k: abs(k - lt))
        sp = ShootingProblem(p.law, p.a_c_nd, p.r0, p.r1, None, rate, p.rtol, lam_theta=lt)
        res = lm_solve(sp, cache[near], tol=RESIDUAL_TOL * 0.1, max_iter=40)
        if not res.success:
            return None
        cache[lt] = res.z
        ex = sp.evaluate(res.z, jacobian=False)[2]
        if sp.hamiltonian_scale(res.z) <= 0:
            return None
        return res.z, float(ex.y1[1]) - rate * sp.t1(res.z)      # the goal this extremal meets

    label = label + " in lam_theta (bang-off extremals)"
    direction = 1.0 if goal > base else -1.0
    lt, g_prev, step = 0.0, base - goal, 0.02 * direction
    bracket = None
    receding = 0
    for _ in range(200):
        if receding >= 3:          # the final angle moves away from the goal: the family folds
            break
        if work.spent() > limit:
            break
        out = solve3(lt + step)
        if out is None:
            step *= 0.5
            if abs(step) < 1e-7:
                break
            continue
        g = out[1] - goal
        if g * g_prev <= 0:
            bracket = (lt, lt + step)
            break
        receding = receding + 1 if abs(g) > abs(g_prev) else 0
        # secant step towards the root, at most doubling
        slope = (g - g_prev) / step
        lt, g_prev = lt + step, g
        guess = -g / slope if slope != 0 else 2 * step
        step = math.copysign(min(abs(guess) * 1.2, abs(step) * 2.0), guess)
    if bracket is None:
        p.attempts.append(Attempt(label, False, False, math.nan, math.nan, 0,
                                  f"the family ends {abs(g_prev):.3g} rad short of the goal"
                                  if lt else "no bracket in lam_theta"))
        return False
    try:
        lt_star = brentq(lambda x: (solve3(x) or (None, math.nan))[1] - goal, *sorted(bracket),
                         xtol=1e-13, rtol=1e-13, maxiter=100)
    except (ValueError, RuntimeError) as exc:
        p.attempts.append(Attempt(label, False, False, math.nan, math.nan, 0, f"root search failed: {exc}"))
        return False
    z3, _ = solve3(lt_star)
    z4 = np.concatenate([z3, [lt_star]])
    sp = p.shooting(theta_goal=goal, target_rate=rate)
    res = ShootResult(True, z4, None, 0.0, 0, 0, "converged")
    return _consider(p, sp, res, label)


DIRECT_STEP = 0.3            # rad: largest step of the goal in the direct continuation
DIRECT_SEGMENTS = (80, 240)  # the continuation's mesh and the final one
MESH_ACCEPT = 1e-3           # relative flight-time difference of the two meshes, at most (the 0.1% of
#                              the indirect-direct cross-check; bang-off switches inside a segment are
#                              resolved to O(h) with interpolated controls)
DIRECT_H_ACCEPT = 0.05       # |H/H(t0) - 1| from the multipliers at most (their error is O(h))
SINGULAR_TAU = 0.01          # a node with tau in (this, 1 - this) lies on a singular arc


def _fixed_goal_direct(p: _Problem, z_free: np.ndarray | None, base: float, goal: float, rate: float,
                       limit: float, label: str, free_history: Any = None) -> None:
    """Direct collocation continued in the goal angle from the free solution (warm starts, steps
    of at most DIRECT_STEP), then solved again on a finer mesh. The fine mesh's multipliers seed
    the four-unknown shooting; if that gives a verified extremal it is kept, else the direct
    solution is kept when the two meshes agree and its multipliers are consistent with the
    control law (typically it has a singular arc, tau strictly between 0 and 1, which the
    bang-off shooting cannot represent)."""
    from . import direct

    label = label + " by direct collocation"
    if not direct.available():
        p.attempts.append(Attempt(label, False, False, math.nan, math.nan, 0, "skipped: CasADi is not installed"))
        return
    sc = p.scales
    if free_history is not None:        # a free-angle extremal with singular arcs
        prev: Any = free_history
    else:
        sp_free = p.shooting()
        chk = _check(sp_free, z_free)
        prev = _history(sp_free, z_free, chk.extremal, 1.0 / chk.scale, 401, sc)
    a_c = p.a_c_nd / thrust_scale_nd(1.0, p.law.exponent, sc)
    kw = dict(scales=sc, target_rate=rate / sc.time, interpolate_controls=True)
    n_steps = max(1, math.ceil(abs(goal - base) / DIRECT_STEP))
    coarse, fine = DIRECT_SEGMENTS
    for k in range(1, n_steps + 1):
        if work.spent() >= limit:
            p.attempts.append(Attempt(label, False, False, math.nan, math.nan, 0,
                                      f"work budget spent at step {k} of {n_steps}"))
            return
        g = base + (goal - base) * k / n_steps
        d = direct.direct_transfer(p.r0 * sc.length, p.r1 * sc.length, a_c, p.law, segments=coarse, tol=1e-8,
                                   max_iter=_iters(800, limit), initial=prev, theta1=g, max_wall_time=work.seconds_left(), **kw)
        _charge_direct(d)
        if not d.success:
            where = "the goal" if k == n_steps else f"{g - base:+.3g} rad from the free solution's angle"
            p.attempts.append(Attempt(label, False, False, math.nan, math.nan, d.iterations,
                                      f"no solution at {where} ({d.message}): the goal may be out of reach "
                                      "with this revolution count"))
            return
        prev = d
    # the coarse solution's structure and multipliers are often enough for the multi-arc shooting
    if isinstance(p.law, CircleLaw) and _singular_extremal(p, prev, _direct_checks(p.law, prev, prev), goal,
                                                           rate, limit, label + f" ({coarse} segments)"):
        return
    df = direct.direct_transfer(p.r0 * sc.length, p.r1 * sc.length, a_c, p.law, segments=fine, tol=1e-10,
                                max_iter=_iters(1500, limit), initial=prev, theta1=goal, max_wall_time=work.seconds_left(), **kw)
    _charge_direct(df)
    if not df.success or df.lam_nd is None:
        p.attempts.append(Attempt(label, False, False, math.nan, math.nan, df.iterations,
                                  f"{fine}-segment mesh: {df.message}"))
        return
    lam = df.lam0_nd
    norm = math.hypot(lam[2], lam[3])
    z0 = np.array([math.atan2(lam[3], lam[2]), lam[0] / norm, math.log(df.tof / sc.time), lam[1] / norm])
    sp = p.shooting(theta_goal=goal, target_rate=rate)
    res = _lm_both(sp, z0, 60)
    if _consider(p, sp, res, label.replace(" by direct", ", shooting seeded by direct")):
        return
    dc = _direct_checks(p.law, df, prev)
    if isinstance(p.law, CircleLaw) and _singular_extremal(p, df, dc, goal, rate, limit,
                                                           label + f" ({fine} segments)"):
        return
    # the multipliers' switching function is reported, not required: its O(h) estimate is
    # poor on long coast arcs, where IPOPT's own optimality conditions hold regardless
    ok = dc["mesh_difference"] <= MESH_ACCEPT and dc["h_drift"] <= DIRECT_H_ACCEPT
    note = (f"{fine}/{coarse} segments differ by {dc['mesh_difference']:.1e}, H drift {dc['h_drift']:.1e} "
            f"(multipliers), {len(dc['singular'])} singular arc(s)"
            + ("" if dc["structure_ok"] else "; the multipliers' switching function disagrees with the "
               "throttle at some nodes"))
    p.attempts.append(Attempt(label, True, ok, dc["residual"], df.tof, df.iterations, note))
    if ok:
        p.found_direct.append((df.tof, df, prev, label))


def _singular_extremal(p: _Problem, df: Any, dc: dict[str, Any], goal: float, rate: float,
                       limit: float, label: str) -> bool:
    """Multi-arc shooting with singular arcs (:mod:`esail.transfer.singular`) on the direct
    solution's structure, seeded by its multipliers; a verified extremal is kept."""
    from . import singular as sg

    sc = p.scales
    T = sc.time
    off = _coast_mode(p.law)
    on = next(i for i, m in enumerate(p.law.modes) if m.tau > 0.0)
    arcs = [(k, a / T, b / T) for k, a, b in dc["arcs"]]
    label = label.replace(" by direct collocation", ", singular arcs by multi-arc shooting seeded by direct "
                          "collocation")
    st = sg.structure_from_direct(arcs, min_singular=0.03 * df.tof / T, off_mode=off, on_mode=on)
    if st is None:
        p.attempts.append(Attempt(label, False, False, math.nan, math.nan, 0,
                                  "a singular arc at t0 or t1: not handled by the multi-arc shooting"))
        return False
    modes, tj = st
    if sg.SINGULAR not in modes or df.lam_nd is None or df.h_nd is None:
        return False
    lam = df.lam_nd[:, 0]
    nrm = math.hypot(lam[2], lam[3])
    z0 = np.array([math.atan2(lam[3], lam[2]), lam[0] / nrm, math.log(df.tof / T), lam[1] / nrm, *tj])
    try:
        mp, res = sg.solve_structure(p.law, p.a_c_nd, p.r0, p.r1, goal, rate, modes, on, z0, p.rtol,
                                     tol=RESIDUAL_TOL, work_limit=limit)
    except ValueError as exc:      # an unbalanced structure
        p.attempts.append(Attempt(label, False, False, math.nan, math.nan, 0, str(exc)))
        return False
    if res is None or not res.success:
        p.attempts.append(Attempt(label, False, False, math.inf if res is None else res.residual, math.nan,
                                  0 if res is None else res.iterations,
                                  "not converged" if res is None else res.message))
        return False
    chk = sg.check_structure(mp, res.z)
    tof = mp.t1(res.z) * T
    p.attempts.append(Attempt(label, True, chk["ok"], chk.get("residual", math.nan), tof, res.iterations,
                              chk["note"]))
    if chk["ok"]:
        p.found_multi.append((tof, mp, res.z.copy(), chk, label))
    return chk["ok"]


def _multiarc_history(p: _Problem, chk: dict[str, Any]) -> TransferHistory:
    """The SI history of a verified multi-arc extremal from its check's samples."""
    sc = p.scales
    L, T = sc.length, sc.time
    V = L / T
    c = 1.0 / chk["scale"]
    Y = chk["Y"]
    delta = np.arctan2(Y[:, 7], Y[:, 6])
    ctl = p.law.controls(delta)
    return TransferHistory(
        t=chk["t"] * T, r=Y[:, 0] * L, theta=Y[:, 1], u=Y[:, 2] * V, v=Y[:, 3] * V,
        lam_r=Y[:, 4] * c * T / L, lam_theta=Y[:, 5] * c * T, lam_u=Y[:, 6] * c * T * T / L,
        lam_v=Y[:, 7] * c * T * T / L, delta=delta, alpha=ctl["alpha"], alpha_n=ctl["alpha_n"],
        gamma=ctl["gamma"], tau=chk["tau"], switching=ctl["switching"], h=Y[:, 0] * Y[:, 3] * L * V,
        hamiltonian=chk["H"] * c, arc=chk["arc"])


def _multiarc_result(p: _Problem, mp: Any, z: np.ndarray, chk: dict[str, Any], label: str,
                     common: dict[str, Any], t_start: float) -> TransferResult:
    """A TransferResult from a verified multi-arc extremal (bang and singular arcs)."""
    from .singular import SINGULAR

    sc = p.scales
    L, T = sc.length, sc.time
    c = 1.0 / chk["scale"]
    tau, arc = chk["tau"], chk["arc"]
    hist = _multiarc_history(p, chk)
    edges = [e * T for e in mp.times(z)]
    is_sing = [m == SINGULAR for m in mp.structure]
    names = tuple("singular" if s else p.law.modes[m].name for s, m in zip(is_sing, mp.structure))
    coasts = tuple((edges[i], edges[i + 1]) for i, m in enumerate(mp.structure)
                   if not is_sing[i] and p.law.modes[m].tau == 0.0)
    sing = tuple((edges[i], edges[i + 1]) for i in range(len(is_sing)) if is_sing[i])
    tau_s = tau[np.isin(arc, [i for i in range(len(is_sing)) if is_sing[i]])]
    lam0 = (z[1] * c * T / L, z[3] * c * T, math.cos(z[0]) * c * T * T / L, math.sin(z[0]) * c * T * T / L)
    tof = edges[-1]
    ex = chk["extremal"]
    # a free-angle extremal passes its structure on (a neighbour continues it in r1)
    seed = (Seed(tuple(float(v) for v in z), common["r0"], common["r1"], common["a_c"], p.law.describe(),
                 structure=tuple(mp.structure), on_mode=mp.on_mode) if mp.theta_goal is None else None)
    msg = (f"converged and verified: {tof / DAY:.2f} days, {len(sing)} singular arc(s) (throttle "
           f"{np.min(tau_s):.3g}-{np.max(tau_s):.3g}), {len(edges) - 2} switch(es), residual "
           f"{chk['residual']:.1e}, H drift {chk['h_drift']:.1e}")
    return TransferResult(True, STATUS_OK, msg, label, tof=tof, revolutions=float(ex.y1[1]) / (2 * math.pi),
                          theta_final=float(ex.y1[1]), switch_times=tuple(edges[1:-1]), coast_arcs=coasts,
                          arc_modes=names, delta0=float(z[0]), lam0=lam0, residual=chk["residual"],
                          h_drift=chk["h_drift"], structure_ok=chk["structure_ok"],
                          seconds=time.perf_counter() - t_start, history=hist, seed=seed,
                          solver="indirect", singular_arcs=sing, **common)


def _direct_checks(law: ControlLaw, fine: Any, coarse: Any) -> dict[str, Any]:
    """Checks of a direct solution: the two meshes' flight times, H from the multipliers, and
    the control law's switching function from the multipliers against the throttle (thrust on
    where it is positive, off where negative, near zero on singular arcs; margin 0.05 for
    the multipliers' O(h) error)."""
    lam = fine.lam_nd
    tau = fine.tau
    if lam is None or fine.h_nd is None:      # no usable multipliers (H(t0) <= 0 from them)
        lam = np.full((4, len(tau)), np.nan)
    delta = np.arctan2(lam[3], lam[2])
    sw = law.controls(delta)["switching"]
    on, off = tau >= 1 - SINGULAR_TAU, tau <= SINGULAR_TAU
    sing = ~(on | off)
    margin = 0.05 * np.max(np.abs(sw))
    bad = (on & (sw < -margin)) | (off & (sw > margin)) | (sing & (np.abs(sw) > margin))
    # inner nodes only: the multiplier estimates at the two ends are one-sided
    structure_ok = not bool(np.any(bad[1:-1]))
    kind = np.where(on, 1, np.where(off, 0, 2))
    runs = np.flatnonzero(np.diff(kind)) + 1
    starts = np.concatenate([[0], runs])
    ends = np.concatenate([runs, [len(kind)]])
    t = fine.t
    edges = [0.0] + [0.5 * (t[i - 1] + t[i]) for i in runs] + [fine.tof]
    arcs = [(int(kind[a]), edges[j], edges[j + 1]) for j, (a, b) in enumerate(zip(starts, ends))]
    return {"mesh_difference": abs(fine.tof - coarse.tof) / fine.tof,
            "h_drift": math.inf if fine.h_nd is None else float(np.max(np.abs(fine.h_nd[1:-1] - 1.0))),
            "structure_ok": structure_ok, "residual": float(fine.max_violation),
            "arcs": arcs, "singular": [(a, b) for k, a, b in arcs if k == 2],
            "arc_index": np.repeat(np.arange(len(starts)), ends - starts)}


def _seeds(guess: Any) -> list[Seed]:
    if guess is None:
        return []
    items = guess if isinstance(guess, (list, tuple)) else [guess]
    out = []
    for g in items:
        if g is None:
            continue
        seed = g.seed if isinstance(g, TransferResult) else g
        if seed is None and isinstance(g, TransferResult):
            continue
        if not isinstance(seed, Seed):
            raise InputError(f"guess = {g!r}: must be a TransferResult or a Seed (or a list of them)")
        out.append(seed)
    return out


R_RANGE = (0.05 * AU, 100.0 * AU)     # m: the radii the solver accepts
TOF49_MAX = 100.0 * 365.25 * DAY      # s: the longest Eq. (49) estimate it accepts


def _check_inputs(r0: Any, r1: Any, a_c: Any, theta1: Any) -> tuple[float, float, float, float | None]:
    r0 = check_range("r0", r0, *R_RANGE, unit="m")
    r1 = check_range("r1", r1, *R_RANGE, unit="m")
    if abs(r1 - r0) <= 1e-9 * r0:
        raise InputError(f"r1 = {r1!r} m: equals r0 = {r0!r} m; a transfer needs r1 != r0")
    a_c = check_range("a_c", a_c, 0.0, 1.0, lo_open=True, unit="m/s^2")
    t49 = eq49_flight_time(r0, r1, a_c, gamma_bar=1.0, alpha_bar=0.5 * math.pi)   # a lower bound
    if t49 > TOF49_MAX:
        raise InputError(f"a_c = {a_c!r} m/s^2: the transfer would take more than {t49 / (365.25 * DAY):.3g} "
                         f"years (Eq. 49 with full transverse thrust); the solver handles up to "
                         f"{TOF49_MAX / (365.25 * DAY):.0f} years (a larger a_c or closer radii)")
    if theta1 is not None:
        if isinstance(theta1, (bool, str)):
            raise InputError(f"theta1 = {theta1!r}: must be a number [rad] or None (free final angle)")
        theta1 = check_finite("theta1", theta1)
        theta1 = float(theta1) % (2.0 * math.pi)
    return float(r0), float(r1), float(a_c), theta1


def min_time_transfer(r0: float, r1: float, a_c: float, model: Any = "refined", *,
                      alpha_max: float | None = None, theta1: float | None = None,
                      moving_target: bool = False, guess: "TransferResult | Seed | None" = None,
                      effort: str = "normal", rtol: float = 1e-12, n_output: int = 1001,
                      max_work: float = DEFAULT_MAX_WORK, time_limit: float = DEFAULT_TIME_LIMIT,
                      scales: Scales = HELIO) -> TransferResult:
    """Minimum-time coplanar transfer between circular orbits of radii ``r0`` and ``r1`` [m].

    ``a_c`` [m/s^2]: characteristic acceleration; ``model``: "refined" (= "circle": the
    analytical optimal law of the refined model, Quarta & Mengali 2016 Eqs. 37-44) or
    "classical" (Eq. 3 with ``alpha_max`` [rad], default 30 deg), or a ThrustModel instance.
    ``theta1`` [rad]: None leaves the final polar angle free (the paper's case); a number fixes
    it (modulo 2 pi; the faster of the two nearest revolution counts is kept); with
    ``moving_target`` it is the target's polar angle at t0, the target moving on the final
    orbit (rendezvous). ``guess``: a neighbouring result or :class:`Seed` (or a list of them),
    optional: each is continued to this problem beside the cold starts.
    ``effort``: "quick" (stop at the first verified extremal), "normal" (4 starts, or the guesses
    and 2 starts; more starts, a_c continuation and a direct-collocation seed only if none
    converges) or "thorough" (every start and the continuation; keep the fastest). ``rtol``: integration tolerance; ``n_output``: samples of the history.
    ``max_work``: the budget of the search in work units (integration steps,
    :mod:`esail.transfer.work`; :data:`DEFAULT_MAX_WORK`), shared out among its stages: what
    the search does and returns depends on the inputs only, on any machine.
    ``time_limit`` [s]: the outer wall-clock guard (:data:`DEFAULT_TIME_LIMIT`); if it fires,
    the search stops and the result has ``status`` :data:`STATUS_TIME_LIMIT` (the only outcome
    that depends on the machine's speed).
    """
    t_start = time.perf_counter()
    r0, r1, a_c, theta1 = _check_inputs(r0, r1, a_c, theta1)
    if effort not in EFFORTS:
        raise InputError(f"effort = {effort!r}: unknown; valid values are {', '.join(EFFORTS)}")
    if alpha_max is not None:
        alpha_max = check_range("alpha_max", alpha_max, 0.0, 0.5 * math.pi, lo_open=True, hi_open=True,
                                unit="rad")
    rtol = check_range("rtol", rtol, 1e-15, 1e-6)
    n_output = int(check_range("n_output", n_output, 2, 1_000_000))
    max_work = check_range("max_work", max_work, 0.0, 1e12, lo_open=True, unit="work units (integration steps)")
    time_limit = check_range("time_limit", time_limit, 0.0, 1e6, unit="s")
    law, a_model = law_for(model, alpha_max=alpha_max, a_c=None)
    if a_model is not None and a_model != a_c:
        raise InputError(f"a_c = {a_c!r}: differs from the model's a_c = {a_model!r} m/s^2")
    p = _Problem(law, law.name, r0 / scales.length, r1 / scales.length,
                 thrust_scale_nd(a_c, law.exponent, scales), scales, rtol)
    seeds = _seeds(guess)
    with work.metering(max_work, time_limit) as meter:
        try:
            rate = _search(p, seeds, effort, theta1, moving_target, max_work)
        except work.SearchTimeout as exc:
            return _timeout_result(p, r0, r1, a_c, theta1, moving_target, t_start, exc)
        res = _result(p, r0, r1, a_c, theta1, moving_target, rate, n_output, t_start)
    return dataclasses.replace(res, work=meter.spent)


def _search(p: _Problem, seeds: list[Seed], effort: str, theta1: float | None, moving_target: bool,
            limit: float) -> float:
    """The search (see the module docstring), filling ``p``; returns the target rate."""
    for seed in seeds:
        _from_seed(p, seed)
    if not (p.found or p.found_multi) or effort == "thorough":
        _cold_start(p, effort, limit)
    elif effort == "normal":   # competing extremals: two cheap cold starts beside the neighbour
        _cold_start(p, "neighbour", limit)
    rate = 0.0
    if theta1 is not None and not p.found and p.found_multi:
        # the free-angle optimum has singular arcs: direct collocation continued in the goal
        # from it, then the multi-arc shooting on the structure it shows
        t_min = min(f[0] for f in p.found_multi)
        free = next(f for f in p.found_multi if f[0] == t_min)
        p.found_multi.clear()
        _fixed_angle(p, None, theta1, moving_target, limit, free_history=_multiarc_history(p, free[3]))
        rate = p.r1 ** -1.5 if moving_target else 0.0
    if theta1 is not None and p.found:
        t_min = min(f[0] for f in p.found)
        z_free = next(f for f in p.found if f[0] <= t_min * (1 + 1e-7))[1]
        p.found.clear()
        _fixed_angle(p, z_free, theta1, moving_target, limit)
        rate = p.r1 ** -1.5 if moving_target else 0.0
    return rate


def _iters(max_iter: int, limit: float) -> int:
    """IPOPT's iteration limit: ``max_iter``, or fewer where the work left before ``limit`` is less."""
    left = min(limit, work.limit()) - work.spent()
    return int(max(1, min(max_iter, left / DIRECT_ITER_WORK))) if math.isfinite(left) else max_iter


def _charge_direct(d: Any) -> None:
    """Charge a direct collocation's IPOPT iterations to the search (and fire the guard if IPOPT
    stopped on it)."""
    work.charge(max(int(d.iterations), 0) * DIRECT_ITER_WORK)


def _timeout_result(p: _Problem, r0: float, r1: float, a_c: float, theta1: float | None, moving: bool,
                    t_start: float, exc: work.SearchTimeout) -> TransferResult:
    """The result of a search cut short by the outer wall-clock guard."""
    nan = math.nan
    n_ver = len(p.found) + len(p.found_multi) + len(p.found_direct)
    msg = (f"time limit: {exc}, before the search's work budget was spent (a machine slower than the "
           f"budget assumes, or a larger budget than the guard allows: raise time_limit); "
           f"{n_ver} verified candidate(s) so far, {len(p.attempts)} attempt(s); best residual {p.best_residual:.3g}")
    return TransferResult(False, STATUS_TIME_LIMIT, msg, "none", r0=r0, r1=r1, a_c=a_c, law=p.law.describe(),
                          model=p.model, theta1=theta1, moving_target=moving, tof=nan, revolutions=nan,
                          theta_final=nan, switch_times=(), coast_arcs=(), arc_modes=(), delta0=nan,
                          lam0=(nan,) * 4, residual=p.best_residual, h_drift=nan, structure_ok=False,
                          attempts=tuple(p.attempts), seconds=time.perf_counter() - t_start, work=exc.spent)


def _result(p: _Problem, r0: float, r1: float, a_c: float, theta1: float | None, moving: bool,
            rate: float, n_output: int, t_start: float) -> TransferResult:
    attempts = tuple(p.attempts)
    common = dict(r0=r0, r1=r1, a_c=a_c, law=p.law.describe(), model=p.model, theta1=theta1,
                  moving_target=moving, attempts=attempts)
    t_ind = min((f[0] for f in p.found), default=math.inf)
    t_multi = min((f[0] for f in p.found_multi), default=math.inf)
    t_dir = min((f[0] for f in p.found_direct), default=math.inf)
    if t_multi < math.inf and t_multi < t_ind * (1 - 1e-9) and t_multi <= t_dir * (1 + 1e-3):
        # an extremal with singular arcs (preferred to a direct solution within its accuracy)
        return _multiarc_result(p, *next(f for f in p.found_multi if f[0] == t_multi)[1:], common, t_start)
    if t_dir < math.inf and t_dir < t_ind * (1 - 1e-9):
        tof, fine, coarse, label = next(f for f in p.found_direct if f[0] == t_dir)
        return _direct_result(p, fine, coarse, label, common, t_start)
    if not p.found:
        conv = [a for a in attempts if a.converged]
        status = STATUS_NOT_VERIFIED if conv else STATUS_NOT_CONVERGED
        what = (f"{len(conv)} extremal(s) converged but failed verification ({conv[0].note})" if conv
                else "no start converged")
        if theta1 is not None and any(a.verified for a in attempts):
            fixed = [a for a in attempts if "final angle" in a.start]
            what = ("the free-angle problem converged, but not the fixed final angle: "
                    + "; ".join(f"{a.start}: {a.note}" for a in fixed[-3:]))
        kinds = [k for k, key in (("starts", "start "), ("time reversal", "time-reversed"),
                                  ("continuation in a_c", "continuation in a_c"),
                                  ("continuation in r1", "continuation in r1 from r1"),
                                  ("chain of final orbits", "chain of"),
                                  ("singular-arc continuation", "singular-arc continuation"),
                                  ("direct collocation", "direct collocation"), ("fixed final angle", "final angle"))
                 if any(key in a.start for a in attempts)]
        msg = (f"{what}; tried {len(attempts)} attempt(s) ({', '.join(kinds) or 'none'}); best residual "
               f"{p.best_residual:.3g}")
        nan = math.nan
        return TransferResult(False, status, msg, "none", tof=nan, revolutions=nan, theta_final=nan,
                              switch_times=(), coast_arcs=(), arc_modes=(), delta0=nan, lam0=(nan,) * 4,
                              residual=p.best_residual, h_drift=nan, structure_ok=False,
                              seconds=time.perf_counter() - t_start, **common)
    t_min = min(f[0] for f in p.found)       # the fastest; among equal times the first found
    tof, z, start, chk, sp = next(f for f in p.found if f[0] <= t_min * (1 + 1e-7))
    sc = p.scales
    fixed = sp.fixed
    goal = sp.theta_goal
    ex = chk.extremal
    hist = _history(sp, z, ex, 1.0 / chk.scale, n_output, sc)   # physical costates: lam / (H - lam_theta n_T)
    switch = tuple(float(t) * sc.time for t in ex.switch_t)
    edges = [0.0, *ex.switch_t, sp.t1(z)]
    names = [p.law.modes[m].name for m in ex.modes]
    coasts = tuple((edges[i] * sc.time, edges[i + 1] * sc.time) for i, m in enumerate(ex.modes)
                   if p.law.modes[m].tau == 0.0)
    c = 1.0 / chk.scale
    lam0 = (z[1] * c * sc.time / sc.length, (z[3] if fixed else 0.0) * c * sc.time,
            math.cos(z[0]) * c * sc.time ** 2 / sc.length, math.sin(z[0]) * c * sc.time ** 2 / sc.length)
    n_other = len({round(f[0] / DAY, 3) for f in p.found}) - 1
    method = start + (f"; fastest of {len(p.found)} verified extremals "
                      f"({n_other} other distinct flight time{'s' if n_other != 1 else ''})"
                      if len(p.found) > 1 else "")
    msg = (f"converged and verified: {tof / DAY:.2f} days, {len(switch)} switch(es), residual "
           f"{chk.residual:.1e}, H drift {chk.h_drift:.1e}")
    seed = Seed(tuple(float(x) for x in z), r0, r1, a_c, p.law.describe(), goal)
    return TransferResult(True, STATUS_OK, msg, method, tof=tof, revolutions=float(ex.y1[1]) / (2 * math.pi),
                          theta_final=float(ex.y1[1]), switch_times=switch, coast_arcs=coasts,
                          arc_modes=tuple(names), delta0=float(z[0]), lam0=lam0, residual=chk.residual,
                          h_drift=chk.h_drift, structure_ok=chk.structure_ok,
                          seconds=time.perf_counter() - t_start, history=hist, seed=seed, **common)


def _direct_result(p: _Problem, fine: Any, coarse: Any, label: str, common: dict[str, Any],
                   t_start: float) -> TransferResult:
    """A TransferResult from a direct solution (fixed final angle with singular arcs): the
    history at the fine mesh's nodes, costates from its multipliers (H = 1 at t0)."""
    sc = p.scales
    L, T = sc.length, sc.time
    dc = _direct_checks(p.law, fine, coarse)
    lam = fine.lam_nd
    delta = np.arctan2(lam[3], lam[2])
    ctl = p.law.controls(fine.nu if isinstance(p.law, CircleLaw) else delta)   # refined: nu* = delta
    sw = p.law.controls(delta)["switching"]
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
    return TransferResult(True, STATUS_DIRECT, msg, label, tof=fine.tof,
                          revolutions=float(fine.theta[-1]) / (2 * math.pi), theta_final=float(fine.theta[-1]),
                          switch_times=tuple(a[2] for a in arcs[:-1]),
                          coast_arcs=tuple((a, b) for k, a, b in arcs if k == 0),
                          arc_modes=tuple(names[k] for k, _, _ in arcs), delta0=float(delta[0]), lam0=lam0,
                          residual=dc["residual"], h_drift=dc["h_drift"], structure_ok=dc["structure_ok"],
                          seconds=time.perf_counter() - t_start, history=hist, seed=None, solver="direct",
                          singular_arcs=sing, mesh_difference=dc["mesh_difference"], **common)


def _history(sp: ShootingProblem, z: np.ndarray, ex: Extremal, scale: float, n: int,
             sc: Scales) -> TransferHistory:
    t1 = sp.t1(z)
    edges = [0.0, *ex.switch_t, t1]
    ts, arcs = [], []
    base = np.linspace(0.0, t1, n)
    for i in range(len(edges) - 1):
        a, b = edges[i], edges[i + 1]
        inner = base[(base > a) & (base < b)]
        seg = np.concatenate([[a], inner, [b]])
        ts.append(seg)
        arcs.append(np.full(len(seg), i))
    t = np.concatenate(ts)
    arc = np.concatenate(arcs)
    Y = np.empty((len(t), N_STATE))
    for i in range(len(edges) - 1):
        sel = arc == i
        _, _, dense = ex.arcs[i]
        Y[sel] = dense(np.clip(t[sel], dense.t_min, dense.t_max))[:, :N_STATE]
    modes = np.array([ex.modes[i] for i in arc])
    H = _h_values(sp, Y, modes) * scale
    delta = np.arctan2(Y[:, 7], Y[:, 6])
    ctl = sp.law.controls(delta)
    tau = np.array([sp.law.modes[m].tau for m in modes])
    L, T = sc.length, sc.time
    V = L / T
    return TransferHistory(
        t=t * T, r=Y[:, 0] * L, theta=Y[:, 1], u=Y[:, 2] * V, v=Y[:, 3] * V,
        lam_r=Y[:, 4] * scale * T / L, lam_theta=Y[:, 5] * scale * T,
        lam_u=Y[:, 6] * scale * T * T / L, lam_v=Y[:, 7] * scale * T * T / L,
        delta=delta, alpha=ctl["alpha"],
        alpha_n=ctl["alpha_n"], gamma=ctl["gamma"], tau=tau, switching=ctl["switching"],
        h=Y[:, 0] * Y[:, 3] * L * V, hamiltonian=H, arc=arc)


def verify(result: TransferResult) -> dict[str, Any]:
    """The checks a returned solution passed (they are run before a result is returned). An
    extremal (``solver="indirect"``): boundary residual <= 1e-8, H constant to 1e-8 along it,
    every sample's control-law mode equal to its arc's (away from the switches; on singular arcs
    phi ~ 0 and 0 <= tau <= 1), H(t0) > 0 and r > 0.05 au throughout. A direct solution (status
    3): the two meshes' flight times within 1e-3 and H from the multipliers within 0.05."""
    if result.solver == "direct":
        return {"residual": result.residual, "residual_ok": bool(result.residual <= 1e-8),
                "h_drift": result.h_drift, "h_ok": result.h_drift <= DIRECT_H_ACCEPT,
                "mesh_difference": result.mesh_difference, "mesh_ok": result.mesh_difference <= MESH_ACCEPT,
                "structure_ok": result.structure_ok, "success": result.success}
    return {"residual": result.residual, "residual_ok": result.residual <= RESIDUAL_ACCEPT,
            "h_drift": result.h_drift, "h_ok": result.h_drift <= H_DRIFT_ACCEPT,
            "structure_ok": result.structure_ok, "success": result.success}
