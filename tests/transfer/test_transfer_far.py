"""Outward transfers beyond the bang-off family (Earth to 2 au at 1 mm/s^2): the free-angle
optimum has a singular arc, found by the structure continuation of esail.transfer.singular."""

import math

import numpy as np
import pytest

from esail.constants import AU, GM_SUN, MM_S2
from esail.transfer import SearchSettings, min_time_transfer
from esail.transfer.singular import SINGULAR
from esail.transfer.structures import insert_arc

R1 = 2.0 * AU


@pytest.fixture(scope="module")
def far():
    return min_time_transfer(AU, R1, 1.0 * MM_S2, "refined")


def _assert_collocation_agrees(res, segments):
    """Direct collocation started from the returned extremal ends at the same minimum time (0.1%)."""
    from esail.transfer import direct

    d = direct.direct_transfer(res.r0, res.r1, res.a_c, res.model, segments=segments, initial=res)
    assert d.success and d.tof == pytest.approx(res.tof, rel=1e-3)


def test_far_outward_cold_start_has_a_singular_arc(far):
    res = far
    assert res.success and res.status == 0 and res.solver == "indirect", res.message
    assert "singular-arc continuation" in res.method
    assert res.arc_modes == ("on", "off", "singular", "on")
    assert len(res.singular_arcs) == 1
    h = res.history
    a, b = res.singular_arcs[0]
    inner = (h.t > a) & (h.t < b)
    assert np.all((h.tau[inner] > 0.0) & (h.tau[inner] < 1.0))
    assert np.max(np.abs(h.switching[inner])) < 1e-6
    assert np.max(np.abs(h.hamiltonian - 1.0)) < 1e-8 and res.residual < 1e-8 and res.structure_ok
    # slower than the farthest bang-off transfer (1.69 au, 627.6 days); the trajectory
    # overshoots r1 (to 2.37 au) and falls back to it on the final thrust arc
    assert res.tof_days > 627.6
    assert np.max(h.r) > 1.05 * R1


def test_far_outward_trajectory_replays_to_the_circular_orbit(far):
    from scipy.integrate import solve_ivp

    res = far
    h = res.history
    a_c = res.a_c * AU

    def rhs(t, y):
        r, _th, u, v = y
        tau, alpha, gamma = (np.interp(t, h.t, c) for c in (h.tau, h.alpha, h.gamma))
        acc = a_c / r * tau * gamma
        return [u, v / r, v * v / r - GM_SUN / r ** 2 + acc * math.cos(alpha), -u * v / r + acc * math.sin(alpha)]

    y1 = solve_ivp(rhs, (0.0, res.tof), [AU, 0.0, 0.0, math.sqrt(GM_SUN / AU)], rtol=1e-10, atol=1e-12,
                   max_step=res.tof / 600).y[:, -1]
    v1 = math.sqrt(GM_SUN / R1)
    # linear interpolation of the controls between 1001 samples: O(1e-3)
    assert y1[0] == pytest.approx(R1, rel=2e-3)
    assert abs(y1[2]) < 3e-3 * v1 and y1[3] == pytest.approx(v1, rel=3e-3)


def test_far_outward_agrees_with_direct_collocation(far):
    # free midpoint controls resolve the switches; from the extremal the NLP ends at its own
    # optimum (the spiral guess ends at a slower local optimum: 842.2 days on 120 segments)
    from esail.transfer import direct

    d = direct.direct_transfer(AU, R1, 1.0 * MM_S2, "refined", segments=160, initial=far)
    assert d.success
    assert d.tof == pytest.approx(far.tof, rel=1e-3)


@pytest.mark.slow
def test_fixed_angle_from_a_free_optimum_with_a_singular_arc(far):
    # +0.5 rad: the direct search continued in the goal from the free multi-arc extremal, then
    # the multi-arc shooting on its structure (861.75 days here, an initial coast added)
    from esail.transfer import direct

    res = min_time_transfer(AU, R1, 1.0 * MM_S2, "refined", theta1=(far.theta_final + 0.5) % (2 * math.pi))
    assert res.success and res.status == 0 and res.solver == "indirect", res.message
    assert res.theta_final == pytest.approx(far.theta_final + 0.5, abs=1e-7)
    assert res.tof > far.tof and "singular" in res.arc_modes
    assert res.residual < 1e-8 and res.h_drift < 1e-8 and res.structure_ok
    # the fixed-angle NLP has slower local optima (120 and 160 segments end 1.6-2.3% slower
    # from the extremal): none is faster, and the best matches it
    ds = [direct.direct_transfer(AU, R1, 1.0 * MM_S2, "refined", segments=n, initial=res,
                                 theta1=res.theta_final,
                                 options=direct.DirectOptions(interpolate_controls=True)) for n in (80, 120)]
    assert all(d.success for d in ds)
    assert min(d.tof for d in ds) >= res.tof * (1 - 1e-4)
    assert min(d.tof for d in ds) == pytest.approx(res.tof, rel=1e-4)


