"""The planar flight's compiled kernels (esail.fly.kernels.compiled_flight) against the Python of
esail.fly.coupled: the same bits, for the right-hand side, the diagnostics and a whole flight."""

import dataclasses
import math

import numpy as np
import pytest

from esail.attitude import from_case
from esail.attitude.averaged import with_tether_inertia
from esail.attitude.steering import SteeringLaw
from esail.constants import AU, DAY, MM_S2
from esail.fly import FlightOptions, fly_transfer
from esail.fly import coupled
from esail.fly.kernels import compiled_flight
from esail.transfer import min_time_transfer

pytest.importorskip("numba")

MODES = [FlightOptions(coast="actuator", spin="held"), FlightOptions(), FlightOptions(coast="low-voltage")]


@pytest.fixture(scope="module")
def earth_mars():
    """MT's Earth-Mars transfer at a_c = 1 mm/s^2 (refined model): thrust, coast, thrust."""
    return min_time_transfer(AU, 1.524 * AU, 1.0 * MM_S2)


def _flight(transfer, opts, m_max=0.05):
    sched, avg, law = coupled._check(transfer, with_tether_inertia(from_case("att-sail-3")),
                                     SteeringLaw(m_max=m_max, time_constant=DAY))
    return coupled._Flight(sched, avg, law, opts)


def _states(avg, rng, n):
    """States around the transfer, the spin axis off the command by up to a few tens of degrees."""
    th, r = rng.uniform(0.0, 2.0 * math.pi, n), AU * rng.uniform(0.9, 1.6, n)
    y = np.zeros((n, 9))
    y[:, 0], y[:, 1] = r * np.cos(th), r * np.sin(th)
    y[:, 3], y[:, 4] = -3e4 * np.sin(th), 3e4 * np.cos(th)
    y[:, 6:9] = avg.H0 * rng.normal(size=(n, 3))
    y[:, 6] += 3.0 * avg.H0 * np.cos(th)
    y[:, 7] += 3.0 * avg.H0 * np.sin(th)
    return y


@pytest.mark.parametrize("opts", MODES, ids=lambda o: o.coast)
def test_the_compiled_right_hand_side_is_the_same_bits(earth_mars, opts):
    fl = _flight(earth_mars, opts, m_max=0.02)          # a small bound: the modulation saturates too
    assert fl.kernels is not None
    rng = np.random.default_rng(7)
    for arc in fl.sched.arcs:
        f = fl.arc_rhs(arc)
        ts = rng.uniform(arc.t0, arc.t1 * 1.05, 300)      # beyond t1 too: the pitch held there
        for t, y in zip(ts, _states(fl.avg, rng, len(ts))):
            assert np.array_equal(f(t, y), np.array(fl.rhs(t, y)))


@pytest.mark.parametrize("opts", MODES, ids=lambda o: o.coast)
def test_the_compiled_diagnostics_are_the_same_bits(earth_mars, opts):
    fl = _flight(earth_mars, opts, m_max=0.02)
    rng = np.random.default_rng(8)
    t = np.sort(rng.uniform(0.0, 1.05 * fl.sched.tof, 400))
    y = _states(fl.avg, rng, len(t))
    python = np.array([coupled._diag(fl, ti, yi) for ti, yi in zip(t, y)])
    assert np.array_equal(coupled._diagnostics(fl, t, y), python)


def test_a_flight_is_the_same_bits_with_or_without_the_compiled_kernels(earth_mars, monkeypatch):
    sail = with_tether_inertia(from_case("att-sail-3"))
    opts = FlightOptions(num=200)
    compiled = fly_transfer(earth_mars, sail, options=opts)
    monkeypatch.setattr(coupled, "compiled_flight", lambda: None)
    python = fly_transfer(earth_mars, sail, options=opts)
    assert compiled.evaluations == python.evaluations
    for f in dataclasses.fields(compiled.history):
        assert np.array_equal(getattr(compiled.history, f.name), getattr(python.history, f.name)), f.name
    assert (compiled.tof, compiled.miss_position, compiled.max_pointing_error) == \
        (python.tof, python.miss_position, python.max_pointing_error)
