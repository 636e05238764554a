"""Cold starts of the 3-D pure plane change (1 au circular -> 1 au circular inclined)."""

import math
import time

import numpy as np
import pytest

from esail.constants import AU, DEG, MM_S2
from esail.transfer.spatial import circular_orbit, min_time_transfer_3d
from esail.transfer.spatial.orbit_search import BUDGET_FACTOR, WalkSettings, plane_change_budget
from esail.transfer.spatial.solve import DEFAULT_MAX_WORK
from esail.transfer.spatial.symmetric import Midpoint, bisector_frame


def _solve(i_deg, a_mm):
    return min_time_transfer_3d(circular_orbit(AU), circular_orbit(AU, i_deg * DEG, 0.3), a_mm * MM_S2)


def test_bisector_frame_is_orthonormal_and_maps_planes():
    B = bisector_frame(10 * DEG, 0.3)
    assert np.allclose(B @ B.T, np.eye(3))
    for kind in ("antinode", "node"):
        A = Midpoint(kind, tuple(map(tuple, B))).mirror()
        z_dep = np.array([0.0, 0.0, 1.0])
        h_arr = circular_orbit(AU, 10 * DEG, 0.3).normal
        # the image of the departure plane is the arrival plane (normal up to sign)
        assert abs(abs(float((A @ z_dep) @ h_arr)) - 1.0) < 1e-12


@pytest.mark.parametrize("i_deg, a_mm, tof", [(10.0, 1.0, 366.89), (5.0, 1.0, 244.34)])
def test_plane_change_cold_start(i_deg, a_mm, tof):
    res = _solve(i_deg, a_mm)
    assert res.success, res.message
    assert abs(res.tof_days - tof) < 0.05


def _budget(i_deg, a_mm, departure_nu=None):
    from esail.scales import HELIO
    from esail.transfer.hamiltonian import thrust_scale_nd
    from esail.transfer.spatial.boundary import OrbitArrival, OrbitDeparture
    from esail.transfer.spatial.laws import spatial_law

    law, a_c = spatial_law("refined", None, a_mm * MM_S2)
    dep = OrbitDeparture(circular_orbit(AU), departure_nu)
    arr = OrbitArrival(circular_orbit(AU, i_deg * DEG, 0.3))
    return plane_change_budget(law, thrust_scale_nd(a_c, law.exponent, HELIO), dep, arr, DEFAULT_MAX_WORK)


def test_plane_change_budget_grows_with_edelbaum_revolutions():
    # 30 deg at 0.3 mm/s^2 (10.3 of Edelbaum's revolutions) keeps the base budget; 45 deg (15.4)
    # gets (15.4 / 11)^2 of it, 60 deg more, 90 deg the cap; a fixed departure phase is not a
    # plane change of free phases
    assert _budget(30, 0.3) == DEFAULT_MAX_WORK == _budget(90, 2.0)
    grown = [_budget(i, 0.3) / DEFAULT_MAX_WORK for i in (45, 60, 90)]
    assert grown[0] == pytest.approx((15.4 / 11.0) ** 2, rel=0.01)
    assert grown[0] < grown[1] < grown[2] == BUDGET_FACTOR
    assert _budget(90, 0.3, departure_nu=0.0) == DEFAULT_MAX_WORK


def test_family_shares_keep_the_halves_of_the_base_budget():
    from esail.transfer.spatial.orbit_search import _share

    reserve = WalkSettings().family_work
    # the base budget (twice the reserve or less): the first family half, the second the rest
    assert _share(2.0e7, 0, reserve) == 1.0e7 and _share(1.3e7, 1, reserve) == 1.3e7
    # a grown one: the first all but the reserve, the second at most twice the reserve
    assert _share(1.0e8, 0, reserve) == 9.0e7 and _share(7.0e7, 1, reserve) == 2.0e7


def test_explicit_max_work_is_kept_for_a_grown_plane_change():
    res = min_time_transfer_3d(circular_orbit(AU), circular_orbit(AU, 45 * DEG, 0.3), 0.3 * MM_S2, max_work=2e5)
    assert not res.success
    # the work is checked between propagations, so one solve's worth may pass the budget
    assert res.work < 2e5 + 5e5, res.work


GRID_I = (5, 10, 20, 30, 45, 60, 90)
GRID_A = (0.3, 0.5, 1.0, 2.0)


