"""The compiled evaluation's unrolled recurrence for heyoka's default order (16 coefficients) gives
the general recurrence's values bit for bit: a zero leading coefficient in front (17 of them) makes
the general path take exactly the same multiply-adds (0 * h + c_15 = c_15)."""

from __future__ import annotations

import numpy as np
import pytest

from esail.core.propagate import taylor


@pytest.mark.parametrize("n_state", [4, 6])
def test_sixteen_coefficients_equal_the_general_recurrence(n_state):
    rng = np.random.default_rng(11)
    n_steps = 60
    times = np.concatenate(([0.0], np.cumsum(rng.uniform(0.2, 0.9, n_steps))))
    tcs = rng.normal(size=(n_steps, n_state, 16)) / np.arange(1, 17) ** 2
    padded = np.concatenate((tcs, np.zeros((n_steps, n_state, 1))), axis=2)
    ts = np.sort(rng.uniform(0.0, times[-1], 3 * taylor.COMPILED_MIN))
    ts[:5] = times[:5]                       # times on step boundaries too
    ts.sort()
    got = taylor.evaluate(times, tcs, ts)
    ref = taylor.evaluate(times, padded, ts)
    assert np.array_equal(got, ref)
    assert not np.array_equal(got, taylor.evaluate(times, tcs[:, :, :15], ts))   # the order matters
    bad = tcs.copy()
    bad[7, 1, 3] = np.inf
    out = np.empty_like(got)
    assert taylor.evaluate_into(times, tcs, ts, out) and not taylor.evaluate_into(times, bad, ts, out)
