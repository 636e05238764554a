"""Minimum-time transfers: the published numbers (Quarta & Mengali 2016, Sec. 5), the checks of
a converged extremal, fixed final angles, bad input and non-convergence as a result."""

import math

import numpy as np
import pytest

from esail.constants import AU, DAY, DEG, MM_S2
from esail.errors import InputError
from esail.transfer import CircleLaw, eq49_flight_time, law_for, min_time_transfer, verify
from esail.transfer import SearchSettings
from esail.transfer.results import STATUS_NOT_CONVERGED, STATUS_TIME_LIMIT

FIXED_ANGLE_WORK = 2e5   # work units: the free problem converges, the fixed-angle continuation cannot

MARS = 1.524 * AU


@pytest.fixture(scope="module")
def em_low():
    return min_time_transfer(AU, MARS, 0.1 * MM_S2, "refined")


@pytest.fixture(scope="module")
def em_pair():
    return (min_time_transfer(AU, MARS, 1.0 * MM_S2, "refined"),
            min_time_transfer(AU, MARS, 1.0 * MM_S2, "classical"))


def test_mt2016_earth_mars_3281_days(em_low):
    assert em_low.success, em_low.message
    # "about 3281 days"; d, R at full precision shift it by up to 0.1% (docs/papers-notes.md)
    assert em_low.tof_days == pytest.approx(3281, rel=1e-3)
    assert em_low.coast_arcs == ()                     # a spiral without coasting (Fig. 16)
    printed = min_time_transfer(AU, MARS, 0.1 * MM_S2, CircleLaw(0.7477, 0.2523), guess=em_low)
    assert printed.tof_days == pytest.approx(3281, abs=0.5)   # MT's printed d, R: the printed digits


def test_mt2016_classical_about_1500_days_shorter(em_low):
    cl = min_time_transfer(AU, MARS, 0.1 * MM_S2, "classical", alpha_max=30 * DEG)
    assert cl.success, cl.message
    assert em_low.tof_days - cl.tof_days == pytest.approx(1500, abs=50)


def test_mt2016_refined_about_30_percent_slower_at_1_mm_s2(em_pair):
    ref, cla = em_pair
    assert ref.success and cla.success
    assert ref.tof / cla.tof - 1 == pytest.approx(0.30, abs=0.02)
    assert ref.tof_days == pytest.approx(518.73, abs=0.02)     # esail's value, regression


def test_mt2016_eq49_3204_and_3212_days():
    t_tan = eq49_flight_time(AU, MARS, 0.1 * MM_S2, gamma_bar=0.7891, alpha_bar=18.65 * DEG) / DAY
    t_rnd = eq49_flight_time(AU, MARS, 0.1 * MM_S2, gamma_bar=0.7891, alpha_bar=18.6 * DEG) / DAY
    assert t_tan == pytest.approx(3204, abs=0.5)
    assert t_rnd == pytest.approx(3212, abs=0.5)
    # inward: the same formula with |alpha_bar| (the paper's sign change)
    assert eq49_flight_time(MARS, AU, 0.1 * MM_S2, 0.7891, -18.65 * DEG) == pytest.approx(t_tan * DAY)


def test_h_is_constant_along_converged_extremals(em_low, em_pair):
    for res in (em_low, *em_pair):
        h = res.history.hamiltonian
        assert np.max(np.abs(h - 1.0)) < 1e-8          # H(t1) = 1 and H constant
        assert res.h_drift < 1e-8 and res.residual < 1e-8 and res.structure_ok
        assert verify(res)["success"]


def test_switching_structure_is_consistent_with_the_law(em_pair):
    for res in em_pair:
        h = res.history
        assert np.all(h.switching[h.tau > 0] > -1e-6)       # thrust on where the switching function > 0
        assert np.all(h.switching[h.tau == 0] < 1e-6)
        assert res.n_switches == len(res.arc_modes) - 1
        for a, b in res.coast_arcs:
            assert 0 < a < b <= res.tof
    ref, cla = em_pair
    assert ref.arc_modes == ("on", "off", "on")
    assert cla.arc_modes.count("off") == 1