# each row is long (session 10, the rows two or three at a time on 2 cores: 0.3 mm/s^2 4783 s,
# 0.5 2986 s, 1 1300 s, 2 437 s; 90 deg at 0.3 alone 9.54e7 work units, 2086 s of CPU), so the hang
# guard is raised (a slow busy machine takes longer; what the solver does depends on its inputs only)
@pytest.mark.slow
@pytest.mark.hang_guard_s(6 * 3600)
@pytest.mark.parametrize("a_mm", GRID_A)
def test_plane_change_grid(a_mm):
    # every cell is solved and reported (stdout: with -s -n0 as it runs) before the checks
    tofs, failed = [], []
    for i_deg in GRID_I:
        cpu = time.process_time()
        res = _solve(i_deg, a_mm)
        cpu = time.process_time() - cpu
        cell = f"{res.tof_days:.2f} d, {res.work:.4g} units, {cpu:.0f} s CPU, {res.seconds:.0f} s wall: {res.message}"
        print(f"{i_deg} deg, {a_mm} mm/s^2: {cell}", flush=True)
        tofs.append(res.tof_days)
        if not res.success:
            failed.append(f"{i_deg} deg: {res.message}")
    assert not failed, f"{a_mm} mm/s^2: {failed}"
    assert all(b > a for a, b in zip(tofs, tofs[1:])), tofs


# The antinode walk of 45 deg at 0.3 mm/s^2 stalls here (steps collapsed, hops failed): its last
# two points (nu1, w = (q, lam_mid, ln tau, i)), as the walk reached them.
_STALL_NU = 32.58635698490385
_STALL_W = [1.0599355221162703, -0.9543674984681773, 0.005227487960189149, 0.056792874340874135,
            -0.27102647697283916, 0.9604664413130135, -0.00815093827415613, 0.026349767556962583,
            0.007917402999302606, 3.538747804066288, 0.559074091766888]


def _stall_walk(settings):
    from esail.scales import HELIO
    from esail.transfer.hamiltonian import thrust_scale_nd
    from esail.transfer.spatial import orbit_search as osr
    from esail.transfer.spatial.laws import spatial_law
    from esail.transfer.spatial.solve import relative_elements
    from esail.transfer.work import WorkMeter

    law, a_c = spatial_law("refined", None, 0.3 * MM_S2)
    a_nd = thrust_scale_nd(a_c, law.exponent, HELIO)
    arr = relative_elements(circular_orbit(AU), circular_orbit(AU, 45 * DEG, 0.3))[2]
    walk = osr._Walk(law, a_nd, arr, "antinode", WorkMeter(1e8, 600.0), settings, None, [])
    return walk, osr._point(walk, _STALL_NU, np.array(_STALL_W))


def test_detour_first_stage_smoothing_has_no_root_at_the_45_deg_stall():
    """The law smoothed with eps 1e-2 (the first stage's, the only one before the second stage
    was added) has no Newton root from the stalled point (16 iterations, the first stage's)."""
    from esail.transfer.spatial import orbit_search as osr
    from esail.transfer.spatial.shooting import newton_solve

    walk, cur = _stall_walk(WalkSettings())
    assert cur is not None
    eps = walk.settings.detour_eps[0]
    wide = osr.FreeInclination(walk.law.smoothed(eps), walk.a_nd, walk.arr, "antinode", cur.nu, walk.meter)
    assert not newton_solve(wide, cur.w, 1e-10, 2 * walk.settings.newton_iter)[0]


def test_detour_second_stage_passes_the_45_deg_stall_at_0_3_mm_s2():
    """With eps 1e-3 the smoothed law has a root there, and the sharp law converges from the
    smoothed walk's first point past the stall (the second stage with its first distance only, to
    keep the test short)."""
    from dataclasses import replace

    from esail.transfer.spatial import orbit_detour, orbit_search as osr

    walk, cur = _stall_walk(WalkSettings(sharpen_at=(0.01,)))
    c = osr._Cursor(cur, None, 1e-3)
    smooth = replace(walk, law=walk.law.smoothed(walk.settings.detour_eps[1]), found=[], crossings=False)
    assert orbit_detour._second_stage(walk, smooth, c, [])
    assert c.cur.nu > _STALL_NU and c.h == walk.settings.sharpen_step
    prob = osr.FreeInclination(walk.law, walk.a_nd, walk.arr, "antinode", c.cur.nu, walk.meter)
    assert np.max(np.abs(prob.evaluate(c.cur.w, False)[0])) < 1e-10


