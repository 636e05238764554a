"""The photon sail's anti-Sun cone (esail.transfer.spatial.laws, PHOTON_TIP_CONE): its H', its
modes, and the 0.83 au extremal whose primer turns through the sunward direction (issue 16: it
did not verify before the cone; its plain re-integration missed the boundary by 1e-6).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from esail.constants import AU, MM_S2
from esail.core.propagate import NUMPY_OPS
from esail.thrust.photon import h_prime_max
from esail.transfer.spatial import circular_orbit, min_time_transfer_3d
from esail.transfer.spatial.boundary import OrbitArrival, OrbitDeparture
from esail.transfer.spatial.kernels import primer_angle, rhs_function
from esail.transfer.spatial.laws import PHOTON_TIP_CONE, _photon_h, exit_event, spatial_law
from esail.transfer.spatial.orbits import Orbit
from esail.transfer.spatial.shooting import SpatialProblem
from esail.transfer.hamiltonian import thrust_scale_nd
from esail.scales import HELIO

R1 = 0.8296296296296296 * AU      # a Fig. 13 radius (np.linspace(0.3, 1.6, 28)[11])


def test_photon_h_is_the_thrust_maximum_of_the_thrust_model() -> None:
    """The 3-D law's H'(lam_rad, P) against the thrust model's own maximum (each form free of
    cancellation on its side), and against the asymptote (4/27) lam_perp^3 / lam_rad^2 at the
    anti-Sun primer, where the old form lost every digit (0/0 at P = 1e-34)."""
    delta = np.concatenate([np.linspace(0.0, math.pi - 1e-3, 41), math.pi - np.logspace(-3, -6, 4)])
    h = np.array([_photon_h(math.cos(d), math.sin(d) ** 2, NUMPY_OPS) for d in delta])
    np.testing.assert_allclose(h, h_prime_max(delta), rtol=1e-9, atol=0.0)
    for eps in (1e-9, 1e-12, 1e-17):
        lr, lp = -math.cos(eps), math.sin(eps)
        assert _photon_h(lr, lp * lp, NUMPY_OPS) == pytest.approx(4.0 / 27.0 * lp ** 3 / lr ** 2, rel=1e-6)


def test_photon_law_coasts_only_in_the_anti_sun_cone() -> None:
    law, _ = spatial_law("photon", None, MM_S2)
    assert [m.kind for m in law.modes] == ["photon", "off"]
    assert law.mode_index(math.pi - 0.5 * PHOTON_TIP_CONE) == 1
    assert law.mode_index(math.pi - 2.0 * PHOTON_TIP_CONE) == 0
    c = law.controls(np.array([math.pi - 2.0 * PHOTON_TIP_CONE, math.pi - 0.5 * PHOTON_TIP_CONE]))
    assert c["tau"].tolist() == [1.0, 0.0]
    # the thrust the coast leaves out: at most (4/9) PHOTON_TIP_CONE^2 of a_c (r_E/r)^2
    assert float(h_prime_max(math.pi - PHOTON_TIP_CONE)) / math.cos(PHOTON_TIP_CONE) < 0.5 * PHOTON_TIP_CONE ** 2
    # on the cone's edge the coast's exit event is positive, not zero: an arc that starts on a
    # zero of its own event misses the next zero within its first Taylor step (heyoka)
    edge = math.pi - PHOTON_TIP_CONE
    y = np.zeros(12)
    y[0], y[9], y[10] = 1.0, math.cos(edge), math.sin(edge)
    g_on, g_off = (exit_event(list(y), m.pars(1.0), NUMPY_OPS, m.perp_event) for m in law.modes)
    assert abs(g_on) < 1e-15 and g_off > 1e-10


def test_esail_modes_have_no_cone() -> None:
    """The cone is the photon law's: the E-sail laws keep their modes."""
    for model in ("refined", "classical"):
        law, _ = spatial_law(model, 30 * math.pi / 180 if model == "classical" else None, MM_S2)
        assert all(m.name != "anti-Sun coast" for m in law.modes)


