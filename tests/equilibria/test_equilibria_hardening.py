"""The AEP API under random and malformed input: a finite result or InputError, never NaN."""

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from esail.equilibria import (Feedback, Perturbation, VoltageLaw, aep_at_distance, aep_for_acceleration,
                              closed_loop_eigenvalues, critical_gain, lightness_number, simulate)
from esail.errors import InputError
from esail.solarwind import GammaPressure, LognormalPressure

API = settings(max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
wild = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                 st.sampled_from([0.0, -1.0, 1e-300, 1e300, 0.5, 0.98, 0.99, 0.9899, 1.0, 3e-4]))


@API
@given(x=wild)
def test_design_functions(x):
    for fn in (aep_at_distance, aep_for_acceleration):
        try:
            a = fn(x)
            assert all(math.isfinite(v) for v in (a.rho_sun0, a.beta0, a.a_c0)) and 0 < a.rho_sun0 < 1
            assert a.beta0 > 0
            k = critical_gain(a)
            assert k.success and math.isfinite(k.k_star)
        except InputError:
            pass
    try:
        assert math.isfinite(lightness_number(x))
    except InputError:
        pass


@API
@given(k1=wild, k2=wild)
def test_gains(k1, k2):
    a = aep_at_distance(0.98)
    try:
        fb = Feedback(k1, k2)
        assert np.all(np.isfinite(closed_loop_eigenvalues(a, fb.k1, fb.k2)))
    except InputError as exc:
        assert "k1" in str(exc) or "k2" in str(exc)


@API
@given(v0=wild, vmax=wild, p=wild)
def test_voltage_law_and_pressure_models(v0, vmax, p):
    try:
        law = VoltageLaw(v0 * 1e5, vmax * 1e5, p * 1e-8)
        assert math.isfinite(law.saturation_pressure) and law.V_max >= law.V0
    except InputError:
        pass
    for make in (lambda: LognormalPressure(p * 1e-9, v0), lambda: GammaPressure(p * 1e-9, vmax * 1e-9)):
        try:
            m = make()
            x = m.draw(np.random.default_rng(0), 50)
            assert np.all(np.isfinite(x)) and np.all(x >= 0)
        except InputError:
            pass


@settings(max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(dur=wild, dx=wild, dv=wild)
def test_simulate_inputs(dur, dx, dv):
    a = aep_at_distance(0.98)
    try:
        r = simulate(a, Feedback(5.0), dur * 3.15e7, perturbation=Perturbation((dx * 1e6, 0.0, 0.0), (dv, 0.0, 0.0)))
        assert r.status in (0, 1, 2)
        assert math.isfinite(r.max_distance) and np.all(np.isfinite(r.distance))
    except InputError:
        pass
