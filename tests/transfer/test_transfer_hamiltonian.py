"""The Hamiltonian written once, its canonical equations and the optimal control laws
(Quarta & Mengali 2016, Eqs. 11-14, 17-26, 36-44)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from esail.constants import DEG, MM_S2
from esail.core.propagate import NUMPY_OPS
from esail.errors import InputError
from esail.scales import HELIO
from esail.transfer import CircleLaw, ClassicalLaw, PolynomialLaw, SearchSettings, hamiltonian, law_for
from esail.transfer.kernels import canonical_rhs, rhs_function
from esail.transfer.hamiltonian import thrust_scale_nd
from esail.transfer.shooting import ShootingProblem

REFINED = law_for("refined")[0]
CLASSICAL = ClassicalLaw(30 * DEG)
LAWS = [REFINED, CLASSICAL, ClassicalLaw(60 * DEG)]


def _random_state(rng):
    y = rng.normal(size=8)
    y[0] = rng.uniform(0.3, 2.0)
    y[3] = rng.uniform(0.5, 1.5)
    return y


def _paper_rhs(y, p):
    """Eqs. (11)-(14) and (19)-(22) as printed, with the maximised H' of the mode."""
    r, _th, u, v, lr, lt, lu, lv = y
    a_c, k0r, k0t, k1 = p[:4]
    lam = math.hypot(lu, lv)
    h_prime = a_c / r * (k0r * lu + k0t * lv + k1 * lam)
    a_r = a_c / r * (k0r + k1 * lu / lam)
    a_t = a_c / r * (k0t + k1 * lv / lam)
    return np.array([
        u, v / r, v * v / r - 1 / r**2 + a_r, -u * v / r + a_t,
        lt * v / r**2 + lu * (v * v / r**2 - 2 / r**3) - lv * u * v / r**2 + h_prime / r,   # Eq. (19)
        0.0,                                                                                 # Eq. (20)
        -lr + lv * v / r,                                                                    # Eq. (21)
        -lt / r - 2 * lu * v / r + lv * u / r,                                               # Eq. (22)
    ])


@pytest.mark.parametrize("law", LAWS, ids=lambda law: law.describe())
def test_mt2016_eqs19_22_costate_rhs_is_minus_grad_h(law):
    rng = np.random.default_rng(3)
    for mode in law.modes:
        p = mode.pars(0.17)
        for _ in range(5):
            y = _random_state(rng)
            f = np.array(canonical_rhs(list(y), p, NUMPY_OPS), dtype=float)
            grad = np.zeros(8)
            for i in range(8):
                h = 1e-6 * max(1.0, abs(y[i]))
                yp, ym = y.copy(), y.copy()
                yp[i] += h
                ym[i] -= h
                grad[i] = (hamiltonian(list(yp), p, NUMPY_OPS) - hamiltonian(list(ym), p, NUMPY_OPS)) / (2 * h)
            assert f[4:] == pytest.approx(-grad[:4], rel=1e-6, abs=1e-8)      # lam' = -dH/dx
            assert f[:4] == pytest.approx(grad[4:], rel=1e-6, abs=1e-8)       # x' = dH/dlam
            assert f == pytest.approx(_paper_rhs(y, p), rel=1e-12, abs=1e-12)


def test_compiled_rhs_equals_numpy_rhs():
    rng = np.random.default_rng(4)
    f = rhs_function()
    for mode in REFINED.modes + CLASSICAL.modes:
        p = np.array(mode.pars(0.17))
        y = _random_state(rng)
        assert f(y, p) == pytest.approx(np.array(canonical_rhs(list(y), list(p), NUMPY_OPS), dtype=float),
                                        rel=1e-13, abs=1e-14)


