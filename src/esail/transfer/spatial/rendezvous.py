"""Meeting a moving body from a given state: the hyperbolic departure, the flyby, and the cold start.

Boundary conditions (canonical units inside, SI in the constructors; Bryson & Ho 1975, Sec. 2.7):

* :class:`HyperbolicDeparture`: leave a body's state with a hyperbolic excess speed v_inf whose
  direction is optimised. The first-order condition for a free direction at fixed magnitude is
  that the excess velocity lies along the initial primer lam_v(t0) (Lawden's primer-vector
  condition for an impulse), so the departure velocity is v_body + v_inf lam_v0 / |lam_v0|:
  no extra unknown, the kick's derivative enters the Jacobian through the initial tangents.
* :class:`FlybyArrival`: reach the body's position only (velocity free): lam_v(t1) = 0, and
  H(t1) - lam_r(t1) . v_T(t1) = 1 scales the costates.
* Rendezvous (position and velocity): :class:`~.boundary.TargetArrival`.

The cold start (:func:`moving_target_search`) needs no guess; it works in the departure's
orbit-plane frame, each homotopy by :func:`.homotopy.march` (secant-predicted chord steps,
halved on failure; a stall rescued by a leap, then by the smoothed law, in the last retries
walked through its folds by :mod:`.fold_walk`):

1. *free phase*: the planar solver's circle-to-circle extremal (departure radius to the target's
   semi-major axis) with the departure state deformed into the real one and the arrival circle
   deformed :data:`FREE_SHAPE` of the way to the target's osculating orbit, the arrival phase
   free: the minimum time T* to that orbit, arriving at mean anomaly M*;
2. *phase*: a Keplerian stand-in on that orbit, at M* at T* (so the free-phase extremal meets
   it), moved back in phase to the real body's (a flyby first releases the arrival velocity);
3. the stand-in deformed into the real body (its ephemeris).

A target *ahead* of M* at T* cannot be reached from the free-phase extremal by moving the phase
forward (a fold, measured: the optimum there has a singular arc), so the departure slips to the
date at which it is not (:mod:`.slip`: the sail waits with the departure body); where the
departure's trajectory is not known (a bare state) or the slip fails, the target is taken a
revolution less its lead behind, a verified extremal that can be far longer than the minimum
(docs/bodies.md gives the measured cases). The continuation steps are chord iterations
(:func:`.shooting.chord_solve`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ...constants import AU
from ...errors import check_range
from ...scales import HELIO
from ..results import Attempt
from .boundary import KeplerTrajectory, OrbitArrival, StateDeparture, TargetArrival, orbit_state_nd
from .kernels import SpatialPropagator
from .orbits import Orbit, kepler_true_anomaly
from .homotopy import Rescue, march as _march
from .shooting import SpatialProblem
from .waiting import WAITING_BOUND, found_tof, last_bound

__all__ = ["HyperbolicDeparture", "FlybyArrival", "moving_target_search", "rotate_costates", "plane_frame"]

_L, _V = HELIO.length, HELIO.velocity
#: How far the free-phase stage deforms the arrival circle towards the target's osculating orbit
#: (0: not at all, 1: all the way); the stand-in of the later stages starts on that orbit, and the
#: last stage deforms it into the body. Measured on Earth-Mars (2031-2033, 1 mm/s^2): the free-phase
#: family folds at about 0.81 of the way, and the march there cost some 330 of a cold start's 620
#: residual evaluations; from half way the last stage still converges where from the circle itself
#: it folded on 2001-02-04 and 2033-01-01 (docs/bodies.md).
FREE_SHAPE = 0.5
#: The same for the cold starts tried in turn where the first fails. Measured (half-yearly
#: 2031-2033): Earth-Mercury at 1 mm/s^2 converged on 1 date of 6 with 0.5, on 5 with 1 (from half
#: way the stand-in's deformation into the eccentric, inclined body folded); Earth-Bennu at
#: 1 mm/s^2 on 2033-07-02 fails with 0.5 and converges with 1, 0.75 or 0.25 (609.51 days each);
#: Earth-Mars at 0.5 mm/s^2 on 2001-02-04 fails with 0.5 and 1, converges with 0.25.
RETRY_FREE_SHAPES = (1.0, 0.25)
#: Where every one of those fails, each again (in this order) with its stalls that the smoothed rest does
#: not pass walked through their folds (:mod:`.fold_walk`). Measured: Earth-Mercury at 0.5 mm/s^2 on
#: 2031-01-01, the stand-in's deformation into the body from a quarter of the way (docs/transfer.md).
WALK_FREE_SHAPES = (FREE_SHAPE, *RETRY_FREE_SHAPES)
#: The first step of the phase stage [rad of the target's phase]: the family bends sharply next
#: to the free-phase extremal (it folds a fraction of a degree ahead of it), so larger first steps
#: failed (measured: 27 deg, 13 and 7 deg failed, 3.4 deg converged, at 109 deg behind).
PHASE_FIRST = math.radians(4.0)
@dataclass(frozen=True)
class HyperbolicDeparture:
    """Leave a body's heliocentric state [m, m/s] with excess speed ``v_inf`` [m/s], direction optimal.

    Parameters
    ----------
    position : tuple of float
        The body's position (3,) [m].
    velocity : tuple of float
        The body's velocity (3,) [m/s].
    v_inf : float
        The hyperbolic excess speed [m/s], in [0, 10 km/s]; 0 leaves with the body's velocity.
    label : str
        The body's name in messages.
    trajectory : Trajectory or None
        The departure body's canonical state against canonical time from this state's date: the
        cold start may then let the departure slip to a later date (:mod:`.slip`).
    wait : float
        How long after the requested date this departure is [s] (a slipped departure's).
    """

    position: tuple[float, float, float]
    velocity: tuple[float, float, float]
    v_inf: float = 0.0
    label: str = "body"
    trajectory: Any = field(default=None, repr=False, compare=False)
    wait: float = 0.0
    n_par = 0

    def __post_init__(self) -> None:
        check_range("|position|", float(np.linalg.norm(self.position)), 0.05 * AU, 1000.0 * AU, unit="m")
        check_range("v_inf", self.v_inf, 0.0, 1.0e4, unit="m/s")

    @property
    def v_inf_nd(self) -> float:
        """The excess speed, canonical."""
        return self.v_inf / _V

    def state(self, q: np.ndarray) -> np.ndarray:
        """The body's canonical state (the excess velocity is added by :meth:`kick`)."""
        return np.concatenate([np.asarray(self.position) / _L, np.asarray(self.velocity) / _V])

    def tangents(self, q: np.ndarray) -> np.ndarray:
        """d(state)/dq: none."""
        return np.zeros((6, 0))

    def kick(self, lam0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The excess velocity added to the state (6,) and its derivative by lam0 (6, 6)."""
        lv = np.asarray(lam0[3:], float)
        n = float(np.linalg.norm(lv))
        dx, jac = np.zeros(6), np.zeros((6, 6))
        if self.v_inf == 0.0 or n == 0.0:
            return dx, jac
        u = lv / n
        dx[3:] = self.v_inf_nd * u
        jac[3:, 3:] = self.v_inf_nd * (np.eye(3) - np.outer(u, u)) / n
        return dx, jac

    def residuals(self, q: np.ndarray, lam0: np.ndarray) -> tuple[list[float], np.ndarray, np.ndarray]:
        """No transversality residual (the direction condition is built into :meth:`kick`)."""
        return [], np.zeros((0, 0)), np.zeros((0, 6))

    def radius(self) -> float:
        """The departure distance, canonical."""
        return float(np.linalg.norm(self.position)) / _L

    def describe(self) -> str:
        """The departure in words."""
        return f"{self.label} at {np.linalg.norm(self.position) / AU:.6g} au, v_inf {self.v_inf / 1e3:.6g} km/s"


@dataclass(frozen=True)
class FlybyArrival:
    """Reach a moving body's position (velocity free) at a free time.

    Parameters
    ----------
    trajectory : Trajectory
        The body's canonical state against canonical time from the departure.
    label : str
        Its name in messages.
    weight : float
        1 (a flyby); below 1 only as a homotopy from the rendezvous (0), see :meth:`residuals`.
    """

    trajectory: object
    label: str = "target"
    weight: float = 1.0
    n_par = 0
    moving = True

    def residuals(self, y1: np.ndarray, t1: float, q: np.ndarray) -> np.ndarray:
        """Position difference (3) and lam_v(t1) (3); with ``weight`` w < 1 (a homotopy from the
        rendezvous, w = 0) the last three are (1 - w) (v1 - v_T) + w lam_v(t1)."""
        x = self.trajectory.state(t1)
        w = self.weight
        last = y1[9:12] if w == 1.0 else (1.0 - w) * (y1[3:6] - x[3:]) + w * y1[9:12]
        return np.concatenate([y1[:3] - x[:3], last])

    def jacobian(self, y1: np.ndarray, t1: float, q: np.ndarray, dy1: np.ndarray,
                 dt1: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(dF/dz (6, nz), dF/dq (6, 0)) given dy1/dz (12, nz)."""
        w = self.weight
        jz = np.vstack([dy1[:3], (1.0 - w) * dy1[3:6] + w * dy1[9:12]])
        if dt1 is not None:
            rate = self.trajectory.rate(t1)
            jz[:3] -= np.outer(rate[:3], dt1)
            jz[3:] -= (1.0 - w) * np.outer(rate[3:], dt1)
        return jz, np.zeros((6, 0))

    def describe(self) -> str:
        """The arrival in words."""
        return f"flyby of {self.label}"


# --------------------------------------------------------------------------------------------
# The cold start, in the departure's orbit-plane frame
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Rotated:
    """A trajectory seen in a rotated frame: M @ position, M @ velocity."""

    inner: Any
    M: np.ndarray

    def _rot(self, x: np.ndarray) -> np.ndarray:
        return np.concatenate([self.M @ x[:3], self.M @ x[3:]])

    def state(self, t: float) -> np.ndarray:
        return self._rot(self.inner.state(t))

    def rate(self, t: float) -> np.ndarray:
        return self._rot(self.inner.rate(t))


@dataclass(frozen=True)
class _Blend:
    """(1 - s) a(t) + s b(t): the Keplerian stand-in deformed into the real body."""

    a: Any
    b: Any
    s: float

    def state(self, t: float) -> np.ndarray:
        return self.b.state(t) if self.s == 1.0 else (1.0 - self.s) * self.a.state(t) + self.s * self.b.state(t)

    def rate(self, t: float) -> np.ndarray:
        return self.b.rate(t) if self.s == 1.0 else (1.0 - self.s) * self.a.rate(t) + self.s * self.b.rate(t)


def plane_frame(x0: np.ndarray) -> np.ndarray:
    """Columns r_hat, h_hat x r_hat, h_hat of a state (the orbit-plane frame at that point).

    Parameters
    ----------
    x0 : numpy.ndarray
        Position and velocity (6,).

    Returns
    -------
    numpy.ndarray
        (3, 3) rotation, frame -> ecliptic.
    """
    r_hat = x0[:3] / np.linalg.norm(x0[:3])
    h = np.cross(x0[:3], x0[3:])
    h_hat = h / np.linalg.norm(h)
    return np.column_stack([r_hat, np.cross(h_hat, r_hat), h_hat])


def _elements(x: np.ndarray) -> tuple[Orbit, float, float] | None:
    """(orbit, true anomaly, mean anomaly) of a canonical state, None off an ellipse of Orbit's range."""
    r_vec, v_vec = x[:3], x[3:6]
    r = float(np.linalg.norm(r_vec))
    h = np.cross(r_vec, v_vec)
    e_vec = np.cross(v_vec, h) - r_vec / r
    e = float(np.linalg.norm(e_vec))
    energy = 0.5 * float(v_vec @ v_vec) - 1.0 / r
    if energy >= 0.0 or e > 0.95:
        return None
    a = -0.5 / energy
    w_hat = h / np.linalg.norm(h)
    i = math.acos(max(-1.0, min(1.0, float(w_hat[2]))))
    node = np.array([-h[1], h[0], 0.0])
    raan = math.atan2(node[1], node[0]) if np.linalg.norm(node) > 1e-12 * np.linalg.norm(h) else 0.0
    n_hat = np.array([math.cos(raan), math.sin(raan), 0.0])
    p_hat = e_vec / e if e > 1e-12 else n_hat
    argp = math.atan2(float(np.cross(n_hat, p_hat) @ w_hat), float(n_hat @ p_hat))
    q_hat = np.cross(w_hat, p_hat)
    nu = math.atan2(float(r_vec @ q_hat), float(r_vec @ p_hat))
    ecc = 2.0 * math.atan2(math.sqrt(1.0 - e) * math.sin(0.5 * nu), math.sqrt(1.0 + e) * math.cos(0.5 * nu))
    return Orbit(a * _L, e, i, raan, argp), nu, ecc - e * math.sin(ecc)


def mean_anomaly(e: float, nu: float) -> float:
    """The mean anomaly [rad] of true anomaly ``nu`` [rad] on an ellipse of eccentricity ``e``.

    Parameters
    ----------
    e : float
        Eccentricity, in [0, 1).
    nu : float
        True anomaly [rad].

    Returns
    -------
    float
        Mean anomaly [rad], in (-pi, pi].
    """
    ecc = 2.0 * math.atan2(math.sqrt(1.0 - e) * math.sin(0.5 * nu), math.sqrt(1.0 + e) * math.cos(0.5 * nu))
    return ecc - e * math.sin(ecc)


def target_lead(orbit: Orbit, z: np.ndarray, body: Any) -> float:
    """The target's lead over the free-phase arrival point, as the mean anomaly on ``orbit`` [rad]
    that the free-phase arrival point moves in the time by which the body passes its longitude
    before T* (in (-pi, pi]; positive: the target is ahead). Measured in time, not in angle, so
    that a stand-in on an orbit of another shape passes the arrival point when the body does.

    Parameters
    ----------
    orbit : Orbit
        The free-phase arrival orbit in the search's frame (the departure's plane).
    z : numpy.ndarray
        The free-phase unknowns (lam0, ln T*, nu*).
    body : Trajectory
        The target in that frame.

    Returns
    -------
    float
        The lead [rad].
    """
    t_star = math.exp(z[6])
    x = orbit_state_nd(orbit, float(z[7]))
    lam_star, t = math.atan2(x[1], x[0]), t_star
    for _ in range(4):       # Newton on the body's longitude (its rate from the state)
        x = body.state(t)
        rate = (x[0] * x[4] - x[1] * x[3]) / (x[0] ** 2 + x[1] ** 2)
        t -= math.remainder(math.atan2(x[1], x[0]) - lam_star, 2.0 * math.pi) / rate
    return math.remainder(orbit.mean_motion * HELIO.time * (t_star - t), 2.0 * math.pi)


def _departure_at(departure: Any, x: np.ndarray, v_inf: float, wait: float = 0.0) -> HyperbolicDeparture:
    return HyperbolicDeparture(tuple(x[:3] * _L), tuple(x[3:] * _V), v_inf, getattr(departure, "label", "body"),
                               wait=wait)


def _kepler_at(orbit: Orbit, t_ref: float, mean_ref: float) -> KeplerTrajectory:
    """The body on ``orbit`` at mean anomaly ``mean_ref`` at canonical time ``t_ref``."""
    m0 = mean_ref - orbit.mean_motion * t_ref * HELIO.time
    return KeplerTrajectory(orbit, kepler_true_anomaly(m0, orbit.e))


def moving_target_search(law: Any, a_nd: float, departure: Any, arrival: Any, meter: Any,
                         attempts: list) -> tuple | None:
    """The cold start of a rendezvous or flyby with a moving body from a given state (module docstring);
    where it fails, or finds an extremal longer than waiting for the next alignment
    (:func:`.waiting.longer_than_waiting`), again with the free-phase orbit deformed another part of the way
    to the target's osculating orbit (:data:`RETRY_FREE_SHAPES`, in turn), the shortest kept; where all
    fail, each again with its stalls walked through their folds (:data:`WALK_FREE_SHAPES`).

    Parameters
    ----------
    law : SpatialLaw
        The law.
    a_nd : float
        a_c r_E^n, canonical.
    departure : HyperbolicDeparture or StateDeparture
        The departure.
    arrival : TargetArrival or FlybyArrival
        The moving target.
    meter : WorkMeter
        The work meter.
    attempts : list of Attempt
        Appended with every start and continuation tried.

    Returns
    -------
    tuple or None
        (problem, z, identity) of the verified extremal, posed in the ecliptic (the search runs in
        the departure's orbit-plane frame and the result is rotated back and checked once).
    """
    found = _cold_start(law, a_nd, departure, arrival, meter, attempts, FREE_SHAPE)
    bound = last_bound(attempts)
    search = (law, a_nd, meter, attempts)
    found, bound = _again(search, departure, arrival, RETRY_FREE_SHAPES, False, (found, bound))
    if found is None:        # the walks only where every cold start failed: a converging case is unchanged
        found, bound = _again(search, departure, arrival, WALK_FREE_SHAPES, True, (None, bound))
    if bound is not None and last_bound(attempts) is not bound:      # the bound of the cold start that
        attempts.append(bound)                                        # found the extremal, last
    return found


def _again(search: tuple, departure: Any, arrival: Any, shapes: tuple, walk: bool, best: tuple) -> tuple:
    """The cold start again with each free-phase orbit of ``shapes`` in turn, until one finds an
    extremal not longer than waiting; ``best`` and the result are (the shortest extremal found or
    None, the waiting bound of the cold start that found it)."""
    law, a_nd, meter, attempts = search
    found, bound = best
    for shape in shapes:
        local = found is not None and bound is not None and found_tof(found) > bound.tof
        if (found is not None and not local) or meter.spent > meter.max_work:
            break
        why = "the extremal found is longer than waiting" if local else "the cold start failed"
        how = ", its stalls walked through their folds" if walk else ""
        attempts.append(Attempt(f"cold start again with the free-phase orbit {shape:g} of the way to the target's"
                                f"{how} ({why})", False, False, math.inf, math.nan, 0, ""))
        again = _cold_start(law, a_nd, departure, arrival, meter, attempts, shape, walk)
        if again is not None and (found is None or found_tof(again) < found_tof(found)):
            found, bound = again, last_bound(attempts)
    return found, bound


def _cold_start(law: Any, a_nd: float, departure: Any, arrival: Any, meter: Any, attempts: list,
                free_shape: float, walk: bool = False) -> tuple | None:
    """:func:`moving_target_search` with the free-phase orbit ``free_shape`` of the way from the
    arrival circle to the target's osculating orbit; ``walk``: stalls walked (:func:`.homotopy.march`)."""
    x_ecl = departure.state(np.zeros(0))
    Q = plane_frame(x_ecl)
    x_dep = np.concatenate([Q.T @ x_ecl[:3], Q.T @ x_ecl[3:]])
    v_inf = float(getattr(departure, "v_inf", 0.0))
    body = _Rotated(arrival.trajectory, Q.T)
    free = _free_phase(law, a_nd, departure, x_dep, v_inf, body, meter, attempts, (free_shape, walk))
    if free is None:
        return None
    orbit, z_free, circle = free
    real_dep = _departure_at(departure, x_dep, v_inf)
    t_star = math.exp(z_free[6])
    m_star = mean_anomaly(orbit.e, float(z_free[7]))
    gap = target_lead(orbit, z_free, body)     # the body's lead at T* [rad of mean anomaly]
    # the target behind the free-phase arrival: its phase is continued back to the real one; ahead
    # of it, that extremal is a fold (measured: no neighbour on that side, for a moving target or a
    # fixed point moved on along the orbit), so the departure slips until the target is behind;
    # failing that, the target is taken the other way round, a revolution less one lead behind
    search = (law, a_nd, meter, attempts)
    dep_orbit = _elements(x_dep)
    if dep_orbit is not None and dep_orbit[0].mean_motion != orbit.mean_motion:
        synodic = 2.0 * math.pi / abs(dep_orbit[0].mean_motion - orbit.mean_motion)
        attempts.append(Attempt(WAITING_BOUND, False, False, math.inf, t_star * HELIO.time + synodic, 0,
                                "the free-phase time plus one synodic period"))
    if gap > 0.0 and getattr(departure, "trajectory", None) is not None:    # ahead: the departure slips
        from .slip import slip_search

        slipped = slip_search(search, departure, arrival, Q, body, (orbit, z_free, *circle), gap)
        if slipped is not None and slipped[2] is not None:
            return _in_ecliptic(search, departure, arrival, Q, slipped)
    lead = gap if gap <= 0.0 else gap - 2.0 * math.pi
    best = _phase_family(search, real_dep, arrival, body, (orbit, t_star, m_star), lead, z_free[:7], walk=walk)
    return None if best is None else _in_ecliptic(search, departure, arrival, Q, (0.0, None, best))


def _in_ecliptic(search: tuple, departure: Any, arrival: Any, Q: np.ndarray, found: tuple) -> tuple | None:
    """The extremal ``found`` = (wait, the slipped departure in the search's frame or None, z) posed in
    the ecliptic (one Newton check): what the caller and a neighbour use."""
    from .slip import Shifted
    from .solve import _try

    law, a_nd, meter, attempts = search
    wait, dep, z = found
    if dep is not None:
        x = dep.state(np.zeros(0))
        departure = _departure_at(departure, np.concatenate([Q @ x[:3], Q @ x[3:]]), dep.v_inf,
                                  wait * HELIO.time)
        arrival = replace(arrival, trajectory=Shifted(arrival.trajectory, wait))
    prob = SpatialProblem(law, a_nd, departure, arrival, meter=meter)
    z = _try(prob, rotate_costates(z, Q), "the extremal in the ecliptic frame", attempts, newton_first=True)
    return None if z is None else (prob, z, np.eye(3))


def rotate_costates(z: np.ndarray, M: np.ndarray) -> np.ndarray:
    """The unknowns (lam_r, lam_v, ln t1, ...) of a moving-target problem with both costates rotated by M.

    Parameters
    ----------
    z : numpy.ndarray
        The unknowns (no departure parameter).
    M : numpy.ndarray
        Rotation (3, 3).

    Returns
    -------
    numpy.ndarray
        The rotated unknowns.
    """
    z = np.array(z, float)
    z[:3], z[3:6] = M @ z[:3], M @ z[3:6]
    return z


def _free_phase(law: Any, a_nd: float, departure: Any, x_dep: np.ndarray, v_inf: float, body: Any, meter: Any,
                attempts: list, how: tuple) -> tuple[Orbit, np.ndarray, tuple] | None:
    """The minimum time from the departure state to the target's osculating orbit (arrival phase free):
    the coplanar circle-to-circle seed with the departure and the orbit deformed into the real ones;
    ``how`` is (the free-phase shape, whether stalls are walked)."""
    from .starts import coplanar_seed

    free_shape, walk = how
    r0 = float(np.linalg.norm(x_dep[:3]))
    osc = _elements(body.state(0.0))
    if osc is None:
        attempts.append(Attempt("cold start", False, False, math.inf, math.nan, 0,
                                "the target is not on an ellipse of eccentricity <= 0.95"))
        return None
    orbit = osc[0]
    a1 = orbit.a / _L
    a_seed = a1 if abs(a1 / r0 - 1.0) > 0.03 else r0 * (1.05 if a1 >= r0 else 0.95)
    seed = coplanar_seed(law, a_nd, r0 * _L, a_seed * _L, meter, attempts)
    if seed is None:
        return None
    lam0, t1 = seed
    circ0 = np.array([r0, 0.0, 0.0, 0.0, r0 ** -0.5, 0.0])
    ex = SpatialPropagator(law, a_nd, k=0, meter=meter).propagate(np.concatenate([circ0, lam0]), t1)
    if not ex.success:
        return None
    theta1 = math.atan2(ex.y1[1], ex.y1[0])

    def shape(s: float) -> Orbit:
        return Orbit((a_seed + s * (a1 - a_seed)) * _L, s * orbit.e, s * orbit.i, orbit.raan, orbit.argp)

    def to_departure(s: float) -> SpatialProblem:
        dep = _departure_at(departure, (1.0 - s) * circ0 + s * x_dep, s * v_inf)
        return SpatialProblem(law, a_nd, dep, OrbitArrival(shape(0.0)), meter=meter)

    real_dep = _departure_at(departure, x_dep, v_inf)
    z0 = np.concatenate([lam0, [math.log(t1), theta1 - orbit.raan - orbit.argp]])
    rescue = Rescue.WALK if walk else Rescue.SMOOTHED
    z = _march(to_departure, z0, "coplanar seed deformed into the departure state", attempts, meter, rescue=rescue)
    if z is None:
        return None
    reached: list = [0.0, z]
    z_circle = z
    if free_shape > 0.0:
        z = _march(lambda s: SpatialProblem(law, a_nd, real_dep, OrbitArrival(shape(s * free_shape)), meter=meter),
                   z, "then the arrival circle towards the target's orbit (arrival phase free)", attempts, meter,
                   reached=reached, rescue=rescue)
    circle = (shape, z_circle, free_shape)
    if z is not None:
        return shape(free_shape), z, circle
    if reached[0] < 0.5:
        return None
    # the free-phase extremal jumps to another arrival phase near there (a fold): the stand-in of
    # the next stages starts on the orbit reached (the march's s is s * free_shape of the way), and
    # the last stage deforms it into the body
    part = reached[0] * free_shape
    attempts.append(Attempt(f"the target's orbit reached {part:.2f} of the way: the stand-in starts there",
                            True, True, 0.0, math.exp(reached[1][6]) * HELIO.time, 0, ""))
    return shape(part), reached[1], (shape, z_circle, part)


def _phase_family(search: tuple, real_dep: Any, arrival: Any, body: Any, free: tuple, lead: float,
                  z0: np.ndarray, min_step: float = 1.0 / 1024.0, rescue: bool = True,
                  walk: bool = False) -> np.ndarray | None:
    """From the free-phase extremal (a Keplerian stand-in at the arrival point at T*) the stand-in's
    phase moved by ``lead`` to the real body's, then the stand-in deformed into the real body.
    ``search`` is (law, a_nd, meter, attempts), ``free`` (orbit, T*, M*); ``rescue``: a stalled
    stage is rescued (:func:`.homotopy.march`), not where a stall is the expected answer (the slip
    tries another margin then); ``walk``: a stall the smoothed rest does not pass is walked."""

    law, a_nd, meter, attempts = search
    orbit, t_star, m_star = free

    def problem(s: float, blend: float = 0.0, weight: float = 1.0) -> SpatialProblem:
        stand_in = _kepler_at(orbit, t_star, m_star + s * lead)
        arr = replace(arrival, trajectory=stand_in if blend == 0.0 else _Blend(stand_in, body, blend))
        if isinstance(arr, FlybyArrival):
            arr = replace(arr, weight=weight)
        return SpatialProblem(law, a_nd, real_dep, arr, meter=meter)

    z = np.array(z0, float)
    side = "ahead" if lead > 0.0 else "behind"
    rescue = Rescue.WALK if rescue and walk else rescue
    if isinstance(arrival, FlybyArrival):     # the rendezvous extremal first, its arrival velocity released
        z = _march(lambda w: problem(0.0, 0.0, w), z, "arrival velocity released", attempts, meter,
                   chord=False)     # measured: the chord iteration stalls there (2031-01-01), Newton does not
    if z is not None:
        z = _march(problem, z, f"target's phase moved to the real one ({abs(math.degrees(lead)):.0f} deg {side})",
                   attempts, meter, first=min(0.25, PHASE_FIRST / max(abs(lead), 1e-12)), rescue=rescue)
    if z is not None:
        z = _march(lambda s: problem(1.0, s), z, "Keplerian stand-in deformed into the real body", attempts, meter,
                   min_step=min_step, rescue=rescue)
    return z


def as_state_departure(departure: Any) -> bool:
    """Whether ``departure`` is a body's state (the moving-target cold start applies).

    Parameters
    ----------
    departure : object
        A departure condition.

    Returns
    -------
    bool
        True for a :class:`HyperbolicDeparture` or a :class:`~.boundary.StateDeparture`.
    """
    return isinstance(departure, (HyperbolicDeparture, StateDeparture))


def is_moving_target(arrival: Any) -> bool:
    """Whether ``arrival`` is a moving body (rendezvous or flyby).

    Parameters
    ----------
    arrival : object
        An arrival condition.

    Returns
    -------
    bool
        True for a :class:`~.boundary.TargetArrival` or a :class:`FlybyArrival`.
    """
    return isinstance(arrival, (TargetArrival, FlybyArrival))
