"""The compiled kernels of the 3-D transfer: canonical equations, tangents, extremals.

* :func:`canonical_rhs`: dy/dt = (dH*/dlam, -dH*/dx) for the twelve Cartesian states and
  costates, by differentiating :func:`~esail.transfer.spatial.laws.spatial_hamiltonian`
  (forward-mode duals, as the planar kernels).
* :func:`variational_rhs`: ``k`` tangent vectors appended (the shooting Jacobian).
* :class:`SpatialPropagator`: an extremal through the heyoka Taylor integrator, with the
  law's mode as runtime parameters, each mode's exit as a terminal event and the saltation of
  the tangents at each switch (the Jacobian stays exact across bang-off switches). A law whose
  modes need different expressions (the classical cone limit) runs one compiled system per
  form and changes system at the switch.
"""

from __future__ import annotations

import math
import threading
from typing import Any, ClassVar, Sequence

import numpy as np

from ...core.propagate import NUMPY_OPS, Event, OdeSystem, Propagator
from ...core.propagate.dual import Dual, DualOps, gradient, new_tag
from .. import work
from ..kernels import ON_SURFACE, Extremal
from ..work import WorkMeter
from .laws import N_PAR, N_STATE, PAR_NAMES, STATE_NAMES, SpatialLaw, exit_event, primer_split, spatial_hamiltonian

__all__ = ["canonical_rhs", "variational_rhs", "ode_system", "SpatialExtremal", "SpatialPropagator",
           "primer_angle"]

#: Taylor steps of one propagation at most: about 15 times the most a verified 3-D extremal of the
#: docs takes (a 1300-day rendezvous: ~3000 steps with its tangents); a shooting iterate that dives
#: at the Sun took 500 000 steps (146 s) before this limit was lowered, and fails fast now.
MAX_STEPS_PER_ARC = 50_000


def canonical_rhs(y: Sequence[Any], p: Sequence[Any], ops: Any, exponent: float = 1.0,
                  kind: str = "axial") -> list[Any]:
    """dy/dt = (dH/dlam, -dH/dx) for y = (x, lam), H* from :func:`spatial_hamiltonian`.

    Parameters
    ----------
    y : sequence
        States and costates (canonical; floats, arrays or heyoka expressions).
    p : sequence
        The mode's parameters.
    ops : object
        The operations of the propagation layer (or its differentiating wrapper).
    exponent : float
        The thrust's exponent n of (r_E/r)^n.
    kind : str
        The mode's form of H' ("axial", "perp", "photon").

    Returns
    -------
    list
        dy/dt, 12 entries.
    """
    g = gradient(lambda yy, o: spatial_hamiltonian(yy, p, o, exponent, kind), list(y), ops)
    n = N_STATE // 2
    return [g[n + i] for i in range(n)] + [-g[i] if not (type(g[i]) is float and g[i] == 0.0) else 0.0
                                           for i in range(n)]


def variational_rhs(y: Sequence[Any], p: Sequence[Any], ops: Any, k: int, exponent: float = 1.0,
                    kind: str = "axial") -> list[Any]:
    """The canonical equations followed by ``k`` tangent vectors dw_j/dt = (df/dy) w_j.

    Parameters
    ----------
    y : sequence
        (y12, w_1, ..., w_k).
    p : sequence
        The mode's parameters.
    ops : object
        The operations of the propagation layer.
    k : int
        Number of tangent vectors.
    exponent : float
        The thrust's exponent n.
    kind : str
        The mode's form of H'.

    Returns
    -------
    list
        dy/dt, 12 (1 + k) entries.
    """
    tag = new_tag()
    base = [Dual(y[i], [y[N_STATE * (j + 1) + i] for j in range(k)], tag) for i in range(N_STATE)]
    f = canonical_rhs(base, p, DualOps(ops), exponent, kind)
    vals, tans = [], [[] for _ in range(k)]
    for fi in f:
        if isinstance(fi, Dual) and fi.tag == tag:
            vals.append(fi.v)
            for j in range(k):
                tans[j].append(fi.d[j])
        else:
            vals.append(fi)
            for j in range(k):
                tans[j].append(0.0)
    return vals + [x for col in tans for x in col]


