"""The L1-type AEP: Eq. (12) and its inverse, the early-warning time, bad input (Niccolai et al., AEP)."""

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from esail.constants import AU, HOUR, MASS_RATIO_SUN_EARTH_MOON, MM_S2
from esail.equilibria import aep_at_distance, aep_for_acceleration, lightness_number, natural_l1_distance
from esail.equilibria.kernels import NO_CAP, NO_EVENT, circular_system
from esail.errors import InputError

MU = MASS_RATIO_SUN_EARTH_MOON
POINTS = [(0.987730, 0.1, 1.27), (0.980521, 0.3, 2.02), (0.943555, 1.0, 5.86)]


@pytest.mark.parametrize("rho,a_c0_mm_s2,warn_h", POINTS)
def test_niccolai_eq12_acceleration_of_the_three_points(rho, a_c0_mm_s2, warn_h):
    a = aep_at_distance(rho)
    # the paper prints a_c0 with one significant digit: half a unit of it
    assert a.a_c0 / MM_S2 == pytest.approx(a_c0_mm_s2, abs=0.05 if a_c0_mm_s2 < 1 else 0.5)
    assert a.a_c0 / MM_S2 == pytest.approx(a_c0_mm_s2, rel=1e-4)     # and in fact to 1e-4
    assert a.warning_time() / HOUR == pytest.approx(warn_h, abs=0.005)


@pytest.mark.parametrize("rho,a_c0_mm_s2,_", POINTS)
def test_niccolai_eq12_inverse(rho, a_c0_mm_s2, _):
    inv = aep_for_acceleration(a_c0_mm_s2 * MM_S2)
    assert inv.a_c0 == pytest.approx(a_c0_mm_s2 * MM_S2, rel=1e-12)
    # the printed distances are rounded to 1e-6 and the printed a_c0 to its digits: 2.1e-6 at 1 mm/s^2
    assert inv.rho_sun0 == pytest.approx(rho, abs=2.5e-6)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.01, 0.9899))
def test_eq12_inverse_round_trip(rho):
    a = aep_at_distance(rho)
    assert aep_for_acceleration(a.a_c0).rho_sun0 == pytest.approx(rho, abs=1e-11)


def test_eq6_the_aep_is_at_rest_in_the_dynamics():
    """beta0 of Eq. (12) makes every derivative of Eq. (2) vanish at the AEP (cross-check of Eq. 12
    against the equations of motion written independently)."""
    sysm = circular_system(False)
    for rho, *_ in POINTS:
        a = aep_at_distance(rho)
        d = sysm.evaluate(0.0, [a.x0, 0.0, 0.0, 0.0], [MU, a.beta0, 5.0, 5.0, a.x0, 1.0, NO_CAP, NO_EVENT, 1.0])
        assert np.max(np.abs(d)) < 1e-13


def test_natural_l1_is_where_beta0_vanishes():
    l1 = natural_l1_distance()
    assert lightness_number(l1) == pytest.approx(0.0, abs=1e-12)
    # the uncontrolled problem is at rest there too (beta = 0)
    d = circular_system(False).evaluate(0.0, [l1 - MU, 0.0, 0.0, 0.0], [MU, 1e-30, 0, 0, 0, 1, NO_CAP, NO_EVENT, 1])
    assert np.max(np.abs(d)) < 1e-12
    # Hill's approximation of the L1 distance from the Earth, (mu/3)^(1/3), to 1 %
    assert (1 - l1) == pytest.approx((MU / 3) ** (1 / 3), rel=0.01)
    assert lightness_number(0.995) < 0 < lightness_number(0.98)


@pytest.mark.parametrize("rho,match", [
    (1.5, "rho_sun0 = 1.5: outside the valid range [0.01, 0.98998"),
    (0.005, "rho_sun0 = 0.005: outside the valid range [0.01, 0.98998"),
    (0.0, "rho_sun0 = 0.0: outside the valid range"),
    (-0.2, "outside the valid range"),
    (0.995, "thrust towards the Sun"),
    (math.nan, "must be finite"),
])
def test_bad_sun_distance(rho, match):
    with pytest.raises(InputError, match=re.escape(match)):
        aep_at_distance(rho)


def test_bad_acceleration():
    with pytest.raises(InputError, match="a_c0 = -1e-05"):
        aep_for_acceleration(-1e-5)
    with pytest.raises(InputError, match="a_c0"):
        aep_for_acceleration(math.inf)


def test_repr_and_units():
    a = aep_at_distance(0.980521)
    assert "a_c0=0.299989 mm/s^2" in repr(a)
    assert a.earth_distance == pytest.approx((1 - 0.980521) * AU)
    with pytest.raises(InputError, match="wind_speed"):
        a.warning_time(-1.0)
