"""Bounded escapes asked of :func:`~.solve.min_time_transfer_3d`: routed to :func:`.bounded_escape`.

An escape with a bound on the solar distance below the departure orbit has boundary arcs and
touch points (a state constraint) that the single-arc shooting of :class:`~.shooting.SpatialProblem`
does not represent: from a circular orbit its continuation in the escape radius finds the
spiral-out extremal, which never goes inside the departure orbit, and is not the bounded
minimum (1 mm/s^2, 100 au, bound 0.5 au: 23.03 y spiral-out, 17.96 y by the bounded method,
docs/transfer.md "Escapes to 100 au"). Such a goal is solved by the multi-arc indirect method
seeded from the direct one, and its result is given the shape of a 3-D transfer here.

The escape from a circular orbit stays in the orbit's plane, so the planar extremal is placed
in the departure orbit's plane with its polar angle measured from the departure point.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from ...constants import AU
from ..results import Attempt, TransferStatus
from .boundary import EscapeGoal, OrbitDeparture
from .escape_bounded import BoundedEscapeOptions, BoundedEscapeResult, BoundedEscapeStatus, bounded_escape
from .laws import SpatialLaw
from .results import SpatialHistory, SpatialTransferResult

__all__ = ["is_bounded_escape", "bounded_transfer"]

_STATUS = {BoundedEscapeStatus.OK: TransferStatus.OK, BoundedEscapeStatus.NOT_VERIFIED: TransferStatus.NOT_VERIFIED}


def is_bounded_escape(departure: Any, arrival: Any) -> bool:
    """Whether ``arrival`` is an escape whose bound on the solar distance lies inside the
    departure orbit (a state constraint that may be active).

    Parameters
    ----------
    departure, arrival : object
        The boundary conditions of :func:`~.solve.min_time_transfer_3d`.

    Returns
    -------
    bool
        True for such an escape.
    """
    if not isinstance(arrival, EscapeGoal) or arrival.min_radius is None:
        return False
    r_low = departure.orbit.perihelion if isinstance(departure, OrbitDeparture) else departure.radius() * AU
    return arrival.min_radius < r_low


def _refusal(why: str, law: SpatialLaw, a_c: float, name: str, departure: Any, arrival: Any,
             status: TransferStatus = TransferStatus.NOT_CONVERGED) -> SpatialTransferResult:
    nan = math.nan
    return SpatialTransferResult(
        False, status, why, model=name, law=law.describe(), a_c=a_c, departure=departure.describe(),
        arrival=arrival.describe(), tof=nan, nu0=nan, nu1=nan, switch_times=(), arc_modes=(), lam0=(),
        residual=math.inf, h_drift=nan, structure_ok=False, min_radius=nan,
        attempts=(Attempt("bounded escape", False, False, math.inf, nan, 0, why),), work=0.0, seconds=0.0,
        solver="indirect (multi-arc, bounded escape)")


def bounded_transfer(law: SpatialLaw, a_c: float, name: str, departure: Any, arrival: EscapeGoal, *,
                     max_work: float, time_limit: float,
                     options: BoundedEscapeOptions | None = None) -> SpatialTransferResult:
    """The bounded escape of :func:`.bounded_escape` as a :class:`SpatialTransferResult`.

    Parameters
    ----------
    law : SpatialLaw
        The 3-D law (its planar law is the bounded escape's).
    a_c : float
        Characteristic acceleration [m/s^2].
    name : str
        The model's name.
    departure : OrbitDeparture or StateDeparture
        The departure (a circular orbit; anything else comes back as a result saying so).
    arrival : EscapeGoal
        The goal, with ``min_radius`` inside the departure orbit.
    max_work : float
        The shooting's work budget (integration steps).
    time_limit : float
        The outer wall-clock guard [s].
    options : BoundedEscapeOptions or None
        Meshes and guesses of the bounded escape (its budgets are ``max_work`` and ``time_limit``).

    Returns
    -------
    SpatialTransferResult
        The verified bounded extremal, or ``success`` False with the reason; ``method`` names
        the bounded escape and ``attempts`` its collocations and seeds.
    """
    def refuse(why: str) -> SpatialTransferResult:
        return _refusal(f"not solved: {why} (a bound on the solar distance inside the departure orbit is a state "
                        "constraint, solved by bounded_escape)", law, a_c, name, departure, arrival)

    if not isinstance(departure, OrbitDeparture) or departure.orbit.e != 0.0:
        return refuse("the bounded escape starts from a circular orbit")
    if law.planar is None or law.transverse_max == 0.0 or law.planar.name not in ("refined", "circle", "classical"):
        return refuse(f"the bounded escape is solved for the refined and classical models, not {name}")
    if arrival.speed is not None:
        return refuse("the bounded escape leaves the final speed free")
    orbit = departure.orbit
    opts = replace(options or BoundedEscapeOptions(), max_work=max_work, time_limit=time_limit)
    res = bounded_escape(a_c, arrival.radius, arrival.min_radius, model=law.planar, departure_radius=orbit.a,
                         options=opts)
    attempts = tuple(Attempt(a, False, False, math.nan, math.nan, 0, "") for a in res.attempts)
    if res.history is None:
        failed = _refusal(f"not converged: {res.message}", law, a_c, name, departure, arrival,
                          TransferStatus.TIME_LIMIT if res.status == BoundedEscapeStatus.WORK_LIMIT
                          and "wall" in res.message else TransferStatus.NOT_CONVERGED)
        return replace(failed, attempts=attempts, work=res.work)
    nu0 = 0.0 if departure.nu is None else float(departure.nu)
    hist = _history(res, law, a_c, orbit.frame(), nu0)
    status = _STATUS.get(res.status, TransferStatus.NOT_CONVERGED)
    msg = (f"converged and verified (bounded escape, multi-arc): {res.message}; the direct cross-check differs "
           f"by {res.difference:.2e}" if res.success else res.message)
    return SpatialTransferResult(
        res.success, status, msg, model=name, law=law.describe(), a_c=a_c, departure=departure.describe(),
        arrival=arrival.describe(), tof=res.tof, nu0=nu0, nu1=math.nan, switch_times=(), arc_modes=(),
        lam0=(), residual=res.residual, h_drift=res.h_drift, structure_ok=res.structure_ok,
        min_radius=res.min_radius, attempts=attempts, work=res.work, seconds=0.0, history=hist,
        method=f"bounded escape ({res.touches} of {len(res.passes)} perihelion passes on the bound)",
        solver="indirect (multi-arc, bounded escape)")


def _history(res: BoundedEscapeResult, law: SpatialLaw, a_c: float, frame: np.ndarray, nu0: float) -> SpatialHistory:
    """The planar extremal of ``res`` placed in the orbit plane (perifocal ``frame``), departing
    at true anomaly ``nu0``; controls from the law at the primer's signed cone angle."""
    h = res.history
    ang = h.theta + nu0
    r_hat = np.stack([np.cos(ang), np.sin(ang), np.zeros_like(ang)], axis=1) @ frame.T
    t_hat = np.stack([-np.sin(ang), np.cos(ang), np.zeros_like(ang)], axis=1) @ frame.T
    c = law.controls(np.abs(h.delta))
    side = np.where(np.sin(h.delta) < 0.0, -1.0, 1.0)[:, None]
    p_hat = side * t_hat                                   # the primer's transverse direction
    scale = a_c * (AU / h.r) ** law.exponent
    acc = scale[:, None] * (c["a_r"][:, None] * r_hat + c["a_p"][:, None] * p_hat)
    normal = np.cos(c["alpha_n"])[:, None] * r_hat + np.sin(c["alpha_n"])[:, None] * p_hat
    primer = np.cos(h.delta)[:, None] * r_hat + np.sin(h.delta)[:, None] * t_hat
    return SpatialHistory(h.t, h.r[:, None] * r_hat, h.u[:, None] * r_hat + h.v[:, None] * t_hat, primer,
                          np.abs(h.delta), c["tau"], c["alpha"], c["alpha_n"], acc, normal, h.h / h.h[0])

