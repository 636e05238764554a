"""An independent check of the indirect solutions: direct collocation with CasADi and IPOPT.

The minimum-time problem is transcribed without costates or switching functions: states
(r, theta, u, v) at the nodes and midpoints of N equal segments of normalised time s in [0, 1]
(t = s t1), controls (tau, nu) for the refined model (thrust a_c (r_E/r) tau (d + R cos nu,
R sin nu), Quarta & Mengali 2016 Eq. 31, tau in [0, 1], nu free) or (tau, alpha) for the
classical model (|alpha| <= alpha_max, Eq. 3), separated Hermite-Simpson collocation (Betts
2010, Sec. 4.6), and IPOPT minimising t1. The throttle tau is relaxed to [0, 1]: H is linear
in tau, so the optimum is bang-off anyway, and the relaxation keeps the NLP smooth.

The default initial guess is the tangential spiral of Eq. (47)-(48) (r = h^2/mu with h linear in
time, t1 from Eq. 49, nu = +-90 deg, full thrust): nothing from the indirect solution, so the
two methods are independent. CasADi is an optional dependency; :func:`available` says whether
it is installed.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..constants import DAY
from ..errors import InputError, check_range
from ..scales import HELIO, Scales
from .hamiltonian import CircleLaw, law_for, thrust_scale_nd

__all__ = ["DirectResult", "DirectOptions", "direct_transfer", "available"]


def available() -> bool:
    """Whether CasADi (with IPOPT) can be imported.

    Returns
    -------
    bool
        True when it can.
    """
    try:
        import casadi  # noqa: F401
    except ImportError:
        return False
    return True


@dataclass(frozen=True)
class DirectResult:
    """Outcome of the collocation solve (SI).

    Parameters
    ----------
    success : bool
        Whether IPOPT converged.
    status : int
        0 converged, 1 not.
    message : str
        IPOPT's outcome.
    tof : float
        Flight time [s] (nan on failure).
    segments : int
        Collocation segments.
    seconds : float
        Wall-clock time [s].
    iterations : int
        IPOPT iterations.
    t : numpy.ndarray
        Node times [s].
    r : numpy.ndarray
        Radius at the nodes [m].
    theta : numpy.ndarray
        Polar angle at the nodes [rad].
    tau : numpy.ndarray
        Throttle at the nodes [-].
    alpha : numpy.ndarray
        Cone angle at the nodes [rad].
    lam0_nd : numpy.ndarray or None
        Multiplier estimate of the initial costates (canonical, max-principle sign, arbitrary
        scale): a shooting guess.
    u, v : numpy.ndarray or None
        Radial and transverse velocity at the nodes [m/s].
    nu : numpy.ndarray or None
        The control angle at the nodes [rad] (refined: nu of Eq. 31).
    lam_nd : numpy.ndarray or None
        (4, nodes) multiplier estimate of the costates (canonical, scaled so that H(t0) = 1).
    h_nd : numpy.ndarray or None
        H at the nodes from lam_nd and the controls (1 ideally).
    max_violation : float
        IPOPT's final constraint violation (canonical).
    """

    success: bool
    status: int
    message: str
    tof: float
    segments: int
    seconds: float
    iterations: int
    t: np.ndarray
    r: np.ndarray
    theta: np.ndarray
    tau: np.ndarray
    alpha: np.ndarray
    lam0_nd: np.ndarray | None = None   # multiplier estimate of the initial costates (canonical,
    #                                     max-principle sign, arbitrary scale): a shooting guess
    u: np.ndarray | None = None         # m/s, radial velocity at the nodes
    v: np.ndarray | None = None         # m/s, transverse velocity at the nodes
    nu: np.ndarray | None = None        # rad, the control angle at the nodes (refined: nu of Eq. 31)
    lam_nd: np.ndarray | None = None    # (4, nodes) multiplier estimate of the costates (canonical,
    #                                     scaled so that H(t0) = 1)
    h_nd: np.ndarray | None = None      # H at the nodes from lam_nd and the controls (1 ideally)
    max_violation: float = math.nan     # IPOPT's final constraint violation (canonical)

    @property
    def tof_days(self) -> float:
        """The flight time [days]."""
        return self.tof / DAY


@dataclass(frozen=True, kw_only=True)
class DirectOptions:
    """Options of :func:`direct_transfer` (the NLP and IPOPT).

    Parameters
    ----------
    tol : float
        IPOPT's tolerance [-].
    max_iter : int
        IPOPT's iteration limit.
    scales : Scales
        The canonical units of the NLP (default :data:`esail.scales.HELIO`).
    print_level : int
        IPOPT's print level (0: silent).
    max_wall_time : float
        IPOPT's wall-clock limit [s].
    interpolate_controls : bool
        The midpoint controls are the mean of the two nodes' instead of free variables. Free
        midpoints resolve bang-off switches inside a segment (the flight time agrees with the
        indirect one to about 1e-5), but on a singular arc they let the throttle ring between
        nodes and midpoints and the NLP exploit it (a flight time about 1% short for the
        fixed-angle Earth-Mars case at +1 rad); interpolated ones remove the ringing, at O(h)
        accuracy at the switches. The fixed-angle search uses them.
    expand : bool
        IPOPT evaluates the NLP's expanded scalar graph (CasADi SX) instead of the matrix graph it
        was written in: the same iterates to rounding, about half the time at 120 segments.
    """

    tol: float = 1e-9
    max_iter: int = 3000
    scales: Scales = HELIO
    print_level: int = 0
    max_wall_time: float = 600.0
    interpolate_controls: bool = False
    expand: bool = False


def direct_transfer(r0: float, r1: float, a_c: float, model: Any = "refined", *,
                    alpha_max: float | None = None, segments: int = 200, initial: Any = None,
                    theta1: float | None = None, target_rate: float = 0.0,
                    options: DirectOptions | None = None) -> DirectResult:
    """Minimum-time circle-to-circle transfer by direct collocation (SI in and out).

    Parameters
    ----------
    r0, r1 : float
        Initial and final orbit radii [m].
    a_c : float
        Characteristic acceleration [m/s^2], in (0, 1].
    model : str, ThrustModel or ControlLaw
        As in :func:`~esail.transfer.min_time_transfer`.
    alpha_max : float or None
        The classical model's largest cone angle [rad].
    segments : int
        Collocation segments, in [4, 1e5].
    initial : TransferResult, TransferHistory, DirectResult or None
        None: the tangential-spiral guess, independent of the indirect method. A
        :class:`~esail.transfer.results.TransferResult` whose states and controls initialise the
        NLP (IPOPT then converges to the direct method's own optimum near it: a check of local
        optimality and of the flight time, not a copy of it), its history (with its flight time
        ``history.t[-1]``), or a coarser successful DirectResult (a mesh refinement).
    theta1 : float or None
        None (free final polar angle) or the required *total* polar angle swept at t1 [rad]
        (not reduced modulo 2 pi: it selects the revolution count).
    target_rate : float
        With ``theta1``: > 0 requires theta(t1) = theta1 + target_rate t1 [rad/s] (a target
        moving on the final orbit, theta1 its angle at t0).
    options : DirectOptions or None
        Tolerance, iterations, scales, IPOPT output, wall-clock limit, interpolated controls.

    Returns
    -------
    DirectResult
        The solution (``success`` False with IPOPT's message when it failed).

    Raises
    ------
    esail.errors.InputError
        If an input is out of range or ``initial`` is not usable.
    """
    o = DirectOptions() if options is None else options
    t_start = time.perf_counter()
    r0 = check_range("r0", r0, 0.0, lo_open=True, unit="m")
    r1 = check_range("r1", r1, 0.0, lo_open=True, unit="m")
    a_c = check_range("a_c", a_c, 0.0, 1.0, lo_open=True, unit="m/s^2")
    n = int(check_range("segments", segments, 4, 100_000))
    if theta1 is not None:
        theta1 = check_range("theta1", theta1, -1e4, 1e4, unit="rad")
    target_rate = check_range("target_rate", target_rate, 0.0, 1.0, unit="rad/s")
    law, _ = law_for(model, alpha_max=alpha_max)
    scales = o.scales
    nlp = _Nlp(law, thrust_scale_nd(a_c, law.exponent, scales), r0 / scales.length, r1 / scales.length, n, scales)
    _transcribe(nlp, o.interpolate_controls, theta1, target_rate)
    _initial_guess(nlp, initial)
    return _solve(nlp, o, t_start)


@dataclass
class _Nlp:
    """The collocation NLP being built: the law, canonical thrust scale and radii, the mesh."""

    law: Any
    a: float
    R0: float
    R1: float
    n: int
    scales: Scales
    opti: Any = None
    X: Any = None
    U: Any = None
    t1: Any = None
    defects: Any = None
    start_con: Any = None
    t49: float = math.nan

    @property
    def refined(self) -> bool:
        return isinstance(self.law, CircleLaw)

    def thrust(self, r: Any, tau: Any, c: Any, m: Any) -> tuple[Any, Any]:
        """(a_r, a_theta) canonical, with the math module ``m`` (casadi or numpy)."""
        law = self.law
        k = self.a * tau / r ** law.exponent
        if self.refined:
            return k * (law.d + law.R * m.cos(c)), k * law.R * m.sin(c)
        return k * m.cos(c), k * m.sin(c)


def _transcribe(nlp: _Nlp, interpolate_controls: bool, theta1: float | None, target_rate: float) -> None:
    """Separated Hermite-Simpson collocation of the state equations, boundary conditions, bounds."""
    import casadi as ca

    law, n, scales = nlp.law, nlp.n, nlp.scales
    v0 = nlp.R0 ** -0.5
    v1 = nlp.R1 ** -0.5

    def f(x, uc, t1):
        r, _th, u, v = x[0], x[1], x[2], x[3]
        ar, at = nlp.thrust(r, uc[0], uc[1], ca)
        return t1 * ca.vertcat(u, v / r, v * v / r - 1.0 / (r * r) + ar, -u * v / r + at)

    opti = nlp.opti = ca.Opti()
    nlp.defects = defects = []
    X = nlp.X = opti.variable(4, 2 * n + 1)          # nodes (even columns) and midpoints (odd)
    U = nlp.U = opti.variable(2, 2 * n + 1)
    t1 = nlp.t1 = opti.variable()
    h = 1.0 / n
    for k in range(n):
        i = 2 * k
        xa, xm, xb = X[:, i], X[:, i + 1], X[:, i + 2]
        fa, fm, fb = f(xa, U[:, i], t1), f(xm, U[:, i + 1], t1), f(xb, U[:, i + 2], t1)
        con = xb - xa - h / 6.0 * (fa + 4.0 * fm + fb) == 0
        opti.subject_to(con)
        defects.append(con)
        opti.subject_to(xm - 0.5 * (xa + xb) - h / 8.0 * (fa - fb) == 0)
        if interpolate_controls:
            opti.subject_to(U[:, i + 1] == 0.5 * (U[:, i] + U[:, i + 2]))
    nlp.start_con = X[:, 0] == ca.vertcat(nlp.R0, 0.0, 0.0, v0)
    opti.subject_to(nlp.start_con)
    opti.subject_to(X[0, -1] == nlp.R1)
    opti.subject_to(X[2, -1] == 0.0)
    opti.subject_to(X[3, -1] == v1)
    if theta1 is not None:
        opti.subject_to(X[1, -1] == theta1 + target_rate * scales.time * t1)
    opti.subject_to(opti.bounded(0.0, U[0, :], 1.0))
    if not nlp.refined:
        opti.subject_to(opti.bounded(-law.alpha_max, U[1, :], law.alpha_max))
    opti.subject_to(X[0, :] >= 0.05)
    nlp.t49 = t49 = abs(math.sqrt(nlp.R1) - math.sqrt(nlp.R0)) / (nlp.a * law.transverse_max)
    opti.subject_to(opti.bounded(0.05 * t49, t1, 20.0 * t49))


def _initial_guess(nlp: _Nlp, initial: Any) -> None:
    """The tangential spiral (Eqs. 47-48: h linear in time, r = h^2, circular speed), or ``initial``."""
    opti, X, U, n = nlp.opti, nlp.X, nlp.U, nlp.n
    s = np.linspace(0.0, 1.0, 2 * n + 1)
    if initial is None:
        R0, R1, t49 = nlp.R0, nlp.R1, nlp.t49
        hh = math.sqrt(R0) + (math.sqrt(R1) - math.sqrt(R0)) * s
        rg = hh ** 2
        thg = np.concatenate([[0.0], np.cumsum(0.5 * (rg[1:] ** -1.5 + rg[:-1] ** -1.5) * np.diff(s) * t49)])
        opti.set_initial(X, np.vstack([rg, thg, np.zeros_like(s), rg ** -0.5]))
        sgn = 1.0 if R1 > R0 else -1.0
        c0 = sgn * (0.5 * math.pi if nlp.refined else nlp.law.alpha_max)
        opti.set_initial(U, np.vstack([np.ones_like(s), np.full_like(s, c0)]))
        opti.set_initial(nlp.t1, t49)
        return
    T, L = nlp.scales.time, nlp.scales.length
    tof0, tt, cols = _initial_columns(initial, nlp.refined, T, L)
    tq = s * tof0
    vals = [np.interp(tq, tt, c) for c in cols]
    opti.set_initial(X, np.vstack(vals[:4]))
    opti.set_initial(U, np.vstack([np.clip(vals[4], 0.0, 1.0), vals[5]]))
    opti.set_initial(nlp.t1, tof0 / T)


def _initial_columns(initial: Any, refined: bool, T: float, L: float) -> tuple[float, np.ndarray, list]:
    """(flight time [s], times [s], canonical columns r, theta, u, v, tau, control) of ``initial``."""
    if isinstance(initial, DirectResult):      # a coarser mesh: refine it
        if not initial.success or initial.nu is None:
            raise InputError("initial: a DirectResult must be a successful one")
        cols = [initial.r / L, initial.theta, initial.u / (L / T), initial.v / (L / T),
                initial.tau, np.unwrap(initial.nu)]
        return initial.tof, initial.t, cols
    if hasattr(initial, "lam_theta"):        # a TransferHistory
        hist, tof0 = initial, float(initial.t[-1])
    else:
        hist, tof0 = initial.history, initial.tof
        if hist is None or not initial.success:
            raise InputError("initial: must be a converged TransferResult with its history")
    order = np.argsort(hist.t, kind="stable")
    cols = [c[order] for c in (hist.r / L, hist.theta, hist.u / (L / T), hist.v / (L / T), hist.tau,
                               hist.delta if refined else hist.alpha)]
    return tof0, hist.t[order], cols


def _solve(nlp: _Nlp, o: DirectOptions, t_start: float) -> DirectResult:
    """IPOPT minimising t1, and the result with its multiplier estimates."""
    opti, n, scales = nlp.opti, nlp.n, nlp.scales
    opti.minimize(nlp.t1)
    opti.solver("ipopt", {"print_time": False, "expand": bool(o.expand)},
                {"print_level": o.print_level, "tol": o.tol, "max_iter": o.max_iter, "sb": "yes",
                 "mu_strategy": "adaptive", "max_wall_time": float(o.max_wall_time)})
    try:
        sol = opti.solve()
        ok, msg = True, "IPOPT: optimal solution found"
        val = sol.value
        stats = sol.stats()
    except RuntimeError as exc:
        ok, msg = False, f"IPOPT failed: {str(exc).splitlines()[-1]}"
        val = opti.debug.value
        stats = opti.stats()
    xs = np.asarray(val(nlp.X))
    us = np.asarray(val(nlp.U))
    t1v = float(val(nlp.t1))
    nodes = slice(0, 2 * n + 1, 2)
    tau = us[0, nodes]
    ctl = us[1, nodes]
    law = nlp.law
    alpha = np.arctan2(law.R * np.sin(ctl), law.d + law.R * np.cos(ctl)) if nlp.refined else ctl
    lam0, lam, h_nd = _multipliers(nlp, val, xs[:, nodes], tau, ctl) if ok else (None, None, None)
    s = np.linspace(0.0, 1.0, 2 * n + 1)
    return DirectResult(ok, 0 if ok else 1, msg, t1v * scales.time if ok else math.nan, n,
                        time.perf_counter() - t_start, int(stats.get("iter_count", -1)),
                        s[nodes] * t1v * scales.time, xs[0, nodes] * scales.length, xs[1, nodes],
                        tau, alpha, lam0, xs[2, nodes] * scales.length / scales.time,
                        xs[3, nodes] * scales.length / scales.time, ctl, lam, h_nd, _violation(stats))


def _multipliers(nlp: _Nlp, val: Any, xn: np.ndarray, tau: np.ndarray, ctl: np.ndarray) -> tuple[Any, Any, Any]:
    """The costates estimated by the NLP's multipliers: (lam0, lam at the nodes, H at the nodes).

    The multipliers of the initial condition x(0) = x0 estimate the initial costates, those of
    segment k's defect the costates on it (stationarity in x_k: mu_start ~ mu_0); with CasADi's
    sign convention (L = f + mu^T g) the positive multiple is the maximum-principle costate
    (H > 0), as checked against converged extremals. lam and H are scaled to H(t0) = 1 (None
    where H(t0) <= 0).
    """
    opti = nlp.opti
    lam0 = np.asarray(val(opti.dual(nlp.start_con))).ravel()
    mu = np.column_stack([np.asarray(val(opti.dual(c))).ravel() for c in nlp.defects])   # (4, n)
    # nodes: the start's multipliers, the mean of the two segments' inside, and a linear
    # extrapolation of the segments' at the end
    lam = np.column_stack([lam0, 0.5 * (mu[:, :-1] + mu[:, 1:]), 1.5 * mu[:, -1] - 0.5 * mu[:, -2]])
    r, u, v = xn[0], xn[2], xn[3]
    a_r, a_t = nlp.thrust(r, tau, ctl, np)
    h = (lam[0] * u + lam[1] * v / r + lam[2] * (v * v / r - 1.0 / (r * r) + a_r)
         + lam[3] * (-u * v / r + a_t))
    h_nd = None
    if h[0] > 0:
        lam = lam / h[0]
        h_nd = h / h[0]
    return lam0, lam, h_nd


def _violation(stats: dict) -> float:
    try:
        return float(stats["iterations"]["inf_pr"][-1])
    except (KeyError, IndexError, TypeError):
        return math.nan
