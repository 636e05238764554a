"""Indirect against direct in 3-D: the minimum times of the 3-D shooting solver
(:func:`esail.transfer.spatial.min_time_transfer_3d`) and of an independent Hermite-Simpson
collocation in Cartesian coordinates (:mod:`esail.transfer.spatial.direct`, CasADi + IPOPT) agree
to 1e-4 on a plane change, on Earth-Mars with the refined, photon and classical laws; the
collocation's escapes keep their solar-distance bound."""

import math

import numpy as np
import pytest

from esail.constants import AU, DAY, DEG, MM_S2
from esail.errors import InputError
from esail.transfer.spatial import (EscapeGoal, KeplerTrajectory, Orbit, PointArrival, StateDeparture,
                                    TargetArrival, circular_orbit, min_time_transfer_3d)
from esail.transfer.spatial import direct
from esail.transfer.spatial.boundary import orbit_state_nd
from esail.transfer.spatial.direct import DirectOptions3D, DirectStatus3D, direct_transfer_3d
from esail.transfer.spatial.direct_guess import (_throttle_steps, _throttle_switches, anomaly_of, orbit_state,
                                                tau_switches)

pytestmark = pytest.mark.skipif(not direct.available(), reason="CasADi is not installed")

EARTH = circular_orbit(AU)
MARS = circular_orbit(1.524 * AU)
# name: departure, arrival, model, alpha_max, the indirect flight time of the issue [days]
CASES = {
    "plane-change-10deg": (EARTH, circular_orbit(AU, 10 * DEG, 0.3), "refined", None, 366.89),
    "earth-mars-refined": (EARTH, MARS, "refined", None, 518.73),
    "earth-mars-photon": (EARTH, MARS, "photon", None, 407.88),
    "earth-mars-classical-30deg": (EARTH, MARS, "classical", 30 * DEG, 400.06),
}


@pytest.fixture(scope="module")
def indirect():
    cache = {}

    def get(name):
        if name not in cache:
            dep, arr, model, alpha_max, _ = CASES[name]
            cache[name] = min_time_transfer_3d(dep, arr, MM_S2, model, alpha_max=alpha_max)
            assert cache[name].success, cache[name].message
        return cache[name]

    return get


def _direct(name, guess, **options):
    dep, arr, model, alpha_max, _ = CASES[name]
    return direct_transfer_3d(dep, arr, MM_S2, model, alpha_max=alpha_max, guess=guess,
                              options=DirectOptions3D(**options))


@pytest.mark.parametrize("name", CASES)
def test_indirect_equals_direct_to_1e_4(indirect, name):
    ind = indirect(name)
    assert ind.tof_days == pytest.approx(CASES[name][4], abs=0.005)
    d = _direct(name, ind)          # 101 nodes, gathered around the indirect's switches
    assert d.success, d.message
    assert d.status == DirectStatus3D.OK and d.nodes == 101
    assert d.tof == pytest.approx(ind.tof, rel=1e-4)
    # the same optimum, not only the same number: the trajectories lie on each other
    h = ind.history
    pos = np.column_stack([np.interp(d.t, h.t, h.position[:, i]) for i in range(3)])
    assert np.max(np.linalg.norm(pos - d.position, axis=1)) < 2e-3 * AU
    assert d.min_radius == pytest.approx(ind.min_radius, rel=1e-3)


@pytest.mark.parametrize("name", ["earth-mars-refined", "earth-mars-classical-30deg"])
def test_direct_controls_are_the_laws_extreme_points(indirect, name):
    # the relaxations |e| <= 1 and tau in [0, 1] are tight at the optimum: full thrust on the
    # law's boundary, off on the coast, and the throttle switches where the indirect's do
    ind = indirect(name)
    d = _direct(name, ind)
    on = d.tau > 0.99
    assert np.mean(on | (d.tau < 0.01)) > 0.97
    assert np.allclose(np.linalg.norm(d.direction[on], axis=1), 1.0, atol=1e-6)
    mode_tau = [0.0 if m == "off" else 1.0 for m in ind.arc_modes]
    edges = [0.0, *ind.switch_times, ind.tof]
    throttle = [edges[i + 1] for i in range(len(mode_tau) - 1) if mode_tau[i] != mode_tau[i + 1]]
    assert len(d.switch_times) == len(throttle)
    assert np.allclose(np.array(d.switch_times) / DAY, np.array(throttle) / DAY, atol=1.0)


