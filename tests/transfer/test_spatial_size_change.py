"""3-D transfers that change size and plane (issue 16): the cold start's direct second opinion
(esail.transfer.spatial.polish) returns the shortest extremal found, and the collocation started
from it agrees to 1e-4 on every row of docs/transfer.md's table."""

import math

import numpy as np
import pytest

from esail.constants import DAY, MM_S2
from esail.scales import HELIO
from esail.transfer.hamiltonian import thrust_scale_nd
from esail.transfer.spatial import direct, min_time_transfer_3d
from esail.transfer.spatial.boundary import OrbitArrival, OrbitDeparture
from esail.transfer.spatial.direct import DirectOptions3D, direct_transfer_3d
from esail.transfer.spatial.laws import spatial_law
from esail.transfer.spatial.orbits import circular_orbit, planet_orbit
from esail.transfer.spatial.polish import REFINE, polishable, seed_from_costates, seed_from_direct
from esail.transfer.spatial.shooting import SpatialProblem
from esail.constants import AU, DEG

pytestmark = pytest.mark.skipif(not direct.available(), reason="CasADi is not installed")

EARTH = planet_orbit("earth", circular=True)
EARTH_CIRCLE = circular_orbit(AU)
# arrival, circular?, the flight time of docs/transfer.md [days], the cross-check's nodes.
# The Mercury row spirals in over some three revolutions of a shrinking orbit: from its extremal
# the collocation on 201 nodes exceeds IPOPT's iteration cap (deterministically, session 4) and
# on 101 nodes too; on 301 nodes it converges in 21 iterations (session 6), so that row's mesh is
# 301 nodes (docs/transfer.md).
ROWS = {"venus-circle": ("venus", True, 294.84613, 201), "mercury-circle": ("mercury", True, 591.21263, 301),
        "venus": ("venus", False, 294.73055, 201), "mars-circle": ("mars", True, 520.78159, 201),
        "mars": ("mars", False, 462.02292, 201)}


def test_which_transfers_get_the_second_opinion():
    law, _ = spatial_law("refined", None, MM_S2)
    dep = OrbitDeparture(circular_orbit(AU))
    assert polishable(law, dep, OrbitArrival(planet_orbit("mars")))
    assert not polishable(law, dep, OrbitArrival(circular_orbit(1.524 * AU)))           # coplanar circles
    assert polishable(law, dep, OrbitArrival(circular_orbit(AU, 10 * DEG, 0.3)))     # a pure plane change (long ones)
    photon, _ = spatial_law("photon", None, MM_S2)
    assert not polishable(photon, dep, OrbitArrival(planet_orbit("mars")))


@pytest.mark.slow  # two collocations and two shootings: 1-2 min on two cores
def test_the_collocation_s_multipliers_seed_the_shorter_extremal():
    arr = planet_orbit("mars")
    law, _ = spatial_law("refined", None, MM_S2)
    prob = SpatialProblem(law, thrust_scale_nd(MM_S2, law.exponent, HELIO), OrbitDeparture(EARTH), OrbitArrival(arr))
    crude = direct_transfer_3d(EARTH, arr, MM_S2)             # the crude guess
    # refined as the second opinion does where the crude optimum's seeds fail (polish.REFINE)
    d = direct_transfer_3d(EARTH, arr, MM_S2, guess=crude,
                           options=DirectOptions3D(nodes=REFINE[0], max_iter=REFINE[1]))
    assert d.success and d.costates_nd.shape == (6, d.nodes - 1)
    z0 = seed_from_costates(prob, d)
    assert np.linalg.norm(z0[4:7]) == pytest.approx(1.0) and z0[4:7] @ d.direction[0] > 0
    from esail.transfer.spatial.solve import _try

    z = _try(prob, z0, "seed", [])
    assert z is not None
    assert math.exp(z[7]) * HELIO.time / DAY == pytest.approx(ROWS["mars"][2], abs=0.005)
    assert seed_from_direct(prob, d).shape == z0.shape


