"""Torque removal (ATT Sec. 4): Eq. (40) against the numerical root of the tether-by-tether balance,
the published sail-5 numbers and Table 1, Eq. (42), the partition-cycle average and the closed loop."""

import math

import numpy as np
import pytest

from esail.attitude import (
    SpinningSail, from_case, half_sail_sigma, partition_average, simulate_torque_removal, toivanen_janhunen,
    torque_balance_root, torque_removal, tether_loads, zero_drift_clock_angle,
)
from esail.attitude import frames as fr
from esail.attitude import kernels as k
from esail.attitude.closed_loop import modulated_loads
from esail.attitude.control import law_ratio, symmetric_clock_angle
from esail.constants import DEG, HOUR, KM, RPH
from esail.errors import InputError

SAILS = [f"att-sail-{i}" for i in range(1, 6)]


def test_bassetto2019_sail5_sigma_ratios_at_10_deg():
    s = from_case("att-sail-5")
    r = torque_removal(s, 10 * DEG)
    assert r.success and not r.warning
    assert round(r.sigma1_ratio, 4) == 0.9938          # ATT Sec. 4, as printed
    assert round(r.sigma2_ratio, 4) == 1.0062
    assert r.sigma1_ratio + r.sigma2_ratio == pytest.approx(2.0, abs=1e-15)   # sigma2 = 2 sigma - sigma1
    root = torque_balance_root(s, 10 * DEG)
    assert round(root.sigma1_ratio, 4) == 0.9938
    # voltages: sigma is proportional to V - V_w (Eq. 5)
    assert (r.V1 - s.V_w) / (s.V - s.V_w) == pytest.approx(r.sigma1_ratio, rel=1e-14)


def test_bassetto2019_table1_spin_rates_follow_from_omega_L():
    s1 = from_case("att-sail-1")
    wl = s1.omega * s1.L
    printed = {"att-sail-2": 21.73, "att-sail-3": 14.49, "att-sail-4": 10.86, "att-sail-5": 8.69}
    for name, w in printed.items():
        s = from_case(name)
        assert abs(wl / s.L / RPH - w) <= 0.005 * (1 + 1e-9), name       # the printed digits
    assert [from_case(n).N * from_case(n).L / KM for n in SAILS] == [1000, 1000, 1008, 1008, 1000]


@pytest.mark.parametrize("name", SAILS)
@pytest.mark.parametrize("alpha_deg", [1.0, 5.0, 10.0])
def test_bassetto2019_eq40_against_the_numerical_root_of_the_tether_by_tether_balance(name, alpha_deg):
    s = from_case(name)
    a = alpha_deg * DEG
    root = torque_balance_root(s, a)
    assert root.success
    d40 = 1 - torque_removal(s, a).sigma1_ratio
    d_root = 1 - root.sigma1_ratio
    # Eq. (40) drops f'^2 and takes x_t = L: its modulation depth is off by O(b_l^2) (0.05% for sail 5)
    assert abs(d_root / d40 - 1) < s.b_l**2
    # the same balance with the exact shape integrals is the root, to the root's tolerance
    assert 1 - torque_removal(s, a, "exact").sigma1_ratio == pytest.approx(d_root, rel=1e-10)
    # at the root all three components vanish (Eqs. 24-26), to the rounding of N per-tether moments
    # of size sigma u L^2 / 2 (much larger than their sum, the uncontrolled torque, for short tethers)
    assert np.linalg.norm(root.residual_torque) < 1e-12 * root.uncontrolled_torque + 1e-14 * s.N * s.sigma * s.u * s.L**2


def test_eq40_modulation_is_proportional_to_minus_tan_alpha_eq41():
    s = from_case("att-sail-2")
    a = np.array([1.0, 3.0, 7.0, 10.0]) * DEG
    d = np.array([1 - torque_removal(s, x).sigma1_ratio for x in a])
    np.testing.assert_allclose(d / np.tan(a), d[0] / np.tan(a[0]), rtol=1e-13)
    assert np.all(d > 0)                               # sigma1 < sigma2: the high half carries F_t


def test_toivanen_janhunen_eq42_agrees_with_eq40_only_at_small_pitch():
    s = from_case("att-sail-5")
    a = np.array([0.01, 1.0, 5.0, 10.0]) * DEG
    ratio = (1 - toivanen_janhunen(s, a)) / law_ratio(s, a, "eq40")
    # rtol: 1 - sigma1/sigma of 1e-6 at 0.01 deg keeps only ~10 digits
    np.testing.assert_allclose(ratio, np.cos(a) * (1 + np.sin(a)), rtol=1e-9)
    assert ratio[0] == pytest.approx(1.0, abs=2e-4)
    assert ratio[-1] > 1.15