def test_a_neighbour_with_a_singular_arc_seeds_the_next_radius(far):
    # the free-angle multi-arc extremal passes its structure on, so a sweep over r1 continues
    # it instead of cold-starting every point (2.2 au: 0.6 s against 4.6 s here)
    from esail.transfer.targets import transfer_point

    seed = far.seed
    assert seed is not None and seed.structure == (1, 0, SINGULAR, 1) and len(seed.z) == 4 + 3
    near = min_time_transfer(AU, 2.2 * AU, 1.0 * MM_S2, "refined", guess=far)
    assert near.success and near.status == 0, near.message
    assert near.method.startswith("structure continuation from the neighbour r1 = 2 au")
    assert near.arc_modes == ("on", "off", "singular", "on")
    cold = min_time_transfer(AU, 2.2 * AU, 1.0 * MM_S2, "refined")
    assert cold.success and "singular-arc continuation" in cold.method
    assert near.tof == pytest.approx(cold.tof, rel=1e-8)
    # the same radius again (a study recomputing a point's trajectory), and through the sweep target
    again = min_time_transfer(AU, R1, 1.0 * MM_S2, "refined", guess=seed, effort="quick")
    assert again.success and again.tof == pytest.approx(far.tof, rel=1e-10)
    pt = transfer_point(2.2 * AU, 1.0 * MM_S2, guess=seed)
    assert pt.success and pt.outputs["n_singular_arcs"] == 1
    assert pt.outputs["tof"] == pytest.approx(cold.tof, rel=1e-8)
    assert pt.carry.structure is not None
    # another a_c: skipped (the continuation runs in r1 only); the cold start answers
    other = min_time_transfer(AU, R1, 0.9 * MM_S2, "refined", guess=seed, effort="quick")
    assert any(a.note.startswith("skipped: the structure continuation") for a in other.attempts)


def test_insert_arc():
    S = SINGULAR
    assert insert_arc([1, 0, 1], [2, 5], 10, 1, S, 3, 4) == ([1, 0, S, 0, 1], [2, 3, 4, 5])
    assert insert_arc([1, 0, 1], [2, 5], 10, 1, S, 2, 3) == ([1, S, 0, 1], [2, 3, 5])
    assert insert_arc([1, 0, 1], [2, 5], 10, 1, S, 4, 5) == ([1, 0, S, 1], [2, 4, 5])
    # next to a neighbour of the same mode: their junction moves
    assert insert_arc([1, 0, S, 1], [2, 3, 5], 10, 2, 0, 2.5, 3.5) == ([1, 0, S, 1], [2, 3.5, 5])
    assert insert_arc([1, S, 1], [2, 5], 10, 1, 0, 4, 5.5) == ([1, S, 0, 1], [2, 4, 5])


@pytest.mark.slow
@pytest.mark.parametrize("model,r1_au,structure", [
    # Jupiter's orbit: past two structure changes (the coast shrinks to nothing at ~2.6 au, and
    # a coast is born at the end of the singular arc at 2.713 au)
    ("refined", 5.2, ("on", "singular", "off", "on")),
    # the classical law: the singular arc lies on the boundary of the clipped mode
    ("classical", 2.5, ("clipped+", "off", "singular", "clipped+")),
])
def test_far_outward_singular_structures(model, r1_au, structure):
    res = min_time_transfer(AU, r1_au * AU, 1.0 * MM_S2, model)
    assert res.success and res.status == 0, res.message
    assert res.arc_modes == structure
    assert res.residual < 1e-8 and res.h_drift < 1e-8 and res.structure_ok
    _assert_collocation_agrees(res, 160)


