"""Verification of the search's candidates: extremals of the shooting and direct solutions.

An extremal (``solver="indirect"``) is kept only if its boundary residual is small, H is
constant along it, every sample's control-law mode equals its arc's (away from the switches),
H(t0) > 0 and it stays away from the Sun; a direct solution only if its two meshes agree and H
from its multipliers is near 1. The thresholds are fields of
:class:`~esail.transfer.settings.SearchSettings`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .kernels import Extremal, ExtremalPropagator
from .hamiltonian import ControlLaw
from .results import TransferResult
from .settings import DEFAULT_SETTINGS, SearchSettings
from .shooting import ShootingProblem

__all__ = ["verify", "Check", "check_extremal", "direct_checks", "h_values"]


@dataclass
class Check:
    """The outcome of :func:`check_extremal`.

    Parameters
    ----------
    ok : bool
        Whether every check passed.
    residual : float
        Boundary residual |F|_inf [-].
    h_drift : float
        max |H(t)/H(t0) - 1| along the extremal [-].
    structure_ok : bool
        Whether every sample's mode agrees with its arc.
    scale : float
        H(t0) - lam_theta n_T of the normalised costates [-].
    note : str
        The failed checks, or "verified".
    extremal : Extremal or None
        The extremal with dense output.
    """

    ok: bool
    residual: float
    h_drift: float
    structure_ok: bool
    scale: float
    note: str
    extremal: Extremal | None = None


def h_values(sp: ShootingProblem, Y: np.ndarray, modes: np.ndarray) -> np.ndarray:
    """H at the samples ``Y`` of the modes ``modes``.

    Parameters
    ----------
    sp : ShootingProblem
        The problem (its law and a_c).
    Y : numpy.ndarray
        States and costates (m, 8), canonical.
    modes : numpy.ndarray
        The mode index of each sample (m,).

    Returns
    -------
    numpy.ndarray
        H at each sample (m,), canonical.
    """
    from ..core.propagate import NUMPY_OPS
    from .hamiltonian import hamiltonian

    table = np.array([m.pars(sp.a_c_nd)[:4] for m in sp.law.modes])     # one row per mode
    pars = table[np.asarray(modes, dtype=int)].T
    return np.asarray(hamiltonian(list(Y.T), list(pars), NUMPY_OPS, sp.law.exponent), dtype=float)


def check_extremal(sp: ShootingProblem, z: np.ndarray, settings: SearchSettings = DEFAULT_SETTINGS,
                   n: int = 2001) -> Check:
    """Verify an extremal: boundary residual, H constant, switching structure, H scale > 0, no
    Sun dive (see :func:`verify`).

    Parameters
    ----------
    sp : ShootingProblem
        The problem (its meter is charged with the integration).
    z : numpy.ndarray
        The converged unknowns.
    settings : SearchSettings
        The thresholds.
    n : int
        Samples of the checks along the extremal.

    Returns
    -------
    Check
        The checks and the extremal with dense output.
    """
    prop = ExtremalPropagator(sp.law, sp.a_c_nd, k=0, rtol=sp.rtol, meter=sp.meter)
    t1 = sp.t1(z)
    ex = prop.propagate(sp.initial_state(z), t1, dense=True)
    if not ex.success:
        return Check(False, math.inf, math.inf, False, math.nan, ex.message)
    F = sp.residual(ex, z)
    resid = float(np.max(np.abs(F)))
    scale = sp.hamiltonian_scale(z)
    ts = np.unique(np.concatenate([np.linspace(0.0, t1, n), ex.switch_t]))
    Y, modes = ex.sample(ts)
    h = h_values(sp, Y, modes)
    h0 = h[0]
    drift = float(np.max(np.abs(h / h0 - 1.0))) if h0 != 0 else math.inf
    # switching structure: away from the switches, the arc's mode is the law's mode at delta
    g = sp.law.event_values(Y[:, 6], Y[:, 7])
    margin = np.abs(g[np.arange(len(modes)), modes])
    structure_ok = bool(np.all((np.argmax(g, axis=1) == modes) | (margin < 1e-7)))
    notes = _extremal_notes(settings, resid, drift, structure_ok, scale, float(np.min(Y[:, 0])))
    return Check(not notes, resid, drift, structure_ok, scale, "; ".join(notes) or "verified", ex)


def _extremal_notes(st: SearchSettings, resid: float, drift: float, structure_ok: bool, scale: float,
                    r_min: float) -> list[str]:
    """The failed checks of an extremal, in words."""
    notes = []
    if resid > st.residual_accept:
        notes.append(f"boundary residual {resid:.2g} > {st.residual_accept:g}")
    if not drift <= st.h_drift_accept:
        notes.append(f"H drift {drift:.2g} > {st.h_drift_accept:g}")
    if not structure_ok:
        notes.append("switching structure inconsistent with the control law")
    if not scale > 0:
        notes.append("H(t0) <= 0: the costates describe a maximum-time extremal")
    if r_min < st.r_min:
        notes.append(f"the extremal dives to r = {r_min:.3g} au")
    return notes


def direct_checks(law: ControlLaw, fine: Any, coarse: Any,
                  settings: SearchSettings = DEFAULT_SETTINGS) -> dict[str, Any]:
    """Checks of a direct solution.

    The two meshes' flight times, H from the multipliers, and the control law's switching
    function from the multipliers against the throttle (thrust on where it is positive, off
    where negative, near zero on singular arcs; margin 0.05 for the multipliers' O(h) error).

    Parameters
    ----------
    law : ControlLaw
        The control law.
    fine, coarse : DirectResult
        The solutions on the fine and the coarse mesh.
    settings : SearchSettings
        ``singular_tau``: the throttle band of a singular arc.

    Returns
    -------
    dict of str to Any
        mesh_difference, h_drift, structure_ok, residual, arcs ((kind, t_a [s], t_b [s]); kind 0
        off, 1 on, 2 singular), singular (their intervals [s]), arc_index (per node) and
        throttle_asked (per node: 1 where the throttle is below 1 but the switching function is
        positive beyond the margin, 0 where it is above 0 but the function negative beyond it,
        NaN elsewhere).
    """
    lam = fine.lam_nd
    tau = fine.tau
    if lam is None or fine.h_nd is None:      # no usable multipliers (H(t0) <= 0 from them)
        lam = np.full((4, len(tau)), np.nan)
    delta = np.arctan2(lam[3], lam[2])
    sw = law.controls(delta)["switching"]
    on, off = tau >= 1 - settings.singular_tau, tau <= settings.singular_tau
    sing = ~(on | off)
    margin = 0.05 * np.max(np.abs(sw))
    bad = (on & (sw < -margin)) | (off & (sw > margin)) | (sing & (np.abs(sw) > margin))
    asked = np.where(~on & (sw > margin), 1.0, np.where(~off & (sw < -margin), 0.0, np.nan))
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
            "arc_index": np.repeat(np.arange(len(starts)), ends - starts), "throttle_asked": asked}


def verify(result: TransferResult, settings: SearchSettings = DEFAULT_SETTINGS) -> dict[str, Any]:
    """The checks a returned solution passed (they are run before a result is returned).

    An extremal (``solver="indirect"``): boundary residual <= 1e-8, H constant to 1e-8 along it,
    every sample's control-law mode equal to its arc's (away from the switches; on singular arcs
    phi ~ 0 and 0 <= tau <= 1), H(t0) > 0 and r > 0.05 au throughout. A direct solution (status
    3): the two meshes' flight times within 1e-3 and H from the multipliers within 0.05.

    Parameters
    ----------
    result : TransferResult
        A result of :func:`~esail.transfer.min_time_transfer`.
    settings : SearchSettings
        The thresholds (the defaults of the search).

    Returns
    -------
    dict of str to Any
        Each check's value and whether it passed (``*_ok``), and ``success``.
    """
    st = settings
    if result.solver == "direct":
        return {"residual": result.residual, "residual_ok": bool(result.residual <= 1e-8),
                "h_drift": result.h_drift, "h_ok": result.h_drift <= st.direct_h_accept,
                "mesh_difference": result.mesh_difference, "mesh_ok": result.mesh_difference <= st.mesh_accept,
                "structure_ok": result.structure_ok, "success": result.success}
    return {"residual": result.residual, "residual_ok": result.residual <= st.residual_accept,
            "h_drift": result.h_drift, "h_ok": result.h_drift <= st.h_drift_accept,
            "structure_ok": result.structure_ok, "success": result.success}
