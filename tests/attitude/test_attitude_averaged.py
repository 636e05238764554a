"""Spin-averaged attitude dynamics and steering by voltage modulation (issue 19, parts 1-2)."""

import math

import numpy as np
import pytest

from esail.attitude import from_case, tether_loads
from esail.attitude.averaged import (averaged_sail, bending_torque, compare_averaging, pointing_angle,
                                     with_tether_inertia)
from esail.attitude.control import law_ratio
from esail.attitude.loads import tether_azimuths
from esail.attitude.steering import SteeringLaw, commanded_modulation, simulate_steering
from esail.constants import DEG, HOUR
from esail.errors import InputError


def test_averaged_modulation_torque_is_the_tether_by_tether_mean():
    """T_b + T_m of the averaged model against the tether-by-tether torque (ATT Eqs. 43-51) with a
    high half-sail centred on an arbitrary direction, averaged over a partition cycle of the spin."""
    sail = from_case("att-sail-5", N=20)
    avg = averaged_sail(with_tether_inertia(sail), m_max=0.01)
    a, d0, beta0, m = 25 * DEG, 40 * DEG, 100 * DEG, 0.05
    zeta, cycle = tether_azimuths(sail.N), 2 * math.pi / sail.N
    brk = (beta0 - math.pi / 2) % cycle          # the one tether switch in the cycle (N/4 whole)
    x, w = np.polynomial.legendre.leggauss(8)
    mean = np.zeros(3)
    for lo, hi in ((0.0, brk), (brk, cycle)):    # Gauss-Legendre on each leg (tether set fixed)
        for xi, wi in zip(x, w):
            ph = lo + 0.5 * (xi + 1) * (hi - lo)   # the body has turned by ph
            sk = np.where(np.cos(zeta - (beta0 - ph)) > 0, 1 + m, 1 - m) * sail.sigma
            t = tether_loads(sail, a, d0 - ph, sigma_k=sk).torque
            c, s = math.cos(ph), math.sin(ph)
            mean += 0.5 * wi * (hi - lo) / cycle * np.array([c * t[0] - s * t[1], s * t[0] + c * t[1], t[2]])
    r = np.array([math.sin(a) * math.cos(d0), math.sin(a) * math.sin(d0), math.cos(a)])
    k, e = np.array([0.0, 0.0, 1.0]), np.array([math.cos(beta0), math.sin(beta0), 0.0])
    t_m = m * (avg.G1 * r[2] * np.cross(e, k) + avg.X1 * (np.cross(e, r) @ k) * k)
    t_b = np.array(bending_torque(avg, tuple(k), tuple(r), 1.0, avg.omega0))
    assert np.linalg.norm(mean - t_b - t_m) < 1e-9 * np.linalg.norm(t_m)


@pytest.mark.parametrize("alpha_deg", [5.0, 20.0, 40.0])
def test_generalised_eq40_with_no_command_is_the_averaged_removal_law(alpha_deg):
    sail = with_tether_inertia(from_case("att-sail-3"))
    avg = averaged_sail(sail)
    a = alpha_deg * DEG
    k = np.array([math.sin(a), 0.0, math.cos(a)])
    e, m = commanded_modulation(avg, k, np.array([0.0, 0.0, 1.0]), np.zeros(3))
    assert m == pytest.approx(law_ratio(sail, a, "averaged"), rel=1e-12)
    # the high half-sail is centred on the Sun line's projection on the sail plane (ATT Sec. 4, Fig. 8)
    proj = np.array([0.0, 0.0, 1.0]) - math.cos(a) * k
    assert e @ proj / np.linalg.norm(proj) == pytest.approx(1.0, rel=1e-12)


def test_averaged_axis_within_a_tenth_of_a_degree_of_the_full_model_sail5():
    check = compare_averaging(with_tether_inertia(from_case("att-sail-5")), 2 * HOUR, num=1201)
    assert check.success
    assert check.turn > 1.0 * DEG            # the axis did move
    assert check.max_error < 0.1 * DEG


def test_spin_too_slow_for_the_averaging_is_refused():
    with pytest.raises(InputError, match="too slow for the spin averaging"):
        averaged_sail(from_case("att-sail-1"))     # ATT's I_t = 1000 kg m^2: h = 0.29


@pytest.mark.parametrize("m_max", [0.0, 1.0, -0.1, 1.5])
def test_modulation_bound_outside_zero_one(m_max):
    with pytest.raises(InputError, match="m_max"):
        SteeringLaw(m_max=m_max)


def test_closed_loop_on_the_full_dynamics_follows_the_averaged_one():
    """From 2 deg off the command, 5% modulation: the full rigid body with every tether switching
    (controller updated at each crossing) converges as the averaged model says."""
    sail = with_tether_inertia(from_case("att-sail-5"))
    law = SteeringLaw(m_max=0.05, time_constant=1800.0)
    n_c = np.array([math.sin(20 * DEG), 0.0, math.cos(20 * DEG)])
    k0 = np.array([math.sin(22 * DEG), 0.0, math.cos(22 * DEG)])
    runs = [simulate_steering(sail, 1.5 * HOUR, n_c, k0, law, model=m, num=91) for m in ("averaged", "full")]
    assert all(r.success for r in runs)
    avg, full = runs
    assert np.all(avg.modulation <= 0.05 + 1e-15) and avg.modulation[0] == pytest.approx(0.05)
    assert full.pointing_error[-1] < 0.1 * full.pointing_error[0]
    assert np.max(pointing_angle(avg.k, full.k)) < 0.1 * DEG


def test_pointing_angle_treats_the_normal_as_a_line():
    a = np.array([[0.0, 0.0, 1.0]])
    assert pointing_angle(a, -a)[0] == 0.0
    assert pointing_angle(a, np.array([[1.0, 0.0, 1.0]]) / math.sqrt(2))[0] == pytest.approx(math.pi / 4)
