"""An independent check of the 3-D indirect solutions: direct collocation with CasADi and IPOPT.

The minimum-time problem is transcribed without costates or switching functions (Betts 2010,
Sec. 4.6, separated Hermite-Simpson): the Cartesian state (position, velocity; canonical units
of :data:`esail.scales.HELIO`, 1 au and GM_sun = 1) at the nodes and midpoints of a mesh of the
normalised time s in [0, 1] (t = s t1), the controls at the same points, the flight time t1,
and, at an orbit end with a free phase, the true anomaly there; IPOPT minimises t1.

The controls are written without angles, so that no atan2 meets the singular attitudes (thrust
off, primer along the Sun line). Every E-sail law of Quarta & Mengali (2016) gives a thrust in
the plane of the Sun line r_hat and a unit vector w_hat across it, a_c (r_E/r)^n tau
(a_r(nu) r_hat + a_p(nu) w_hat), and over all (nu, w_hat) the direction e = cos(nu) r_hat +
sin(nu) w_hat is any unit vector; so the decision variables are the throttle tau in [0, 1] and
the 3-vector e with |e| <= 1:

* refined (circle form, Eq. 31): a = a_c (r_E/r) tau (d r_hat + R e); |e| = 1 is the circle
  a_r = d + R cos(nu), a_p = R sin(nu) for nu = 2 alpha_n in [0, pi] (the law's pitch range
  folded: :meth:`~esail.transfer.hamiltonian.CircleLaw.h_prime_unit`), and the ball |e| < 1 adds
  nothing a throttle does not already reach (each point of it is tau' times a point of the sphere);
* classical (Eq. 3): a = a_c (r_E/r)^n tau e with e . r_hat >= cos(alpha_max);
* radial (Eq. 1): a = a_c (r_E/r)^n tau r_hat (tau only);
* ideal photon sail: a = a_c (r_E/r)^2 (n . r_hat)^2 n with the sail normal n (|n| <= 1,
  n . r_hat >= 0, no throttle).

The Hamiltonian is linear in the thrust vector, so these convex relaxations change no optimum:
it lies on |e| = 1 and tau in {0, 1} off singular arcs, which :attr:`DirectResult3D.tau` shows.

Boundary conditions are those of :mod:`.boundary`: an orbit end with a free phase ties the state
to the Keplerian orbit at a free true anomaly (:func:`.direct_guess.orbit_state`, the formula of
:func:`.boundary.orbit_state_nd` in CasADi symbols); a fixed point or a departure state fixes it;
a moving target is matched at t1 through its ``state``/``rate`` (a CasADi callback); an escape
requires |r(t1)| = R, optionally |v(t1)| = V, and |r(t)| >= r_min at every node and midpoint.

The mesh is fixed: uniform, and five times denser around the guess's throttle switches, where a
bang-off control needs the nodes (with the indirect guess the flight times then agree to a few
1e-7 on 101 nodes, against a few 1e-6 uniform). Free phase durations, a switch on each phase
boundary, were tried and dropped: the NLP stretches a phase's segments and exploits their
coarseness.

The initial guess (:mod:`.direct_guess`) is an indirect result interpolated onto the mesh (the
cross-check: IPOPT then finds the direct method's own optimum near it), a coarser
:class:`DirectResult3D` (a mesh refinement), or a crude one: the orbital elements interpolated
linearly over the flight time of :class:`DirectOptions3D` (or an Edelbaum estimate of it).
The NLP has many local optima close together (a switch that would have to cross nodes), so a
crude start may end some 1e-4 slower: solve a coarse mesh first (``nodes=31, refine=(101,)``).
CasADi is an optional dependency.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from enum import IntEnum
from typing import Any

import numpy as np

from ...constants import DAY
from ...errors import InputError, check_range
from ...scales import HELIO
from ..direct import available  # noqa: F401 - whether CasADi is installed, as the planar check
from ..hamiltonian import CircleLaw, ClassicalLaw, RadialLaw, thrust_scale_nd
from .boundary import (EscapeGoal, OrbitArrival, OrbitDeparture, StateDeparture, TargetArrival,
                       check_goal)
from .direct_guess import GuessSamples, anomaly_of, guess_samples, orbit_state, tau_switches
from .laws import SpatialLaw, spatial_law
from .orbits import Orbit

__all__ = ["DirectStatus3D", "DirectOptions3D", "DirectResult3D", "direct_transfer_3d"]

_L, _V, _T = HELIO.length, HELIO.velocity, HELIO.time
# IPOPT from an indirect guess, two ways (DirectOptions3D.warm_start). "close", the cross-check:
# the throttle a step at the switches, the barrier from mu = 1e-8, a small bound push and mu-based
# bound multipliers, so that IPOPT stays on the guess's optimum. Measured in session 13 on the five
# size-change rows (Venus, Mercury, Mars, circles and mean orbits; 201 nodes, Mercury's circle 301):
# all converge in 28-86 iterations; with the adaptive barrier from 1e-4 (the start before) Mercury's
# circle ran 400 iterations without converging, also with the step; with the monotone barrier from
# 1e-8 Mars's circle ended "infeasible" (from 1e-6: Mercury's circle did not converge). "loose",
# the second opinion's (it looks for a shorter optimum nearby): the throttle as sampled and the
# adaptive barrier from 1e-4 (on 61 uniform nodes IPOPT's default start left the guess for an
# optimum 7e-4 slower, Earth-Mars). Not from a coarser direct solution (its switches may move).
_WARM = {"close": {"mu_init": 1e-8, "bound_push": 1e-6, "bound_frac": 1e-6, "bound_mult_init_method": "mu-based"},
         "loose": {"mu_init": 1e-4, "bound_push": 1e-6, "bound_frac": 1e-6, "bound_mult_init_method": "mu-based"}}


class DirectStatus3D(IntEnum):
    """The outcome of :func:`direct_transfer_3d` (IPOPT's return status, grouped)."""

    OK = 0                 #: Solve_Succeeded
    ACCEPTABLE = 1         #: Solved_To_Acceptable_Level (a looser tolerance met)
    ITERATION_LIMIT = 2    #: Maximum_Iterations_Exceeded
    INFEASIBLE = 3         #: Infeasible_Problem_Detected or a failed restoration phase
    FAILED = 4             #: any other stop (evaluation errors, search direction too small, ...)


_IPOPT_STATUS = {"Solve_Succeeded": DirectStatus3D.OK,
                 "Solved_To_Acceptable_Level": DirectStatus3D.ACCEPTABLE,
                 "Maximum_Iterations_Exceeded": DirectStatus3D.ITERATION_LIMIT,
                 "Infeasible_Problem_Detected": DirectStatus3D.INFEASIBLE,
                 "Restoration_Failed": DirectStatus3D.INFEASIBLE}


@dataclass(frozen=True, kw_only=True)
class DirectOptions3D:
    """Options of :func:`direct_transfer_3d`: the mesh, the crude guess and IPOPT's budget.

    Parameters
    ----------
    nodes : int
        Mesh nodes (segment ends; Hermite-Simpson adds a midpoint to each segment), in [5, 20001].
    refine : tuple of int
        Node counts solved after the first, each started from the last solution (a mesh
        refinement; empty: none).
    cluster : bool
        Gather nodes around the guess's switches (five times denser within about two uniform
        spacings), where a bang-off control needs them (the mesh stays fixed).
    revolutions : float or None
        Revolutions of the crude guess about the Sun (None: those of its interpolated orbits over
        the guessed flight time). Unused with a ``guess``.
    tof : float or None
        Flight time of the crude guess [s] (None: an Edelbaum estimate). Unused with a ``guess``.
    max_iter : int
        IPOPT's iteration limit per solve (the budget; no wall-clock limit).
    tolerance : float
        IPOPT's convergence tolerance [-].
    print_level : int
        IPOPT's print level (0: silent).
    warm_start : str
        How IPOPT starts from an indirect guess: ``"close"`` (the cross-check: the throttle a step
        at the extremal's switches and the barrier from 1e-8, so that IPOPT stays on the guess's
        optimum) or ``"loose"`` (the throttle as sampled and an adaptive barrier from 1e-4:
        free to leave it for a shorter optimum nearby; the second opinion's start). Unused without
        an indirect guess.
    """

    nodes: int = 101
    refine: tuple[int, ...] = ()
    cluster: bool = True
    revolutions: float | None = None
    tof: float | None = None
    max_iter: int = 3000
    tolerance: float = 1e-10
    print_level: int = 0
    warm_start: str = "close"

    def __post_init__(self) -> None:
        if self.warm_start not in _WARM:
            raise InputError(f"warm_start = {self.warm_start!r}: valid values 'close', 'loose'")
        for n in (self.nodes, *self.refine):
            check_range("nodes", n, 5, 20_001)
        check_range("max_iter", self.max_iter, 1, 1e6)
        check_range("tolerance", self.tolerance, 1e-14, 1e-2)
        if self.tof is not None:
            check_range("tof", self.tof, 0.0, 1e4 * DAY * 365.25, lo_open=True, unit="s")
        if self.revolutions is not None:
            check_range("revolutions", self.revolutions, 0.0, 1e3)


@dataclass(frozen=True)
class DirectResult3D:
    """Outcome of the 3-D collocation solve (SI, the frame of the boundary conditions).

    Parameters
    ----------
    success : bool
        IPOPT converged (``status`` OK or ACCEPTABLE).
    status : DirectStatus3D
        The outcome.
    message : str
        What happened, in words.
    tof : float
        Flight time [s] (nan unless ``success``).
    t : numpy.ndarray
        Times of the mesh nodes [s] (m,).
    position : numpy.ndarray
        Position at the nodes [m] (m, 3).
    velocity : numpy.ndarray
        Velocity at the nodes [m/s] (m, 3).
    acceleration : numpy.ndarray
        Thrust acceleration at the nodes [m/s^2] (m, 3).
    tau : numpy.ndarray
        Throttle at the nodes [-] (m,) (ones for the photon sail).
    direction : numpy.ndarray
        The control vector e (refined, classical), the sail normal n (photon) or r_hat (radial) at
        the nodes [-] (m, 3).
    min_radius : float
        Smallest solar distance over the nodes and midpoints [m].
    iterations : int
        IPOPT iterations (all meshes together).
    ipopt_status : str
        IPOPT's return status on the last mesh.
    nodes : int
        Mesh nodes of the last mesh.
    switch_times : tuple of float
        Where the throttle crosses 1/2 [s] (linear between nodes; empty for the photon sail).
    nu0, nu1 : float
        True anomaly at the departure and arrival orbit [rad] (nan where the end is no orbit).
    max_violation : float
        IPOPT's final constraint violation (canonical) [-].
    seconds : float
        Wall time [s] (information only; the budget is in iterations).
    costates_nd : numpy.ndarray
        The multipliers of the Simpson defects (6, nodes - 1), canonical: estimates of the
        costates (lam_r, lam_v) at the segments' midpoints up to one common factor (a discrete
        adjoint, Betts 2010, Sec. 4.11); the seed of an indirect method.
    """

    success: bool
    status: DirectStatus3D
    message: str
    tof: float
    t: np.ndarray = field(repr=False)
    position: np.ndarray = field(repr=False)
    velocity: np.ndarray = field(repr=False)
    acceleration: np.ndarray = field(repr=False)
    tau: np.ndarray = field(repr=False)
    direction: np.ndarray = field(repr=False)
    min_radius: float
    iterations: int
    ipopt_status: str
    nodes: int
    switch_times: tuple[float, ...] = ()
    nu0: float = math.nan
    nu1: float = math.nan
    max_violation: float = math.nan
    seconds: float = 0.0
    costates_nd: np.ndarray = field(default_factory=lambda: np.zeros((6, 0)), repr=False)

    @property
    def tof_days(self) -> float:
        """The flight time [days]."""
        return self.tof / DAY


def direct_transfer_3d(departure: Any, arrival: Any, a_c: float, model: Any = "refined", *,
                       alpha_max: float | None = None, guess: Any = None,
                       options: DirectOptions3D | None = None) -> DirectResult3D:
    """Minimum-time 3-D transfer of a sail by direct collocation (SI in and out).

    Parameters
    ----------
    departure : Orbit, OrbitDeparture or StateDeparture
        Where the sail leaves (an Orbit: free phase).
    arrival : Orbit, OrbitArrival, TargetArrival or EscapeGoal
        Where it must arrive (an Orbit: free phase; a PointArrival is a fixed TargetArrival).
    a_c : float
        Characteristic acceleration [m/s^2], in (0, 0.01].
    model : str or ThrustModel
        "refined" (default), "circle", "classical", "radial", "photon", or an instance.
    alpha_max : float or None
        The classical model's cone limit [rad].
    guess : SpatialTransferResult, DirectResult3D or None
        A converged indirect result (its history interpolated onto the mesh: the cross-check),
        a successful coarser direct result (a mesh refinement), or None (the crude guess of
        ``options``).
    options : DirectOptions3D or None
        The mesh, the crude guess and IPOPT's budget.

    Returns
    -------
    DirectResult3D
        The solution (``success`` False with IPOPT's status when it failed).

    Raises
    ------
    InputError
        For out-of-range inputs, an unusable ``guess`` or an escape radius inside the
        departure orbit.
    """
    o = DirectOptions3D() if options is None else options
    check_range("a_c", a_c, 0.0, 0.01, lo_open=True, unit="m/s^2")
    if isinstance(departure, Orbit):
        departure = OrbitDeparture(departure)
    if isinstance(arrival, Orbit):
        arrival = OrbitArrival(arrival)
    check_goal(departure, arrival)
    law, a_c = spatial_law(model, alpha_max, a_c)
    thrust = _Thrust.of(law, thrust_scale_nd(a_c, law.exponent, HELIO))
    t_start = time.perf_counter()
    res = guess
    for n in (o.nodes, *o.refine):
        res = _solve_mesh(thrust, departure, arrival, res, n, o, t_start)
        if not res.success:
            break
    return res


def _solve_mesh(thrust: _Thrust, departure: Any, arrival: Any, guess: Any, nodes: int, o: DirectOptions3D,
                t_start: float) -> DirectResult3D:
    """Solve on ``nodes`` nodes (gathered around the guess's switches) from ``guess``."""
    g = guess_samples(thrust, departure, arrival, guess, o.tof, o.revolutions, steps=o.warm_start == "close")
    s = _mesh([t / g.tof for t in g.switches] if o.cluster else [], nodes)
    nlp = _build(thrust, departure, arrival, s)
    _set_guess(nlp, g)
    return _solve(nlp, o, guess.iterations if isinstance(guess, DirectResult3D) else 0, t_start,
                  warm=guess is not None and not isinstance(guess, DirectResult3D))


def _mesh(switches: list[float], nodes: int) -> np.ndarray:
    """``nodes`` nodes on [0, 1], uniform away from the ``switches`` (normalised times) and five
    times denser within about two uniform spacings of each (a fixed mesh: free phase durations
    would let the NLP stretch segments and exploit their coarseness)."""
    h = 1.0 / (nodes - 1)
    fine = np.linspace(0.0, 1.0, 20 * nodes)
    density = np.ones_like(fine)
    for sw in switches:
        density += 4.0 * np.exp(-(((fine - sw) / (2.0 * h)) ** 2))
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * np.diff(fine))])
    return np.interp(np.linspace(0.0, cum[-1], nodes), cum, fine)


