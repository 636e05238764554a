"""3-D minimum-time transfers: the cold start, the continuation and the result.

:func:`min_time_transfer_3d` takes SI boundary conditions (:mod:`.boundary`, or plain
:class:`~.orbits.Orbit` objects) and returns a :class:`~.results.SpatialTransferResult`;
non-convergence is a result. The search, all counted in integration work:

* orbit to orbit: the problem is solved in the departure orbit's perifocal frame (the
  dynamics and every law are invariant under rotations). A homotopy from the coplanar circular
  problem deforms the arrival orbit into the real one (relative inclination, then both
  eccentricities), each step started from the last by secant prediction, halved on failure.
  The coplanar start is the planar solver's extremal (:func:`esail.transfer.min_time_transfer`),
  rotated so that its departure sits at a trial phase; when both orbits have the same size (a
  pure plane change, where the coplanar problem is empty) the start is the two-burn plane
  change instead: thrust arcs centred on the two nodes, half a revolution apart so that the
  radial component of the E-sail thrust cancels in the eccentricity.
* rendezvous, fixed points and escapes: :mod:`.escape` and the guess the caller gives.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from typing import Any, Callable

import numpy as np

from ...constants import AU
from ...errors import InputError, check_range
from ...scales import HELIO
from ..hamiltonian import thrust_scale_nd
from ..results import Attempt, TransferStatus
from ..shooting import lm_solve
from ..work import SearchTimeout, WorkMeter
from .boundary import EscapeGoal, OrbitArrival, OrbitDeparture, check_goal
from .laws import SpatialLaw, spatial_law
from .orbit_search import plane_change_budget
from .orbits import Orbit
from .polish import direct_polish, polishable, unconfirmed
from .rendezvous import is_moving_target
from .results import SpatialTransferResult
from .shooting import SpatialProblem, newton_solve
from .verify import build_result
from .waiting import longer_than_waiting

__all__ = ["min_time_transfer_3d", "relative_elements", "default_guard"]

DEFAULT_MAX_WORK = 2.0e7      # integration steps x systems: ~20-60 s of shooting on one core
DEFAULT_TIME_LIMIT = 1800.0   # s, the outer wall-clock guard only: the least default_guard gives
#: The default guard's allowance [s of wall time a work unit]: measured, a long plane change took 6.1e-5
#: (90 deg at 0.5 mm/s^2: 3.75e7 units, 2297 s at load 2-3), so about three times that.
GUARD_PER_WORK = 1.8e-4
TOL = 1e-10


def default_guard(max_work: float) -> float:
    """The default outer wall-clock guard [s] of a search with budget ``max_work`` [work units]:
    :data:`GUARD_PER_WORK` a unit (3600 s for the default 2e7), at least :data:`DEFAULT_TIME_LIMIT`, so a
    grown plane-change budget gets a guard grown alike (90 deg at 0.5 mm/s^2: 3.75e7 units in 2297 s of
    wall time at load 2-3, past a fixed 1800-s guard).

    Parameters
    ----------
    max_work : float
        The search budget [work units].

    Returns
    -------
    float
        The guard [s].
    """
    return max(DEFAULT_TIME_LIMIT, GUARD_PER_WORK * max_work)


def relative_elements(departure: Orbit, arrival: Orbit) -> tuple[np.ndarray, Orbit, Orbit]:
    """The rotation Q (ecliptic <- departure perifocal) and both orbits in the departure's
    perifocal frame (the departure then has i = node = perihelion argument = 0).

    Parameters
    ----------
    departure, arrival : Orbit
        The orbits (ecliptic).

    Returns
    -------
    tuple
        (Q (3, 3), departure in its frame, arrival in that frame).
    """
    Q = departure.frame()
    R = Q.T @ arrival.frame()
    i = math.acos(max(-1.0, min(1.0, R[2, 2])))
    if math.sin(i) > 1e-12:
        node = math.atan2(R[0, 2], -R[1, 2])
        argp = math.atan2(R[2, 0], R[2, 1])
    else:
        node, argp = 0.0, math.atan2(R[1, 0], R[0, 0])
    return Q, Orbit(departure.a, departure.e), Orbit(arrival.a, arrival.e, i, node, argp)


def _as_boundaries(departure: Any, arrival: Any) -> tuple[Any, Any]:
    if isinstance(departure, Orbit):
        departure = OrbitDeparture(departure)
    if isinstance(arrival, Orbit):
        arrival = OrbitArrival(arrival)
    check_goal(departure, arrival)
    return departure, arrival


def min_time_transfer_3d(departure: Any, arrival: Any, a_c: float, model: Any = "refined", *,
                         alpha_max: float | None = None, guess: Any = None, max_work: float | None = None,
                         time_limit: float | None = None, samples: int = 801) -> SpatialTransferResult:
    """Minimum-time 3-D transfer of a sail by the indirect method, cold-started.

    Parameters
    ----------
    departure : Orbit, OrbitDeparture or StateDeparture
        Where the sail leaves (an Orbit: free phase).
    arrival : Orbit, OrbitArrival, TargetArrival or EscapeGoal
        Where it must arrive (an Orbit: free phase).
    a_c : float
        Characteristic acceleration [m/s^2], in (0, 0.01].
    model : str or ThrustModel
        "refined" (default), "circle", "classical", "radial", "photon", or an instance.
    alpha_max : float or None
        The classical model's cone limit [rad].
    guess : SpatialTransferResult, TransferResult, sequence or None
        A converged neighbour's result (or its canonical unknowns ``z``) to start from; for
        coplanar circles also the planar solver's :class:`~esail.transfer.TransferResult`.
    max_work : float or None
        The search budget in integration work (steps times systems), the same answer on any machine;
        None: :data:`DEFAULT_MAX_WORK`, more for a long pure plane change (:func:`.plane_change_budget`).
    time_limit : float or None
        The outer wall-clock guard [s]; the result says so when it fires. None: grown with the budget
        (:func:`default_guard`).
    samples : int
        Samples of the history.

    Returns
    -------
    SpatialTransferResult
        The transfer; ``success`` False (with the reason) when no start converged. An
        :class:`~.boundary.EscapeGoal` whose ``min_radius`` lies inside the departure orbit is a
        state constraint: it is solved by :func:`~.escape_bounded.bounded_escape` (the multi-arc
        indirect method seeded by collocation; circular departures, refined and classical models)
        and comes back in this shape, ``solver`` naming it.

    Raises
    ------
    InputError
        For out-of-range inputs, an escape radius inside the departure orbit, or identical
        departure and arrival orbits.
    """
    check_range("a_c", a_c, 0.0, 0.01, lo_open=True, unit="m/s^2")
    departure, arrival = _as_boundaries(departure, arrival)
    law, a_c = spatial_law(model, alpha_max, a_c)
    a_nd = thrust_scale_nd(a_c, law.exponent, HELIO)
    max_work = plane_change_budget(law, a_nd, departure, arrival, DEFAULT_MAX_WORK) if max_work is None else max_work
    check_range("max_work", max_work, 1.0, lo_open=True)
    time_limit = default_guard(max_work) if time_limit is None else time_limit
    meter = WorkMeter(max_work, time_limit)
    name, t0 = (model if isinstance(model, str) else model.name), time.perf_counter()
    attempts: list[Attempt] = []
    others: list = []           # a plane change's other verified crossings, for the second opinion
    from .escape_route import bounded_transfer, is_bounded_escape
    if is_bounded_escape(departure, arrival):    # a state constraint: the multi-arc method
        res = bounded_transfer(law, a_c, name, departure, arrival, max_work=max_work, time_limit=time_limit)
        return replace(res, seconds=time.perf_counter() - t0)
    try:
        found = _search(law, a_nd, departure, arrival, guess, meter, attempts, others)
    except SearchTimeout as exc:
        found = None
        attempts.append(Attempt("wall-clock guard", False, False, math.inf, math.nan, 0, str(exc)))
    res = build_result(found, law, a_c, name, departure, arrival, attempts, meter, time.perf_counter() - t0, samples)
    spent = meter.spent > meter.max_work or res.status == TransferStatus.TIME_LIMIT      # a budget is a result
    if guess is None and polishable(law, departure, arrival) and (res.success or not spent):   # second opinion, rescue
        shorter = direct_polish(res, law, a_nd, model, alpha_max, departure, arrival, meter, attempts, others)
        res = (build_result(shorter, law, a_c, name, departure, arrival, attempts, meter, time.perf_counter() - t0,
                            samples) if shorter else replace(res, attempts=tuple(attempts), work=meter.spent,
                                                             seconds=time.perf_counter() - t0))
        if res.success:
            res = replace(res, message=res.message + unconfirmed(attempts, res.tof))
    if res.success and is_moving_target(arrival):      # the cold start recorded its waiting bound
        res = replace(res, message=res.message + longer_than_waiting(attempts, res.tof))
    if res.success and isinstance(arrival, EscapeGoal) and arrival.min_radius is None:
        res = replace(res, message=f"{res.message}: a local extremal, never inside {res.min_radius / AU:.4g} au; "
                      "without a bound on the solar distance an escape may have no minimum (to 100 au it has "
                      "none: docs/transfer.md, 'Escapes to 100 au'), so give min_radius, the tethers' limit")
    return res


# --------------------------------------------------------------------------------------------
# The search
# --------------------------------------------------------------------------------------------


def _search(law: SpatialLaw, a_nd: float, departure: Any, arrival: Any, guess: Any, meter: WorkMeter,
            attempts: list[Attempt],
            others: list | None = None) -> tuple[SpatialProblem, np.ndarray, np.ndarray] | None:
    """(problem, z, Q) of the first verified extremal, or None; a plane change's other verified
    extremals are appended to ``others`` as (problem, z, Q)."""
    planar = guess if hasattr(guess, "seed") else None      # a planar TransferResult
    z_guess = None if guess is None or planar is not None else np.asarray(getattr(guess, "z", guess), dtype=float)
    if isinstance(arrival, OrbitArrival) and law.planar is not None and law.transverse_max == 0.0:
        attempts.append(Attempt("reachability", False, False, math.inf, math.nan, 0,
                                "a purely radial thrust keeps the angular momentum: no other orbit is reachable"))
        return None
    if isinstance(departure, OrbitDeparture) and isinstance(arrival, OrbitArrival) and departure.nu is None:
        return _orbit_to_orbit(law, a_nd, departure, arrival, meter, attempts, z_guess, planar, others)
    from .escape import search_other
    from .rendezvous import as_state_departure, is_moving_target, moving_target_search

    if is_moving_target(arrival) and as_state_departure(departure):
        if z_guess is not None:     # a neighbouring date's extremal; the cold start when it fails
            prob = SpatialProblem(law, a_nd, departure, arrival, meter=meter)
            z = _try(prob, z_guess, "the guess given", attempts, newton_first=True)
            if z is not None:
                return prob, z, np.eye(3)
        return moving_target_search(law, a_nd, departure, arrival, meter, attempts)
    return search_other(law, a_nd, departure, arrival, meter, attempts, z_guess)


def _try(prob: SpatialProblem, z0: np.ndarray, label: str, attempts: list[Attempt],
         max_iter: int = 80, newton_first: bool = False) -> np.ndarray | None:
    """LM from z0; the converged and accepted unknowns, or None (recorded as an attempt)."""
    from .verify import accept

    s = _solve(prob, z0, max_iter, newton_first)
    ok, note = accept(prob, s.z) if s.success else (False, s.message)
    tof = math.exp(s.z[prob.nd + 6]) * HELIO.time if s.success else math.nan
    attempts.append(Attempt(label, s.success, ok, s.residual, tof, s.iterations, note if not ok else "verified"))
    return s.z if ok else None


def _solve(prob: SpatialProblem, z0: np.ndarray, max_iter: int, newton_first: bool = False) -> Any:
    """Levenberg-Marquardt from z0; with ``newton_first`` (a start near the root: a continuation
    step) Newton first (:func:`.shooting.newton_solve`) and LM from z0 only if Newton fails."""
    from types import SimpleNamespace

    if newton_first:
        ok, z, norm, it = newton_solve(prob, z0, TOL)
        if ok:
            return SimpleNamespace(success=True, z=z, residual=norm, iterations=it, message="converged")
    return lm_solve(prob, z0, tol=TOL, max_iter=max_iter, max_step=prob.max_step,
                    work_limit=prob.meter.max_work if prob.meter else math.inf)


def _orbit_to_orbit(law: SpatialLaw, a_nd: float, departure: OrbitDeparture, arrival: OrbitArrival,
                    meter: WorkMeter, attempts: list[Attempt], z_guess: np.ndarray | None,
                    planar: Any = None,
                    others: list | None = None) -> tuple[SpatialProblem, np.ndarray, np.ndarray] | None:
    """Free phase at both ends, solved in the departure's perifocal frame (a guess's ``z`` is in
    that frame too); a plane change's other verified crossings go to ``others``."""
    Q, dep, arr = relative_elements(departure.orbit, arrival.orbit)
    if (abs(arr.a / dep.a - 1.0) < 1e-9 and arr.e == dep.e == 0.0 and arr.i < 1e-9):
        raise InputError("arrival: the departure and arrival orbits coincide (nothing to transfer)")

    def make(incl: float, ecc_s: float, acc: float = a_nd) -> SpatialProblem:
        d = OrbitDeparture(Orbit(dep.a, ecc_s * dep.e))
        a = OrbitArrival(Orbit(arr.a, ecc_s * arr.e, incl, arr.raan, arr.argp))
        return SpatialProblem(law, acc, d, a, meter=meter)

    if z_guess is not None:
        z = _try(make(arr.i, 1.0), z_guess, "the guess given", attempts)
        if z is not None:
            return make(arr.i, 1.0), z, Q
    if arr.i < 1e-12 and dep.e == 0.0 and arr.e == 0.0:
        return _coplanar_circles(law, a_nd, dep, arr, meter, attempts, Q, planar)
    if dep.e == 0.0 and arr.e == 0.0 and abs(arr.a / dep.a - 1.0) < 1e-12:
        from .orbit_search import plane_change_search

        found = plane_change_search(law, a_nd, arr, meter, attempts, make(arr.i, 1.0))
        if found:
            t1, label, z = found[0]
            if others is not None:
                others.extend((make(arr.i, 1.0), zk, Q) for _t, _l, zk in found[1:])
            attempts.append(Attempt(f"{label} (the shortest of {len(found)})", True, True, 0.0, t1 * HELIO.time, 0,
                                    "verified"))
            return make(arr.i, 1.0), z, Q
    same_size = abs(arr.a / dep.a - 1.0) < 0.03
    best = None
    for label, z_start, i_start, a_start in _starts(law, a_nd, dep, arr, same_size, meter, attempts):
        z = z_start
        if a_start != a_nd:     # down in log a_c (a many-revolution spiral from a shorter one)
            z = _follow(lambda s: make(i_start, 0.0, a_start * (a_nd / a_start) ** s), z, label + ", then a_c",
                        attempts, meter)
        if z is not None and i_start != arr.i:
            z = _follow(lambda s: make(i_start + s * (arr.i - i_start), 0.0), z, label, attempts, meter)
        if z is None:
            continue
        if dep.e or arr.e:
            z = _follow(lambda s: make(arr.i, s), z, label + ", then the eccentricities", attempts, meter)
            if z is None:
                continue
        if same_size:       # the plane-change starts come shortest first: the first verified one
            return make(arr.i, 1.0), z, Q
        # the released phases reach different extremals (measured: Earth to Mars's mean orbit,
        # 575 and 463 days): every one is carried through and the shortest kept
        if best is None or z[7] < best[7]:
            best = z
    return None if best is None else (make(arr.i, 1.0), best, Q)


