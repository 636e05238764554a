"""Invariants along the attitude propagations (issue 14, point 5).

Under the torque of ATT Eq. (10), C k x r_hat, the energy T - C cos(alpha_n) and the angular
momentum about the Sun line are integrals (the torque is normal to r_hat and derives from
-C cos alpha_n); the whole angular-momentum vector only without torque (``torque="none"``, the
control case). Tolerance: heyoka's error per step is within rtol, a few hundred steps per run,
so 1000 rtol.
"""

import math

import numpy as np
import pytest

from esail.attitude import from_case, simulate_attitude
from esail.attitude import frames as fr
from esail.attitude import kernels as k
from esail.attitude.dynamics import _inertial_momentum, initial_state
from esail.constants import DEG
from esail.core.propagate import OdeSystem, Propagator

TOL = 1000 * 1e-12


@pytest.mark.parametrize("form", ["quaternion", "euler312"])
@pytest.mark.parametrize("name,span", [("att-sail-1", 2000.0), ("att-sail-5", 300.0)])
def test_torque_free_sail_keeps_its_angular_momentum_vector(form, name, span):
    s = from_case(name)
    h = simulate_attitude(s, span, num=2001, form=form, torque="none", Omega0=(0.1 * s.omega, -0.05 * s.omega))
    assert h.success and h.h == 0.0
    assert h.angular_momentum_drift < TOL
    assert h.energy_drift < TOL
    assert h.spin_drift < TOL
    # a nutating motion, not a pure spin: the spin axis moves
    assert np.ptp(h.k_inertial[:, 0]) > 1e-3


@pytest.mark.parametrize("form", ["quaternion", "euler312"])
def test_under_the_eq10_torque_only_the_sun_line_component_and_the_energy_are_kept(form):
    s = from_case("att-sail-1")
    h = simulate_attitude(s, 2000.0, num=2001, form=form)
    assert h.success
    assert h.sun_line_momentum_drift < TOL
    assert h.energy_drift < TOL
    assert h.angular_momentum_drift > 1e-2          # the torque turns L: the vector check sees it
    # from rest: L(0) = I_z omega k, at 10 deg from the Sun line
    np.testing.assert_allclose(h.angular_momentum[0], s.I_z * s.omega * h.k_inertial[0], rtol=1e-12)
    assert h.angular_momentum[0, 2] == pytest.approx(s.I_z * s.omega * math.cos(10 * DEG), rel=1e-12)


def _wrong_sign_rhs(t, y, p, ops):
    """Eq. (10) made wrong: the sign of the torque's first component flipped (T_x = +h r_y)."""
    out = k.rhs_free_quaternion(t, y, p, ops)
    q0, q1, q2, q3 = y[:4]
    _, ry, _ = fr.rhat_quat(q0, q1, q2, q3)
    out[4] = out[4] + 2.0 * p[0] * ry
    return out


def test_a_wrong_sign_in_the_torque_is_detected_by_the_sun_line_momentum():
    s = from_case("att-sail-1")
    y0 = initial_state("quaternion", 10 * DEG, 90 * DEG, 0.0, (0.0, 0.0, 1.0))
    tau = np.linspace(0.0, 2000.0 * s.omega, 2001)
    wrong = Propagator(OdeSystem("test_att_wrong_sign", k.QUAT_STATES, k.FREE_PARS, _wrong_sign_rhs))
    res = wrong.propagate(y0, 0.0, tau[-1], [s.h, s.lam], t_eval=tau)
    assert res.success
    L = _inertial_momentum("quaternion", res.y, s.lam)
    drift = np.max(np.abs(L[:, 2] - L[0, 2])) / np.linalg.norm(L[0])
    assert drift > 1e3 * TOL
