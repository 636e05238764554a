"""The unchecked entry points of the propagation layer (``Propagator.advance`` with a grid,
``Propagator.advance_legs``) give the checked calls' results field for field, and legs whose
grid holds every edge (integrated over views of one joined array) equal leg-by-leg runs."""

from __future__ import annotations

import numpy as np
import pytest

from esail.core.propagate import BACKENDS, Propagator, Span
from esail.core.propagate.heyoka_backend import TAYLOR_GRID_MIN, _joined_grid
from kepler_cases import Y0, assert_same_fields, kepler, x_low

KEPLER = kepler("kepler_trusted")
# a terminal event that fires in the third leg of the forward runs below (x falls through -0.5)
FAR = x_low()
_same = assert_same_fields


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("events", [(), (FAR,)])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_advance_legs_and_advance_with_a_grid_equal_the_checked_calls(backend, events, sign):
    prop = Propagator(KEPLER, events=events, backend=backend)
    edges = sign * np.array([0.0, 0.7, 1.5, 2.6, 4.0])
    gms = np.array([[1.0], [0.9], [1.1], [1.0]])
    on_edges = np.union1d(np.linspace(0.0, 4.0, 33), np.abs(edges)) * sign       # every edge a grid point
    off_edges = np.linspace(0.05, 3.95, 17) * sign                                 # none
    for grid in (on_edges, off_edges, None):
        _same(prop.advance_legs(Y0, edges, gms, grid), prop.propagate_legs(Y0, edges, gms, t_eval=grid))
        _same(prop.advance(Y0, 0.0, 4.0 * sign, gms[0], grid), prop.propagate(Y0, 0.0, 4.0 * sign, gms[0], t_eval=grid))
    if events and sign > 0:          # the event stops the run inside a leg: the grid ends there
        res = prop.advance_legs(Y0, edges, gms, on_edges)
        assert res.terminal_event == "x_low" and edges[2] < res.t_final < edges[3]
        assert res.t[-1] <= res.t_final and len(res.t) < len(on_edges)
    if backend == "heyoka":          # the tight leg loop (joined grid or not) against the general loop
        general = Propagator(KEPLER, events=events)
        general._integrator._fast = None
        for grid in (on_edges, off_edges, None):
            _same(prop.advance_legs(Y0, edges, gms, grid), general.propagate_legs(Y0, edges, gms, t_eval=grid))


def test_legs_over_one_joined_grid_equal_leg_by_leg_runs():
    """The joined-grid path (every edge on the grid) against separate runs of each leg from the
    previous leg's end state: the same grid states and steps, bit for bit."""
    prop = Propagator(KEPLER)
    edges = np.array([0.0, 0.7, 1.5, 2.6, 4.0])
    gms = np.array([[1.0], [0.9], [1.1], [1.0]])
    grid = np.union1d(np.linspace(0.0, 4.0, 41), edges)
    spans = [Span(b, grid[(grid > a) & (grid <= b)], gm) for a, b, gm in zip(edges, edges[1:], gms)]
    assert _joined_grid(0.0, spans) is not None
    assert _joined_grid(0.0, spans[:1] + [Span(2.0, spans[1].grid, gms[1])]) is None   # a leg ending off its grid
    legs = prop.advance_legs(Y0, edges, gms, grid)
    ys, steps, y = [Y0], 0, Y0
    for k in range(4):
        g = grid[(grid >= edges[k]) & (grid <= edges[k + 1])]
        r = prop.propagate(y, edges[k], edges[k + 1], gms[k], t_eval=g)
        ys.append(r.y[1:])
        y, steps = r.y_final, steps + r.n_steps
    assert np.array_equal(legs.y, np.vstack(ys)) and legs.n_steps == steps
    assert np.array_equal(legs.t, grid)


@pytest.mark.parametrize("events", [(), (FAR,)])
@pytest.mark.parametrize("n", [40, TAYLOR_GRID_MIN + 10])
def test_fast_paths_equal_the_general_loop(events, n):
    """heyoka's single-call paths (a short grid through propagate_grid, a long one from the
    recorded steps, the legs over slices of the grid) against the general loop, field for field,
    with and without the grid's ends at t0 and t1 and with a terminal event inside."""
    fast = Propagator(KEPLER, events=events)
    general = Propagator(KEPLER, events=events)
    general._integrator._fast = None                 # every call takes the general loop
    for grid in (np.linspace(0.0, 4.0, n), np.linspace(0.01, 3.97, n)):
        assert fast._integrator.advance_grid(Y0, 0.0, 4.0, np.array([1.0]), grid) is not None
        _same(fast.advance(Y0, 0.0, 4.0, np.array([1.0]), grid), general.advance(Y0, 0.0, 4.0, np.array([1.0]), grid))
    edges = np.array([0.0, 0.7, 1.5, 2.6, 4.0])
    gms = np.array([[1.0], [0.9], [1.1], [1.0]])
    grid = np.union1d(np.linspace(0.0, 4.0, n), edges)
    legs = fast.advance_legs(Y0, edges, gms, grid)
    _same(legs, general.advance_legs(Y0, edges, gms, grid))
    if n < TAYLOR_GRID_MIN:                          # the legs' fast path is taken
        assert fast._integrator.advance_legs(Y0, edges, gms, grid) is not None
    if events:
        assert legs.terminal_event == "x_low" and len(legs.t) < len(grid)