def _coplanar_circles(law: SpatialLaw, a_nd: float, dep: Orbit, arr: Orbit, meter: WorkMeter,
                      attempts: list[Attempt], Q: np.ndarray,
                      planar: Any = None) -> tuple[SpatialProblem, np.ndarray, np.ndarray] | None:
    """Coplanar circles: every departure phase is equivalent, so the phase is fixed at 0 (the
    free-phase problem is singular there) and the start is the coplanar seed (the planar
    solver's result ``planar`` when the caller has it)."""
    from .starts import coplanar_seed, _turns

    seed = coplanar_seed(law, a_nd, dep.a, arr.a, meter, attempts, planar)
    if seed is None:
        return None
    lam0, t1 = seed
    prob = SpatialProblem(law, a_nd, OrbitDeparture(dep, nu=0.0), OrbitArrival(arr), meter=meter)
    z = _try(prob, np.concatenate([lam0, [math.log(t1), _turns(prob, lam0, t1) - arr.argp]]),
             "the coplanar seed", attempts)
    return None if z is None else (prob, z, Q)


def _starts(law: SpatialLaw, a_nd: float, dep: Orbit, arr: Orbit, same_size: bool, meter: WorkMeter,
            attempts: list[Attempt]):
    """(label, z at the start of the inclination homotopy, its inclination), lazily."""
    from .starts import plane_change_starts, planar_seed_starts

    if same_size:
        yield from plane_change_starts(law, a_nd, dep, arr, meter, attempts)
    else:
        yield from planar_seed_starts(law, a_nd, dep, arr, meter, attempts)


