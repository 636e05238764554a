"""The thrust-model numbers of the papers and of docs/papers-notes.md, computed from the polynomial
(not typed in).

Tolerances are set by the digits printed there.
"""

import math

import numpy as np
import pytest

from esail.constants import AU, DEG, MM_S2
from esail.thrust import (
    CircleModel,
    RefinedModel,
    critical_primer_angle_numeric,
    get_model,
    optimal_pitch_numeric,
)

refined = get_model("refined", a_c=1.0 * MM_S2)
circle = get_model("circle", a_c=1.0 * MM_S2)


def test_quarta2016_gamma_at_90deg():
    assert refined.gamma(90 * DEG) == pytest.approx(0.4956, abs=5e-5)


def test_quarta2016_eqs29_30_circle_coefficients():
    # docs/papers-notes.md: d = 0.7478, R = 0.2522 (MT prints 0.7477 / 0.2523, rounded the other way)
    assert circle.d == pytest.approx(0.7478, abs=5e-5)
    assert circle.R == pytest.approx(0.2522, abs=5e-5)
    assert circle.d + circle.R == pytest.approx(1.0, abs=1e-15)


def test_quarta2016_eq41_thrust_off_angle():
    assert circle.thrust_off_angle / DEG == pytest.approx(109.7, abs=0.05)


def test_quarta2016_eq42_alpha_max_equals_circle_maximum():
    assert circle.alpha_max_optimal == pytest.approx(circle.cone_angle_max, abs=1e-12)
    assert circle.alpha_max_optimal / DEG == pytest.approx(19.7, abs=0.05)


def test_yamaguchi_cone_maximum():
    # 19.76 deg at alpha_n = 54.84 deg, gamma = 0.704 there (the polynomial of MT Table 1)
    assert refined.cone_angle_max / DEG == pytest.approx(19.76, abs=0.005)
    assert refined.pitch_at_cone_max / DEG == pytest.approx(54.84, abs=0.005)
    assert refined.gamma(refined.pitch_at_cone_max) == pytest.approx(0.704, abs=5e-4)


def test_yamaguchi_values_at_45deg():
    assert refined.cone_angle(45 * DEG) / DEG == pytest.approx(18.66, abs=0.005)
    assert refined.gamma(45 * DEG) == pytest.approx(0.7890, abs=5e-5)


def test_polynomial_edge_near_90deg():
    # docs/papers-notes.md: alpha(90 deg) = -0.13 deg, zero crossing at 89.88 deg; esail clips to 0 there.
    assert RefinedModel.cone_angle_raw(90 * DEG) / DEG == pytest.approx(-0.13, abs=0.005)
    assert RefinedModel.cone_zero_crossing() / DEG == pytest.approx(89.88, abs=0.005)
    x = np.linspace(89.88, 90.0, 7) * DEG
    assert np.all(refined.cone_angle(x) == 0.0) or np.all(refined.cone_angle(x[1:]) == 0.0)
    assert refined.cone_angle(89.0 * DEG) > 0.0


def test_quarta2016_eq35_circle_matches_polynomial_closely():
    # Fig. 11: the two forms nearly coincide (largest differences measured: 0.11 deg and 0.0008)
    x = np.linspace(0, 90 * DEG, 181)
    assert np.max(np.abs(refined.cone_angle(x) - circle.cone_angle(x))) / DEG < 0.2
    assert np.max(np.abs(refined.gamma(x) - circle.gamma(x))) < 0.01


def test_quarta2016_eq37_optimal_pitch_is_half_delta():
    # Eq. (25) solved numerically on the circle form must return alpha_n* = delta/2 exactly.
    delta = np.linspace(-105, 105, 15) * DEG
    x, h = optimal_pitch_numeric(circle, delta)
    np.testing.assert_allclose(x, 0.5 * delta, atol=1e-7)
    np.testing.assert_allclose(h, circle.d * np.cos(delta) + circle.R, atol=1e-12)  # Eq. (40)


def test_quarta2016_fig6_polynomial_optimum_close_to_half_delta():
    delta = np.linspace(-100, 100, 21) * DEG
    x, _ = optimal_pitch_numeric(refined, delta)
    assert np.max(np.abs(x - 0.5 * delta)) / DEG < 0.5


def test_quarta2016_eq26_critical_primer_angle():
    # delta_tilde ~ 110 deg; geometrically 90 deg + the largest cone angle
    dt = critical_primer_angle_numeric(refined)
    assert dt / DEG == pytest.approx(110, abs=0.5)
    assert dt == pytest.approx(0.5 * math.pi + refined.cone_angle_max, abs=1e-8)
    assert critical_primer_angle_numeric(circle) == pytest.approx(circle.thrust_off_angle, abs=1e-8)


def test_quarta2016_eqs43_44_optimal_components():
    c = circle.optimal_control(np.array([0.0, 90 * DEG, -90 * DEG, 109 * DEG, 111 * DEG, -111 * DEG]))
    np.testing.assert_allclose(c["a_r"][:3], [1.0, circle.d, circle.d], atol=1e-15)
    np.testing.assert_allclose(c["a_theta"][:3], [0.0, circle.R, -circle.R], atol=1e-15)
    np.testing.assert_array_equal(c["tau"], [1, 1, 1, 1, 0, 0])  # Eq. 41 with |delta|
    np.testing.assert_allclose(c["gamma"] * np.cos(c["alpha"]), circle.d + circle.R * np.cos(c["nu"]))


def test_niccolai2018_two_branches():
    lo, hi = refined.pitch_angles(10 * DEG)
    assert lo < refined.pitch_at_cone_max < hi
    assert refined.gamma(lo) > refined.gamma(hi)


def test_classical_model_saturates_at_alpha_max():
    m = get_model("classical", a_c=1e-3, alpha_max=30 * DEG)
    assert m.cone_angle(40 * DEG) == pytest.approx(20 * DEG)
    assert m.cone_angle(80 * DEG) == pytest.approx(30 * DEG)
    assert m.gamma(80 * DEG) == 1.0
    assert m.pitch_angles(10 * DEG) == pytest.approx((20 * DEG, 20 * DEG))


def test_geometric_model_is_shape_model_with_flat_sail():
    g = get_model("geometric", a_c=1e-3)
    s = get_model("shape", a_c=1e-3, P=1.0)
    n = np.array([[0.6, 0.8, 0.0], [0.1, 0.2, 0.97]])
    np.testing.assert_allclose(g.acceleration([AU, 0, 0], n), s.acceleration([AU, 0, 0], n), rtol=1e-15)
    assert g.gamma(90 * DEG) == pytest.approx(0.5)


def test_radial_model_exponent_is_seven_sixths():
    m = get_model("radial", a_c=1e-3)
    assert m.exponent == pytest.approx(7 / 6)
    a = m.acceleration([2 * AU, 0, 0], [0.0, 1.0, 0.0])
    np.testing.assert_allclose(a, [1e-3 * 2 ** (-7 / 6), 0, 0], rtol=1e-14)


def test_circle_model_with_printed_coefficients():
    m = CircleModel(a_c=1e-3, gamma_90=1 - 2 * 0.2523)
    assert (m.d, m.R) == pytest.approx((0.7477, 0.2523), abs=1e-12)