def test_outputs_in_si(em_pair):
    res = em_pair[0]
    h = res.history
    assert h.r[0] == pytest.approx(AU) and h.r[-1] == pytest.approx(MARS, rel=1e-8)
    assert h.t[-1] == pytest.approx(res.tof)
    assert h.h[0] == pytest.approx(AU * h.v[0])
    assert res.revolutions == pytest.approx(h.theta[-1] / (2 * math.pi))
    s = res.summary()
    assert s["tof_days"] == pytest.approx(res.tof / DAY) and s["r1_au"] == pytest.approx(1.524)


@pytest.mark.parametrize("model,r1,expect_days", [("refined", 0.7, 294.71), ("classical", 0.6, 243.35)])
def test_inward_transfers(model, r1, expect_days):
    res = min_time_transfer(AU, r1 * AU, 1.0 * MM_S2, model)
    assert res.success, res.message
    assert res.tof_days == pytest.approx(expect_days, abs=0.05)     # esail's values (fastest found)
    assert res.history.r[-1] == pytest.approx(r1 * AU, rel=1e-8)


def test_fixed_final_angle_is_never_faster_than_free(em_pair):
    free = em_pair[0]
    goal = (free.theta_final + 0.03) % (2 * math.pi)
    res = min_time_transfer(AU, MARS, 1.0 * MM_S2, "refined", theta1=goal)
    assert res.success, res.message
    assert res.tof >= free.tof * (1 - 1e-9)
    assert (res.theta_final - goal) % (2 * math.pi) == pytest.approx(0.0, abs=1e-7) or \
        (res.theta_final - goal) % (2 * math.pi) == pytest.approx(2 * math.pi, abs=1e-7)
    assert np.max(np.abs(res.history.hamiltonian - 1.0)) < 1e-8
    assert res.lam0[1] != 0.0                                   # lam_theta no longer zero


@pytest.mark.slow
def test_goal_below_the_fold_takes_the_next_revolution(em_pair):
    # 0.2 rad short of the free angle is out of reach on this revolution (the family of
    # extremals folds about 0.05 rad below it): the solution sweeps theta1 + 360 deg
    free = em_pair[0]
    res = min_time_transfer(AU, MARS, 1.0 * MM_S2, "refined", theta1=(free.theta_final - 0.2) % (2 * math.pi))
    assert res.success, res.message
    assert res.theta_final == pytest.approx(free.theta_final - 0.2 + 2 * math.pi, abs=1e-7)
    assert res.tof > free.tof * 1.3
    assert any("out of reach" in a.note for a in res.attempts)
    if res.solver == "direct":      # a long structure the multi-arc shooting did not converge
        assert res.status == 3 and res.mesh_difference < 1e-3 and len(res.singular_arcs) >= 1


def test_unreachable_fixed_angle_is_a_result_not_an_exception(em_pair):
    # a work budget too small for the direct continuation: a reported failure with what was tried
    free = em_pair[0]
    res = min_time_transfer(AU, MARS, 1.0 * MM_S2, "refined", theta1=(free.theta_final + 2.5) % (2 * math.pi),
                            settings=SearchSettings(max_work=FIXED_ANGLE_WORK))
    assert not res.success and res.status in (1, 2)
    assert "fixed final angle" in res.message and math.isnan(res.tof)
    assert res.work == pytest.approx(FIXED_ANGLE_WORK, rel=0.5)


@pytest.mark.slow  # 100-135 s on two cores
def test_rendezvous_with_a_moving_target(em_pair):
    free = em_pair[0]
    n1 = math.sqrt(1.32712440018e20 / MARS**3)
    theta_t0 = (free.theta_final - n1 * free.tof + 0.02) % (2 * math.pi)
    res = min_time_transfer(AU, MARS, 1.0 * MM_S2, "refined", theta1=theta_t0, moving_target=True)
    assert res.success, res.message
    miss = (res.theta_final - theta_t0 - n1 * res.tof) % (2 * math.pi)
    assert min(miss, 2 * math.pi - miss) < 1e-7
    # transversality with a moving target: H(t1) - lam_theta n_T = 1
    h = res.history
    assert h.hamiltonian[-1] - h.lam_theta[-1] * n1 == pytest.approx(1.0, abs=1e-8)


