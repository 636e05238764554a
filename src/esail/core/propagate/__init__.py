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
  ``scipy.integrate.solve_ivp(method="DOP853")``, stepped by a loop of this module so that both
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
  run (``status`` 1, success); a non-terminal one is recorded and integration continues. A zero
  within ``10 rtol max(1, |t0|)`` of the initial time, or of the previous zero of the same event,
  is not reported: it is the start lying on the surface (e.g. a run restarted at the time
  of a terminal event), the same rule as heyoka's event cooldown.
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

from __future__ import annotations

import copy
import hashlib
import math
import os
import pickle
import platform
import sys
import tempfile
import threading
import time as _time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from ...errors import InputError, check_choice, check_finite, check_range

__all__ = [
    "Ops",
    "NUMPY_OPS",
    "heyoka_ops",
    "OdeSystem",
    "Event",
    "DenseOutput",
    "PropagationResult",
    "Propagator",
    "BACKENDS",
    "STATUS_SUCCESS",
    "STATUS_TERMINAL_EVENT",
    "STATUS_NONFINITE",
    "STATUS_STEP_LIMIT",
    "STATUS_SOLVER_FAILED",
    "cache_dir",
    "cache_info",
    "clear_cache",
]

BACKENDS = ("heyoka", "scipy")

STATUS_SUCCESS = 0          # reached t1
STATUS_TERMINAL_EVENT = 1   # stopped by a terminal event (success)
STATUS_NONFINITE = -1       # the state became NaN or infinite (blow-up, singularity)
STATUS_STEP_LIMIT = -2      # max_steps reached before t1
STATUS_SOLVER_FAILED = -3   # the integrator gave up (e.g. scipy's step size underflow)

_EPS = np.finfo(float).eps
_CACHE_FORMAT = "esail-propagate-cache-v1"


# --------------------------------------------------------------------------------------------
# The ops namespaces
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Ops:
    """Elementary functions an ``rhs`` or event function may use, one namespace per evaluator.

    Arithmetic (``+ - * / **``) works on both heyoka expressions and floats and needs no entry.
    Comparisons ``lt gt lte gte`` return 1.0 or 0.0, ``select(c, a, b)`` is ``a`` where ``c``
    is non-zero else ``b`` (heyoka's semantics). heyoka-style aliases ``asin acos atan asinh
    acosh atanh`` exist beside the numpy names. There is no ``abs``: write ``sqrt(x**2)`` or,
    better, an event where the sign changes.
    """

    sqrt: Callable
    exp: Callable
    expm1: Callable
    log: Callable
    log1p: Callable
    sin: Callable
    cos: Callable
    tan: Callable
    arcsin: Callable
    arccos: Callable
    arctan: Callable
    atan2: Callable
    sinh: Callable
    cosh: Callable
    tanh: Callable
    arcsinh: Callable
    arccosh: Callable
    arctanh: Callable
    erf: Callable
    sigmoid: Callable
    select: Callable
    lt: Callable
    gt: Callable
    lte: Callable
    gte: Callable
    sum: Callable
    pi: Any

    @staticmethod
    def powi(x: Any, n: int) -> Any:
        """``x**n`` for an integer ``n >= 1`` as repeated products. Use it for powers of a
        quantity that can be zero: heyoka's Taylor recurrence for ``x**a`` divides by ``x``
        (``x**2`` excepted), which stalls or breaks the integrator where ``x`` is 0."""
        if int(n) != n or n < 1:
            raise InputError(f"n = {n!r}: powi needs an integer >= 1")
        out = x
        for _ in range(int(n) - 1):
            out = out * x
        return out

    @property
    def asin(self) -> Callable:
        return self.arcsin

    @property
    def acos(self) -> Callable:
        return self.arccos

    @property
    def atan(self) -> Callable:
        return self.arctan

    @property
    def asinh(self) -> Callable:
        return self.arcsinh

    @property
    def acosh(self) -> Callable:
        return self.arccosh

    @property
    def atanh(self) -> Callable:
        return self.arctanh


def _np_cmp(op: Callable) -> Callable:
    return lambda a, b: np.asarray(op(a, b), dtype=float) * 1.0


NUMPY_OPS = Ops(
    sqrt=np.sqrt, exp=np.exp, expm1=np.expm1, log=np.log, log1p=np.log1p,
    sin=np.sin, cos=np.cos, tan=np.tan,
    arcsin=np.arcsin, arccos=np.arccos, arctan=np.arctan, atan2=np.arctan2,
    sinh=np.sinh, cosh=np.cosh, tanh=np.tanh,
    arcsinh=np.arcsinh, arccosh=np.arccosh, arctanh=np.arctanh,
    erf=lambda x: _scipy_erf()(x),
    sigmoid=lambda x: 1.0 / (1.0 + np.exp(-x)),
    select=lambda c, a, b: np.where(np.asarray(c) != 0, a, b),
    lt=_np_cmp(np.less), gt=_np_cmp(np.greater),
    lte=_np_cmp(np.less_equal), gte=_np_cmp(np.greater_equal),
    sum=lambda terms: sum(terms[1:], terms[0]),
    pi=math.pi,
)
"""The numpy namespace: evaluates an ``rhs`` on floats or arrays."""

_HEYOKA_OPS: Ops | None = None


def _scipy_erf():
    from scipy.special import erf

    return erf


def _hy():
    """heyoka, imported on first use (keeps ``import esail`` fast for scipy-only work)."""
    import heyoka

    return heyoka


def heyoka_ops() -> Ops:
    """The heyoka namespace: evaluates an ``rhs`` symbolically (heyoka expressions)."""
    global _HEYOKA_OPS
    if _HEYOKA_OPS is None:
        hy = _hy()
        _HEYOKA_OPS = Ops(
            sqrt=hy.sqrt, exp=hy.exp, expm1=hy.expm1, log=hy.log, log1p=hy.log1p,
            sin=hy.sin, cos=hy.cos, tan=hy.tan,
            arcsin=hy.asin, arccos=hy.acos, arctan=hy.atan, atan2=hy.atan2,
            sinh=hy.sinh, cosh=hy.cosh, tanh=hy.tanh,
            arcsinh=hy.asinh, arccosh=hy.acosh, arctanh=hy.atanh,
            erf=hy.erf, sigmoid=hy.sigmoid, select=hy.select,
            lt=hy.lt, gt=hy.gt, lte=hy.lte, gte=hy.gte,
            sum=lambda terms: hy.sum(list(terms)),
            pi=hy.pi,
        )
    return _HEYOKA_OPS


# --------------------------------------------------------------------------------------------
# Systems and events
# --------------------------------------------------------------------------------------------


