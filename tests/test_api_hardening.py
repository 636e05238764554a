"""Public API functions under random and malformed input: a finite result or InputError, never NaN.

(Infeasible requests are results with success=False; their numeric fields may be NaN only where
documented, e.g. a growth rate that was not measured.)
"""

import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from esail.constants import AU, MM_S2, YEAR
from esail.errors import InputError
from esail.thrust import (
    SailDesign, characteristic_acceleration, get_model, model_names, sigma, voltage_for_characteristic_acceleration,
)

# ESAIL_FUZZ_SCALE multiplies the example count (the slow run, tests/test_fuzz_scale.py)
API = settings(max_examples=round(300 * float(os.environ.get("ESAIL_FUZZ_SCALE", "1"))), deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
wild = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.sampled_from([0.0, -1.0, 1e-300, 1e300, 2.0, 1.5707963267948966]))
MODELS = {n: get_model(n, a_c=1e-3) for n in model_names()}


def _finite(x):
    arr = np.asarray(x, dtype=float)
    assert np.all(np.isfinite(arr)), x


@API
@given(name=st.sampled_from(sorted(MODELS)), x=wild)
def test_model_angle_functions(name, x):
    m = MODELS[name]
    for fn in (m.cone_angle, m.gamma):
        try:
            _finite(fn(x))
        except InputError as exc:
            assert "alpha_n" in str(exc)
    try:
        lo, hi = m.pitch_angles(x)
        _finite([lo, hi])
    except InputError as exc:
        assert "alpha" in str(exc)


@API
@given(name=st.sampled_from(sorted(MODELS)), r=st.lists(wild, min_size=3, max_size=3),
       n=st.lists(wild, min_size=3, max_size=3), tau=wild)
def test_model_acceleration(name, r, n, tau):
    m = MODELS[name]
    try:
        _finite(m.acceleration(r, n, tau=tau))
    except InputError as exc:
        assert any(k in str(exc) for k in ("r ", "r =", "n_hat", "tau", "length 3"))


@API
@given(name=st.sampled_from(sorted(MODELS)), a_c=wild, extra=wild)
def test_model_construction(name, a_c, extra):
    options = {"classical": "alpha_max", "radial": "exponent", "circle": "gamma_90", "shape": "P"}
    kwargs = {options[name]: extra} if name in options else {}
    try:
        m = get_model(name, a_c=a_c, **kwargs)
        _finite(m.acceleration([AU, 0, 0], [1.0, 0.3, 0.0]))
    except InputError as exc:
        assert any(k in str(exc) for k in ("a_c", *kwargs))


@API
@given(N=wild, L=wild, V=wild, mass=wild, p=wild)
def test_design_level(N, L, V, mass, p):
    try:
        _finite(characteristic_acceleration(N, L, V, mass, p_dyn=p))
    except InputError as exc:
        assert str(exc).split(" ")[0] in ("N", "L", "V", "mass", "p_dyn", "V_w")
    try:
        _finite(voltage_for_characteristic_acceleration(abs(V) * 1e-9 if math.isfinite(V) else V, N, L, mass, p))
    except InputError as exc:
        assert str(exc).split(" ")[0] in ("a_c", "N", "L", "mass", "p_dyn", "V_w")
    try:
        _finite(sigma(V, n=p))
    except InputError as exc:
        assert str(exc).split(" ")[0] in ("V", "n", "V_w")


@API
@given(r=wild, psi=wild, T=wild)
def test_displaced_design(r, psi, T):
    from esail.displaced import design_orbit, type2_orbit

    for call in (lambda: design_orbit(r * AU if math.isfinite(r) else r, psi, period=T * YEAR if math.isfinite(T) else T),
                 lambda: type2_orbit(r * AU if math.isfinite(r) else r, psi)):
        try:
            o = call()
        except InputError as exc:
            assert str(exc).split(" ")[0] in ("r", "psi", "period", "omega")
            continue
        _finite([o.alpha, o.f, o.w])
        for b in o.branches:
            _finite([b.alpha_n, b.gamma, b.a_c])


@API
@given(a_c=wild, T=wild)
def test_displaced_families(a_c, T):
    from esail.displaced import ecliptic_radius, heliostationary_distance

    try:
        _finite(heliostationary_distance(a_c * MM_S2 if math.isfinite(a_c) else a_c))
    except InputError as exc:
        assert "a_c" in str(exc)
    try:
        _finite(ecliptic_radius(a_c * MM_S2 if math.isfinite(a_c) else a_c, T * YEAR if math.isfinite(T) else T))
    except InputError as exc:
        assert str(exc).split(" ")[0] in ("a_c", "period")


@pytest.mark.parametrize("kwargs", [dict(N=0, L=1e3, V=1e4), dict(N=10, L=1e3, V=1e4, n=-1.0)])
def test_sail_design_refuses(kwargs):
    with pytest.raises(InputError):
        SailDesign(**kwargs)


# --- inputs found by the fuzzing at scale (tests/test_fuzz_scale.py), kept in the default run ---
def test_voltage_when_the_denominator_underflows():
    """``test_design_level(N=1.0, L=1e-300, V=1.0, mass=1.0, p=1.806157391159852e-299)`` at scale 2.5:
    N L sqrt(eps0 p_dyn) underflowed to 0 and the inverse of AEP Eq. (8) divided by zero (a
    RuntimeWarning, then inf). The voltage it needs (1e446.6 V) is now refused, naming a_c and the range."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InputError, match=r"^a_c = 1e-09 m/s\^2: needs a tether voltage of 1e446\.6 V .*"
                                             r"outside the valid range \[0, 1e\+06\] V"):
            voltage_for_characteristic_acceleration(1e-9, 1.0, 1e-300, 1.0, 1.806157391159852e-299)
        _finite(characteristic_acceleration(1.0, 1e-300, 1.0, 1.0, p_dyn=1.806157391159852e-299))
        _finite(sigma(1.0, n=1.806157391159852e-299))
        # the same quotient taken in logarithms where the plain one under- or overflows: still exact in range
        v = voltage_for_characteristic_acceleration(1e-160, 1.0, 1.0, 1e-160, 1.0)
        assert v == 1e3  # V_w (1 kV) + 1.8e-314 V


def test_acceleration_overflow_is_refused():
    """A vanishing mass makes a_c overflow: an InputError naming mass, not a RuntimeWarning and inf."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InputError, match=r"^mass = 1e-300 kg: too small"):
            characteristic_acceleration(1.0, 1e6, 1e6, 1e-300, p_dyn=1e300)
