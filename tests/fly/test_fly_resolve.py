"""Closing the loop by re-solving the remaining transfer from the flown state (issue 19, point 4)."""

import math

import numpy as np
import pytest

from esail.attitude import from_case
from esail.attitude.averaged import with_tether_inertia
from esail.attitude.steering import SteeringLaw
from esail.constants import AU, MM_S2
from esail.errors import InputError
from esail.fly import (FlightOptions, ResolveOptions, ResolveStatus, carried_guess, fly_transfer, planar_arcs,
                       resolved_flight)
from esail.transfer import min_time_transfer
from esail.transfer.spatial import min_time_transfer_3d
from esail.transfer.spatial.boundary import OrbitArrival, StateDeparture
from esail.transfer.spatial.orbits import circular_orbit


@pytest.fixture(scope="module")
def earth_mars():
    return min_time_transfer(AU, 1.524 * AU, 1.0 * MM_S2)


def test_a_re_solve_from_the_extremal_itself_keeps_its_flight_time(earth_mars):
    """Bellman: the rest of a minimum-time extremal is the minimum-time transfer from its state.
    Started from the carried unknowns, the state-departure solve returns the same arrival time."""
    g = min_time_transfer_3d(circular_orbit(AU), circular_orbit(1.524 * AU), 1.0 * MM_S2, guess=earth_mars)
    assert g.success and g.tof == pytest.approx(earth_mars.tof, rel=1e-9)
    i = len(g.history.t) // 3
    t = float(g.history.t[i])
    res = min_time_transfer_3d(StateDeparture(tuple(g.history.position[i]), tuple(g.history.velocity[i])),
                               OrbitArrival(circular_orbit(1.524 * AU)), 1.0 * MM_S2, guess=carried_guess(g, t))
    assert res.success
    # the history's sample is the extremal's state to the integrator's tolerance (rtol 1e-12)
    assert t + res.tof == pytest.approx(g.tof, rel=1e-8)
    assert np.allclose(res.history.position[-1], g.history.position[-1], rtol=0, atol=1e-6 * AU)


def test_the_plan_switches_at_the_extremal_s_own_switch_times(earth_mars):
    """The flown plan's arcs change at the extremal's switch times, not at the first history sample
    of the new mode (the sample at a switch may carry either mode: a plan cut there switched up to
    a sample, 0.3 days, late)."""
    g = min_time_transfer_3d(circular_orbit(AU), circular_orbit(1.524 * AU), 1.0 * MM_S2, guess=earth_mars)
    t0 = 5.0 * 86400.0
    for ext in (g, min_time_transfer_3d(StateDeparture(tuple(g.history.position[200]), tuple(g.history.velocity[200])),
                                        OrbitArrival(circular_orbit(1.524 * AU)), 1.0 * MM_S2,
                                        guess=carried_guess(g, float(g.history.t[200])))):
        assert ext.success and len(ext.switch_times) == 2
        arcs = planar_arcs(ext, t0)
        assert [a.on for a in arcs] == [True, False, True]
        assert [a.t0 - t0 for a in arcs[1:]] == pytest.approx(list(ext.switch_times), rel=1e-12)
        assert [a.t1 for a in arcs[:-1]] == [a.t0 for a in arcs[1:]]
        assert arcs[-1].t1 - t0 == pytest.approx(ext.tof, rel=1e-12)


def test_re_solving_reaches_the_target_orbit_after_the_coast(earth_mars):
    """Sail 3 at 5%, axis held on the coast: open loop it misses Mars's orbit by 1e5 km; re-solving
    the rest of the transfer from the flown state gets within 1% of that, for extra flight time."""
    sail = with_tether_inertia(from_case("att-sail-3"))
    law, opts = SteeringLaw(m_max=0.05), FlightOptions(spin="held", rtol=1e-9, num=101)
    open_loop = fly_transfer(earth_mars, sail, law, opts)
    r = resolved_flight(earth_mars, sail, law, opts, ResolveOptions(replans=(0.75, 0.9), rtol=1e-9))
    assert r.status == ResolveStatus.OK and r.success and len(r.replans) == 3     # the switch back is added
    assert r.miss_position < 1e-2 * open_loop.miss_position
    assert r.miss_velocity < 1e-2 * open_loop.miss_velocity
    assert 0.0 < r.tof_penalty < 10 * 86400.0
    assert math.isfinite(r.replans[-1][2]) and r.message


def test_resolve_options_are_checked():
    with pytest.raises(InputError, match="replans"):
        ResolveOptions(replans=(0.0,))
    with pytest.raises(InputError, match="max_work"):
        ResolveOptions(max_work=1.0)


@pytest.mark.slow
def test_the_continuation_converges_the_re_solves_just_after_the_switch(earth_mars):
    """Re-solves every 2% of the flight after the coast (sail 3, 5%): from the carried guess alone
    two of them (at days 332 and 508) stall at |F| 3e-4 and 9e-6; continued in the departure state
    from the extremal's own state they all converge."""
    sail = with_tether_inertia(from_case("att-sail-3"))
    dense = tuple(np.round(np.arange(0.64, 0.99, 0.02), 3))
    r = resolved_flight(earth_mars, sail, SteeringLaw(m_max=0.05), FlightOptions(spin="held"),
                        ResolveOptions(replans=(0.25, 0.5, *dense)))
    assert r.status == ResolveStatus.OK and len(r.replans) == 21 and all(c for _, c, _, _ in r.replans)