def test_direct_on_a_uniform_mesh_agrees_too(indirect):
    # the mesh owes nothing to the indirect's switches here
    ind = indirect("earth-mars-refined")
    d = _direct("earth-mars-refined", ind, cluster=False)
    assert d.success, d.message
    assert d.tof == pytest.approx(ind.tof, rel=1e-4)


def test_photon_thrust_is_the_ideal_sails(indirect):
    d = _direct("earth-mars-photon", indirect("earth-mars-photon"))
    r = np.linalg.norm(d.position, axis=1)
    r_hat = d.position / r[:, None]
    n = d.direction
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-6)
    c = np.sum(n * r_hat, axis=1)
    assert np.all(c >= -1e-9)
    expected = MM_S2 * (AU / r)[:, None] ** 2 * (c * c)[:, None] * n
    assert np.allclose(d.acceleration, expected, atol=1e-12)


@pytest.mark.parametrize("name", ["earth-mars-refined", "earth-mars-photon", "earth-mars-classical-30deg"])
def test_direct_from_its_own_guess_is_never_faster(indirect, name):
    # nothing from the indirect solution: the crude guess (interpolated elements), a coarse mesh,
    # then 101 nodes around its own switches; IPOPT finds the same optimum or a slower local one
    ind = indirect(name)
    d = _direct(name, None, nodes=31, refine=(101,))
    assert d.success, d.message
    assert d.nodes == 101
    assert d.tof >= ind.tof * (1.0 - 1e-4)
    assert d.tof <= ind.tof * 1.01


def test_point_and_rendezvous_arrivals_reach_the_free_phase_optimum(indirect):
    # a fixed point (and a body) where the free-phase optimum arrives: the same flight time
    ind = indirect("earth-mars-refined")
    nu1 = anomaly_of(MARS, ind.history.position[-1])
    body = KeplerTrajectory(MARS, nu1 - MARS.mean_motion * ind.tof)
    for arrival in (PointArrival(MARS, nu1), TargetArrival(body, "a body on the Mars orbit")):
        d = direct_transfer_3d(EARTH, arrival, MM_S2, guess=ind)
        assert d.success, d.message
        assert d.tof == pytest.approx(ind.tof, rel=1e-4)
        assert math.isnan(d.nu1)


ESCAPE = dict(radius=5.0 * AU)


def test_short_escape_the_bound_is_inactive():
    # 1 au -> 5 au, refined, 2 mm/s^2: the fastest escape spirals straight out (the E-sail's
    # thrust always pushes outwards), so 0.5 au never binds: the same time with and without it
    free = direct_transfer_3d(EARTH, EscapeGoal(**ESCAPE), 2.0 * MM_S2)
    bound = direct_transfer_3d(EARTH, EscapeGoal(**ESCAPE, min_radius=0.5 * AU), 2.0 * MM_S2)
    for d in (free, bound):
        assert d.success, d.message
        assert np.linalg.norm(d.position[-1]) == pytest.approx(5.0 * AU, rel=1e-9)
        assert d.min_radius >= 0.5 * AU * (1.0 - 1e-8)
    assert bound.tof == pytest.approx(free.tof, rel=1e-6)
    assert free.tof_days == pytest.approx(407.15, abs=0.05)


def test_escape_the_bound_holds_where_it_binds():
    # leaving 1 au falling sunwards at 15 km/s: unbounded, the sail dips below 0.5 au; with the
    # bound it stays on it at the nodes and midpoints, and arrives later
    dep = StateDeparture((AU, 0.0, 0.0), (-15e3, 25e3, 0.0))
    free = direct_transfer_3d(dep, EscapeGoal(**ESCAPE), 2.0 * MM_S2)
    bound = direct_transfer_3d(dep, EscapeGoal(**ESCAPE, min_radius=0.5 * AU), 2.0 * MM_S2)
    assert free.success and bound.success, (free.message, bound.message)
    assert free.min_radius < 0.49 * AU
    assert bound.min_radius == pytest.approx(0.5 * AU, rel=1e-6)
    assert bound.tof > free.tof * (1.0 + 1e-3)


