"""Thrust and torque of a spinning sail: compact model (ATT Eqs. 4-10) against the tether-by-tether sum
(appendix, Eqs. 43-51), the closed-form integrals (Eqs. 37-39) and Table 2; bad input."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from esail.attitude import (
    SpinningSail, TetherShape, compact_loads, from_case, half_sail_sigma, tether_azimuths, tether_loads,
)
from esail.attitude import frames as fr
from esail.attitude import kernels as k
from esail.constants import DEG, KV, RPH
from esail.errors import InputError

SAILS = [f"att-sail-{i}" for i in range(1, 6)]


@pytest.mark.parametrize("name", SAILS)
def test_bassetto2019_eqs37_39_closed_form_integrals(name):
    s = from_case(name)
    sh = TetherShape.log_arc(s.L, s.b_l, tip="L")       # the paper integrates to x_t = L
    x, w, f, fp, L, b = sh.x, sh.w, sh.f, sh.fp, s.L, s.b_l
    assert np.sum(w * (x + f * fp)) == pytest.approx(0.5 * L**2 * ((b * math.log(2)) ** 2 + 1), rel=1e-14)  # Eq. 37
    assert np.sum(w * (f + x * fp)) == pytest.approx(L**2 * b * math.log(2), rel=1e-14)                    # Eq. 38
    assert np.sum(w * x * f) == pytest.approx(b * L**3 / 4, rel=1e-14)                                     # Eq. 39


@pytest.mark.parametrize("N", [4, 6, 10, 100, 168, 500])
def test_bassetto2019_table2_sums(N):
    z = tether_azimuths(N)
    h1, h2 = z[: N // 2], z[N // 2:]
    cot = 1.0 / math.tan(math.pi / N)
    for half, sign in ((h1, 1), (h2, -1)):
        assert np.sum(np.sin(half)) == pytest.approx(sign * cot, abs=1e-11)
        assert np.sum(np.cos(half)) == pytest.approx(sign * 1.0, abs=1e-11)
        assert np.sum(np.sin(2 * half)) == pytest.approx(0.0, abs=1e-11)
        assert np.sum(np.sin(half) ** 2) == pytest.approx(N / 4, abs=1e-11)
        assert np.sum(np.cos(half) ** 2) == pytest.approx(N / 4, abs=1e-11)


@settings(max_examples=40, deadline=None)
@given(name=st.sampled_from(SAILS), alpha=st.floats(0.0, math.pi), delta=st.floats(0.0, 2 * math.pi))
def test_tether_by_tether_sum_equals_compact_eqs4_6_with_the_shapes_P_and_M(name, alpha, delta):
    s = from_case(name)
    loads = tether_loads(s, alpha, delta)
    f_c, t_c = compact_loads(s, alpha, delta, coefficients="shape")
    scale_f, scale_t = s.thrust_sun_facing, 0.5 * s.M_eq8 * s.N * s.L**2 * s.sigma * s.u
    np.testing.assert_allclose(loads.force, f_c, rtol=0, atol=1e-12 * scale_f)
    np.testing.assert_allclose(loads.torque, t_c, rtol=0, atol=1e-12 * scale_t)


@pytest.mark.parametrize("name", SAILS)
def test_bassetto2019_eq8_is_the_small_slope_limit_of_the_log_shape(name):
    s = from_case(name)
    ints = s.shape().integrals()
    b2 = s.b_l**2
    # Eq. (8): P = 1, M = b_l ln 2; both differ from the shape's own values by O(b_l^2)
    assert abs(ints.P - 1.0) < b2
    assert abs(ints.M / s.M_eq8 - 1.0) < b2
    assert ints.P < 1.0                          # a curved tether pushes less than a flat one
    f8, t8 = compact_loads(s, 10 * DEG, 1.0)
    f, t = compact_loads(s, 10 * DEG, 1.0, coefficients="shape")
    assert np.linalg.norm(t - t8) / np.linalg.norm(t8) < b2


def test_bassetto2019_eq10_equals_eq6_with_eq8():
    s = from_case("att-sail-3")
    _, t = compact_loads(s, 7 * DEG, 2.0)
    r = fr.rhat_body(7 * DEG, 2.0)
    np.testing.assert_allclose(t, s.torque_coefficient * np.cross([0, 0, 1.0], r), rtol=1e-14)
    assert s.h == pytest.approx(math.log(2) * s.N * s.L * (s.sigma * s.u) ** 2 / (s.rho * s.omega**4 * s.I_t), rel=1e-14)


def test_appendix_eqs45_47_as_printed_equal_the_cross_product_of_eq43():
    s = from_case("att-sail-4")
    sh = s.shape()
    rng = np.random.default_rng(7)
    sk = s.sigma * (1 + 0.2 * rng.standard_normal(s.N))
    for alpha, delta in ((0.1, 0.3), (0.6, 4.0), (1.4, 2.2)):
        direct = tether_loads(s, alpha, delta, sigma_k=sk, shape=sh).torque_k
        printed = k.tether_loads_appendix(sh.x, sh.w, sh.f, sh.fp, tether_azimuths(s.N), sk, alpha, delta, s.u,
                                          s.rho * s.omega**2)
        np.testing.assert_allclose(printed, direct, rtol=0, atol=1e-12 * np.abs(direct).max())


def test_separable_form_equals_direct_quadrature_for_any_voltages():
    s = from_case("att-sail-5")
    rng = np.random.default_rng(3)
    for _ in range(5):
        sk = s.sigma * rng.uniform(0.5, 1.5, s.N)
        a, d = rng.uniform(0, math.pi), rng.uniform(0, 2 * math.pi)
        d1 = tether_loads(s, a, d, sigma_k=sk)
        d2 = tether_loads(s, a, d, sigma_k=sk, method="separable")
        np.testing.assert_allclose(d2.force_k, d1.force_k, rtol=0, atol=1e-13 * np.abs(d1.force_k).max())
        np.testing.assert_allclose(d2.torque_k, d1.torque_k, rtol=0, atol=1e-13 * np.abs(d1.torque_k).max())


def test_vectorised_sum_equals_a_python_loop_over_tethers_with_per_tether_shapes():
    s = SpinningSail(N=8, L=5e3, omega=15 * RPH)
    shapes = [TetherShape.log_arc(s.L, s.b_l * (1 + 0.1 * i), n=24) for i in range(8)]
    sk = s.sigma * np.linspace(0.9, 1.1, 8)
    full = tether_loads(s, 0.3, 1.1, sigma_k=sk, shape=shapes)
    zeta = tether_azimuths(8)
    for i, sh in enumerate(shapes):
        f, t = k.tether_loads_direct(sh.x, sh.w, sh.f, sh.fp, zeta[i:i + 1], sk[i:i + 1], fr.rhat_body(0.3, 1.1), s.u,
                                     s.rho * s.omega**2)
        np.testing.assert_allclose(full.force_k[i], f[0], rtol=1e-14)
        np.testing.assert_allclose(full.torque_k[i], t[0], rtol=1e-13, atol=1e-25)


@pytest.mark.parametrize("name", SAILS)
def test_a_sun_facing_sail_feels_no_torque(name):
    s = from_case(name)
    for delta in (0.0, 1.0, 4.0):
        loads = tether_loads(s, 0.0, delta)
        # scale: one tether's moment of the wind load, sigma u L^2 / 2, summed over N (rounding only)
        assert np.linalg.norm(loads.torque) < 1e-14 * s.N * s.sigma * s.u * s.L**2
        assert loads.force[2] == pytest.approx(s.shape().P * s.thrust_sun_facing, rel=1e-14)
        assert np.linalg.norm(compact_loads(s, 0.0, delta)[1]) == 0.0


@pytest.mark.parametrize("name", SAILS)
def test_bassetto2019_eq35_log_tether_is_in_moment_balance_when_sun_facing(name):
    # Sun-facing, each tether's wind moment about its root (Eq. 37: sigma u L^2/2) is balanced by the
    # centrifugal one (Eq. 39: rho omega^2 b_l L^3/4) exactly when b_l takes the value of Eq. (35);
    # with the exact shape integrals the balance holds to O(b_l^2)
    s = from_case(name)
    loads = tether_loads(s, 0.0, 0.0)
    wind = s.sigma * s.u * s.L**2 / 2
    assert np.abs(loads.torque_k).max() < 2 * s.b_l**2 * wind
    assert np.abs(tether_loads(s, 0.0, 0.0, centrifugal=False).torque_k).max() == pytest.approx(wind, rel=2 * s.b_l**2)


def test_flat_tethers_give_P_one_and_no_torque():
    s = from_case("att-sail-2")
    flat = TetherShape.flat(s.L)
    assert flat.P == 1.0 and flat.M == 0.0
    loads = tether_loads(s, 0.4, 2.0, shape=flat)
    # rounding of N per-tether moments of size sigma u L^2 / 2 (each ~1 N m here)
    assert np.linalg.norm(loads.torque) < 1e-14 * s.N * s.sigma * s.u * s.L**2
    f, _ = compact_loads(s, 0.4, 2.0, coefficients="shape", shape=flat)
    np.testing.assert_allclose(loads.force, f, rtol=1e-13)


def test_centrifugal_moment_of_eqs45_46_cancels_over_the_sail():
    s = from_case("att-sail-5")
    with_cf = tether_loads(s, 0.2, 1.0)
    without = tether_loads(s, 0.2, 1.0, centrifugal=False)
    assert np.abs(with_cf.torque_k - without.torque_k).max() > 1e-3     # each tether: large
    np.testing.assert_allclose(with_cf.torque, without.torque, rtol=0, atol=1e-12)


def test_user_shape_function_matches_the_log_arc():
    s = from_case("att-sail-5")
    ref = s.shape()
    user = TetherShape.from_function(s.L, lambda x: s.b_l * s.L * np.log1p(x / s.L), n=32)
    assert user.x_t == pytest.approx(ref.x_t, rel=1e-12)
    assert user.M == pytest.approx(ref.M, rel=1e-10)
    assert user.P == pytest.approx(ref.P, rel=1e-12)
    assert user.arc_length == pytest.approx(s.L, rel=1e-13)


def test_half_sail_sigma_puts_sigma2_on_the_side_of_the_transverse_thrust():
    s = SpinningSail(N=8, L=1e3, omega=40 * RPH)
    sk = half_sail_sigma(s, 0.5 * math.pi + 0.1, 1.0, 2.0)    # r_hat's projection near +y
    zeta = tether_azimuths(8)
    assert np.all(sk[np.sin(zeta) > 0.2] == 2.0) and np.all(sk[np.sin(zeta) < -0.2] == 1.0)
    assert np.sum(sk == 2.0) == 4


@pytest.mark.parametrize("kwargs,expected", [
    ({"N": 5}, "even number of tethers N >= 4"),
    ({"N": 2}, "even number of tethers N >= 4"),
    ({"N": 100.5}, "whole number"),
    ({"L": 0.0}, "L = 0.0 m: outside the valid range (0, 1e+06]"),
    ({"L": -3.0}, "L = -3.0 m"),
    ({"omega": 0.0}, "omega = 0.0 rad/s"),
    ({"rho": -1e-5}, "rho = -1e-05 kg/m"),
    ({"I_t": 0.0}, "I_t = 0.0 kg m^2"),
    ({"V": 0.9 * KV}, "below the solar-wind potential"),
    ({"V": 1.0 * KV}, "below the solar-wind potential"),
    ({"lam": 1.0}, "lam = 1.0: outside the valid range [-1, 1)"),
    ({"L": math.nan}, "must be finite"),
])
def test_bad_sail_input_names_parameter_value_and_range(kwargs, expected):
    base = {"N": 100, "L": 1e4, "omega": 8.69 * RPH}
    with pytest.raises(InputError, match=None) as err:
        SpinningSail(**{**base, **kwargs})
    assert expected in str(err.value)


@pytest.mark.parametrize("f,expected", [
    (lambda x: np.where(x > 500.0, np.nan, 0.01 * x), "not finite at x = "),
    (lambda x: 1.0 / (x - x), "not finite at x = 0 m"),
    (lambda x: np.zeros(3), "must be vectorised"),
])
def test_a_shape_that_is_not_finite_is_refused(f, expected):
    with pytest.raises(InputError) as err:
        TetherShape.from_function(1e3, f)
    assert expected in str(err.value)


def test_bad_load_requests():
    s = from_case("att-sail-5")
    with pytest.raises(InputError, match="sigma_k has shape"):
        tether_loads(s, 0.1, 0.0, sigma_k=np.ones(3))
    with pytest.raises(InputError, match="alpha_n = 4.0"):
        tether_loads(s, 4.0, 0.0)
    with pytest.raises(InputError, match="delta_n = nan"):
        tether_loads(s, 0.1, math.nan)
    with pytest.raises(InputError, match="method"):
        tether_loads(s, 0.1, 0.0, method="loop")


def test_compiled_and_numpy_quadratures_agree():
    s = from_case("att-sail-1")
    sk = s.sigma * np.linspace(0.95, 1.05, s.N)
    a = tether_loads(s, 0.3, 2.5, sigma_k=sk)
    b = tether_loads(s, 0.3, 2.5, sigma_k=sk, method="direct-numpy")
    np.testing.assert_allclose(a.force_k, b.force_k, rtol=0, atol=1e-14 * np.abs(b.force_k).max())
    np.testing.assert_allclose(a.torque_k, b.torque_k, rtol=0, atol=1e-14 * s.sigma * s.u * s.L**2)
