"""Tests of the propagation layer :mod:`esail.core.propagate`.

Invariants (Kepler energy and angular momentum, the Jacobi constant of the circular restricted
three-body problem), analytic references (Kepler periapsis/apoapsis times, harmonic
oscillator), cross-method checks (heyoka vs scipy DOP853, grid vs dense, legs vs separate
runs, ensemble vs single runs), the compiled-code cache, bad input and failures.
Errors are measured in units of the requested tolerance where that is meaningful.
"""

from __future__ import annotations

import math
import os
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from esail.constants import MASS_RATIO_SUN_EARTH_MOON
from esail.core import propagate as pm
from esail.core.propagate import (
    BACKENDS,
    NUMPY_OPS,
    STATUS_NONFINITE,
    STATUS_STEP_LIMIT,
    STATUS_SUCCESS,
    STATUS_TERMINAL_EVENT,
    Event,
    OdeSystem,
    Propagator,
)
from esail.errors import InputError

RTOL = 1e-12


@pytest.fixture(autouse=True)
def _cache_in_tmp(monkeypatch, tmp_path):
    """Never write to the user's cache: every test gets its own disk cache directory."""
    monkeypatch.setenv("ESAIL_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("ESAIL_NO_CACHE", raising=False)


# --- systems -------------------------------------------------------------------------------


def kepler_rhs(t, y, p, ops):
    """Planar two-body problem, GM = p[0]."""
    x, yy, vx, vy = y
    r3 = ops.sqrt(x * x + yy * yy) ** 3
    return [vx, vy, -p[0] * x / r3, -p[0] * yy / r3]


KEPLER = OdeSystem("kepler_planar", ("x", "y", "vx", "vy"), ("gm",), kepler_rhs)


def oscillator_rhs(t, y, p, ops):
    """x'' = -omega^2 x."""
    return [y[1], -p[0] * y[0]]


OSC = OdeSystem("oscillator", ("x", "v"), ("omega2",), oscillator_rhs)


def cr3bp_rhs(t, y, p, ops):
    """Planar circular restricted three-body problem, synodic frame, Sun at (-mu, 0)."""
    x, yy, vx, vy = y
    mu = p[0]
    rs3 = ops.sqrt((x + mu) ** 2 + yy**2) ** 3
    re3 = ops.sqrt((x - 1 + mu) ** 2 + yy**2) ** 3
    ax = 2 * vy + x - (1 - mu) * (x + mu) / rs3 - mu * (x - 1 + mu) / re3
    ay = -2 * vx + yy - (1 - mu) * yy / rs3 - mu * yy / re3
    return [vx, vy, ax, ay]


CR3BP = OdeSystem("cr3bp_planar_uncontrolled", ("x", "y", "vx", "vy"), ("mass_ratio",), cr3bp_rhs)


def kepler_y0(ecc: float) -> np.ndarray:
    """Periapsis of the orbit a = 1, GM = 1 (period 2 pi), on the x axis."""
    rp = 1.0 - ecc
    return np.array([rp, 0.0, 0.0, math.sqrt((1.0 + ecc) / rp)])


def energy(y):
    y = np.atleast_2d(y)
    return 0.5 * (y[:, 2] ** 2 + y[:, 3] ** 2) - 1.0 / np.hypot(y[:, 0], y[:, 1])


def ang_mom(y):
    y = np.atleast_2d(y)
    return y[:, 0] * y[:, 3] - y[:, 1] * y[:, 2]


RADIAL_VELOCITY = lambda t, y, p, ops: y[0] * y[2] + y[1] * y[3]  # noqa: E731  r . v


# --- invariants ----------------------------------------------------------------------------


def test_kepler_energy_and_angular_momentum_conserved_100_orbits():
    """e = 0.5, 100 orbits at rtol 1e-12: drift of E and h within 50 tolerances.

    (Measured: 6 and 8 tolerance units; the bound leaves room for other CPUs / heyoka builds.)
    """
    y0 = kepler_y0(0.5)
    prop = Propagator(KEPLER, rtol=RTOL)
    t_eval = np.linspace(0.0, 100 * 2 * math.pi, 2001)
    res = prop.propagate(y0, 0.0, t_eval[-1], [1.0], t_eval=t_eval)
    assert res.success and res.status == STATUS_SUCCESS
    err_e = np.max(np.abs(energy(res.y) - energy(y0))) / abs(energy(y0)[0]) / RTOL
    err_h = np.max(np.abs(ang_mom(res.y) - ang_mom(y0))) / abs(ang_mom(y0)[0]) / RTOL
    assert err_e < 50 and err_h < 50, (err_e, err_h)


def test_jacobi_constant_conserved_uncontrolled_cr3bp():
    """Sun-(Earth+Moon) mass ratio 3.0404e-6; an orbit at 0.98 au over 10 synodic turns."""
    mu = MASS_RATIO_SUN_EARTH_MOON

    def jacobi(y):
        x, yy, vx, vy = np.atleast_2d(y).T
        rs = np.hypot(x + mu, yy)
        re = np.hypot(x - 1 + mu, yy)
        return x**2 + yy**2 + 2 * (1 - mu) / rs + 2 * mu / re - vx**2 - vy**2

    x0 = 0.98 - mu
    y0 = np.array([x0, 0.0, 0.0, 0.98 * (0.98**-1.5 - 1.0) + 0.002])
    t_eval = np.linspace(0.0, 10 * 2 * math.pi, 501)
    for backend in BACKENDS:
        res = Propagator(CR3BP, rtol=RTOL, backend=backend).propagate(
            y0, 0.0, t_eval[-1], [mu], t_eval=t_eval)
        assert res.success
        c = jacobi(res.y)
        drift = np.max(np.abs(c - c[0])) / abs(c[0]) / RTOL
        assert drift < 10, (backend, drift)     # measured: heyoka 0.001, DOP853 0.04


# --- cross-method --------------------------------------------------------------------------


def test_backends_agree_and_orbit_closes_after_5_periods():
    """After exactly 5 periods the Kepler orbit is back at periapsis (analytic reference)."""
    y0 = kepler_y0(0.5)
    t1 = 5 * 2 * math.pi
    finals = {}
    for backend in BACKENDS:
        res = Propagator(KEPLER, rtol=RTOL, backend=backend).propagate(y0, 0.0, t1, [1.0])
        assert res.success and res.backend == backend
        finals[backend] = res.y_final
        assert np.max(np.abs(res.y_final - y0)) < 1e-9, (backend, res.y_final - y0)
    assert np.max(np.abs(finals["heyoka"] - finals["scipy"])) < 1e-9


@pytest.mark.parametrize("backend", BACKENDS)
def test_grid_output_equals_dense_output_at_grid(backend):
    y0 = kepler_y0(0.3)
    t_eval = np.linspace(0.0, 7.3, 37)
    prop = Propagator(KEPLER, rtol=RTOL, backend=backend)
    grid = prop.propagate(y0, 0.0, 7.3, [1.0], t_eval=t_eval)
    dens = prop.propagate(y0, 0.0, 7.3, [1.0], dense=True)
    assert grid.dense is None and dens.dense is not None
    np.testing.assert_allclose(grid.t, t_eval, rtol=0, atol=0)
    np.testing.assert_allclose(dens.dense(t_eval), grid.y, rtol=0, atol=1e-14)
    np.testing.assert_allclose(dens.dense(7.3), dens.y_final, rtol=0, atol=1e-14)


def test_time_dependent_rhs_both_backends():
    """y' = cos(omega t) -> y = sin(omega t) / omega; uses ``t`` (heyoka.time)."""
    sys_t = OdeSystem("forced", ("y",), ("omega",), lambda t, y, p, ops: [ops.cos(p[0] * t)])
    t_eval = np.linspace(0.0, 20.0, 11)
    for backend in BACKENDS:
        res = Propagator(sys_t, backend=backend).propagate([0.0], 0.0, 20.0, [1.5], t_eval=t_eval)
        np.testing.assert_allclose(res.y[:, 0], np.sin(1.5 * t_eval) / 1.5, atol=1e-11)


def test_backward_integration_returns_to_start():
    y0 = kepler_y0(0.5)
    for backend in BACKENDS:
        prop = Propagator(KEPLER, rtol=RTOL, backend=backend)
        fwd = prop.propagate(y0, 0.0, 3.0, [1.0])
        t_eval = np.linspace(3.0, 0.0, 7)
        back = prop.propagate(fwd.y_final, 3.0, 0.0, [1.0], t_eval=t_eval, dense=True)
        assert back.success and back.t_final == 0.0
        np.testing.assert_allclose(back.y_final, y0, atol=1e-10)
        np.testing.assert_allclose(back.dense(t_eval), back.y, atol=1e-14)


# --- events --------------------------------------------------------------------------------


@pytest.mark.parametrize("backend", BACKENDS)
def test_kepler_apoapsis_and_periapsis_times(backend):
    """Apoapsis at (2k+1) pi, periapsis at 2 k pi (a = 1, GM = 1): located to ~1e-12.

    The run starts at periapsis: that zero at t0 is not reported (the start rule).
    """
    apo = Event("apoapsis", RADIAL_VELOCITY, direction=-1)
    peri = Event("periapsis", RADIAL_VELOCITY, direction=+1)
    prop = Propagator(KEPLER, rtol=RTOL, events=[apo, peri], backend=backend)
    res = prop.propagate(kepler_y0(0.5), 0.0, 10 * math.pi + 1.0, [1.0])
    assert res.success and res.status == STATUS_SUCCESS and res.terminal_event is None
    k = np.arange(5)
    # Errors in units of RTOL, measured: heyoka 0.1 (first apoapsis) to 8 (fifth periapsis);
    # DOP853 15 to 230 (its global error at rtol 1e-12 is larger; d(r.v)/dt = -1/3 at
    # apoapsis triples a state error into a time error), hence the looser scipy bound.
    atol, first = (1e-11, 2 * RTOL) if backend == "heyoka" else (1e-9, 100 * RTOL)
    np.testing.assert_allclose(res.t_events["apoapsis"], (2 * k + 1) * math.pi, rtol=0, atol=atol)
    np.testing.assert_allclose(res.t_events["periapsis"], 2 * (k + 1) * math.pi, rtol=0, atol=atol)
    assert abs(res.t_events["apoapsis"][0] - math.pi) < first
    r_apo = np.hypot(res.y_events["apoapsis"][:, 0], res.y_events["apoapsis"][:, 1])
    np.testing.assert_allclose(r_apo, 1.5, atol=1e-11)


@pytest.mark.parametrize("backend", BACKENDS)
def test_oscillator_zero_crossings_all_recorded(backend):
    """x = cos t: zeros at pi/2 + k pi; both directions recorded, integration continues."""
    both = Event("x_zero", lambda t, y, p, ops: y[0], direction=0)
    up = Event("x_up", lambda t, y, p, ops: y[0], direction=+1)
    res = Propagator(OSC, events=[both, up], backend=backend).propagate(
        [1.0, 0.0], 0.0, 20 * math.pi, [1.0])
    assert res.success and res.t_final == 20 * math.pi
    k = np.arange(20)
    np.testing.assert_allclose(res.t_events["x_zero"], math.pi / 2 + k * math.pi, atol=1e-11)
    np.testing.assert_allclose(res.t_events["x_up"], 1.5 * math.pi + 2 * k[:10] * math.pi, atol=1e-11)
    assert res.y_events["x_zero"].shape == (20, 2)
    # first zero, in units of RTOL (measured: heyoka 0.05, DOP853 ~10 over the run)
    assert abs(res.t_events["x_zero"][0] - math.pi / 2) < (RTOL if backend == "heyoka" else 30 * RTOL)


@pytest.mark.parametrize("backend", BACKENDS)
def test_terminal_event_stops_and_restart_does_not_retrigger(backend):
    stop = Event("x_half_down", lambda t, y, p, ops: y[0] - 0.5, terminal=True, direction=-1)
    prop = Propagator(OSC, events=[stop], backend=backend)
    t_eval = np.linspace(0.0, 10.0, 11)
    res = prop.propagate([1.0, 0.0], 0.0, 10.0, [1.0], t_eval=t_eval, dense=True)
    assert res.success and res.status == STATUS_TERMINAL_EVENT
    assert res.terminal_event == "x_half_down"
    assert abs(res.t_final - math.pi / 3) < 1e-12          # cos t = 1/2
    np.testing.assert_allclose(res.t, t_eval[:2])            # grid stops at the event
    assert res.dense.t_max == res.t_final
    np.testing.assert_allclose(res.t_events["x_half_down"], [res.t_final])
    # restarted on the surface: the next stop is the next downward crossing, 2 pi later
    again = prop.propagate(res.y_final, res.t_final, 10.0, [1.0])
    assert again.status == STATUS_TERMINAL_EVENT
    assert abs(again.t_final - (math.pi / 3 + 2 * math.pi)) < 1e-11


def test_event_direction_is_in_time_also_backward():
    """direction +1 means d fn/dt > 0, whichever way the integration runs (heyoka's rule)."""
    up = Event("x_up", lambda t, y, p, ops: y[0], direction=+1)
    for backend in BACKENDS:
        res = Propagator(OSC, events=[up], backend=backend).propagate(
            [1.0, 0.0], 0.0, -10.0, [1.0])
        np.testing.assert_allclose(res.t_events["x_up"], [-math.pi / 2, -2.5 * math.pi], atol=1e-11)


# --- legs ----------------------------------------------------------------------------------


@pytest.mark.parametrize("backend", BACKENDS)
def test_legs_equal_separate_runs_and_do_not_recompile(backend):
    """Piecewise-constant GM over 4 legs == 4 chained propagations; nothing recompiled."""
    y0 = kepler_y0(0.2)
    edges = np.array([0.0, 1.0, 2.5, 3.0, 5.0])
    gms = np.array([[1.0], [0.9], [1.2], [1.05]])
    prop = Propagator(KEPLER, rtol=RTOL, backend=backend)
    before = pm.cache_info()
    t_eval = np.linspace(0.0, 5.0, 21)
    legs = prop.propagate_legs(y0, edges, gms, t_eval=t_eval, dense=True)
    after = pm.cache_info()
    for key in ("compiles", "memory_hits", "disk_hits"):
        assert after[key] == before[key], key
    assert legs.success and legs.t_final == 5.0
    y, steps = y0, 0
    for k in range(4):
        r = prop.propagate(y, edges[k], edges[k + 1], gms[k])
        y, steps = r.y_final, steps + r.n_steps
    np.testing.assert_allclose(legs.y_final, y, rtol=0, atol=1e-14)
    assert legs.n_steps == steps
    np.testing.assert_allclose(legs.t, t_eval)
    np.testing.assert_allclose(legs.dense(t_eval), legs.y, atol=1e-14)  # dense across legs
    # the parameters really changed: a single-GM run differs
    single = prop.propagate(y0, 0.0, 5.0, [1.0])
    assert np.max(np.abs(single.y_final - legs.y_final)) > 1e-3


def test_legs_grid_without_dense_matches_dense():
    y0 = kepler_y0(0.2)
    edges = np.array([0.0, 1.0, 2.5])
    gms = np.array([[1.0], [0.8]])
    t_eval = np.array([0.0, 0.5, 1.0, 1.7, 2.5])   # points on the edges included
    prop = Propagator(KEPLER, rtol=RTOL)
    g = prop.propagate_legs(y0, edges, gms, t_eval=t_eval)
    d = prop.propagate_legs(y0, edges, gms, dense=True)
    np.testing.assert_allclose(g.t, t_eval)
    np.testing.assert_allclose(d.dense(t_eval), g.y, atol=1e-14)


def test_legs_events_not_duplicated_at_edges():
    up = Event("x_up", lambda t, y, p, ops: y[0], direction=+1)
    edges = np.linspace(0.0, 20.0, 41)              # 0.5-long legs
    pars = np.ones((40, 1))
    for backend in BACKENDS:
        res = Propagator(OSC, events=[up], backend=backend).propagate_legs([1.0, 0.0], edges, pars)
        np.testing.assert_allclose(res.t_events["x_up"], [1.5 * math.pi, 3.5 * math.pi,
                                                          5.5 * math.pi], atol=1e-11)


# --- cache ---------------------------------------------------------------------------------


def _fresh_system(tag: str) -> OdeSystem:
    """A system no other test compiled (the cache key contains the expressions)."""
    c = 1.0 + (hash(tag) % 1000) / 1e4
    return OdeSystem(f"cache_test_{tag}", ("x", "v"), ("k",),
                     lambda t, y, p, ops: [y[1], -p[0] * y[0] * c])


def test_disk_cache_used_by_fresh_propagator(tmp_path):
    """The pickled integrator (with its events: no Python callbacks, so it pickles) is
    loaded by a fresh Propagator once the in-process cache is cleared."""
    system = _fresh_system("fresh")
    ev = [Event("x_up", lambda t, y, p, ops: y[0], direction=+1)]
    first = Propagator(system, events=ev)
    assert first.setup_source == "compiled"
    files = list(Path(os.environ["ESAIL_CACHE_DIR"]).glob("*.pkl"))
    assert len(files) == 1
    assert Propagator(system, events=ev).setup_source == "memory"
    pm.clear_cache(memory=True)
    before = pm.cache_info()
    second = Propagator(system, events=ev)
    assert second.setup_source == "disk"
    after = pm.cache_info()
    assert after["compiles"] == before["compiles"]
    assert after["disk_hits"] == before["disk_hits"] + 1
    r1 = first.propagate([1.0, 0.0], 0.0, 5.0, [2.0])
    r2 = second.propagate([1.0, 0.0], 0.0, 5.0, [2.0])
    np.testing.assert_array_equal(r1.y_final, r2.y_final)
    np.testing.assert_array_equal(r1.t_events["x_up"], r2.t_events["x_up"])
    assert len(r2.t_events["x_up"]) == 1        # 3/4 of a period of omega ~ 1.4
    # a different tolerance, or no events, is a different entry
    assert Propagator(system, rtol=1e-10, events=ev).setup_source == "compiled"
    assert Propagator(system).setup_source == "compiled"


def test_disk_cache_used_by_second_process(tmp_path):
    script = (
        "from esail.core.propagate import OdeSystem, Propagator\n"
        "s = OdeSystem('cache_test_process', ('x', 'v'), ('k',),"
        " lambda t, y, p, ops: [y[1], -p[0] * ops.sin(y[0])])\n"
        "print(Propagator(s).setup_source)\n"
    )
    env = dict(os.environ, ESAIL_CACHE_DIR=str(tmp_path / "proc_cache"))
    out = [subprocess.run([sys.executable, "-c", script], env=env, capture_output=True,
                          text=True, check=True).stdout.strip() for _ in range(2)]
    assert out == ["compiled", "disk"]


def test_corrupt_cache_entry_is_recompiled():
    system = _fresh_system("corrupt")
    Propagator(system)
    (path,) = Path(os.environ["ESAIL_CACHE_DIR"]).glob("*.pkl")
    path.write_bytes(b"not a pickle at all")
    pm.clear_cache(memory=True)
    before = pm.cache_info()
    prop = Propagator(system)
    assert prop.setup_source == "compiled"
    after = pm.cache_info()
    assert after["disk_errors"] == before["disk_errors"] + 1
    assert prop.propagate([1.0, 0.0], 0.0, 1.0, [1.0]).success
    # the entry was rewritten and is valid again
    with open(path, "rb") as f:
        key, ta = pickle.load(f)
    pm.clear_cache(memory=True)
    assert Propagator(system).setup_source == "disk"


def test_no_cache_env_disables_disk_cache(monkeypatch):
    monkeypatch.setenv("ESAIL_NO_CACHE", "1")
    system = _fresh_system("nocache")
    assert Propagator(system).setup_source == "compiled"
    assert not list(Path(os.environ["ESAIL_CACHE_DIR"]).glob("*.pkl"))
    pm.clear_cache(memory=True)
    assert Propagator(system).setup_source == "compiled"


# --- ensemble ------------------------------------------------------------------------------


@pytest.mark.parametrize("backend", BACKENDS)
def test_ensemble_equals_individual_runs(backend):
    rng = np.random.default_rng(1)
    n = 6
    y0s = np.array([kepler_y0(e) for e in rng.uniform(0.0, 0.6, n)])
    gms = rng.uniform(0.8, 1.2, (n, 1))
    apo = Event("apoapsis", RADIAL_VELOCITY, direction=-1)
    prop = Propagator(KEPLER, rtol=RTOL, events=[apo], backend=backend)
    t_eval = np.linspace(0.0, 8.0, 9)
    ens = prop.ensemble(y0s, 0.0, 8.0, gms, t_eval=t_eval, max_workers=3)
    assert len(ens) == n
    for i, r in enumerate(ens):
        single = prop.propagate(y0s[i], 0.0, 8.0, gms[i], t_eval=t_eval)
        assert r.success
        np.testing.assert_array_equal(r.y, single.y)
        np.testing.assert_array_equal(r.t_events["apoapsis"], single.t_events["apoapsis"])
    # one parameter row for all members
    same = prop.ensemble(y0s[:2], 0.0, 1.0, [1.0])
    assert all(r.success for r in same)


# --- trivial and bad input, failures -------------------------------------------------------


def test_t1_equal_t0_returns_initial_state():
    res = Propagator(OSC).propagate([1.0, 0.5], 2.0, 2.0, [1.0], t_eval=[2.0], dense=True)
    assert res.success and res.n_steps == 0 and res.t_final == 2.0
    np.testing.assert_array_equal(res.y, [[1.0, 0.5]])
    np.testing.assert_array_equal(res.dense(2.0), [1.0, 0.5])


def test_evaluate_matches_symbolic_system():
    y = kepler_y0(0.5)
    np.testing.assert_allclose(KEPLER.evaluate(0.0, y, [1.0]), [0, y[3], -1 / 0.25, 0])
    many = np.column_stack([y, 2 * y])
    assert KEPLER.evaluate(0.0, many, [1.0]).shape == (4, 2)
    assert NUMPY_OPS.atan is NUMPY_OPS.arctan


@pytest.fixture
def osc_prop():
    return Propagator(OSC)      # function scope: built after the cache directory is set


@pytest.mark.parametrize(
    "call, param",
    [
        (lambda p: p.propagate([1.0], 0.0, 1.0, [1.0]), "y0"),
        (lambda p: p.propagate([1.0, np.nan], 0.0, 1.0, [1.0]), "y0"),
        (lambda p: p.propagate([1.0, 0.0], 0.0, 1.0, [np.inf]), "pars"),
        (lambda p: p.propagate([1.0, 0.0], 0.0, 1.0, [1.0, 2.0]), "pars"),
        (lambda p: p.propagate([1.0, 0.0], np.nan, 1.0, [1.0]), "t0"),
        (lambda p: p.propagate([1.0, 0.0], 0.0, np.inf, [1.0]), "t1"),
        (lambda p: p.propagate([1.0, 0.0], 0.0, 1.0, [1.0], t_eval=[0.5, 1.5]), "t_eval"),
        (lambda p: p.propagate([1.0, 0.0], 0.0, 1.0, [1.0], t_eval=[0.5, 0.2]), "t_eval"),
        (lambda p: p.propagate([1.0, 0.0], 0.0, 1.0, [1.0], t_eval=[0.5, np.nan]), "t_eval"),
        (lambda p: p.propagate([1.0, 0.0], 1.0, 0.0, [1.0], t_eval=[0.2, 0.5]), "t_eval"),
        (lambda p: p.propagate_legs([1.0, 0.0], [0.0, 1.0, 0.5], np.ones((2, 1))), "t_edges"),
        (lambda p: p.propagate_legs([1.0, 0.0], [0.0, 1.0, 2.0], np.ones((3, 1))), "pars_per_leg"),
        (lambda p: p.ensemble(np.ones((3, 3)), 0.0, 1.0, [1.0]), "y0s"),
        (lambda p: p.ensemble(np.ones((3, 2)), 0.0, 1.0, np.ones((2, 1))), "pars"),
        (lambda p: p.propagate([1.0, 0.0], 0.0, 1.0, [1.0], dense=True).dense(2.0), "t"),
        (lambda p: Propagator(OSC, backend="rk4"), "backend"),
        (lambda p: Propagator(OSC, rtol=0.0), "rtol"),
        (lambda p: Propagator(OSC, rtol=1e-2), "rtol"),
        (lambda p: Propagator(OSC, max_steps=0), "max_steps"),
        (lambda p: Event("e", lambda t, y, q, ops: y[0], direction=2), "direction"),
        (lambda p: OdeSystem("s", ("x", "x"), (), oscillator_rhs), "state_names"),
    ],
)
def test_bad_input_raises_input_error_naming_parameter(osc_prop, call, param):
    with pytest.raises(InputError) as info:
        call(osc_prop)
    assert str(info.value).startswith(param), str(info.value)


def test_rtol_range_message_gives_value_and_range():
    with pytest.raises(InputError, match=r"rtol = 0\.1: outside the valid range \(0, 0\.001\]"):
        Propagator(OSC, rtol=0.1)


@pytest.mark.parametrize("backend", BACKENDS)
def test_blow_up_gives_failure_not_exception(backend):
    """y' = y^2, y(0) = 1 blows up at t = 1: success False, grid only up to the blow-up."""
    blow = OdeSystem("blowup", ("y",), (), lambda t, y, p, ops: [y[0] ** 2])
    res = Propagator(blow, backend=backend).propagate([1.0], 0.0, 2.0, t_eval=[0.0, 0.5, 0.9, 1.5])
    assert not res.success and res.status < 0
    assert "t = 1.0" in res.message
    assert abs(res.t_final - 1.0) < 1e-9
    np.testing.assert_allclose(res.t, [0.0, 0.5, 0.9])
    np.testing.assert_allclose(res.y[:, 0], 1.0 / (1.0 - res.t), rtol=1e-9)
    if backend == "heyoka":
        assert res.status == STATUS_NONFINITE


@pytest.mark.parametrize("backend", BACKENDS)
def test_step_limit_gives_failure(backend):
    res = Propagator(KEPLER, backend=backend, max_steps=10).propagate(
        kepler_y0(0.5), 0.0, 100.0, [1.0])
    assert not res.success and res.status == STATUS_STEP_LIMIT
    assert res.n_steps <= 10 and res.t_final < 100.0
    assert "max_steps" in res.message


@pytest.mark.parametrize("backend", BACKENDS)
def test_dense_output_across_event_stops_matches_grid(backend):
    """Non-terminal events split the heyoka run into several calls: dense output spans them."""
    both = Event("x_zero", lambda t, y, p, ops: y[0])
    prop = Propagator(OSC, events=[both], backend=backend)
    t_eval = np.linspace(0.0, 12.0, 49)
    grid = prop.propagate([1.0, 0.0], 0.0, 12.0, [1.0], t_eval=t_eval)
    dens = prop.propagate([1.0, 0.0], 0.0, 12.0, [1.0], t_eval=t_eval, dense=True)
    assert len(dens.t_events["x_zero"]) == 4
    np.testing.assert_allclose(dens.y, grid.y, atol=1e-14)
    np.testing.assert_allclose(dens.dense(dens.t_events["x_zero"])[:, 0], 0.0, atol=1e-14)
    np.testing.assert_allclose(dens.dense(t_eval)[:, 0], np.cos(t_eval), atol=1e-11)


def test_terminal_and_recording_event_on_the_same_function_both_reported():
    """Same expression twice (heyoka would stop at one and could miss the other): one
    heyoka event serves both, so both are reported at the terminal instant."""
    rec = Event("x_zero_any", lambda t, y, p, ops: y[0])
    stop = Event("x_zero_up_stop", lambda t, y, p, ops: y[0], terminal=True, direction=+1)
    for backend in BACKENDS:
        res = Propagator(OSC, events=[rec, stop], backend=backend).propagate(
            [1.0, 0.0], 0.0, 20.0, [1.0])
        assert res.terminal_event == "x_zero_up_stop"
        np.testing.assert_allclose(res.t_events["x_zero_any"], [0.5 * math.pi, 1.5 * math.pi], atol=1e-11)
        np.testing.assert_allclose(res.t_events["x_zero_up_stop"], [1.5 * math.pi], atol=1e-11)


def test_heyoka_pow_at_zero_fails_cleanly_and_powi_works():
    """heyoka's Taylor recurrence for x**3.0 divides by x: started at x = 0 it breaks (a
    failure result, not an exception); the product form ops.powi(x, 3) integrates fine."""
    def make(use_powi):
        def rhs(t, y, p, ops):
            cube = ops.powi(y[0], 3) if use_powi else y[0] ** 3
            return [y[1], -y[0] - 0.1 * cube]
        return OdeSystem(f"duffing_{'powi' if use_powi else 'pow'}", ("x", "v"), (), rhs)

    bad = Propagator(make(False)).propagate([0.0, 1.0], 0.0, 10.0)
    assert not bad.success and bad.status < 0 and math.isfinite(bad.t_final)
    good = {b: Propagator(make(True), backend=b).propagate([0.0, 1.0], 0.0, 10.0) for b in BACKENDS}
    assert all(r.success for r in good.values())
    np.testing.assert_allclose(good["heyoka"].y_final, good["scipy"].y_final, atol=1e-10)
    assert NUMPY_OPS.powi(2.0, 3) == 8.0


def test_unused_trailing_parameter_is_an_input_error():
    def rhs(t, y, p, ops):
        return [p[0] * y[0]]

    system = OdeSystem("unused_par_check", ("x",), ("k", "unused"), rhs)
    with pytest.raises(InputError, match="par_names"):
        Propagator(system, rtol=1e-10)


def test_advance_equals_propagate_and_reports_a_nonfinite_start():
    def rhs(t, y, p, ops):
        return [y[1], -p[0] * y[0]]

    system = OdeSystem("advance_check", ("x", "v"), ("k",), rhs)
    prop = Propagator(system, rtol=1e-12, events=[Event("x0", lambda t, y, p, ops: y[0], terminal=True)])
    y0, p = np.array([1.0, 0.0]), np.array([4.0])
    a = prop.advance(y0, 0.0, 3.0, p)
    b = prop.propagate(y0, 0.0, 3.0, p)
    assert a.status == b.status == 1 and a.t_final == b.t_final
    np.testing.assert_array_equal(a.y_final, b.y_final)
    assert a.t_final == pytest.approx(math.pi / 4, abs=1e-12)
    bad = prop.advance(np.array([np.nan, 0.0]), 0.0, 1.0, p)
    assert not bad.success and bad.status < 0


def test_advance_fast_path_equals_the_general_loop():
    """Propagator.advance's single-call path gives the general loop's result field for field:
    no events, terminal events with directions, a non-terminal one (fast path off), a step
    limit, backward runs, t1 = t0, a non-finite start and a zero at the start."""
    import dataclasses

    from esail.core.propagate import Event, OdeSystem, PropagationResult, Propagator, Span

    osc = OdeSystem("osc_advance_cmp", ("x", "v"), ("k",), lambda t, y, p, ops: [y[1], -p[0] * y[0]])
    ev = {n: Event(n, fn, terminal=True, direction=d) for n, fn, d in (
        ("x0", lambda t, y, p, ops: y[0], 0), ("xup", lambda t, y, p, ops: y[0], 1),
        ("xdn", lambda t, y, p, ops: y[0], -1), ("v0", lambda t, y, p, ops: y[1], 0))}
    props = [Propagator(osc, events=[]), Propagator(osc, events=[ev["x0"]]),
             Propagator(osc, events=list(ev.values())),
             Propagator(osc, events=[ev["x0"], Event("vnt", lambda t, y, p, ops: y[1], terminal=False)]),
             Propagator(osc, events=[ev["x0"]], max_steps=2)]
    starts = [([1.0, 0.0], 0.0, 3.0), ([1.0, 0.0], 0.0, -3.0), ([0.0, 1.0], 0.0, 3.0), ([0.0, 1.0], 5.0, 1.0),
              ([1e-14, 1.0], 0.0, 3.0), ([1.0, 0.0], 0.0, 0.3), ([1.0, 0.0], 2.0, 2.0), ([np.nan, 0.0], 0.0, 1.0)]
    for prop in props:
        for y0, t0, t1 in starts:
            pars = np.array([4.0])
            a = prop.advance(np.array(y0), t0, t1, pars)
            b = prop._run(prop._integrator, np.array(y0), float(t0), [Span(float(t1), None, pars)], None, False)
            assert type(a) is type(b) is PropagationResult
            for f in dataclasses.fields(PropagationResult):
                va, vb = getattr(a, f.name), getattr(b, f.name)
                if isinstance(va, np.ndarray):
                    assert va.shape == vb.shape and np.array_equal(va, vb, equal_nan=True), f.name
                elif isinstance(va, dict):
                    assert list(va) == list(vb)
                    assert all(np.array_equal(va[k], vb[k]) for k in va), f.name
                else:
                    assert va == vb, (f.name, va, vb)


def test_status_is_a_named_enum_with_the_integers_kept():
    """Every path (general loop, advance's fast path, both backends, failures) gives a
    PropagationStatus member whose integer is the documented one."""
    from esail.core.propagate import PropagationStatus
    from esail.results import outcome_row

    assert {s.name: int(s) for s in PropagationStatus} == {
        "SUCCESS": 0, "TERMINAL_EVENT": 1, "NONFINITE": -1, "STEP_LIMIT": -2, "SOLVER_FAILED": -3}
    assert STATUS_TERMINAL_EVENT is PropagationStatus.TERMINAL_EVENT
    stop = Event("x_zero", lambda t, y, p, ops: y[0], terminal=True)
    results = []
    for backend in BACKENDS:
        prop = Propagator(OSC, events=[stop], backend=backend)
        results += [prop.propagate([1.0, 0.0], 0.0, 5.0, [1.0]),
                    prop.advance(np.array([1.0, 0.0]), 0.0, 5.0, np.array([1.0])),
                    prop.propagate([1.0, 0.0], 0.0, 1.0, [1.0]),
                    Propagator(OSC, backend=backend, max_steps=2).propagate([1.0, 0.0], 0.0, 50.0, [1.0])]
    for res in results:
        assert type(res.status) is PropagationStatus
    assert [r.status.name for r in results] == ["TERMINAL_EVENT", "TERMINAL_EVENT", "SUCCESS", "STEP_LIMIT"] * 2
    row = outcome_row(results[0])
    assert row["status"] == 1 and row["status_name"] == "terminal_event" and row["success"] is True
