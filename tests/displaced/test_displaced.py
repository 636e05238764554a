"""Displaced non-Keplerian orbits (Niccolai, Quarta & Mengali 2018)."""

import math

import numpy as np
import pytest

from esail.constants import AU, DEG, GM_SUN, MM_S2, YEAR
from esail.displaced import kernels as k
from esail.displaced import (
    critical_elevation,
    design_orbit,
    ecliptic_radius,
    heliostationary_distance,
    nonlinear_growth,
    original_model,
    stability_map,
    type2_orbit,
)
from esail.errors import InputError
from esail.thrust import get_model

refined = get_model("refined", a_c=1e-3)


def _residual(orbit, b):
    """|thrust + gravity + centrifugal| / gravity at the nominal point, the thrust from the model's vector form."""
    r_vec = np.array([orbit.rho, 0.0, orbit.height])
    r_hat = r_vec / orbit.r
    # in the meridian plane, the thrust tilts from r_hat towards +z by alpha: t_hat = d r_hat / d psi
    t_hat = np.array([-math.sin(orbit.psi), 0.0, math.cos(orbit.psi)])
    n_hat = math.cos(b.alpha_n) * r_hat + math.sin(b.alpha_n) * t_hat
    model = get_model("refined", a_c=b.a_c)
    a = model.acceleration(r_vec, n_hat)
    g = -GM_SUN / orbit.r**2 * r_hat
    centrifugal = orbit.omega**2 * np.array([orbit.rho, 0.0, 0.0])
    return np.linalg.norm(a + g + centrifugal) / (GM_SUN / orbit.r**2)


@pytest.mark.parametrize("r_au,psi_deg,T_years", [(1.0, 75.0, 1.0), (0.8, 80.0, 0.9), (1.3, 10.0, 2.5),
                                                  (1.0, 5.0, 1.2), (2.0, 89.0, 2.9), (0.5, 30.0, 1.0)])
def test_designed_orbit_is_an_equilibrium_of_the_nonlinear_equations(r_au, psi_deg, T_years):
    o = design_orbit(r_au * AU, psi_deg * DEG, period=T_years * YEAR)
    assert o.success, o.message
    assert len(o.branches) == 2
    for b in o.branches:
        assert _residual(o, b) < 1e-12


def test_niccolai2018_eq13_type2_cone_is_complementary():
    for psi in (72.0, 80.0, 88.0):
        o = type2_orbit(AU, psi * DEG)
        assert o.success
        assert o.alpha == pytest.approx((90.0 - psi) * DEG, abs=1e-12)


def test_niccolai2018_type2_needs_psi_above_90_minus_alpha_max():
    edge = 90 * DEG - refined.cone_angle_max
    assert math.degrees(edge) == pytest.approx(70.24, abs=0.005)
    assert type2_orbit(AU, edge + 1e-6).success
    bad = type2_orbit(AU, edge - 1e-3)
    assert not bad.success and bad.status == 2 and "exceeds" in bad.message


def test_niccolai2018_type2_near_1au_needs_about_6_mm_s2():
    psi = np.linspace(70.3, 89.0, 200) * DEG
    a1 = np.array([type2_orbit(AU, p).branch(1).a_c for p in psi])
    a2 = np.array([type2_orbit(AU, p).branch(2).a_c for p in psi])
    assert np.all(np.diff(a1) < 0) and np.all(np.diff(a2) > 0)  # DNKO Sec. 3: decreasing / increasing in psi
    assert np.all(a1 < a2)
    # towards psi = 90 deg the requirement tends to mu / r_E^2 (the polynomial's gamma exceeds 1 by
    # 1e-5 just above alpha_n = 0, so the minimum sits a hair below 5.9301 mm/s^2 near 89.95 deg)
    near = np.array([type2_orbit(AU, p * DEG).branch(1).a_c for p in np.linspace(89.0, 89.999, 50)])
    assert near.min() / MM_S2 == pytest.approx(5.93, abs=0.005)


def test_singular_points_of_eqs_9_and_11_are_regular():
    o = design_orbit(AU, 90 * DEG, omega=0.0)
    assert o.success and o.alpha == 0.0 and o.f == pytest.approx(1.0)
    assert o.branch(1).a_c == pytest.approx(GM_SUN / AU**2, rel=1e-14)
    alpha, f, _ = k.required_thrust(np.array([0.0, 90 * DEG, 45 * DEG]), np.array([0.0, 0.0, 0.0]))
    np.testing.assert_allclose(alpha, 0.0, atol=1e-15)
    np.testing.assert_allclose(f, 1.0)


