"""Cold starts of the 3-D orbit-to-orbit search (in the departure orbit's perifocal frame).

Each generator yields ``(label, z, inclination)``: a verified solution of the circular problem
at that relative inclination, from which :func:`.solve._follow` continues to the real one.

* :func:`plane_change_starts` (both orbits of one size): an E-sail pushes outwards whenever it
  thrusts, so a plane change by thrust arcs on one node alone builds up eccentricity; the
  start puts arcs on both nodes, half a revolution apart (their radial pushes cancel in the
  eccentricity vector) with the out-of-plane primer of the linearised adjoint,
  lam_vz = cos(n (t - t_node)), and a small sunward primer so that the thrust is off between.
  The flight time is the larger of half a revolution plus an arc and Edelbaum's estimate
  (pi/2) v Delta i / a_perp with a_perp the law's largest transverse thrust.
* :func:`planar_seed_starts` (orbits of different sizes): the planar solver's coplanar
  extremal, embedded at trial departure phases; each is carried to the real inclination with
  the departure phase *fixed* (the coplanar problem is symmetric under rotations, so with a
  free phase the early homotopy steps are singular), and the phase is released where the
  departure transversality condition lam . dX/dnu is smallest. The photon sail, which has no
  planar law in the planar solver, starts the coplanar problem from a few tangential-primer
  guesses instead.
"""

from __future__ import annotations

import math
from typing import Callable, Iterator

import numpy as np

from ...constants import DEG
from ...scales import HELIO
from ..results import Attempt
from ..work import WorkMeter
from .boundary import OrbitArrival, OrbitDeparture, orbit_state_nd
from .laws import SpatialLaw
from .orbits import Orbit
from .shooting import SpatialProblem

__all__ = ["plane_change_starts", "planar_seed_starts", "coplanar_seed"]

N_PHASES = 8


def _plane_change_guess(dep: Orbit, arr: Orbit, incl: float, a_nd: float, law: SpatialLaw,
                        arc: float, sunward: float) -> np.ndarray:
    a = dep.a / HELIO.length
    n = a ** -1.5
    u_node = arr.raan
    nu0 = u_node - 0.5 * arc
    r_hat = np.array([math.cos(nu0), math.sin(nu0), 0.0])
    lam_v = -sunward * r_hat + math.cos(0.5 * arc) * np.array([0.0, 0.0, 1.0])
    lam_r = np.array([0.0, 0.0, -n * math.sin(0.5 * arc)])
    scale = 1.0 / np.linalg.norm(lam_v)
    v = a ** -0.5
    a_perp = max(law.transverse_max, 0.05) * a_nd / a ** law.exponent
    tf = max((math.pi + arc) / n, 0.5 * math.pi * v * incl / a_perp)
    nu1 = nu0 + n * tf - arr.argp
    return np.concatenate([[nu0], lam_r * scale, lam_v * scale, [math.log(tf)], [nu1]])


def plane_change_starts(law: SpatialLaw, a_nd: float, dep: Orbit, arr: Orbit, meter: WorkMeter,
                        attempts: list[Attempt]) -> Iterator[tuple[str, np.ndarray, float, float]]:
    """Starts of a plane change between orbits of one size (see the module docstring).

    First the symmetric extremals of both kinds (:mod:`.symmetric`: the half problem from
    mid-flight, shortest first). When Edelbaum's estimate exceeds one revolution, the start is solved at the larger a_c
    that makes it one revolution, and continued down in a_c.

    Parameters
    ----------
    law : SpatialLaw
        The law.
    a_nd : float
        a_c r_E^n, canonical.
    dep, arr : Orbit
        The orbits in the departure's perifocal frame.
    meter : WorkMeter
        The work meter.
    attempts : list of Attempt
        Appended with every start tried.

    Yields
    ------
    tuple
        (label, z, inclination, a_c r_E^n at which z solves the problem).
    """
    from .solve import _try

    a = dep.a / HELIO.length
    n, v = a ** -1.5, a ** -0.5
    a_rev = 0.5 * math.pi * v * arr.i * n / (2.0 * math.pi * max(law.transverse_max, 0.05)) * a ** law.exponent
    plans = [(arr.i, a_nd)] + ([(arr.i, a_rev)] if a_rev > a_nd else [])
    if arr.i > 3.0 * DEG:
        plans.append((3.0 * DEG, a_nd))
    for incl, acc in plans:
        prob = SpatialProblem(law, acc, OrbitDeparture(Orbit(dep.a)),
                              OrbitArrival(Orbit(arr.a, 0.0, incl, arr.raan, arr.argp)), meter=meter)
        for arc, sunward in ((1.6, 0.2), (1.0, 0.2), (2.2, 0.3)):
            label = (f"two-node plane change at {incl / DEG:.3g} deg, a_c x {acc / a_nd:.3g} "
                     f"(arc {arc:g} rad, sunward {sunward:g})")
            z = _try(prob, _plane_change_guess(dep, arr, incl, acc, law, arc, sunward), label, attempts)
            if z is not None:
                yield label, z, incl, acc
                break


