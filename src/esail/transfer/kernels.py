"""The compiled kernels of the transfer: the state-costate dynamics and the extremals.

* :func:`canonical_rhs` gives dy/dt = J grad H* for the eight states of
  :data:`~esail.transfer.hamiltonian.STATE_NAMES`: the motion (Quarta & Mengali 2016, Eqs. 11-14)
  and the Euler-Lagrange equations (Eqs. 19-22), both obtained by differentiating
  :func:`~esail.transfer.hamiltonian.hamiltonian` (forward-mode duals, :mod:`esail.core.propagate.dual`).
* :func:`variational_rhs` appends ``k`` tangent vectors w_j with dw_j/dt = (df/dy) w_j, also by
  differentiation of the same function, for the shooting Jacobian.
* :class:`ExtremalPropagator` integrates an extremal through :mod:`esail.core.propagate`
  (heyoka Taylor integrator): the control law's mode is a runtime parameter, each mode's exit is
  a terminal event on the switching function, and at each switch the mode changes and the
  tangents get the saltation (jump) matrix of the switching surface, so the Jacobian stays
  exact across bang-off switches.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass, field
from typing import Any, ClassVar, Sequence

import numpy as np

from ..core.propagate import Event, OdeSystem, Propagator
from ..core.propagate.dual import Dual, DualOps, gradient, new_tag
from .hamiltonian import N_PAR, N_STATE, PAR_NAMES, STATE_NAMES, ControlLaw, hamiltonian
from . import work
from .work import WorkMeter

__all__ = ["canonical_rhs", "variational_rhs", "exit_event_fn", "ode_system", "Extremal",
           "ExtremalPropagator", "propagator_for"]


def canonical_rhs(y: Sequence[Any], p: Sequence[Any], ops: Any, exponent: float = 1.0) -> list[Any]:
    """dy/dt = (dH/dlam, -dH/dx) for y = (x, lam), H* from :func:`hamiltonian`.

    Parameters
    ----------
    y : sequence
        States and costates (canonical; floats, arrays or heyoka expressions).
    p : sequence
        The mode's parameters (a_c r_E^n, k0_r, k0_theta, k1, ...).
    ops : object
        The operations of the propagation layer (or its differentiating wrapper).
    exponent : float
        The thrust's exponent n of (r_E/r)^n.

    Returns
    -------
    list
        dy/dt, 8 entries.
    """
    g = gradient(lambda yy, o: hamiltonian(yy, p, o, exponent), list(y), ops)
    n = N_STATE // 2
    return [g[n + i] for i in range(n)] + [-g[i] if not _is_zero(g[i]) else 0.0 for i in range(n)]


def _is_zero(x: Any) -> bool:
    return type(x) is float and x == 0.0


def variational_rhs(y: Sequence[Any], p: Sequence[Any], ops: Any, k: int, exponent: float = 1.0) -> list[Any]:
    """The canonical equations followed by k tangent vectors, all from the one Hamiltonian.

    y = (y8, w_1, ..., w_k) with dw_j/dt = (d f / d y8) w_j.

    Parameters
    ----------
    y : sequence
        States and costates (canonical; floats, arrays or heyoka expressions).
    p : sequence
        The mode's parameters (a_c r_E^n, k0_r, k0_theta, k1, ...).
    ops : object
        The operations of the propagation layer (or its differentiating wrapper).
    k : int
        Number of tangent vectors.
    exponent : float
        The thrust's exponent n.

    Returns
    -------
    list
        dy/dt, 8 (1 + k) entries.
    """
    tag = new_tag()
    base = [Dual(y[i], [y[N_STATE * (j + 1) + i] for j in range(k)], tag) for i in range(N_STATE)]
    f = canonical_rhs(base, p, DualOps(ops), exponent)
    vals, tans = [], [[] for _ in range(k)]
    for fi in f:
        if isinstance(fi, Dual) and fi.tag == tag:
            vals.append(fi.v)
            for j in range(k):
                tans[j].append(fi.d[j])
        else:   # independent of the state (dlam_theta/dt = 0)
            vals.append(fi)
            for j in range(k):
                tans[j].append(0.0)
    return vals + [x for col in tans for x in col]


def exit_event_fn(t: Any, y: Sequence[Any], p: Sequence[Any], ops: Any) -> Any:
    """The exit event g = e_u lam_u + e_v lam_v - e_abs |lam| (positive on the mode, zero at its ends).

    Parameters
    ----------
    t : Any
        Time (unused).
    y : sequence
        States and costates.
    p : sequence
        The mode's parameters (the event coefficients are p[4:7]).
    ops : object
        The operations of the propagation layer.

    Returns
    -------
    Any
        g.
    """
    lam_u, lam_v = y[6], y[7]
    return p[4] * lam_u + p[5] * lam_v - p[6] * ops.sqrt(lam_u * lam_u + lam_v * lam_v)


def ode_system(k: int = 0, exponent: float = 1.0) -> OdeSystem:
    """The OdeSystem of the extremal with ``k`` tangent vectors (k = 0: states and costates).

    Parameters
    ----------
    k : int
        Number of tangent vectors.
    exponent : float
        The thrust's exponent n.

    Returns
    -------
    OdeSystem
        The system.
    """
    names = list(STATE_NAMES) + [f"w{j}_{s}" for j in range(k) for s in STATE_NAMES]
    tag = "" if exponent == 1.0 else f"_n{exponent:g}".replace(".", "p")
    if k == 0:
        def rhs(t, y, p, ops):
            return canonical_rhs(y, p, ops, exponent)
    else:
        def rhs(t, y, p, ops):
            return variational_rhs(y, p, ops, k, exponent)
    return OdeSystem(f"esail_mintime_k{k}{tag}", tuple(names), PAR_NAMES, rhs)


@dataclass
class Extremal:
    """One integrated extremal (canonical units).

    Parameters
    ----------
    success : bool
        Whether it reached t1.
    message : str
        What happened.
    t1 : float
        The final time [-].
    y1 : numpy.ndarray
        The state and costates at the final time (8,).
    w1 : numpy.ndarray or None
        The tangents (8, k) there.
    switch_t : list of float
        The times the mode changed [-].
    modes : list of int
        The mode index on each arc (len(switch_t) + 1 entries).
    arcs : list of tuple
        Continuous output per arc: (t_a, t_b, DenseOutput).
    n_steps : int
        Integration steps taken.
    """

    success: bool
    message: str
    t1: float
    y1: np.ndarray
    w1: np.ndarray | None
    switch_t: list[float] = field(default_factory=list)
    modes: list[int] = field(default_factory=list)
    arcs: list[tuple[float, float, Any]] = field(default_factory=list)
    n_steps: int = 0
    n_state: ClassVar[int] = N_STATE     # states and costates (the 3-D extremal: 12)

    def sample(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """States (m, n_state) and mode indices (m,) at times ``t`` (needs dense output)."""
        t = np.asarray(t, dtype=float)
        out = np.empty((len(t), self.n_state))
        mode = np.empty(len(t), dtype=int)
        edges = np.array([a for a, _, _ in self.arcs] + [self.arcs[-1][1]])
        idx = np.clip(np.searchsorted(edges, t, side="right") - 1, 0, len(self.arcs) - 1)
        for k in np.unique(idx):
            sel = idx == k
            a, b, dense = self.arcs[k]
            out[sel] = dense(np.clip(t[sel], dense.t_min, dense.t_max))[:, :self.n_state]
            mode[sel] = self.modes[k]
        return out, mode


class ExtremalPropagator:
    """Integrates extremals of one control law, with ``k`` tangent vectors (0, 2 or 3).

    Parameters
    ----------
    law : ControlLaw
        The control law (:class:`~esail.transfer.hamiltonian.ControlLaw`).
    a_c_nd : float
        a_c r_E^n in canonical units [-].
    k : int
        Number of tangent vectors integrated beside the state (0, 2 or 3).
    rtol : float
        The propagation layer's tolerance [-].
    max_switches : int
        Switches at most before an extremal is given up.
    backend : str
        "heyoka" or "scipy".
    meter : WorkMeter or None
        The search's work meter, charged with every integration (None: not metered).
    """

    def __init__(self, law: ControlLaw, a_c_nd: float, k: int = 0, rtol: float = 1e-12,
                 max_switches: int = 400, backend: str = "heyoka", meter: WorkMeter | None = None) -> None:
        self.meter = meter
        self.law = law
        self.a_c_nd = float(a_c_nd)
        self.k = int(k)
        self.rtol = float(rtol)
        self.max_switches = int(max_switches)
        self.prop = propagator_for(self.k, law.exponent, rtol, backend)
        # answers whether an arc starts on its exit surface as heyoka sees it (ON_SURFACE)
        self._surface = propagator_for(0, law.exponent, rtol, backend)
        self._f = rhs_function(law.exponent, backend)
        self._pars = [np.array(m.pars(self.a_c_nd)) for m in law.modes]
        # _pairs[a, b]: the rhs parameters of modes a and b as two columns, for one batch call of
        # the compiled rhs at a switch (heyoka's cfunc evaluates each column as it evaluates one
        # point: bitwise equal)
        self._pairs = None
        if backend == "heyoka" and self.k:
            p4 = np.array([p[:4] for p in self._pars])
            self._pairs = np.stack(np.broadcast_arrays(p4[:, None, :], p4[None, :, :]), axis=-1)

    def f(self, y: np.ndarray, mode: int) -> np.ndarray:
        """dy/dt (8,) on ``mode`` at state ``y``."""
        return self._f(np.ascontiguousarray(y[:N_STATE], dtype=float), self._pars[mode])

    def propagate(self, y0: np.ndarray, t1: float, w0: np.ndarray | None = None,
                  dense: bool = False, t0: float = 0.0) -> Extremal:
        """Integrate from (t0, y0) to t1 with the law's switches; ``w0`` (8, k) initial tangents.
        The steps are charged to the meter (:mod:`esail.transfer.work`)."""
        ex = self._propagate(y0, t1, w0, dense, t0)
        work.charge(self.meter, ex.n_steps * (1 + self.k))
        return ex

    def _propagate(self, y0: np.ndarray, t1: float, w0: np.ndarray | None, dense: bool,
                   t0: float) -> Extremal:
        # one flat array (state, then the k tangents one after the other), the layer's input
        # as it is; the saltation updates its tangents in place
        law = self.law
        k = self.k
        ya = np.empty(N_STATE * (1 + k))
        ya[:N_STATE] = np.asarray(y0, dtype=float)[:N_STATE]
        if k:
            ya[N_STATE:] = np.asarray(w0, dtype=float).reshape(N_STATE, k).T.ravel()
        mode = law.mode_index(math.atan2(ya[7], ya[6]))
        t = float(t0)
        switch_t: list[float] = []
        modes = [mode]
        arcs = []
        n_steps = 0
        stalls = 0
        while True:
            res = self._arc(ya, t, t1, mode, dense)
            n_steps += res.n_steps
            if dense and res.dense is not None:
                arcs.append((t, res.t_final, res.dense))
            if not res.success:
                return Extremal(False, f"integration failed at t = {res.t_final:.6g}: {res.message}",
                                t1, res.y_final[:N_STATE], None, switch_t, modes, arcs, n_steps)
            ya = res.y_final.copy()
            if res.status != 1:            # reached t1
                break
            t_s = res.t_final
            stalls = stalls + 1 if t_s - t <= 1e-9 else 0
            if len(switch_t) >= self.max_switches or stalls > 3:
                why = "chattering (switches without progress)" if stalls > 3 else \
                    f"more than {self.max_switches} switches"
                return Extremal(False, f"{why} near t = {t_s:.6g}", t1, ya[:N_STATE].copy(), None, switch_t,
                                modes, arcs, n_steps)
            m = law.modes[mode]
            upper = math.sin(math.atan2(ya[7], ya[6]) - m.centre) > 0.0
            new = law.neighbour(mode, upper)
            if k:
                self._saltation(ya, mode, new)
            t = t_s
            mode = new
            switch_t.append(t_s)
            modes.append(mode)
        w = ya[N_STATE:].reshape(k, N_STATE).T.copy() if k else None
        return Extremal(True, "reached t1", t1, ya[:N_STATE].copy(), w, switch_t, modes, arcs, n_steps)

    def _arc(self, ya: np.ndarray, t: float, t1: float, mode: int, dense: bool) -> Any:
        """One arc on ``mode`` from (t, ya) to t1 or its exit; an arc that starts on its exit
        surface (:data:`ON_SURFACE`) first crosses the start window as a leg of its own, else
        heyoka misses an exit inside the first step (:func:`~esail.core.propagate.lead_in_edges`)."""
        p = self._pars[mode]
        lam_u, lam_v = float(ya[6]), float(ya[7])
        lam = math.hypot(lam_u, lam_v)
        if abs(p[4] * lam_u + p[5] * lam_v - p[6] * lam) <= ON_SURFACE * lam and \
                self._surface.event_zero(ya[:N_STATE], t, p):
            return self.prop.advance_from_surface(ya, t, t1, p, dense)
        # the residual's inner loop: inputs are float arrays of fixed shapes here
        return self.prop.propagate(ya, t, t1, p, dense=True) if dense else self.prop.advance(ya, t, t1, p)

    def _saltation(self, ya: np.ndarray, old: int, new: int) -> None:
        """w+ = w- + (f+ - f-) (grad g . w-) / (grad g . f-) at a switch on the exit surface
        g = 0 of mode ``old`` (the time of the switch moves with the initial conditions), for
        the tangents of ``ya`` (state, then the tangents), in place."""
        e_u, e_v, e_abs = self.law.modes[old].event
        lam_u, lam_v = float(ya[6]), float(ya[7])
        lam = math.hypot(lam_u, lam_v)
        # grad g has two nonzero entries (d/d lam_u, d/d lam_v)
        g_u = e_u - e_abs * lam_u / lam
        g_v = e_v - e_abs * lam_v / lam
        f_old, f_new = self.f_pair(ya[:N_STATE], old, new)
        g_dot = g_u * float(f_old[6]) + g_v * float(f_old[7])
        if g_dot == 0.0:   # a tangent crossing: the switch time is not differentiable
            return
        w = ya[N_STATE:].reshape(self.k, N_STATE)     # row j: tangent j (a view)
        w += np.multiply.outer(g_u * w[:, 6] + g_v * w[:, 7], f_new - f_old) / g_dot

    def f_pair(self, y: np.ndarray, a: int, b: int) -> tuple[np.ndarray, np.ndarray]:
        """dy/dt (8,) on modes ``a`` and ``b`` at one state ``y`` (one compiled call for both)."""
        if self._pairs is None:
            return self.f(y, a), self.f(y, b)
        ys = np.empty((N_STATE, 2))
        ys[:, 0] = ys[:, 1] = y[:N_STATE]
        both = self._f(ys, self._pairs[a, b])
        return both[:, 0], both[:, 1]


_LOCAL = threading.local()
_RHS_FUNCS: dict[tuple[float, str], Any] = {}
_RHS_LOCK = threading.Lock()


def rhs_function(exponent: float = 1.0, backend: str = "heyoka"):
    """``f(y, pars) -> dy/dt`` for the 8 states: heyoka's compiled function (``cfunc``) of the
    same expressions the integrator uses (a few microseconds a call), or numpy for the
    scipy backend. The cfunc is kept in the compiled-integrator cache, on disk too (compiling
    it costs ~0.15 s of CPU in every new process, loading it ~0.02 s)."""
    key = (float(exponent), backend)
    with _RHS_LOCK:
        fn = _RHS_FUNCS.get(key)
    if fn is not None:
        return fn
    if backend == "heyoka":
        import heyoka as hy

        from ..core.propagate import cache, heyoka_ops

        xs = list(hy.make_vars(*STATE_NAMES))
        ps = [hy.par[i] for i in range(N_PAR)]
        exprs = [e if isinstance(e, hy.expression) else hy.expression(float(e))
                 for e in canonical_rhs(xs, ps, heyoka_ops(), exponent)]
        name = ode_system(0, exponent).name + "_cfunc"
        digest = cache.cache_key(hy.__version__, name, [str(x) for x in xs], [str(e) for e in exprs])
        cf, _ = cache.fetch(digest, name, lambda: hy.cfunc(exprs, vars=xs))
        n_used = 4      # the rhs uses par[0..3] (a_c, k0, k1); the event coefficients are not in it

        def fn(y, pars, _cf=cf):
            return _cf(y, pars=np.ascontiguousarray(pars[:n_used]))
    else:
        system = ode_system(0, exponent)

        def fn(y, pars, _s=system):
            return _s.evaluate(0.0, y, pars)
    with _RHS_LOCK:
        _RHS_FUNCS[key] = fn
    return fn



# steps of one arc at most: a legitimate arc takes ~100 steps a revolution (a 100-year spiral
# at 0.3 au: ~2e5); a trial shot that dives at the Sun would otherwise take minutes of tiny steps
MAX_STEPS_PER_ARC = 500_000

#: An arc starts on its exit surface where heyoka's own value of the exit event g there is exactly
#: 0.0 (``Propagator.event_zero``, asked of the kernel without tangents: its event is the same
#: expression of the same states, and gave the same answer as the k-tangent systems' on every arc
#: start measured); then it first crosses the start window as a leg of its own (heyoka misses every
#: zero of the first step from g == 0: ``lead_in_edges``). Only a start with |g| <= ON_SURFACE |lam|
#: by numpy is asked (heyoka's and numpy's g differ in the last bits only). The numpy test alone
#: (session 11) missed a third of heyoka's zeros and flagged as many starts heyoka does not see on the
#: surface (measured on the 3-D kernels, docs/design.md "Arcs that start on their exit surface").
ON_SURFACE = 1e-12


def propagator_for(k: int, exponent: float, rtol: float, backend: str = "heyoka") -> Propagator:
    """A Propagator of the k-tangent system (one per thread; compiled once, cached on disk).

    Parameters
    ----------
    k : int
        Number of tangent vectors.
    exponent : float
        The thrust's exponent n.
    rtol : float
        Integration tolerance [-].
    backend : str
        "heyoka" or "scipy".

    Returns
    -------
    Propagator
        The propagator with the mode-exit event.
    """
    cache = getattr(_LOCAL, "cache", None)
    if cache is None:
        cache = _LOCAL.cache = {}
    key = (k, float(exponent), float(rtol), backend)
    prop = cache.get(key)
    if prop is None:
        ev = Event("mode_exit", exit_event_fn, terminal=True, direction=-1)
        prop = cache[key] = Propagator(ode_system(k, exponent), rtol=rtol, events=[ev], backend=backend,
                                       max_steps=MAX_STEPS_PER_ARC)
    return prop
