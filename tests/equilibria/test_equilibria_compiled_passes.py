"""The compiled passes over a run's samples against the numpy formulas they replace: the circular
problem's distance and lightness number (:func:`esail.equilibria.kernels.circular_samples` against
``sampling._distance_squared`` and ``sampling._beta_at``), and the Hermite maximum and square-root
integral against a brute-force evaluation of the same interpolant."""

from __future__ import annotations

import numpy as np
import pytest

from esail.equilibria import aep_at_distance
from esail.equilibria import hermite as hm
from esail.equilibria import kernels as kern
from esail.equilibria import sampling as smp


@pytest.mark.parametrize("spatial", [False, True])
def test_circular_pass_equals_the_numpy_formulas(spatial):
    """Random states around the AEP with a derivative gain and a cap that the command crosses
    (so the clip at 0 and at the cap, and the zero derivative outside, are all exercised)."""
    aep = aep_at_distance(0.980521)
    rng = np.random.default_rng(3)
    m, n = 400, 6 if spatial else 4
    y = rng.normal(scale=1e-2, size=(m, n))
    y[:, 0] += aep.x0
    p = np.tile([aep.mass_ratio, aep.beta0, 5.0, 0.3, aep.x0, 1.0, 1.02, kern.NO_EVENT, 0.01], (m, 1))
    p[::3, 5] = 0.9                                   # other legs: another feedforward factor
    s = np.linspace(0.0, 10.0, m)
    problem = (False, spatial, 0.0)
    D2, dD2, offset, conv = smp._distance_squared(aep, problem, s, y)
    beta, bnom, dbeta = smp._beta_at(problem, s, y, p, conv, True)
    assert 0 < np.mean(beta == 0.0) < 1 and 0 < np.mean(beta == aep.beta0 * 1.02) < 1
    out = smp._circular_pass(aep, s, y, p, True)
    g, gd = (beta - aep.beta0) ** 2, 2 * (beta - aep.beta0) * dbeta
    for got, ref in zip(out, (D2, dD2, np.sqrt(D2), beta, bnom, g, gd, offset)):
        assert np.allclose(got, ref, rtol=1e-13, atol=1e-13 * np.max(np.abs(ref)))


def test_hermite_max_and_sqrt_integral_equal_brute_force():
    """Random samples and derivatives: the closed-form maximum equals the maximum of the cubic
    interpolants on a fine grid, and the quadrature of sqrt equals a fine trapezoid rule."""
    rng = np.random.default_rng(4)
    t = np.cumsum(rng.uniform(0.5, 1.5, 60))
    f = 2.0 + rng.normal(size=60) ** 2
    fd = rng.normal(size=60) * 3.0
    s = np.linspace(0.0, 1.0, 2001)
    h = np.diff(t)[:, None]
    basis = (2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2)
    vals = (f[:-1, None] * basis[0] + h * fd[:-1, None] * basis[1] + f[1:, None] * basis[2]
            + h * fd[1:, None] * basis[3])
    fmax, tmax = hm.hermite_max(t, f, fd)
    k = np.unravel_index(np.argmax(vals), vals.shape)
    assert fmax == pytest.approx(vals.max(), rel=1e-7) and fmax >= vals.max() - 1e-12
    assert tmax == pytest.approx(t[k[0]] + s[k[1]] * h[k[0], 0], abs=2e-3)
    fine = np.trapezoid(np.sqrt(np.maximum(vals, 0.0)), s, axis=1) @ h[:, 0]
    assert hm.hermite_sqrt_integral(t, f, fd) == pytest.approx(fine, rel=1e-6)
