"""Linear stability (AEP Sec. III, Eqs. 16-23; Figs. 3 and 5)."""

import numpy as np
import pytest

from esail.constants import MASS_RATIO_SUN_EARTH_MOON
from esail.equilibria import (aep_at_distance, closed_loop_eigenvalues, closed_loop_matrix, control_matrix,
                              critical_gain, eigenvalue_curves, out_of_plane_frequency, state_matrix,
                              unstable_eigenvalue)
from esail.equilibria.kernels import NO_CAP, NO_EVENT, circular_system
from esail.errors import InputError

MU = MASS_RATIO_SUN_EARTH_MOON
RHOS = (0.987730, 0.980521, 0.943555)
K_STAR = (6.272, 3.816, 3.043)


@pytest.mark.parametrize("rho,kstar", list(zip(RHOS, K_STAR)))
def test_niccolai_critical_gain_fig3(rho, kstar):
    cg = critical_gain(aep_at_distance(rho))
    assert cg.success
    assert cg.k_star == pytest.approx(kstar, abs=5e-4)                 # printed digits
    assert cg.k_star == pytest.approx(cg.k_star_closed_form, rel=1e-12)  # root finder = a31 / b3


@pytest.mark.parametrize("rho", RHOS)
def test_uncontrolled_aep_has_one_unstable_eigenvalue(rho):
    a = aep_at_distance(rho)
    ev = np.linalg.eigvals(state_matrix(a))
    assert np.sum(ev.real > 1e-9) == 1
    # closed form: lambda^2 roots of lambda^4 + (4 - a31 - a42) lambda^2 + a31 a42 = 0
    A = state_matrix(a)
    a31, a42 = A[2, 0], A[3, 1]
    l2 = np.roots([1.0, 4.0 - a31 - a42, a31 * a42])
    assert unstable_eigenvalue(a) == pytest.approx(np.sqrt(l2.real.max()), rel=1e-10)


def _jacobian(a, beta, h=1e-7):
    sysm = circular_system(False)
    p = np.array([MU, beta, 0.0, 0.0, a.x0, 1.0, NO_CAP, NO_EVENT, 1.0])
    x0 = np.array([a.x0, 0.0, 0.0, 0.0])
    J = np.zeros((4, 4))
    for j in range(4):
        e = np.zeros(4)
        e[j] = h
        J[:, j] = (sysm.evaluate(0.0, x0 + e, p) - sysm.evaluate(0.0, x0 - e, p)) / (2 * h)
    return J, sysm.evaluate(0.0, x0, p)


@pytest.mark.parametrize("rho", RHOS)
def test_matrices_a_b_are_the_linearised_dynamics(rho):
    """Eqs. (16)-(20) against central differences of the nonlinear right-hand side."""
    a = aep_at_distance(rho)
    J, _ = _jacobian(a, a.beta0)
    np.testing.assert_allclose(J, state_matrix(a), rtol=1e-6, atol=1e-6)
    db = 1e-7
    _, fp = _jacobian(a, a.beta0 + db)
    _, fm = _jacobian(a, a.beta0 - db)
    np.testing.assert_allclose((fp - fm) / (2 * db), control_matrix(a)[:, 0], rtol=1e-7, atol=1e-9)


@pytest.mark.parametrize("rho", RHOS)
def test_fig5_pd_is_stable_only_above_k_star(rho):
    a = aep_at_distance(rho)
    ks = critical_gain(a, 1.0).k_star
    assert ks == pytest.approx(critical_gain(a).k_star, rel=1e-12)      # the same k* as P control
    assert closed_loop_eigenvalues(a, 1.02 * ks, 1.02 * ks).real.max() < 0
    assert closed_loop_eigenvalues(a, 0.98 * ks, 0.98 * ks).real.max() > 0
    for k in (1.5 * ks, 3 * ks):
        assert closed_loop_eigenvalues(a, k, k).real.max() < 0


@pytest.mark.parametrize("rho", RHOS)
def test_fig3_p_control_is_marginal_above_k_star(rho):
    a = aep_at_distance(rho)
    ks = critical_gain(a).k_star
    ev = closed_loop_eigenvalues(a, 1.5 * ks)
    assert np.max(np.abs(ev.real)) < 1e-12 and np.all(np.abs(ev.imag) > 0.01)   # oscillations, no growth
    assert closed_loop_eigenvalues(a, 0.5 * ks).real.max() > 0.1


def test_closed_loop_matrix_is_a_minus_bk():
    a = aep_at_distance(0.98)
    C = closed_loop_matrix(a, 5.0, 2.0)
    np.testing.assert_allclose(C - state_matrix(a), -control_matrix(a) @ np.array([[5.0, 0, 2.0, 0]]))


def test_out_of_plane_frequency_is_the_z_stiffness():
    a = aep_at_distance(0.980521)
    sysm = circular_system(True)
    p = [MU, a.beta0, 5.0, 0.0, a.x0, 1.0, NO_CAP, NO_EVENT, 1.0]
    h = 1e-7
    fz = sysm.evaluate(0.0, [a.x0, 0, h, 0, 0, 0], p)[5] - sysm.evaluate(0.0, [a.x0, 0, -h, 0, 0, 0], p)[5]
    assert -fz / (2 * h) == pytest.approx(out_of_plane_frequency(a) ** 2, rel=1e-6)


def test_eigenvalue_curves_shapes():
    aeps = [aep_at_distance(r) for r in RHOS]
    c = eigenvalue_curves(aeps, np.linspace(0, 10, 11), 1.0)
    assert c.eigenvalues.shape == (3, 11, 4)
    np.testing.assert_allclose(c.k_star, [critical_gain(x).k_star for x in aeps])


def test_negative_gains_are_refused():
    a = aep_at_distance(0.98)
    with pytest.raises(InputError, match=r"k1 = -1.0: outside the valid range \[0, 1000\]"):
        closed_loop_matrix(a, -1.0)
    with pytest.raises(InputError, match="k2 = -0.5"):
        closed_loop_eigenvalues(a, 1.0, -0.5)
    with pytest.raises(InputError, match="derivative_ratio"):
        critical_gain(a, -1.0)