@pytest.mark.slow  # each row's cold start with its two collocations, then the 201-node cross-check: minutes
@pytest.mark.parametrize("row", list(ROWS))
def test_size_and_plane_changes_indirect_equals_direct(row):
    name, circ, tof, nodes = ROWS[row]
    arr = planet_orbit(name, circular=circ)
    ind = min_time_transfer_3d(EARTH, arr, MM_S2)
    assert ind.success, ind.message
    assert ind.tof_days == pytest.approx(tof, abs=0.005)
    d = direct_transfer_3d(EARTH, arr, MM_S2, guess=ind, options=DirectOptions3D(nodes=nodes))
    assert d.success, d.message
    assert d.tof == pytest.approx(ind.tof, rel=1e-4)


def test_a_short_or_very_long_plane_change_takes_no_second_opinion():
    """One revolution or less: the cold start and the collocation agree there (docs), so no IPOPT;
    many revolutions: beyond the collocations' meshes."""
    from types import SimpleNamespace

    from esail.transfer.spatial.polish import PLANE_CHANGE_PERIODS, PLANE_CHANGE_PERIODS_TOP, direct_polish

    law, _ = spatial_law("refined", None, MM_S2)
    dep, arr = OrbitDeparture(circular_orbit(AU)), OrbitArrival(circular_orbit(AU, 10 * DEG, 0.3))
    attempts = []
    short = SimpleNamespace(success=True, tof=0.99 * PLANE_CHANGE_PERIODS * dep.orbit.period, a_c=MM_S2)
    assert direct_polish(short, law, 1.0, "refined", None, dep, arr, None, attempts) is None and not attempts
    failed = SimpleNamespace(success=False, tof=math.nan, a_c=MM_S2)
    assert direct_polish(failed, law, 1.0, "refined", None, dep, arr, None, attempts) is None and not attempts
    # nor a spiral of many revolutions, which the collocations' meshes do not resolve
    long = SimpleNamespace(success=True, tof=1.01 * PLANE_CHANGE_PERIODS_TOP * dep.orbit.period, a_c=MM_S2)
    assert direct_polish(long, law, 1.0, "refined", None, dep, arr, None, attempts) is None and not attempts


@pytest.mark.slow  # the walk's cold start, five 201- and two 401-node collocations, the re-solves: 3-5 min
def test_a_long_plane_change_is_shortened_by_the_second_opinion():
    """1 au inclined 30 deg at 1 mm/s^2: the family walk's shortest crossing is 1083.23 days and the
    collocations from it and from the crude guess stay at 1083.29 and 1076.48; the collocation from
    another crossing (1184.38 days), refined on 401 nodes, seeds a verified 1055.32-day extremal,
    which the collocation on 401 nodes confirms (until session 13 the other crossings were dropped:
    1076.48 days)."""
    arr = circular_orbit(AU, 30 * DEG, 0.3)
    ind = min_time_transfer_3d(EARTH_CIRCLE, arr, MM_S2)
    assert ind.success and "refined" in ind.method and "the walk's crossing" in ind.method, ind.method
    cold = min(a.tof for a in ind.attempts if a.verified and not a.start.startswith("the collocation"))
    assert ind.tof < 0.98 * cold
    assert ind.tof_days == pytest.approx(1055.3165, abs=0.005)
    assert ind.residual < 1e-9 and ind.h_drift < 1e-8
    d = direct_transfer_3d(EARTH_CIRCLE, arr, MM_S2, guess=ind, options=DirectOptions3D(nodes=401))
    assert d.success and d.tof == pytest.approx(ind.tof, rel=1e-4)