# --------------------------------------------------------------------------------------------
# The thrust of each law, written once for CasADi and numpy
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Thrust:
    """The thrust parametrisation of one law (module docstring): a = k(r) g(r_hat, u)."""

    kind: str           # "refined", "classical", "radial" or "photon"
    a_nd: float         # a_c r_E^n, canonical
    exponent: float
    d: float = 0.0      # refined: the circle's centre and radius
    R: float = 0.0
    cos_max: float = -1.0   # classical: cos(alpha_max)
    transverse: float = 1.0

    @classmethod
    def of(cls, law: SpatialLaw, a_nd: float) -> "_Thrust":
        p, n, tr = law.planar, law.exponent, max(law.transverse_max, 0.2)
        if p is None:
            return cls("photon", a_nd, n, transverse=tr)
        if isinstance(p, CircleLaw):
            return cls("refined", a_nd, n, d=p.d, R=p.R, transverse=tr)
        if isinstance(p, ClassicalLaw):
            return cls("classical", a_nd, n, cos_max=math.cos(p.alpha_max), transverse=tr)
        if isinstance(p, RadialLaw):
            return cls("radial", a_nd, n, transverse=tr)
        raise InputError(f"model: the law {law.name!r} has no direct transcription (refined, circle, "
                         "classical, radial and photon have)")

    @property
    def n_u(self) -> int:
        return {"radial": 1, "photon": 3}.get(self.kind, 4)

    def acceleration(self, r: Any, u: Any, m: Any) -> list:
        """The three components of the thrust acceleration (canonical), with ``m`` casadi or numpy."""
        rn = m.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
        r_hat = [r[i] / rn for i in range(3)]
        k = self.a_nd / rn ** self.exponent
        if self.kind == "refined":
            return [k * u[0] * (self.d * r_hat[i] + self.R * u[1 + i]) for i in range(3)]
        if self.kind == "classical":
            return [k * u[0] * u[1 + i] for i in range(3)]
        if self.kind == "radial":
            return [k * u[0] * r_hat[i] for i in range(3)]
        c = sum(u[i] * r_hat[i] for i in range(3))
        return [k * c * c * u[i] for i in range(3)]

    def dynamics(self) -> Any:
        """The CasADi function (x (6), u) -> dx/dt (6), canonical."""
        import casadi as ca

        x, u = ca.SX.sym("x", 6), ca.SX.sym("u", self.n_u)
        r = x[0:3]
        r3 = ca.dot(r, r) ** 1.5
        a = self.acceleration(r, u, ca)
        return ca.Function("f", [x, u], [ca.vertcat(x[3:6], *[a[i] - r[i] / r3 for i in range(3)])])

    def constrain(self, opti: Any, X: Any, U: Any) -> None:
        """The admissible controls at every point (columns of X and U)."""
        import casadi as ca

        r = X[0:3, :]
        if self.kind != "photon":
            opti.subject_to(opti.bounded(0.0, U[0, :], 1.0))
        if self.kind == "radial":
            return
        e = U[-3:, :]
        opti.subject_to(opti.bounded(-1.0, ca.vec(e), 1.0))
        opti.subject_to(ca.sum1(e * e) <= 1.0)
        if self.kind == "classical":
            opti.subject_to(ca.sum1(e * r) >= self.cos_max * ca.sqrt(ca.sum1(r * r)))
        elif self.kind == "photon":
            opti.subject_to(ca.sum1(e * r) >= 0.0)