def coplanar_seed(law: SpatialLaw, a_nd: float, r0: float, r1: float, meter: WorkMeter,
                  attempts: list[Attempt], planar: object = None) -> tuple[np.ndarray, float] | None:
    """The coplanar circle-to-circle extremal from r0 to r1 [m] with the departure at phase 0:
    (lam0 (6,), t1) canonical, |lam_v0| = 1, or None.

    Parameters
    ----------
    law : SpatialLaw
        The law.
    a_nd : float
        a_c r_E^n, canonical.
    r0, r1 : float
        Radii [m].
    meter : WorkMeter
        The work meter.
    attempts : list of Attempt
        Appended with every start tried.
    planar : TransferResult or None
        The planar solver's result for this problem, when the caller has it.

    Returns
    -------
    tuple or None
        (lam0, t1).
    """
    from .solve import _try

    a0 = r0 / HELIO.length
    if law.planar is not None:
        from ..solve import min_time_transfer

        res = planar if planar is not None else min_time_transfer(r0, r1, a_nd * HELIO.acceleration, law.planar)
        attempts.append(Attempt("planar solver" if planar is None else "the planar result given", res.success,
                                res.success, res.residual, res.tof, 0, res.message))
        if not res.success:
            return None
        d0, lam_r, ln_t1 = res.seed.z[:3]
        v0 = a0 ** -0.5
        lam0 = np.array([lam_r, v0 * math.cos(d0) / a0, 0.0, math.cos(d0), math.sin(d0), 0.0])
        return lam0, math.exp(ln_t1)
    dep = OrbitDeparture(Orbit(r0), nu=0.0)
    prob = SpatialProblem(law, a_nd, dep, OrbitArrival(Orbit(r1)), meter=meter)
    side = 1.0 if r1 > r0 else -1.0
    dv = abs(a0 ** -0.5 - (r1 / HELIO.length) ** -0.5)
    for d0 in (60.0 * DEG, 45.0 * DEG, 75.0 * DEG):
        for fac in (1.5, 2.2, 3.0):
            t1 = fac * dv / (law.transverse_max * a_nd / a0 ** law.exponent)
            lam_v = np.array([math.cos(d0), side * math.sin(d0), 0.0])
            z0 = np.concatenate([[0.0, a0 ** -0.5 * lam_v[0] / a0, 0.0], lam_v, [math.log(t1), side * 0.5 * t1]])
            z = _try(prob, z0, f"coplanar tangential primer ({d0 / DEG:.0f} deg, t1 x {fac:g})", attempts)
            if z is not None:
                return z[:6], math.exp(z[6])
    return None


def _rotated(lam0: np.ndarray, phi: float) -> np.ndarray:
    c, s = math.cos(phi), math.sin(phi)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return np.concatenate([R @ lam0[:3], R @ lam0[3:]])