@pytest.mark.parametrize("kwargs,match", [
    (dict(r0=AU, r1=AU, a_c=1e-3), "r1 = .*equals r0"),
    (dict(r0=-AU, r1=AU, a_c=1e-3), "r0 = "),
    (dict(r0=AU, r1=0.0, a_c=1e-3), "r1 = 0.0"),
    (dict(r0=AU, r1=MARS, a_c=0.0), "a_c = 0.0"),
    (dict(r0=AU, r1=MARS, a_c=-1e-3), "a_c = "),
    (dict(r0=AU, r1=math.nan, a_c=1e-3), "r1 = nan: must be finite"),
    (dict(r0=AU, r1=MARS, a_c=1e-3, model="classical", alpha_max=95 * DEG), "alpha_max"),
    (dict(r0=AU, r1=MARS, a_c=1e-3, model="classical", alpha_max=0.0), "alpha_max"),
    (dict(r0=AU, r1=MARS, a_c=1e-3, theta1=math.nan), "theta1 = nan"),
    (dict(r0=AU, r1=MARS, a_c=1e-3, theta1="north"), "theta1 = 'north'"),
    (dict(r0=AU, r1=MARS, a_c=1e-3, model="radial"), "model = 'radial'"),
    (dict(r0=AU, r1=MARS, a_c=1e-3, effort="max"), "effort = 'max'"),
])
def test_bad_input_raises_input_error(kwargs, match):
    with pytest.raises(InputError, match=match):
        min_time_transfer(**kwargs)


def test_non_convergence_is_a_result_not_an_exception():
    # a work budget of one integration: every stage stops at once, deterministically
    res = min_time_transfer(AU, MARS, 1.0 * MM_S2, "refined", settings=SearchSettings(max_work=1.0))
    assert not res.success and res.status == STATUS_NOT_CONVERGED
    assert "no start converged" in res.message and "best residual" in res.message
    assert math.isnan(res.tof) and res.history is None


def test_the_wall_clock_guard_is_a_result_that_says_so():
    res = min_time_transfer(AU, MARS, 1.0 * MM_S2, "refined", settings=SearchSettings(time_limit=0.0))
    assert not res.success and res.status == STATUS_TIME_LIMIT
    assert res.message.startswith("time limit: the wall-clock guard fired") and math.isnan(res.tof)


@pytest.mark.parametrize("kwargs,match", [(dict(max_work=0.0), "max_work = 0.0"),
                                          (dict(max_work=math.inf), "max_work = inf"),
                                          (dict(time_limit=-1.0), "time_limit = -1.0")])
def test_bad_budgets_raise_input_error(kwargs, match):
    with pytest.raises(InputError, match=match):
        min_time_transfer(AU, MARS, 1.0 * MM_S2, settings=SearchSettings(**kwargs))


def test_same_request_same_search():
    # the search is counted in work, not seconds: the same request repeats its path exactly,
    # however busy the machine (here the other searches of the suite run beside it, or not)
    a = min_time_transfer(AU, MARS, 1.0 * MM_S2, "classical")
    b = min_time_transfer(AU, MARS, 1.0 * MM_S2, "classical")
    assert a.success and a.method == b.method and a.work == b.work
    assert [x.start for x in a.attempts] == [x.start for x in b.attempts]
    assert a.tof == pytest.approx(b.tof, rel=1e-12)