@pytest.fixture(scope="module")
def extremal():
    res = min_time_transfer_3d(circular_orbit(AU), circular_orbit(R1), 1.0 * MM_S2, "photon")
    assert res.success, res.message
    law, a_c = spatial_law("photon", None, 1.0 * MM_S2)
    prob = SpatialProblem(law, thrust_scale_nd(a_c, law.exponent, HELIO), OrbitDeparture(Orbit(AU), nu=0.0),
                          OrbitArrival(Orbit(R1)))
    return res, prob, np.array(res.z)


def test_0p83_au_primer_passes_through_the_cone(extremal) -> None:
    """The extremal coasts once through the cone (a short arc whose primer points at the Sun), and
    the result reports one thrust arc (the cone is the integration's, not a switch of the sail)."""
    res, prob, z = extremal
    assert res.arc_modes == ("on",) and res.switch_times == ()
    ex = prob.prop0.propagate(prob.initial_state(z), prob.split(z)[2])
    assert [prob.law.modes[m].name for m in ex.modes] == ["on", "anti-Sun coast", "on"]
    t_a, t_b = ex.switch_t
    assert 0.0 < t_b - t_a < 1e-2
    mid = prob.prop0.propagate(prob.initial_state(z), 0.5 * (t_a + t_b))
    assert primer_angle(mid.y1) > math.pi - PHOTON_TIP_CONE


def test_0p83_au_extremal_meets_its_boundary_conditions_by_dop853(extremal) -> None:
    """The verified unknowns integrated again by scipy's DOP853 (another method, stepping over
    the cone with the true law): the boundary residual stays below the verification tolerance
    (the coast's effect at fixed unknowns is ~1e-10)."""
    _res, prob, z = extremal
    _q, lam0, t1, qa = prob.split(z)
    f = rhs_function(2.0, "photon")
    pars = np.array(prob.law.modes[0].pars(prob.a_c_nd))
    sol = solve_ivp(lambda t, y: f(y, pars), (0.0, t1), prob.initial_state(z), method="DOP853", rtol=1e-13,
                    atol=1e-15)
    assert sol.success
    assert float(np.max(np.abs(prob.arrival.residuals(sol.y[:, -1], t1, qa)))) < 1e-9


def test_0p83_au_jacobian_matches_central_differences(extremal) -> None:
    """The variational equations with the saltation at the cone's edges against central
    differences of the plain integration, in-plane unknowns (the differences keep the path
    through the cone)."""
    _res, prob, z = extremal
    _F, J, _ex = prob.evaluate(z)
    for col in (0, 1, 3, 4, 6, 7):
        h = 1e-7 * max(1.0, abs(z[col]))
        e = np.zeros(z.size)
        e[col] = h
        fd = (prob.evaluate(z + e, jacobian=False)[0] - prob.evaluate(z - e, jacobian=False)[0]) / (2.0 * h)
        np.testing.assert_allclose(J[:, col], fd, rtol=1e-5, atol=1e-6 * np.max(np.abs(J[:, col])))


@pytest.mark.slow
def test_photon_chains_verify_every_fig13_radius() -> None:
    """The report's photon chains (issue 16: 14 of 28 before the cone): every Fig. 13 radius
    verified, H constant, and the time rising away from 1 au on both sides (~20 s)."""
    from esail.papers.mt_spatial import photon_chains

    radii = np.linspace(0.3, 1.6, 28) * AU
    out = photon_chains(AU, radii, 1.0 * MM_S2)
    assert sorted(out) == list(range(28))
    assert all(r.success for r in out.values()), [(i, r.message) for i, r in out.items() if not r.success]
    assert max(r.h_drift for r in out.values()) < 1e-7
    tof = np.array([out[i].tof for i in range(28)])
    inner, outer = tof[radii < AU], tof[radii > AU]
    assert np.all(np.diff(inner) < 0.0) and np.all(np.diff(outer) > 0.0)
