"""Solar-wind pressure models (esail.solarwind): the shipped OMNI series, fits, user-given models."""

import math
from pathlib import Path

import numpy as np
import pytest

from esail.constants import NPA
from esail.errors import InputError
from esail.solarwind import (GammaPressure, LognormalPressure, TabulatedPressure, EmpiricalPressure, fit_gamma,
                             fit_lognormal, omni_dates, omni_model, omni_pressures, pressure_model)

RAW = Path(__file__).resolve().parents[3] / "shared" / "data" / "omni_daily_2014_2026.txt"


def test_shipped_series_matches_the_data_readme():
    """4384 days less 3 with fill values; mean 2.14, median 1.84, std 1.23 nPa (shared/data/README.md)."""
    p = omni_pressures() / NPA
    assert p.size == 4381
    assert p.mean() == pytest.approx(2.14, abs=0.005)
    assert np.median(p) == pytest.approx(1.84, abs=0.005)
    assert p.std() == pytest.approx(1.23, abs=0.005)
    y, d = omni_dates()
    assert (y[0], d[0]) == (2014, 10) and (y[-1], d[-1]) == (2026, 10)
    np.testing.assert_allclose(omni_pressures("protons"), 0.8363 * omni_pressures(), rtol=1e-12)


def test_shipped_file_states_source_and_derivation():
    from importlib import resources

    head = resources.files("esail").joinpath("data", "omni_daily_pressure.csv").read_text().splitlines()[:7]
    text = " ".join(head)
    for words in ("NASA/GSFC Space Physics Data Facility", "OMNIWeb", "public domain", "2.0e-6 * n * V^2",
                  "fill value"):
        assert words in text


@pytest.mark.skipif(not RAW.exists(), reason="the raw OMNI file of the project's shared data is not here")
def test_shipped_series_is_derived_from_the_raw_data():
    d = np.loadtxt(RAW)
    ok = (d[:, 3] < 9999998) & (d[:, 4] < 999) & (d[:, 5] < 9998)
    p = 2.0e-6 * d[ok, 4] * d[ok, 5] ** 2
    np.testing.assert_allclose(omni_pressures() / NPA, p, rtol=5e-4)      # 4 significant digits


def test_fits_are_maximum_likelihood():
    data = omni_pressures()
    ln = fit_lognormal(data)
    assert math.log(ln.median) == pytest.approx(np.log(data).mean())
    assert ln.sigma == pytest.approx(np.log(data).std())
    g = fit_gamma(data)
    assert g.mean == pytest.approx(data.mean(), rel=1e-4)            # the gamma MLE keeps the sample mean
    from scipy import stats

    ll = lambda m: np.sum(stats.gamma.logpdf(data / NPA, m.shape, scale=m.scale / NPA))  # noqa: E731
    assert ll(g) >= ll(GammaPressure(g.mean, 1.05 * g.std)) and ll(g) >= ll(GammaPressure(g.mean, 0.95 * g.std))


@pytest.mark.parametrize("name", ["empirical", "sequence", "lognormal", "gamma"])
def test_draws_are_reproducible_and_follow_the_cdf(name):
    m = pressure_model(name)
    a = m.draw(np.random.default_rng(5), 20000)
    b = m.draw(np.random.default_rng(5), 20000)
    np.testing.assert_array_equal(a, b)
    assert np.all(a > 0)
    if name != "sequence":   # the sequence is 20000 consecutive days, not independent draws
        for q in (0.5, 1.0, 2.0, 4.0):
            assert (a < q * NPA).mean() == pytest.approx(float(m.cdf(q * NPA)), abs=0.015)
    assert a.mean() == pytest.approx(m.mean, rel=0.03)


def test_sequence_model_keeps_the_measured_order():
    m = omni_model(sequence=True)
    data = omni_pressures()
    for seed in range(5):
        x = m.draw(np.random.default_rng(seed), 4000)
        i = int(np.random.default_rng(seed).integers(0, data.size))      # the start day it drew
        np.testing.assert_array_equal(x, data[(i + np.arange(4000)) % data.size])


def test_tabulated_user_distribution(tmp_path):
    p = np.array([0.1, 1.0, 2.0, 5.0]) * NPA
    c = np.array([0.0, 0.2, 0.7, 1.0])
    m = TabulatedPressure(p, c)
    x = m.draw(np.random.default_rng(1), 200000)
    assert (x < 1.0 * NPA).mean() == pytest.approx(0.2, abs=0.005)
    assert x.mean() == pytest.approx(m.mean, rel=0.01)
    assert float(m.cdf(0.55 * NPA)) == pytest.approx(0.1)
    f = tmp_path / "cdf.txt"
    f.write_text("# pressure [nPa], CDF\n0.1 0.0\n1.0 0.2\n2.0 0.7\n5.0 1.0\n")
    m2 = pressure_model("tabulated", path=f)
    np.testing.assert_array_equal(m2.draw(np.random.default_rng(1), 100), m.draw(np.random.default_rng(1), 100))
    g = tmp_path / "samples.csv"
    g.write_text("p_npa\n1.5\n2.5\n0.5\n")
    s = pressure_model("samples", path=g)
    assert sorted(set(s.draw(np.random.default_rng(0), 100) / NPA)) == pytest.approx([0.5, 1.5, 2.5])


@pytest.mark.parametrize("make,match", [
    (lambda: EmpiricalPressure(np.array([1e-9, 0.0, 2e-9])), "must be > 0"),
    (lambda: EmpiricalPressure(np.array([1e-9, -2e-9])), "support"),
    (lambda: EmpiricalPressure(np.array([1e-9, math.nan])), "must be finite"),
    (lambda: LognormalPressure(0.0, 0.5), "median = 0.0"),
    (lambda: LognormalPressure(1e-9, -0.5), "sigma = -0.5"),
    (lambda: GammaPressure(-1e-9, 1e-9), "mean = -1e-09"),
    (lambda: GammaPressure(1e-9, 0.0), "std = 0.0"),
    (lambda: TabulatedPressure(np.array([0.0, 1e-9]), np.array([0.0, 1.0])), r"p\[0\] = 0.0 Pa: the support"),
    (lambda: TabulatedPressure(np.array([1e-9, 2e-9]), np.array([0.0, 0.5])), "from 0 to 1"),
    (lambda: TabulatedPressure(np.array([2e-9, 1e-9]), np.array([0.0, 1.0])), "strictly increasing"),
    (lambda: pressure_model("weibull"), "pressure model = 'weibull'"),
    (lambda: pressure_model("samples"), "needs a file"),
    (lambda: pressure_model("samples", path="/no/such/file"), "cannot read"),
])
def test_bad_pressure_models(make, match):
    with pytest.raises(InputError, match=match):
        make()
