"""Initial guesses of the 3-D direct collocation (:mod:`.direct`), sampled in canonical units.

Three sources, each returned as :class:`GuessSamples` (flight time, times, states, controls and
the throttle switches, around which the collocation gathers its nodes):

* an indirect :class:`~.results.SpatialTransferResult`: its history, with the controls of the
  law at the extremal's primer (refined: e along the primer, since nu* = delta; classical: the
  thrust direction at the clipped cone angle; photon: the sail normal; radial: the throttle),
  and its switches where the throttle changes;
* a successful :class:`~.direct.DirectResult3D` (a mesh refinement): its nodes as they are;
* nothing: the crude guess, the orbital elements of the two ends interpolated linearly over the
  flight time (given, or Edelbaum's estimate between the two ends' circles at the law's
  transverse thrust at their mean radius), the argument of latitude advancing at the mean
  motion (or by a given number of revolutions), full thrust across the Sun line towards the
  motion (against it when going inwards).
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from ...errors import InputError
from ...scales import HELIO
from .boundary import EscapeGoal, OrbitArrival, StateDeparture, TargetArrival
from .orbits import Orbit

__all__ = ["GuessSamples", "guess_samples", "orbit_state", "anomaly_of", "tau_switches"]

_L, _V, _T = HELIO.length, HELIO.velocity, HELIO.time


class GuessSamples(NamedTuple):
    """An initial guess sampled in time, canonical.

    Parameters
    ----------
    tof : float
        Flight time.
    t : numpy.ndarray
        Sample times (m,), non-decreasing (a switch may appear twice).
    x : numpy.ndarray
        States (6, m).
    u : numpy.ndarray
        Controls (n_u, m) of the collocation's parametrisation.
    switches : tuple of float
        Times where the control jumps (switches of the law's mode; empty for the crude guess).
    """

    tof: float
    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    switches: tuple[float, ...] = ()


def orbit_state(orbit: Orbit, nu: Any, m: Any) -> Any:
    """The canonical state (6,) of ``orbit`` at true anomaly ``nu``: the perifocal formulas
    rotated by :meth:`~.orbits.Orbit.frame` (those of :func:`.boundary.orbit_state_nd`).

    Parameters
    ----------
    orbit : Orbit
        The orbit.
    nu : float or casadi.SX or casadi.MX
        True anomaly [rad].
    m : module
        ``casadi`` (a symbolic result) or ``numpy``.

    Returns
    -------
    casadi.SX, casadi.MX or numpy.ndarray
        (x, y, z, vx, vy, vz), canonical.
    """
    p, e = orbit.p / _L, orbit.e
    c, s = m.cos(nu), m.sin(nu)
    r = p / (1.0 + e * c)
    h = 1.0 / math.sqrt(p)
    F = orbit.frame()
    pf = [(r * c, -h * s), (r * s, h * (e + c))]       # perifocal (x, y) of position, of velocity
    comp = [F[i, 0] * pf[0][j] + F[i, 1] * pf[1][j] for j in range(2) for i in range(3)]
    return m.vertcat(*comp) if hasattr(m, "vertcat") else np.array(comp)


def anomaly_of(orbit: Orbit, position_nd: np.ndarray) -> float:
    """The true anomaly of the point of ``orbit`` in the direction of ``position_nd``.

    Parameters
    ----------
    orbit : Orbit
        The orbit.
    position_nd : numpy.ndarray
        A position (3,) (any length unit; its projection on the orbit plane counts).

    Returns
    -------
    float
        The true anomaly [rad], in (-pi, pi].
    """
    F = orbit.frame()
    return math.atan2(float(position_nd @ F[:, 1]), float(position_nd @ F[:, 0]))


def guess_samples(thrust: Any, departure: Any, arrival: Any, guess: Any, tof: float | None = None,
                  revolutions: float | None = None, steps: bool = False) -> GuessSamples:
    """Samples of an initial guess for the collocation, canonical.

    Parameters
    ----------
    thrust : object
        The collocation's thrust parametrisation (``kind``, ``n_u``, ``a_nd``, ``exponent``,
        ``transverse``, ``cos_max``).
    departure, arrival : object
        The boundary conditions (:mod:`.boundary`).
    guess : SpatialTransferResult, DirectResult3D or None
        The source (module docstring).
    tof : float or None
        The crude guess's flight time [s] (None: Edelbaum's estimate).
    revolutions : float or None
        The crude guess's revolutions (None: at the mean motion).
    steps : bool
        From an indirect result: the throttle a step at its switches (:func:`_throttle_steps`)
        instead of the history's samples as they are.

    Returns
    -------
    GuessSamples
        The samples, canonical.

    Raises
    ------
    InputError
        If ``guess`` is not a converged result with its history or a successful direct result.
    """
    if guess is None:
        return _crude(thrust, departure, arrival, tof, revolutions)
    if hasattr(guess, "direction"):              # a DirectResult3D
        if not guess.success:
            raise InputError("guess: a DirectResult3D must be a successful one")
        u = np.vstack([guess.tau, guess.direction.T])
        u = {"photon": u[1:], "radial": u[:1]}.get(thrust.kind, u)
        return GuessSamples(guess.tof / _T, guess.t / _T, _nd_states(guess.position, guess.velocity), u,
                            tuple(np.asarray(guess.switch_times) / _T))
    hist = getattr(guess, "history", None)
    if hist is None or not getattr(guess, "success", False) or not hasattr(hist, "primer"):
        raise InputError("guess: must be a converged SpatialTransferResult with its history, "
                         "a successful DirectResult3D or None")
    switches = _throttle_switches(hist, guess.switch_times, guess.tof)
    t, x, u = hist.t / _T, _nd_states(hist.position, hist.velocity), _from_history(thrust, hist)
    if steps and thrust.kind != "photon":       # row 0 is the throttle
        t, x, u = _throttle_steps(t, x, u, switches)
    return GuessSamples(guess.tof / _T, t, x, u, switches)


def _throttle_steps(t: np.ndarray, x: np.ndarray, u: np.ndarray,
                    switches: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The samples with the throttle a step at each switch: the sample at a switch (which carries
    either arc's mode, depending on the last digits of the switch time) replaced by two samples
    1e-9 of the flight time to either side, with the throttle of the nearest sample on that side
    (the states and the direction interpolated). Interpolated onto the mesh, the throttle then
    jumps at the switch instead of ramping over the sample interval on one side or the other."""
    eps = 1e-9 * float(t[-1] - t[0])
    for s in switches:
        before, after = np.flatnonzero(t < s - eps), np.flatnonzero(t > s + eps)
        if before.size == 0 or after.size == 0:
            continue
        ts = np.array([s - eps, s + eps])
        xs = np.vstack([np.interp(ts, t, row) for row in x])
        us = np.vstack([np.interp(ts, t, row) for row in u])
        us[0] = u[0, [before[-1], after[0]]]          # each side's own throttle
        t = np.concatenate([t[before], ts, t[after]])
        x = np.hstack([x[:, before], xs, x[:, after]])
        u = np.hstack([u[:, before], us, u[:, after]])
    return t, x, u