def test_attempts_and_method_say_how_it_was_found(em_pair):
    ref = em_pair[0]
    assert ref.attempts and any(a.verified for a in ref.attempts)
    assert ref.method.startswith(("start", "continuation", "continued", "seeded"))
    again = min_time_transfer(AU, MARS, 1.05 * MM_S2, "refined", guess=ref)
    assert again.success and again.method.startswith("continued from the neighbour") or \
        any(a.start.startswith("continued") for a in again.attempts)
    assert again.tof < ref.tof


def test_law_for_accepts_thrust_model_instances():
    from esail.thrust import get_model

    law, a_c = law_for(get_model("classical", a_c=1e-3, alpha_max=20 * DEG))
    assert law.alpha_max == pytest.approx(20 * DEG) and a_c == 1e-3


@pytest.mark.parametrize("model,a_c_mm_s2", [("refined", 1.0), ("classical", 0.5)])
def test_inward_and_outward_times_are_equal_by_time_reversal(model, a_c_mm_s2, monkeypatch):
    # reversing time and mirroring the polar angle maps an r0 -> r1 transfer onto r1 -> r0 with the
    # same thrust set (symmetric in a_theta): the minimum times are equal. The inward one is
    # solved without the cold start's own time-reversal stage, so the two are independent
    import esail.transfer.starts as starts

    monkeypatch.setattr(starts, "time_reversed", lambda p, deadline: False)
    out = min_time_transfer(AU, MARS, a_c_mm_s2 * MM_S2, model, settings=SearchSettings(n_output=2))
    back = min_time_transfer(MARS, AU, a_c_mm_s2 * MM_S2, model, settings=SearchSettings(n_output=2))
    assert out.success and back.success
    assert not back.method.startswith("time-reversed")      # found independently of `out`
    assert back.tof == pytest.approx(out.tof, rel=1e-7)


def test_time_reversed_start_of_an_inward_transfer():
    # Earth -> 0.3 au, classical, 0.5 mm/s^2: the cold start's time-reversal stage, the mirrored
    # extremal of the outward problem 0.3 au -> Earth (run here as a stage: the cold start now
    # reaches this transfer earlier, by the smoothed spiral seed; see the next test)
    from esail.scales import HELIO
    from esail.transfer.hamiltonian import thrust_scale_nd
    from esail.transfer.search import Search
    from esail.transfer.starts import time_reversed
    from esail.transfer.work import WorkMeter

    law, _ = law_for("classical")
    st = SearchSettings()
    s = Search(law, law.name, 1.0, 0.3, thrust_scale_nd(0.5 * MM_S2, 1.0, HELIO), st,
               WorkMeter(st.max_work, st.time_limit))
    assert time_reversed(s, st.max_work)
    rev = next(a for a in s.attempts if a.start.startswith("time-reversed"))
    assert rev.iterations <= 5                          # the mapping is exact: a few iterations
    best = s.fastest()
    assert best.check.residual < 1e-8 and best.check.h_drift < 1e-8


def test_smoothed_seed_beats_the_time_reversed_extremal():
    # the same transfer from a cold start: the smoothed spiral seed (its first solve at a_c, on
    # a classical inward transfer under 5 revolutions) finds a verified extremal faster than
    # the time-reversed one (two local minima of the same problem)
    from esail.scales import HELIO
    from esail.transfer.hamiltonian import thrust_scale_nd
    from esail.transfer.search import Search
    from esail.transfer.starts import time_reversed
    from esail.transfer.work import WorkMeter

    res = min_time_transfer(AU, 0.3 * AU, 0.5 * MM_S2, "classical")
    assert res.success and res.method.startswith("smoothed spiral seed"), res.method
    assert res.residual < 1e-8 and res.h_drift < 1e-8
    law, _ = law_for("classical")
    st = SearchSettings()
    s = Search(law, law.name, 1.0, 0.3, thrust_scale_nd(0.5 * MM_S2, 1.0, HELIO), st,
               WorkMeter(st.max_work, st.time_limit))
    assert time_reversed(s, st.max_work)
    assert res.tof < s.fastest().tof * (1 - 1e-3)