# --------------------------------------------------------------------------------------------
# The NLP
# --------------------------------------------------------------------------------------------


@dataclass
class _Nlp:
    """The collocation NLP being built: the law, the ends, the mesh and the decision variables."""

    thrust: _Thrust
    departure: Any
    arrival: Any
    s: np.ndarray            # the mesh nodes in [0, 1]
    opti: Any = None
    X: Any = None            # (6, 2N + 1): nodes (even columns) and midpoints (odd)
    U: Any = None
    t1: Any = None
    nu0: Any = None          # a variable (free phase), a parameter (a symmetry fixes it) or None
    nu1: Any = None
    nu0_free: bool = False
    simpson: Any = None      # the Simpson defects' constraint (its multipliers: the costates)
    keep: list = field(default_factory=list)   # CasADi callbacks, alive while the NLP is

    @property
    def points(self) -> np.ndarray:
        """The normalised times of the nodes and midpoints (2N + 1,)."""
        mid = 0.5 * (self.s[:-1] + self.s[1:])
        return np.insert(self.s, np.arange(1, self.s.size), mid)


def _build(thrust: _Thrust, departure: Any, arrival: Any, s: np.ndarray) -> _Nlp:
    """Separated Hermite-Simpson collocation on the mesh ``s``, the admissible controls and the
    boundary conditions."""
    import casadi as ca

    nlp = _Nlp(thrust, departure, arrival, s)
    opti = nlp.opti = ca.Opti()
    m = 2 * s.size - 1
    X = nlp.X = opti.variable(6, m)
    U = nlp.U = opti.variable(thrust.n_u, m)
    t1 = nlp.t1 = opti.variable()
    FX = thrust.dynamics().map(m)(X, U)
    h = ca.repmat(ca.DM(np.diff(s)).T, 6, 1) * t1
    xa, xm, xb = X[:, 0:m - 1:2], X[:, 1:m:2], X[:, 2:m:2]
    fa, fm, fb = FX[:, 0:m - 1:2], FX[:, 1:m:2], FX[:, 2:m:2]
    nlp.simpson = xb - xa - h / 6.0 * (fa + 4.0 * fm + fb) == 0
    opti.subject_to(nlp.simpson)
    opti.subject_to(xm - 0.5 * (xa + xb) - h / 8.0 * (fa - fb) == 0)
    thrust.constrain(opti, X, U)
    opti.subject_to(t1 >= 1e-3)
    _departure(nlp)
    _arrival(nlp)
    opti.minimize(t1)
    return nlp