def _check_names(param: str, names: Sequence[str], allow_empty: bool) -> tuple[str, ...]:
    names = tuple(names)
    if not names and not allow_empty:
        raise InputError(f"{param} = (): must name at least one state")
    for n in names:
        if not isinstance(n, str) or not n.isidentifier():
            raise InputError(f"{param} contains {n!r}: every name must be a Python identifier")
    if len(set(names)) != len(names):
        raise InputError(f"{param} = {names!r}: names must be unique")
    return names


@dataclass(frozen=True)
class OdeSystem:
    """A first-order system ``dy/dt = rhs(t, y, p, ops)`` written once for both evaluators.

    ``rhs`` receives ``y`` and ``p`` as sequences (of heyoka expressions or of floats) and
    returns a list of ``len(state_names)`` derivatives. ``name`` identifies the system in the
    compiled-code cache key (with its printed symbolic expressions, so two different
    functions under one name cannot collide).
    """

    name: str
    state_names: tuple[str, ...]
    par_names: tuple[str, ...]
    rhs: Callable

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError(f"name = {self.name!r}: must be a non-empty string")
        states = _check_names("state_names", self.state_names, False)
        object.__setattr__(self, "state_names", states)
        object.__setattr__(self, "par_names", _check_names("par_names", self.par_names, True))
        if "t" in self.state_names:
            raise InputError("state_names contains 't': reserved for time in heyoka expressions")
        if not callable(self.rhs):
            raise InputError(f"rhs = {self.rhs!r}: must be callable as rhs(t, y, p, ops)")

    @property
    def n_state(self) -> int:
        return len(self.state_names)

    @property
    def n_par(self) -> int:
        return len(self.par_names)

    def evaluate(self, t: float, y: Any, p: Any = ()) -> np.ndarray:
        """Numeric right-hand side with numpy.

        ``y`` has shape ``(n_state,)`` or ``(n_state, m)`` (m states at once); returns an array
        of the same shape.
        """
        t = check_finite("t", t)
        y = np.asarray(check_finite("y", y), dtype=float)
        p = np.asarray(check_finite("p", p), dtype=float)
        p = p.reshape(1) if p.ndim == 0 else p
        if y.shape[:1] != (self.n_state,) or y.ndim > 2:
            raise InputError(
                f"y has shape {y.shape}: must be ({self.n_state},) or ({self.n_state}, m) "
                f"for the states {self.state_names}"
            )
        if p.shape != (self.n_par,):
            raise InputError(f"p has shape {p.shape}: must be ({self.n_par},) for {self.par_names}")
        with np.errstate(all="ignore"):
            out = self.rhs(t, list(y), list(p), NUMPY_OPS)
        out = list(out)
        if len(out) != self.n_state:
            raise InputError(f"rhs returned {len(out)} derivatives: the system has {self.n_state}")
        if y.ndim == 2:
            return np.array(np.broadcast_arrays(*[np.asarray(o, dtype=float) for o in out]))
        return np.array([float(o) for o in out])

    def symbolic(self) -> list:
        """The heyoka system ``[(var, expression), ...]`` (variables named after the states)."""
        hy = _hy()
        xs = hy.make_vars(*self.state_names)
        if self.n_state == 1:
            xs = [xs]
        ps = [hy.par[i] for i in range(self.n_par)]
        out = list(self.rhs(hy.time, list(xs), ps, heyoka_ops()))
        if len(out) != self.n_state:
            raise InputError(f"rhs returned {len(out)} derivatives: the system has {self.n_state}")
        return [(x, _as_expr(e)) for x, e in zip(xs, out)]


def _as_expr(e: Any):
    hy = _hy()
    if isinstance(e, hy.expression):
        return e
    try:
        return hy.expression(float(e))
    except (TypeError, ValueError):
        raise InputError(f"rhs/event returned {e!r}: not an expression or a number") from None


@dataclass(frozen=True)
class Event:
    """A zero of ``fn(t, y, p, ops)`` to locate.

    ``direction``: +1 upward crossings only (``d fn / dt > 0``), -1 downward only, 0 both,
    whatever the direction of integration.
    ``terminal``: stop the run there (``status`` 1); else record it and continue.
    """

    name: str
    fn: Callable
    terminal: bool = False
    direction: int = 0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError(f"Event name = {self.name!r}: must be a non-empty string")
        if not callable(self.fn):
            raise InputError(f"Event fn = {self.fn!r}: must be callable as fn(t, y, p, ops)")
        if self.direction not in (-1, 0, 1):
            raise InputError(f"direction = {self.direction!r}: must be -1, 0 or +1")


# --------------------------------------------------------------------------------------------
# Results
# --------------------------------------------------------------------------------------------


class DenseOutput:
    """Continuous output of one run: ``dense(t)`` for ``t`` in ``[t_min, t_max]``.

    Stitched from the Taylor polynomials of every heyoka step (the same polynomials heyoka's
    own continuous output evaluates) or the per-step DOP853 interpolants (7th order), across
    event stops and legs. A scalar ``t`` gives an
    ``(n_state,)`` array, an array of ``m`` times an ``(m, n_state)`` array. At a leg boundary
    the earlier leg's polynomial is used (both agree there to rounding).
    """

    def __init__(self, segments: list[tuple[float, float, Callable]], n_state: int,
                 kind: str) -> None:
        segs = [(min(a, b), max(a, b), f) for a, b, f in segments]
        segs = sorted([s for s in segs if s[0] != s[1]] or segs[:1], key=lambda s: s[0])
        self._lo = np.array([s[0] for s in segs], dtype=float)
        self._hi = np.array([s[1] for s in segs], dtype=float)
        self._fns = [s[2] for s in segs]
        self._rows = kind == "heyoka"  # heyoka segments give (m, n), scipy ones (n, m)
        self.n_state = n_state

    @property
    def t_min(self) -> float:
        return float(self._lo[0]) if len(self._lo) else math.nan

    @property
    def t_max(self) -> float:
        return float(self._hi[-1]) if len(self._hi) else math.nan

    def __call__(self, t: Any) -> np.ndarray:
        ts = np.asarray(check_finite("t", t), dtype=float)
        scalar = ts.ndim == 0
        ts = np.atleast_1d(ts)
        if ts.ndim != 1:
            raise InputError(f"t has shape {ts.shape}: must be a scalar or a 1-D array")
        if not len(self._fns):
            raise InputError("dense output is empty: the run covered no time")
        bad = (ts < self.t_min) | (ts > self.t_max)
        if np.any(bad):
            raise InputError(
                f"t = {float(ts[bad][0])!r}: outside the dense output's range "
                f"[{self.t_min!r}, {self.t_max!r}]"
            )
        idx = np.clip(np.searchsorted(self._hi, ts, side="left"), 0, len(self._fns) - 1)
        out = np.empty((len(ts), self.n_state))
        for k in np.unique(idx):
            sel = idx == k
            vals = self._fns[k](np.ascontiguousarray(ts[sel]))
            out[sel] = vals if self._rows else np.asarray(vals).T
        return out[0] if scalar else out


