"""h_z = rho^2 dphi/dt along the nonlinear propagations of displaced orbits.

The thrust of :func:`esail.displaced.nonlinear_growth` lies in the meridian plane, so its torque
about the orbit axis vanishes and h_z is an integral (docs/design.md, "The Eq. (24) question").
Tolerance: heyoka's error per step is within rtol of the state, and the runs take a few hundred
steps, so the drift must stay under 1000 rtol; it follows rtol (checked at 1e-12 and 1e-9).
"""

import math

import numpy as np
import pytest

from esail.constants import DEG
from esail.displaced import kernels as k
from esail.core.propagate import OdeSystem, Propagator
from esail.displaced import growth_comparison, hz_drift, nonlinear_growth
from esail.displaced.nonlinear import _meridian_rhs

TOL_UNITS = 1000.0   # drift tolerance in units of rtol


@pytest.mark.parametrize("psi_deg,w", [(2.0, 1.0), (12.0, 0.55), (45.0, 0.4)])
@pytest.mark.parametrize("rtol", [1e-12, 1e-9])
def test_hz_is_kept_along_the_nonlinear_propagation(psi_deg, w, rtol):
    g = nonlinear_growth(psi_deg * DEG, w, rtol=rtol)
    assert g.success
    assert g.t[-1] >= 60.0                          # a long run: 60-400 / omega_tilde
    assert 0.0 < g.hz_drift < TOL_UNITS * rtol


def test_growth_comparison_carries_the_drift_of_every_point():
    c = growth_comparison(np.array([2.0, 30.0]) * DEG, np.array([0.2, 1.0]))
    assert c.success.all()
    assert np.all(c.hz_drift < TOL_UNITS * 1e-12)


def _tilted_rhs(eps, sign_y):
    """The meridian model made wrong: a thrust component eps along phi_hat, or (sign_y = -1) the sign
    of the y component of the in-plane thrust flipped."""
    def rhs(t, y, p, ops):
        out = _meridian_rhs(t, y, p, ops)
        x, yy, z = y[0], y[1], y[2]
        rho = ops.sqrt(x * x + yy * yy)
        a = p[0] / ops.sqrt(rho * rho + z * z)
        if sign_y < 0:   # out[4] = -y/r^3 + A c_t y/rho: flip the thrust part only
            c_t = (rho * p[1] - z * p[2]) / ops.sqrt(rho * rho + z * z)
            out[4] = out[4] - 2.0 * a * c_t * yy / rho
        out[3] = out[3] - eps * a * yy / rho
        out[4] = out[4] + eps * a * x / rho
        return out

    return rhs


@pytest.mark.parametrize("eps,sign_y,name", [(1e-6, 1, "transverse"), (0.0, -1, "sign")])
def test_a_wrong_model_is_detected_by_the_hz_check(eps, sign_y, name):
    """A perturbed equation (a 1e-6 thrust component along phi) or a wrong sign breaks the axial
    symmetry: h_z drifts far beyond the tolerance, which the right model meets on the same run."""
    psi, w = 12.0 * DEG, 0.55
    alpha, f, _ = (float(v) for v in k.required_thrust(np.asarray(psi), np.asarray(w)))
    rho0, z0, om = math.cos(psi), math.sin(psi), math.sqrt(w)
    y0 = [rho0 + 1e-7, 0.0, z0 + 1e-7, 0.0, om * rho0**2 / (rho0 + 1e-7), 0.0]
    grid = np.linspace(0.0, 100.0, 1001)
    pars = [f, math.cos(alpha), math.sin(alpha)]
    names = ("x", "y", "z", "vx", "vy", "vz")
    right = Propagator(OdeSystem("dnko_meridian", names, ("K", "cos_alpha", "sin_alpha"), _meridian_rhs))
    wrong = Propagator(OdeSystem(f"test_dnko_wrong_{name}", names, ("K", "cos_alpha", "sin_alpha"),
                                 _tilted_rhs(eps, sign_y)))
    good = right.propagate(y0, 0.0, 100.0, pars, t_eval=grid)
    bad = wrong.propagate(y0, 0.0, 100.0, pars, t_eval=grid)
    assert good.success and bad.success
    assert hz_drift(good.y) < TOL_UNITS * 1e-12
    assert hz_drift(bad.y) > 1e3 * TOL_UNITS * 1e-12


def test_hz_drift_of_a_heliostationary_start_is_relative_to_the_circular_value():
    y = np.array([[1.0, 0.0, 0.1, 0.0, 0.0, 0.0], [1.0, 0.0, 0.1, 0.0, 1e-9, 0.0]])
    assert hz_drift(y) == pytest.approx(1e-9)
    assert math.isnan(hz_drift(np.zeros((0, 6))))