@settings(max_examples=60, deadline=None)
@given(lam_u=st.floats(-10, 10), lam_v=st.floats(-10, 10), which=st.sampled_from([0, 1, 2]))
def test_mt2016_eq37_control_maximises_h_over_admissible_controls(lam_u, lam_v, which):
    law = LAWS[which]
    lam = math.hypot(lam_u, lam_v)
    if lam < 1e-6:
        return
    delta = math.atan2(lam_v, lam_u)
    ctl = law.controls(delta)
    h_law = lam_u * float(ctl["a_r"]) + lam_v * float(ctl["a_theta"])   # H' / (a_c (r_E/r)), Eq. (18)
    samples = law.sample_controls(20001)
    h_on = lam * law.h_prime_unit(delta, samples)
    best = max(0.0, float(np.max(h_on)))           # tau = 0 gives 0
    assert h_law >= best - 1e-9 * lam
    assert h_law == pytest.approx(best, abs=1e-6 * lam)
    # the mode form lam . k0 + k1 |lam| is the same maximum
    m = law.modes[law.mode_index(delta)]
    assert m.k0_r * lam_u + m.k0_theta * lam_v + m.k1 * lam == pytest.approx(h_law, abs=1e-9 * lam)


def test_mt2016_eq41_thrust_off_uses_abs_delta():
    off = REFINED.thrust_off_angle
    assert off / DEG == pytest.approx(109.71, abs=0.01)
    c = REFINED.controls(np.array([-off - 0.01, -off + 0.01, off - 0.01, off + 0.01]))
    assert list(c["tau"]) == [0.0, 1.0, 1.0, 0.0]
    assert REFINED.controls(0.8)["alpha_n"] == pytest.approx(0.4)         # alpha_n* = delta/2


def test_classical_law_clips_the_primer_cone_angle():
    c = CLASSICAL.controls(np.radians([10.0, 50.0, -50.0, 119.0, 121.0]))
    assert c["alpha"] / DEG == pytest.approx([10.0, 30.0, -30.0, 30.0, 30.0])
    assert list(c["tau"]) == [1.0, 1.0, 1.0, 1.0, 0.0]        # on for |delta| < 90 deg + alpha_max


def test_mt2016_eq25_polynomial_pitch_is_half_the_primer_angle():
    delta = np.radians(np.linspace(-105, 105, 29))
    c = PolynomialLaw().controls(delta)
    # the polynomial is a fit: its maximiser departs from delta/2 by up to ~0.2 deg
    assert np.max(np.abs(c["alpha_n"] - 0.5 * delta)) / DEG < 0.3
    assert np.all(c["tau"] == 1.0)


def test_mode_arcs_cover_the_circle_and_neighbours_are_adjacent():
    for law in LAWS:
        d = np.linspace(-math.pi, math.pi, 3601)
        idx = np.array([law.mode_index(x) for x in d])
        inside = np.array([law.modes[i].contains(x) for i, x in zip(idx, d)])
        assert inside.mean() > 0.99
        for i, m in enumerate(law.modes):
            up = m.centre + m.half_width + 1e-6
            assert law.mode_index(up) == law.neighbour(i, True)


@pytest.mark.parametrize("model,r1,a_c", [("refined", 1.524, 1.0), ("classical", 1.524, 1.0),
                                          ("refined", 0.7, 1.0)])
def test_variational_jacobian_with_saltation_matches_finite_differences(model, r1, a_c):
    law = law_for(model)[0]
    a = thrust_scale_nd(a_c * MM_S2, 1.0, HELIO)
    sp = ShootingProblem(law, a, 1.0, r1)
    from esail.constants import AU
    from esail.transfer import min_time_transfer

    z = np.array(min_time_transfer(AU, r1 * AU, a_c * MM_S2, model, settings=SearchSettings(n_output=2)).seed.z)
    z += np.array([1e-3, -1e-3, 0.0])    # off the solution: a general point of the map
    F, J, ex = sp.evaluate(z)
    assert len(ex.switch_t) >= 1          # the check crosses switches
    Jfd = np.zeros_like(J)
    for j in range(3):
        h = 1e-6
        zp, zm = z.copy(), z.copy()
        zp[j] += h
        zm[j] -= h
        Jfd[:, j] = (sp.evaluate(zp, False)[0] - sp.evaluate(zm, False)[0]) / (2 * h)
    assert J == pytest.approx(Jfd, rel=1e-5, abs=1e-7)


def test_law_inputs():
    with pytest.raises(InputError, match="alpha_max"):
        ClassicalLaw(95 * DEG)
    with pytest.raises(InputError, match="alpha_max"):
        ClassicalLaw(0.0)
    with pytest.raises(InputError, match="unknown"):
        law_for("radial")
    with pytest.raises(InputError, match="only the classical"):
        law_for("refined", alpha_max=0.3)
    assert isinstance(law_for("circle")[0], CircleLaw)