@dataclass(frozen=True, eq=False)
class PropagationResult:
    """Outcome of one propagation.

    ``t``/``y``: the requested grid (only the points reached before a terminal event or a
    failure), or ``[t0, t_final]`` and the two states when no grid was asked for.
    ``t_events[name]`` (k,) and ``y_events[name]`` (k, n_state) for every event, terminal
    ones included. ``dense`` is a :class:`DenseOutput` when asked for, else None.
    On failure ``t_final``/``y_final`` are where the integrator stopped; ``y_final`` may then
    hold NaN (heyoka leaves the non-finite state it detected).
    """

    success: bool
    status: int
    message: str
    t: np.ndarray = field(repr=False)
    y: np.ndarray = field(repr=False)
    t_final: float
    y_final: np.ndarray
    terminal_event: str | None
    t_events: dict[str, np.ndarray] = field(repr=False)
    y_events: dict[str, np.ndarray] = field(repr=False)
    dense: DenseOutput | None = field(repr=False)
    n_steps: int
    backend: str


# --------------------------------------------------------------------------------------------
# Compiled-code cache
# --------------------------------------------------------------------------------------------

_MEM_CACHE: dict[str, Any] = {}
_CACHE_LOCK = threading.Lock()
_STATS = {"compiles": 0, "memory_hits": 0, "disk_hits": 0, "disk_writes": 0, "disk_errors": 0}


def cache_dir() -> Path:
    """The disk cache directory: ``$ESAIL_CACHE_DIR`` or ``~/.cache/esail/heyoka``."""
    env = os.environ.get("ESAIL_CACHE_DIR")
    return Path(env) if env else Path.home() / ".cache" / "esail" / "heyoka"


def _disk_cache_enabled() -> bool:
    return os.environ.get("ESAIL_NO_CACHE", "").strip() not in ("1", "true", "yes")


def cache_info() -> dict[str, int]:
    """Counters since start (or the last :func:`clear_cache`): compiles, memory_hits,
    disk_hits, disk_writes, disk_errors (unreadable entries and failed writes), memory_entries."""
    with _CACHE_LOCK:
        return dict(_STATS, memory_entries=len(_MEM_CACHE))


def clear_cache(memory: bool = True, disk: bool = False, reset_counters: bool = False) -> None:
    """Forget compiled integrators in this process (``memory``) and/or delete the disk cache
    entries (``disk``: ``*.pkl`` files of :func:`cache_dir`). From a shell: ``rm -r
    ~/.cache/esail/heyoka`` does the same for the default directory."""
    with _CACHE_LOCK:
        if memory:
            _MEM_CACHE.clear()
        if reset_counters:
            for k in _STATS:
                _STATS[k] = 0
    if disk:
        d = cache_dir()
        if d.is_dir():
            for f in d.glob("*.pkl"):
                try:
                    f.unlink()
                except OSError:
                    pass


def _cpu_signature() -> str:
    """The host CPU's identity: compiled code loaded on another CPU could use missing
    instructions, so it is part of the key (matters for a cache dir shared across nodes)."""
    parts = [platform.machine(), platform.processor()]
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith(("model name", "flags", "Features")):
                    parts.append(line.strip())
                if len(parts) >= 4:
                    break
    except OSError:
        pass
    return "|".join(parts)


def _cache_key(system: OdeSystem, sym: list, ev_exprs: list, rtol: float,
               options: dict) -> str:
    from ... import __version__ as esail_version

    hy = _hy()
    text = repr((
        _CACHE_FORMAT, hy.__version__, esail_version, sys.version_info[:2], _cpu_signature(),
        system.name, system.state_names, system.par_names,
        [(str(v), str(e)) for v, e in sym],
        [(str(e), d) for e, d in ev_exprs],
        float(rtol).hex(), sorted(options.items()),
    ))
    return hashlib.sha256(text.encode()).hexdigest()


def _safe_name(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in name)[:40]


def _load_disk(path: Path, key: str):
    try:
        with open(path, "rb") as f:
            stored_key, ta = pickle.load(f)
        if stored_key != key:
            raise ValueError("key mismatch")
        return ta
    except FileNotFoundError:
        return None
    except Exception:  # corrupt, truncated, other heyoka build: recompile and overwrite
        with _CACHE_LOCK:
            _STATS["disk_errors"] += 1
        return None