def _symmetric(departure: Any, arrival: Any) -> bool:
    """Whether every departure phase is equivalent (a circle to a coplanar circle or to an
    escape): the free phase is then fixed at the guess's, or the NLP has a flat direction."""
    if not (isinstance(departure, OrbitDeparture) and departure.nu is None and departure.orbit.e == 0.0):
        return False
    if isinstance(arrival, EscapeGoal):
        return True
    return (isinstance(arrival, OrbitArrival) and arrival.orbit.e == 0.0
            and float(departure.orbit.normal @ arrival.orbit.normal) > 1.0 - 1e-12)


def _departure(nlp: _Nlp) -> None:
    import casadi as ca

    dep, opti, x0 = nlp.departure, nlp.opti, nlp.X[:, 0]
    if isinstance(dep, StateDeparture):
        opti.subject_to(x0 == ca.DM(dep.state(np.zeros(0))))
    elif dep.nu is not None:
        opti.subject_to(x0 == ca.DM(orbit_state(dep.orbit, dep.nu, np)))
    else:
        nlp.nu0_free = not _symmetric(dep, nlp.arrival)
        nlp.nu0 = opti.variable() if nlp.nu0_free else opti.parameter()
        opti.subject_to(x0 == orbit_state(dep.orbit, nlp.nu0, ca))


