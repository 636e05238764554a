"""A rendezvous target ahead of the free-phase arrival point: the departure slips (issue 17)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from esail.constants import DAY, MM_S2
from esail.scales import HELIO
from esail.transfer.spatial.boundary import KeplerTrajectory, orbit_state_nd
from esail.transfer.spatial.orbits import Orbit, kepler_true_anomaly
from esail.transfer.spatial.rendezvous import mean_anomaly, target_lead
from esail.transfer.spatial.slip import Shifted


def test_shifted_trajectory_is_the_same_body_later() -> None:
    body = KeplerTrajectory(Orbit(1.5 * 1.495978707e11, 0.09), 0.4)
    later = Shifted(body, 0.7)
    assert np.allclose(later.state(1.1), body.state(1.8), rtol=0, atol=1e-14)
    assert np.allclose(later.rate(0.0), body.rate(0.7), rtol=0, atol=1e-14)


@pytest.mark.parametrize("e", [0.0, 0.093, 0.5])
def test_mean_anomaly_inverts_kepler(e: float) -> None:
    for m in (-2.5, -0.3, 0.0, 1.0, 3.0):
        assert math.isclose(mean_anomaly(e, kepler_true_anomaly(m, e)), m, abs_tol=1e-12)


@pytest.mark.parametrize("lead_deg", [-30.0, 12.0, 150.0])
def test_target_lead_on_a_circle_is_the_phase_difference(lead_deg: float) -> None:
    """On a circle the lead in time, turned into mean anomaly, is the angle by which the body
    is ahead of the arrival point (positive ahead)."""
    orbit = Orbit(1.524 * 1.495978707e11)
    t_star, nu_star = 9.0, 1.2
    n = orbit.mean_motion * HELIO.time
    body = KeplerTrajectory(orbit, nu_star + math.radians(lead_deg) - n * t_star)
    z = np.array([0, 0, 0, 0, 0, 0, math.log(t_star), nu_star], float)
    assert math.isclose(target_lead(orbit, z, body), math.radians(lead_deg), abs_tol=1e-9)
    assert np.allclose(body.state(t_star), orbit_state_nd(orbit, nu_star + math.radians(lead_deg)), atol=1e-12)


@pytest.mark.slow  # two cold starts of a few seconds each, more on a loaded machine
@pytest.mark.parametrize("date, long_way_days", [("2031-01-01", 1254.69), ("2001-02-04", 1244.60)])
def test_target_ahead_slips_instead_of_going_the_long_way(tmp_path, date: str, long_way_days: float) -> None:
    """Mars ahead of the free-phase arrival point (these dates): the answer waits with Earth and
    then flies a verified extremal, far shorter than the other way round (the flight times the
    cold start gave before, with a revolution less its lead); the arrival read back from the OEM
    equals Mars's ephemeris to 1 km and 1 mm/s, and the history starts with Earth."""
    from esail.bodies import BodyTrajectory
    from esail.ccsds import read_oem, write_oem
    from esail.transfer.spatial.missions import body_transfer

    res = body_transfer("earth", "mars", date, 1.0 * MM_S2)
    assert res.success, res.message
    wait = res.transfer.wait
    assert 30.0 * DAY < wait < 400.0 * DAY
    assert res.tof_days < 0.6 * long_way_days
    assert res.transfer.arc_modes[0] == "off" and res.transfer.switch_times[0] <= wait
    h = res.transfer.history
    path = write_oem(tmp_path / "t.oem", res.departure_epoch + h.t, np.hstack([h.position, h.velocity]))
    back = read_oem(path)
    mars = BodyTrajectory("mars", 0.0).state_si(back.epochs[-1] / HELIO.time)
    assert np.linalg.norm(back.states[-1, :3] - mars[:3]) < 1e3
    assert np.linalg.norm(back.states[-1, 3:] - mars[3:]) < 1e-3
    earth = BodyTrajectory("earth", res.departure_epoch)
    for t, x in zip(h.t[h.t <= wait], h.position[h.t <= wait]):       # the wait: with Earth
        assert np.linalg.norm(x - earth.state_si(t / HELIO.time)[:3]) < 1.0
    # a week later the neighbour's slipped extremal is this date's: the same arrival
    week = body_transfer("earth", "mars", res.departure_epoch + 7.0 * DAY, 1.0 * MM_S2, guess=res)
    assert week.success and math.isclose(week.arrival_epoch, res.arrival_epoch, abs_tol=1.0)
    assert math.isclose(week.transfer.wait, wait - 7.0 * DAY, abs_tol=1.0)


@pytest.mark.slow  # one cold start, a few seconds
def test_flyby_of_a_target_ahead_slips_too() -> None:
    """A flyby of Mars on 2031-01-01 (ahead of the free-phase point): the departure slips and the
    position meets Mars's (the long way round took 1041.4 days there before the slip)."""
    from esail.transfer.spatial.missions import body_transfer

    res = body_transfer("earth", "mars", "2031-01-01", 1.0 * MM_S2, flyby=True)
    assert res.success, res.message
    assert res.transfer.wait > 30.0 * DAY and res.tof_days < 700.0
    assert res.miss()[0] < 1e3
