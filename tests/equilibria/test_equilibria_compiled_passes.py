"""The compiled passes over a run's samples against the numpy formulas they replace: the circular
problem's distance and lightness number (:func:`esail.equilibria.kernels.circular_samples` against
``sampling._distance_squared`` and ``sampling._beta_at``), and the Hermite maximum and square-root
integral against a brute-force evaluation of the same interpolant."""

from __future__ import annotations

import numpy as np
import pytest

from esail.equilibria import aep_at_distance
from esail.equilibria import hermite as hm
from esail.equilibria import kernels as kern
from esail.equilibria import sampling as smp
from esail.equilibria import simulate_kernels as skern


@pytest.mark.parametrize("spatial", [False, True])
def test_circular_pass_equals_the_numpy_formulas(spatial):
    """Random states around the AEP with a derivative gain and a cap that the command crosses
    (so the clip at 0 and at the cap, and the zero derivative outside, are all exercised)."""
    aep = aep_at_distance(0.980521)
    rng = np.random.default_rng(3)
    m, n = 400, 6 if spatial else 4
    y = rng.normal(scale=1e-2, size=(m, n))
    y[:, 0] += aep.x0
    p = np.tile([aep.mass_ratio, aep.beta0, 5.0, 0.3, aep.x0, 1.0, 1.02, kern.NO_EVENT, 0.01], (m, 1))
    p[::3, 5] = 0.9                                   # other legs: another feedforward factor
    s = np.linspace(0.0, 10.0, m)
    problem = (False, spatial, 0.0)
    D2, dD2, offset, conv = smp._distance_squared(aep, problem, s, y)
    beta, bnom, dbeta = smp._beta_at(problem, s, y, p, conv, True)
    assert 0 < np.mean(beta == 0.0) < 1 and 0 < np.mean(beta == aep.beta0 * 1.02) < 1
    out = smp._circular_pass(aep, s, y, p, True)
    g, gd = (beta - aep.beta0) ** 2, 2 * (beta - aep.beta0) * dbeta
    for got, ref in zip(out, (D2, dD2, np.sqrt(D2), beta, bnom, g, gd, offset)):
        assert np.allclose(got, ref, rtol=1e-13, atol=1e-13 * np.max(np.abs(ref)))


def test_hermite_max_and_sqrt_integral_equal_brute_force():
    """Random samples and derivatives: the closed-form maximum equals the maximum of the cubic
    interpolants on a fine grid, and the quadrature of sqrt equals a fine trapezoid rule."""
    rng = np.random.default_rng(4)
    t = np.cumsum(rng.uniform(0.5, 1.5, 60))
    f = 2.0 + rng.normal(size=60) ** 2
    fd = rng.normal(size=60) * 3.0
    s = np.linspace(0.0, 1.0, 2001)
    h = np.diff(t)[:, None]
    basis = (2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2)
    vals = (f[:-1, None] * basis[0] + h * fd[:-1, None] * basis[1] + f[1:, None] * basis[2]
            + h * fd[1:, None] * basis[3])
    fmax, tmax = hm.hermite_max(t, f, fd)
    k = np.unravel_index(np.argmax(vals), vals.shape)
    assert fmax == pytest.approx(vals.max(), rel=1e-7) and fmax >= vals.max() - 1e-12
    assert tmax == pytest.approx(t[k[0]] + s[k[1]] * h[k[0], 0], abs=2e-3)
    fine = np.trapezoid(np.sqrt(np.maximum(vals, 0.0)), s, axis=1) @ h[:, 0]
    assert hm.hermite_sqrt_integral(t, f, fd) == pytest.approx(fine, rel=1e-6)


@pytest.mark.parametrize("spatial", [False, True])
def test_leg_pass_equals_the_rows_it_replaces(spatial):
    """``sampling.postprocess_legs`` (one compiled pass over legs that differ in q and s_cap) gives
    ``postprocess`` with the legs' parameter rows bit for bit: random states, 40 legs with caps the
    command crosses, samples on every edge and between, the leg of each sample as
    ``random_wind._leg_of_samples`` finds it."""
    from esail.equilibria import random_wind as rw

    aep = aep_at_distance(0.980521)
    rng = np.random.default_rng(5)
    n_leg, n = 40, 6 if spatial else 4
    edges = np.arange(n_leg + 1) * 0.02
    s = np.union1d(np.linspace(0.0, edges[-1], 97), edges)
    y = rng.normal(scale=3e-3, size=(len(s), n))
    y[:, 0] += aep.x0
    qc = np.vstack((rng.uniform(0.8, 1.0, n_leg), rng.uniform(1.0, 1.1, n_leg)))
    base = np.array([aep.mass_ratio, aep.beta0, 5.0, 0.0, aep.x0])

    def rows(idx):
        r = np.empty((len(idx), len(kern.CIRCULAR_PARS)))
        r[:, :5], r[:, 5], r[:, 6], r[:, 7], r[:, 8] = base, qc[0, idx], qc[1, idx], kern.NO_EVENT, 0.01
        return r

    def t_of(x):
        return np.asarray(x) * smp.scales(aep.mass_ratio).time

    leg_of, mid_leg = rw._leg_of_samples(s, edges, n_leg)
    ref = smp.postprocess(aep, (False, spatial, 0.0), s, y, rows(leg_of), t_of, interval_pars=rows(mid_leg))
    got, got_leg = smp.postprocess_legs(aep, s, y, t_of, base, (edges, qc))
    assert np.array_equal(got_leg, leg_of)
    assert 0 < np.mean(got["beta"] == aep.beta0 * qc[1, leg_of]) < 1     # the cap is reached on some samples
    assert list(got) == list(ref)
    for k in ref:
        assert np.array_equal(got[k], ref[k]), k
    with pytest.raises(ValueError, match="must not decrease"):    # the pass walks the legs forward
        kern.circular_leg_samples(y[::-1].copy(), s[::-1].copy(), edges, base, qc,
                                  (np.ones(3), 1.0, aep.beta0), True)
    # one leg (a constant wind): the samples' own parameters
    one = rows(np.zeros(len(s), dtype=int))
    ref1 = smp.postprocess(aep, (False, spatial, 0.0), s, y, one, t_of)
    got1 = smp.postprocess(aep, (False, spatial, 0.0), s, y, np.broadcast_to(one[0], one.shape), t_of)
    for k in ref1:
        assert np.array_equal(got1[k], ref1[k]), k


