"""The two-point boundary-value problem and its shooting solver (canonical units).

Quarta & Mengali (2016), Eqs. (11)-(14), (19)-(22), (27)-(28), H(t1) = 1. The unknowns are
reduced by two exact facts:

* H is homogeneous of degree one in the costates, so the extremal depends only on their
  direction; the costates are integrated with |(lam_u, lam_v)(t0)| = 1 and rescaled afterwards
  by 1/(H - lam_theta n_T), which makes the transversality condition hold exactly (H is
  constant along the extremal: checked, not imposed).
* With lam_u = cos(delta0), lam_v = sin(delta0) the first unknown is the initial primer cone
  angle delta0 itself (the adjoint-control transformation: an unknown with a physical meaning,
  bounded to the thrust-on arc, since H(t0) = H'(t0) must be positive).

Unknowns z = (delta0 [rad], lam_r0, ln t1 [, lam_theta]) and residuals
F = ((r1 - r1*)/r1*, u1/v1*, (v1 - v1*)/v1* [, theta1 - theta1*]), with lam_theta = 0 when the
final polar angle is free (Eq. 28 with Eq. 20). The Jacobian comes from the variational
equations with the switch saltation (:mod:`esail.transfer.kernels`), and the solver is a
Levenberg-Marquardt iteration with bounded steps; a trial whose integration fails counts as a
rejected step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import work
from .work import WorkMeter
from .kernels import Extremal, ExtremalPropagator
from .hamiltonian import N_STATE, ControlLaw

__all__ = ["ShootingProblem", "ShootResult", "lm_solve"]

MU0 = 1.0   # initial Levenberg-Marquardt damping, relative to diag(J^T J)
# an accepted iterate is compared with the known roots once |F|_inf is below LANDING_RESIDUAL
# and its Gauss-Newton step below LANDING_STEP (the quadratic regime of a regular root)
LANDING_RESIDUAL = 1e-3
LANDING_STEP = 1e-2


@dataclass
class ShootingProblem:
    """One TPBVP in canonical units: circular r0 -> circular r1 under ``law``.

    Parameters
    ----------
    law : ControlLaw
        The control law.
    a_c_nd : float
        a_c r_E^n, canonical [-].
    r0, r1 : float
        Initial and final radii, canonical [-].
    theta_goal : float or None
        None (free final angle) or the required total polar angle at t1 for a fixed target
        (``target_rate`` = 0) or its value at t0 for a target moving at ``target_rate`` (the
        final orbit's mean motion: rendezvous) [rad].
    target_rate : float
        The target's angular rate, canonical.
    rtol : float
        Integration tolerance [-].
    lam_theta : float
        lam_theta (normalised) when it is not an unknown.
    meter : WorkMeter or None
        The search's work meter, charged with every integration.
    """

    law: ControlLaw
    a_c_nd: float
    r0: float
    r1: float
    theta_goal: float | None = None
    target_rate: float = 0.0
    rtol: float = 1e-12
    lam_theta: float = 0.0     # lam_theta (normalised) when it is not an unknown
    meter: WorkMeter | None = field(default=None, repr=False, compare=False)   # the search's work meter

    def __post_init__(self) -> None:
        self.v0 = 1.0 / math.sqrt(self.r0)
        self.v1 = 1.0 / math.sqrt(self.r1)
        self.fixed = self.theta_goal is not None
        self.n_unknown = 4 if self.fixed else 3
        self.k = 3 if self.fixed else 2
        self.prop = ExtremalPropagator(self.law, self.a_c_nd, k=self.k, rtol=self.rtol, meter=self.meter)
        self.prop0 = ExtremalPropagator(self.law, self.a_c_nd, k=0, rtol=self.rtol, meter=self.meter)
        self.on_limit = self.law.thrust_off_angle
        self.nfev = 0

    # --- z <-> initial conditions ----------------------------------------------------------
    def initial_state(self, z: np.ndarray) -> np.ndarray:
        d0, lam_r0 = z[0], z[1]
        lam_t0 = z[3] if self.fixed else self.lam_theta
        return np.array([self.r0, 0.0, 0.0, self.v0, lam_r0, lam_t0, math.cos(d0), math.sin(d0)])

    def initial_tangents(self, z: np.ndarray) -> np.ndarray:
        w = np.zeros((N_STATE, self.k))
        w[6, 0], w[7, 0] = -math.sin(z[0]), math.cos(z[0])
        w[4, 1] = 1.0
        if self.fixed:
            w[5, 2] = 1.0
        return w

    def t1(self, z: np.ndarray) -> float:
        return math.exp(z[2])

    def theta_target(self, z: np.ndarray) -> float:
        return self.theta_goal + self.target_rate * self.t1(z)

    def clip(self, z: np.ndarray) -> np.ndarray:
        """Keep delta0 strictly inside the thrust-on arc when lam_theta = 0 (H(t0) = H'(t0) must
        be positive); with lam_theta != 0, H(t0) = lam_theta n0 + H'(t0) and the extremal may
        start on a coast arc (phasing), so delta0 is only wrapped to (-pi, pi]."""
        z = np.array(z, dtype=float)
        if self.fixed or self.lam_theta != 0.0:
            z[0] = math.remainder(z[0], 2.0 * math.pi)
            return z
        lim = self.on_limit - 1e-6
        z[0] = min(max(z[0], -lim), lim)
        return z

    # --- residuals ------------------------------------------------------------------------
    def residual(self, ex: Extremal, z: np.ndarray) -> np.ndarray:
        y = ex.y1
        F = [(y[0] - self.r1) / self.r1, y[2] / self.v1, (y[3] - self.v1) / self.v1]
        if self.fixed:
            F.append(y[1] - self.theta_target(z))
        return np.array(F)

    def evaluate(self, z: np.ndarray, jacobian: bool = True) -> tuple[np.ndarray | None, np.ndarray | None, Extremal]:
        """(F, J, extremal) at z; F is None when the integration failed."""
        self.nfev += 1
        t1 = self.t1(z)
        y0 = self.initial_state(z)
        if jacobian:
            ex = self.prop.propagate(y0, t1, self.initial_tangents(z))
        else:
            ex = self.prop0.propagate(y0, t1)
        if not ex.success or not np.all(np.isfinite(ex.y1)):
            return None, None, ex
        F = self.residual(ex, z)
        if not jacobian:
            return F, None, ex
        f1 = self.prop.f(ex.y1, ex.modes[-1])
        rows = [0, 2, 3] + ([1] if self.fixed else [])
        scale = np.array([1.0 / self.r1, 1.0 / self.v1, 1.0 / self.v1] + ([1.0] if self.fixed else []))
        W = ex.w1[rows] * scale[:, None]
        dt = f1[rows] * scale * t1                      # d/d(ln t1) = t1 d/dt1
        if self.fixed:
            dt[3] -= self.target_rate * t1
            J = np.column_stack([W[:, 0], W[:, 1], dt, W[:, 2]])
        else:
            J = np.column_stack([W[:, 0], W[:, 1], dt])
        return F, J, ex

    def hamiltonian_scale(self, z: np.ndarray) -> float:
        """H(t0) - lam_theta n_T for the normalised costates: the physical costates are the
        integrated ones divided by this (must be > 0)."""
        from .hamiltonian import hamiltonian

        y0 = self.initial_state(z)
        from ..core.propagate import NUMPY_OPS

        mode = self.law.mode_index(z[0])
        p = self.law.modes[mode].pars(self.a_c_nd)
        h0 = float(hamiltonian(list(y0), p, NUMPY_OPS, self.law.exponent))
        lam_t = z[3] if self.fixed else self.lam_theta
        return h0 - lam_t * self.target_rate


@dataclass
class ShootResult:
    """Outcome of :func:`lm_solve`.

    Parameters
    ----------
    success : bool
        Whether |F|_inf fell below the tolerance.
    z : numpy.ndarray
        The last accepted unknowns.
    F : numpy.ndarray or None
        The residuals there.
    residual : float
        |F|_inf (inf when no integration succeeded) [-].
    iterations : int
        Iterations.
    nfev : int
        Residual evaluations.
    message : str
        What happened.
    history : list of float
        |F|_inf after each accepted step.
    landed : bool
        Whether the run stopped on a known root (``z`` is that root; ``residual`` is the last
        iterate's).
    """

    success: bool
    z: np.ndarray
    F: np.ndarray | None
    residual: float          # inf-norm of F (inf when no integration succeeded)
    iterations: int
    nfev: int
    message: str
    history: list[float] = field(default_factory=list)
    landed: bool = False


def _lands_on(z: np.ndarray, F: np.ndarray, J: np.ndarray, known: tuple[np.ndarray, ...]) -> np.ndarray | None:
    """The known root that the Gauss-Newton step from z lands on, or None.

    Near a regular root z*, F(z) = J (z - z*) + O(|z - z*|^2), so the Gauss-Newton step dz
    lands within O(|dz|^2) of z*: a root with |z + dz - z*| below a hundredth of |dz| (and
    |dz| small) is the one the iteration converges to.
    """
    dz = np.linalg.lstsq(J, -F, rcond=None)[0]
    step = float(np.max(np.abs(dz)))
    if step > LANDING_STEP:
        return None
    for root in known:
        if float(np.max(np.abs(z + dz - root))) <= 5e-2 * step + 1e-10:
            return root
    return None


def lm_solve(problem: ShootingProblem, z0: np.ndarray, tol: float = 1e-10, max_iter: int = 60,
             max_step: tuple[float, ...] = (0.4, 2.0, 0.25, 2.0), stall: int = 15,
             damping: str = "relative", work_limit: float = math.inf,
             known: tuple[np.ndarray, ...] = ()) -> ShootResult:
    """Levenberg-Marquardt on F(z) = 0 with the exact Jacobian, bounded steps and a damping
    parameter adapted by the gain ratio (Nielsen's rule, Madsen, Nielsen & Tingleff 2004). Gives
    up when ``stall`` accepted iterations have not reduced |F| threefold (a local minimum of |F|
    that is not a root: the caller tries another start). The initial dampings: "relative" (MU0 diag(J^T J), Marquardt's scaling), "strong" (1e-3 times
    the largest diagonal entry on every direction: cautious along weakly determined directions),
    "weak" (1e-8 diag(J^T J): Gauss-Newton, for a start near the root). The first two reach
    different roots from one start, so the search uses both (:func:`~esail.transfer.search.lm_both`).

    Parameters
    ----------
    problem : ShootingProblem or MultiArcProblem
        The problem (``evaluate``, ``clip``, ``n_unknown``, ``meter``).
    z0 : numpy.ndarray
        The start.
    tol : float
        Tolerance on |F|_inf [-].
    max_iter : int
        Iterations at most.
    max_step : tuple of float
        The largest step of each unknown.
    stall : int
        Accepted iterations without a threefold reduction of |F| before giving up.
    damping : str
        "relative", "strong" or "weak".
    work_limit : float
        Stop (not converged) once the problem's work meter (``problem.meter``) has spent this
        much work (integration steps); a budget in work, not seconds, so the same start gives
        the same outcome on any machine.
    known : tuple of numpy.ndarray
        Roots of the same problem found already: the run stops on one once the Gauss-Newton step
        of an accepted iterate lands on it (:func:`_lands_on`; the iterations left would repeat it).

    Returns
    -------
    ShootResult
        The outcome.
    """
    z = problem.clip(z0)
    F, J, _ = problem.evaluate(z)
    nfev0 = problem.nfev - 1
    if F is None:
        return ShootResult(False, z, None, math.inf, 0, 1, "the initial guess does not integrate")
    cost = 0.5 * float(F @ F)
    if damping == "weak":       # near Gauss-Newton: a start already close to the root
        mu = 1e-8
    else:
        mu = MU0 if damping == "relative" else 1e-3 * float(np.max(np.diag(J.T @ J))) / max(
            float(np.min(np.diag(J.T @ J))), 1e-300)
    nu = 2.0
    hist = [float(np.max(np.abs(F)))]
    lim = np.array(max_step[: problem.n_unknown])
    it = 0
    for it in range(1, max_iter + 1):
        if hist[-1] < tol:
            return ShootResult(True, z, F, hist[-1], it - 1, problem.nfev - nfev0, "converged", hist)
        if work.spent(problem.meter) > work_limit:
            break
        zn, Fn, Jn, cost_n, rho = _lm_trial(problem, z, F, J, cost, mu, lim)
        if rho > 0:
            z, F, J, cost = zn, Fn, Jn, cost_n
            hist.append(float(np.max(np.abs(F))))
            mu *= max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3)
            nu = 2.0
            if (root := _lands_on(z, F, J, known) if known and hist[-1] < LANDING_RESIDUAL else None) is not None:
                return ShootResult(True, root.copy(), None, hist[-1], it, problem.nfev - nfev0,
                                   "converging to a root found already", hist, landed=True)
            if len(hist) > stall and hist[-1] > tol * 1e3 and hist[-1] > hist[-1 - stall] / 3.0:
                break
        else:
            mu *= nu
            nu *= 2.0
            if mu > 1e20:
                break
    ok = hist[-1] < tol
    return ShootResult(ok, z, F, hist[-1], it, problem.nfev - nfev0,
                       "converged" if ok else f"not converged after {it} iterations (best |F| = {hist[-1]:.3g})", hist)


def _lm_trial(problem: ShootingProblem, z: np.ndarray, F: np.ndarray, J: np.ndarray, cost: float, mu: float,
              lim: np.ndarray) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None, float, float]:
    """One damped Gauss-Newton trial step, bounded by ``lim``: (z, F, J, cost, gain ratio rho)."""
    A = J.T @ J
    g = J.T @ F
    dz = np.linalg.lstsq(A + mu * np.diag(np.maximum(np.diag(A), 1e-12)), -g, rcond=None)[0]
    big = np.max(np.abs(dz) / lim)
    if big > 1.0:
        dz = dz / big
    zn = problem.clip(z + dz)
    Fn, Jn, _ = problem.evaluate(zn)
    if Fn is None:
        return zn, None, None, math.nan, -1.0
    cost_n = 0.5 * float(Fn @ Fn)
    dz_eff = zn - z
    pred = -(float(g @ dz_eff) + 0.5 * float(dz_eff @ A @ dz_eff))
    return zn, Fn, Jn, cost_n, (cost - cost_n) / pred if pred > 0 else -1.0