def test_cold_start_of_a_long_inward_classical_spiral():
    # Earth -> 0.3 au, classical model, 1 mm/s^2: no spiral start converges there; the smoothed
    # spiral seed does (it reaches the extremal of the chain of final orbits, the stage that
    # found it before: tests/transfer/test_spiral_seed.py compares the two)
    res = min_time_transfer(AU, 0.3 * AU, 1.0 * MM_S2, "classical")
    assert res.success, res.message
    assert res.method.startswith("smoothed spiral seed"), res.method
    assert res.work < 1e5
    assert res.residual < 1e-8 and res.h_drift < 1e-8
    # the mirror problem 0.3 au -> Earth has the same minimum time (time reversal; the inward
    # search did not use its time-reversal stage here: the outward cold start fails)
    back = min_time_transfer(0.3 * AU, AU, 1.0 * MM_S2, "classical", settings=SearchSettings(n_output=2))
    assert back.success, back.message
    assert "time-reversed" not in res.method + back.method
    assert back.tof == pytest.approx(res.tof, rel=1e-7)


def _replay(res):
    """Integrate the state equations (MT Eqs. 11-14) under the returned controls (tau, cone
    angle, gamma interpolated between the samples): an independent check of the trajectory."""
    from scipy.integrate import solve_ivp

    from esail.constants import GM_SUN

    h = res.history
    law, _ = law_for(res.model)
    a_c = res.a_c * AU            # a_c (r_E / r): r_E = 1 au

    def rhs(t, y):
        r, _th, u, v = y
        tau, alpha, gamma = (np.interp(t, h.t, c) for c in (h.tau, h.alpha, h.gamma))
        a = a_c / r * tau * gamma
        return [u, v / r, v * v / r - GM_SUN / r**2 + a * math.cos(alpha), -u * v / r + a * math.sin(alpha)]

    y0 = [res.r0, 0.0, 0.0, math.sqrt(GM_SUN / res.r0)]
    return solve_ivp(rhs, (0.0, res.tof), y0, rtol=1e-10, atol=1e-12, max_step=res.tof / 400).y[:, -1]


@pytest.fixture(scope="module")
def singular_case(em_pair):
    # +1 rad: the lam_theta family of bang-off extremals ends (about +0.1 rad); the optimum has
    # a singular arc (primer on the thrust-off boundary, throttle strictly inside (0, 1))
    free = em_pair[0]
    return free, min_time_transfer(AU, MARS, 1.0 * MM_S2, "refined", theta1=(free.theta_final + 1.0) % (2 * math.pi))


@pytest.mark.slow  # the singular-arc case (its fixture 100 s, the three tests 250 s on two cores)
def test_fixed_angle_beyond_the_bang_off_family_has_a_singular_arc(singular_case):
    free, res = singular_case
    assert res.success, res.message
    assert res.solver == "indirect" and res.status == 0 and "singular arcs by multi-arc shooting" in res.method
    assert res.theta_final == pytest.approx(free.theta_final + 1.0, abs=1e-7)
    assert res.tof > free.tof
    assert "singular" in res.arc_modes and len(res.singular_arcs) >= 1
    h = res.history
    on_singular = np.zeros(len(h.t), dtype=bool)
    for a, b in res.singular_arcs:
        on_singular |= (h.t > a) & (h.t < b)
    assert np.all((h.tau[on_singular] > 0.0) & (h.tau[on_singular] < 1.0))
    # along a verified extremal: H constant through bang and singular arcs, the switching
    # function zero on the singular arc, the boundary conditions met
    assert np.max(np.abs(h.hamiltonian - 1.0)) < 1e-8
    assert np.max(np.abs(h.switching[on_singular])) < 1e-6
    assert res.residual < 1e-8 and res.structure_ok
    # the returned controls fly the returned trajectory to the circular final orbit
    y1 = _replay(res)
    v1 = math.sqrt(1.32712440018e20 / MARS)
    assert y1[0] == pytest.approx(MARS, rel=1e-3)
    assert y1[1] == pytest.approx(res.theta_final, abs=2e-3)
    assert abs(y1[2]) < 2e-3 * v1 and y1[3] == pytest.approx(v1, rel=2e-3)


