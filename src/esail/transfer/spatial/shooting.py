"""The 3-D two-point boundary-value problem: unknowns, residuals and the exact Jacobian.

Unknowns (canonical units)::

    z = (q_dep, lam0 (6), ln t1, q_arr)

``q_dep`` is the departure true anomaly when the departure phase is free, ``q_arr`` the arrival
one on a free-phase orbit (each absent otherwise). The costates are homogeneous of degree one
in H, so their scale is fixed by |lam_v(t0)| = 1 (one residual) and restored afterwards from
H(t1) - lam(t1) . dX_T/dt = 1 (:meth:`SpatialProblem.costate_scale`, checked positive). The
residuals are that normalisation, the departure's transversality condition, and the arrival's
conditions of :mod:`esail.transfer.spatial.boundary`. The Jacobian comes from the variational
equations with the switch saltation (:mod:`esail.transfer.spatial.kernels`), and the planar
solver's Levenberg-Marquardt iteration (:func:`esail.transfer.shooting.lm_solve`) solves it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...core.propagate import NUMPY_OPS
from ..work import WorkMeter
from .kernels import SpatialExtremal, SpatialPropagator, primer_angle
from .laws import N_STATE, SpatialLaw, spatial_hamiltonian

__all__ = ["SpatialProblem", "newton_solve"]


@dataclass
class SpatialProblem:
    """One 3-D TPBVP in canonical units.

    Parameters
    ----------
    law : SpatialLaw
        The control law.
    a_c_nd : float
        a_c r_E^n, canonical.
    departure : OrbitDeparture or StateDeparture
        The departure condition.
    arrival : OrbitArrival, TargetArrival or EscapeGoal
        The arrival condition.
    rtol : float
        Integration tolerance [-].
    meter : WorkMeter or None
        The search's work meter.
    fd_jacobian : bool
        Central differences of the residual instead of the variational equations. For escapes:
        there lam_v(t1) = 0, and the tangents' equations, which hold d^2|lam_v|/dlam_v^2 ~ 1/|lam_v|,
        make the Taylor steps collapse near t1 (measured: 126 steps with the tangents, 15
        without, on a 1.5 au escape); the differences cost 2 n_unknown plain integrations.
    """

    law: SpatialLaw
    a_c_nd: float
    departure: Any
    arrival: Any
    rtol: float = 1e-12
    meter: WorkMeter | None = field(default=None, repr=False, compare=False)
    fd_jacobian: bool = False

    def __post_init__(self) -> None:
        self.nd = self.departure.n_par
        self.na = self.arrival.n_par
        self.n_unknown = self.nd + 7 + self.na
        self.k = self.nd + 6
        self.prop = SpatialPropagator(self.law, self.a_c_nd, k=self.k, rtol=self.rtol, meter=self.meter)
        self.prop0 = SpatialPropagator(self.law, self.a_c_nd, k=0, rtol=self.rtol, meter=self.meter)
        self.nfev = 0

    # --- z <-> pieces ------------------------------------------------------------------------
    def split(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, float, np.ndarray]:
        """(q_dep, lam0, t1, q_arr) of the unknowns."""
        nd = self.nd
        return z[:nd], z[nd:nd + 6], math.exp(z[nd + 6]), z[nd + 7:nd + 7 + self.na]

    def initial_state(self, z: np.ndarray) -> np.ndarray:
        q, lam0, _t1, _qa = self.split(z)
        x0 = self.departure.state(q)
        if hasattr(self.departure, "kick"):      # a hyperbolic excess velocity along lam_v0
            x0 = x0 + self.departure.kick(lam0)[0]
        return np.concatenate([x0, lam0])

    def initial_tangents(self, z: np.ndarray) -> np.ndarray:
        q = z[:self.nd]
        w = np.zeros((N_STATE, self.k))
        if self.nd:
            w[:6, :self.nd] = self.departure.tangents(q)
        w[6:, self.nd:] = np.eye(6)
        if hasattr(self.departure, "kick"):
            w[:6, self.nd:] += self.departure.kick(z[self.nd:self.nd + 6])[1]
        return w

    @property
    def max_step(self) -> tuple[float, ...]:
        """The largest Levenberg-Marquardt step of each unknown (phases 0.5 rad, costates 1,
        ln t1 0.25)."""
        return (0.5,) * self.nd + (1.0,) * 6 + (0.25,) + (0.5,) * self.na

    def clip(self, z: np.ndarray) -> np.ndarray:
        """Keep ln t1 in a sane range (the rest is free)."""
        z = np.array(z, dtype=float)
        z[self.nd + 6] = min(max(z[self.nd + 6], -8.0), 7.0)
        return z

    # --- residuals ----------------------------------------------------------------------------
    def flow(self, z: np.ndarray, jacobian: bool) -> tuple[np.ndarray | None, np.ndarray | None, SpatialExtremal]:
        """(y1, dy1/dz (12, n_unknown), extremal); y1 None when the integration failed."""
        t1 = self.split(z)[2]
        y0 = self.initial_state(z)
        if not jacobian:
            ex = self.prop0.propagate(y0, t1)
            return (ex.y1 if ex.success else None), None, ex
        ex = self.prop.propagate(y0, t1, self.initial_tangents(z))
        if not ex.success:
            return None, None, ex
        dy = np.zeros((N_STATE, self.n_unknown))
        dy[:, :self.k] = ex.w1
        dy[:, self.nd + 6] = self.prop.f(ex.y1, ex.modes[-1]) * t1
        return ex.y1, dy, ex

    def evaluate(self, z: np.ndarray, jacobian: bool = True) -> tuple[np.ndarray | None, np.ndarray | None, SpatialExtremal]:
        """(F, J, extremal) at z; F is None when the integration failed.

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
        self.nfev += 1
        if jacobian and self.fd_jacobian:
            return self._fd_evaluate(z)
        y1, dy, ex = self.flow(z, jacobian)
        if y1 is None or not np.all(np.isfinite(y1)):
            return None, None, ex
        q, lam0, t1, qa = self.split(z)
        lv0 = lam0[3:]
        dep_F, dep_dq, dep_dlam = self.departure.residuals(q, lam0)
        F = np.concatenate([[0.5 * (lv0 @ lv0 - 1.0)], dep_F, self.arrival.residuals(y1, t1, qa)])
        if not np.all(np.isfinite(F)):      # a target undefined there (beyond its ephemeris)
            return None, None, ex
        if not jacobian:
            return F, None, ex
        n = self.n_unknown
        rows = [np.zeros(n)]
        rows[0][self.nd + 3:self.nd + 6] = lv0
        for i in range(len(dep_F)):
            r = np.zeros(n)
            r[:self.nd] = dep_dq[i]
            r[self.nd:self.nd + 6] = dep_dlam[i]
            rows.append(r)
        if getattr(self.arrival, "moving", False):
            dt1 = np.zeros(n)
            dt1[self.nd + 6] = t1
            jz, jq = self.arrival.jacobian(y1, t1, qa, dy, dt1)
        else:
            jz, jq = self.arrival.jacobian(y1, t1, qa, dy)
        if self.na:
            jz = jz.copy()
            jz[:, self.nd + 7:] += jq
        return F, np.vstack([np.array(rows), jz]), ex

    def _fd_evaluate(self, z: np.ndarray) -> tuple[np.ndarray | None, np.ndarray | None, SpatialExtremal]:
        F, _, ex = self.evaluate(z, jacobian=False)
        if F is None:
            return None, None, ex
        cols = []
        for i in range(self.n_unknown):
            h = 1e-6 * max(1.0, abs(z[i]))
            e = np.zeros(self.n_unknown)
            e[i] = h
            Fp, _, _ = self.evaluate(z + e, jacobian=False)
            Fm, _, _ = self.evaluate(z - e, jacobian=False)
            if Fp is None or Fm is None:
                return None, None, ex
            cols.append((Fp - Fm) / (2.0 * h))
        return F, np.column_stack(cols), ex

    # --- the physical costates ---------------------------------------------------------------
    def hamiltonian(self, y: np.ndarray, mode: int | None = None) -> float:
        """H* (canonical) at a state-costate ``y`` (12,)."""
        m = self.law.mode_index(primer_angle(y)) if mode is None else mode
        mode_obj = self.law.modes[m]
        return float(spatial_hamiltonian(list(y[:N_STATE]), mode_obj.pars(self.a_c_nd), NUMPY_OPS,
                                         self.law.exponent, mode_obj.kind))

    def costate_scale(self, z: np.ndarray, y1: np.ndarray) -> float:
        """H - lam(t1) . dX_T/dt for the normalised costates: the physical costates are these
        divided by it (it must be positive: otherwise the extremal minimises the wrong sign).

        Parameters
        ----------
        z : numpy.ndarray
            The unknowns.
        y1 : numpy.ndarray
            The final state and costates.

        Returns
        -------
        float
            The scale.
        """
        h = self.hamiltonian(self.initial_state(z))
        if getattr(self.arrival, "moving", False):
            h -= float(y1[6:] @ self.arrival.trajectory.rate(self.split(z)[2]))
        return h


