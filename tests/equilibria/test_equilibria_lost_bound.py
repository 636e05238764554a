"""A long-grid circular run integrates without the ``lost`` event and proves from its steps that the
event could not have fired (:func:`esail.equilibria.closed_loop._circular_run`,
:func:`esail.equilibria.kernels.lost_reach`): the result must be the event run's in every case, a
run that stays, a run that comes close to the edge and a run that is lost."""

from __future__ import annotations

import numpy as np
import pytest

from esail.constants import AU, DAY, YEAR
from esail.equilibria import Feedback, aep_at_distance, simulate
from esail.equilibria import closed_loop as cl
from esail.equilibria import dynamics as dyn
from esail.equilibria import kernels as kern
from esail.equilibria import simulate_kernels as skern
from esail.equilibria.control import PAPER_PERTURBATION, Perturbation
from esail.equilibria.sampling import scales, shared_grid

AEP = aep_at_distance(0.980521)
FIELDS = ("success", "status", "message", "t", "y", "t_final", "y_final", "terminal_event", "n_steps")


def _both(k1: float, years: float, lost_distance: float | None = None, spatial: bool = False):
    """(the run as simulate integrates it, the same run with the event, the reach bound / r_lost^2)."""
    pert = Perturbation(position=(1e6, 1e6, 5e5), velocity=(1.0, 1.0, 0.5)) if spatial else PAPER_PERTURBATION
    opts = cl.RunOptions(spatial=spatial, lost_distance=lost_distance)
    run = cl.check_common(AEP, Feedback(k1), years * YEAR, pert, opts)
    sc = scales(AEP.mass_ratio)
    y0 = cl._initial_state(AEP, pert, spatial)
    tau_end = run.duration / sc.time
    tau = shared_grid(tau_end, DAY / sc.time)
    r_lost2 = (run.lost_distance / AU) ** 2
    pars = np.array([AEP.mass_ratio, AEP.beta0, k1, 0.0, AEP.x0, 1.0, kern.NO_CAP,
                     *kern.constant_wind_lost_pars(AEP.mass_ratio, AEP.x0, r_lost2)])
    prop = dyn.propagator(False, spatial, merge_event=False)
    got = cl._circular_run(prop, y0, tau_end, pars, tau, spatial, opts, r_lost2)
    ref = prop.advance(y0, 0.0, tau_end, pars, tau)
    free = dyn.propagator(False, spatial, lost_event=False).advance(y0, 0.0, tau_end, pars[:7], tau, dense=True)
    seg = free.dense.pieces[0]
    return got, ref, skern.lost_reach(seg.times, seg.tcs, AEP.x0, 3 if spatial else 2) / r_lost2


def _assert_same(got, ref):
    for name in FIELDS:
        a, b = getattr(got, name), getattr(ref, name)
        if isinstance(a, np.ndarray):
            assert a.shape == b.shape and np.array_equal(a, b), name
        else:
            assert a == b, name


@pytest.mark.parametrize("spatial", [False, True])
def test_a_held_run_without_the_event_is_the_event_run(spatial):
    got, ref, reach = _both(5.0, 50.0, spatial=spatial)
    assert reach < 1e-3                   # far inside: the event-free run is the one returned
    assert got.t_events == {} and ref.t_events["lost"].size == 0
    _assert_same(got, ref)


def test_a_run_close_to_the_edge_is_redone_with_the_event():
    """The edge just outside the largest distance reached (7381.58 km): the bound (twice that)
    cannot prove the run held, so the event run decides; it holds."""
    got, ref, reach = _both(5.0, 50.0, lost_distance=7.3816e6)
    assert reach > 1.0 and ref.status == 0
    _assert_same(got, ref)
    r = simulate(AEP, Feedback(5.0), 50 * YEAR, lost_distance=7.3816e6)
    assert r.success and r.max_distance < 7.3816e6


@pytest.mark.parametrize("k1, lost_distance", [(0.5, None), (5.0, 7.38e6)])
def test_a_lost_run_stops_at_the_event(k1, lost_distance):
    """Lost early (weak gain) and lost just past the largest distance of a held run."""
    got, ref, reach = _both(k1, 50.0, lost_distance=lost_distance)
    assert reach > 1.0 and got.terminal_event == "lost"
    _assert_same(got, ref)
    r = simulate(AEP, Feedback(k1), 50 * YEAR, lost_distance=lost_distance)
    assert r.status == cl.STATUS_LOST and r.t_lost == pytest.approx(float(ref.t_final) * scales(AEP.mass_ratio).time)


