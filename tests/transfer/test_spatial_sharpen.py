"""The multi-arc sharpening of a smoothed 3-D extremal (issue 17: Earth-Bennu at 1 mm/s^2, whose
smoothed free-phase extremal coasts along the edge of the switching surface)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from esail.constants import DAY, MM_S2
from esail.scales import HELIO
from esail.transfer.spatial.boundary import OrbitArrival
from esail.transfer.spatial.homotopy import EPS_MIN, light_accept, newton_lm
from esail.transfer.spatial.kernels import primer_angle
from esail.transfer.spatial.laws import spatial_law
from esail.transfer.spatial.missions import body_transfer
from esail.transfer.spatial.orbits import Orbit
from esail.transfer.spatial.rendezvous import HyperbolicDeparture
from esail.transfer.spatial.sharpen import (SIGN_TOL, MultiArcSharp, SharpenStatus, check_structure, sharpen, sigma,
                                            structure_of)
from esail.transfer.spatial.shooting import SpatialProblem, newton_solve
from esail.transfer.spatial.verify import accept
from esail.transfer.work import WorkMeter


#: The end of the free-phase stage of Earth-Bennu at 1 mm/s^2 (the departure in its own frame,
#: Bennu's osculating orbit) on two dates: the departure's x and y velocity [m/s], Bennu's
#: inclination, node and perihelion argument [rad], and a start for the smoothed law (the
#: search's smoothed solution, 8 digits).
_BENNU = {
    "2031-07-02": (152089976734.25272, 24.120099113018554, 29281.716628444956, 0.052702315022594926,
                   1.4400594783869678, 1.1562645357459602,
                   [0.14338395, 0.31198007, -2.7999081, 0.12794091, -0.55393869, -0.82266825, 1.5496825, -4.8147772]),
    "2032-07-02": (152098442688.6389, 34.718818197169306, 29295.98320662531, 0.05269819281506272,
                   1.4284817442650652, 1.1555446832470577,
                   [0.11246838, 0.30104422, -2.8120973, 0.11686303, -0.59448554, -0.79556896, 1.5478353, -4.8109433]),
}


def _bennu_free_phase(date: str = "2031-07-02") -> tuple[SpatialProblem, SpatialProblem, np.ndarray]:
    """The sharp and the smoothed (EPS_MIN) problem of :data:`_BENNU`'s date, and the smoothed
    solution by Newton from the start given."""
    x, vx, vy, incl, raan, argp, start = _BENNU[date]
    law, _ = spatial_law("refined", None, 1.0 * MM_S2)
    dep = HyperbolicDeparture((x, 0.0, 0.0), (vx, vy, 0.0), 0.0, label="earth")
    arr = OrbitArrival(Orbit(168505699049.4525, 0.10187253812082053, incl, raan, argp))
    prob = SpatialProblem(law, 0.16863168904843095, dep, arr, meter=WorkMeter(1e8, 1e6))
    smooth = replace(prob, law=law.smoothed(EPS_MIN))
    ok, z, _norm, _it = newton_solve(smooth, np.array(start), 1e-10, 20)
    assert ok
    return prob, smooth, z


def test_sigma_is_positive_exactly_where_the_sharp_law_thrusts() -> None:
    law, _ = spatial_law("refined", None, 1.0 * MM_S2)
    rng = np.random.default_rng(3)
    ys = rng.normal(size=(200, 12))
    ys[:, :3] += np.array([1.0, 0.0, 0.0])
    s = sigma(law, ys)
    on = [law.mode_index(primer_angle(y)) == 0 for y in ys]
    far = np.abs(s) > 1e-9
    assert np.array_equal((s > 0.0)[far], np.array(on)[far])
    assert law.modes[0].kind == "axial" and law.modes[1].kind == "off"


def test_sigma_refuses_a_law_without_one_coast() -> None:
    law, _ = spatial_law("classical", None, 1.0 * MM_S2)
    with pytest.raises(ValueError, match="one thrust mode and a coast"):
        sigma(law, np.ones(12))


def test_bennu_grazing_coast_is_sharpened_by_its_switch_times() -> None:
    """The sharp single shooting does not converge from the smoothed extremal (Newton, then LM:
    before this sharpening the search stopped here); the multi-arc problem, its two switch times as
    unknowns, converges, keeps the switching function's sign on every arc, and the single shooting
    with events accepts its unknowns."""
    prob, smooth, z = _bennu_free_phase()
    z_old, ok, _norm, _it = newton_lm(prob, z)
    assert not (ok and light_accept(prob, z_old)[0])
    res = sharpen(prob, smooth, z)
    assert res.success and res.status == SharpenStatus.OK, res.message
    assert [prob.law.modes[m].kind for m in res.structure.modes] == ["axial", "off", "axial"]
    assert 0.3 < res.structure.fractions[0] < 0.4 and 0.5 < res.structure.fractions[1] < 0.6
    assert res.sign_error <= SIGN_TOL and res.h_drift < 1e-9
    assert accept(prob, res.z) == (True, "verified")
    ex = prob.evaluate(res.z, jacobian=False)[2]       # the events find the structure's switches
    t1 = math.exp(res.z[6])
    assert np.allclose(np.array(ex.switch_t) / t1, res.structure.fractions, atol=1e-8)
    # the coast grazes the switching surface: sigma comes within 1e-4 of zero inside it
    problem = MultiArcSharp(prob, res.structure.modes)
    ta, tb, _ya, _yb, dense = problem.arcs(np.concatenate([res.z, res.structure.fractions]), dense=True)[1]
    s = sigma(prob.law, dense(np.linspace(ta, tb, 200)[1:-1])[:, :12])
    assert np.all(s < 0.0) and np.max(s) > -1e-4
    assert 270.0 < t1 * HELIO.time / DAY < 280.0


def test_a_structure_with_a_wrong_sign_is_seen_by_the_check() -> None:
    """The smoothed extremal posed with its coast begun at 0.2 of the flight instead of 0.36: the
    check sees sigma positive (the sharp law thrusting) on that coast; with the switches where
    sigma changes sign it sees none."""
    prob, smooth, z = _bennu_free_phase()
    problem = MultiArcSharp(prob, (0, 1, 0))
    _res, _drift, wrong = check_structure(problem, np.concatenate([z, [0.2, 0.56]]))
    assert wrong > 1e-3
    st = structure_of(prob, smooth, z)
    _res, _drift, wrong = check_structure(problem, np.concatenate([z, st.fractions]))
    assert wrong < 1e-3       # not converged yet: only near the switches can the sign be wrong


def test_bennu_chattering_coast_entry_is_refined_but_not_followed_by_the_single_shooting() -> None:
    """On 2032-07-02 the smoothed structure (thrust-coast-thrust) converges with sigma of the wrong
    sign by 3.8e-6 at the coast's entry; read again from the signs, each round adds a coast and a
    thrust arc there, each with a smaller wrong sign (a chattering entry to the grazing coast), to
    within SIGN_TOL. The events of the single shooting do not reproduce so many short arcs, so the
    result is not handed on as a single-shooting root."""
    prob, smooth, z = _bennu_free_phase("2032-07-02")
    res = sharpen(prob, smooth, z)
    assert res.success, res.message
    assert "structure change" in res.message
    assert len(res.structure.modes) >= 5 and res.sign_error <= SIGN_TOL
    first = res.structure.fractions
    assert 0.35 < first[0] < first[-2] < 0.37 and 0.55 < first[-1] < 0.57      # the added arcs at the entry
    assert not light_accept(prob, res.z)[0]


@pytest.mark.slow
def test_bennu_at_1_mm_s2_on_2031_07_02_converges_and_agrees_with_the_direct_method() -> None:
    """Before the sharpening this date did not converge (the smoothed free-phase march reached its
    end, the sharp law did not); the rendezvous found (measured: 398.26 days) is what the 3-D
    collocation started from it finds too (201 nodes: measured 1.4e-8 relative)."""
    res = body_transfer("earth", "bennu", "2031-07-02", 1.0 * MM_S2)
    assert res.success, res.message
    assert any("multi-arc sharpening" in a.note and a.verified for a in res.transfer.attempts)
    assert 300.0 < res.tof / DAY < 500.0
    assert np.linalg.norm(res.transfer.history.position[-1] - res.target_state[:3]) < 1e3
    assert math.isclose(_direct_tof(res, "bennu", "2031-07-02", 201), res.tof, rel_tol=1e-4)


def _direct_tof(res, target: str, date: str, nodes: int) -> float:
    """The flight time [s] of the 3-D collocation started from the rendezvous ``res``."""
    from esail.bodies import BodyTrajectory, get_body
    from esail.transfer.spatial.boundary import StateDeparture, TargetArrival
    from esail.transfer.spatial.direct import DirectOptions3D, direct_transfer_3d
    from esail.transfer.spatial.missions import _Spanned, departure_epoch

    epoch = departure_epoch(date)
    x0 = BodyTrajectory("earth", epoch).state_si(0.0)
    dep = StateDeparture(tuple(x0[:3]), tuple(x0[3:]))
    arr = TargetArrival(_Spanned(BodyTrajectory(get_body(target), epoch)), target)
    d = direct_transfer_3d(dep, arr, res.transfer.a_c, guess=res.transfer, options=DirectOptions3D(nodes=nodes))
    assert d.success, d.message
    return d.tof


@pytest.mark.slow
def test_bennu_at_1_mm_s2_on_2032_07_02_converges() -> None:
    """Before session 8: not converged. The free-phase stage still stalls (its multi-arc structure
    chatters, see above) and the stand-in starts where it stalled. With the stand-in on the orbit
    0.99 of the march's way (0.49 of the way to Bennu's, where its unknowns were solved), the
    phase stage's smoothed rest had to start at eps = EPS_WORK_MIN; on the orbit 0.49 of the way
    the phase stage converges as it is (measured: 508.17 days both ways)."""
    res = body_transfer("earth", "bennu", "2032-07-02", 1.0 * MM_S2)
    assert res.success, res.message
    assert any("orbit reached 0.49 of the way" in a.start for a in res.transfer.attempts)
    assert any(a.start.startswith("target's phase moved") and a.verified for a in res.transfer.attempts)
    assert 400.0 < res.tof / DAY < 600.0
    assert np.linalg.norm(res.transfer.history.position[-1] - res.target_state[:3]) < 1e3


@pytest.mark.slow
@pytest.mark.parametrize("date,low,high", [
    ("2001-02-04", 900.0, 1000.0),       # measured: 958.26 days, a 31.85-day wait (the third cold start)
    ("2031-01-01", 950.0, 1100.0),       # measured: 1005.35 days, a 39.84-day wait (the long way round: 2116.85)
    ("2033-01-01", 950.0, 1100.0),       # measured: 988.26 days, a 74.60-day wait (the long way round: 2055.44)
])
def test_a_cold_start_longer_than_waiting_runs_again_with_another_free_phase_orbit(date: str, low: float,
                                                                                  high: float) -> None:
    """Earth-Mars at 0.5 mm/s^2: the first cold start takes Mars the long way round, longer than
    the free-phase time plus a synodic period (before session 8 that extremal was returned,
    flagged local; on 2001-02-04 the first cold start failed); the cold starts with the
    free-phase orbit all and a quarter of the way find the slipped departure."""
    res = body_transfer("earth", "mars", date, 0.5 * MM_S2)
    assert res.success, res.message
    again = [a.start for a in res.transfer.attempts if a.start.startswith("cold start again")]
    assert again and "longer than waiting" in again[0]
    assert low < res.tof / DAY < high and "local extremal" not in res.message
    assert np.linalg.norm(res.transfer.history.position[-1] - res.target_state[:3]) < 1e3


@pytest.mark.slow
def test_the_stand_in_starts_on_the_orbit_its_unknowns_were_solved_on() -> None:
    """Bennu at 1 mm/s^2 on 2033-07-02: the free-phase march towards the orbit half way to Bennu's
    stalls at 0.99 of its way (0.50 of the way to Bennu's orbit). The stand-in used to start on the
    orbit 0.99 of the way with the unknowns of 0.50, and the first cold start failed (the second,
    with the free-phase orbit all the way, gave 609.51 days); on the orbit its unknowns were solved
    on, the first cold start converges to the same extremal."""
    res = body_transfer("earth", "bennu", "2033-07-02", 1.0 * MM_S2)
    assert res.success, res.message
    assert any("orbit reached 0.50 of the way" in a.start for a in res.transfer.attempts)
    assert not any(a.start.startswith("cold start again") for a in res.transfer.attempts)
    assert 600.0 < res.tof / DAY < 620.0


@pytest.mark.slow
@pytest.mark.parametrize("date", ["2031-01-01", "2032-01-01"])
def test_mercury_at_1_mm_s2_converges_on_the_second_cold_start(date: str) -> None:
    """Before: not converged. The cold start with the free-phase orbit half way to Mercury's fails
    (the stand-in's deformation into the body folds); the second, with the free-phase orbit all the
    way, converges (measured: 596.93 and 664.60 days)."""
    res = body_transfer("earth", "mercury", date, 1.0 * MM_S2)
    assert res.success, res.message
    assert any(a.start.startswith("cold start again with the free-phase orbit 1 of") for a in res.transfer.attempts)
    assert 550.0 < res.tof / DAY < 700.0
    assert np.linalg.norm(res.transfer.history.position[-1] - res.target_state[:3]) < 1e3


@pytest.mark.slow
def test_mercury_at_1_mm_s2_on_2031_01_01_agrees_with_the_direct_method() -> None:
    """The second cold start's rendezvous (measured: 596.9300 days) against the 3-D collocation
    started from it: 596.9302 days on 501 nodes (3.8e-7; on 201 nodes IPOPT does not converge)."""
    res = body_transfer("earth", "mercury", "2031-01-01", 1.0 * MM_S2)
    assert res.success, res.message
    assert math.isclose(_direct_tof(res, "mercury", "2031-01-01", 501), res.tof, rel_tol=1e-4)