def test_eq9_and_eq11_match_the_printed_forms_away_from_singularities():
    psi = np.linspace(1, 89, 30) * DEG
    w = np.linspace(0.05, 0.9, 30)
    t = np.tan(psi)
    alpha, f, radial = k.required_thrust(psi, w)
    np.testing.assert_allclose(np.tan(alpha), w * t / (1 + t**2 - w), rtol=1e-12)
    f_paper = (1 - w / (1 + t**2)) * np.sqrt(1 + t**2 / ((1 + t**2) / w - 1) ** 2)
    np.testing.assert_allclose(f, f_paper, rtol=1e-12)


def test_niccolai2018_eq14_ecliptic_orbit():
    r = ecliptic_radius(0.5 * MM_S2, 1.5 * YEAR)
    w = (2 * math.pi / (1.5 * YEAR)) ** 2 * r**3 / GM_SUN
    assert 0.5 * MM_S2 / (GM_SUN / AU**2) == pytest.approx((AU / r) * (1 - w), rel=1e-12)
    # Keplerian period: a_c -> 0 at the Keplerian radius (the two branches coalesce)
    r_kep = (GM_SUN * (YEAR / (2 * math.pi)) ** 2) ** (1 / 3)
    assert ecliptic_radius(1e-9, YEAR) == pytest.approx(r_kep, rel=1e-5)
    assert ecliptic_radius(0.5 * MM_S2, 1.5 * YEAR, branch=2) > r  # gamma_min: less thrust, less lift


def test_niccolai2018_eq15_heliostationary_point():
    assert heliostationary_distance(5.93 * MM_S2) / AU == pytest.approx(GM_SUN / AU**2 / (5.93 * MM_S2), rel=1e-14)
    # Fig. 6: with the same a_c the refined (1/r) model hovers closer where r > 1 au
    a = 3 * MM_S2
    assert heliostationary_distance(a) < heliostationary_distance(a, original_model())
    o = design_orbit(heliostationary_distance(a), 90 * DEG, omega=0.0, branch=1)
    assert o.branch(1).a_c == pytest.approx(a, rel=1e-12)


def test_niccolai2018_special_cases_of_the_general_coefficients():
    w = np.linspace(0.0, 0.95, 20)
    for variant in ("paper", "corrected"):
        a11, a12, a21, a22 = k.stability_coefficients(np.zeros_like(w), w, variant)
        np.testing.assert_allclose(a11, 1 - 2 * w, atol=1e-14)  # Eq. 22
        np.testing.assert_allclose(a12, 0.0, atol=1e-14)
        a11, a12, a21, a22 = k.stability_coefficients(np.asarray(90 * DEG), np.asarray(0.0), variant)
        assert a21 == pytest.approx(0.0, abs=1e-14) and a22 == pytest.approx(1.0)  # Eq. 18


def test_corrected_coefficients_are_the_jacobian_of_the_reduced_motion():
    """Finite differences of the in-meridian accelerations at constant h_z = rho^2 phi_dot."""
    for psi, w in ((0.3, 0.5), (0.9, 0.2), (0.2, 0.9)):
        alpha, f, _ = (float(v) for v in k.required_thrust(np.asarray(psi), np.asarray(w)))
        rho0, z0 = math.cos(psi), math.sin(psi)
        hz = rho0**2 * math.sqrt(w)

        def acc(rho, z):
            r = math.hypot(rho, z)
            th = math.atan2(z, rho) + alpha
            return (hz**2 / rho**3 - rho / r**3 + f / r * math.cos(th), -z / r**3 + f / r * math.sin(th))

        h = 1e-6
        jac = np.array([[(acc(rho0 + h, z0)[i] - acc(rho0 - h, z0)[i]) / (2 * h),
                         (acc(rho0, z0 + h)[i] - acc(rho0, z0 - h)[i]) / (2 * h)] for i in (0, 1)])
        a = np.array(k.stability_coefficients(np.asarray(psi), np.asarray(w), "corrected"), dtype=float).reshape(2, 2)
        np.testing.assert_allclose(a, jac, atol=1e-8)


