"""Symmetric extremals of a plane change between circular orbits of one size: the half problem.

A circular orbit and its copy inclined by i about the node line n have two symmetries that
swap them and reverse time (each maps (r, v, lam_r, lam_v) to (A r, -A v, -A lam_r, A lam_v),
anti-symplectic, H unchanged, so it maps an extremal onto the time-reversed extremal):

* the rotation by pi about k, the direction 90 deg ahead of the node in the bisecting plane
  (normal n_b): A = 2 k k^T - I. Its symmetric extremal is, at mid-flight, at r = rho k with
  v in span(n, n_b), lam_v along k and lam_r normal to k ("antinode": a coast across the
  antinode, thrust arcs on both nodes; the 5 and 10 deg, 1 mm/s^2 minima);
* the reflection in the plane of n and n_b: A = I - 2 k k^T. Mid-flight the sail is in that
  plane with v along k, lam_v in the plane and lam_r along k ("node": thrust across a node; the
  20 deg minimum, two revolutions).

The half problem starts at mid-flight (three state unknowns, the costates with three symmetry
conditions) and ends on the arrival orbit after tau = t1 / 2: half the arc of the full problem,
far better conditioned. :func:`unfold` maps its solution back onto the full problem's unknowns
(the image of the end point under A is the departure point), where it is already a root.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..work import WorkMeter
from .boundary import OrbitArrival
from .laws import SpatialLaw
from .orbits import Orbit
from .shooting import SpatialProblem

__all__ = ["KINDS", "bisector_frame", "Midpoint", "FullNormHalf", "half_problem", "half_guess", "unfold"]

KINDS = ("antinode", "node")


def bisector_frame(incl: float, raan: float) -> np.ndarray:
    """Rows (n, k, n_b): the node line, 90 deg ahead of it in the bisecting plane, its normal.

    Parameters
    ----------
    incl : float
        The relative inclination [rad].
    raan : float
        The node's longitude in the departure frame [rad].

    Returns
    -------
    numpy.ndarray
        (3, 3).
    """
    n = np.array([math.cos(raan), math.sin(raan), 0.0])
    c, s = math.cos(0.5 * incl), math.sin(0.5 * incl)
    nb = np.array([math.sin(raan) * s, -math.cos(raan) * s, c])
    return np.array([n, np.cross(nb, n), nb])


@dataclass(frozen=True)
class Midpoint:
    """The mid-flight condition of a symmetric extremal (a departure of :class:`SpatialProblem`).

    Parameters
    ----------
    kind : str
        "antinode" (q = rho, v . n, v . n_b) or "node" (q = r . n, r . n_b, v . k).
    frame : tuple
        :func:`bisector_frame` rows, as a tuple of tuples.
    """

    kind: str
    frame: tuple
    n_par = 3

    def _axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        B = np.asarray(self.frame)
        return B[0], B[1], B[2]

    def state(self, q: np.ndarray) -> np.ndarray:
        return self.tangents(q) @ np.asarray(q, dtype=float)

    def tangents(self, q: np.ndarray) -> np.ndarray:
        """d(state)/dq (6, 3) (the state is linear in q)."""
        n, k, nb = self._axes()
        z = np.zeros(3)
        cols = [(k, z), (z, n), (z, nb)] if self.kind == "antinode" else [(n, z), (nb, z), (z, k)]
        return np.array([np.concatenate(c) for c in cols]).T

    def residuals(self, q: np.ndarray, lam0: np.ndarray) -> tuple[list[float], np.ndarray, np.ndarray]:
        """The symmetry conditions on the costates (linear) and their derivatives."""
        n, k, nb = self._axes()
        z = np.zeros(3)
        rows = [(k, z), (z, n), (z, nb)] if self.kind == "antinode" else [(n, z), (nb, z), (z, k)]
        D = np.array([np.concatenate(r) for r in rows])
        return [float(v) for v in D @ lam0], np.zeros((3, 3)), D

    def mirror(self) -> np.ndarray:
        """A (3, 3): the symmetry's linear map."""
        k = self._axes()[1]
        kk = np.outer(k, k)
        return 2.0 * kk - np.eye(3) if self.kind == "antinode" else np.eye(3) - 2.0 * kk

    def describe(self) -> str:
        return f"mid-flight symmetry ({self.kind})"


class FullNormHalf(SpatialProblem):
    """The half problem with the mid-flight costates scaled by the whole vector, |lam| = 1,
    instead of |lam_v| = 1: along a family the mid-flight primer of the antinode kind passes
    through zero (measured: 0.3 mm/s^2 from 3 deg, lam_r grew past 100 with |lam_v| = 1).

    Parameters
    ----------
    law : SpatialLaw
        The control law.
    a_c_nd : float
        a_c r_E^n, canonical.
    departure : Midpoint
        The mid-flight condition.
    arrival : OrbitArrival
        The arrival condition.
    rtol : float
        Integration tolerance [-].
    meter : WorkMeter or None
        The search's work meter.
    fd_jacobian : bool
        Central differences of the residual instead of the variational equations.
    """

    def evaluate(self, z: np.ndarray, jacobian: bool = True):
        """(F, J, extremal) as :meth:`SpatialProblem.evaluate`, the first residual 0.5 (|lam|^2 - 1).

        Parameters
        ----------
        z : numpy.ndarray
            The unknowns.
        jacobian : bool
            Whether to compute J.

        Returns
        -------
        tuple
            (F, J or None, extremal).
        """
        F, J, ex = super().evaluate(z, jacobian)
        if F is None:
            return F, J, ex
        lam = np.asarray(z[self.nd:self.nd + 6], dtype=float)
        F = F.copy()
        F[0] = 0.5 * (lam @ lam - 1.0)
        if J is not None:
            J = J.copy()
            J[0, :] = 0.0
            J[0, self.nd:self.nd + 6] = lam
        return F, J, ex


