"""Nonlinear closed-loop runs: P and PD control (AEP Figs. 4 and 6), maxima from the continuous
solution, the elliptic problem, losing the point, bad input."""

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from esail.constants import AU, DAY, KM, YEAR
from esail.equilibria import (STATUS_LOST, Feedback, Perturbation, aep_at_distance, anomaly_scan,
                              out_of_plane_frequency, simulate, synodic_scales)
from esail.equilibria import dynamics as dyn
from esail.equilibria import kernels
from esail.equilibria.closed_loop import _initial_state, hermite_integral, hermite_max, hermite_sqrt_integral
from esail.errors import InputError

AEP = aep_at_distance(0.980521)


@pytest.fixture(scope="module")
def p_run():
    return simulate(AEP, Feedback(5.0, 0.0), 50 * YEAR)


@pytest.fixture(scope="module")
def pd_run():
    return simulate(AEP, Feedback(5.0, 5.0), 50 * YEAR)


def test_niccolai_fig4_p_control(p_run):
    r = p_run
    assert r.success and r.status == 0
    assert r.max_distance / AU == pytest.approx(4.93e-5, abs=5e-8)            # printed digits
    assert r.max_distance / KM == pytest.approx(7381.58, abs=0.05)            # esail's value (docs/papers-notes.md#aep-7381: ~7381)
    assert 100 * r.max_beta_variation == pytest.approx(0.35, abs=0.005)
    assert r.t_end == pytest.approx(50 * YEAR)


def test_niccolai_fig6_pd_control(pd_run):
    r = pd_run
    assert r.max_distance / AU == pytest.approx(3.02e-5, abs=5e-8)
    assert r.max_distance / KM == pytest.approx(4514, abs=0.5)
    assert 100 * r.max_beta_variation == pytest.approx(0.40, abs=0.005)
    assert r.distance_at(YEAR) > 1000 * KM                                   # "still larger than 1000 km after 1 year"
    assert r.distance_at(4 * YEAR) < 50 * KM                                 # "practically negligible after 4 years"
    assert 1.0 < r.last_time_above(1000 * KM) / YEAR < 1.1


def test_maximum_comes_from_the_dense_output(p_run):
    """The Hermite refinement of the samples equals a Brent search on the integrator's own dense
    (Taylor) output around the peak, to 1 m; the samples alone are below it."""
    r = p_run
    sc = synodic_scales(AEP.mass_ratio)
    prop = dyn.propagator(False, False)
    pars = [AEP.mass_ratio, AEP.beta0, 5.0, 0.0, AEP.x0, 1.0, kernels.NO_CAP, kernels.NO_EVENT,
            (r.lost_distance / AU) ** 2]
    y0 = _initial_state(AEP, Perturbation(), False)
    res = prop.propagate(y0, 0.0, 50 * YEAR / sc.time, pars, dense=True)
    tm = r.t_max_distance / sc.time
    dist = lambda s: -math.hypot(res.dense(s)[0] - AEP.x0, res.dense(s)[1]) * AU  # noqa: E731
    opt = minimize_scalar(dist, bounds=(tm - 0.05, tm + 0.05), method="bounded", options={"xatol": 1e-10})
    assert -opt.fun == pytest.approx(r.max_distance, abs=1.0)
    assert opt.x * sc.time == pytest.approx(r.t_max_distance, abs=600.0)     # s
    assert r.distance.max() < r.max_distance
    # the time mean against the dense output on a 20-minute grid
    ts = np.linspace(0.0, 50 * YEAR / sc.time, 1_300_001)
    yd = res.dense(ts)
    d = np.hypot(yd[:, 0] - AEP.x0, yd[:, 1]) * AU
    assert r.mean_distance == pytest.approx(np.trapezoid(d, ts) / ts[-1], rel=1e-7)


def test_sqrt_integral_handles_a_close_pass():
    """f = sqrt(d^2 + v^2 t^2) has a cusp-like bend at t = 0 when d is small; interpolating f^2
    (a quadratic) integrates it exactly up to the quadrature of the square root."""
    t = np.linspace(-5.0, 5.0, 6)             # coarse samples straddling the close pass
    d, v = 1e-3, 1.0
    f2, fd2 = d * d + (v * t) ** 2, 2 * v * v * t
    exact = (t[-1] * math.sqrt(d * d + t[-1] ** 2) + d * d * math.asinh(t[-1] / d))  # int_-5^5 sqrt(d^2 + t^2)
    # the interpolant of f^2 is exact here; what is left is 8-point Gauss on the bend |t| inside one
    # interval ([-1, 1] here, where the bend is 1000 times narrower than the interval): 0.05 %
    assert hermite_sqrt_integral(t, f2, fd2) == pytest.approx(exact, rel=1e-3)
    # integrating the Hermite interpolant of f itself (with f' = f2'/(2 f)) is 25 times worse
    f = np.sqrt(f2)
    assert abs(hermite_integral(t, f, fd2 / (2 * f)) - exact) > 20 * abs(hermite_sqrt_integral(t, f2, fd2) - exact)