def test_grazing_rate_flags_the_end_of_the_bang_off_family():
    # the switch back to thrust becomes tangential (d phi/dt -> 0) as r1 -> 1.6955 au, where
    # the family ends and a singular arc is born; at Earth-Mars it is an ordinary switch
    from esail.transfer.structures import grazing_rate
    from esail.transfer.verify import check_extremal as _check
    from esail.transfer.shooting import ShootingProblem
    from esail.transfer.hamiltonian import law_for, thrust_scale_nd
    from esail.scales import HELIO

    law, _ = law_for("refined")
    a = thrust_scale_nd(1.0 * MM_S2, law.exponent, HELIO)
    rates = []
    for r1_au in (1.524, 1.69):
        res = min_time_transfer(AU, r1_au * AU, 1.0 * MM_S2, "refined")
        assert res.success and res.arc_modes == ("on", "off", "on")
        sp = ShootingProblem(law, a, 1.0, r1_au * AU / HELIO.length, None, 0.0, 1e-12)
        z = np.array(res.seed.z[:3])
        rates.append(grazing_rate(law, a, _check(sp, z).extremal, sp.t1(z)))
    assert rates[0] > 0.05 > 0.01 > rates[1]


@pytest.mark.slow
def test_long_classical_inward_spiral_by_the_smoothed_seed():
    # Earth to 0.3 au at 0.2 mm/s^2 (classical), 11 revolutions: the chain of final orbits lost
    # the followed family near 0.39 au and needed the collocation's steps (6.1e6 work units); the
    # smoothed spiral seed reaches the same extremal directly (issue 18, docs/design.md)
    res = min_time_transfer(AU, 0.3 * AU, 0.2 * MM_S2, "classical")
    assert res.success and res.status == 0, res.message
    assert res.method.startswith("smoothed spiral seed"), res.method
    assert res.work < 1e6
    _assert_collocation_agrees(res, 240)


@pytest.mark.slow
def test_longest_classical_inward_spiral_within_the_default_budget():
    # Earth to 0.3 au at 0.1 mm/s^2 (classical), 22 revolutions, the longest cold start of the
    # surveys: the chain of final orbits met a fold of the followed family every few percent of r1
    # and took 2.27e7 work units, which set the default budget (docs/design.md, "Determinism");
    # the smoothed spiral seed now takes about 7e5 (issue 18)
    res = min_time_transfer(AU, 0.3 * AU, 0.1 * MM_S2, "classical")
    assert res.success and res.status == 0, res.message
    assert res.method.startswith("smoothed spiral seed"), res.method
    assert res.work < 2e6
    assert res.revolutions > 10 and res.arc_modes.count("off") >= 5
    assert res.h_drift < 1e-8 and res.structure_ok
    _assert_collocation_agrees(res, 320)


@pytest.mark.slow
def test_ten_au_cold_start():
    # a 26-year transfer: the starts get a share of the budget, so the chain and the structure
    # continuation run (before, three starts used the whole 60 s)
    res = min_time_transfer(AU, 10.0 * AU, 1.0 * MM_S2, "refined")
    assert res.success and res.status == 0, res.message
    assert res.arc_modes == ("on", "singular", "off", "on")
    # 160 segments (60 days each) end 0.6% slower; 240 agree to 1e-6
    _assert_collocation_agrees(res, 240)


def test_a_slower_machine_takes_the_same_path(far, monkeypatch):
    # the search is counted in work, not seconds: with a clock running 40 times faster (as on a
    # machine 40 times slower; the 12-s cold start reads as 8 minutes, which the wall-clock stage
    # shares of before cut short) every stage runs as before and returns the same extremal
    import time

    from esail.transfer import work

    real = time.perf_counter
    t0 = real()
    monkeypatch.setattr(work.time, "perf_counter", lambda: t0 + 40.0 * (real() - t0))
    slow = min_time_transfer(AU, R1, 1.0 * MM_S2, "refined", settings=SearchSettings(time_limit=1e5))
    assert slow.success and slow.method == far.method and slow.arc_modes == far.arc_modes
    assert [a.start for a in slow.attempts] == [a.start for a in far.attempts]
    assert slow.work == far.work and slow.tof == pytest.approx(far.tof, rel=1e-12)


def test_the_guard_cuts_a_search_short_and_says_so(monkeypatch):
    import time

    from esail.transfer import work
    from esail.transfer.results import STATUS_TIME_LIMIT

    real = time.perf_counter
    t0 = real()
    monkeypatch.setattr(work.time, "perf_counter", lambda: t0 + 1e4 * (real() - t0))
    res = min_time_transfer(AU, R1, 1.0 * MM_S2, "refined", settings=SearchSettings(time_limit=60.0))
    assert not res.success and res.status == STATUS_TIME_LIMIT
    assert "wall-clock guard fired" in res.message and "raise time_limit" in res.message
