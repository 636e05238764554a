"""Flying a transfer's optimal attitude with a spinning sail (issue 19, part 3)."""

import dataclasses
import math

import numpy as np
import pytest

from esail.attitude import from_case
from esail.attitude.averaged import with_tether_inertia
from esail.attitude.steering import SteeringLaw
from esail.constants import AU, DEG, MM_S2
from esail.errors import InputError
from esail.fly import FlightOptions, FlightStatus, fly_transfer
from esail.transfer import TransferStatus, min_time_transfer


@pytest.fixture(scope="module")
def earth_mars():
    """MT's Earth-Mars transfer at a_c = 1 mm/s^2 (refined model): thrust, coast, thrust."""
    tr = min_time_transfer(AU, 1.524 * AU, 1.0 * MM_S2)
    assert tr.success and len(tr.coast_arcs) == 1
    return tr


@pytest.fixture(scope="module")
def sail3():
    return with_tether_inertia(from_case("att-sail-3"))


def test_large_bound_reproduces_the_ideal_transfer(earth_mars, sail3):
    """m_max = 0.9 and an actuator that keeps the axis on the command on the coast: the flown
    trajectory is the ideal one (flight time to 1e-4, arrival state to the solver's tolerance)."""
    fl = fly_transfer(earth_mars, sail3, SteeringLaw(m_max=0.9), FlightOptions(coast="actuator"))
    assert fl.success and fl.status == FlightStatus.OK
    assert abs(fl.tof_penalty) < 1e-4 * earth_mars.tof
    # the solver's boundary residual is ~1e-11 (relative radius and velocity); DOP853 at rtol 1e-11
    assert fl.final_position_error < 1e-9 * earth_mars.r1
    assert fl.final_velocity_error < 1e-9 * math.sqrt(1.32712440018e20 / earth_mars.r1)
    assert fl.max_pointing_error < 1e-6 * DEG
    hist = fl.history
    on = hist.thrust_on
    assert np.allclose(hist.V_high[on] + hist.V_low[on], 2 * sail3.V, rtol=1e-12)       # sigma (1 -+ m)
    assert np.allclose(hist.V_high[on] - hist.V_low[on], 2 * hist.modulation[on] * (sail3.V - sail3.V_w), rtol=1e-12)
    assert np.all(hist.V_high[~on] == 0.0) and np.any(~on)                              # voltage off on the coast


@pytest.fixture(scope="module")
def held(earth_mars, sail3):
    """5%, axis held on the coast (voltage off), spin held by an ideal actuator."""
    return fly_transfer(earth_mars, sail3, SteeringLaw(m_max=0.05), FlightOptions(spin="held"))


def test_holding_the_axis_on_the_coast_costs_flight_time(held):
    """Voltage off on the coast: the axis keeps its inertial direction while the local frame turns,
    and the thrust resumes far off the command, which the law takes days to remove."""
    fl = held
    assert fl.status == FlightStatus.OK and fl.spin == "held" and fl.spin_ratio == pytest.approx(1.0, abs=1e-9)
    assert 0.0 < fl.recovery_times[0] < 30 * 86400.0
    assert len(fl.switch_errors) == 1 and fl.switch_errors[0] > 10 * DEG
    assert fl.max_modulation <= 0.05 + 1e-15
    assert fl.tof_penalty > 0.0 and fl.miss_position > 1e3
    assert fl.message


@pytest.mark.slow
def test_a_free_spin_runs_away_under_the_steering(earth_mars, sail3):
    """The modulation's axial torque: turning the axis with the local frame spins the sail up, so
    the modulation the law needs grows with the spin (docs/fly.md)."""
    fl = fly_transfer(earth_mars, sail3, SteeringLaw(m_max=0.5), FlightOptions(coast="actuator"))
    assert fl.spin == "free" and fl.spin_ratio > 10.0
    on = fl.history.thrust_on
    assert fl.history.modulation_needed[on][-1] > 2 * fl.history.modulation_needed[on][0]


@pytest.mark.slow
def test_a_low_voltage_coast_steers_the_axis_at_the_price_of_thrust(earth_mars, sail3, held):
    fl = fly_transfer(earth_mars, sail3, SteeringLaw(m_max=0.05), FlightOptions(spin="held", coast="low-voltage",
                                                                                coast_level=0.05))
    assert fl.switch_errors[0] < 0.1 * held.switch_errors[0]
    off = ~fl.history.thrust_on
    assert np.all(fl.history.V_high[off] > sail3.V_w) and np.all(fl.history.V_high[off] < sail3.V)
    assert fl.miss_position > 0.0


def test_plots_draw_the_flight(held):
    from esail.plotting.fly import plot_modulation, plot_pointing_error, plot_spin, plot_voltages

    for plot in (plot_pointing_error, plot_modulation, plot_voltages, plot_spin):
        ax = plot(held)
        assert ax.get_lines()


def test_a_transfer_that_did_not_converge_is_refused(earth_mars, sail3):
    bad = dataclasses.replace(earth_mars, success=False, status=TransferStatus.NOT_CONVERGED, message="no")
    with pytest.raises(InputError, match="did not converge"):
        fly_transfer(bad, sail3)


def test_a_spin_too_slow_for_the_averaging_is_refused(earth_mars):
    with pytest.raises(InputError, match="too slow"):
        fly_transfer(earth_mars, from_case("att-sail-5"))     # ATT's I_t = 1000 kg m^2


@pytest.mark.parametrize("m_max", [0.0, 1.0])
def test_a_modulation_bound_outside_zero_one_is_refused(earth_mars, sail3, m_max):
    with pytest.raises(InputError, match="m_max"):
        fly_transfer(earth_mars, sail3, SteeringLaw(m_max=m_max))


@pytest.mark.slow
def test_flyability_of_sail1_within_one_percent(earth_mars):
    from esail.fly import flyability

    row = flyability(earth_mars, with_tether_inertia(from_case("att-sail-1")), bounds=(0.01,), label="sail 1")
    assert 0.0 < row.modulation_needed < 0.01 and row.flyable(0.01) and not row.flyable(0.5 * row.modulation_needed)
    assert row.flights[0].status == FlightStatus.OK
    assert row.spin_ratio_free > 10.0


@pytest.mark.slow
def test_guidance_reaches_the_target_orbit_after_the_coast(earth_mars, sail3, held):
    """Re-plans of the rest of the schedule (point 4): the held-axis flight that misses the target
    orbit by 1e5 km open loop reaches it, at the price of a longer flight."""
    from esail.fly import GuidanceOptions, GuidanceStatus, guided_flight

    g = guided_flight(earth_mars, sail3, SteeringLaw(m_max=0.05), FlightOptions(spin="held"),
                      GuidanceOptions(replans=(0.5,)))
    assert g.status == GuidanceStatus.OK and len(g.replans) == 2      # at half-way and at the switch back
    assert g.miss_position < 1e-3 * held.miss_position
    assert g.tof_penalty > 0.0


def test_guidance_options_are_checked():
    from esail.fly import GuidanceOptions

    with pytest.raises(InputError, match="replans"):
        GuidanceOptions(replans=(1.2,))