def half_problem(law: SpatialLaw, a_nd: float, arr: Orbit, incl: float, kind: str,
                 meter: WorkMeter | None, full_norm: bool = False) -> SpatialProblem:
    """The half problem at relative inclination ``incl`` (arrival orbit ``arr`` otherwise).

    Parameters
    ----------
    law : SpatialLaw
        The law.
    a_nd : float
        a_c r_E^n, canonical.
    arr : Orbit
        The arrival orbit in the departure's perifocal frame (circular).
    incl : float
        The relative inclination used [rad].
    kind : str
        One of :data:`KINDS`.
    meter : WorkMeter or None
        The work meter.
    full_norm : bool
        Scale the mid-flight costates by |lam| = 1 (:class:`FullNormHalf`) instead of |lam_v| = 1.

    Returns
    -------
    SpatialProblem
        Unknowns (q (3), lam_mid (6), ln tau, nu1).
    """
    mid = Midpoint(kind, tuple(map(tuple, bisector_frame(incl, arr.raan))))
    cls = FullNormHalf if full_norm else SpatialProblem
    return cls(law, a_nd, mid, OrbitArrival(Orbit(arr.a, 0.0, incl, arr.raan, arr.argp)), meter=meter)


def half_guess(kind: str, incl: float, arr: Orbit, rho: float, tau: float, slope: float,
               lam_sign: float = 1.0) -> np.ndarray:
    """A start of the half problem (canonical, the orbit of radius 1).

    Parameters
    ----------
    kind : str
        One of :data:`KINDS`.
    incl : float
        Relative inclination [rad].
    arr : Orbit
        The arrival orbit in the departure frame.
    rho : float
        Mid-flight solar distance [-].
    tau : float
        Half the flight time [-].
    slope : float
        The rate of the primer's rotation at mid-flight (lam_r's size) [-].
    lam_sign : float
        The sign of the mid-flight primer (+1: sunward at an antinode, -n_b at a node).

    Returns
    -------
    numpy.ndarray
        z of the half problem.
    """
    n, k, nb = bisector_frame(incl, arr.raan)
    v = rho ** -0.5
    if kind == "antinode":
        q = np.array([rho, -v, 0.0])
        lam = np.concatenate([slope * nb, -lam_sign * k])
        u_mid = 0.5 * math.pi
    else:
        q = np.array([-rho, 0.0, -v])
        lam = np.concatenate([0.0 * k, -lam_sign * nb])
        u_mid = math.pi
    return np.concatenate([q, lam, [math.log(tau), u_mid + tau * rho ** -1.5 - arr.argp]])


def unfold(half: SpatialProblem, z: np.ndarray) -> tuple[np.ndarray, float]:
    """The full problem's unknowns (nu0, lam0 (6), ln t1, nu1) of a half solution, and the
    mid-flight |lam_v| over the departure one.

    Parameters
    ----------
    half : SpatialProblem
        The half problem.
    z : numpy.ndarray
        Its solution.

    Returns
    -------
    tuple
        (z_full, scale).
    """
    tau = math.exp(z[half.nd + 6])
    ex = half.prop0.propagate(half.initial_state(z), tau)
    y = ex.y1
    A = half.departure.mirror()
    r0, lam_r0, lam_v0 = A @ y[:3], -A @ y[6:9], A @ y[9:12]
    c = 1.0 / float(np.linalg.norm(lam_v0))
    nu0 = math.atan2(r0[1], r0[0])
    return np.concatenate([[nu0], c * lam_r0, c * lam_v0, [math.log(2.0 * tau), z[-1]]]), c


def _aug(make, x: np.ndarray, t: np.ndarray, x_pred: np.ndarray, h_fd: float = 1e-7):
    """F and J of the pseudo-arclength system at x = (z, p): F(z; p) = 0, t . (x - x_pred) = 0."""
    prob = make(x[-1])
    F, J, _ = prob.evaluate(x[:-1])
    if F is None:
        return None, None
    Fp, _, _ = make(x[-1] + h_fd).evaluate(x[:-1], jacobian=False)
    if Fp is None:
        return None, None
    Ja = np.hstack([J, ((Fp - F) / h_fd)[:, None]])
    return np.concatenate([F, [t @ (x - x_pred)]]), np.vstack([Ja, t])


