"""The smoothed spiral seed: a start near the answer for the long spirals.

On a long inward spiral the classical law (Quarta & Mengali 2016, Eq. 3) keeps its thrust
clipped at the cone edge, alpha = -alpha_max, so its extremal is bang-off: the thrust is on in
one fixed direction and off where the primer passes |delta| = 90 deg + alpha_max, at most once
a revolution. The boundary conditions are met only through the times of those switches, and
many are nearly tangential (a coast arc of zero length about to be born or to die), so the
shooting function has square-root kinks around the answer: the sharp shooting converges only
from within a fraction of a degree of delta0 (measured: +-0.5 deg on the 11-revolution spiral
at 0.2 mm/s^2), and no spiral start of :data:`esail.transfer.starts.STARTS` is that close.

The seed smooths the switch. On the thrust-on mode at delta = -+90 deg the maximised H' is
a_c (r_E/r) max(0, S), S = lam . k0 + k1 |lam| (:class:`~esail.transfer.hamiltonian.Mode`);
it is replaced by

    a_c (r_E/r) (S + sqrt(S^2 + eps^2)) / 2        (throttle (1 + S / sqrt(S^2 + eps^2)) / 2)

whose canonical equations are smooth (the smoothing homotopy of bang-bang problems, as in
Bertrand & Epenoy 2002), written once in :func:`smoothed_hamiltonian` and differentiated like
the sharp one. The costates start from |(lam_u, lam_v)(t0)| = 1 as in the sharp shooting; the
smoothing breaks the homogeneity that lets the sharp problem rescale them afterwards, so the
condition H(t1) = 1 is left out: at each eps this is the smoothed problem at one costate
scale, and as eps -> 0 its unknowns (delta0, lam_r0, ln t1) tend to the sharp extremal's.

The path (:func:`smoothed_path`): the smoothed shooting from a few starts (FIRST_STARTS) at
a_c itself, or where none converges, at the a_c' whose Eq. (49) time is an anchor of
T49_FIRST; a continuation in ln a_c from a_c' to a_c; a continuation in ln eps down to
EPS_END; then the sharp shooting (:func:`smoothed_start`, a stage of the cold start). The
stage runs on spirals of REVS_MIN revolutions or more, and on the shorter inward transfers of
the laws of SHORT_LAWS with the first solve at a_c only. The classical law's have the same
clipped, one-direction thrust and the same kinks. The refined law's end on coast arcs being
born: a switching function that just dips below zero in the last revolutions (Earth to 0.3 au
at 1 mm/s^2: to -0.007 |lam|), where the sharp shooting converges only from within 1-2 deg of
delta0. A start at a_c either converges at once or fails cheaply.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass, field
from typing import Any, ClassVar, Sequence

import numpy as np

from ..core.propagate import OdeSystem, Propagator
from ..core.propagate.dual import Dual, DualOps, gradient, new_tag
from . import work
from .hamiltonian import N_STATE, STATE_NAMES, ControlLaw
from .kernels import MAX_STEPS_PER_ARC
from .continuation import Path, Step, follow
from .shooting import lm_solve
from .work import WorkMeter

__all__ = ["smoothed_hamiltonian", "SmoothedProblem", "smoothed_path", "SmoothedPath", "smoothed_start",
           "spiral_revolutions"]

PAR_NAMES = ("a_c", "k0_r", "k0_theta", "k1", "eps")
#: the smoothing's path: from the first solve's eps down to EPS_END, first step of ln eps EPS_STEP
EPS_END, EPS_STEP = 1e-4, math.log(3.0)
#: the first solve's starts per law: (|delta0| [rad], |lam_r0| [n0], t1 over Eq. 49, eps). The
#: classical's first two are near the extremals measured on its inward spirals to 0.3 au (0.2 to
#: 1 mm/s^2: delta0 -101 to -105 deg, lam_r0 -0.835 to -0.846); the tangential spiral is the
#: refined law's first (its own spiral start, Quarta & Mengali 2016 Sec. 5) and the classical's last.
#: The refined law's third has the flight time of its shorter inward spirals, 2-16 % above
#: Eq. (49) (1 au to 0.3-0.5 au at 0.5-1 mm/s^2): at 0.3 au, 1 mm/s^2 no start at 1.0 x Eq. (49)
#: converges, while at 1.05-1.1 the smoothed problem converges from delta0 = 94-100 deg (measured)
FIRST_STARTS = {
    "classical": ((math.radians(104.0), 0.835, 1.05, 0.01), (math.radians(101.0), 0.84, 1.05, 0.01),
                  (math.radians(104.0), 0.835, 1.05, 0.03), (0.5 * math.pi, 1.0, 1.0, 0.03)),
    "refined": ((0.5 * math.pi, 1.0, 1.0, 0.03), (math.radians(97.0), 0.87, 1.0, 0.01),
                (math.radians(97.0), 0.87, 1.07, 0.03)),
}
#: the first solve at a_c itself, else at the a_c whose Eq. (49) time is one of these (canonical;
#: 40 is about 6 years), from where the continuation in a_c goes to a_c
T49_FIRST = (40.0, 18.0)
#: the first step of ln a_c of the continuation in a_c
A_STEP = math.log(1.5)
#: where the first solve at a_c only fails, it is made at the farther final orbit
#: r0 (r1/r0)^R1_BEYOND and followed back in ln r1 (first step R1_STEP): measured on the
#: classical law at 1 mm/s^2, 1 au to 0.3481 au (a fold of the sharp family lies next to it)
#: fails at r1 and converges from 0.297 au in 5 steps (3.7e4 work units in all)
R1_BEYOND, R1_STEP = 1.15, 0.05
#: the seed runs on the long spirals: REVS_MIN revolutions or more (spiral_revolutions)
REVS_MIN = 5.0
#: and on the shorter inward transfers of these laws from the revolutions given, with its first
#: solve at a_c only (no anchors, no continuation in a_c) and at most SHORT_MAX_WORK. On the
#: classical law's inward transfers of the 48-point grid it reaches the extremal of the later
#: stages (continuation in r1, time reversal, chain of final orbits) with 8e3-3e4 work units,
#: and where its first solve fails that costs 2e3-4e4 (docs/design.md). On the refined law's
#: (1 au to 0.3-0.5 au at 0.5-1 mm/s^2) it reaches the extremal of the later stages with
#: 6.9e4-1.3e5 units instead of 1.2e5-4.5e6 (at 0.3 au, 1 mm/s^2 the chain of 24 final orbits);
#: under one revolution the refined law's later stages take 1e4-1.5e4 units and the seed only
#: added to them
SHORT_LAWS = {"classical": 0.0, "refined": 1.0}
SHORT_MAX_WORK = 2.0e5
#: the seed's work at most (work units, integration steps), within its share of the search
SEED_MAX_WORK = 3.0e6
#: the smoothed shooting's tolerance on |F|_inf (first solve)
SMOOTH_TOL = 1e-9
#: a continuation step: Gauss-Newton-like LM to |F|_inf <= WALK_TOL in WALK_ITER iterations at
#: most, given up after WALK_STALL iterations without a threefold gain (then the step is halved;
#: measured on eight spirals of 5 to 22 revolutions: 18 % less work than 20 iterations to 1e-9)
WALK_TOL, WALK_ITER, WALK_STALL = 1e-8, 10, 4


def smoothed_hamiltonian(y: Sequence[Any], p: Sequence[Any], ops: Any) -> Any:
    """H* of one thrust-on mode with its switch to the coast smoothed.

    H = lam_r u + lam_theta v/r + lam_u (v^2/r - 1/r^2) - lam_v u v/r
    + a_c/r (S + sqrt(S^2 + eps^2))/2, with S = lam . k0 + k1 |lam| the mode's maximised H'
    over a_c/r (Quarta & Mengali 2016, Eqs. 17-18 and 36-40, with max(0, S) smoothed).

    Parameters
    ----------
    y : sequence
        :data:`~esail.transfer.hamiltonian.STATE_NAMES`, canonical.
    p : sequence
        (a_c r_E, k0_r, k0_theta, k1, eps), canonical.
    ops : object
        The operations of the propagation layer (or its differentiating wrapper).

    Returns
    -------
    Any
        H, of the type of ``y``.
    """
    r, _theta, u, v, lam_r, lam_theta, lam_u, lam_v = y
    a_c, k0_r, k0_theta, k1, eps = p[0], p[1], p[2], p[3], p[4]
    inv_r = 1.0 / r
    s = lam_u * k0_r + lam_v * k0_theta + k1 * ops.sqrt(lam_u * lam_u + lam_v * lam_v)
    h_ballistic = (lam_r * u + lam_theta * v * inv_r + lam_u * (v * v * inv_r - inv_r * inv_r)
                   - lam_v * u * v * inv_r)
    return h_ballistic + 0.5 * a_c * inv_r * (s + ops.sqrt(s * s + eps * eps))


def _canonical(y: Sequence[Any], p: Sequence[Any], ops: Any) -> list[Any]:
    g = gradient(lambda yy, o: smoothed_hamiltonian(yy, p, o), list(y), ops)
    n = N_STATE // 2
    return [g[n + i] for i in range(n)] + [-g[i] if not (type(g[i]) is float and g[i] == 0.0) else 0.0
                                           for i in range(n)]


def _variational(y: Sequence[Any], p: Sequence[Any], ops: Any, k: int) -> list[Any]:
    tag = new_tag()
    base = [Dual(y[i], [y[N_STATE * (j + 1) + i] for j in range(k)], tag) for i in range(N_STATE)]
    vals, tans = [], [[] for _ in range(k)]
    for fi in _canonical(base, p, DualOps(ops)):
        dual = isinstance(fi, Dual) and fi.tag == tag
        vals.append(fi.v if dual else fi)
        for j in range(k):
            tans[j].append(fi.d[j] if dual else 0.0)
    return vals + [x for col in tans for x in col]


def _system(k: int) -> OdeSystem:
    names = list(STATE_NAMES) + [f"w{j}_{s}" for j in range(k) for s in STATE_NAMES]
    if k == 0:
        def rhs(t, y, p, ops):
            return _canonical(y, p, ops)
    else:
        def rhs(t, y, p, ops):
            return _variational(y, p, ops, k)
    return OdeSystem(f"esail_mintime_smoothed_k{k}", tuple(names), PAR_NAMES, rhs)


_LOCAL = threading.local()


def _propagator(k: int, rtol: float) -> Propagator:
    cache = getattr(_LOCAL, "cache", None)
    if cache is None:
        cache = _LOCAL.cache = {}
    prop = cache.get((k, rtol))
    if prop is None:
        prop = cache[(k, rtol)] = Propagator(_system(k), rtol=rtol, max_steps=MAX_STEPS_PER_ARC)
    return prop


@dataclass
class _Shot:
    """What :meth:`SmoothedProblem.evaluate` returns beside F and J (``lm_solve`` ignores it)."""

    success: bool
    y1: np.ndarray | None


@dataclass
class SmoothedProblem:
    """The smoothed TPBVP, circular r0 -> circular r1, free final angle (canonical units).

    Unknowns z = (delta0 [rad], lam_r0, ln t1) with |(lam_u, lam_v)(t0)| = 1 and lam_theta = 0;
    residuals F = ((r1 - r1*)/r1*, u1/v1*, (v1 - v1*)/v1*), as the sharp
    :class:`~esail.transfer.shooting.ShootingProblem`. Solved by
    :func:`~esail.transfer.shooting.lm_solve` (``evaluate``, ``clip``, ``n_unknown``, ``meter``).

    Parameters
    ----------
    a_c_nd : float
        a_c r_E, canonical [-].
    r0, r1 : float
        Initial and final radii, canonical [-].
    law : ControlLaw
        The control law; its thrust-on mode at delta = +-90 deg is smoothed.
    eps : float
        The smoothing of the switch [-] (in units of |lam|).
    rtol : float
        Integration tolerance [-].
    meter : WorkMeter or None
        The search's work meter, charged with every integration.
    """

    law: ControlLaw
    a_c_nd: float
    r0: float
    r1: float
    eps: float
    rtol: float = 1e-12
    meter: WorkMeter | None = field(default=None, repr=False)
    n_unknown: ClassVar[int] = 3     # the unknowns (delta0, lam_r0, ln t1)

    def __post_init__(self) -> None:
        sgn = 1.0 if self.r1 > self.r0 else -1.0
        m = self.law.modes[self.law.mode_index(sgn * 0.5 * math.pi)]
        self.pars = np.array([self.a_c_nd, m.k0_r, m.k0_theta, m.k1, self.eps])
        self.v0 = 1.0 / math.sqrt(self.r0)
        self.v1 = 1.0 / math.sqrt(self.r1)
        self.nfev = 0

    def clip(self, z: np.ndarray) -> np.ndarray:
        """The unknowns with delta0 wrapped to (-pi, pi] [rad]."""
        z = np.array(z, dtype=float)
        z[0] = math.remainder(z[0], 2.0 * math.pi)
        return z

    def evaluate(self, z: np.ndarray, jacobian: bool = True) -> tuple[np.ndarray | None, np.ndarray | None, _Shot]:
        """(F, J, shot) at z; F is None when the integration failed.

        Parameters
        ----------
        z : numpy.ndarray
            The unknowns.
        jacobian : bool
            Whether J is computed (from the variational equations).

        Returns
        -------
        tuple
            F (3,), J (3, 3) and the shot.
        """
        self.nfev += 1
        d0, lam_r0, t1 = z[0], z[1], math.exp(z[2])
        y0 = np.array([self.r0, 0.0, 0.0, self.v0, lam_r0, 0.0, math.cos(d0), math.sin(d0)])
        k = 2 if jacobian else 0
        if k:
            w0 = np.zeros((k, N_STATE))
            w0[0, 6], w0[0, 7] = -math.sin(d0), math.cos(d0)
            w0[1, 4] = 1.0
            y0 = np.concatenate([y0, w0.ravel()])
        res = _propagator(k, self.rtol).propagate(y0, 0.0, t1, self.pars)
        work.charge(self.meter, res.n_steps * (1 + k))
        y = res.y_final
        if not res.success or not np.all(np.isfinite(y)):
            return None, None, _Shot(False, None)
        F = np.array([(y[0] - self.r1) / self.r1, y[2] / self.v1, (y[3] - self.v1) / self.v1])
        if not jacobian:
            return F, None, _Shot(True, y[:N_STATE])
        w = y[N_STATE:].reshape(k, N_STATE).T
        f1 = np.array(_canonical(list(y[:N_STATE]), list(self.pars), _np_ops()), dtype=float)
        rows, scale = [0, 2, 3], np.array([1.0 / self.r1, 1.0 / self.v1, 1.0 / self.v1])
        J = np.column_stack([w[rows, 0] * scale, w[rows, 1] * scale, f1[rows] * scale * t1])
        return F, J, _Shot(True, y[:N_STATE])


def _np_ops() -> Any:
    from ..core.propagate import NUMPY_OPS

    return NUMPY_OPS


@dataclass
class SmoothedPath:
    """The outcome of :func:`smoothed_path`.

    Parameters
    ----------
    success : bool
        Whether the path reached its smallest eps at the problem's a_c.
    z : numpy.ndarray
        The unknowns at the end of the path (the start of the sharp shooting).
    solves : int
        Smoothed solves done.
    message : str
        What happened.
    """

    success: bool
    z: np.ndarray
    solves: int
    message: str


@dataclass
class _Walk:
    """The state of one continuation of the smoothed problem: the last two solutions."""

    z: np.ndarray
    x: float
    prev: tuple[float, np.ndarray] | None = None
    solves: int = 0


def _walk(w: _Walk, x_end: float, step: float, problem_at: Any, t_scale: Any, meter: WorkMeter | None,
          work_limit: float) -> bool:
    """Follow the smoothed solution from w.x to x_end (secant predictor, halved steps)."""
    path = Path(w.x, x_end, step, max_step=abs(step) * 2.0, min_step=abs(step) / 16.0)
    w.prev = None

    def try_step(x_new: float) -> Step:
        if w.prev is None:
            zp = w.z.copy()
            zp[2] += t_scale(x_new) - t_scale(w.x)
        else:
            zp = w.z + (x_new - w.x) / (w.x - w.prev[0]) * (w.z - w.prev[1])
        res = lm_solve(problem_at(x_new), zp, tol=WALK_TOL, max_iter=WALK_ITER, stall=WALK_STALL, damping="weak",
                       work_limit=work_limit)
        w.solves += 1
        if not res.success:
            return Step.REJECT
        w.prev, w.z, w.x = (w.x, w.z), res.z, x_new
        return Step.ACCEPT

    why = follow(path, try_step, lambda: "budget" if work.spent(meter) > work_limit else None)
    return why == "reached"


def _first_solve(law: ControlLaw, a_c_nd: float, r0: float, r1: float, rtol: float, meter: WorkMeter | None,
                 work_limit: float, anchors: bool = True) -> tuple[Any, float, float, int]:
    """The first smoothed solve: (result, a_c there, eps there, solves), result None if none converged;
    at a_c only unless ``anchors`` (then also at the a_c of each T49_FIRST time)."""
    sgn = 1.0 if r1 > r0 else -1.0
    dv = abs(math.sqrt(r1) - math.sqrt(r0)) / law.transverse_max     # Eq. (49) times a_c
    n = 0
    tried = []
    for a0 in [a_c_nd] + ([dv / t for t in T49_FIRST] if anchors else []):
        if any(abs(a0 / a - 1.0) < 0.1 for a in tried):
            continue
        tried.append(a0)
        for d0, lam_r0, tf, eps in FIRST_STARTS.get(law.name, FIRST_STARTS["refined"]):
            if work.spent(meter) > work_limit:
                return None, a0, eps, n
            tau0 = 0.5 * (1.0 + 1.0 / math.sqrt(1.0 + eps ** 2))
            z0 = np.array([sgn * d0, sgn * lam_r0 * r0 ** -1.5, math.log(tf * dv / a0 / tau0)])
            res = lm_solve(SmoothedProblem(law, a0, r0, r1, eps, rtol, meter), z0, tol=SMOOTH_TOL,
                           max_iter=40, work_limit=work_limit)
            n += 1
            if res.success:
                return res, a0, eps, n
    return None, math.nan, math.nan, n


def _beyond(law: ControlLaw, a_c_nd: float, r0: float, r1: float, rtol: float, meter: WorkMeter | None,
            work_limit: float, n: int) -> tuple[Any, float, int, str]:
    """The first solve at the farther final orbit r0 (r1/r0)^R1_BEYOND, walked back in ln r1 to r1:
    (a result with the unknowns at r1 or None, its eps, the solves so far, why it failed or "")."""
    r_far = r0 * (r1 / r0) ** R1_BEYOND
    res, _, eps0, m = _first_solve(law, a_c_nd, r0, r_far, rtol, meter, work_limit, False)
    if res is None:
        return None, math.nan, n + m, "no start of the smoothed problem converged"
    w = _Walk(res.z, math.log(r_far), solves=n + m)
    acc = law.transverse_max * a_c_nd       # the rate of h = sqrt(r) in Eq. (49)

    def ln_t49(x: float) -> float:         # ln of the Eq. (49) time to r1 = exp(x)
        return math.log(abs(math.sqrt(math.exp(x)) - math.sqrt(r0)) / acc)

    ok = _walk(w, math.log(r1), math.copysign(R1_STEP, r1 - r_far), lambda x: SmoothedProblem(
        law, a_c_nd, r0, math.exp(x), eps0, rtol, meter), ln_t49, meter, work_limit)
    res.z = w.z
    return res, eps0, w.solves, "" if ok else f"the continuation in r1 stalled at r1 = {math.exp(w.x):.4g}"


def smoothed_path(law: ControlLaw, a_c_nd: float, r0: float, r1: float, *, rtol: float = 1e-12,
                  meter: WorkMeter | None = None, work_limit: float = math.inf, anchors: bool = True) -> SmoothedPath:
    """From a spiral start along the smoothing homotopy to the start of the sharp shooting.

    The smoothed problem is first solved from the starts of FIRST_STARTS, at a_c itself, or
    where none converges there, at the a_c' whose Eq. (49) time is one of T49_FIRST; it is then
    followed in ln a_c to a_c and in ln eps to EPS_END.

    Parameters
    ----------
    a_c_nd : float
        a_c r_E, canonical [-].
    r0, r1 : float
        Initial and final radii, canonical [-].
    law : ControlLaw
        The control law.
    rtol : float
        Integration tolerance [-].
    meter : WorkMeter or None
        The work meter.
    work_limit : float
        Stop once the meter has spent this much.
    anchors : bool
        Whether the first solve may also be made at the a_c of the T49_FIRST times (and then
        continued in a_c); False: at a_c only.

    Returns
    -------
    SmoothedPath
        Where the path ended.
    """
    res, a0, eps0, n = _first_solve(law, a_c_nd, r0, r1, rtol, meter, work_limit, anchors)
    if res is None and not anchors:
        a0 = a_c_nd
        res, eps0, n, why = _beyond(law, a_c_nd, r0, r1, rtol, meter, work_limit, n)
        if why:
            return SmoothedPath(False, np.full(3, math.nan) if res is None else res.z, n, why)
    if res is None:
        return SmoothedPath(False, np.full(3, math.nan), n, "no start of the smoothed problem converged")
    w = _Walk(res.z, math.log(a0), solves=n)
    if a0 != a_c_nd and not _walk(w, math.log(a_c_nd), math.copysign(A_STEP, a_c_nd - a0), lambda x: SmoothedProblem(
            law, math.exp(x), r0, r1, eps0, rtol, meter), lambda x: -x, meter, work_limit):
        return SmoothedPath(False, w.z, w.solves, f"the continuation in a_c stalled at a_c r_E = {math.exp(w.x):.4g}")
    w.x = math.log(eps0)
    if not _walk(w, math.log(EPS_END), -EPS_STEP, lambda x: SmoothedProblem(
            law, a_c_nd, r0, r1, math.exp(x), rtol, meter), lambda x: 0.0, meter, work_limit):
        return SmoothedPath(False, w.z, w.solves, f"the continuation in eps stalled at eps = {math.exp(w.x):.3g}")
    return SmoothedPath(True, w.z, w.solves, "reached")


def spiral_revolutions(r0: float, r1: float, a_c_nd: float, transverse: float) -> float:
    """The revolutions of the Eq. (49) spiral: d theta = n dt with h = sqrt(r) changing at the rate
    a_c r_E ``transverse`` (Quarta & Mengali 2016, Eq. 49) gives |1/r1 - 1/r0| / (4 pi a_c r_E transverse).

    Parameters
    ----------
    r0, r1 : float
        Initial and final radii, canonical [-].
    a_c_nd : float
        a_c r_E, canonical [-].
    transverse : float
        The largest transverse thrust over a_c (r_E/r) [-].

    Returns
    -------
    float
        The revolutions [-].
    """
    return abs(1.0 / r1 - 1.0 / r0) / (4.0 * math.pi * a_c_nd * transverse)


def smoothed_start(s: Any, limit: float) -> bool:
    """The cold start's stage: the smoothed path, then the sharp shooting from its end.

    Parameters
    ----------
    s : Search
        The search (its law, radii, a_c, settings and meter).
    limit : float
        Work limit of the search; the stage spends at most a share of what is left
        (``settings.stage_shares[0]``) and at most SEED_MAX_WORK.

    Returns
    -------
    bool
        Whether a verified extremal was found (False at once for a spiral of fewer than
        REVS_MIN revolutions by :func:`spiral_revolutions` unless it is an inward transfer of a
        law of SHORT_LAWS with at least its revolutions, or a law without FIRST_STARTS).
    """
    from .search import consider, lm_both

    label = "smoothed spiral seed"
    if s.law.name not in FIRST_STARTS or s.law.exponent != 1.0:   # H' ~ 1/r only
        return False
    revs = spiral_revolutions(s.r0, s.r1, s.a_c_nd, s.law.transverse_max)
    short = revs < REVS_MIN
    if short and not (s.r1 < s.r0 and revs >= SHORT_LAWS.get(s.law.name, math.inf)):
        return False
    d_seed = min(s.share(limit, s.settings.stage_shares[0]), s.spent + (SHORT_MAX_WORK if short else SEED_MAX_WORK))
    p = smoothed_path(s.law, s.a_c_nd, s.r0, s.r1, rtol=s.rtol, meter=s.meter, work_limit=d_seed,
                      anchors=not short)
    if not np.all(np.isfinite(p.z)):
        s.failed(label, p.message, p.solves)
        return False
    sp = s.shooting()
    res = lm_both(s, sp, p.z, 40, d_seed)
    how = f"{p.solves} smoothed solves" + ("" if p.success else f", {p.message}")
    return consider(s, sp, res, f"{label} ({how})")