def test_large_pitch_carries_a_warning_and_an_impossible_one_is_a_result():
    s = from_case("att-sail-5")
    assert torque_removal(s, 10 * DEG).warning == ""
    w = torque_removal(s, 20 * DEG)
    assert w.success and "above the 10 deg" in w.warning
    bad = torque_removal(s, 89.5 * DEG)
    assert not bad.success and "sigma1/sigma" in bad.message and bad.sigma1_ratio < 0
    with pytest.raises(InputError, match="alpha_n = "):
        torque_removal(s, 95 * DEG)
    with pytest.raises(InputError, match="law = 'pid'"):
        torque_removal(s, 0.1, "pid")


@pytest.mark.parametrize("N", [4, 10, 100])
@pytest.mark.parametrize("law", ["eq40", "exact", "averaged"])
def test_partition_cycle_average_of_the_tether_by_tether_torque(N, law):
    s = SpinningSail(N=N, L=10e3, omega=8.69 * RPH)
    r1 = torque_removal(s, 10 * DEG, law).sigma1_ratio
    pa = partition_average(s, 10 * DEG, r1)
    # the closed form: a fraction 1 - (Delta/sigma)/(Delta/sigma of the averaged law) is left
    assert pa.residual_fraction == pytest.approx(pa.predicted_fraction, abs=1e-12)
    if law == "exact":
        assert pa.residual_fraction == pytest.approx(1 - N / math.pi * math.sin(math.pi / N), rel=1e-9)


def test_closed_form_of_the_modulated_loads_equals_the_quadrature():
    s = from_case("att-sail-3")
    ints = s.shape().integrals()
    dr = 0.0123
    rng = np.random.default_rng(11)
    for _ in range(6):
        a, d = rng.uniform(0.01, 0.5), rng.uniform(-math.pi, math.pi)
        K = d + k.partition_phase(d, s.N)
        sk = half_sail_sigma(s, d, (1 - dr) * s.sigma, (1 + dr) * s.sigma)
        q = tether_loads(s, a, d, sigma_k=sk)
        f, t = modulated_loads(s, ints, fr.rhat_body(a, d)[None, :], np.array([K]), dr)
        np.testing.assert_allclose(f[0], q.force, rtol=0, atol=1e-13 * np.linalg.norm(q.force))
        np.testing.assert_allclose(t[0], q.torque, rtol=0, atol=1e-12 * s.sigma * s.u * s.L**2)


def test_closed_loop_holds_the_pitch_and_the_thrust_of_sail_5():
    s = from_case("att-sail-5")
    span = 5 * 2 * math.pi / s.omega
    c = simulate_torque_removal(s, span, num=1001)
    assert c.success, c.message
    assert c.switches == pytest.approx(5 * s.N, rel=0.1)       # every tether twice a turn, pairs together
    assert c.pitch_range < 0.02 * DEG                          # free: 0.56 - 10 deg
    assert c.thrust_change < 1e-4                              # the thrust magnitude is unchanged
    assert c.spin_change < 5e-3
    # the drift follows the partition-cycle averaging (switching ripple + residual torque)
    assert c.drift_rate == pytest.approx(c.predicted_drift_rate, rel=0.05)
    assert c.pitch_offset == pytest.approx(c.predicted_pitch_offset, rel=0.15, abs=2e-6)


def test_closed_loop_zero_drift_start_removes_the_switching_drift():
    s = from_case("att-sail-5")
    span = 5 * 2 * math.pi / s.omega
    a = simulate_torque_removal(s, span, law="averaged", num=501)
    b = simulate_torque_removal(s, span, law="averaged", delta_n0=zero_drift_clock_angle(s.N), num=501)
    assert abs(a.drift_rate) / DEG * HOUR > 100
    assert abs(b.drift_rate) < abs(a.drift_rate) / 20
    assert b.start_phase == pytest.approx(-math.acos(s.N / math.pi * math.sin(math.pi / s.N)), abs=1e-9)


def test_closed_loop_scipy_backend_agrees():
    s = SpinningSail(N=10, L=10e3, omega=8.69 * RPH)
    span = 1.0 * 2 * math.pi / s.omega
    a = simulate_torque_removal(s, span, num=101)
    b = simulate_torque_removal(s, span, num=101, backend="scipy")
    assert a.switches == b.switches
    np.testing.assert_allclose(b.alpha_n, a.alpha_n, atol=1e-8)


def test_symmetric_clock_angle_eq33_has_zero_partition_phase():
    for N in (4, 100, 500):
        assert k.partition_phase(symmetric_clock_angle(N), N) == pytest.approx(0.0, abs=1e-12)


def test_bad_closed_loop_input():
    s = from_case("att-sail-5")
    with pytest.raises(InputError, match="alpha_n = 0"):
        simulate_torque_removal(s, 10.0, alpha_n=0.0)
    with pytest.raises(InputError, match="duration = -5.0 s"):
        simulate_torque_removal(s, -5.0)
    with pytest.raises(InputError, match="partition crossings"):
        simulate_torque_removal(s, 1e8)
