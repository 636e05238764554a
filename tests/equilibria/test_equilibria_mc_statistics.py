"""The Monte Carlo's statistics (``montecarlo._statistics``, on numpy arrays) equal the pandas
formulas they replace, to the bit: tables with lost runs, failed runs (outputs NaN), NaN outputs
in runs that held, and none."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from esail.constants import KM, YEAR
from esail.equilibria.montecarlo import MonteCarloStatus, _statistics


def _pandas_statistics(tab, runs, n_leg):
    """The formulas of ``_statistics`` before it moved to numpy (pandas boolean indexing)."""
    failed = tab[~tab["success"] & (tab["status"] != 1)] if len(tab) else tab
    ok = tab[tab["status"].isin([0, 1])] if len(tab) else tab
    n_lost = int((tab["status"] == 1).sum()) if len(tab) else 0
    mx = ok["max_distance"].to_numpy(dtype=float) if len(ok) else np.array([math.nan])
    mean_d = ok["mean_distance"].to_numpy(dtype=float) if len(ok) else np.array([math.nan])
    sat = float(ok["n_saturated"].sum() / (n_leg * max(len(ok), 1))) if len(ok) else math.nan
    status = MonteCarloStatus.FAILED if len(failed) else (MonteCarloStatus.LOST if n_lost else MonteCarloStatus.OK)
    if len(failed):
        msg = f"{len(failed)} of {runs} runs failed: {failed['message'].iloc[0]}"
    elif n_lost:
        first = float(np.nanmin(ok["t_lost"].to_numpy(dtype=float)))
        msg = f"{n_lost} of {runs} runs lost the point (first at t = {first / YEAR:.4g} years)"
    else:
        msg = f"{runs} runs held the AEP; global maximum distance {np.max(mx) / KM:.6g} km"
    return dict(
        success=len(failed) == 0, status=status, message=msg, mean_distance=float(np.mean(mean_d)),
        mean_max_distance=float(np.mean(mx)), global_max_distance=float(np.max(mx)),
        max_distance_percentiles={q: float(np.percentile(mx, q)) for q in (50, 90, 99)}, saturated_fraction=sat,
        n_lost=n_lost, max_beta_variation=float(ok["max_beta_variation"].max()) if len(ok) else math.nan,
        voltage_mean=float(ok["voltage_mean"].mean()) if len(ok) else math.nan,
        voltage_peak=float(ok["voltage_peak"].max()) if len(ok) else math.nan)


def _table(n, rng, lost=0, failed=0, nan_outputs=0):
    status = np.zeros(n, dtype=np.int64)
    status[:lost] = 1
    status[lost:lost + failed] = 3                       # a point that raised: its outputs are NaN
    rng.shuffle(status)
    tab = pd.DataFrame({
        "max_distance": rng.uniform(1e6, 4e7, n), "mean_distance": rng.uniform(1e6, 1e7, n),
        "t_lost": np.where(status == 1, rng.uniform(0, 3e8, n), np.nan), "n_saturated": rng.integers(0, 400, n),
        "max_beta_variation": rng.uniform(0, 0.3, n), "voltage_mean": rng.uniform(2e4, 3e4, n),
        "voltage_peak": rng.uniform(5e4, 8e4, n), "success": status == 0, "status": status,
        "message": [f"run {i}" if s else "" for i, s in enumerate(status)]})
    bad = status == 3
    for c in ("max_distance", "mean_distance", "max_beta_variation", "voltage_mean", "voltage_peak"):
        tab.loc[bad, c] = np.nan
    ok_rows = np.flatnonzero(~bad)[:nan_outputs]
    tab.loc[ok_rows, ["voltage_mean", "voltage_peak"]] = np.nan
    return tab


@pytest.mark.parametrize("case", [dict(), dict(lost=3), dict(failed=2), dict(lost=2, failed=1),
                                  dict(nan_outputs=4), dict(lost=20, failed=0, nan_outputs=20)])
def test_statistics_equal_the_pandas_formulas(case):
    rng = np.random.default_rng(len(str(case)))
    tab = _table(20, rng, **case)
    got, ref = _statistics(tab, 20, 3653), _pandas_statistics(tab, 20, 3653)
    assert list(got) == list(ref)
    for k in ref:
        a, b = got[k], ref[k]
        assert type(a) is type(b) and (a == b or (a != a and b != b)), (k, a, b)
    assert _statistics(tab.iloc[:0], 0, 3653).keys() == ref.keys()