def _bounded_step(J: np.ndarray, F: np.ndarray, lim: np.ndarray) -> np.ndarray:
    """The least-squares Newton step -J^+ F, scaled down so that no unknown moves more than ``lim``."""
    dz = np.linalg.lstsq(J, -F, rcond=None)[0]
    big = float(np.max(np.abs(dz) / lim))
    if big > 1.0:
        dz /= big
    return dz


def newton_solve(prob: SpatialProblem, z0: np.ndarray, tol: float = 1e-10, max_iter: int = 15,
                 growth: float = 30.0) -> tuple[bool, np.ndarray, float, int]:
    """Newton's method with bounded steps, non-monotone: a step may raise |F| up to ``growth``
    times the best so far (measured: from a continuation step's prediction the first Newton step
    often overshoots, then converges quadratically; Levenberg-Marquardt's monotone acceptance
    crawls there). A step that fails to integrate or grows |F| more is halved, four times at most.

    Parameters
    ----------
    prob : SpatialProblem
        The problem.
    z0 : numpy.ndarray
        The start.
    tol : float
        Tolerance on |F|_inf.
    max_iter : int
        Iterations at most.
    growth : float
        The largest accepted growth of |F| over the best so far.

    Returns
    -------
    tuple
        (converged, z, |F|_inf, iterations).
    """
    z = prob.clip(z0)
    F, J, _ = prob.evaluate(z)
    if F is None:
        return False, z, math.inf, 0
    lim = np.array(prob.max_step)
    best = norm = float(np.max(np.abs(F)))
    for it in range(1, max_iter + 1):
        if norm < tol:
            return True, z, norm, it - 1
        if prob.meter is not None and prob.meter.spent > prob.meter.max_work:
            return False, z, norm, it - 1      # the search's work budget is spent
        dz = _bounded_step(J, F, lim)
        for _ in range(5):
            zn = prob.clip(z + dz)
            Fn, Jn, _ = prob.evaluate(zn)
            if Fn is not None and float(np.max(np.abs(Fn))) < growth * best:
                break
            dz *= 0.5
        else:
            return False, z, norm, it
        z, F, J, norm = zn, Fn, Jn, float(np.max(np.abs(Fn)))
        best = min(best, norm)
    return norm < tol, z, norm, max_iter


