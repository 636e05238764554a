"""A bounded escape asked of min_time_transfer_3d goes to the multi-arc method (issue 16): the
routing, the 3-D shape of its result, and what it refuses."""

import math

import numpy as np
import pytest

from esail.constants import AU, DEG, MM_S2
from esail.transfer import direct
from esail.transfer.results import TransferStatus
from esail.transfer.spatial import EscapeGoal, circular_orbit, min_time_transfer_3d
from esail.transfer.spatial.boundary import OrbitDeparture
from esail.transfer.spatial.escape_bounded import BoundedEscapeOptions, bounded_escape
from esail.transfer.spatial.escape_route import bounded_transfer, is_bounded_escape
from esail.transfer.spatial.laws import spatial_law
from esail.transfer.spatial.orbits import Orbit

A_C, RADIUS, BOUND = 2.0 * MM_S2, 10.0 * AU, 0.5 * AU
SMALL = BoundedEscapeOptions(segments=80, check_segments=120, search_segments=50, fall_aphelia=(4.0 * AU,), dive=False,
                             node_stride=4)
INCLINED = circular_orbit(AU, 20 * DEG, 0.7)


def test_which_escapes_are_bounded():
    dep = OrbitDeparture(circular_orbit(AU))
    assert is_bounded_escape(dep, EscapeGoal(RADIUS, BOUND))
    assert not is_bounded_escape(dep, EscapeGoal(RADIUS))                  # no bound
    assert not is_bounded_escape(dep, EscapeGoal(RADIUS, 1.0 * AU))         # the bound is the orbit itself
    assert is_bounded_escape(OrbitDeparture(circular_orbit(0.4 * AU)), EscapeGoal(RADIUS, 0.3 * AU))


@pytest.mark.parametrize("departure, model, goal, why", [
    (Orbit(AU, 0.1), "refined", EscapeGoal(RADIUS, BOUND), "circular orbit"),
    (circular_orbit(AU), "photon", EscapeGoal(RADIUS, BOUND), "refined and classical"),
    (circular_orbit(AU), "refined", EscapeGoal(RADIUS, BOUND, speed=20e3), "final speed free"),
])
def test_what_the_bounded_escape_does_not_solve_is_a_result(departure, model, goal, why):
    res = min_time_transfer_3d(departure, goal, A_C, model)
    assert not res.success and res.status is TransferStatus.NOT_CONVERGED
    assert why in res.message and math.isnan(res.tof)


@pytest.mark.skipif(not direct.available(), reason="CasADi is not installed")
def test_the_routed_result_is_the_bounded_extremal_in_the_orbit_plane():
    law, _ = spatial_law("refined", None, A_C)
    res = bounded_transfer(law, A_C, "refined", OrbitDeparture(INCLINED), EscapeGoal(RADIUS, BOUND),
                           max_work=2e7, time_limit=1800.0, options=SMALL)
    ref = bounded_escape(A_C, RADIUS, BOUND, options=SMALL)
    assert res.success and res.status is TransferStatus.OK, res.message
    assert res.tof == ref.tof and res.min_radius == pytest.approx(BOUND, rel=1e-9)
    h = res.history
    assert np.linalg.norm(h.position[-1]) == pytest.approx(RADIUS, rel=1e-8)
    assert np.allclose(h.position[0], INCLINED.state(0.0)[:3], rtol=0, atol=1e-6 * AU)
    assert np.allclose(h.velocity[0], INCLINED.state(0.0)[3:], rtol=0, atol=1e-3)
    # in the inclined plane throughout, and the velocity is the derivative of the position
    assert np.max(np.abs(h.position @ INCLINED.normal)) < 1e-6 * AU
    # (second-order differences on the uneven samples, where both neighbouring steps are non-zero)
    h1, h2 = np.diff(h.t)[:-1], np.diff(h.t)[1:]
    ok = (h1 > 0) & (h2 > 0)
    h1, h2 = h1[ok, None], h2[ok, None]
    x0, x1, x2 = h.position[:-2][ok], h.position[1:-1][ok], h.position[2:][ok]
    fd = (h1 ** 2 * x2 - h2 ** 2 * x0 + (h2 ** 2 - h1 ** 2) * x1) / (h1 * h2 * (h1 + h2))
    assert ok.sum() > 0.9 * ok.size
    assert np.max(np.linalg.norm(fd - h.velocity[1:-1][ok], axis=1)) < 1e-3 * np.max(np.abs(h.velocity))
    # thrust magnitude: the refined law's a_c (r_E/r) times its magnitude, zero on coast
    assert np.all(np.linalg.norm(h.acceleration, axis=1) <= A_C * AU / np.linalg.norm(h.position, axis=1) * 1.0001)
    assert np.all(np.abs(h.hamiltonian - 1.0) < 1e-6)
