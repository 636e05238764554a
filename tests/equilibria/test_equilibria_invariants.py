"""The Jacobi constant along the AEP propagations (issue 14, point 5).

It is an integral only of the circular problem without feedback (constant beta0: the Sun-facing
thrust then has the potential beta0 (1 - mu) ln rho_s), so esail checks it on the uncontrolled
run from the paper's insertion error (Eq. 28), over 50 years: the spacecraft leaves the AEP and
passes the Earth at ~1.3e5 km. Tolerance: heyoka's error per step is within rtol, ~500 steps,
so 1000 rtol; the drift follows rtol (checked at 1e-12 and 1e-9).
"""

import math

import numpy as np
import pytest

from esail.constants import AU, YEAR
from esail.core.propagate import OdeSystem, Propagator
from esail.equilibria import Feedback, aep_at_distance, jacobi_drift, simulate, synodic_scales
from esail.equilibria import dynamics as dyn
from esail.equilibria import kernels
from esail.errors import InputError

TOL_UNITS = 1000.0


@pytest.fixture(scope="module")
def aep():
    return aep_at_distance(0.980521)


@pytest.mark.parametrize("rtol", [1e-12, 1e-9])
def test_jacobi_constant_is_kept_over_50_uncontrolled_years(aep, rtol):
    r = simulate(aep, Feedback(0.0, 0.0), 50 * YEAR, lost_distance=10 * AU, rtol=rtol)
    assert r.success and r.t_end == pytest.approx(50 * YEAR)
    assert r.max_distance > 1.0 * AU                   # it left the AEP: a real test of the integrator
    assert 0.0 < r.jacobi_drift < TOL_UNITS * rtol
    assert "Jacobi constant kept" in r.message


def test_jacobi_drift_is_nan_where_there_is_no_integral(aep):
    assert math.isnan(simulate(aep, Feedback(5.0, 0.0), 1 * YEAR).jacobi_drift)
    assert math.isnan(simulate(aep, Feedback(0.0, 0.0), 0.2 * YEAR, elliptic=True).jacobi_drift)


def _wrong_rhs(t, y, p, ops):
    """The circular problem made wrong: the E-sail thrust falling as 1/rho_s^2 (a solar sail's law)."""
    out = kernels._circular_rhs(False)(t, y, p, ops)
    x, yy = y[0], y[1]
    mu, beta0 = p[0], p[1]
    xs = x + mu
    rs2 = xs * xs + yy * yy
    rs = ops.sqrt(rs2)
    extra = beta0 * (1.0 - mu) * (1.0 / rs - 1.0) / rs2    # 1/rs^2 thrust minus the 1/rs thrust, over rho_s
    return [out[0], out[1], out[2] + extra * xs, out[3] + extra * yy]


def test_a_wrong_model_is_detected_by_the_jacobi_check(aep):
    """The same uncontrolled run with the thrust law changed drifts far beyond the tolerance."""
    sc = synodic_scales(aep.mass_ratio)
    y0 = [aep.x0 + 1e-5, 1e-5, 0.0, 0.0]
    pars = [aep.mass_ratio, aep.beta0, 0.0, 0.0, aep.x0, 1.0, kernels.NO_CAP, kernels.NO_EVENT, 100.0]
    t1 = 10 * YEAR / sc.time
    grid = np.linspace(0.0, t1, 2001)
    wrong = Propagator(OdeSystem("test_aep_wrong_thrust_law", ("x", "y", "vx", "vy"), kernels.CIRCULAR_PARS, _wrong_rhs),
                       events=kernels.events_for(False, False))
    right = dyn.propagator(False, False)
    bad = wrong.propagate(y0, 0.0, t1, pars, t_eval=grid)
    good = right.propagate(y0, 0.0, t1, pars, t_eval=grid)
    assert bad.success and good.success and len(bad.y) == len(good.y) == len(grid)
    assert jacobi_drift(good.y, aep.beta0, aep.mass_ratio) < TOL_UNITS * 1e-12
    assert jacobi_drift(bad.y, aep.beta0, aep.mass_ratio) > 1e3 * TOL_UNITS * 1e-12
    # and a wrong sign of the thrust in the check itself is detected on the right run
    assert jacobi_drift(good.y, -aep.beta0, aep.mass_ratio) > 1e3 * TOL_UNITS * 1e-12


def test_lost_distance_range(aep):
    with pytest.raises(InputError, match="lost_distance"):
        simulate(aep, Feedback(0.0, 0.0), YEAR, lost_distance=11 * AU)
