"""heyoka and a directed event that is exactly zero at the start of a run.

heyoka 7.13.2 misses every zero inside the first step when a directed event's function is exactly
0 at the step's start (the state an arc of a switching law starts from is the zero the previous
arc stopped at). :func:`esail.core.propagate.lead_in_edges` is the remedy the transfer kernels use:
the start window as a leg of its own. Found on a Quarta & Mengali (2016) Fig. 15 point, where the
3-D plain re-integration of a verified extremal missed the end of a 0.17-unit coast (issue 16).
"""

from __future__ import annotations

import numpy as np
import pytest

from esail.core.propagate import Event, OdeSystem, Propagator, lead_in_edges, start_window

# x' = 1 - 2 s + sin(s)/100, s' = 1 from x = s = 0: x rises from 0 and falls back through 0 near
# t = 1.0046, well inside heyoka's first step (the solution is almost a polynomial)
BUMP = OdeSystem("bump_zero_start", ("x", "s"), ("shift",),
                 lambda t, y, p, ops: [1.0 - 2.0 * y[1] + 0.01 * ops.sin(y[1]), 1.0 + 0.0 * p[0]])
T_ROOT = 1.0046145703411544     # heyoka's zero with the event off the surface (measured)


def _prop(backend: str = "heyoka") -> Propagator:
    ev = Event("down", lambda t, y, p, ops: y[0] + p[0], terminal=True, direction=-1)
    return Propagator(BUMP, rtol=1e-12, events=[ev], backend=backend)


def test_heyoka_misses_the_first_step_s_zero_from_a_start_on_the_surface():
    """The measured upstream behaviour the remedy is for: the zero is found when the event starts
    at 1e-300, lost when it starts at exactly 0. If a heyoka upgrade fixes it, this test fails and
    the lead-in legs can go."""
    prop = _prop()
    off = prop.advance(np.zeros(2), 0.0, 3.0, np.array([1e-300]))
    on = prop.advance(np.zeros(2), 0.0, 3.0, np.array([0.0]))
    assert off.status == 1 and off.t_final == pytest.approx(T_ROOT, rel=1e-12)
    assert on.status == 0 and on.t_final == 3.0          # ran through the zero


@pytest.mark.parametrize("backend", ["heyoka", "scipy"])
def test_the_start_window_as_its_own_leg_finds_the_zero(backend):
    prop = _prop(backend)
    edges = lead_in_edges(0.0, 3.0, prop.rtol)
    pars = np.zeros((2, 1))
    res = prop.advance_legs(np.zeros(2), edges, pars)
    assert res.status == 1 and res.t_final == pytest.approx(T_ROOT, rel=1e-9)
    dense = prop.propagate_legs(np.zeros(2), edges, pars, dense=True)
    assert dense.t_final == res.t_final and dense.dense is not None


def test_lead_in_edges():
    w = start_window(5.0, 1e-12)
    assert w == pytest.approx(5e-11)
    np.testing.assert_array_equal(lead_in_edges(5.0, 9.0, 1e-12), [5.0, 5.0 + w, 9.0])
    np.testing.assert_array_equal(lead_in_edges(5.0, 1.0, 1e-12), [5.0, 5.0 - w, 1.0])    # backward
    assert lead_in_edges(5.0, 5.0 + 0.5 * w, 1e-12) is None


@pytest.mark.parametrize("backend", ["heyoka", "scipy"])
def test_event_zero_tells_an_exact_zero_from_a_near_one(backend):
    """heyoka's own value at the start decides (a zero 1e-17 after the start is not one), at any
    start time; the twin integrator's cooldowns do not leak from one question to the next."""
    prop = _prop(backend)
    y = np.zeros(2)
    for t0 in (0.0, 5.0):
        assert prop.event_zero(y, t0, np.array([0.0]))
        assert not prop.event_zero(y, t0, np.array([-1e-17]))    # crosses zero 1e-17 later
        assert not prop.event_zero(y, t0, np.array([1e-300]))
        assert prop.event_zero(y, t0, np.array([0.0]))


def test_event_zero_is_the_zero_the_run_sees():
    """On g = p1 x + p0 with p0 = -(x0 p1) (and a few ulps off it), where heyoka's and numpy's
    last bits may differ (heyoka may fuse the multiply-add: then g is 0 only where x0 p1 is
    exact, while numpy's is 0 at every ulps = 0): the run from (0, x0) runs through the first step's zero exactly when
    event_zero says the start is on the surface."""
    bump = OdeSystem("bump_zero_start_2", ("x", "s"), ("shift", "slope"),
                     lambda t, y, p, ops: [1.0 - 2.0 * y[1] + 0.01 * ops.sin(y[1]), 1.0 + 0.0 * p[0]])
    ev = Event("down", lambda t, y, p, ops: p[1] * y[0] + p[0], terminal=True, direction=-1)
    prop = Propagator(bump, rtol=1e-12, events=[ev])
    rng = np.random.default_rng(3)
    answers = []
    cases = rng.uniform(0.5, 2.0, (40, 2))
    cases[::2] = np.round(cases[::2] * 64) / 64        # products exact in floating point
    for x0, p1 in cases:
        for ulps in (-2, -1, 0, 1, 2):
            p0 = -(x0 * p1)
            p0 += ulps * np.spacing(p0)
            pars, y0 = np.array([p0, p1]), np.array([x0, 0.0])
            on = prop.event_zero(y0, 0.0, pars)
            res = prop.advance(y0, 0.0, 3.0, pars)
            assert (res.status == 0) == on, (x0, p1, ulps)      # ran through the zero iff on it
            answers.append(on)
    assert any(answers) and not all(answers)