def test_escape_at_a_given_speed():
    d = direct_transfer_3d(EARTH, EscapeGoal(**ESCAPE, speed=22e3), 2.0 * MM_S2)
    assert d.success, d.message
    assert np.linalg.norm(d.velocity[-1]) == pytest.approx(22e3, rel=1e-9)
    assert np.linalg.norm(d.position[-1]) == pytest.approx(5.0 * AU, rel=1e-9)


def test_the_budget_is_iterations_and_failure_is_a_result():
    d = direct_transfer_3d(EARTH, MARS, MM_S2, options=DirectOptions3D(nodes=21, max_iter=2))
    assert not d.success
    assert d.status == DirectStatus3D.ITERATION_LIMIT
    assert d.ipopt_status == "Maximum_Iterations_Exceeded"
    assert math.isnan(d.tof) and d.iterations == 2
    with pytest.raises(InputError, match="guess"):
        direct_transfer_3d(EARTH, MARS, MM_S2, guess=d)


@pytest.mark.parametrize("kwargs,match", [
    (dict(a_c=0.0), "a_c"),
    (dict(model="nonsense"), "model"),
    (dict(arrival=EscapeGoal(0.5 * AU)), "radius"),
])
def test_bad_input_is_refused(kwargs, match):
    args = dict(departure=EARTH, arrival=MARS, a_c=MM_S2)
    args.update(kwargs)
    with pytest.raises(InputError, match=match):
        direct_transfer_3d(**args)


@pytest.mark.parametrize("kwargs,match", [(dict(nodes=3), "nodes"), (dict(refine=(101, 2)), "nodes"),
                                          (dict(tolerance=0.0), "tolerance"), (dict(tof=-1.0), "tof"),
                                          (dict(warm_start="tight"), "warm_start")])
def test_bad_options_are_refused(kwargs, match):
    with pytest.raises(InputError, match=match):
        DirectOptions3D(**kwargs)


def test_orbit_state_in_symbols_is_the_boundarys():
    import casadi as ca

    orbit = Orbit(1.3 * AU, 0.2, 0.4, 1.1, -0.7)
    nu = ca.SX.sym("nu")
    f = ca.Function("x", [nu], [orbit_state(orbit, nu, ca)])
    for value in (-2.0, 0.3, 2.9):
        want = orbit_state_nd(orbit, value)
        assert np.allclose(np.asarray(f(value)).ravel(), want, atol=1e-14)
        assert np.allclose(orbit_state(orbit, value, np), want, atol=1e-14)
        assert anomaly_of(orbit, want[:3]) == pytest.approx(math.remainder(value, 2 * math.pi), abs=1e-12)


@pytest.mark.parametrize("model,alpha_max", [("refined", None), ("classical", 30 * DEG), ("radial", None),
                                             ("photon", None)])
def test_the_parametrisation_reaches_each_laws_optimal_thrust(model, alpha_max):
    # at the law's optimal attitude for a primer at cone angle delta, the collocation's thrust
    # (tau, e) gives the law's (a_r, a_p) of esail.transfer.spatial.laws
    from esail.transfer.spatial.laws import spatial_law

    law, _ = spatial_law(model, alpha_max, MM_S2)
    thrust = direct._Thrust.of(law, 1.0)
    r = np.array([0.6, -0.8, 0.0]) * 1.3
    r_hat, w_hat = r / np.linalg.norm(r), np.array([0.0, 0.0, 1.0])
    for delta in np.linspace(0.0, math.pi, 13):
        c = law.controls(delta)
        if thrust.kind == "refined":
            e = math.cos(delta) * r_hat + math.sin(delta) * w_hat
        elif thrust.kind == "classical":
            e = math.cos(c["alpha"]) * r_hat + math.sin(c["alpha"]) * w_hat
        else:
            e = math.cos(c["alpha_n"]) * r_hat + math.sin(c["alpha_n"]) * w_hat
        u = {"radial": [c["tau"]], "photon": list(e)}.get(thrust.kind, [c["tau"], *e])
        a = np.array(thrust.acceleration(r, np.array(u, float), np))
        want = (c["a_r"] * r_hat + c["a_p"] * w_hat) / 1.3 ** law.exponent
        assert np.allclose(a, want, atol=1e-14), (model, delta)