def _tangent(J_aug_rows: np.ndarray, t_old: np.ndarray) -> np.ndarray:
    """The unit null vector of the (n, n+1) Jacobian, oriented along ``t_old``."""
    _, _, vt = np.linalg.svd(J_aug_rows)
    t = vt[-1]
    return t if t @ t_old >= 0.0 else -t


def arclength(make, z0: np.ndarray, p0: float, p1: float, meter: WorkMeter, h: float = 0.05,
              max_steps: int = 200, tol: float = 1e-10, trace: list | None = None) -> list[np.ndarray]:
    """Pseudo-arclength continuation of F(z; p) = 0 from (z0, p0) towards p1 (through folds);
    the solutions at p = p1 where the curve crosses it (each refined by Newton at p1).

    Parameters
    ----------
    make : callable
        p -> the problem (``evaluate``).
    z0 : numpy.ndarray
        A solution at p0.
    p0, p1 : float
        The parameter's start and target.
    meter : WorkMeter
        Stops the walk when its budget is spent.
    h : float
        The first arclength step (in the scaled unknowns (z, p)).
    max_steps : int
        Steps at most.
    tol : float
        Newton's tolerance.
    trace : list or None
        Appended with every point (z, p) of the walk.

    Returns
    -------
    list of numpy.ndarray
        The solutions found at p1 (in the order met).
    """
    from .shooting import newton_solve

    x = np.concatenate([z0, [p0]])
    sign = 1.0 if p1 > p0 else -1.0
    t = np.zeros_like(x)
    t[-1] = sign
    F, Ja = _aug(make, x, t, x)
    if F is None:
        return []
    t = _tangent(Ja[:-1], t)
    found = []
    for _ in range(max_steps):
        if meter.spent > meter.max_work:
            break
        xp = x + h * t
        xn, ok = xp.copy(), False
        for _it in range(8):
            F, Ja = _aug(make, xn, t, xp)
            if F is None:
                break
            if np.max(np.abs(F)) < tol:
                ok = True
                break
            xn = xn - np.linalg.lstsq(Ja, F, rcond=None)[0]
        if not ok:
            h *= 0.5
            if h < 1e-4:
                if trace is not None:
                    trace.append(None)
                break
            continue
        if (xn[-1] - p1) * (x[-1] - p1) <= 0.0:     # crossed the target: Newton at p1
            w = (p1 - x[-1]) / (xn[-1] - x[-1])
            good, z, _n, _i = newton_solve(make(p1), x[:-1] + w * (xn[:-1] - x[:-1]), tol, 20)
            if good:
                found.append(z)
        t = _tangent(Ja[:-1], t)
        x = xn
        if trace is not None:
            trace.append(x.copy())
        h = min(h * 1.3, 0.5)
    return found


def symmetric_candidates(law: SpatialLaw, a_nd: float, arr: Orbit, meter: WorkMeter, attempts: list,
                         full: SpatialProblem) -> list[tuple[float, str, np.ndarray]]:
    """The verified symmetric extremals of the plane change (one per kind at most, the first start
    of each kind that converges), as (t1, label, full unknowns), shortest first.

    Parameters
    ----------
    law : SpatialLaw
        The law.
    a_nd : float
        a_c r_E^n, canonical.
    arr : Orbit
        The circular arrival orbit in the departure frame (radius 1 au).
    meter : WorkMeter
        The work meter.
    attempts : list of Attempt
        Appended with every start tried.
    full : SpatialProblem
        The full problem (free phases at both ends).

    Returns
    -------
    list
        Sorted by flight time.
    """
    from ..results import Attempt
    from .shooting import newton_solve
    from .verify import accept

    a = arr.a / full.departure.orbit.a
    tau = 0.25 * math.pi * arr.i / (max(law.transverse_max, 0.05) * a_nd) * a
    out = []
    for kind in KINDS:
        half = half_problem(law, a_nd, arr, arr.i, kind, meter)
        rho0 = min(1.0 + 1.45 * arr.i, 2.0)      # measured: 1.11, 1.22, 1.59 au at 5, 10, 20 deg (1 mm/s^2)
        for rho, fac in ((rho0, 1.0), (1.2, 1.0), (1.0, 1.0), (1.5, 1.3), (1.2, 0.8)):
            if meter.spent > meter.max_work:
                return sorted(out, key=lambda e: e[0])
            ok, z, norm, it = newton_solve(half, half_guess(kind, arr.i, arr, rho, fac * tau, 3.0), 1e-10, 30)
            label = f"symmetric half problem ({kind}, rho {rho:g}, tau x {fac:g})"
            good, note = False, f"not converged (|F| = {norm:.3g})"
            if ok:
                zf, _c = unfold(half, z)
                good, note = accept(full, zf)
            attempts.append(Attempt(label, ok, good, norm, 2.0 * math.exp(z[9]) * full_time_unit(), it, note))
            if good:
                out.append((math.exp(zf[7]), label, zf))
                break
    return sorted(out, key=lambda e: e[0])


def full_time_unit() -> float:
    """The canonical time unit [s]."""
    from ...scales import HELIO

    return HELIO.time