def test_sample_grid_is_the_uniform_grid_below_the_end_plus_the_end():
    """``sample_grid`` without temporaries against its definition: k * step for the k with
    k * step < s_end (1 - 1e-13), then s_end; with extra points merged (sorted, unique)."""
    rng = np.random.default_rng(6)
    for _ in range(300):
        s_end = rng.uniform(1e-3, 1e3)
        step = s_end / rng.choice([1.0, 3.0, 10.0, 1826.25, float(rng.integers(1, 5000)), rng.uniform(1.0, 4e3)])
        g = np.arange(int(np.floor(s_end / step + 1e-9)) + 1) * step
        ref = np.append(g[g < s_end * (1 - 1e-13)], s_end)
        assert np.array_equal(smp.sample_grid(s_end, step), ref)
    extra = np.array([0.25, 0.5, 0.5 + 1e-17])
    assert np.array_equal(smp.sample_grid(1.0, 0.25, extra), np.union1d([0.0, 0.25, 0.5, 0.75, 1.0], extra))


def test_voltage_mean_and_std_equal_numpy_to_the_bit():
    """``random_wind._mean_std`` (numpy's reductions without their Python layers) against
    ``ndarray.mean`` and ``ndarray.std`` on arrays of many lengths and scales."""
    from esail.equilibria import random_wind as rw

    rng = np.random.default_rng(7)
    for _ in range(400):
        v = rng.lognormal(3.0, 1.2, int(rng.integers(1, 5000))) * 10.0 ** rng.uniform(-3, 3)
        assert rw._mean_std(v) == (float(v.mean()), float(v.std()))


def test_shared_grid_is_the_sample_grid_read_only():
    g = smp.shared_grid(314.0, 0.0172)
    assert np.array_equal(g, smp.sample_grid(314.0, 0.0172)) and not g.flags.writeable
    assert smp.shared_grid(314.0, 0.0172) is g


@pytest.mark.parametrize("spatial", [False, True])
@pytest.mark.parametrize("cap", [kern.NO_CAP, 1.01])
def test_one_leg_call_equals_the_leg_pass(spatial, cap):
    """``simulate_kernels.postprocess_one_leg`` (the samples' pass, the times, both Hermite maxima and the
    square-root integral in one compiled call) gives ``postprocess_legs`` with one leg bit for bit:
    random states around the AEP (the cap reached on some samples), long enough for the compiled
    passes' vector loops and their remainders."""
    aep = aep_at_distance(0.980521)
    rng = np.random.default_rng(8)
    n = 6 if spatial else 4
    s = np.cumsum(rng.uniform(0.01, 0.03, 3001))
    s[0] = 0.0
    y = rng.normal(scale=3e-3, size=(len(s), n))
    y[:, 0] += aep.x0
    pars = np.array([aep.mass_ratio, aep.beta0, 5.0, 0.0, aep.x0, 0.97, cap, kern.NO_EVENT, 0.01])

    def t_of(x):
        return np.asarray(x) * smp.scales(aep.mass_ratio).time

    ref, _ = smp.postprocess_legs(aep, s, y, t_of, pars[:5], (np.array((s[0], s[-1])), pars[5:7].reshape(2, 1)),
                                  False)
    got = skern.postprocess_one_leg(aep, s, y, pars)
    assert list(got) == list(ref)
    for k in ref:
        assert np.array_equal(got[k], ref[k]), k
    if cap != kern.NO_CAP:
        assert 0 < np.mean(got["beta"] == aep.beta0 * cap) < 1


def test_the_one_leg_call_checks_its_cached_copy():
    """``simulate_kernels._agrees`` (run when the one-leg call is first compiled or loaded from
    numba's cache, which only this file's changes invalidate) accepts the compiled call and refuses
    one whose numbers differ in the last bit."""
    aep = aep_at_distance(0.980521)
    rng = np.random.default_rng(9)
    s = np.linspace(0.0, 1.0, 50)
    y = rng.normal(scale=1e-3, size=(50, 4))
    y[:, 0] += aep.x0
    skern.postprocess_one_leg(aep, s, y, np.array([aep.mass_ratio, aep.beta0, 5.0, 0.0, aep.x0, 1.0, kern.NO_CAP,
                                                   0.0, 0.0]))
    run = skern._COMPILED_RUN[0]
    assert skern._agrees(run)

    def off_by_one_bit(*args):
        d2, t_d2, g, d_int = run(*args)
        return d2, t_d2, g, np.nextafter(d_int, np.inf)

    def other_rows(*args):
        out = run(*args)
        args[6][2, 7] = np.nextafter(args[6][2, 7], np.inf)       # one beta
        return out

    assert not skern._agrees(off_by_one_bit) and not skern._agrees(other_rows)
