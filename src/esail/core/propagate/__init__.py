"""The propagation layer: every analysis of esail integrates its equations of motion here.

Equations are written **once**, as a Python function ``rhs(t, y, p, ops)`` against an
``ops`` namespace of elementary functions. The same function is evaluated

* symbolically by heyoka (``t`` = ``heyoka.time``, ``y`` = heyoka variables, ``p`` =
  ``heyoka.par[i]``, ``ops`` = heyoka's functions), which compiles it into an adaptive Taylor
  integrator (Biscani & Izzo 2021, MNRAS 504, 2614, "Revisiting high-order Taylor methods for
  astrodynamics and celestial mechanics"); and
* numerically by numpy (``ops`` = :data:`NUMPY_OPS`), which drives the cross-check backend
  ``"scipy"``: the explicit Runge-Kutta method DOP853 of order 8(5,3) of scipy (Hairer,
  Norsett & Wanner 1993, *Solving Ordinary Differential Equations I*, 2nd ed.), the solver behind
  ``scipy.integrate.solve_ivp(method="DOP853")``, stepped by a loop of this package so that both
  backends share one event and output semantics.

Example::

    def rhs(t, y, p, ops):
        x, v = y
        return [v, -p[0] * x]

    osc = OdeSystem("oscillator", ("x", "v"), ("omega2",), rhs)
    prop = Propagator(osc, rtol=1e-12, events=[Event("x_up", lambda t, y, p, ops: y[0],
                                                     direction=+1)])
    res = prop.propagate([1.0, 0.0], 0.0, 10.0, [1.0], dense=True)
    res.t_events["x_up"]          # [3 pi / 2]  (x = cos t)
    res.dense([0.5, 1.0])         # (2, 2) array

Map of the package
------------------
``ops``             :class:`Ops`, :data:`NUMPY_OPS`, :func:`heyoka_ops`: the functions an ``rhs`` uses
``dual``            forward-mode dual numbers over an ``ops`` namespace (derivatives of a function
                    written once, e.g. the canonical equations from a Hamiltonian)
``systems``         :class:`OdeSystem` (the equations) and :class:`Event`
``results``         :class:`PropagationResult`, :class:`PropagationStatus`, :class:`DenseOutput`
``cache``           the compiled-integrator cache (memory and disk)
``backend``         the :class:`Backend` protocol (its docstring: how to add a backend), the
                    registry of backends, :class:`Run` and :class:`Span`
``heyoka_backend``  ``"heyoka"``: compiled adaptive Taylor integrator (the default)
``taylor``          the steps' Taylor polynomials: recorded by a step callback, evaluated in bulk
``scipy_backend``   ``"scipy"``: DOP853 on the numpy ``rhs`` (the cross-check)
``propagator``      :class:`Propagator`, the public front: input checks, legs, ensembles, results;
                    :func:`shared_propagator` (one kept per thread for the calls that ask for it)

Conventions
-----------
* Units are whatever the equations use (solvers call this layer with canonical values).
* ``rtol`` is heyoka's ``tol``: the local error of each step is kept below ``rtol`` times
  ``max(1, ||state||_inf)`` (absolute while the state's largest component is below 1, relative
  above). The scipy backend uses ``rtol = atol = rtol`` (per component ``rtol (1 + |y_i|)``),
  the nearest mixed control DOP853 offers; ``rtol`` below ``100 eps`` is raised to that
  (scipy's floor).
* Events are zeros of ``fn(t, y, p, ops)``; ``direction`` +1 reports only upward crossings
  (``d fn / dt > 0``: ``fn`` negative before, positive after, in time), -1 only downward, 0
  both; the same in backward integration (heyoka's convention). A *terminal* event stops the
  run (``status`` 1, :attr:`PropagationStatus.TERMINAL_EVENT`, a success); a non-terminal one is
  recorded and integration continues. A zero within ``10 rtol max(1, |t0|)`` of the initial
  time, or of the previous zero of the same event, is not reported: it is the start lying on the
  surface (e.g. a run restarted at the time of a terminal event), the same rule as heyoka's
  event cooldown.
* Failures (non-finite state, step limit, solver failure) are results with ``success=False``;
  bad input raises :class:`esail.errors.InputError`.

Compiled-code cache
-------------------
Compiling a heyoka integrator takes ~0.1 s, loading a pickled one a few ms. Integrators are
cached in-process (a dict) and on disk under ``$ESAIL_CACHE_DIR`` or ``~/.cache/esail/heyoka``
(pickles written atomically; an unreadable entry is recompiled and overwritten). Set
``ESAIL_NO_CACHE=1`` to disable the disk cache; :func:`clear_cache` clears either cache and
:func:`cache_info` reports hits and compilations.
"""

from .backend import (
    BACKENDS,
    Backend,
    Run,
    Span,
    backend_names,
    lead_in_edges,
    start_window,
    get_backend,
    register_backend,
    unregister_backend,
)
from .cache import cache_dir, cache_info, clear_cache
from .ops import NUMPY_OPS, Ops, heyoka_ops
from .propagator import Propagator, shared_propagator
from .results import (
    STATUS_NONFINITE,
    STATUS_SOLVER_FAILED,
    STATUS_STEP_LIMIT,
    STATUS_SUCCESS,
    STATUS_TERMINAL_EVENT,
    DenseOutput,
    PropagationResult,
    PropagationStatus,
)
from .systems import Event, OdeSystem

__all__ = [
    "Ops",
    "NUMPY_OPS",
    "heyoka_ops",
    "OdeSystem",
    "Event",
    "DenseOutput",
    "PropagationResult",
    "PropagationStatus",
    "Propagator",
    "shared_propagator",
    "Backend",
    "Run",
    "Span",
    "start_window",
    "lead_in_edges",
    "BACKENDS",
    "backend_names",
    "get_backend",
    "register_backend",
    "unregister_backend",
    "STATUS_SUCCESS",
    "STATUS_TERMINAL_EVENT",
    "STATUS_NONFINITE",
    "STATUS_STEP_LIMIT",
    "STATUS_SOLVER_FAILED",
    "cache_dir",
    "cache_info",
    "clear_cache",
]