def ode_system(k: int, exponent: float, kind: str) -> OdeSystem:
    """The OdeSystem of a 3-D extremal with ``k`` tangents on modes of form ``kind``.

    Parameters
    ----------
    k : int
        Number of tangent vectors.
    exponent : float
        The thrust's exponent n.
    kind : str
        The form of H' ("axial", "perp", "photon").

    Returns
    -------
    OdeSystem
        The system.
    """
    names = list(STATE_NAMES) + [f"w{j}_{s}" for j in range(k) for s in STATE_NAMES]
    tag = f"_n{exponent:g}".replace(".", "p")
    if k == 0:
        def rhs(t, y, p, ops):
            return canonical_rhs(y, p, ops, exponent, kind)
    else:
        def rhs(t, y, p, ops):
            return variational_rhs(y, p, ops, k, exponent, kind)
    return OdeSystem(f"esail_mintime3d_{kind}_k{k}{tag}", tuple(names), PAR_NAMES, rhs)


def primer_angle(y: np.ndarray) -> float:
    """The primer cone angle delta in [0, pi] of a state (12,) [rad].

    Parameters
    ----------
    y : numpy.ndarray
        The state and costates.

    Returns
    -------
    float
        atan2(lam_perp, lam_rad).
    """
    _r, lam_rad, perp2, _lam = primer_split(y, NUMPY_OPS)
    return math.atan2(math.sqrt(max(float(perp2), 0.0)), float(lam_rad))


class SpatialExtremal(Extremal):
    """One integrated 3-D extremal (canonical units).

    Parameters
    ----------
    success : bool
        Whether it reached t1.
    message : str
        What happened.
    t1 : float
        The final time [-].
    y1 : numpy.ndarray
        State and costates at t1 (12,).
    w1 : numpy.ndarray or None
        The tangents there (12, k).
    switch_t : list of float
        The times the mode changed [-].
    modes : list of int
        The mode on each arc.
    arcs : list of tuple
        (t_a, t_b, DenseOutput) per arc (dense runs only).
    n_steps : int
        Integration steps taken.
    """

    n_state: ClassVar[int] = N_STATE


_LOCAL = threading.local()
_RHS: dict[tuple[float, str], Any] = {}
_RHS_LOCK = threading.Lock()


def _propagator(k: int, exponent: float, kind: str, perp: bool, rtol: float, backend: str) -> Propagator:
    cache = getattr(_LOCAL, "cache", None)
    if cache is None:
        cache = _LOCAL.cache = {}
    key = (k, float(exponent), kind, bool(perp), float(rtol), backend)
    prop = cache.get(key)
    if prop is None:
        def ev_fn(t, y, p, ops, _perp=perp):
            return exit_event(y, p, ops, _perp)
        ev = Event("mode_exit_perp" if perp else "mode_exit", ev_fn, terminal=True, direction=-1)
        # the photon law's tangents make a large system (~5500 terms): compact mode compiles it in
        # seconds instead of minutes, at ~30% more per step (measured on the k = 6 system)
        prop = cache[key] = Propagator(ode_system(k, exponent, kind), rtol=rtol, events=[ev], backend=backend,
                                       max_steps=MAX_STEPS_PER_ARC, compact_mode=kind == "photon" and k > 0)
    return prop


def rhs_function(exponent: float, kind: str, backend: str = "heyoka"):
    """``f(y, pars) -> dy/dt`` (12,): heyoka's compiled function of the integrator's own
    expressions (or numpy for the scipy backend).

    Parameters
    ----------
    exponent : float
        The thrust's exponent n.
    kind : str
        The form of H'.
    backend : str
        "heyoka" or "scipy".

    Returns
    -------
    callable
        The function.
    """
    key = (float(exponent), kind, backend)
    with _RHS_LOCK:
        fn = _RHS.get(key)
    if fn is not None:
        return fn
    if backend == "heyoka":
        import heyoka as hy

        from ...core.propagate import heyoka_ops

        xs = list(hy.make_vars(*STATE_NAMES))
        ps = [hy.par[i] for i in range(N_PAR)]
        exprs = [e if isinstance(e, hy.expression) else hy.expression(float(e))
                 for e in canonical_rhs(xs, ps, heyoka_ops(), exponent, kind)]
        cf = hy.cfunc(exprs, vars=xs)
        n_used = {"axial": 4, "perp": 3, "photon": 1, "off": 0, "smooth": 4}[kind]   # the highest par[] used, + 1

        def fn(y, pars, _cf=cf, _n=n_used):
            return _cf(y, pars=np.ascontiguousarray(pars[:_n])) if _n else _cf(y)
    else:
        system = ode_system(0, exponent, kind)

        def fn(y, pars, _s=system):
            return _s.evaluate(0.0, y, pars)
    with _RHS_LOCK:
        _RHS[key] = fn
    return fn


