"""A second opinion on an orbit-to-orbit extremal: the direct method from it, and the indirect
method again from the direct optimum where that is shorter.

The indirect cold start carries each of its starts' released phases through continuations in
the inclination and the eccentricities, and keeps the shortest extremal; a continuation can end
on another family than the minimum (measured, refined model at 1 mm/s^2, Earth's circularised
mean orbit to Mars's mean orbit: 575.32 days, where the collocation started from that extremal
reaches 464.5 days on 101 nodes, and the one from the crude guess 462.7). Started from the
extremal, IPOPT may leave such a local family (the NLP has no costates to hold it there), and
from the crude guess it finds its own; each optimum that is shorter seeds the indirect method
again. (The optimum from the extremal, 464.5 days, has no extremal near it that Newton reaches
from either seed: |F| stalls at 2e-4; the crude guess's gives 462.0229 days, verified.)

The seed of the costates comes from the collocation's control: for the refined model the
thrust-control vector lies along the primer (nu* = delta, Quarta & Mengali 2016, Eq. 38 with
the circle form), so lam_v(t0) = e(t0) (the normalisation |lam_v(t0)| = 1). With lam_v = p e,
the costate equation lam_r = -d(lam_v)/dt gives lam_r(t0) = -(p' e + e') at t0; e' is the
slope of the collocation's control at the departure, and p' follows from the departure's
transversality condition lam(t0) . dx0/dnu0 = 0 (a linear equation in p'). Measured on the case
above: from the 462.7-day collocation this seed does not converge (|F| 0.08), but the seed
from the collocation's multipliers (:func:`seed_from_costates`, a discrete adjoint) does, to a
verified extremal of 462.0229 days; both seeds are tried, multipliers first.

A pure plane change over more than :data:`PLANE_CHANGE_PERIODS_MAX` periods is too long for those
seeds and meshes (60 deg at 1 mm/s^2: the homotopy from the 401-node optimum stalls at s = 0.064),
but its shorter family is reached from a less inclined one: the neighbour's cold start takes
the second opinion where it works, and its extremal is continued in the inclination to the
target's (:func:`_from_neighbour`). The crude guess's collocation is still taken (refined on
nodes sized by the revolutions), so that a shorter optimum the extremal does not reach is told.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from ...constants import DAY
from ...scales import HELIO
from ..results import Attempt
from .boundary import OrbitArrival, OrbitDeparture, orbit_state_nd
from .laws import SpatialLaw
from .shooting import SpatialProblem

__all__ = ["SHORTER", "polishable", "direct_polish", "seed_from_direct", "seed_from_costates", "COLLOCATIONS",
           "PLANE_CHANGE_PERIODS", "PLANE_CHANGE_PERIODS_MAX", "REFINE", "unconfirmed", "NEIGHBOUR_PERIODS",
           "REFINE_PER_PERIOD", "PLANE_CHANGE_PERIODS_TOP", "NEIGHBOUR_PERIODS_TOP", "OTHER_CROSSINGS", "OTHERS_SPAN"]

#: The relative margin by which the collocation's optimum must be shorter to be re-solved.
SHORTER = 1e-4
#: The collocations of the second opinion: (where from, nodes, IPOPT iterations at most). From the
#: extremal on 201 nodes: on 101, Earth to Mercury's plane and size wandered for 1167 iterations
#: (234 s at load 4) to a 1048-day optimum, on 201 it agreed in 35 (1.9 s). From the crude guess
#: a capped budget: on the Mercury row it failed after IPOPT's default 3000 (133 s); on Mars's mean
#: orbit it converges in 494.
COLLOCATIONS = (("from the extremal", 201, 300), ("from the crude guess", 101, 800))
#: A pure plane change (same size, free phases) gets the second opinion only once it lasts this
#: many departure periods: there the cold start walks families in the
#: arrival anomaly and may cross on a local one (measured, 1 au inclined 30 deg at 1 mm/s^2: the
#: walk's 1183.99 days against 1055.32 through the collocation); a shorter one is a single
#: revolution, where the cold start and the collocation agree (10 deg: 3.7e-7).
PLANE_CHANGE_PERIODS = 1.5
#: ... and at most this many: the meshes of :data:`COLLOCATIONS` and :data:`REFINE` resolve a few
#: revolutions only (201 nodes were 1.4 % long over three), and a coarse optimum's mesh error
#: could pass for a shorter family.
PLANE_CHANGE_PERIODS_MAX = 6.0
#: Where a shorter collocation's seeds do not converge, it is refined on this many nodes (from
#: itself, IPOPT iterations at most) and seeds again: 201 nodes over three revolutions of a plane
#: change were 1.4 % long (1070.57 against 1055.32 days), too far for Newton. Plane changes only
#: until session 12; then Earth to Mars's mean orbit, whose cold start now ends on a 575.32-day
#: extremal, needed it too: the crude 101-node optimum (463.86 days) seeds nothing (|F| 0.067), its
#: 401-node refinement (462.19) seeds the 462.02-day extremal.
REFINE = (401, 400)
#: A longer plane change is not collocated from its extremal (the meshes above are coarse there);
#: instead the cold start of a neighbour, inclined to last about this many of the walk's periods
#: (its flight time taken as proportional to the plane change), gets the second opinion, and its
#: extremal is continued in the inclination to the target's. Measured, 1 au at 1 mm/s^2: from the
#: verified 45-deg extremal (1538.34 days) continuation reaches 60 deg at 1948.61 days (the walk's
#: 2372.73; 4.7e5 work units, 7.8 s) and from there 90 deg at 2535.36 (the walk's 3129.48; 4.1e5,
#: 5.1 s); the collocations started from them agree to 3.3e-5 (60 deg, 401 nodes). In the cold
#: start: 60 deg takes the neighbour at 45.26 deg (1546.50 days) to 1948.61; 90 deg takes 51.47
#: deg, whose own second opinion fails (its walk's 2097.02 days stands, the collocation 1708.51),
#: and the walk's 3129.48 stands with the note (the 601-node collocation: 2458.70 days); a chain
#: through 60 deg reached 1948.61 there but spent the budget before the continuation (2.04e7).
NEIGHBOUR_PERIODS = 4.9
#: ... and none beyond this many periods (measured up to 8.6: 90 deg at 1 mm/s^2; a continuation
#: over more than twice the neighbour's inclination is untried).
PLANE_CHANGE_PERIODS_TOP = 12.0
#: ... and the neighbour only up to this many (beyond, only the crude guess's collocation, for the
#: message): at 90 deg and 1 mm/s^2 (8.6 periods) the neighbour's cold start and continuation cost
#: 1.33e7 work units and 600 s of CPU and gave nothing shorter.
NEIGHBOUR_PERIODS_TOP = 7.5
#: The crude guess's collocation of a longer plane change is refined on this many nodes per
#: departure period of the walk's extremal (at least :data:`REFINE`'s): 60 deg at 1 mm/s^2 (6.5
#: periods) gave 1922.39 days on 401 nodes, 1920.77 on 601.
REFINE_PER_PERIOD = 70
#: A plane change's walk may cross the target on several families; the collocation (as
#: :data:`COLLOCATIONS`' first) also starts from up to this many of its other verified crossings,
#: shortest first, those within :data:`OTHERS_SPAN` of the returned one. Measured, 1 au inclined
#: 30 deg at 1 mm/s^2 (session 13): the walk crosses at 1083.23, 1183.99, 1184.38 and 1221.86
#: days; from the 1083.23-day extremal the collocation stays at 1083.29, from the 1184.38-day one
#: it reaches 1068.70 on 201 nodes and 1055.32 on 401, whose seed is the verified 1055.32-day
#: extremal (the crude guess's collocation gives 1076.48).
OTHER_CROSSINGS = 3
#: ... and longer than the returned crossing by at most this fraction.
OTHERS_SPAN = 0.15


def polishable(law: SpatialLaw, departure: Any, arrival: Any) -> bool:
    """Whether an extremal of this problem gets the direct second opinion: orbit to orbit with
    free phases that changes the size, or a pure plane change (the long ones only: see
    :func:`direct_polish`); not coplanar circles (their own search), and for the refined law only
    (whose control gives the primer).

    Parameters
    ----------
    law : SpatialLaw
        The law.
    departure, arrival : object
        The boundary conditions.

    Returns
    -------
    bool
        True where :func:`direct_polish` applies.
    """
    if not (isinstance(departure, OrbitDeparture) and isinstance(arrival, OrbitArrival) and departure.nu is None):
        return False
    if law.planar is None or law.planar.name != "refined":
        return False
    dep, arr = departure.orbit, arrival.orbit
    coplanar = float(dep.normal @ arr.normal) > 1.0 - 1e-12
    circles = dep.e == 0.0 and arr.e == 0.0
    return (abs(arr.a / dep.a - 1.0) >= 0.03 or _plane_change(departure, arrival)) and not (coplanar and circles)


def _plane_change(departure: OrbitDeparture, arrival: OrbitArrival) -> bool:
    """Whether the transfer is a pure plane change: circles of one size in different planes."""
    dep, arr = departure.orbit, arrival.orbit
    return (dep.e == 0.0 and arr.e == 0.0 and abs(arr.a / dep.a - 1.0) < 1e-9
            and float(dep.normal @ arr.normal) <= 1.0 - 1e-12)


def seed_from_direct(prob: SpatialProblem, direct: Any) -> np.ndarray:
    """The unknowns (nu0, lam0, ln t1, nu1) of ``prob`` seeded from a collocation (module notes).

    Parameters
    ----------
    prob : SpatialProblem
        The orbit-to-orbit problem (ecliptic frame, free phases).
    direct : DirectResult3D
        A successful collocation of the same problem (refined model).

    Returns
    -------
    numpy.ndarray
        The seed.
    """
    tn = np.asarray(direct.t) / HELIO.time
    e = np.asarray(direct.direction, dtype=float)
    e = e / np.linalg.norm(e, axis=1)[:, None]
    k = min(5, tn.size)
    slope = np.polyfit(tn[:k], e[:k], 2)[1]          # de/dt at t0 (quadratic through the first nodes)
    e0 = e[0]
    d1 = orbit_state_nd(prob.departure.orbit, direct.nu0, 1)
    p_dot = (e0 @ d1[3:] - slope @ d1[:3]) / (e0 @ d1[:3])
    lam_r = -(p_dot * e0 + slope)
    return np.concatenate([[direct.nu0], lam_r, e0, [math.log(direct.tof / HELIO.time)], [direct.nu1]])


def seed_from_costates(prob: SpatialProblem, direct: Any) -> np.ndarray | None:
    """The unknowns of ``prob`` seeded from the collocation's defect multipliers (its discrete
    costates), extrapolated from the first two segments' midpoints to the departure and scaled
    to |lam_v(t0)| = 1 with the primer along the control; None without multipliers.

    Parameters
    ----------
    prob : SpatialProblem
        The orbit-to-orbit problem (ecliptic frame, free phases).
    direct : DirectResult3D
        A successful collocation of the same problem.

    Returns
    -------
    numpy.ndarray or None
        The seed.
    """
    mu = np.asarray(direct.costates_nd, dtype=float)
    if mu.ndim != 2 or mu.shape[1] < 2 or not np.all(np.isfinite(mu[:, :2])):
        return None
    t = np.asarray(direct.t) / HELIO.time
    mid = 0.5 * (t[:-1] + t[1:])
    lam0 = mu[:, 0] - (mu[:, 1] - mu[:, 0]) * mid[0] / (mid[1] - mid[0])
    norm = np.linalg.norm(lam0[3:])
    if not norm > 0.0:
        return None
    lam0 = lam0 / norm
    if lam0[3:] @ np.asarray(direct.direction[0], dtype=float) < 0.0:
        lam0 = -lam0
    return np.concatenate([[direct.nu0][:prob.nd], lam0, [math.log(direct.tof / HELIO.time)], [direct.nu1][:prob.na]])


def direct_polish(res: Any, law: SpatialLaw, a_nd: float, model: Any, alpha_max: float | None,
                  departure: OrbitDeparture, arrival: OrbitArrival, meter: Any, attempts: list[Attempt],
                  others: list | None = None) -> tuple[SpatialProblem, np.ndarray, np.ndarray] | None:
    """The indirect extremal from the collocation's optimum, started from ``res`` and from the
    crude guess, where one is shorter than ``res`` by more than :data:`SHORTER` and its seed
    converges to a verified extremal; None otherwise (``res`` stands). Where the cold start
    found nothing (``res`` not a success), the crude guess's collocation is the rescue. A shorter
    collocation whose seeds fail is refined on :data:`REFINE` nodes and seeds again. A pure plane
    change takes it only when it converged and lasts :data:`PLANE_CHANGE_PERIODS` to
    :data:`PLANE_CHANGE_PERIODS_TOP` periods; beyond :data:`PLANE_CHANGE_PERIODS_MAX` periods a less
    inclined neighbour's extremal is continued to it first (up to :data:`NEIGHBOUR_PERIODS_TOP`
    periods), the collocation from the extremal is skipped, the refinement's nodes grow with the
    periods (:data:`REFINE_PER_PERIOD`) and its seeds get no homotopy.

    Parameters
    ----------
    res : SpatialTransferResult
        The result of the cold start (verified, or not: then only the crude guess is tried).
    law : SpatialLaw
        The law.
    a_nd : float
        a_c r_E^n, canonical.
    model : str or ThrustModel
        The model (for the collocation).
    alpha_max : float or None
        The classical cone limit (unused by the refined law).
    departure, arrival : OrbitDeparture, OrbitArrival
        The boundary conditions (ecliptic).
    meter : WorkMeter
        The work meter.
    attempts : list of Attempt
        Appended with the collocation and the re-solve.
    others : list or None
        The walk's other verified crossings, (problem, z, Q), collocated too where the plane change
        is not a long one (:data:`OTHER_CROSSINGS`).

    Returns
    -------
    tuple or None
        (problem, z, identity) of the shorter verified extremal, or None.
    """
    from . import direct as dm
    from .verify import build_result

    if not dm.available():
        return None
    plane = _plane_change(departure, arrival)
    periods = res.tof / departure.orbit.period if res.success else 0.0
    if plane and not (res.success and PLANE_CHANGE_PERIODS <= periods <= PLANE_CHANGE_PERIODS_TOP):
        return None
    long_plane = plane and periods > PLANE_CHANGE_PERIODS_MAX
    prob, best = SpatialProblem(law, a_nd, departure, arrival, meter=meter), None
    t_best = res.tof if res.success else math.inf
    if long_plane and periods <= NEIGHBOUR_PERIODS_TOP:
        best = _from_neighbour(res, prob, model, alpha_max, periods, attempts)
        t_best = t_best if best is None else prob.split(best)[2] * HELIO.time
    refine = (max(REFINE[0], 1 + 10 * round(REFINE_PER_PERIOD * periods / 10)), REFINE[1]) if long_plane else REFINE

    def collocate(where: str, guess: Any, nodes: int, iterations: int) -> Any:
        d = dm.direct_transfer_3d(departure, arrival, res.a_c, model, alpha_max=alpha_max, guess=guess,
                                  options=dm.DirectOptions3D(nodes=nodes, max_iter=iterations, warm_start="loose"))
        shorter = d.success and d.tof < t_best * (1.0 - SHORTER)
        note = f"{d.message}; {d.tof_days:.6g} days" if d.success else d.message
        attempts.append(Attempt(f"collocation {where}", d.success, False, 0.0 if d.success else math.inf, d.tof, 0,
                                note + ("" if not d.success else ", shorter: re-solved from it" if shorter else
                                        ", not shorter")))
        return d if shorter else None

    for where, nodes, iterations, found in _starts(res, others if plane and not long_plane else None, long_plane):
        guess = res if where == "from the extremal" else None if found is None else \
            build_result(found, law, res.a_c, res.model, departure, arrival, [], meter, 0.0, 801)
        d = collocate(where, guess, nodes, iterations)
        z = None if d is None else _reseed(prob, d, where, attempts, t_best)
        if z is None and d is not None:
            d = collocate(f"{where}, refined on {refine[0]} nodes", d, *refine)
            z = None if d is None else _reseed(prob, d, f"{where}, refined", attempts, t_best,
                                               homotopy=not long_plane)
        if z is not None:
            best, t_best = z, prob.split(z)[2] * HELIO.time
    return None if best is None else (prob, best, np.eye(3))


def _starts(res: Any, others: list | None, long_plane: bool) -> list[tuple[str, int, int, tuple | None]]:
    """The second opinion's collocations: (where from, nodes, iterations, the other crossing's
    (problem, z, Q) or None), :data:`COLLOCATIONS` (not from the extremal where the cold start
    failed or the plane change is a long one) then :func:`_other_crossings`."""
    starts: list[tuple[str, int, int, tuple | None]] = [
        (w, n, it, None) for w, n, it in COLLOCATIONS
        if not (w == "from the extremal" and (not res.success or long_plane))]
    return starts + [(f"from the walk's crossing of {t / DAY:.6g} days", *COLLOCATIONS[0][1:], found)
                     for t, found in _other_crossings(res, others)]


def _other_crossings(res: Any, others: list | None) -> list[tuple[float, tuple]]:
    """(flight time [s], (problem, z, Q)) of up to :data:`OTHER_CROSSINGS` of ``others``, shortest
    first, longer than ``res`` by more than :data:`SHORTER` (and than each other) and by at most
    :data:`OTHERS_SPAN`."""
    if not others or not res.success:
        return []
    out: list[tuple[float, tuple]] = []
    for t, found in sorted(((f[0].split(f[1])[2] * HELIO.time, f) for f in others), key=lambda p: p[0]):
        last = out[-1][0] if out else res.tof
        if t > res.tof * (1.0 + OTHERS_SPAN) or len(out) == OTHER_CROSSINGS:
            break
        if t > last * (1.0 + SHORTER):
            out.append((t, found))
    return out


def _from_neighbour(res: Any, prob: SpatialProblem, model: Any, alpha_max: float | None, periods: float,
                    attempts: list[Attempt]) -> np.ndarray | None:
    """The verified extremal of a long plane change ``prob`` shorter than ``res``, continued in the
    inclination from the cold start of a less inclined neighbour (:data:`NEIGHBOUR_PERIODS`), or
    None. For a departure in the ecliptic only (the neighbour's orbit keeps the target's node)."""
    from .homotopy import march
    from .solve import min_time_transfer_3d

    dep, arr, meter = prob.departure.orbit, prob.arrival.orbit, prob.meter
    if dep.i != 0.0:
        return None
    incl = arr.i * NEIGHBOUR_PERIODS / periods
    left = meter.max_work - meter.spent
    if not left > 0.0:
        return None
    near = min_time_transfer_3d(dep, replace(arr, i=incl), res.a_c, model, alpha_max=alpha_max, max_work=left,
                                time_limit=max(meter.seconds_left(), 1.0), samples=3)
    meter.charge(near.work)
    label = f"the neighbour inclined {math.degrees(incl):.4g} deg"
    attempts.append(Attempt(f"{label} (cold start)", near.success, near.success, 0.0 if near.success else math.inf,
                            near.tof, 0, f"{near.message}; {near.tof_days:.6g} days" if near.success else near.message))
    if not near.success:
        return None

    def make(u: float) -> SpatialProblem:
        return replace(prob, arrival=replace(prob.arrival, orbit=replace(arr, i=incl + (arr.i - incl) * u)))

    z0 = np.asarray(near.z, dtype=float)
    F0 = make(0.0).evaluate(z0, jacobian=False)[0]
    if F0 is None or np.max(np.abs(F0)) > 1e-8:     # its unknowns are not posed in the ecliptic
        return None
    z = march(make, z0, f"{label}, continued in the inclination", attempts, meter, first=0.02, min_step=1e-4)
    if z is None or prob.split(z)[2] * HELIO.time >= res.tof * (1.0 - SHORTER):
        return None
    from .solve import _try

    return _try(prob, z, f"{label}, continued in the inclination: the target", attempts, newton_first=True)


def _reseed(prob: SpatialProblem, d: Any, where: str, attempts: list[Attempt], t_best: float,
            homotopy: bool = False) -> np.ndarray | None:
    """The verified extremal shorter than ``t_best`` [s] from a collocation's seeds (multipliers
    first, then control), or None; with ``homotopy``, where neither converges, each seed again
    through the Newton homotopy on the smoothed law (:func:`.newton_homotopy.newton_homotopy`)."""
    from .newton_homotopy import newton_homotopy
    from .solve import _try

    seeds = [(f"the collocation's optimum {where} (costates from {label})", z0) for label, z0 in
             (("its multipliers", seed_from_costates(prob, d)), ("its control", seed_from_direct(prob, d)))
             if z0 is not None]
    for through_homotopy in (False, True) if homotopy else (False,):
        for label, z0 in seeds:
            z = (newton_homotopy(prob, z0, label + ", homotopy", attempts, prob.meter) if through_homotopy
                 else _try(prob, z0, label, attempts))
            if z is not None and prob.split(z)[2] * HELIO.time < t_best:
                return z
    return None


def unconfirmed(attempts: list[Attempt], tof: float) -> str:
    """A note for the result's message where a collocation of the second opinion was shorter than
    the returned extremal by more than :data:`SHORTER` but no extremal converged from it ("" else).
    A collocation refined on :data:`REFINE` nodes counts by its refinement only (measured: at 90
    deg and 2 mm/s^2 the crude guess's 101-node optimum, 1104.33 days, is 1160.15 on 401 nodes,
    against the extremal's 1159.53: the coarse mesh's error, not a shorter family), and one from
    which an extremal was verified counts not at all (the NLP's optimum and the extremal's may
    differ: at 45 deg and 1 mm/s^2, 1532.46 against 1538.34 days, and the collocation from that
    extremal agrees with it to 5e-6).

    Parameters
    ----------
    attempts : list of Attempt
        The search's attempts.
    tof : float
        The returned extremal's flight time [s].

    Returns
    -------
    str
        The note (starting with "; "), or "".
    """
    def where(a: Attempt) -> str:       # "from the crude guess, refined on 401 nodes" -> "... , refined"
        return a.start.removeprefix("collocation ").removeprefix("the collocation's optimum ").split(" on ")[0] \
            .split(" (costates")[0]

    colloc = {where(a): a for a in attempts if a.start.startswith("collocation") and a.converged}
    solved = {where(a) for a in attempts if a.start.startswith("the collocation's optimum") and a.verified}
    short = [a.tof for w, a in colloc.items() if f"{w}, refined" not in colloc and w not in solved
             and a.tof < tof * (1 - SHORTER)]
    if not short:
        return ""
    t = min(short)
    return (f"; a collocation of the second opinion reached {t / DAY:.2f} days ({100 * (1 - t / tof):.1f} % shorter), "
            "from which no extremal converged: this extremal is a local one")