def chord_solve(prob: SpatialProblem, z0: np.ndarray, tol: float = 1e-10, max_iter: int = 12,
                refresh: int = 3) -> tuple[bool, np.ndarray, float, int]:
    """Newton's iteration with the Jacobian held and updated by Broyden's rank-one rule (a chord
    iteration), refreshed by a full evaluation where a step does not halve |F|, ``refresh`` times
    at most: each plain iteration costs one propagation without the tangents, about an eighth of
    one with them (the tangents are 7 systems beside the state's). For continuation steps, whose
    start is close to the root (Dennis & Schnabel 1996, Sec. 8.1).

    Parameters
    ----------
    prob : SpatialProblem
        The problem.
    z0 : numpy.ndarray
        The start.
    tol : float
        Tolerance on |F|_inf.
    max_iter : int
        Iterations at most (plain and full together).
    refresh : int
        Full evaluations at most after the first.

    Returns
    -------
    tuple
        (converged, z, |F|_inf, iterations).
    """
    z = prob.clip(z0)
    F, B, _ = prob.evaluate(z)
    if F is None:
        return False, z, math.inf, 0
    lim = np.array(prob.max_step)
    norm = float(np.max(np.abs(F)))
    for it in range(1, max_iter + 1):
        if norm < tol:
            return True, z, norm, it - 1
        if prob.meter is not None and prob.meter.spent > prob.meter.max_work:
            return False, z, norm, it - 1
        zn = prob.clip(z + _bounded_step(B, F, lim))
        Fn = prob.evaluate(zn, jacobian=False)[0]
        if Fn is None or float(np.max(np.abs(Fn))) > 30.0 * norm:
            return False, z, norm, it
        norm_n = float(np.max(np.abs(Fn)))
        step = zn - z
        if norm_n > 0.5 * norm and norm_n > tol and refresh > 0:       # poor progress: a fresh Jacobian
            refresh -= 1
            Fn, B, _ = prob.evaluate(zn)
            if Fn is None:
                return False, z, norm, it
        else:
            B = B + np.outer(Fn - F - B @ step, step) / float(step @ step)
        z, F, norm = zn, Fn, norm_n
    return norm < tol, z, norm, max_iter