def test_stability_map_vectorized_equals_pointwise():
    psi = np.linspace(0, 89, 23) * DEG
    w = np.linspace(0, 2, 19)
    m = stability_map(psi, w)
    for i in (0, 5, 18):
        for j in (0, 7, 22):
            for variant in ("paper", "corrected"):
                a = k.stability_coefficients(np.asarray(psi[j]), np.asarray(w[i]), variant)
                b, c = k.characteristic(*a)
                roots = np.roots([1, 0, float(b), 0, float(c)])
                assert m.growth[variant][i, j] == pytest.approx(np.max(np.abs(roots.real)), abs=1e-7)
                assert m.stable[variant][i, j] == bool(k.stable(b, c))
            o = design_orbit(AU, psi[j], omega=math.sqrt(w[i] * GM_SUN / AU**3))
            assert o.success == bool(m.feasible[i, j])
            if not o.success:
                assert o.status == m.status[i, j]


def test_niccolai2018_eq32_characteristic_roots():
    from esail.displaced import characteristic_roots, linear_growth

    for psi, w in ((0.2, 0.7), (0.5, 0.3), (0.0, 0.6), (1.2, 0.05)):
        s = characteristic_roots(psi, w)
        b, c = k.characteristic(*k.stability_coefficients(np.asarray(psi), np.asarray(w)))
        np.testing.assert_allclose(s**4 + b * s**2 + c, 0.0, atol=1e-12)
        assert np.max(s.real) == pytest.approx(linear_growth(psi, w), abs=1e-12)


def test_critical_elevations():
    psi_p, w_p = critical_elevation(variant="paper")
    psi_c, w_c = critical_elevation(variant="corrected")
    assert psi_p / DEG == pytest.approx(20, abs=0.5)  # the paper's "about 20 deg"
    assert psi_c / DEG == pytest.approx(15.2, abs=0.1)
    # a fixed grid reads the tip of the admissible region low: the region narrows to a point, and
    # a w step of 0.002 misses its last ~0.2 deg
    m = stability_map(np.linspace(0, 90, 901) * DEG, np.linspace(0, 3, 1501))
    assert psi_p - 0.3 * DEG < m.critical_elevation("paper") <= psi_p
    assert psi_c - 0.3 * DEG < m.critical_elevation("corrected") <= psi_c
    # just above the corrected tip the simulation diverges, just below at its w it does not
    assert nonlinear_growth(psi_c + 1.0 * DEG, w_c).growth > 0.01
    lo, hi = m.admissible_w_range("corrected")
    ok = ~np.isnan(lo)
    assert np.all(lo[ok] <= hi[ok])


@pytest.mark.parametrize("psi_deg,w", [(12.0, 0.55), (25.0, 0.6), (45.0, 0.3), (5.0, 0.8), (3.0, 0.3)])
def test_nonlinear_growth_agrees_with_the_corrected_linearization(psi_deg, w):
    g = nonlinear_growth(psi_deg * DEG, w)
    assert g.success
    # measured agreement is 0.3% or better; 2% leaves room for the envelope fit's window
    assert g.growth == pytest.approx(g.growth_corrected, rel=0.02, abs=0.005)


def test_nonlinear_growth_refutes_the_paper_where_they_differ():
    g = nonlinear_growth(12 * DEG, 0.55)
    assert g.growth_paper == 0.0          # the printed coefficients call this orbit stable
    assert g.growth > 0.1                 # the simulation diverges


@pytest.mark.parametrize("kwargs,match", [
    (dict(r=AU, psi=95 * DEG, period=YEAR), "psi"), (dict(r=AU, psi=-0.1, period=YEAR), "psi"),
    (dict(r=0.0, psi=0.3, period=YEAR), "r = 0"), (dict(r=AU, psi=0.3, period=-YEAR), "period"),
    (dict(r=AU, psi=0.3), "exactly one"), (dict(r=AU, psi=0.3, period=YEAR, omega=1e-7), "exactly one"),
    (dict(r=AU, psi=0.3, period=YEAR, branch=3), "branch = 3"),
    (dict(r=AU, psi=0.3, period=YEAR, model=original_model(), branch=2), "branch = 2: the classical model"),
    (dict(r=AU, psi=float("nan"), period=YEAR), "psi"),
])
def test_bad_input(kwargs, match):
    with pytest.raises(InputError, match=match):
        design_orbit(**kwargs)