def planar_seed_starts(law: SpatialLaw, a_nd: float, dep: Orbit, arr: Orbit, meter: WorkMeter,
                       attempts: list[Attempt]) -> Iterator[tuple[str, np.ndarray, float]]:
    """Starts of a transfer between orbits of different sizes (see the module docstring).

    Parameters
    ----------
    law : SpatialLaw
        The law.
    a_nd : float
        a_c r_E^n, canonical.
    dep, arr : Orbit
        The orbits in the departure's perifocal frame.
    meter : WorkMeter
        The work meter.
    attempts : list of Attempt
        Appended with every start tried.

    Yields
    ------
    tuple
        (label, z, inclination, a_c r_E^n): solutions of the circular problem at the real
        inclination and a_c.
    """
    from .solve import _follow, _try

    seed = coplanar_seed(law, a_nd, dep.a, arr.a, meter, attempts)
    if seed is None:
        return
    lam0, t1 = seed
    # the coplanar extremal's final polar angle (whole turns kept) from one propagation
    prob0 = SpatialProblem(law, a_nd, OrbitDeparture(Orbit(dep.a), nu=0.0), OrbitArrival(Orbit(arr.a)), meter=meter)
    turns = _turns(prob0, lam0, t1)

    def fixed(phi: float, incl: float) -> SpatialProblem:
        return SpatialProblem(law, a_nd, OrbitDeparture(Orbit(dep.a), nu=phi),
                              OrbitArrival(Orbit(arr.a, 0.0, incl, arr.raan, arr.argp)), meter=meter)

    def residual(phi: float, z: np.ndarray) -> float:
        """The departure's transversality condition lam(t0) . dx0/dphi, normalised (0 at the optimum)."""
        d1 = orbit_state_nd(Orbit(dep.a), phi, 1)
        return float(z[:6] @ d1) / (np.linalg.norm(z[:6]) * np.linalg.norm(d1))

    ends = []       # (phi, z, residual) in phase order
    for j in range(N_PHASES):
        phi = arr.raan + 2.0 * math.pi * j / N_PHASES
        z0 = np.concatenate([_rotated(lam0, phi), [math.log(t1), phi + turns - arr.argp]])
        label = f"planar extremal at phase {math.degrees(phi) % 360:.0f} deg"
        z = _follow(lambda s, _p=phi: fixed(_p, s * arr.i), z0, label + " (phase fixed)", attempts, meter)
        if z is not None:
            ends.append((phi, z, residual(phi, z)))
    released = False
    free = SpatialProblem(law, a_nd, OrbitDeparture(Orbit(dep.a)),
                          OrbitArrival(Orbit(arr.a, 0.0, arr.i, arr.raan, arr.argp)), meter=meter)
    for phi, z, _t in sorted(ends, key=lambda e: abs(e[2])):
        label = f"planar extremal at phase {math.degrees(phi) % 360:.0f} deg, phase released"
        out = _try(free, np.concatenate([[phi], z]), label, attempts, newton_first=True)
        if out is not None:
            released = True
            yield label, out, arr.i, a_nd
    if not released:    # small inclinations: T(phi) is nearly flat and the release stalls
        for phi, z in _phase_roots(lambda p: fixed(p, arr.i), ends, residual, attempts):
            label = f"phase-fixed extremal at the root of its transversality condition, {math.degrees(phi) % 360:.2f} deg"
            out = _try(free, np.concatenate([[phi], z]), label + ", phase released", attempts, newton_first=True)
            if out is not None:
                yield label, out, arr.i, a_nd


def _phase_roots(fixed: Callable[[float], SpatialProblem], ends: list, residual: Callable[[float, np.ndarray], float],
                 attempts: list[Attempt], steps: int = 12) -> Iterator[tuple[float, np.ndarray]]:
    """The departure phases between neighbouring phase-fixed extremals where their transversality
    condition changes sign, closed by regula falsi over the phase (each solve by Newton from the
    nearer end, rotated to the phase), shortest pairs first: (phase, unknowns of the fixed problem)."""
    from .solve import _solve
    from .arrival_date import regula_falsi

    n = len(ends)
    pairs = [(ends[k], ends[(k + 1) % n]) for k in range(n) if n > 1 and ends[k][2] * ends[(k + 1) % n][2] < 0.0]
    for a, b in sorted(pairs, key=lambda p: min(p[0][1][6], p[1][1][6])):
        phi_b = a[0] + math.remainder(b[0] - a[0], 2.0 * math.pi)     # b's phase next to a's
        found: dict[float, np.ndarray] = {a[0]: a[1], phi_b: b[1]}

        def f(phi: float) -> float:
            near = min(found, key=lambda p: abs(p - phi))
            zn = found[near]
            dphi = phi - near
            guess = np.concatenate([_rotated(zn[:6], dphi), [zn[6], zn[7] + dphi]])
            res = _solve(fixed(phi), guess, 40, newton_first=True)
            if not res.success:
                return math.nan
            found[phi] = res.z
            return residual(phi, res.z)

        phi = regula_falsi(f, a[0], a[2], phi_b, b[2], steps, tol=1e-9)
        if phi in found:
            yield phi, found[phi]
        else:
            attempts.append(Attempt(f"the phase root between {math.degrees(a[0]) % 360:.0f} and "
                                    f"{math.degrees(b[0]) % 360:.0f} deg", False, False, math.inf, math.nan, 0,
                                    "a phase-fixed solve of the search did not converge"))


def _turns(prob0: SpatialProblem, lam0: np.ndarray, t1: float) -> float:
    """The coplanar extremal's total polar angle at t1 (whole turns counted along it)."""
    ex = prob0.prop0.propagate(np.concatenate([prob0.departure.state(np.zeros(0)), lam0]), t1, dense=True)
    ts = np.linspace(0.0, t1, 400)
    ys, _ = ex.sample(ts)
    return float(np.unwrap(np.arctan2(ys[:, 1], ys[:, 0]))[-1])