def _follow(make: Callable[[float], SpatialProblem], z0: np.ndarray, label: str, attempts: list[Attempt],
            meter: WorkMeter, min_step: float = 1.0 / 512.0) -> np.ndarray | None:
    """Continue the solution ``z0`` of make(0) to make(1): steps grown by 1.5 on success, halved on
    failure, each started by secant prediction from the last two solutions."""
    from .verify import accept

    s_cur, z_cur, prev = 0.0, np.asarray(z0, float), None
    h, steps = 1.0, 0
    while s_cur < 1.0:
        if meter.spent > meter.max_work:
            attempts.append(Attempt(label, False, False, math.inf, math.nan, steps, "work budget spent"))
            return None
        s_new = min(1.0, s_cur + h)
        pred = z_cur if prev is None else z_cur + (z_cur - prev[1]) * (s_new - s_cur) / (s_cur - prev[0])
        prob = make(s_new)
        res = _solve(prob, pred, 40, newton_first=True)
        steps += 1
        verdict = accept(prob, res.z) if res.success and s_new >= 1.0 else (res.success, "")
        if verdict[0]:
            prev = (s_cur, z_cur)
            s_cur, z_cur = s_new, res.z
            h = min(1.0 - s_cur, h * 1.5) if s_cur < 1.0 else h
        else:
            h *= 0.5
            if h < min_step:
                why = f" (last: {verdict[1]})" if verdict[1] else ""
                attempts.append(Attempt(label, False, False, res.residual, math.nan, steps,
                                        f"continuation stalled at {s_cur:.4f} of the way{why}"))
                return None
    attempts.append(Attempt(label, True, True, 0.0, math.exp(z_cur[prob.nd + 6]) * HELIO.time, steps, "verified"))
    return z_cur
