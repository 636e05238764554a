"""Minimum-time circle-to-circle transfers: the public solver and its strategy.

:func:`min_time_transfer` takes SI inputs, solves the TPBVP in canonical units
(:data:`esail.scales.HELIO`) and returns a :class:`~esail.transfer.results.TransferResult` in
SI. No guess is needed. The strategy, stage by stage (each in its own module):

1. A **guess** (a neighbouring result, e.g. the previous point of a sweep chain) is continued
   to the problem first when given (:func:`esail.transfer.starts.from_seed`).
2. The **cold start** (:func:`esail.transfer.starts.cold_start`): spiral starts, continuation in
   a_c and in r1 (:mod:`esail.transfer.continuation`), the time-reversed start, the chain of
   final orbits with the structure continuation of singular arcs (:mod:`esail.transfer.chain`),
   a direct-collocation seed as the last resort. How far it goes is the ``effort``.
3. A **fixed final angle** (``theta1``) is searched from the free optimum
   (:mod:`esail.transfer.fixed_angle`). With ``moving_target`` the target moves on the final
   orbit (rendezvous) and the transversality condition becomes H(t1) - lam_theta n_T = 1.
4. Every converged extremal is **verified** (:mod:`esail.transfer.verify`) and the fastest
   verified one is returned (:mod:`esail.transfer.outcome`).

The problem has competing local extremals (different numbers of revolutions and switches);
``attempts`` lists what was tried, ``method`` says how the returned one was found. A transfer
that could not be converged is a result with ``success=False``, its status, the best residual
and the list of attempts: never an exception and never a wrong number. The search's budget is
counted in work units (:mod:`esail.transfer.work`), its tuning in one
:class:`~esail.transfer.settings.SearchSettings`.
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Any

from ..constants import AU, DAY
from ..errors import InputError, check_finite, check_range
from ..scales import HELIO
from .fixed_angle import fixed_angle
from .hamiltonian import ControlLaw, law_for, thrust_scale_nd
from .outcome import Request, build_result, multiarc_history, timeout_result
from .results import Seed, TransferResult
from .search import Search
from .settings import DEFAULT_SETTINGS, EFFORTS, SearchSettings
from .starts import cold_start, from_seed, seeds
from .work import SearchTimeout, WorkMeter

__all__ = ["min_time_transfer", "eq49_flight_time", "R_RANGE", "TOF49_MAX"]

R_RANGE = (0.05 * AU, 100.0 * AU)     # m: the radii the solver accepts
TOF49_MAX = 100.0 * 365.25 * DAY      # s: the longest Eq. (49) estimate it accepts


def eq49_flight_time(r0: float, r1: float, a_c: float, gamma_bar: float | None = None,
                     alpha_bar: float | None = None, law: ControlLaw | None = None,
                     gm: float = HELIO.gm) -> float:
    """Approximate minimum flight time of a slow spiral (Quarta & Mengali 2016, Eq. 49).

    dt = |sqrt(mu r1) - sqrt(mu r0)| / (a_c r_E gamma_bar sin(alpha_bar)). The paper's sign
    change of alpha_bar for r1 < r0 is the absolute value.

    Parameters
    ----------
    r0, r1 : float
        Initial and final orbit radii [m].
    a_c : float
        Characteristic acceleration [m/s^2].
    gamma_bar : float or None
        Mean thrust over its Sun-facing value [-], in (0, 1]; with ``alpha_bar``, else the
        law's largest transverse thrust.
    alpha_bar : float or None
        Mean cone angle [rad].
    law : ControlLaw or None
        The law whose largest transverse thrust is used (default the refined model's: R, the
        pitch alpha_n = 45 deg of the paper; sin(alpha_max) for the classical).
    gm : float
        Gravitational parameter [m^3/s^2].

    Returns
    -------
    float
        The flight time [s].

    Raises
    ------
    esail.errors.InputError
        If an input is out of range.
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


