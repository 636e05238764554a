"""A minimal propagation backend, added as the checklist of :class:`esail.core.propagate.Backend`
(and docs/propagation.md, "Add a propagation backend") says, run through the public Propagator.

The example is the classical fixed-step Runge-Kutta method of order 4 with a cubic Hermite
interpolant for dense output; it locates no events. Its answers are checked against the
harmonic oscillator's analytic solution, a closed Kepler orbit and the heyoka backend.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from esail.core.propagate import (
    STATUS_STEP_LIMIT,
    STATUS_SUCCESS,
    Backend,
    Event,
    OdeSystem,
    Propagator,
    backend_names,
    register_backend,
    unregister_backend,
)
from esail.core.propagate.ops import NUMPY_OPS
from esail.errors import InputError

NAME = "rk4_example"


class RK4Example(Backend):
    """Classical RK4 with a fixed step ``h = rtol ** (1/4)`` (global error of the order of rtol)."""

    name = NAME                                       # checklist 1

    def __init__(self, system, events, *, rtol, max_steps, options):   # checklist 2
        super().__init__(system, events, rtol=rtol, max_steps=max_steps, options=options)
        if self.events:
            raise InputError(f"events = {self.events!r}: the RK4 example locates no events")
        self.h = rtol ** 0.25
        self.setup_source = "none"

    def _f(self, t, y, pars):
        return np.asarray(self.system.rhs(t, list(y), list(pars), NUMPY_OPS), dtype=float)

    def _step(self, t, y, h, pars):
        k1 = self._f(t, y, pars)
        k2 = self._f(t + h / 2, y + h / 2 * k1, pars)
        k3 = self._f(t + h / 2, y + h / 2 * k2, pars)
        k4 = self._f(t + h, y + h * k3, pars)
        return y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), k1

    @staticmethod
    def _hermite(t0, y0, f0, t1, y1, f1):
        """Cubic Hermite piece on [t0, t1]: f(ts) -> (m, n_state) rows."""
        def piece(ts):
            h = t1 - t0
            s = ((np.asarray(ts) - t0) / h)[:, None]
            return ((2 * s**3 - 3 * s**2 + 1) * y0 + (s**3 - 2 * s**2 + s) * h * f0
                    + (-2 * s**3 + 3 * s**2) * y1 + (s**3 - s**2) * h * f1)
        return piece

    def integrate(self, run, y0, t0, spans, dense):          # checklist 3
        t, y = t0, y0.copy()
        for sp in spans:
            targets = [] if (dense or sp.grid is None) else list(sp.grid)
            if not targets or targets[-1] != sp.t_end:
                targets.append(sp.t_end)
            for target in targets:
                n = max(1, math.ceil(abs(target - t) / self.h))
                h = (target - t) / n
                for i in range(n):
                    if run.n_steps >= self.max_steps:          # 3a
                        run.fail(STATUS_STEP_LIMIT, f"step limit max_steps = {self.max_steps} "
                                 f"reached at t = {t!r}")
                        return t, y
                    t_new = target if i == n - 1 else t + h
                    y_new, f0 = self._step(t, y, t_new - t, sp.pars)
                    run.n_steps += 1
                    if dense:                                  # 3b
                        f1 = self._f(t_new, y_new, sp.pars)
                        run.segments.append((t, t_new, self._hermite(t, y, f0, t_new, y_new, f1)))
                    t, y = t_new, y_new
                if not dense and sp.grid is not None and target in sp.grid:
                    run.add_grid(np.array([t]), y[None, :])
        return t, y


@pytest.fixture(autouse=True)
def _registered(monkeypatch, tmp_path):
    """The example is registered for each test only (the other tests loop over the built-ins)."""
    monkeypatch.setenv("ESAIL_CACHE_DIR", str(tmp_path / "cache"))
    register_backend(RK4Example)                             # checklist 5
    yield
    unregister_backend(NAME)


OSC = OdeSystem("oscillator_rk4_example", ("x", "v"), ("omega2",),
                lambda t, y, p, ops: [y[1], -p[0] * y[0]])


def kepler_rhs(t, y, p, ops):
    x, yy, vx, vy = y
    r3 = ops.sqrt(x * x + yy * yy) ** 3
    return [vx, vy, -p[0] * x / r3, -p[0] * yy / r3]


KEPLER = OdeSystem("kepler_rk4_example", ("x", "y", "vx", "vy"), ("gm",), kepler_rhs)


def test_oscillator_through_the_public_propagator():          # checklist 6
    """x'' = -x from (1, 0): x = cos t, v = -sin t on a grid, to within rtol (measured 0.04 rtol)."""
    rtol = 1e-8
    prop = Propagator(OSC, rtol=rtol, backend=NAME)
    assert prop.setup_source == "none" and NAME in backend_names()
    t_eval = np.linspace(0.0, 2 * math.pi, 17)
    res = prop.propagate([1.0, 0.0], 0.0, 2 * math.pi, [1.0], t_eval=t_eval)
    assert res.success and res.status == STATUS_SUCCESS and res.backend == NAME
    assert res.message == f"reached t1 = {2 * math.pi!r}"
    np.testing.assert_array_equal(res.t, t_eval)
    np.testing.assert_allclose(res.y[:, 0], np.cos(t_eval), rtol=0, atol=rtol)
    np.testing.assert_allclose(res.y[:, 1], -np.sin(t_eval), rtol=0, atol=rtol)


def test_kepler_orbit_closes_and_agrees_with_heyoka():
    """e = 0.5, a = 1, GM = 1: back at periapsis after one period; heyoka agrees."""
    ecc = 0.5
    y0 = np.array([1 - ecc, 0.0, 0.0, math.sqrt((1 + ecc) / (1 - ecc))])
    t1 = 2 * math.pi
    rk4 = Propagator(KEPLER, rtol=1e-10, backend=NAME).propagate(y0, 0.0, t1, [1.0])
    ref = Propagator(KEPLER, rtol=1e-12).propagate(y0, 0.0, t1, [1.0])
    assert rk4.success and ref.success
    np.testing.assert_allclose(rk4.y_final, y0, rtol=0, atol=1e-7)
    np.testing.assert_allclose(rk4.y_final, ref.y_final, rtol=0, atol=1e-7)


def test_dense_output_legs_and_backward_integration():
    """Dense output across legs (a parameter change at the edge) and a backward run."""
    rtol = 1e-8
    prop = Propagator(OSC, rtol=rtol, backend=NAME)
    legs = prop.propagate_legs([1.0, 0.0], [0.0, 1.0, 3.0], [[1.0], [1.0]], dense=True)
    ts = np.linspace(0.0, 3.0, 31)
    np.testing.assert_allclose(legs.dense(ts)[:, 0], np.cos(ts), rtol=0, atol=rtol)
    back = prop.propagate([1.0, 0.0], 0.0, -2.0, [1.0], t_eval=[0.0, -1.0, -2.0])
    np.testing.assert_allclose(back.y[:, 1], -np.sin(back.t), rtol=0, atol=rtol)


def test_step_limit_is_a_failure_result():
    res = Propagator(OSC, rtol=1e-8, backend=NAME, max_steps=5).propagate([1.0, 0.0], 0.0, 1.0, [1.0])
    assert not res.success and res.status == STATUS_STEP_LIMIT and res.n_steps == 5
    assert "max_steps" in res.message


def test_registry_refuses_duplicates_non_backends_and_unknown_names():
    with pytest.raises(InputError, match="exists"):
        register_backend(RK4Example)
    with pytest.raises(InputError, match="^backend"):
        register_backend(dict)
    with pytest.raises(InputError, match="^events"):
        Propagator(OSC, backend=NAME, events=[Event("x", lambda t, y, p, ops: y[0])])
    with pytest.raises(InputError, match="^name"):
        unregister_backend("heyoka")
    unregister_backend(NAME)
    try:
        with pytest.raises(InputError, match="^backend = 'rk4_example': unknown"):
            Propagator(OSC, backend=NAME)
    finally:
        register_backend(RK4Example)
