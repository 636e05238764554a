"""The Newton homotopy on the smoothed law (esail.transfer.spatial.newton_homotopy): a start far
from its root is brought to the verified extremal."""

import math

import numpy as np

from esail.constants import AU, DEG, MM_S2
from esail.scales import HELIO
from esail.transfer.hamiltonian import thrust_scale_nd
from esail.transfer.spatial.boundary import OrbitArrival, OrbitDeparture
from esail.transfer.spatial.laws import spatial_law
from esail.transfer.spatial.newton_homotopy import _Offset, newton_homotopy
from esail.transfer.spatial.orbits import circular_orbit
from esail.transfer.spatial.shooting import SpatialProblem
from esail.transfer.spatial.solve import min_time_transfer_3d
from esail.transfer.work import WorkMeter


def _problem(meter):
    law, a_c = spatial_law("refined", None, MM_S2)
    return SpatialProblem(law, thrust_scale_nd(a_c, law.exponent, HELIO), OrbitDeparture(circular_orbit(AU)),
                          OrbitArrival(circular_orbit(AU, 10 * DEG, 0.3)), meter=meter)


def test_a_distant_start_reaches_the_extremal():
    res = min_time_transfer_3d(circular_orbit(AU), circular_orbit(AU, 10 * DEG, 0.3), MM_S2)
    assert res.success
    meter = WorkMeter(5e6, 600.0)
    prob = _problem(meter)
    z = np.array(res.z)     # the departure is the ecliptic's own circle: its frame is the ecliptic
    assert np.max(np.abs(prob.evaluate(z, jacobian=False)[0])) < 1e-9
    z0 = z.copy()
    z0[1:7] += 0.5 * np.array([0.3, -0.2, 0.1, 0.15, -0.1, 0.2])     # the costates moved well away
    F0 = prob.evaluate(z0, jacobian=False)[0]
    assert np.max(np.abs(F0)) > 0.05
    assert np.max(np.abs(_Offset(prob, F0, 0.0).evaluate(z0, jacobian=False)[0])) == 0.0   # the path's start
    attempts = []
    zh = newton_homotopy(prob, z0, "from a moved start", attempts, meter)
    assert zh is not None, [a.note for a in attempts]
    assert attempts[-1].verified and "Newton homotopy" in attempts[-1].note
    assert math.exp(zh[7]) * HELIO.time == __import__("pytest").approx(res.tof, rel=1e-8)
    assert meter.spent > 0.0


def test_a_law_that_cannot_be_smoothed_is_declined():
    law, a_c = spatial_law("photon", None, MM_S2)
    meter = WorkMeter(1e6, 60.0)
    prob = SpatialProblem(law, thrust_scale_nd(a_c, law.exponent, HELIO), OrbitDeparture(circular_orbit(AU)),
                          OrbitArrival(circular_orbit(AU, 10 * DEG, 0.3)), meter=meter)
    assert newton_homotopy(prob, np.zeros(9), "photon", [], meter) is None and meter.spent == 0.0


@__import__("pytest").mark.slow     # the walk, three collocations and the homotopy: 250-300 s at load 3
def test_the_plane_change_45_deg_at_1_mm_s2_takes_the_collocations_shorter_family():
    """The walk crosses 45 deg at 1864.50 days; the crude guess's collocation (1532.46 days on 401
    nodes) seeds nothing that Newton or Levenberg-Marquardt finish, the homotopy from its
    multipliers does (1538.34 days), and the collocation started from that extremal agrees."""
    from esail.transfer.spatial.direct import DirectOptions3D, direct_transfer_3d

    arr = circular_orbit(AU, 45 * DEG, 0.3)
    res = min_time_transfer_3d(circular_orbit(AU), arr, MM_S2)
    assert res.success and res.tof_days < 1600.0, res.message
    assert "local one" not in res.message
    assert any("homotopy" in a.start and a.verified for a in res.attempts)
    d = direct_transfer_3d(OrbitDeparture(circular_orbit(AU)), OrbitArrival(arr), MM_S2, guess=res,
                           options=DirectOptions3D(nodes=201, max_iter=400))
    assert d.success and abs(d.tof / res.tof - 1.0) < 1e-4


def test_a_long_plane_change_off_the_ecliptic_takes_no_neighbour():
    """The neighbour keeps the target's node only for a departure in the ecliptic: elsewhere it is
    declined before any work."""
    from esail.transfer.spatial.polish import _from_neighbour

    law, a_c = spatial_law("refined", None, MM_S2)
    meter = WorkMeter(1e6, 60.0)
    prob = SpatialProblem(law, thrust_scale_nd(a_c, law.exponent, HELIO), OrbitDeparture(circular_orbit(AU, 5 * DEG)),
                          OrbitArrival(circular_orbit(AU, 60 * DEG, 0.3)), meter=meter)
    assert _from_neighbour(None, prob, "refined", None, 6.5, []) is None and meter.spent == 0.0


def _long_plane_change(i_deg):
    from esail.transfer.spatial.direct import DirectOptions3D, direct_transfer_3d

    arr = circular_orbit(AU, i_deg * DEG, 0.3)
    res = min_time_transfer_3d(circular_orbit(AU), arr, MM_S2)
    d = direct_transfer_3d(OrbitDeparture(circular_orbit(AU)), OrbitArrival(arr), MM_S2, guess=res,
                           options=DirectOptions3D(nodes=401, max_iter=400))
    return res, d


@__import__("pytest").mark.slow     # the walk, the neighbour's cold start, the continuation, 3 collocations: 380 s
def test_the_plane_change_60_deg_at_1_mm_s2_continues_a_neighbours_shorter_family():
    """The walk crosses 60 deg at 2372.73 days; the neighbour inclined 45.26 deg takes the second
    opinion (1546.50 days), and its extremal continued in the inclination reaches 1948.61 days,
    which the collocation from it confirms. The crude guess's collocation is shorter still (1918.44
    days on 451 nodes) and seeds nothing that converges: the message says this one is local."""
    res, d = _long_plane_change(60)
    assert res.success and res.tof_days < 2100.0, res.message
    assert any("continued in the inclination: the target" in a.start and a.verified for a in res.attempts)
    assert "local one" in res.message
    assert d.success and abs(d.tof / res.tof - 1.0) < 1e-4
