"""The analyses' public API under random and malformed input (issue 8): each call ends in a
result whose numbers are finite (or a failure result that says why) or an InputError naming the
parameter; never a raw exception, never a silent NaN."""

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from esail.constants import AU, DEG, KV, MM_S2, YEAR
from esail.errors import InputError

API = settings(max_examples=60, deadline=None, derandomize=True,
               suppress_health_check=[HealthCheck.too_slow])
wild = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                 st.sampled_from([0.0, -1.0, 1e-300, 1e300, 0.5, 1.0, 2.0, 10.0]))


def scaled(x, unit):
    return x * unit if math.isfinite(x) else x


@API
@given(r1=wild, a_c=wild, model=st.sampled_from(["refined", "classical", "nope"]), alpha_max=wild)
def test_min_time_transfer(r1, a_c, model, alpha_max):
    from esail.transfer import SearchSettings, min_time_transfer

    kw = {"alpha_max": scaled(alpha_max, 30 * DEG)} if model == "classical" else {}
    try:
        # a small work budget (integration steps) bounds the search the same way on any machine;
        # the wall-clock limit is only the outer guard, far above what 2e5 steps take
        res = min_time_transfer(1.0 * AU, scaled(r1, AU), scaled(a_c, MM_S2), model, effort="quick",
                                settings=SearchSettings(max_work=2e5, time_limit=25.0), **kw)
    except InputError as exc:
        assert str(exc).split(" ")[0] in ("r0", "r1", "a_c", "alpha_max", "model", "r1/r0", "transfer:", "effort")
        return
    assert isinstance(res.success, bool) and res.message
    if res.success:
        assert math.isfinite(res.tof_days) and res.tof_days > 0


@API
@given(rho=wild, a_c=wild)
def test_aep_design(rho, a_c):
    from esail.equilibria import aep_at_distance, aep_for_acceleration, critical_gain

    for call in (lambda: aep_at_distance(rho), lambda: aep_for_acceleration(scaled(a_c, MM_S2))):
        try:
            aep = call()
        except InputError as exc:
            assert str(exc).split(" ")[0] in ("rho_sun0", "a_c0", "mass_ratio")
            continue
        g = critical_gain(aep)
        assert np.all(np.isfinite([aep.rho_sun0, aep.beta0, g.k_star]))


@API
@given(k1=wild, k2=wild, years=wild, V0=wild, V_max=wild)
def test_aep_control_inputs(k1, k2, years, V0, V_max):
    from esail.equilibria import Feedback, VoltageLaw, aep_for_acceleration, simulate

    aep = aep_for_acceleration(0.3 * MM_S2)
    try:
        fb = Feedback(k1=k1, k2=k2)
        VoltageLaw(V0=scaled(V0, 25 * KV), V_max=scaled(V_max, 80 * KV))
        res = simulate(aep, fb, scaled(min(abs(years), 2.0) if math.isfinite(years) else years, YEAR))
    except InputError as exc:
        assert str(exc).split(" ")[0] in ("k1", "k2", "V0", "V_max", "duration", "V_max/V0")
        return
    assert res.message
    if res.success:
        assert math.isfinite(res.max_distance)


@API
@given(N=st.one_of(st.integers(-5, 600), wild), L=wild, V=wild, omega=wild, alpha_n=wild)
def test_attitude_inputs(N, L, V, omega, alpha_n):
    from esail.attitude import SpinningSail, torque_removal

    try:
        sail = SpinningSail(N=N, L=scaled(L, 10e3), V=scaled(V, 20 * KV), omega=scaled(omega, 1.5e-3),
                            I_t=1000.0, lam=-0.5)
        law = torque_removal(sail, scaled(alpha_n, 10 * DEG))
    except InputError as exc:
        assert str(exc).split(" ")[0] in ("N", "L", "V", "omega", "alpha_n", "I_t", "lam", "rho", "n", "u", "V_w")
        return
    assert np.all(np.isfinite([law.sigma1_ratio, law.sigma2_ratio]))