def _arrival(nlp: _Nlp) -> None:
    import casadi as ca

    arr, opti, X, x1 = nlp.arrival, nlp.opti, nlp.X, nlp.X[:, -1]
    if isinstance(arr, OrbitArrival):
        nlp.nu1 = opti.variable()
        opti.subject_to(x1 == orbit_state(arr.orbit, nlp.nu1, ca))
    elif isinstance(arr, TargetArrival):
        if _fixed(arr.trajectory):
            opti.subject_to(x1 == ca.DM(arr.trajectory.state(0.0)))
        else:
            target = _target_function(arr.trajectory)
            nlp.keep.append(target)
            opti.subject_to(x1 == target[0](nlp.t1))
    elif isinstance(arr, EscapeGoal):
        r1 = x1[0:3]
        opti.subject_to(ca.dot(r1, r1) == arr.radius_nd ** 2)
        if arr.speed is not None:
            v1 = x1[3:6]
            opti.subject_to(ca.dot(v1, v1) == (arr.speed / _V) ** 2)
        if arr.min_radius is not None:
            r = X[0:3, :]
            opti.subject_to(ca.sum1(r * r) >= (arr.min_radius / _L) ** 2)
    else:
        raise InputError(f"arrival = {arr!r}: must be an Orbit, OrbitArrival, TargetArrival or EscapeGoal")