def _check_inputs(r0: Any, r1: Any, a_c: Any, theta1: Any) -> tuple[float, float, float, float | None]:
    """The validated radii [m], a_c [m/s^2] and theta1 [rad, modulo 2 pi]."""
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
                      effort: str = "normal", settings: SearchSettings | None = None) -> TransferResult:
    """Minimum-time coplanar transfer between circular orbits of radii ``r0`` and ``r1``.

    Parameters
    ----------
    r0, r1 : float
        Initial and final orbit radii [m], in [0.05, 100] au.
    a_c : float
        Characteristic acceleration [m/s^2], in (0, 1].
    model : str, ThrustModel or ControlLaw
        "refined" (= "circle": the analytical optimal law of the refined model, Quarta & Mengali
        2016 Eqs. 37-44) or "classical" (Eq. 3 with ``alpha_max``), or a model instance.
    alpha_max : float or None
        The classical model's largest cone angle [rad], in (0, pi/2); default 30 deg.
    theta1 : float or None
        None leaves the final polar angle free (the paper's case); a number fixes it [rad]
        (modulo 2 pi; the faster of the two nearest revolution counts is kept).
    moving_target : bool
        With ``theta1``: the target's polar angle at t0, the target moving on the final orbit
        (rendezvous).
    guess : TransferResult, Seed, list of them, or None
        Neighbouring solutions, each continued to this problem beside the cold starts.
    effort : str
        "quick" (up to 10 starts, stop at the first verified extremal), "normal" (4 starts,
        stop at the first verified extremal, or the guesses and 2 starts beside them; more
        stages only if none converges) or "thorough" (every start and stage; keep the fastest):
        the presets of :class:`~esail.transfer.settings.Effort`.
    settings : SearchSettings or None
        Integration tolerance, history samples, the work budget (``max_work``: what the search
        does and returns depends on the inputs only, on any machine), the wall-clock guard
        (``time_limit``) and the tuning constants; default ``SearchSettings()``.

    Returns
    -------
    TransferResult
        The fastest verified extremal, or a failed result that says what was tried (status
        ``TIME_LIMIT`` when the wall-clock guard fired).

    Raises
    ------
    esail.errors.InputError
        If an input is out of range, or ``effort`` or ``model`` unknown.
    """
    t_start = time.perf_counter()
    r0, r1, a_c, theta1 = _check_inputs(r0, r1, a_c, theta1)
    if effort not in EFFORTS:
        raise InputError(f"effort = {effort!r}: unknown; valid values are {', '.join(EFFORTS)}")
    if alpha_max is not None:
        alpha_max = check_range("alpha_max", alpha_max, 0.0, 0.5 * math.pi, lo_open=True, hi_open=True,
                                unit="rad")
    st = DEFAULT_SETTINGS if settings is None else settings
    if not isinstance(st, SearchSettings):
        raise InputError(f"settings = {settings!r}: must be a SearchSettings")
    law, a_model = law_for(model, alpha_max=alpha_max, a_c=None)
    if a_model is not None and a_model != a_c:
        raise InputError(f"a_c = {a_c!r}: differs from the model's a_c = {a_model!r} m/s^2")
    meter = WorkMeter(st.max_work, st.time_limit)
    sc = st.scales
    s = Search(law, law.name, r0 / sc.length, r1 / sc.length, thrust_scale_nd(a_c, law.exponent, sc), st, meter)
    req = Request(r0, r1, a_c, theta1, moving_target, t_start)
    try:
        _search(s, seeds(guess), effort, theta1, moving_target)
    except SearchTimeout as exc:
        return timeout_result(s, req, exc)
    return dataclasses.replace(build_result(s, req), work=meter.spent)


def _search(s: Search, guesses: list[Seed], effort: str, theta1: float | None, moving_target: bool) -> None:
    """The strategy (see the module docstring), filling ``s``."""
    plan = s.settings.effort(effort)
    limit = s.budget
    for seed in guesses:
        from_seed(s, seed)
    if not (s.found or s.found_multi) or plan.exhaustive:
        cold_start(s, plan, limit)
    elif plan.beside_guess:    # competing extremals: two cheap cold starts beside the neighbour
        cold_start(s, s.settings.effort("neighbour"), limit)
    if theta1 is None:
        return
    if not s.found and s.found_multi:
        # the free-angle optimum has singular arcs: direct collocation continued in the goal
        # from it, then the multi-arc shooting on the structure it shows
        t_min = min(f.tof for f in s.found_multi)
        free = next(f for f in s.found_multi if f.tof == t_min)
        s.found_multi.clear()
        fixed_angle(s, None, theta1, moving_target, limit, free_history=multiarc_history(s, free.check))
    if s.found:
        z_free = s.fastest().z
        s.found.clear()
        fixed_angle(s, z_free, theta1, moving_target, limit)