def _write_disk(path: Path, key: str, ta) -> None:
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.stem, suffix=".tmp")
        with os.fdopen(fd, "wb") as f:
            pickle.dump((key, ta), f, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(tmp, path)
        tmp = None
        with _CACHE_LOCK:
            _STATS["disk_writes"] += 1
    except Exception:  # a read-only or full disk must not stop a propagation
        with _CACHE_LOCK:
            _STATS["disk_errors"] += 1
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass


_DIR = {1: "positive", -1: "negative", 0: "any"}


def _event_plan(events: Sequence[Event], exprs: list) -> list[tuple[Any, int, list[int]]]:
    """The heyoka events to compile: ``[(expression, direction, [esail event indices])]``.

    Events with the same expression share heyoka events: heyoka stops at the first of two
    zeros at the same instant and may miss the second on restart (it lies at the very start
    of the next step), so one heyoka event per (expression, direction) reports all of them.
    Same expression, mixed directions: one heyoka event per direction (a crossing is up or
    down, never both), an esail event with direction 0 listening to both.
    """
    groups: dict[str, list[int]] = {}
    for k, e in enumerate(exprs):
        groups.setdefault(str(e), []).append(k)
    plan = []
    for members in groups.values():
        expr = exprs[members[0]]
        dirs = {events[k].direction for k in members}
        if len(dirs) == 1:
            plan.append((expr, dirs.pop(), members))
        else:
            for d in (1, -1):
                plan.append((expr, d, [k for k in members if events[k].direction in (0, d)]))
    return plan


def _get_integrator(system: OdeSystem, events: Sequence[Event], rtol: float,
                    options: dict) -> tuple[Any, str, list[list[int]]]:
    """A heyoka integrator for (system, events, rtol), from memory, disk or compiled.

    Every event is a heyoka *terminal* event without callback, so the integrator pickles;
    non-terminal semantics are handled by the propagation loop. Returns (integrator, source,
    members): ``members[i]`` lists the esail events that heyoka event ``i`` reports.
    """
    hy = _hy()
    sym = system.symbolic()
    xs = [v for v, _ in sym]
    ps = [hy.par[i] for i in range(system.n_par)]
    exprs = [_as_expr(ev.fn(hy.time, list(xs), ps, heyoka_ops())) for ev in events]
    plan = _event_plan(events, exprs)
    members = [m for _, _, m in plan]
    ev_exprs = [(e, d) for e, d, _ in plan]
    key = _cache_key(system, sym, ev_exprs, rtol, options)
    with _CACHE_LOCK:
        tmpl = _MEM_CACHE.get(key)
        if tmpl is not None:
            _STATS["memory_hits"] += 1
            return copy.deepcopy(tmpl), "memory", members
    path = cache_dir() / f"{_safe_name(system.name)}-{key[:32]}.pkl"
    use_disk = _disk_cache_enabled()
    ta = _load_disk(path, key) if use_disk else None
    source = "disk"
    if ta is None:
        t_events = [hy.t_event(e, direction=getattr(hy.event_direction, _DIR[d]))
                    for e, d in ev_exprs]
        try:
            ta = hy.taylor_adaptive(
                sym, [0.0] * system.n_state, pars=[0.0] * system.n_par, tol=rtol,
                t_events=t_events, **options,
            )
        except ValueError as exc:
            if "number of parameter" not in str(exc):
                raise
            # heyoka sizes the parameter array by the highest par[i] the expressions use
            raise InputError(
                f"par_names = {system.par_names}: the last parameter(s) appear in neither the right-hand "
                f"side nor an event of system {system.name!r}; drop them or use them ({exc})"
            ) from None
        source = "compiled"
        if use_disk:
            _write_disk(path, key, ta)
    with _CACHE_LOCK:
        _STATS["compiles" if source == "compiled" else "disk_hits"] += 1
        _MEM_CACHE[key] = ta
    return copy.deepcopy(ta), source, members


# --------------------------------------------------------------------------------------------
# The propagation loops
# --------------------------------------------------------------------------------------------


class _Acc:
    """What a run accumulates across event stops and legs."""

    def __init__(self, events: Sequence[Event], n_state: int) -> None:
        self.n_state = n_state
        self.grid_t: list[np.ndarray] = []
        self.grid_y: list[np.ndarray] = []
        self.ev_t: dict[str, list[float]] = {ev.name: [] for ev in events}
        self.ev_y: dict[str, list[np.ndarray]] = {ev.name: [] for ev in events}
        self.segments: list[tuple[float, float, Callable]] = []
        self.n_steps = 0
        self.status = STATUS_SUCCESS
        self.message = ""
        self.terminal: str | None = None
        self.last_good: tuple[float, np.ndarray] | None = None

    def add_grid(self, ts: np.ndarray, ys: np.ndarray) -> None:
        ys = np.array(ys, dtype=float).reshape(-1, self.n_state)   # a copy, never a view
        ok = np.all(np.isfinite(ys), axis=1)
        n = len(ok) if ok.all() else int(np.argmin(ok))   # cut at the first non-finite row
        if n:
            self.grid_t.append(np.asarray(ts[:n], dtype=float))
            self.grid_y.append(ys[:n])

    def n_grid(self) -> int:
        return sum(len(a) for a in self.grid_t)

    def fail(self, status: int, message: str) -> bool:
        self.status, self.message = status, message
        return False


class _TaylorRecorder:
    """heyoka step callback: keeps each step's Taylor coefficients (``write_tc=True``).

    Used for dense output instead of ``propagate_until(c_output=True)``, which costs a fixed
    ~1.5-3 ms per call in heyoka 7.13 (measured; it dominates short spans and runs with many
    event stops), against ~1 us per step for this callback.
    """

    __slots__ = ("tcs", "ts")

    def __init__(self) -> None:
        self.tcs: list[np.ndarray] = []
        self.ts: list[float] = []

    def __call__(self, ta) -> bool:
        self.tcs.append(ta.tc.copy())
        self.ts.append(ta.time)
        return True

    def segment(self, t_start: float, drop_last: bool) -> "_TaylorSegment | None":
        times = np.array([t_start] + self.ts, dtype=float)
        tcs = np.array(self.tcs, dtype=float)
        n = len(self.tcs) - (1 if drop_last else 0)
        while n > 0 and not (np.all(np.isfinite(tcs[n - 1])) and math.isfinite(times[n])):
            n -= 1
        if n <= 0:
            return None
        return _TaylorSegment(times[: n + 1], tcs[:n])


class _TaylorSegment:
    """Piecewise Taylor polynomials: step i covers [times[i], times[i+1]] and is expanded
    about times[i], ``y(t) = sum_k tcs[i, :, k] (t - times[i])**k`` (Horner)."""

    __slots__ = ("times", "tcs", "_asc")

    def __init__(self, times: np.ndarray, tcs: np.ndarray) -> None:
        self.times, self.tcs = times, tcs
        self._asc = times[-1] >= times[0]

    def __call__(self, ts: np.ndarray) -> np.ndarray:
        n_steps = len(self.tcs)
        if self._asc:
            idx = np.searchsorted(self.times, ts, side="right") - 1
        else:   # backward: times decrease
            idx = len(self.times) - 1 - np.searchsorted(self.times[::-1], ts, side="left")
        idx = np.clip(idx, 0, n_steps - 1)
        h = (ts - self.times[idx])[:, None]
        c = self.tcs[idx]                       # (m, n_state, order + 1)
        val = c[:, :, -1]
        for k in range(c.shape[2] - 2, -1, -1):
            val = val * h + c[:, :, k]
        return val


_HY_OK: tuple = ()


def _hy_ok_outcomes(hy) -> tuple:
    """heyoka's outcomes of a run that reached its end time (looked up once)."""
    global _HY_OK
    _HY_OK = (hy.taylor_outcome.time_limit, hy.taylor_outcome.success)
    return _HY_OK


_NEW_RESULT = object.__new__

_NO_POINTS = np.zeros(0)
_NO_POINTS.flags.writeable = False


class _Span:
    """One leg to integrate: end time, grid points in (start, end] in order, parameters."""

    __slots__ = ("t_end", "grid", "pars")

    def __init__(self, t_end: float, grid: np.ndarray, pars: np.ndarray) -> None:
        self.t_end, self.grid, self.pars = t_end, grid, pars


class Propagator:
    """Integrate an :class:`OdeSystem` with events, grid or dense output, legs and ensembles.

    Parameters
    ----------
    system : the equations.
    rtol : error tolerance per step, in (0, 1e-3]; default 1e-12 (see module docstring).
    events : the events to locate.
    backend : ``"heyoka"`` (Taylor, compiled; default) or ``"scipy"`` (DOP853, numpy RHS).
    max_steps : step limit of one run (all legs together); exceeding it gives ``status`` -2.
    compact_mode, high_accuracy : heyoka options (compact mode compiles large systems faster;
        high accuracy uses compensated summation). Ignored by the scipy backend.

    The heyoka integrator is built (or fetched from the cache) here; ``setup_source`` says
    from where ("compiled", "memory", "disk"; "none" for scipy) and ``setup_time`` [s] how
    long it took. One Propagator is not safe to share between threads: use
    :meth:`ensemble` or one Propagator per thread.
    """

    def __init__(self, system: OdeSystem, *, rtol: float = 1e-12,
                 events: Sequence[Event] = (), backend: str = "heyoka",
                 max_steps: int = 10_000_000, compact_mode: bool = False,
                 high_accuracy: bool = False) -> None:
        if not isinstance(system, OdeSystem):
            raise InputError(f"system = {system!r}: must be an OdeSystem")
        self.system = system
        self.rtol = check_range("rtol", rtol, 0.0, 1e-3, lo_open=True)
        self.backend = check_choice("backend", backend, BACKENDS)
        self.events = tuple(events)
        for ev in self.events:
            if not isinstance(ev, Event):
                raise InputError(f"events contains {ev!r}: must be Event objects")
        names = [ev.name for ev in self.events]
        if len(set(names)) != len(names):
            raise InputError(f"events have names {names}: names must be unique")
        if isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)) \
                or max_steps < 1:
            raise InputError(f"max_steps = {max_steps!r}: must be an integer >= 1")
        self.max_steps = int(max_steps)
        self.options = {"compact_mode": bool(compact_mode), "high_accuracy": bool(high_accuracy)}
        self._ta = None
        t_start = _time.perf_counter()
        if self.backend == "heyoka":
            self._ta, self.setup_source, self._hy_members = _get_integrator(
                system, self.events, self.rtol, self.options)
        else:
            self.setup_source = "none"
        self.setup_time = _time.perf_counter() - t_start
        # advance()'s single-call path (heyoka, every event terminal): heyoka's outcome code of
        # each of its events -> the names of the esail events that event reports, in order
        self._ev_names = tuple(names)
        self._fast: dict[int, tuple[str, ...]] | None = None
        if self.backend == "heyoka" and all(ev.terminal for ev in self.events):
            if not _HY_OK:
                _hy_ok_outcomes(_hy())
            self._fast = {-(i + 1): tuple(self.events[k].name for k in m)
                          for i, m in enumerate(self._hy_members)}

    # ---- input checks -------------------------------------------------------------------

    def _check_y0(self, y0: Any, name: str = "y0") -> np.ndarray:
        y = np.asarray(check_finite(name, y0), dtype=float)
        if y.shape != (self.system.n_state,):
            raise InputError(
                f"{name} has shape {y.shape}: must be ({self.system.n_state},) for the states "
                f"{self.system.state_names}"
            )
        return y

    def _check_pars(self, pars: Any, name: str = "pars") -> np.ndarray:
        p = np.asarray(check_finite(name, pars), dtype=float)
        if p.ndim == 0:
            p = p.reshape(1)
        if p.shape != (self.system.n_par,):
            raise InputError(
                f"{name} has shape {np.shape(pars)}: must be ({self.system.n_par},) for the "
                f"parameters {self.system.par_names}"
            )
        return p

    @staticmethod
    def _check_grid(t_eval: Any, t_a: float, t_b: float) -> np.ndarray | None:
        if t_eval is None:
            return None
        g = np.asarray(check_finite("t_eval", t_eval), dtype=float)
        g = np.atleast_1d(g)
        if g.ndim != 1:
            raise InputError(f"t_eval has shape {g.shape}: must be 1-D")
        lo, hi = min(t_a, t_b), max(t_a, t_b)
        check_range("t_eval", g, lo, hi)
        sgn = 1.0 if t_b >= t_a else -1.0
        if len(g) > 1 and not np.all(sgn * np.diff(g) > 0):
            way = "increasing" if sgn > 0 else "decreasing"
            raise InputError(
                f"t_eval = {g.tolist()[:3]}...: must be strictly {way} (the integration "
                f"direction from {float(t_a)!r} to {t_b!r})"
            )
        return g

    # ---- public API ---------------------------------------------------------------------

    def propagate(self, y0: Any, t0: float, t1: float, pars: Any = (), t_eval: Any = None,
                  dense: bool = False) -> PropagationResult:
        """Integrate from ``(t0, y0)`` to ``t1`` (``t1 < t0`` integrates backward).

        ``t_eval``: output times within [t0, t1], strictly monotonic in the direction of
        integration. ``dense``: also return a continuous output. ``t1 == t0`` returns the
        initial state (success, no steps).
        """
        y0 = self._check_y0(y0)
        t0 = check_finite("t0", t0)
        t1 = check_finite("t1", t1)
        p = self._check_pars(pars)
        grid = self._check_grid(t_eval, t0, t1)
        return self._run(self._ta, y0, t0, [_Span(t1, grid, p)], grid, bool(dense))

    def advance(self, y0: np.ndarray, t0: float, t1: float, pars: np.ndarray) -> PropagationResult:
        """:meth:`propagate` without the input checks, the grid and the dense output, for inner
        loops (a shooting residual integrates one arc per call) whose inputs are float arrays of
        the right shapes by construction. Same integration, events, statuses and result; a
        non-finite ``y0`` comes back as a failure result (heyoka's non-finite-state outcome)."""
        t0, t1 = float(t0), float(t1)
        if self._fast is not None and t1 != t0:
            res = self._advance_once(y0, t0, t1, pars)
            if res is not None:
                return res
        return self._run(self._ta, y0, t0, [_Span(t1, None, pars)], None, False)

    def _advance_once(self, y0: np.ndarray, t0: float, t1: float,
                      pars: np.ndarray) -> PropagationResult | None:
        """:meth:`advance` as one ``propagate_until`` call and a directly assembled result, for
        the usual outcomes: t1 reached, or a stop at an event (all events are terminal here, so
        the first stop ends the run unless its zero lies in the start window). Anything else (a
        zero in that window, a failure, a non-finite state, an exception) gives None:
        :meth:`_run` then redoes the run from the same inputs with its full handling (heyoka is
        deterministic: the same steps). The result equals :meth:`_run`'s field for field; the
        layer's cost per call drops from ~12 us to ~3 us (a shooting residual makes one call
        per arc)."""
        ta = self._ta
        ta.time = t0
        ta.state[:] = y0
        ta.pars[:] = pars
        fast = self._fast
        if fast:
            ta.reset_cooldowns()
        try:
            out = ta.propagate_until(t1, self.max_steps)     # (t, max_steps)
        except (ValueError, RuntimeError):
            return None
        t_fin = ta.time
        y_fin = ta.state.copy()
        # finite sum => all finite (a NaN or inf propagates); a sum that overflows goes to _run
        if not (math.isfinite(t_fin) and math.isfinite(sum(y_fin.tolist()))):
            return None
        outcome = out[0]
        n = len(y_fin)
        t_events: dict[str, np.ndarray] = {}
        y_events: dict[str, np.ndarray] = {}
        if outcome in _HY_OK:
            status, terminal, hit = STATUS_SUCCESS, None, ()
            message = f"reached t1 = {t_fin!r}"
        else:
            hit = fast.get(int(outcome))
            if hit is None or abs(t_fin - t0) <= 10.0 * self.rtol * max(1.0, abs(t0)):
                return None
            status, terminal = STATUS_TERMINAL_EVENT, hit[0]
            message = f"terminal event '{terminal}' at t = {t_fin!r}"
        for name in self._ev_names:     # every event, in order; those of the stop hold it
            if name in hit:
                t_events[name] = np.array((t_fin,))
                y_events[name] = y_fin.reshape(1, n).copy()
            else:
                t_events[name] = np.empty(0)
                y_events[name] = np.empty((0, n))
        # the frozen dataclass's __init__ (object.__setattr__ per field) costs ~1.5 us: fill the
        # instance's fields directly, in field order
        res = _NEW_RESULT(PropagationResult)
        res.__dict__.update(
            success=True, status=status, message=message,
            t=np.array((t0, t_fin)), y=np.array((y0, y_fin), dtype=float),
            t_final=t_fin, y_final=y_fin, terminal_event=terminal,
            t_events=t_events, y_events=y_events, dense=None, n_steps=int(out[3]),
            backend="heyoka",
        )
        return res

    def propagate_legs(self, y0: Any, t_edges: Any, pars_per_leg: Any, t_eval: Any = None,
                       dense: bool = False) -> PropagationResult:
        """Integrate across legs ``[t_edges[k], t_edges[k+1]]`` with parameters
        ``pars_per_leg[k]`` (piecewise-constant parameters, e.g. daily solar-wind pressure).

        The same compiled integrator is used for every leg (parameters are runtime values:
        nothing is recompiled). Events keep their state across edges (no event is reported
        twice at an edge). Returns one concatenated result; ``dense`` covers all legs.
        """
        y0 = self._check_y0(y0)
        edges = np.atleast_1d(np.asarray(check_finite("t_edges", t_edges), dtype=float))
        if edges.ndim != 1 or len(edges) < 2:
            raise InputError(f"t_edges has shape {edges.shape}: must be 1-D with >= 2 times")
        sgn = 1.0 if edges[-1] >= edges[0] else -1.0
        if not np.all(sgn * np.diff(edges) > 0):
            raise InputError(f"t_edges = {edges.tolist()[:4]}...: must be strictly monotonic")
        n_legs = len(edges) - 1
        pl = np.asarray(pars_per_leg, dtype=float)
        if self.system.n_par == 0 and pl.size == 0:
            pl = np.zeros((n_legs, 0))
        pl = np.asarray(check_finite("pars_per_leg", pl), dtype=float)
        if pl.shape != (n_legs, self.system.n_par):
            raise InputError(
                f"pars_per_leg has shape {pl.shape}: must be ({n_legs}, {self.system.n_par}) "
                f"(one row per leg, columns {self.system.par_names})"
            )
        grid = self._check_grid(t_eval, edges[0], edges[-1])
        spans = []
        if grid is not None:
            # leg k takes the grid points in (edge_k, edge_k+1] (the first leg also edge_0 itself);
            # the grid is monotonic in the direction of integration, so split it by bisection
            key, cuts = sgn * grid, sgn * edges
            bounds = np.searchsorted(key, cuts, side="right")
            bounds[0] = np.searchsorted(key, cuts[0], side="left")
        for k in range(n_legs):
            g = None if grid is None else grid[bounds[k]:bounds[k + 1]]
            spans.append(_Span(float(edges[k + 1]), g, pl[k]))
        return self._run(self._ta, y0, float(edges[0]), spans, grid, bool(dense))

    def ensemble(self, y0s: Any, t0: float, t1: float, pars: Any = (), t_eval: Any = None,
                 dense: bool = False, max_workers: int | None = None) -> list[PropagationResult]:
        """Many runs from ``y0s`` (n, n_state) with ``pars`` (n, n_par) or one (n_par,) row
        for all; returns a list of n :class:`PropagationResult`, in order.

        heyoka backend: a thread pool (heyoka releases the GIL while integrating), one deep
        copy of the compiled integrator per worker thread, the same loop as :meth:`propagate`
        for every member, so the results equal individual runs. This is the scheme of heyoka's
        ``ensemble_propagate_*`` (thread algorithm) with esail's event semantics and one copy
        per worker instead of per member. scipy backend: a serial loop (the numpy RHS holds
        the GIL).
        """
        y0s = np.asarray(check_finite("y0s", y0s), dtype=float)
        if y0s.ndim != 2 or y0s.shape[1] != self.system.n_state:
            raise InputError(f"y0s has shape {y0s.shape}: must be (n, {self.system.n_state})")
        n = y0s.shape[0]
        pa = np.asarray(pars, dtype=float)
        if pa.ndim <= 1:
            pa = np.tile(self._check_pars(pa), (n, 1))
        pa = np.asarray(check_finite("pars", pa), dtype=float) if pa.size else pa
        if pa.shape != (n, self.system.n_par):
            raise InputError(f"pars has shape {pa.shape}: must be ({n}, {self.system.n_par}) "
                             f"or ({self.system.n_par},)")
        t0 = check_finite("t0", t0)
        t1 = check_finite("t1", t1)
        grid = self._check_grid(t_eval, t0, t1)
        dense = bool(dense)
        if max_workers is not None and (not isinstance(max_workers, int) or max_workers < 1):
            raise InputError(f"max_workers = {max_workers!r}: must be an integer >= 1 or None")
        if n == 0:
            return []

        def member(ta, i):
            return self._run(ta, y0s[i], t0, [_Span(t1, grid, pa[i])], grid, dense)

        if self.backend == "scipy":
            return [member(None, i) for i in range(n)]
        workers = min(max_workers or os.cpu_count() or 1, n)
        if workers == 1:
            return [member(self._ta, i) for i in range(n)]
        local = threading.local()

        def job(i):
            ta = getattr(local, "ta", None)
            if ta is None:
                ta = local.ta = copy.deepcopy(self._ta)
            return member(ta, i)

        with ThreadPoolExecutor(max_workers=workers) as pool:
            return list(pool.map(job, range(n)))

    # ---- engine -------------------------------------------------------------------------

    def _run(self, ta, y0: np.ndarray, t0: float, spans: list[_Span],
             grid: np.ndarray | None, dense: bool) -> PropagationResult:
        acc = _Acc(self.events, self.system.n_state)
        t_last = spans[-1].t_end
        window = 10.0 * self.rtol * max(1.0, abs(t0))
        # last reported time of each event: t0 suppresses zeros at the start (see module doc)
        last = [t0] * len(self.events)
        if t_last == t0:
            t_fin, y_fin = t0, y0.copy()
            acc.message = "t1 == t0: nothing to integrate"
            if grid is not None and len(grid):
                acc.add_grid(grid, np.tile(y0, (len(grid), 1)))
            const = (lambda ts, _y=y0.copy(): np.tile(_y, (len(ts), 1)))
            dense_out = (DenseOutput([(t0, t0, const)], self.system.n_state, "heyoka")
                         if dense else None)
            return self._result(acc, t0, t_fin, y_fin, grid, dense_out, y0)
        # a grid point at t0 is the initial state
        for sp in spans[:1]:
            if sp.grid is not None and len(sp.grid) and sp.grid[0] == t0:
                acc.add_grid(sp.grid[:1], y0[None, :])
                sp.grid = sp.grid[1:]
        if self.backend == "heyoka":
            t_fin, y_fin = self._run_heyoka(ta, y0, t0, spans, dense, acc, last, window)
        else:
            t_fin, y_fin = self._run_scipy(y0, t0, spans, dense, acc, last, window)
        dense_out = None
        if dense:
            dense_out = DenseOutput(acc.segments, self.system.n_state, self.backend)
            if grid is not None and len(grid) and len(acc.segments):
                done = acc.n_grid()     # only the t0 point, if any
                rest = grid[done:]
                lo, hi = dense_out.t_min, dense_out.t_max
                rest = rest[(rest >= lo) & (rest <= hi)]
                if acc.status != STATUS_SUCCESS:   # stop at the final time reached
                    sgn = 1.0 if t_last > t0 else -1.0
                    rest = rest[sgn * rest <= sgn * t_fin]
                if len(rest):
                    acc.add_grid(rest, dense_out(rest))
        if not acc.message:
            acc.message = f"reached t1 = {float(t_fin)!r}"
        return self._result(acc, t0, t_fin, y_fin, grid, dense_out, y0)

    def _result(self, acc: _Acc, t0, t_fin, y_fin, grid, dense_out, y0) -> PropagationResult:
        n = self.system.n_state
        if grid is None:
            t = np.array([t0, t_fin])
            y = np.empty((2, n))
            y[0], y[1] = y0, y_fin
        else:
            t = np.concatenate(acc.grid_t) if acc.grid_t else np.zeros(0)
            y = np.vstack(acc.grid_y) if acc.grid_y else np.zeros((0, n))
        t_events, y_events = {}, {}
        for k, v in acc.ev_t.items():
            t_events[k] = np.array(v, dtype=float)
            yv = acc.ev_y[k]
            y_events[k] = np.array(yv, dtype=float) if yv else np.zeros((0, n))
        return PropagationResult(
            success=acc.status >= 0, status=acc.status, message=acc.message, t=t, y=y,
            t_final=float(t_fin), y_final=np.array(y_fin, dtype=float),
            terminal_event=acc.terminal, t_events=t_events, y_events=y_events,
            dense=dense_out, n_steps=int(acc.n_steps), backend=self.backend,
        )

    def _record_event(self, acc: _Acc, k: int, te: float, ye: np.ndarray, last: list,
                      window: float) -> bool | None:
        """Record a zero of event k; None if suppressed, else whether it is terminal."""
        if abs(te - last[k]) <= window:
            return None
        last[k] = te
        ev = self.events[k]
        acc.ev_t[ev.name].append(float(te))
        acc.ev_y[ev.name].append(np.array(ye, dtype=float))
        if ev.terminal and acc.terminal is None:
            acc.status, acc.terminal = STATUS_TERMINAL_EVENT, ev.name
            acc.message = f"terminal event '{ev.name}' at t = {float(te)!r}"
        return ev.terminal

    # heyoka ------------------------------------------------------------------------------

    def _run_heyoka(self, ta, y0, t0, spans, dense, acc, last, window):
        hy = _hy()
        ok_outcomes = _HY_OK if _HY_OK else _hy_ok_outcomes(hy)
        n_ev = len(self._hy_members)
        ta.time = t0
        ta.state[:] = y0
        if n_ev:
            ta.reset_cooldowns()
        for sp in spans:
            ta.pars[:] = sp.pars
            if not self._heyoka_span(ta, hy, sp, dense, acc, last, window, ok_outcomes, n_ev):
                break
        if not math.isfinite(ta.time):    # a degenerate step: report the last good state
            return acc.last_good
        return float(ta.time), ta.state.copy()

    def _heyoka_span(self, ta, hy, sp, dense, acc, last, window, ok_outcomes, n_ev) -> bool:
        """Integrate one leg; False when the run must stop (terminal event or failure)."""
        pts = sp.grid if (sp.grid is not None and not dense) else _NO_POINTS
        gi = 0
        while True:
            left = self.max_steps - acc.n_steps
            if left <= 0:
                return acc.fail(STATUS_STEP_LIMIT, f"step limit max_steps = {self.max_steps} "
                                f"reached at t = {float(ta.time)!r}")
            t_cur = float(ta.time)
            state = ta.state
            acc.last_good = (t_cur, state.copy())
            while gi < len(pts) and pts[gi] == t_cur:      # grid point at an event stop
                acc.add_grid(pts[gi:gi + 1], ta.state[None, :])
                gi += 1
            co = None
            try:
                if dense:
                    co = _TaylorRecorder()
                    out = ta.propagate_until(sp.t_end, max_steps=left, write_tc=True,
                                             callback=co)
                elif gi < len(pts):
                    rest = pts[gi:]
                    g = np.concatenate(([t_cur], rest,
                                        [sp.t_end] if rest[-1] != sp.t_end else []))
                    out = ta.propagate_grid(g, max_steps=left)
                    rows = np.asarray(out[5])[1:]
                    k = min(len(rows), len(rest))
                    acc.add_grid(rest[:k], rows[:k])
                    gi += k
                else:
                    out = ta.propagate_until(sp.t_end, max_steps=left)
            except (ValueError, RuntimeError) as exc:   # e.g. a NaN time left by a bad step
                return acc.fail(STATUS_SOLVER_FAILED, f"heyoka failed after t = "
                                f"{t_cur!r}: {exc}")
            outcome, n_steps = out[0], out[3]
            acc.n_steps += int(n_steps)
            if co is not None:
                seg = co.segment(t_cur, drop_last=outcome == hy.taylor_outcome.err_nf_state)
                if seg is not None:
                    acc.segments.append((seg.times[0], seg.times[-1], seg))
            if not (math.isfinite(ta.time) and np.isfinite(ta.state).all()) \
                    and outcome != hy.taylor_outcome.err_nf_state:
                return acc.fail(STATUS_NONFINITE, f"non-finite time or state in a step after "
                                f"t = {t_cur!r} (a Taylor recurrence degenerated: see "
                                "Ops.powi)")
            if outcome in ok_outcomes:
                return True
            code = int(outcome)
            if -n_ev <= code <= -1:
                te, ye = float(ta.time), ta.state.copy()
                hits = [self._record_event(acc, k, te, ye, last, window)
                        for k in self._hy_members[-code - 1]]
                if any(hits):
                    return False
                continue
            if outcome == hy.taylor_outcome.err_nf_state:
                where = (f"near t = {float(ta.time)!r}" if math.isfinite(ta.time)
                         else f"in a step after t = {t_cur!r}")
                return acc.fail(STATUS_NONFINITE, f"non-finite state detected {where} (the "
                                "solution blew up or hit a singularity, or a Taylor recurrence "
                                "degenerated: see Ops.powi)")
            if outcome == hy.taylor_outcome.step_limit:
                stalled = " (no progress: zero step sizes)" if ta.time == t_cur else ""
                return acc.fail(STATUS_STEP_LIMIT, f"step limit max_steps = {self.max_steps} "
                                f"reached at t = {float(ta.time)!r}{stalled}")
            return acc.fail(STATUS_SOLVER_FAILED, f"heyoka stopped with outcome {outcome!r} "
                            f"at t = {float(ta.time)!r}")

    # scipy -------------------------------------------------------------------------------

    def _run_scipy(self, y0, t0, spans, dense, acc, last, window):
        t_cur, y_cur = t0, y0.copy()
        with np.errstate(all="ignore"):
            for sp in spans:
                ok, t_cur, y_cur = self._scipy_span(t_cur, y_cur, sp, dense, acc, last, window)
                if not ok:
                    break
        return t_cur, y_cur

    def _scipy_span(self, t_a, y_a, sp, dense, acc, last, window):
        from scipy.integrate import DOP853
        from scipy.optimize import brentq

        rhs = self.system.rhs
        plist = list(np.asarray(sp.pars, dtype=float))   # numpy scalars: numpy semantics
        ops = NUMPY_OPS                                   # (1/0 = inf, not an exception)

        def fun(t, y):
            return np.asarray(rhs(t, list(y), plist, ops), dtype=float)

        evs = self.events
        gfns = [(lambda t, y, _f=ev.fn: float(_f(t, list(y), plist, ops))) for ev in evs]
        rtol = max(self.rtol, 100 * _EPS)   # scipy's floor
        try:
            solver = DOP853(fun, t_a, y_a, sp.t_end, rtol=rtol, atol=rtol)
        except Exception as exc:  # the RHS failed at the initial state
            acc.fail(STATUS_SOLVER_FAILED, f"DOP853 could not start at t = {float(t_a)!r}: {exc}")
            return False, t_a, y_a
        if not np.all(np.isfinite(solver.f)):
            acc.fail(STATUS_NONFINITE, "non-finite derivative at the initial state "
                     f"t = {float(t_a)!r}")
            return False, t_a, y_a
        pts = sp.grid if (sp.grid is not None and not dense) else _NO_POINTS
        gi = 0
        sgn = 1.0 if sp.t_end > t_a else -1.0
        g_old = [g(t_a, y_a) for g in gfns]
        while solver.status == "running":
            if acc.n_steps >= self.max_steps:
                acc.fail(STATUS_STEP_LIMIT, f"step limit max_steps = {self.max_steps} reached "
                         f"at t = {float(solver.t)!r}")
                return False, solver.t, solver.y.copy()
            t_prev, y_prev = solver.t, solver.y.copy()
            try:
                msg = solver.step()
            except ArithmeticError as exc:  # e.g. OverflowError inside a user's rhs
                acc.fail(STATUS_SOLVER_FAILED, f"DOP853 step failed after t = "
                         f"{float(t_prev)!r}: {exc!r}")
                return False, t_prev, y_prev
            if solver.status == "failed":
                acc.fail(STATUS_SOLVER_FAILED, f"DOP853 failed at t = {float(t_prev)!r}: {msg}")
                return False, t_prev, y_prev
            acc.n_steps += 1
            t_new, y_new = solver.t, solver.y
            if not (np.all(np.isfinite(y_new)) and np.all(np.isfinite(solver.f))):
                acc.fail(STATUS_NONFINITE, f"non-finite state detected near t = {float(t_new)!r} "
                         "(the solution blew up or hit a singularity)")
                return False, t_prev, y_prev
            interp = None
            t_hi, y_hi, stop = t_new, y_new.copy(), False
            if evs:
                g_new = [g(t_new, y_new) for g in gfns]
                roots = []
                for k, ev in enumerate(evs):
                    # a, b: the values at the earlier and the later time (direction is
                    # the sign of dg/dt, whichever way the integration runs, as in heyoka)
                    a, b = (g_old[k], g_new[k]) if sgn > 0 else (g_new[k], g_old[k])
                    up, down = a <= 0.0 <= b, a >= 0.0 >= b
                    if (ev.direction >= 0 and up) or (ev.direction <= 0 and down):
                        if a == b == 0.0:
                            continue
                        if interp is None:
                            interp = solver.dense_output()
                        fk = gfns[k]
                        root = brentq(lambda s: fk(s, interp(s)), t_prev, t_new,
                                      xtol=4 * _EPS, rtol=4 * _EPS)
                        roots.append((sgn * root, k, root))
                for _, k, root in sorted(roots):
                    if stop and root != t_hi:      # zeros at the terminal instant all count
                        break
                    y_r = interp(root)
                    if self._record_event(acc, k, root, y_r, last, window) and not stop:
                        t_hi, y_hi, stop = root, y_r, True
                g_old = g_new
            j = gi
            while j < len(pts) and sgn * pts[j] <= sgn * t_hi:
                j += 1
            if j > gi:
                if interp is None:
                    interp = solver.dense_output()
                ts = pts[gi:j]
                ys = interp(ts).T
                if ts[-1] == t_new:
                    ys[-1] = y_new
                acc.add_grid(ts, ys)
                gi = j
            if dense:
                if interp is None:
                    interp = solver.dense_output()
                acc.segments.append((t_prev, t_hi, interp))
            if stop:
                return False, t_hi, y_hi
        return True, solver.t, solver.y.copy()
