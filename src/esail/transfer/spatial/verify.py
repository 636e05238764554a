"""Verification of a converged 3-D extremal and the result built from it.

An extremal is accepted when, on a dense resampling: the boundary residual is below
:data:`RESIDUAL_TOL`; H is constant to :data:`H_TOL` (the problem is autonomous); every sample's
law mode (from its primer cone angle) is the mode of its arc (the switches found as events are
the law's own); and the costate scale H - lam . dX_T/dt is positive (the extremal minimises the
flight time, not the opposite).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...constants import AU
from ...scales import HELIO
from ..results import Attempt, TransferStatus
from ..work import WorkMeter
from .kernels import primer_angle
from .laws import SpatialLaw
from .results import SpatialHistory, SpatialTransferResult
from .shooting import SpatialProblem

__all__ = ["accept", "build_result", "sample_history", "reported_arcs"]

RESIDUAL_TOL = 1e-8
H_TOL = 1e-7
N_CHECK = 401


def accept(prob: SpatialProblem, z: np.ndarray) -> tuple[bool, str]:
    """Whether the converged unknowns ``z`` give a verified extremal, and why not.

    Parameters
    ----------
    prob : SpatialProblem
        The problem.
    z : numpy.ndarray
        Its converged unknowns.

    Returns
    -------
    tuple
        (ok, note).
    """
    F, _, ex = prob.evaluate(z, jacobian=False)
    if F is None:
        return False, "the converged extremal does not integrate again"
    if float(np.max(np.abs(F))) > RESIDUAL_TOL:
        return False, f"boundary residual {np.max(np.abs(F)):.3g}"
    if prob.costate_scale(z, ex.y1) <= 0.0:
        return False, "H - lam . dX_T/dt <= 0: a maximum-time extremal"
    drift, structure_ok, _ = _checks(prob, z)
    if drift > H_TOL:
        return False, f"H not constant (drift {drift:.3g})"
    if not structure_ok:
        return False, "the law's mode differs from the arc's on some samples"
    return True, "verified"


def _checks(prob: SpatialProblem, z: np.ndarray) -> tuple[float, bool, Any]:
    """(H drift, structure consistent, dense extremal)."""
    t1 = prob.split(z)[2]
    ex = prob.prop0.propagate(prob.initial_state(z), t1, dense=True)
    ts = np.linspace(0.0, t1, N_CHECK)
    ys, modes = ex.sample(ts)
    h = np.array([prob.hamiltonian(y, m) for y, m in zip(ys, modes)])
    drift = float(np.max(np.abs(h / h[0] - 1.0)))
    law = prob.law
    edges = np.array(ex.switch_t)
    ok = True
    for t, y, m in zip(ts, ys, modes):
        if edges.size and np.min(np.abs(edges - t)) < 1e-6 * max(t1, 1.0):
            continue
        if law.mode_index(primer_angle(y)) != m:
            ok = False
            break
    return drift, ok, ex


def sample_history(prob: SpatialProblem, z: np.ndarray, a_c: float, Q: np.ndarray, samples: int) -> SpatialHistory:
    """The SI history of the extremal ``z`` of ``prob``, rotated by Q into the ecliptic frame.

    Parameters
    ----------
    prob : SpatialProblem
        The problem.
    z : numpy.ndarray
        Its unknowns.
    a_c : float
        Characteristic acceleration [m/s^2].
    Q : numpy.ndarray
        Rotation (3, 3) from the problem's frame to the ecliptic.
    samples : int
        Number of samples.

    Returns
    -------
    SpatialHistory
        The history.
    """
    t1 = prob.split(z)[2]
    ex = prob.prop0.propagate(prob.initial_state(z), t1, dense=True)
    ts = np.linspace(0.0, t1, samples)
    ts = np.union1d(ts, np.array(ex.switch_t))
    ys, modes = ex.sample(ts)
    r, v, lv = ys[:, :3], ys[:, 3:6], ys[:, 9:12]
    rn = np.linalg.norm(r, axis=1)
    r_hat = r / rn[:, None]
    perp = lv - np.sum(lv * r_hat, axis=1)[:, None] * r_hat
    pn = np.linalg.norm(perp, axis=1)
    p_hat = np.where(pn[:, None] > 1e-14, perp / np.maximum(pn, 1e-300)[:, None], 0.0)
    delta = np.arctan2(pn, np.sum(lv * r_hat, axis=1))
    c = prob.law.controls(delta)
    scale = a_c * (AU / (rn * HELIO.length)) ** prob.law.exponent
    acc = scale[:, None] * (c["a_r"][:, None] * r_hat + c["a_p"][:, None] * p_hat)
    normal = np.cos(c["alpha_n"])[:, None] * r_hat + np.sin(c["alpha_n"])[:, None] * p_hat
    h = np.array([prob.hamiltonian(y, m) for y, m in zip(ys, modes)])
    rot = lambda a: a @ Q.T   # noqa: E731 - rows of vectors into the ecliptic frame
    return SpatialHistory(ts * HELIO.time, rot(r) * HELIO.length, rot(v) * HELIO.velocity, rot(lv),
                          delta, c["tau"], c["alpha"], c["alpha_n"], rot(acc), rot(normal), h / h[0])


def build_result(found: tuple[SpatialProblem, np.ndarray, np.ndarray] | None, law: SpatialLaw, a_c: float, model: str, departure: Any, arrival: Any, attempts: list[Attempt],
                 meter: WorkMeter, seconds: float, samples: int) -> SpatialTransferResult:
    """The result of a search: verified (``found``) or not.

    Parameters
    ----------
    found : tuple or None
        (problem, z, Q) of the verified extremal, or None.
    law : SpatialLaw
        The law.
    a_c : float
        Characteristic acceleration [m/s^2].
    model : str
        The model's name.
    departure, arrival : object
        The boundary conditions (for the description).
    attempts : list of Attempt
        The starts tried.
    meter : WorkMeter
        The work meter.
    seconds : float
        Wall time [s].
    samples : int
        History samples.

    Returns
    -------
    SpatialTransferResult
        The result.
    """
    nan = math.nan
    common = dict(model=model, law=law.describe(), a_c=a_c, departure=departure.describe(),
                  arrival=arrival.describe(), attempts=tuple(attempts), work=meter.spent, seconds=seconds)
    if found is None:
        timed = any(a.start == "wall-clock guard" for a in attempts)
        status = TransferStatus.TIME_LIMIT if timed else TransferStatus.NOT_CONVERGED
        why = "the wall-clock guard fired" if timed else (
            "work budget spent" if meter.spent > meter.max_work else "no start converged to a verified extremal")
        msg = f"not converged: {why} ({len(attempts)} attempts); {_reachability(law, departure, arrival)}"
        return SpatialTransferResult(False, status, msg.rstrip("; "), tof=nan, nu0=nan, nu1=nan, switch_times=(),
                                     arc_modes=(), lam0=(), residual=math.inf, h_drift=nan, structure_ok=False,
                                     min_radius=nan, **common)
    prob, z, Q = found
    F, _, ex = prob.evaluate(z, jacobian=False)
    drift, ok, _ = _checks(prob, z)
    q, lam0, t1, qa = prob.split(z)
    scale = prob.costate_scale(z, ex.y1)
    hist = sample_history(prob, z, a_c, Q, samples)
    switches, names = reported_arcs(law, ex.switch_t, ex.modes)
    nu0 = float(q[0]) if prob.nd else (float(prob.departure.nu) if hasattr(prob.departure, "nu") else nan)
    return SpatialTransferResult(
        True, TransferStatus.OK, "converged and verified", tof=t1 * HELIO.time, nu0=nu0,
        nu1=float(qa[0]) if prob.na else nan, switch_times=tuple(t * HELIO.time for t in switches),
        arc_modes=names, lam0=tuple(np.asarray(lam0) / scale),
        residual=float(np.max(np.abs(F))), h_drift=drift, structure_ok=ok, min_radius=float(np.min(hist.radius)),
        history=hist, z=tuple(float(x) for x in z), method=next((a.start for a in reversed(attempts) if a.verified), ""),
        wait=float(getattr(prob.departure, "wait", 0.0)), **common)


def reported_arcs(law: SpatialLaw, switch_t: list[float], modes: list[int]) -> tuple[list[float], tuple[str, ...]]:
    """The switches and arc names a result reports: the photon law's passes through its anti-Sun
    cone (:data:`~.laws.PHOTON_TIP_CONE`, where the optimal thrust is at most 4.4e-7 a_c) are a
    device of the integration, not switches of the sail: a photon extremal is reported as one
    thrust arc. Other laws' arcs are reported as integrated.

    Parameters
    ----------
    law : SpatialLaw
        The law.
    switch_t : list of float
        The switch times of the extremal [-].
    modes : list of int
        The mode of each arc (one more than the switches).

    Returns
    -------
    tuple
        (switch times, arc names).
    """
    if law.planar is not None:
        return list(switch_t), tuple(law.modes[m].name for m in modes)
    return [], (law.modes[0].name,)     # the photon law: one thrust arc, whatever the cone's passes


def _reachability(law: SpatialLaw, departure: Any, arrival: Any) -> str:
    """A hint where the goal may be out of reach of the law."""
    if law.planar is not None and law.transverse_max == 0.0:
        return ("a purely radial thrust cannot change the angular momentum, so no other circular orbit and "
                "no other plane is reachable")
    return ""
