"""Figures from result objects, and the AEP section of the reproduction report."""

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from esail.constants import DAY, NPA, YEAR  # noqa: E402
from esail.equilibria import (Feedback, aep_at_distance, anomaly_scan, eigenvalue_curves, lognormal_family,  # noqa: E402
                              monte_carlo_run, pressure_tail, run_monte_carlo, simulate, tail_sensitivity)
from esail.papers import PAPERS  # noqa: E402
from esail.plotting import equilibria as pe  # noqa: E402
from esail.solarwind import omni_pressures  # noqa: E402

AEP = aep_at_distance(0.980521)


def test_every_figure_draws_from_results():
    r = simulate(AEP, Feedback(5, 0), 2 * YEAR)
    mc = run_monte_carlo(runs=3, duration=YEAR)
    run = monte_carlo_run(0, mc)
    models = lognormal_family(2 * NPA, (0.6, 0.9))
    study = tail_sensitivity(models, runs=2, duration=YEAR)
    tail = pressure_tail(models, ["a", "b"], np.geomspace(0.05, 10, 50) * NPA, 0.195 * NPA, data=omni_pressures())
    scan = anomaly_scan(AEP, [Feedback(5, 0)], np.radians([0.0, 90.0]), YEAR, sample_interval=5 * DAY)
    calls = [
        (pe.plot_eigenvalues, eigenvalue_curves([AEP], np.linspace(0, 10, 21))),
        (pe.plot_trajectory, r), (pe.plot_distance, [r]), (pe.plot_beta_variation, [r]),
        (pe.plot_radial_history, run), (pe.plot_voltage, run), (pe.plot_monte_carlo, mc),
        (pe.plot_sensitivity, study), (pe.plot_pressure_tail, tail), (pe.plot_scan, scan),
    ]
    for fn, arg in calls:
        ax = fn(arg)
        assert ax.has_data(), fn.__name__


def _run_parts(titles):
    paper = PAPERS["AEP"]
    return {t: paper.run_part(t, fn) for t, fn in paper.parts if t in titles}


def test_report_numbers_of_the_deterministic_parts():
    paper = PAPERS["AEP"]
    assert not paper.pending
    titles = [t for t, _ in paper.parts][:5]       # constants ... elliptic problem (the Monte Carlo parts are slower)
    res = _run_parts(titles)
    assert set(res) == set(titles)
    for t, part in res.items():
        assert not part.error, (t, part.error)
        assert part.numbers, t
        bad = [n for n in part.numbers if n.verdict == "MISMATCH"]
        assert not bad, bad
    nums = {(n.quantity, n.unit): n for part in res.values() for n in part.numbers}
    assert nums[("P control (k1 = 5): largest distance from the AEP in 50 years", "au")].verdict == "match"
    assert nums[("P control (k1 = 5): the same in km, as printed", "km")].verdict == "explained"
    assert all(n.verdict == "explained" for (q, _), n in nums.items() if q.startswith("elliptic"))


@pytest.mark.slow
def test_whole_aep_report():
    # (its duration is measured by bench/bench_aep.py, not asserted: a busy machine is slower)
    res = _run_parts([t for t, _ in PAPERS["AEP"].parts])
    for t, part in res.items():
        assert not part.error, (t, part.error)
        assert all(n.verdict in ("match", "explained") for n in part.numbers)
    figs = {f.id for part in res.values() for f in part.figures}
    assert {"AEP-fig3", "AEP-fig4", "AEP-fig5", "AEP-fig6", "AEP-fig7", "AEP-tail"} <= figs