def test_tau_switches_skip_a_ringing_node():
    t = np.linspace(0.0, 10.0, 11)
    tau = np.array([1, 1, 1, 0, 0, 0.7, 0, 0, 1, 1, 1.0])     # node 5 rings: no switch pair there
    assert tau_switches(t, tau) == pytest.approx((2.5, 7.5))


@pytest.mark.slow
@pytest.mark.parametrize("name", CASES)
def test_indirect_equals_direct_to_1e_5_on_201_nodes(indirect, name):
    ind = indirect(name)
    d = _direct(name, ind, nodes=201)
    assert d.success, d.message
    assert d.tof == pytest.approx(ind.tof, rel=1e-5)


@pytest.mark.slow
def test_plane_change_from_its_own_guess_is_never_faster(indirect):
    ind = indirect("plane-change-10deg")
    d = _direct("plane-change-10deg", None, nodes=31, refine=(101,))
    assert d.success, d.message
    assert d.tof >= ind.tof * (1.0 - 1e-4)


def test_throttle_switches_skip_an_arc_without_history_samples():
    """A coast arc shorter than the history's spacing has no sample: the guess builder once failed
    on its NaN median (the 0.5 mm/s^2 plane-change row's second opinion)."""
    from types import SimpleNamespace

    t = np.linspace(0.0, 10.0, 11)
    tau = np.where(t < 6.5, 1.0, 0.0)            # thrust, then coast from 6.5
    hist = SimpleNamespace(t=t, tau=tau)
    # arcs: [0, 3] on, [3, 3.2] a short coast with no sample, [3.2, 6.5] on, [6.5, 10] off
    from esail.scales import HELIO

    _T = HELIO.time
    got = _throttle_switches(hist, [3.0, 3.2, 6.5], 10.0)
    assert got == (6.5 / _T,)
    assert _throttle_switches(hist, [6.5], 10.0) == (6.5 / _T,)    # no empty arc: as before


@pytest.mark.parametrize("label", [0.0, 1.0])
def test_the_cross_check_s_throttle_steps_at_the_switch_whichever_mode_its_sample_carries(label):
    """The history's sample at a switch carries either arc's mode (the last digits of the switch
    time decide). Interpolated as sampled, the guess's throttle ramps over the sample interval
    before or after the switch; with the steps it jumps at the switch either way."""
    t = np.array([0.0, 1.0, 2.0, 2.5, 3.0, 4.0])
    x = np.vstack([t, 2.0 * t, t**2, -t, 0 * t, t + 1.0])
    tau = np.array([1.0, 1.0, 1.0, label, 0.0, 0.0])        # on to the switch at 2.5, then off
    u = np.vstack([tau, np.cos(t), np.sin(t), 0 * t])
    ts, xs, us = _throttle_steps(t, x, u, (2.5,))
    assert np.all(np.diff(ts) > 0.0) and xs.shape == (6, ts.size) and us.shape == (4, ts.size)
    q = np.array([2.1, 2.4, 2.4999, 2.5001, 2.6, 2.9])
    assert np.interp(q, ts, us[0]).tolist() == [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]
    assert np.allclose(np.interp(q, ts, us[1]), np.interp(q, t, u[1]))     # the direction as sampled
    assert np.allclose(np.interp(q, ts, xs[2]), np.interp(q, t, x[2]))     # the states as sampled
    ramp = np.interp(q, t, tau)                                            # as sampled: a ramp
    assert np.any((ramp > 0.0) & (ramp < 1.0))