def tau_switches(t: np.ndarray, tau: np.ndarray) -> tuple[float, ...]:
    """Where a sampled throttle crosses 1/2, without pairs closer than two mean sample spacings
    (a throttle ringing between nodes).

    Parameters
    ----------
    t : numpy.ndarray
        Sample times (m,), increasing.
    tau : numpy.ndarray
        Throttle at the samples (m,).

    Returns
    -------
    tuple of float
        The crossing times (linear between samples), in the unit of ``t``.
    """
    on = np.asarray(tau) > 0.5
    out: list[float] = []
    for i in np.flatnonzero(on[1:] != on[:-1]):
        dt, dtau = t[i + 1] - t[i], tau[i + 1] - tau[i]
        ts = float(t[i] + (0.5 - tau[i]) / dtau * dt)
        if out and ts - out[-1] < 2.0 * (t[-1] - t[0]) / max(t.size - 1, 1):
            out.pop()
        else:
            out.append(ts)
    return tuple(out)


def _throttle_switches(hist: Any, switch_times: Any, tof: float) -> tuple[float, ...]:
    """The switches (canonical) where the throttle changes (not those between two thrusting
    modes, where the control is continuous and a phase boundary would be free to drift)."""
    edges = np.array([0.0, *switch_times, tof])
    tau = [np.median(hist.tau[(hist.t > a) & (hist.t < b)]) if np.any((hist.t > a) & (hist.t < b)) else np.nan
           for a, b in zip(edges[:-1], edges[1:])]
    # an arc shorter than the history's spacing has no sample (NaN): it is left out, and the switch
    # between its neighbours put at the end of the first (a guess; the collocation moves it)
    arcs = [(i, v) for i, v in enumerate(tau) if np.isfinite(v)]
    return tuple(float(edges[i + 1]) / _T for (i, a), (_, b) in zip(arcs, arcs[1:]) if round(a) != round(b))


def _nd_states(position: np.ndarray, velocity: np.ndarray) -> np.ndarray:
    """(6, m) canonical states of SI positions and velocities (m, 3)."""
    return np.vstack([np.asarray(position).T / _L, np.asarray(velocity).T / _V])


def _from_history(thrust: Any, hist: Any) -> np.ndarray:
    """The controls (n_u, m) of an indirect history (the law's own optimal controls)."""
    tau = np.asarray(hist.tau, float)
    if thrust.kind == "photon":
        return np.asarray(hist.normal, float).T
    if thrust.kind == "radial":
        return tau[None, :]
    lv = hist.primer
    if thrust.kind == "refined":             # nu* = delta: e is the primer's direction
        e = lv / np.linalg.norm(lv, axis=1)[:, None]
    else:                                    # the thrust direction, at the clipped cone angle
        r_hat = hist.position / np.linalg.norm(hist.position, axis=1)[:, None]
        perp = lv - np.sum(lv * r_hat, axis=1)[:, None] * r_hat
        pn = np.linalg.norm(perp, axis=1)
        p_hat = np.where(pn[:, None] > 1e-14, perp / np.maximum(pn, 1e-300)[:, None], 0.0)
        e = np.cos(hist.cone)[:, None] * r_hat + np.sin(hist.cone)[:, None] * p_hat
    return np.vstack([tau, e.T])


