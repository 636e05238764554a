"""The singular-arc formulas (esail.transfer.singular): the singular throttle against finite
differences of the switching function's rate, and the singular-arc dynamics keeping the
switching function at zero."""

import math

import numpy as np
import pytest

from esail.core.propagate import NUMPY_OPS
from esail.transfer.kernels import canonical_rhs
from esail.transfer.hamiltonian import CircleLaw, law_for
from esail.transfer.multiarc import drop_arc as _drop_arc, structure_from_direct
from esail.transfer.singular import SINGULAR, singular_rhs, singular_throttle, switching, switching_rate

LAW = law_for("refined")[0]
ON = next(m for m in LAW.modes if m.tau > 0)
A_C = 0.17                      # canonical thrust scale (about 1 mm/s^2)
P = ON.pars(A_C)[:4]


def _random_state(rng):
    r = rng.uniform(0.8, 1.6)
    lam_u, lam_v = np.cos(t := rng.uniform(-3, 3)), np.sin(t)
    return np.array([r, rng.uniform(0, 6), rng.normal(0, 0.1), r ** -0.5 * rng.uniform(0.9, 1.1),
                     rng.normal(0, 1), rng.normal(0, 0.3), lam_u, lam_v])


@pytest.mark.parametrize("seed", range(5))
def test_singular_throttle_is_minus_a_over_b_by_finite_differences(seed):
    rng = np.random.default_rng(seed)
    y = _random_state(rng)
    f = np.array(canonical_rhs(list(y), list(P), NUMPY_OPS))
    f0 = np.array(canonical_rhs(list(y), [0.0, *P[1:]], NUMPY_OPS))
    f1 = f - f0
    rate = lambda yy: switching_rate(list(yy), P, NUMPY_OPS)   # noqa: E731
    eps = 1e-6
    a = (rate(y + eps * f0) - rate(y - eps * f0)) / (2 * eps)
    b = (rate(y + eps * f1) - rate(y - eps * f1)) / (2 * eps)
    assert singular_throttle(list(y), P, NUMPY_OPS) == pytest.approx(-a / b, rel=1e-6, abs=1e-9)
    # and the rate of phi is the time derivative of phi along the full dynamics (tau-free)
    phi = lambda yy: switching(list(yy), P, NUMPY_OPS)   # noqa: E731
    for g in (f0, f):
        assert (phi(y + eps * g) - phi(y - eps * g)) / (2 * eps) == pytest.approx(rate(y), rel=1e-6, abs=1e-9)


def test_singular_dynamics_keep_phi_and_its_rate_at_zero():
    # a state on the singular surface: primer on the thrust-off boundary, lam_r chosen so that
    # d phi/dt = 0 (phi's rate is linear in lam_r), then integrate the singular dynamics
    from scipy.integrate import solve_ivp
    from scipy.optimize import brentq

    delta = LAW.thrust_off_angle
    y = np.array([1.2, 0.0, 0.02, 1.2 ** -0.5, 0.0, 0.1, math.cos(delta), math.sin(delta)])

    def rate_at(lam_r):
        yy = y.copy()
        yy[4] = lam_r
        return switching_rate(list(yy), P, NUMPY_OPS)
    y[4] = brentq(rate_at, -50, 50)
    assert abs(switching(list(y), P, NUMPY_OPS)) < 1e-12
    sol = solve_ivp(lambda t, yy: singular_rhs(list(yy), P, NUMPY_OPS), (0, 0.5), y, rtol=1e-12, atol=1e-12,
                    dense_output=True)
    ys = sol.sol(np.linspace(0, 0.5, 50))
    assert np.max(np.abs(switching(list(ys), P, NUMPY_OPS))) < 1e-8
    assert np.max(np.abs(switching_rate(list(ys), P, NUMPY_OPS))) < 1e-8


def test_structure_from_direct_merges_ramps_and_rejects_end_singular_arcs():
    # (kind, t_a, t_b): kind 0 off, 1 on, 2 singular; a 0.05-long "singular" run between two
    # bang runs is the collocation's ramp across a switch
    arcs = [(0, 0.0, 1.0), (2, 1.0, 1.05), (1, 1.05, 3.0), (2, 3.0, 5.0), (0, 5.0, 6.0), (1, 6.0, 9.0)]
    modes, times = structure_from_direct(arcs, min_singular=0.2, off_mode=0, on_mode=1)
    assert modes == [0, 1, SINGULAR, 0, 1]
    assert times == pytest.approx([1.025, 3.0, 5.0, 6.0])
    assert structure_from_direct([(2, 0.0, 1.0), (1, 1.0, 2.0)], 0.2, 0, 1) is None
    s, t = _drop_arc([1, 0, SINGULAR, 0, 1], [1.0, 1.1, 3.0, 4.0], 1)
    assert s == [1, SINGULAR, 0, 1] and t == pytest.approx([1.05, 3.0, 4.0])
    s, t = _drop_arc([1, 0, 1, SINGULAR, 0, 1], [1.0, 1.1, 2.0, 3.0, 4.0], 1)
    assert s == [1, SINGULAR, 0, 1] and t == pytest.approx([2.0, 3.0, 4.0])


def test_circle_law_is_the_refined_one():
    assert isinstance(LAW, CircleLaw)