def _fixed(trajectory: Any) -> bool:
    """Whether a target does not move (a fixed point: its rate is zero)."""
    return all(not np.any(trajectory.rate(t)) for t in (0.0, 1.0, 10.0))


def _target_function(trajectory: Any) -> tuple:
    """(state(t), rate(t)) of a moving target as CasADi callbacks: the state's derivative is
    the target's ``rate`` and the rate's by central differences."""
    import casadi as ca

    class _Call(ca.Callback):
        def __init__(self, name: str, fn: Any, jac: Any = None) -> None:
            ca.Callback.__init__(self)
            self.fn, self.jac = fn, jac
            self.construct(name, {} if jac is not None else {"enable_fd": True})

        def get_n_in(self) -> int:
            return 1

        def get_n_out(self) -> int:
            return 1

        def get_sparsity_in(self, i: int) -> Any:
            return ca.Sparsity.dense(1, 1)

        def get_sparsity_out(self, i: int) -> Any:
            return ca.Sparsity.dense(6, 1)

        def eval(self, arg: list) -> list:
            return [ca.DM(np.asarray(self.fn(float(arg[0])), float))]

        def has_jacobian(self) -> bool:
            return self.jac is not None

        def get_jacobian(self, name: str, inames: list, onames: list, opts: dict) -> Any:
            t, out = ca.MX.sym("t"), ca.MX.sym("out", 6)
            return ca.Function(name, [t, out], [self.jac(t)], inames, onames, opts)

    rate = _Call("target_rate", trajectory.rate)
    return _Call("target_state", trajectory.state, rate), rate