def test_lost_reach_bounds_the_distance_inside_every_step():
    """The bound is at least the squared distance of the steps' polynomials at 64 points of each
    step, and not wildly larger (the sum of |c_k| h^k over-estimates by less than 10x here)."""
    sc = scales(AEP.mass_ratio)
    y0 = cl._initial_state(AEP, PAPER_PERTURBATION, False)
    tau_end = 6 * YEAR / sc.time
    tau = shared_grid(tau_end, DAY / sc.time)
    pars = np.array([AEP.mass_ratio, AEP.beta0, 5.0, 0.0, AEP.x0, 1.0, kern.NO_CAP])
    seg = dyn.propagator(False, False, lost_event=False).advance(y0, 0.0, tau_end, pars, tau, dense=True).dense.pieces[0]
    s = np.linspace(0.0, 1.0, 64)
    worst = 0.0
    for i in range(len(seg.tcs)):
        ts = seg.times[i] + s * (seg.times[i + 1] - seg.times[i])
        y = seg(ts)
        d2 = (y[:, 0] - AEP.x0) ** 2 + y[:, 1] ** 2
        bound = skern.lost_reach(seg.times[i:i + 2], seg.tcs[i:i + 1], AEP.x0, 2)
        assert d2.max() <= bound
        worst = max(worst, d2.max())
    assert skern.lost_reach(seg.times, seg.tcs, AEP.x0, 2) < 10 * worst
    bad = seg.tcs.copy()
    bad[3, 1, 2] = np.nan
    assert not skern.lost_reach(seg.times, bad, AEP.x0, 2) < 1.0      # NaN never proves a run held


@pytest.mark.parametrize("spatial", [False, True])
def test_the_constant_wind_lost_event_is_the_distance_from_the_aep(spatial):
    """r_e^2 + lost_xe xe + lost_c0 equals (x - x0)^2 + y^2 [+ z^2] - r_lost^2 (to rounding of
    its ~4e-4 terms), with the same sign on both sides of the edge; a run lost through it stops
    where the distance is r_lost."""
    rng = np.random.default_rng(12)
    n = 6 if spatial else 4
    y = rng.normal(scale=5e-3, size=(200, n))
    y[:, 0] += AEP.x0
    r_lost2 = 2.4e-5
    p = np.zeros(9)
    p[0], p[4] = AEP.mass_ratio, AEP.x0
    p[7], p[8] = kern.constant_wind_lost_pars(AEP.mass_ratio, AEP.x0, r_lost2)
    from esail.core.propagate import NUMPY_OPS

    got = kern.constant_wind_lost(spatial).fn(0.0, list(y.T), list(p), NUMPY_OPS)
    ref = np.sum((y[:, :n // 2] - np.r_[AEP.x0, np.zeros(n // 2 - 1)]) ** 2, axis=1) - r_lost2
    assert np.allclose(got, ref, rtol=0, atol=1e-18) and np.array_equal(got > 0, ref > 0)
    r = simulate(AEP, Feedback(5.0), 50 * YEAR, lost_distance=7.38e6, sample_interval=10 * DAY)
    assert r.status == cl.STATUS_LOST and r.distance[-1] == pytest.approx(7.38e6, rel=1e-9)


def test_a_wide_neighbourhood_keeps_the_event():
    """With r_lost = 10 au the event function (~ -100) is larger than the state and changes
    heyoka's steps (518 with it, 704 without, for the uncontrolled 50-year run of the report):
    such a run is integrated with the event, field for field the event run."""
    got, ref, _ = _both(0.0, 50.0, lost_distance=10 * AU)
    assert ref.n_steps == 518
    _assert_same(got, ref)
    free = dyn.propagator(False, False, lost_event=False)
    assert cl.LOST_FREE_MAX_R2 < 1.0
    r_free = free.advance(cl._initial_state(AEP, PAPER_PERTURBATION, False), 0.0, got.t_final, _pars7(), got.t)
    assert r_free.n_steps != ref.n_steps          # what the guard prevents


def _pars7():
    return np.array([AEP.mass_ratio, AEP.beta0, 0.0, 0.0, AEP.x0, 1.0, kern.NO_CAP])