@pytest.mark.slow  # the singular-arc case (its fixture 100 s, the three tests 250 s on two cores)
def test_singular_extremal_agrees_with_direct_collocation(singular_case):
    # the direct method knows nothing of singular arcs. Its fixed-angle NLP has local optima
    # (from the extremal as guess, meshes of 80-240 segments end at 573.9-583.4 days) and is
    # flat along the singular arc (throttle profiles that differ by O(1) cost under 1e-4 in
    # time), so the checks are: none is faster than the extremal, and the best matches it
    from esail.transfer import direct

    _, res = singular_case
    ds = [direct.direct_transfer(AU, MARS, 1.0 * MM_S2, "refined", segments=n, initial=res,
                                 theta1=res.theta_final,
                                 options=direct.DirectOptions(interpolate_controls=True)) for n in (80, 120, 160)]
    assert all(d.success for d in ds)
    assert min(d.tof for d in ds) >= res.tof * (1 - 1e-4)
    assert min(d.tof for d in ds) == pytest.approx(res.tof, rel=1e-4)


@pytest.mark.slow
def test_fixed_angle_minimum_time_grows_with_the_phase_lag(em_pair):
    free = em_pair[0]
    times = [min_time_transfer(AU, MARS, 1.0 * MM_S2, "refined",
                               theta1=(free.theta_final + d) % (2 * math.pi)).tof for d in (0.03, 0.2)]
    assert free.tof < times[0] < times[1]


@pytest.mark.slow  # the singular-arc case (its fixture 100 s, the three tests 250 s on two cores)
def test_direct_solution_is_returned_where_the_multi_arc_shooting_fails(singular_case, monkeypatch):
    # the last resort of the fixed-angle search, forced here by switching the multi-arc
    # shooting off: the 240-segment collocation, checked against the 80-segment one
    import esail.transfer.fixed_angle as fixed_angle

    free, ext = singular_case
    monkeypatch.setattr(fixed_angle, "singular_extremal", lambda *a, **k: False)
    res = min_time_transfer(AU, MARS, 1.0 * MM_S2, "refined", theta1=(free.theta_final + 1.0) % (2 * math.pi))
    assert res.success and res.status == 3 and res.solver == "direct", res.message
    assert res.mesh_difference < 1e-3 and len(res.singular_arcs) >= 1
    assert res.tof == pytest.approx(ext.tof, rel=2e-3)         # the direct method's ~0.1%
    assert res.tof >= ext.tof * (1 - 1e-4)
    assert res.theta_final == pytest.approx(ext.theta_final, abs=1e-7)
    assert np.max(np.abs(res.history.hamiltonian[1:-1] - 1.0)) < 0.05
    assert verify(res)["mesh_ok"] and verify(res)["h_ok"]
    y1 = _replay(res)
    assert y1[0] == pytest.approx(MARS, rel=2e-3)


@pytest.mark.slow
def test_rendezvous_with_a_singular_arc(em_pair):
    # a target 0.6 rad ahead of where the free transfer would meet it: a singular-arc extremal
    # meeting the moving target, with the moving-target transversality condition
    free = em_pair[0]
    n1 = math.sqrt(1.32712440018e20 / MARS**3)
    theta_t0 = (free.theta_final - n1 * free.tof + 0.6) % (2 * math.pi)
    res = min_time_transfer(AU, MARS, 1.0 * MM_S2, "refined", theta1=theta_t0, moving_target=True)
    assert res.success and res.solver == "indirect" and res.singular_arcs, res.message
    miss = (res.theta_final - theta_t0 - n1 * res.tof) % (2 * math.pi)
    assert min(miss, 2 * math.pi - miss) < 1e-7
    h = res.history
    assert h.hamiltonian[-1] - h.lam_theta[-1] * n1 == pytest.approx(1.0, abs=1e-8)
