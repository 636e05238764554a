"""The equations of motion: Jacobi constant with constant beta, elliptic -> circular at e = 0,
the pulsating AEP, the anomaly conversions, both propagation backends."""

import math

import numpy as np
import pytest

from esail.constants import DAY, KM, MASS_RATIO_SUN_EARTH_MOON, YEAR
from esail.equilibria import Feedback, aep_at_distance, jacobi_constant, simulate, synodic_scales
from esail.equilibria import dynamics as dyn
from esail.equilibria import kernels

MU = MASS_RATIO_SUN_EARTH_MOON


@pytest.mark.parametrize("spatial", [False, True])
def test_jacobi_constant_with_constant_beta_10_years(spatial):
    """With beta constant the Sun-facing thrust has the potential beta (1 - mu) ln rho_s, so
    C = 2 U - v^2 (U including it) is kept: to 1e-12 relative over 10 years (issue 5)."""
    beta = 0.05
    r = 0.7
    w = math.sqrt((1 - MU) * (1 / r**3 - beta / r**2))          # circular heliocentric orbit with the thrust
    x0 = -MU                                                    # the 'lost' event measures from the Sun: never fires
    if spatial:
        y0 = np.array([r - MU, 0.0, 0.02, 0.0, (w - 1) * r, 0.01])
    else:
        y0 = np.array([r - MU, 0.0, 0.01, (w - 1) * r])
    pars = [MU, beta, 0.0, 0.0, x0, 1.0, kernels.NO_CAP, kernels.NO_EVENT, 1.0]
    prop = dyn.propagator(False, spatial)
    t1 = 10 * YEAR / synodic_scales(MU).time
    ts = np.linspace(0.0, t1, 400)
    res = prop.propagate(y0, 0.0, t1, pars, t_eval=ts)
    assert res.success and res.terminal_event is None
    c = jacobi_constant(res.y, beta, MU)
    assert np.max(np.abs(c / c[0] - 1)) < 1e-12
    # and the thrust matters: with beta = 0 in C the "constant" drifts
    assert np.max(np.abs(jacobi_constant(res.y, 0.0, MU) / jacobi_constant(res.y[:1], 0.0, MU) - 1)) > 1e-6


def test_elliptic_rhs_reduces_to_circular_at_zero_eccentricity():
    rng = np.random.default_rng(3)
    for spatial in (False, True):
        n = 6 if spatial else 4
        y = np.array([0.98, 0.0, 0.0, 0.0, 0.0, 0.0][:n]) + 1e-3 * rng.standard_normal((50, n))
        s = rng.uniform(0, 20, 50)
        pc = [MU, 0.05, 5.0, 5.0, 0.98, 1.0, kernels.NO_CAP, kernels.NO_EVENT, 1.0]
        pe = [MU, 0.05, 5.0, 5.0, 0.98, 0.0, 1.0, 1.0]
        np.testing.assert_allclose(kernels.evaluate_rhs(True, spatial, s, y, pe),
                                   kernels.evaluate_rhs(False, spatial, s, y, pc), rtol=1e-13, atol=1e-16)


def test_elliptic_run_reduces_to_circular_at_zero_eccentricity():
    a = aep_at_distance(0.980521)
    for fb in (Feedback(5, 0), Feedback(5, 5)):
        c = simulate(a, fb, 10 * YEAR)
        e = simulate(a, fb, 10 * YEAR, elliptic=True, eccentricity=0.0, f0=0.7)
        assert e.success and c.success
        assert e.max_distance == pytest.approx(c.max_distance, rel=1e-9)
        np.testing.assert_allclose(e.t, c.t, rtol=1e-12, atol=1e-6)
        np.testing.assert_allclose(e.offset, c.offset, atol=1e-3)         # m, after 10 years
        assert e.max_beta_variation == pytest.approx(c.max_beta_variation, rel=1e-8)


def test_pulsating_aep_is_an_equilibrium_with_feedforward():
    a = aep_at_distance(0.980521)
    e = 0.0167086
    f = np.linspace(0, 2 * np.pi, 13)
    y = np.tile([a.x0, 0.0, 0.0, 0.0], (13, 1))
    on = kernels.evaluate_rhs(True, False, f, y, [MU, a.beta0, 5.0, 5.0, a.x0, e, 1.0, 1.0])
    off = kernels.evaluate_rhs(True, False, f, y, [MU, a.beta0, 5.0, 5.0, a.x0, e, 0.0, 1.0])
    assert np.max(np.abs(on)) < 1e-13
    # without it the point is forced at the orbital frequency, about beta0 e (1 - mu) / rho0
    assert np.max(np.abs(off[:, 2])) == pytest.approx(a.beta0 * e * (1 - MU) / a.rho_sun0, rel=0.05)


def test_anomaly_conversions_round_trip():
    for e in (0.0, 0.0167086, 0.5):
        M = np.linspace(-20, 40, 1001)
        f = dyn.mean_to_true_anomaly(M, e)
        np.testing.assert_allclose(dyn.true_to_mean_anomaly(f, e), M, atol=1e-12)
        assert np.all(np.diff(f) > 0)
    # whole revolutions: f and M advance 2 pi together
    assert dyn.true_to_mean_anomaly(2 * np.pi * 7, 0.3) == pytest.approx(2 * np.pi * 7)


def test_scipy_backend_gives_the_same_run():
    """Cross-method: heyoka's Taylor integrator against DOP853 (same equations, numpy)."""
    a = aep_at_distance(0.980521)
    h = simulate(a, Feedback(5, 0), 5 * YEAR)
    s = simulate(a, Feedback(5, 0), 5 * YEAR, backend="scipy")
    assert s.success
    assert s.max_distance == pytest.approx(h.max_distance, abs=1.0)      # m
    np.testing.assert_allclose(s.offset, h.offset, atol=5.0)              # m after 5 years


def test_velocity_unit():
    sc = synodic_scales(MU)
    assert sc.velocity == pytest.approx(29784.7, rel=1e-5)
    assert 2 * np.pi * sc.time / DAY == pytest.approx(365.2563, abs=1e-3)
    assert 1000 * KM / 149_597_870_700.0 == pytest.approx(6.6846e-6, rel=1e-4)