def _set_guess(nlp: _Nlp, g: GuessSamples) -> None:
    """Set the NLP's initial point from the samples ``g`` interpolated onto the mesh."""
    tq = nlp.points * g.tof
    xs = np.vstack([np.interp(tq, g.t, row) for row in g.x])
    opti = nlp.opti
    opti.set_initial(nlp.X, xs)
    opti.set_initial(nlp.U, np.vstack([np.interp(tq, g.t, row) for row in g.u]))
    opti.set_initial(nlp.t1, g.tof)
    if nlp.nu0 is not None:
        nu0 = anomaly_of(nlp.departure.orbit, xs[0:3, 0])
        (opti.set_initial if nlp.nu0_free else opti.set_value)(nlp.nu0, nu0)
    if nlp.nu1 is not None:
        opti.set_initial(nlp.nu1, anomaly_of(nlp.arrival.orbit, xs[0:3, -1]))


# --------------------------------------------------------------------------------------------
# The solve and the result
# --------------------------------------------------------------------------------------------


def _solve(nlp: _Nlp, o: DirectOptions3D, iterations: int, t_start: float, warm: bool) -> DirectResult3D:
    """IPOPT minimising t1 (started for a guess where ``warm``), and the SI result at the nodes."""
    opti = nlp.opti
    opti.solver("ipopt", {"print_time": False, "expand": False},
                {"print_level": o.print_level, "tol": o.tolerance, "max_iter": o.max_iter, "sb": "yes",
                 "mu_strategy": "adaptive", **(_WARM[o.warm_start] if warm else {})})
    try:
        sol = opti.solve()
        val, stats = sol.value, sol.stats()
    except RuntimeError:
        val, stats = opti.debug.value, opti.stats()
    ret = str(stats.get("return_status", "unknown"))
    status = _IPOPT_STATUS.get(ret, DirectStatus3D.FAILED)
    ok = status in (DirectStatus3D.OK, DirectStatus3D.ACCEPTABLE)
    xs, us = np.asarray(val(nlp.X)), np.asarray(val(nlp.U)).reshape(nlp.thrust.n_u, -1)
    t1 = float(val(nlp.t1))
    xn, un = xs[:, 0::2], us[:, 0::2]
    acc = np.array(nlp.thrust.acceleration(xn[0:3], un, np)) * HELIO.acceleration
    tau = np.ones(xn.shape[1]) if nlp.thrust.kind == "photon" else np.clip(un[0], 0.0, 1.0)
    direction = un[-3:].T if nlp.thrust.kind != "radial" else (xn[0:3] / np.linalg.norm(xn[0:3], axis=0)).T
    msg = f"IPOPT: {ret} after {int(stats.get('iter_count', -1))} iterations on {nlp.s.size} nodes"
    nu0 = float(val(nlp.nu0)) if nlp.nu0 is not None else _fixed_nu(nlp.departure)
    nu1 = float(val(nlp.nu1)) if nlp.nu1 is not None else math.nan
    t = nlp.s * t1 * _T
    return DirectResult3D(ok, status, msg, t1 * _T if ok else math.nan, t, xn[0:3].T * _L, xn[3:6].T * _V,
                          acc.T, tau, direction, float(np.min(np.linalg.norm(xs[0:3], axis=0))) * _L,
                          iterations + int(stats.get("iter_count", 0)), ret, nlp.s.size,
                          tau_switches(t, tau), nu0, nu1, _violation(stats),
                          time.perf_counter() - t_start, np.asarray(val(opti.dual(nlp.simpson))).reshape(6, -1))


def _fixed_nu(departure: Any) -> float:
    nu = getattr(departure, "nu", None)
    return math.nan if nu is None else float(nu)


def _violation(stats: dict) -> float:
    try:
        return float(stats["iterations"]["inf_pr"][-1])
    except (KeyError, IndexError, TypeError):
        return math.nan
