"""The step polynomials of the heyoka backend (:mod:`esail.core.propagate.taylor`) and the paths
that use them: the compiled evaluation against the numpy formulas, a long grid from the recorded
polynomials against heyoka's ``propagate_grid``, and the tight loop over legs against the general
loop (each path forced by a test-only switch, the same inputs)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from esail.core.propagate import Event, OdeSystem, Propagator, heyoka_backend, taylor
from esail.core.propagate.backend import Run


def _polynomials(rng, n_steps=40, n_state=5, order=12, backward=False):
    h = rng.uniform(0.2, 1.0, n_steps)
    times = np.concatenate(([0.0], np.cumsum(-h if backward else h)))
    tcs = rng.normal(size=(n_steps, n_state, order + 1)) * 0.5 ** np.arange(order + 1)
    return times, tcs


@pytest.mark.parametrize("backward", [False, True])
def test_compiled_evaluation_equals_the_numpy_formulas(backward):
    """Sorted times (the step-by-step pass), unsorted ones (bisection) and the step boundaries
    (which take the step starting there) against the numpy version of the same formulas."""
    rng = np.random.default_rng(1)
    times, tcs = _polynomials(rng, backward=backward)
    lo, hi = sorted((times[0], times[-1]))
    ts = np.sort(rng.uniform(lo, hi, 500))
    ts = ts[::-1] if backward else ts
    ts = np.concatenate((ts, times))               # the boundaries too (out of order: unsorted)
    ts = np.concatenate((ts, np.sort(rng.uniform(lo, hi, taylor.COMPILED_MIN))))   # the compiled pass
    for sample in (ts[:500], ts, rng.permutation(ts)):
        ref = np.empty((len(sample), tcs.shape[1]))
        taylor._evaluate_numpy(times, tcs, sample, ref)
        got = taylor.evaluate(times, tcs, np.ascontiguousarray(sample))
        assert np.max(np.abs(got - ref)) < 1e-13
    # at a boundary the value is the starting step's constant term, exactly (both passes)
    bounds = np.tile(times[1:-1], taylor.COMPILED_MIN // (len(times) - 2) + 1)
    bounds = bounds[np.argsort(bounds * (-1 if backward else 1), kind="stable")]
    assert len(bounds) >= taylor.COMPILED_MIN
    for b in (times[1:-1].copy(), bounds):
        got = taylor.evaluate(times, tcs, b)
        k = np.searchsorted(times[1:-1] * (-1 if backward else 1), b * (-1 if backward else 1))
        assert np.array_equal(got, tcs[1:, :, 0][k])


def _oscillator():
    return OdeSystem("taylor_test_osc", ("x", "v"), ("w",), lambda t, y, p, ops: [y[1], -p[0] * p[0] * y[0]])


def _run_both(monkeypatch, call):
    """``call()`` with the grid from the step polynomials and through propagate_grid."""
    monkeypatch.setattr(heyoka_backend, "TAYLOR_GRID_MIN", 1)
    a = call()
    monkeypatch.setattr(heyoka_backend, "TAYLOR_GRID_MIN", 10**9)
    b = call()
    return a, b


@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_long_grid_from_the_polynomials_equals_propagate_grid(monkeypatch, direction):
    """Same steps, same grid points (also stopped by a terminal event), values equal to rounding;
    and both equal the analytic solution to the tolerance."""
    ev = Event("x_min", lambda t, y, p, ops: y[0] + 0.999, terminal=True, direction=-1)
    prop = Propagator(_oscillator(), events=[ev])
    grid = direction * np.linspace(0.0, 20.0, 3001)
    for w in (0.5, 1.0):     # w = 1 reaches x = -0.999 (terminal); w = 0.5 with y0 = 0.5 never does
        y0 = [0.5, 0.0] if w == 0.5 else [1.0, 0.0]
        a, b = _run_both(monkeypatch, lambda: prop.propagate(y0, 0.0, grid[-1], [w], t_eval=grid))
        assert a.status == b.status and a.n_steps == b.n_steps and a.terminal_event == b.terminal_event
        assert np.array_equal(a.t, b.t) and len(a.t) < len(grid) if w == 1.0 else len(a.t) == len(grid)
        assert np.max(np.abs(a.y - b.y)) < 1e-13
        assert np.max(np.abs(a.y[:, 0] - y0[0] * np.cos(w * a.t))) < 1e-10


def test_tight_leg_loop_equals_the_general_loop(monkeypatch):
    """propagate_legs with every event terminal: the tight loop (one call per leg) and the general
    loop give the same run, with a grid and with a stop at an event."""
    ev = Event("x_min", lambda t, y, p, ops: y[0] + 0.8, terminal=True, direction=-1)
    prop = Propagator(_oscillator(), events=[ev])
    edges = np.linspace(0.0, 6.0, 13)
    grid = np.linspace(0.0, 6.0, 241)
    for w_scale in (0.3, 1.0):                      # no stop; a stop at x = -0.8
        pars = (w_scale * np.linspace(0.8, 1.2, 12))[:, None]
        fast = prop.propagate_legs([1.0, 0.0], edges, pars, t_eval=grid)
        monkeypatch.setattr(prop._integrator, "_fast", None)
        general = prop.propagate_legs([1.0, 0.0], edges, pars, t_eval=grid)
        monkeypatch.undo()
        assert fast.status == general.status and fast.n_steps == general.n_steps
        assert fast.terminal_event == general.terminal_event
        assert np.array_equal(fast.t, general.t) and np.array_equal(fast.y, general.y)
        assert fast.t_final == general.t_final and np.array_equal(fast.y_final, general.y_final)
        assert {k: v.tolist() for k, v in fast.t_events.items()} == {k: v.tolist() for k, v in general.t_events.items()}
    assert fast.terminal_event == "x_min" and len(fast.t) < len(grid)


def test_run_grid_grows_past_the_announced_size_and_cuts_at_a_nonfinite_state():
    run = Run((), 2, 0.0, 1e-12, n_grid=2)
    run.add_grid(np.array([1.0, 2.0, 3.0]), np.ones((3, 2)))
    rows = run.grid_rows(2)
    rows[:] = [[1.0, 1.0], [math.nan, 0.0]]
    run.commit_grid(np.array([4.0, 5.0]))
    t, y = run.grid()
    assert t.tolist() == [1.0, 2.0, 3.0, 4.0] and y.shape == (4, 2) and run.n_grid() == 4