def _crude_controls(thrust: Any, x: np.ndarray, outward: bool) -> np.ndarray:
    """Full thrust in the plane of r_hat and the velocity, across the Sun line as far as the law
    allows, towards the motion when going out."""
    r, v = x[0:3], x[3:6]
    r_hat = r / np.linalg.norm(r, axis=0)
    w = v - np.sum(v * r_hat, axis=0) * r_hat
    w = (1.0 if outward else -1.0) * w / np.linalg.norm(w, axis=0)
    cone = {"refined": 0.5 * math.pi, "photon": math.atan(math.sqrt(0.5))}.get(
        thrust.kind, math.acos(max(thrust.cos_max, 0.0)))
    e = math.cos(cone) * r_hat + math.sin(cone) * w
    ones = np.ones((1, x.shape[1]))
    return {"radial": ones, "photon": e}.get(thrust.kind, np.vstack([ones, e]))


def _elements(x: np.ndarray) -> tuple[float, ...]:
    """(a [m], e, i, raan, argp, nu) of a canonical state (6,) (e clipped to 0.9, a hyperbola
    taken as the circle of its radius; raan 0 in the ecliptic, argp 0 on a circle)."""
    r, v = x[:3], x[3:]
    rn = float(np.linalg.norm(r))
    hv = np.cross(r, v)
    ev = np.cross(v, hv) - r / rn
    e = float(np.linalg.norm(ev))
    a = 1.0 / (2.0 / rn - float(v @ v))
    a, e = (a, min(e, 0.9)) if 0.0 < a < 900.0 else (rn, 0.0)
    i = math.acos(max(-1.0, min(1.0, hv[2] / np.linalg.norm(hv))))
    node = np.cross([0.0, 0.0, 1.0], hv)
    raan = math.atan2(node[1], node[0]) if np.linalg.norm(node) > 1e-12 else 0.0
    e = e if e > 1e-10 else 0.0
    argp = anomaly_of(Orbit(a * _L, e, i, raan), ev) if e else 0.0
    return a * _L, e, i, raan, argp, anomaly_of(Orbit(a * _L, e, i, raan, argp), r)


def _end_elements(departure: Any, arrival: Any, tof_nd: float) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """The elements (a, e, i, raan, argp, nu) of both ends (escape: the circle of the escape
    radius in the departure plane; a target: its orbit at ``tof_nd``)."""
    if isinstance(departure, StateDeparture):
        e0 = _elements(departure.state(np.zeros(0)))
    else:
        o = departure.orbit
        e0 = (o.a, o.e, o.i, o.raan, o.argp, 0.0 if departure.nu is None else departure.nu)
    if isinstance(arrival, OrbitArrival):
        o = arrival.orbit
        e1 = (o.a, o.e, o.i, o.raan, o.argp, 0.0)
    elif isinstance(arrival, EscapeGoal):
        e1 = (arrival.radius, 0.0, *e0[2:5], 0.0)
    else:
        e1 = _elements(np.asarray(arrival.trajectory.state(tof_nd), float))
    return e0, e1


def _edelbaum(thrust: Any, e0: tuple, e1: tuple) -> float:
    """Edelbaum's flight time between the circles of the two ends (canonical), at the law's
    transverse thrust at their mean radius."""
    a0, a1 = e0[0] / _L, e1[0] / _L
    di = math.acos(max(-1.0, min(1.0, float(Orbit(*e0[:5]).normal @ Orbit(*e1[:5]).normal))))
    v0, v1 = a0 ** -0.5, a1 ** -0.5
    dv = math.sqrt(max(v0 * v0 + v1 * v1 - 2.0 * v0 * v1 * math.cos(0.5 * math.pi * di), 1e-6))
    return dv * math.sqrt(a0 * a1) ** thrust.exponent / (thrust.a_nd * thrust.transverse)


def _crude(thrust: Any, departure: Any, arrival: Any, tof: float | None,
           revolutions: float | None) -> GuessSamples:
    """The crude guess (module docstring), canonical."""
    e0, e1 = _end_elements(departure, arrival, 0.0 if tof is None else tof / _T)
    t1 = tof / _T if tof is not None else _edelbaum(thrust, e0, e1)
    if isinstance(arrival, TargetArrival):
        e1 = _end_elements(departure, arrival, t1)[1]
    s = np.linspace(0.0, 1.0, 401)
    el = np.array([np.interp(s, [0.0, 1.0], [a, b]) for a, b in zip(e0[:5], e1[:5])])
    rate = (el[0] / _L) ** -1.5
    sweep = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(s))]) * t1
    if revolutions is not None:
        sweep = sweep * (2.0 * math.pi * revolutions / max(sweep[-1], 1e-12))
    lat = e0[4] + e0[5] + sweep                    # argument of latitude
    x = np.column_stack([orbit_state(Orbit(*el[:, k]), lat[k] - el[4, k], np) for k in range(s.size)])
    return GuessSamples(t1, s * t1, x, _crude_controls(thrust, x, e1[0] >= e0[0]))
