"""Attitude dynamics (ATT Eqs. 11-20): invariants, the two forms, periods against the linearised and the
exact (heavy-top) values, the Euler-angle singularity, bad input."""

import math

import numpy as np
import pytest

from esail.attitude import (
    SpinningSail, compact_loads, from_case, heavy_top_periods, linear_periods, measure_periods, simulate_attitude,
)
from esail.attitude import frames as fr
from esail.attitude.dynamics import _SYSTEMS, initial_state
from esail.constants import DEG, RPH
from esail.core.propagate import Propagator
from esail.errors import InputError


def _inertial_momentum(form, y, lam):
    """Angular momentum in T_I over I_t omega0 (non-dimensional state rows)."""
    if form == "quaternion":
        rot = fr.dcm_from_quat(y[:, :4])
    else:
        rot = np.swapaxes(np.array([fr.dcm_euler312(ps, ph, th) for ph, th, ps in y[:, :3]]), -1, -2)
    hb = np.stack([y[:, -3], y[:, -2], (1 - lam) * y[:, -1]], axis=-1)
    return np.einsum("nij,nj->ni", rot, hb)


@pytest.mark.parametrize("form", ["quaternion", "euler312"])
def test_torque_free_motion_keeps_angular_momentum_and_spin_rate(form):
    lam = -0.5
    prop = Propagator(_SYSTEMS[form], rtol=1e-12)
    y0 = initial_state(form, 20 * DEG, 1.0, 0.3, (0.05, -0.02, 1.0))
    grid = np.linspace(0.0, 200.0, 401)
    res = prop.propagate(y0, 0.0, 200.0, [0.0, lam], t_eval=grid)    # h = 0: no torque
    assert res.success
    hi = _inertial_momentum(form, res.y, lam)
    # in units of the integrator tolerance (1e-12) times the size of the state (~1)
    assert np.max(np.abs(hi - hi[0])) < 100 * 1e-12
    assert np.max(np.abs(res.y[:, -1] - 1.0)) == 0.0
    # the transverse rate magnitude is constant too (axial symmetry)
    wt = np.hypot(res.y[:, -3], res.y[:, -2])
    assert np.ptp(wt) < 100 * 1e-12


@pytest.mark.parametrize("name", ["att-sail-1", "att-sail-3", "att-sail-5"])
def test_energy_and_momentum_about_the_sun_line_are_kept_under_the_eq10_torque(name):
    s = from_case(name)
    h = simulate_attitude(s, 400.0, num=801)
    assert h.success, h.message
    r = fr.rhat_body(h.alpha_n, h.delta_n)
    hz = s.I_t * (h.rates[:, 0] * r[:, 0] + h.rates[:, 1] * r[:, 1]) + s.I_z * h.rates[:, 2] * r[:, 2]
    e = 0.5 * s.I_t * (h.rates[:, 0] ** 2 + h.rates[:, 1] ** 2) - s.torque_coefficient * np.cos(h.alpha_n)
    assert np.ptp(hz) < 1e-10 * abs(hz[0])
    assert np.ptp(e) < 1e-10 * abs(e[0])
    assert np.ptp(h.omega) == 0.0                       # Eq. (16)
    # from rest the pitch angle never exceeds its initial value (the energy argument of the docs)
    assert np.max(h.alpha_n) <= 10 * DEG * (1 + 1e-12)


@pytest.mark.parametrize("name", ["att-sail-1", "att-sail-5"])
def test_quaternion_and_paper_euler312_forms_agree(name):
    s = from_case(name)
    hq = simulate_attitude(s, 300.0, num=601)
    he = simulate_attitude(s, 300.0, num=601, form="euler312")
    np.testing.assert_allclose(he.alpha_n, hq.alpha_n, atol=1e-9)
    np.testing.assert_allclose(he.k_inertial, hq.k_inertial, atol=1e-9)
    np.testing.assert_allclose(np.unwrap(he.euler[:, 0]), hq.euler[:, 0], atol=1e-8)


def test_bassetto2019_eqs18_20_pitch_clock_from_euler_angles():
    rng = np.random.default_rng(5)
    for _ in range(20):
        a, d = rng.uniform(0.01, 1.5), rng.uniform(0, 2 * math.pi)
        phi, theta = fr.euler312_from_pitch_clock(a, d)
        assert math.cos(a) == pytest.approx(math.cos(phi) * math.cos(theta), abs=1e-14)          # Eq. 18
        assert math.sin(a) * math.sin(d) == pytest.approx(math.sin(phi), abs=1e-14)               # Eq. 19
        assert math.sin(a) * math.cos(d) == pytest.approx(-math.cos(phi) * math.sin(theta), abs=1e-14)  # Eq. 20