def test_smoothed_walk_crossing_is_sharpened_and_verified():
    """The smoothed walk's crossing (orbit_smooth_walk): from the 45-deg stall, walked on the law
    smoothed with eps 1e-3 past the 33-deg crossing, solved there on the smoothed law, eps down to
    1e-5, the sharp law solved and the root unfolded and verified on the full problem."""
    from dataclasses import replace

    from esail.scales import HELIO
    from esail.transfer.spatial import orbit_detour, orbit_search as osr, orbit_smooth_walk as osw
    from esail.transfer.spatial.boundary import OrbitArrival, OrbitDeparture
    from esail.transfer.spatial.orbits import Orbit
    from esail.transfer.spatial.shooting import SpatialProblem
    from esail.transfer.spatial.solve import relative_elements

    walk, cur = _stall_walk(WalkSettings())
    arr = relative_elements(circular_orbit(AU), circular_orbit(AU, 33 * DEG, 0.3))[2]
    full = SpatialProblem(walk.law, walk.a_nd, OrbitDeparture(Orbit(arr.a, 0.0)), OrbitArrival(arr), meter=walk.meter)
    walk = replace(walk, arr=arr, full=full)
    smooth = replace(walk, law=walk.law.smoothed(osw.WALK_EPS[0]), crossings=False)
    p = orbit_detour._smooth_start(smooth, osr._Cursor(cur, None, 1e-3))
    assert p is not None and p.w[10] < arr.i
    sc = osr._Cursor(p, None, 0.02, trail=[p])
    assert osr._advance(smooth, sc, _STALL_NU + 0.06, []) == "reached"
    a, b = next((a, b) for a, b in zip(sc.trail, sc.trail[1:]) if a.w[10] < arr.i <= b.w[10])
    f = (arr.i - a.w[10]) / (b.w[10] - a.w[10])     # the guess: linear between the two points
    attempts = []
    assert osw.sharp_crossing(walk, smooth, a.nu + f * (b.nu - a.nu), a.w + f * (b.w - a.w), attempts), attempts
    t1, _label, z = walk.found[0]
    assert attempts[-1].verified and a.nu < z[-1] < b.nu + 0.01
    # the flight time between the smoothed points' (the family's time grows with its inclination here)
    assert 2.0 * math.exp(a.w[9]) < t1 < 2.0 * math.exp(b.w[9]), (t1 * HELIO.time / 86400.0)


@pytest.mark.parametrize("gain, smoothed, ends", [(0.02, True, "done"), (0.2, False, "done"),
                                                 (0.02, True, "stopped at a crossing")])
def test_crawling_detours_hand_the_walk_to_the_smoothed_law(monkeypatch, gain, smoothed, ends):
    """past_kinks: detours that each get less than CRAWL on, CRAWL_DETOURS in a row, hand the walk
    to the smoothed law; detours that get further keep the sharp walk (up to the detour limit),
    then the arclength ("stalled"); a smoothed walk stopped at a crossing it could not solve, with
    none found, goes back to the sharp arclength too."""
    from types import SimpleNamespace

    from esail.transfer.spatial import orbit_detour, orbit_search as osr, orbit_smooth_walk as osw

    calls = {"detours": 0, "smoothed": []}

    def detour(walk, c, attempts):
        calls["detours"] += 1
        c.cur = SimpleNamespace(nu=c.cur.nu + 0.01)
        return True

    def advance(walk, c, nu_b, attempts):       # the sharp walk stalls again, gain past the stall
        c.cur = SimpleNamespace(nu=c.cur.nu + gain - 0.01)
        return "stalled"

    monkeypatch.setattr(orbit_detour, "smoothed_detour", detour)
    monkeypatch.setattr(osr, "_advance", advance)
    monkeypatch.setattr(osw, "smoothed_walk", lambda walk, c, attempts, eps: calls["smoothed"].append(eps)
                        or f"on the law smoothed: {ends}")
    walk = SimpleNamespace(settings=WalkSettings(), found=[])
    why = osw.past_kinks(walk, osr._Cursor(SimpleNamespace(nu=45.0), None, 1e-3), 100.0, [])
    if smoothed:
        assert calls["detours"] == osw.CRAWL_DETOURS and calls["smoothed"] == [osw.WALK_EPS[0]]
        assert why.endswith("done") if ends == "done" else why == "stalled"
    else:
        assert calls["detours"] == WalkSettings().detours and not calls["smoothed"] and why == "stalled"
