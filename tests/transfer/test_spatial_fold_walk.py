"""The pseudo-arclength walk through folds (spatial/fold_walk.py; issue 17: Earth-Mercury at
0.5 mm/s^2, whose stand-in deformation into the body folds twice on the smoothed law)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from esail.constants import DAY, MM_S2
from esail.transfer.results import Attempt
from esail.transfer.spatial.fold_walk import WalkSettings, walk
from esail.transfer.work import WorkMeter


@dataclass(frozen=True)
class _SCurve:
    """A stand-in for a shooting problem with an S-shaped family: F = z_i (i < 6) and
    F_6 = p - 1/2 - (x^3 - 3 x) / 5 with x = z_6, so that p rises to 0.9 at x = -1 (a fold), falls
    to 0.1 at x = 1 (a second fold), and rises again; p = 1 has one root only, on the last branch."""

    p: float
    meter: WorkMeter
    max_step: tuple = (1.0,) * 7

    def clip(self, z: np.ndarray) -> np.ndarray:
        return np.array(z, float)

    def evaluate(self, z: np.ndarray, jacobian: bool = True):
        x = float(z[6])
        F = np.concatenate([z[:6], [self.p - 0.5 - (x ** 3 - 3.0 * x) / 5.0]])
        if not jacobian:
            return F, None, None
        J = np.eye(7)
        J[6, 6] = -(3.0 * x ** 2 - 3.0) / 5.0
        return F, J, None


def _root(p: float) -> np.ndarray:
    """The real roots x of p - 1/2 - (x^3 - 3x)/5 = 0."""
    r = np.roots([1.0, 0.0, -3.0, 5.0 * (0.5 - p)])
    return np.sort(r[np.abs(r.imag) < 1e-9].real)


def test_the_walk_passes_two_folds_to_the_only_root_at_the_end() -> None:
    meter = WorkMeter(1e9, 1e9)
    x0 = _root(0.0)
    assert x0.size == 1            # p = 0: one branch only, before the first fold
    z0 = np.zeros(7)
    z0[6] = x0[0]
    attempts: list[Attempt] = []
    z = walk(lambda p: _SCurve(p, meter), z0, "S-curve", attempts, meter)
    assert z is not None, attempts[-1].note
    end = _root(1.0)
    assert end.size == 1 and end[0] > 1.0          # the last branch, beyond both folds
    assert abs(z[6] - end[0]) < 1e-9 and np.max(np.abs(z[:6])) < 1e-12
    assert attempts[-1].verified and "2 fold(s) passed" in attempts[-1].note


def test_the_walk_reports_a_budget_spent() -> None:
    meter = WorkMeter(1.0, 1e9)
    meter.spent = 2.0
    attempts: list[Attempt] = []
    z0 = np.zeros(7)
    z0[6] = _root(0.0)[0]
    assert walk(lambda p: _SCurve(p, meter), z0, "S-curve", attempts, meter, WalkSettings()) is None
    assert not attempts[-1].converged and "work budget spent" in attempts[-1].note


@pytest.mark.slow
@pytest.mark.parametrize("date,a_c_mm_s2,low,high,walked", [
    # measured: 1157.31 days (free-phase orbit 0.25 of the way); since the lead-in legs of session 11
    # (docs/design.md, "Arcs that start on their exit surface") the plain third cold start gets the same
    # 1157.31 days without the walk
    ("2031-01-01", 0.5, 1100.0, 1250.0, False),
    ("2031-07-02", 0.5, 1200.0, 1350.0, True),     # measured: 1280.59 days (the orbit all the way)
    ("2033-07-02", 0.5, 1150.0, 1300.0, True),     # measured: 1231.26 days (half way)
    ("2033-07-02", 1.0, 620.0, 720.0, True),       # measured: 672.06 days (half way)
])
def test_mercury_converges_by_the_walk_where_every_cold_start_failed(date: str, a_c_mm_s2: float, low: float,
                                                                     high: float, walked: bool) -> None:
    """Before: not converged after three cold starts (the stand-in's deformation into Mercury, or
    on 2031-07-02 the phase stage, stalls, and the smoothed rest too). With the stalls walked the
    stand-in's deformation passes two folds on the smoothed law; the result is not longer than
    the waiting bound of the cold start that found it."""
    from esail.transfer.spatial.missions import body_transfer

    res = body_transfer("earth", "mercury", date, a_c_mm_s2 * MM_S2)
    assert res.success, res.message
    starts = [a.start for a in res.transfer.attempts]
    assert any("walked through their folds" in n for n in starts) == walked, starts
    if walked:
        assert any("fold(s) passed" in a.note and a.verified for a in res.transfer.attempts)
    assert "local extremal" not in res.message
    assert low < res.tof / DAY < high
    assert np.linalg.norm(res.transfer.history.position[-1] - res.target_state[:3]) < 1e3


@pytest.mark.slow
def test_mercury_at_1_mm_s2_on_2033_07_02_agrees_with_the_direct_method() -> None:
    """The walked rendezvous (measured: 672.0608 days) against the 3-D collocation started from it:
    672.0927 days on 501 nodes (4.7e-5; at 0.5 mm/s^2 on 2031-01-01 IPOPT does not converge on
    501 nodes in its 3000 iterations)."""
    import math

    from esail.transfer.spatial.missions import body_transfer
    from test_spatial_sharpen import _direct_tof

    res = body_transfer("earth", "mercury", "2033-07-02", 1.0 * MM_S2)
    assert res.success, res.message
    assert math.isclose(_direct_tof(res, "mercury", "2033-07-02", 501), res.tof, rel_tol=1e-4)
