"""The polish of a long plane change's unfolded crossing (orbit_smooth_walk.plain_polish; issue 16:
90 deg at 0.3 mm/s^2, 33 revolutions, where the 6-iteration Newton polish of the unfolded half
root falls short of the verification's residual)."""

import math

import numpy as np

from esail.constants import AU, DEG, MM_S2
from esail.scales import HELIO
from esail.transfer.hamiltonian import thrust_scale_nd
from esail.transfer.spatial import circular_orbit
from esail.transfer.spatial.boundary import OrbitArrival, OrbitDeparture
from esail.transfer.spatial.laws import spatial_law
from esail.transfer.spatial.orbit_search import _verify
from esail.transfer.spatial.orbits import Orbit
from esail.transfer.spatial.shooting import SpatialProblem
from esail.transfer.spatial.solve import relative_elements
from esail.transfer.spatial.verify import accept
from esail.transfer.work import WorkMeter

# The sharp half root of the smoothed walk's 90-deg crossing (nu1 = 45.0996), unfolded onto the full
# problem, as the cold start reached it (session 9): boundary residual 4.46e-5, 14611.6725 days.
_UNFOLDED = [2.324316413094973, -0.2927070830906615, 0.6935187534957211, 0.39398259574977007,
             -0.5113181295913293, -0.8376626761641545, -0.19202867315255753, 5.526852104282824,
             45.09957338972364]


def _full_problem(meter):
    law, a_c = spatial_law("refined", None, 0.3 * MM_S2)
    _Q, dep, arr = relative_elements(circular_orbit(AU), circular_orbit(AU, 90 * DEG, 0.3))
    return SpatialProblem(law, thrust_scale_nd(a_c, law.exponent, HELIO), OrbitDeparture(Orbit(dep.a, 0.0)),
                          OrbitArrival(Orbit(arr.a, 0.0, arr.i, arr.raan, arr.argp)), meter=meter)


def _days(z):
    return math.exp(z[7]) * HELIO.time / 86400.0


def test_the_90_deg_crossing_at_0_3_mm_s2_verifies_after_the_plain_polish():
    meter = WorkMeter(1e7, 600.0)
    full = _full_problem(meter)
    z0 = np.array(_UNFOLDED)
    good, note = accept(full, z0)
    assert not good and note.startswith("boundary residual"), note
    ok, z, note = _verify(full, z0)
    assert ok, note
    # the same extremal, only polished: the flight time moves by rounding only
    assert abs(_days(z) / _days(z0) - 1.0) < 1e-9 and 14611.0 < _days(z) < 14612.5
    assert meter.spent < 1e6, meter.spent      # measured: 1.15e5 units