def test_hermite_helpers_are_exact_for_cubics():
    t = np.linspace(0.0, 3.0, 7)
    f = lambda x: -(x - 1.3) ** 2 * (x + 2.0) + 4.0          # noqa: E731, a cubic with a maximum inside
    df = lambda x: -2 * (x - 1.3) * (x + 2.0) - (x - 1.3) ** 2  # noqa: E731
    fmax, tmax = hermite_max(t, f(t), df(t))
    xs = np.linspace(0, 3, 300001)
    assert fmax == pytest.approx(f(xs).max(), abs=1e-9)
    assert tmax == pytest.approx(xs[np.argmax(f(xs))], abs=1e-4)
    # integral of a cubic
    assert hermite_integral(t, f(t), df(t)) == pytest.approx(np.trapezoid(f(xs), xs), rel=1e-9)


def test_losing_the_point_is_a_status_not_an_exception():
    """Below k* the AEP is unstable: the run stops when it leaves the neighbourhood, and says when."""
    r = simulate(AEP, Feedback(1.0, 0.0), 50 * YEAR)
    assert not r.success and r.status == STATUS_LOST
    assert 0 < r.t_lost < 2 * YEAR and r.t_end == pytest.approx(r.t_lost)
    assert "lost the point" in r.message and "years" in r.message
    assert r.distance[-1] == pytest.approx(r.lost_distance, rel=1e-6)
    assert r.max_distance == pytest.approx(r.lost_distance, rel=1e-6)


def test_out_of_plane_perturbation_oscillates_without_affecting_the_plane():
    """Sec. III: an out-of-plane error gives an oscillation along z, and the in-plane motion is
    (nearly) unchanged; the period is the linear 2 pi / omega_z."""
    pert = Perturbation((1000 * KM, 1000 * KM, 1000 * KM), (1.0, 1.0, 1.0))
    r3 = simulate(AEP, Feedback(5.0, 0.0), 20 * YEAR, perturbation=pert)
    r2 = simulate(AEP, Feedback(5.0, 0.0), 20 * YEAR)
    assert r3.spatial and r3.success
    z = r3.offset[:, 2]
    up = np.nonzero((z[:-1] < 0) & (z[1:] >= 0))[0]
    period = np.mean(np.diff(r3.t[up]))
    w = out_of_plane_frequency(AEP) / synodic_scales(AEP.mass_ratio).time
    assert period == pytest.approx(2 * np.pi / w, rel=2e-3)
    inplane = np.hypot(r3.offset[:, 0], r3.offset[:, 1])
    assert inplane.max() == pytest.approx(r2.distance.max(), rel=2e-3)
    # linear amplitude sqrt(z0^2 + (vz0 / omega_z)^2)
    assert np.abs(z).max() == pytest.approx(math.hypot(1000 * KM, 1.0 / w), rel=0.03)


def test_elliptic_problem_brackets_the_paper():
    """The paper's elliptic maxima (7.23e-4 au P, 4.04e-4 au PD) lie within esail's range over the
    unknown initial true anomaly; with the feedforward the distances are those of the circular case."""
    scan = anomaly_scan(AEP, (Feedback(5, 0), Feedback(5, 5)), np.radians(np.arange(0, 360, 45)), 50 * YEAR,
                        sample_interval=5 * DAY)
    lo, hi = scan.max_distance.min(axis=1) / AU, scan.max_distance.max(axis=1) / AU
    assert lo[0] < 7.23e-4 < hi[0] and lo[1] < 4.04e-4 < hi[1]
    ff = simulate(AEP, Feedback(5, 0), 50 * YEAR, elliptic=True, feedforward=True)
    assert ff.max_distance / AU == pytest.approx(5.0e-5, rel=0.05)


@pytest.mark.parametrize("kwargs,match", [
    (dict(duration=0.0), "duration = 0.0"),
    (dict(duration=-YEAR), "duration"),
    (dict(sample_interval=100 * YEAR), "sample_interval"),
    (dict(eccentricity=1.2, elliptic=True), "eccentricity = 1.2"),
    (dict(f0=math.nan, elliptic=True), "f0 = nan"),
    (dict(lost_distance=-1.0), "lost_distance = -1.0"),
    (dict(perturbation=Perturbation((0, 0, 1e5), (0, 0, 0)), spatial=False), "out-of-plane"),
    (dict(rtol=0.1), "rtol = 0.1"),
    (dict(backend="euler"), "backend = 'euler'"),
])
def test_bad_input(kwargs, match):
    kw = {"duration": YEAR, **kwargs}
    dur = kw.pop("duration")
    with pytest.raises(InputError, match=match):
        simulate(AEP, Feedback(5.0), dur, **kw)


def test_bad_feedback_and_perturbation():
    with pytest.raises(InputError, match="k1 = -5.0"):
        Feedback(-5.0)
    with pytest.raises(InputError, match="k2 = -1.0"):
        Feedback(5.0, -1.0)
    with pytest.raises(InputError, match="position"):
        Perturbation((1.0, math.inf, 0.0))
    with pytest.raises(InputError, match="aep"):
        simulate(0.98, Feedback())
