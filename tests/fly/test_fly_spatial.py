"""Flying 3-D transfers (SpatialTransferResult): the command is the normal history in the local frame."""

import math

import numpy as np
import pytest

from esail.attitude import from_case
from esail.attitude.averaged import with_tether_inertia
from esail.attitude.steering import SteeringLaw
from esail.constants import AU, DEG, GM_SUN, MM_S2
from esail.errors import InputError
from esail.fly import FlightOptions, FlightStatus, fly_transfer, guided_flight
from esail.fly.schedule import VectorArc, spatial_schedule
from esail.transfer import min_time_transfer
from esail.transfer.spatial import min_time_transfer_3d
from esail.transfer.spatial.orbits import circular_orbit


@pytest.fixture(scope="module")
def sail3():
    return with_tether_inertia(from_case("att-sail-3"))


def _reproduces(tr, fl):
    """Flight time to 1e-4 and the arrival state to the solver's tolerance (residual ~1e-11)."""
    assert fl.success and fl.status == FlightStatus.OK
    assert abs(fl.tof_penalty) < 1e-4 * tr.tof
    r1 = float(np.linalg.norm(tr.history.position[-1]))
    assert fl.final_position_error < 1e-9 * r1
    assert fl.final_velocity_error < 1e-9 * math.sqrt(GM_SUN / r1)
    assert fl.max_pointing_error < 1e-6 * DEG


@pytest.fixture(scope="module")
def earth_mars():
    """MT Earth-Mars, planar and solved again by the 3-D method from the planar result."""
    planar = min_time_transfer(AU, 1.524 * AU, 1.0 * MM_S2)
    return planar, min_time_transfer_3d(circular_orbit(AU), circular_orbit(1.524 * AU), 1.0 * MM_S2, guess=planar)


def test_the_3d_statement_of_earth_mars_reproduces_the_ideal_flight(earth_mars, sail3):
    """Flown through its normal history with a large bound and the coast actuator, the 3-D
    statement of Earth-Mars is the ideal transfer."""
    tr = earth_mars[1]
    sched = spatial_schedule(tr)
    assert all(isinstance(a, VectorArc) for a in sched.arcs) and [a.on for a in sched.arcs] == [True, False, True]
    _reproduces(tr, fly_transfer(tr, sail3, SteeringLaw(m_max=0.9),
                                 FlightOptions(coast="actuator", rtol=1e-11, num=101)))


def test_the_3d_statement_flies_as_the_planar_transfer(earth_mars, sail3):
    """At 5% with the axis held on the coast: the same switch error and the same state at the
    ideal flight time as the planar schedule's flight."""
    opts = FlightOptions(spin="held", rtol=1e-8, num=101)
    fl2, fl3 = (fly_transfer(t, sail3, SteeringLaw(m_max=0.05), opts) for t in earth_mars)
    assert fl3.switch_errors[0] == pytest.approx(fl2.switch_errors[0], abs=1e-3 * DEG)
    # its state at the ideal flight time (6.9e5 km off) agrees to 1e-6; the miss to the target orbit
    # is measured two ways (planar: radial projection; 3-D: closest point), so it is not compared
    assert fl3.final_position_error == pytest.approx(fl2.final_position_error, rel=1e-6)
    assert fl3.final_velocity_error == pytest.approx(fl2.final_velocity_error, rel=1e-6)


def test_guidance_refuses_a_3d_transfer(earth_mars, sail3):
    with pytest.raises(InputError, match="3-D"):
        guided_flight(earth_mars[1], sail3)


@pytest.fixture(scope="module")
def plane_change():
    """1 au, 5 deg plane change at a_c = 1 mm/s^2: thrust, coast, thrust, the normal up to 48 deg
    out of the ecliptic."""
    tr = min_time_transfer_3d(circular_orbit(AU), circular_orbit(AU, 5 * DEG), 1.0 * MM_S2)
    assert tr.success and tr.arc_modes == ("on", "off", "on")
    return tr


@pytest.mark.slow
def test_a_plane_change_is_flown_out_of_the_ecliptic(plane_change, sail3):
    tr = plane_change
    fl = fly_transfer(tr, sail3, SteeringLaw(m_max=0.9), FlightOptions(coast="actuator"))
    _reproduces(tr, fl)
    assert np.max(np.abs(fl.history.spin_axis[:, 2])) > 0.5       # the axis leaves the ecliptic
    held = fly_transfer(tr, sail3, SteeringLaw(m_max=0.05), FlightOptions(spin="held"))
    assert held.status == FlightStatus.OK and held.switch_errors[0] > 10 * DEG
    assert held.miss_position > 1e3 * fl.miss_position