class SpatialPropagator:
    """Integrates 3-D extremals of one law with ``k`` tangent vectors.

    Parameters
    ----------
    law : SpatialLaw
        The control law.
    a_c_nd : float
        a_c r_E^n, canonical [-].
    k : int
        Number of tangent vectors.
    rtol : float
        Integration tolerance [-].
    max_switches : int
        Switches at most before an extremal is given up.
    backend : str
        "heyoka" or "scipy".
    meter : WorkMeter or None
        The search's work meter.
    """

    def __init__(self, law: SpatialLaw, a_c_nd: float, k: int = 0, rtol: float = 1e-12,
                 max_switches: int = 600, backend: str = "heyoka", meter: WorkMeter | None = None) -> None:
        self.law = law
        self.a_c_nd = float(a_c_nd)
        self.k = int(k)
        self.rtol = float(rtol)
        self.max_switches = int(max_switches)
        self.meter = meter
        self.backend = backend
        self._pars = [np.array(m.pars(self.a_c_nd)) for m in law.modes]
        self._props = {m.system: _propagator(self.k, law.exponent, m.kind, m.perp_event, rtol, backend)
                       for m in law.modes}
        self._fs = {m.kind: rhs_function(law.exponent, m.kind, backend) for m in law.modes}
        # the kernels without tangents answer whether an arc starts on its exit surface (ON_SURFACE)
        self._surface = {m.system: _propagator(0, law.exponent, m.kind, m.perp_event, rtol, backend)
                         for m in law.modes}

    def f(self, y: np.ndarray, mode: int) -> np.ndarray:
        """dy/dt (12,) on ``mode`` at ``y``.

        Parameters
        ----------
        y : numpy.ndarray
            State and costates (at least 12 entries).
        mode : int
            The mode index.

        Returns
        -------
        numpy.ndarray
            The derivative.
        """
        m = self.law.modes[mode]
        return self._fs[m.kind](np.ascontiguousarray(y[:N_STATE], dtype=float), self._pars[mode])

    def propagate(self, y0: np.ndarray, t1: float, w0: np.ndarray | None = None, dense: bool = False,
                  t0: float = 0.0, mode: int | None = None) -> SpatialExtremal:
        """Integrate from (t0, y0) to t1 with the law's switches; ``w0`` (12, k) initial tangents.

        Parameters
        ----------
        y0 : numpy.ndarray
            Initial state and costates (12,).
        t1 : float
            Final time [-].
        w0 : numpy.ndarray or None
            Initial tangents (12, k) (needed when k > 0).
        dense : bool
            Keep the continuous output.
        t0 : float
            Initial time [-].
        mode : int or None
            The initial mode (None: from the primer).

        Returns
        -------
        SpatialExtremal
            The extremal; the steps are charged to the meter.
        """
        ex = self._run(np.asarray(y0, dtype=float)[:N_STATE].copy(), float(t0), float(t1), w0, dense, mode)
        work.charge(self.meter, ex.n_steps * (1 + self.k))
        return ex

    def _run(self, y: np.ndarray, t: float, t1: float, w0: np.ndarray | None, dense: bool,
             mode: int | None) -> SpatialExtremal:
        law, k = self.law, self.k
        mode = law.mode_index(primer_angle(y)) if mode is None else mode
        w = np.array(w0, dtype=float).reshape(N_STATE, k) if k else None
        switch_t: list[float] = []
        modes, arcs = [mode], []
        n_steps = stalls = 0
        while True:
            prop = self._props[law.modes[mode].system]
            ya = np.concatenate([y, w.T.ravel()]) if k else y
            res = self._arc(prop, ya, t, t1, mode, dense)
            if dense and res.dense is not None:
                arcs.append((t, res.t_final, res.dense))
            n_steps += res.n_steps
            if not res.success:
                return SpatialExtremal(False, f"integration failed at t = {res.t_final:.6g}: {res.message}", t1,
                                       res.y_final[:N_STATE], None, switch_t, modes, arcs, n_steps)
            y = res.y_final[:N_STATE].copy()
            if k:
                w = res.y_final[N_STATE:].reshape(k, N_STATE).T.copy()
            if res.status != 1:
                break
            t_s = res.t_final
            stalls = stalls + 1 if t_s - t <= 1e-9 else 0
            if len(switch_t) >= self.max_switches or stalls > 3:
                why = "chattering (switches without progress)" if stalls > 3 else \
                    f"more than {self.max_switches} switches"
                return SpatialExtremal(False, f"{why} near t = {t_s:.6g}", t1, y, None, switch_t, modes, arcs, n_steps)
            upper = primer_angle(y) > law.modes[mode].centre
            new = law.neighbour(mode, upper)
            if k:
                w = self._saltation(y, w, mode, new)
            t, mode = t_s, new
            switch_t.append(t_s)
            modes.append(mode)
        return SpatialExtremal(True, "reached t1", t1, y, w, switch_t, modes, arcs, n_steps)

    def _arc(self, prop: Propagator, ya: np.ndarray, t: float, t1: float, mode: int, dense: bool) -> Any:
        """One arc on ``mode`` from (t, ya) to t1 or its exit; an arc that starts on its exit surface as
        heyoka sees it (:data:`~esail.transfer.kernels.ON_SURFACE`) first crosses the start window as a leg
        of its own, else heyoka misses an exit inside the first step
        (:func:`~esail.core.propagate.lead_in_edges`)."""
        pars = self._pars[mode]
        m = self.law.modes[mode]
        y = ya[:N_STATE]
        g = exit_event(y, pars, NUMPY_OPS, m.perp_event)
        if abs(g) <= ON_SURFACE * math.sqrt(y[9] * y[9] + y[10] * y[10] + y[11] * y[11]) and \
                self._surface[m.system].event_zero(y, t, pars):
            return prop.advance_from_surface(ya, t, t1, pars, dense)
        return prop.propagate(ya, t, t1, pars, dense=True) if dense else prop.advance(ya, t, t1, pars)

    def event_gradient(self, y: np.ndarray, mode: int) -> np.ndarray:
        """The gradient (12,) of ``mode``'s exit event at ``y``.

        Parameters
        ----------
        y : numpy.ndarray
            State and costates.
        mode : int
            The mode.

        Returns
        -------
        numpy.ndarray
            d g / d y.
        """
        m = self.law.modes[mode]
        p = self._pars[mode]
        r_vec, lam_v = np.asarray(y[:3], float), np.asarray(y[9:12], float)
        r = float(np.linalg.norm(r_vec))
        lam = float(np.linalg.norm(lam_v))
        r_hat = r_vec / r
        lam_rad = float(r_hat @ lam_v)
        d_rad_r = (lam_v - lam_rad * r_hat) / r       # d(r_hat . lam_v)/dr
        g_r = p[4] * d_rad_r
        g_l = p[4] * r_hat - p[6] * (lam_v / lam if lam > 0.0 else 0.0)
        if m.perp_event:    # lam_perp = sqrt(|lam_v|^2 - lam_rad^2)
            perp = math.sqrt(max(lam * lam - lam_rad * lam_rad, 0.0))
            if perp > 0.0:
                g_r = g_r - p[5] * lam_rad * d_rad_r / perp
                g_l = g_l + p[5] * (lam_v - lam_rad * r_hat) / perp
        grad = np.zeros(N_STATE)
        grad[:3], grad[9:12] = g_r, g_l
        return grad

    def _saltation(self, y: np.ndarray, w: np.ndarray, old: int, new: int) -> np.ndarray:
        """w+ = w- + (f+ - f-) (grad g . w-) / (grad g . f-) at a switch on mode ``old``'s exit."""
        grad = self.event_gradient(y, old)
        f_old, f_new = self.f(y, old), self.f(y, new)
        g_dot = float(grad @ f_old)
        if g_dot == 0.0:
            return w
        return w + np.outer(f_new - f_old, grad @ w) / g_dot