@pytest.mark.parametrize("name", ["att-sail-1", "att-sail-2", "att-sail-5"])
def test_measured_periods_equal_the_exact_heavy_top_values(name):
    s = from_case(name)
    ex = heavy_top_periods(s.h, s.lam, s.omega, 10 * DEG)
    h = simulate_attitude(s, 6 * ex.precession, num=20001)
    m = measure_periods(h)
    assert m.success, m.message
    assert m.nutation == pytest.approx(ex.nutation, rel=1e-9)
    assert m.precession == pytest.approx(ex.precession, rel=1e-7)
    assert m.alpha_min == pytest.approx(ex.alpha_min, abs=2e-4)        # grid-limited minimum
    # the linearised estimate is within the O(alpha_n0^2) of a 10 deg motion
    lp = linear_periods(s.h, s.lam, s.omega)
    assert abs(lp.pitch / m.nutation - 1) < 0.005
    assert abs(lp.precession / m.precession - 1) < 0.005


def test_linearised_periods_are_the_small_amplitude_limit():
    s = from_case("att-sail-3")
    lp = linear_periods(s.h, s.lam, s.omega)
    ex = heavy_top_periods(s.h, s.lam, s.omega, 0.05 * DEG)
    assert ex.nutation == pytest.approx(lp.pitch, rel=1e-6)
    assert ex.precession == pytest.approx(lp.precession, rel=1e-6)
    # inertial frequencies: Omega_+ - Omega_- is the pitch frequency; torque-free limit Omega_+ = I_z omega / I_t
    assert lp.omega_plus - lp.omega_minus == pytest.approx(2 * math.pi / lp.pitch, rel=1e-14)
    free = linear_periods(1e-12, s.lam, s.omega)
    assert free.omega_plus == pytest.approx((1 - s.lam) * s.omega, rel=1e-9)


def test_thrust_history_is_eq9_in_the_inertial_frame():
    s = from_case("att-sail-5")
    h = simulate_attitude(s, 60.0, num=61)
    for i in (0, 17, 60):
        f_b, _ = compact_loads(s, h.alpha_n[i], h.delta_n[i])
        assert np.linalg.norm(h.thrust[i]) == pytest.approx(np.linalg.norm(f_b), rel=1e-12)
        kz = h.k_inertial[i, 2]
        f_i = 0.5 * s.N * s.L * s.sigma * s.u * (np.array([0, 0, 1.0]) + kz * h.k_inertial[i])
        np.testing.assert_allclose(h.thrust[i], f_i, rtol=1e-13, atol=1e-16)


def test_shape_torque_model_uses_the_shapes_M_and_P():
    s = from_case("att-sail-5")
    h = simulate_attitude(s, 50.0, torque="shape")
    ints = s.shape().integrals()
    assert h.M == pytest.approx(ints.M) and h.P == pytest.approx(ints.P)
    assert h.h == pytest.approx(s.h * ints.M / s.M_eq8, rel=1e-14)


def test_euler312_singularity_is_reported_not_raised():
    s = SpinningSail(N=100, L=1e4, omega=8.69 * RPH)
    # start near phi = 80 deg with a transverse rate that carries phi through 90 deg
    h = simulate_attitude(s, 200.0, alpha_n0=80 * DEG, delta_n0=90 * DEG, Omega0=(0.2, 0.0), form="euler312")
    assert not h.success and h.status == 2
    assert "singularity" in h.message and "quaternion" in h.message
    hq = simulate_attitude(s, 200.0, alpha_n0=80 * DEG, delta_n0=90 * DEG, Omega0=(0.2, 0.0))
    assert hq.success and np.max(hq.alpha_n) > 90 * DEG


def test_scipy_backend_cross_check():
    s = from_case("att-sail-4")
    a = simulate_attitude(s, 120.0, num=121)
    b = simulate_attitude(s, 120.0, num=121, backend="scipy")
    np.testing.assert_allclose(b.alpha_n, a.alpha_n, atol=1e-8)


@pytest.mark.parametrize("kwargs,expected", [
    ({"duration": -1.0}, "duration = -1.0 s"),
    ({"duration": math.inf}, "must be finite"),
    ({"num": 1}, "num = 1"),
    ({"form": "euler321"}, "form = 'euler321': unknown"),
    ({"torque": "eq6"}, "torque = 'eq6': unknown"),
    ({"alpha_n0": math.nan}, "alpha_n0 = nan"),
    ({"alpha_n0": 4.0}, "alpha_n0 = 4.0 rad"),
    ({"Omega0": (1.0,)}, "Omega0 has shape"),
    ({"alpha_n0": 89.5 * DEG, "form": "euler312"}, "next to its singularity"),
])
def test_bad_simulation_input(kwargs, expected):
    s = from_case("att-sail-5")
    kwargs = {"duration": 10.0, **kwargs}
    with pytest.raises(InputError) as err:
        simulate_attitude(s, **kwargs)
    assert expected in str(err.value)
