"""Random solar wind (AEP Sec. III-B, Eqs. 24-27): voltage law, leg merging, the voltage cap."""

import math

import numpy as np
import pytest

from esail.constants import DAY, KM, KV, NPA, YEAR
from esail.equilibria import Feedback, VoltageLaw, aep_at_distance, simulate, simulate_random_wind
from esail.errors import InputError
from esail.solarwind import LognormalPressure, omni_model

AEP = aep_at_distance(0.980521)
N10 = int(round(10 * YEAR / DAY))


def test_niccolai_eqs_24_27_voltage_law():
    law = VoltageLaw()
    assert law.saturation_pressure / NPA == pytest.approx(2.0 * (25 / 80) ** 2)      # 0.195 nPa (docs/papers-notes.md)
    p = np.array([2.0, 0.5, 0.195, 0.1]) * NPA
    np.testing.assert_allclose(law.optimal_voltage(p) / KV, 25 * np.sqrt(2.0 / np.array([2.0, 0.5, 0.195, 0.1])))
    np.testing.assert_allclose(law.voltage(p) / KV, np.minimum(law.optimal_voltage(p) / KV, 80.0))
    # Eq. (27): beta0(t)/beta0 = 1 unsaturated, (V_max/V0) sqrt(p/p_mean) saturated
    np.testing.assert_allclose(law.beta_factor(p), np.minimum(1.0, (80 / 25) * np.sqrt(p / (2 * NPA))))


@pytest.mark.parametrize("kwargs,match", [
    (dict(V_max=20 * KV), r"V_max = 20000.0 V: must be >= V0 = 25000.0 V"),
    (dict(V0=0.0), "V0 = 0.0"),
    (dict(p_mean=-1.0), "p_mean = -1.0"),
    (dict(cap="none"), "cap = 'none'"),
])
def test_bad_voltage_law(kwargs, match):
    with pytest.raises(InputError, match=match):
        VoltageLaw(**kwargs)


def test_unsaturated_wind_is_the_constant_wind():
    """Above p_sat the feedforward V_opt restores beta0 on every leg: the run is the constant-wind one."""
    p = np.random.default_rng(1).uniform(0.5, 6.0, 730) * NPA
    r = simulate_random_wind(AEP, Feedback(5, 0), VoltageLaw(), p)
    c = simulate(AEP, Feedback(5, 0), 730 * DAY)
    assert r.success and r.saturated.sum() == 0 and r.saturated_fraction == 0.0
    assert r.max_distance == pytest.approx(c.max_distance, rel=1e-9)
    np.testing.assert_allclose(r.distance_at(np.array([100, 400, 700]) * DAY),
                               c.distance_at(np.array([100, 400, 700]) * DAY), rtol=1e-8)
    assert r.n_legs_integrated < 40                          # merged: only legs near the cap are separate
    # the leg voltage follows the pressure exactly
    np.testing.assert_allclose(r.leg_voltage, 25 * KV * np.sqrt(2 * NPA / p))


@pytest.mark.parametrize("cap", ["total", "feedforward"])
def test_merged_legs_equal_leg_by_leg(cap):
    p = omni_model().draw(np.random.default_rng(7), 3 * 365)
    law = VoltageLaw(cap=cap)
    a = simulate_random_wind(AEP, Feedback(5, 0), law, p)
    b = simulate_random_wind(AEP, Feedback(5, 0), law, p, merge_legs=False)
    assert a.merged and not b.merged and a.n_legs_integrated < b.n_legs_integrated == len(p)
    assert a.saturated.sum() > 0
    # the same equations, integrated with other step sequences: rtol 1e-12 of the state (~1 au) is
    # 0.15 m per step, so they agree to about a metre, not to rounding
    assert a.max_distance == pytest.approx(b.max_distance, abs=1.0)       # m
    assert a.mean_distance == pytest.approx(b.mean_distance, abs=1.0)
    np.testing.assert_allclose(a.distance_at(np.arange(0, 1095, 50) * DAY), b.distance_at(np.arange(0, 1095, 50) * DAY),
                               atol=1.0)


def test_voltage_cap_applies_to_the_total():
    """cap = total: the feedback never drives V above V_max; cap = feedforward (the literal reading)
    lets the feedback add to a saturated leg."""
    p = np.full(400, 2.0 * NPA)
    p[100:103] = 0.1 * NPA          # three saturated days
    tot = simulate_random_wind(AEP, Feedback(5, 0), VoltageLaw(cap="total"), p, sample_interval=0.1 * DAY)
    ff = simulate_random_wind(AEP, Feedback(5, 0), VoltageLaw(cap="feedforward"), p, sample_interval=0.1 * DAY)
    assert tot.voltage.max() <= 80 * KV * (1 + 1e-12)
    assert ff.voltage.max() > 80 * KV
    assert tot.saturated.sum() == ff.saturated.sum() == 3
    # a saturated day lowers beta to beta0 (V_max/V0) sqrt(p/p_mean): a kick that grows the distance
    c = simulate(AEP, Feedback(5, 0), 400 * DAY)
    assert tot.max_distance > 1.5 * c.max_distance


def test_merge_guard_falls_back_to_leg_by_leg():
    """A PD run whose derivative term, after a deep saturated day, asks for more than the shared cap
    of the merged legs (1.25 beta0 here): the guard event fires and the run is repeated leg by leg,
    giving exactly the leg-by-leg result; with a smaller k2 it stays merged."""
    p = np.full(200, 2.0 * NPA)
    p[50] = 0.05 * NPA
    kw = dict(lost_distance=1.0e5 * KM)
    a = simulate_random_wind(AEP, Feedback(5, 40), VoltageLaw(), p, **kw)
    b = simulate_random_wind(AEP, Feedback(5, 40), VoltageLaw(), p, merge_legs=False, **kw)
    assert a.success and not a.merged and a.n_legs_integrated == len(p)
    assert a.max_distance == b.max_distance
    assert simulate_random_wind(AEP, Feedback(5, 20), VoltageLaw(), p, **kw).merged


def test_heavy_tail_can_lose_the_point():
    p = LognormalPressure(0.5 * NPA, 1.5).draw(np.random.default_rng(0), N10)
    r = simulate_random_wind(AEP, Feedback(5, 0), VoltageLaw(), p)
    assert r.status == 1 and not r.success and r.t_lost < 10 * YEAR
    assert "lost the point" in r.message
    assert r.saturated_fraction > 0.1


@pytest.mark.parametrize("pressures,leg,match", [
    ([2e-9, 0.0, 2e-9], DAY, "every pressure must be > 0"),
    ([2e-9, -1e-9], DAY, "every pressure must be > 0"),
    ([2e-9, math.nan], DAY, "must be finite"),
    ([], DAY, "at least one"),
    ([2e-9] * 3, 0.0, "leg = 0.0"),
])
def test_bad_random_wind_input(pressures, leg, match):
    with pytest.raises(InputError, match=match):
        simulate_random_wind(AEP, Feedback(5, 0), VoltageLaw(), pressures, leg)