def test_an_unconfirmed_shorter_collocation_is_said_in_the_message():
    from esail.transfer.results import Attempt
    from esail.transfer.spatial.polish import unconfirmed

    tof = 1864.5 * DAY
    att = [Attempt("collocation from the extremal", True, False, 0.0, 1864.49 * DAY, 0, "not shorter"),
           Attempt("collocation from the crude guess", True, False, 0.0, 1532.5 * DAY, 0, "shorter"),
           Attempt("collocation from the crude guess, refined on 401 nodes", True, False, 0.0, 1529.6 * DAY, 0, "")]
    note = unconfirmed(att, tof)
    assert "1529.60 days (18.0 % shorter)" in note and "local one" in note
    assert unconfirmed(att[:1], tof) == ""
    failed = [Attempt("collocation from the crude guess", False, False, math.inf, 1000 * DAY, 0, "failed")]
    assert unconfirmed(failed, tof) == ""


def test_a_refined_or_confirmed_collocation_is_not_called_unconfirmed():
    from esail.transfer.results import Attempt
    from esail.transfer.spatial.polish import unconfirmed

    coarse = Attempt("collocation from the crude guess", True, False, 0.0, 1104.33 * DAY, 0, "shorter")
    longer = Attempt("collocation from the crude guess, refined on 401 nodes", True, False, 0.0, 1160.15 * DAY, 0, "")
    assert "1104.33 days" in unconfirmed([coarse], 1159.53 * DAY)
    assert unconfirmed([coarse, longer], 1159.53 * DAY) == ""          # the refinement counts, not the coarse mesh
    fine = Attempt("collocation from the crude guess, refined on 401 nodes", True, False, 0.0, 1532.46 * DAY, 0, "")
    solved = Attempt("the collocation's optimum from the crude guess, refined (costates from its multipliers), "
                     "homotopy", True, True, 0.0, 1538.34 * DAY, 0, "verified")
    assert "1532.46 days" in unconfirmed([coarse, fine], 1538.34 * DAY)
    assert unconfirmed([coarse, fine, solved], 1538.34 * DAY) == ""    # an extremal was verified from it


@pytest.mark.slow  # eight phase-fixed continuations and a regula falsi over the phase: 30-90 s
def test_a_small_inclination_with_a_size_change_converges_through_the_phase_root():
    """1 au -> 1.524 au inclined 1 deg: the free-phase release from the eight phase-fixed extremals
    stalls (T(phase) is nearly flat); the root of the transversality condition over the phase does
    not. Its time lies above the coplanar one and below every phase-fixed one."""
    from esail.transfer import min_time_transfer

    res = min_time_transfer_3d(EARTH_CIRCLE, circular_orbit(1.524 * AU, 1 * DEG, 0.3), MM_S2)
    assert res.success, res.message
    assert "root of its transversality condition" in res.method
    fixed = [a.tof for a in res.attempts if a.start.endswith("(phase fixed)") and a.verified]
    planar = min_time_transfer(AU, 1.524 * AU, MM_S2)
    assert planar.tof < res.tof < min(fixed)
    assert res.residual < 1e-9 and res.h_drift < 1e-8


def test_the_second_opinion_takes_the_walk_s_nearest_other_crossings():
    """Up to OTHER_CROSSINGS of the other verified crossings, shortest first, each distinct (by more
    than SHORTER) from the returned one and from the last taken, none longer by OTHERS_SPAN."""
    from types import SimpleNamespace

    from esail.transfer.spatial.polish import OTHER_CROSSINGS, OTHERS_SPAN, SHORTER, _other_crossings

    class Fake:
        def split(self, z):
            return None, None, z[0], None

    T = 1000.0 * DAY / HELIO.time
    res = SimpleNamespace(success=True, tof=1000.0 * DAY)
    days = [1000.0 * (1 + SHORTER / 2), 1184.38, 1050.0, 1050.0 * (1 + SHORTER / 2), 1100.0, 1120.0, 1140.0,
            1000.0 * (1 + OTHERS_SPAN) + 1.0]
    others = [(Fake(), np.array([d / 1000.0 * T]), np.eye(3)) for d in days]
    got = [round(t / DAY, 6) for t, _ in _other_crossings(res, others)]
    assert got == [1050.0, 1100.0, 1120.0][:OTHER_CROSSINGS]
    assert _other_crossings(res, None) == [] and _other_crossings(SimpleNamespace(success=False, tof=math.nan),
                                                                  others) == []
