"""Constants, scales, input checks and the named cases."""

import math

import pytest

from esail import constants as c
from esail.cases import CASES, case_names, get_case
from esail.errors import InputError, check_range
from esail.scales import HELIO, Scales


def test_constants_of_reference():
    assert c.AU == 149_597_870_700.0
    assert c.GM_SUN == 1.32712440018e20
    assert c.G_SUN_1AU / c.MM_S2 == pytest.approx(5.930, abs=5e-4)
    assert c.MASS_RATIO_SUN_EARTH_MOON == 3.0404e-6


def test_every_constant_states_unit_and_source():
    src = open(c.__file__).read()
    for name in c.__all__:
        line = next(line for line in src.splitlines() if line.startswith(f"{name} ="))
        assert "#" in line, name


def test_heliocentric_scales():
    assert HELIO.acceleration == pytest.approx(c.G_SUN_1AU)
    assert HELIO.time == pytest.approx(math.sqrt(c.AU**3 / c.GM_SUN))
    assert 2 * math.pi * HELIO.time / c.DAY == pytest.approx(365.25, abs=0.1)
    assert HELIO.velocity * HELIO.time == pytest.approx(c.AU)
    with pytest.raises(InputError, match="length"):
        Scales(length=-1.0, gm=1.0)


def test_check_range_messages():
    with pytest.raises(InputError, match=r"x = 5.0 m: outside the valid range \(0, 1\] m"):
        check_range("x", 5.0, 0.0, 1.0, lo_open=True, unit="m")
    with pytest.raises(InputError, match="x = 'a': must be a real number"):
        check_range("x", "a")
    with pytest.raises(InputError, match="must be finite"):
        check_range("x", [1.0, math.inf])


def test_cases_are_sourced_and_typed():
    assert len(case_names("aep")) == 4 and len(case_names("attitude")) == 5
    for case in CASES.values():
        assert case.source and case.title and case.kind in ("thrust", "transfer", "equilibria", "attitude")
    assert get_case("earth-mars").params["r1"] == pytest.approx(1.524 * c.AU)
    with pytest.raises(InputError, match="valid names are"):
        get_case("mars")
    with pytest.raises(TypeError):
        get_case("earth-mars").params["r1"] = 0.0
