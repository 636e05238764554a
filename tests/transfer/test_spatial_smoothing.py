"""The smoothed on-off law and the rescue of stalled moving-target continuations (issue 17: Earth-Venus
at 0.5 mm/s^2)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from esail.constants import DAY, MM_S2
from esail.core.propagate import NUMPY_OPS
from esail.errors import InputError
from esail.transfer.spatial.laws import spatial_hamiltonian, spatial_law
from esail.transfer.spatial.missions import body_transfer


def _states(n: int = 40) -> np.ndarray:
    rng = np.random.default_rng(7)
    y = rng.normal(size=(n, 12))
    y[:, :3] += np.array([1.0, 0.0, 0.0])        # away from the Sun
    return y


def test_smoothed_law_tends_to_the_sharp_one() -> None:
    """H* of the smoothed law lies within a_c (r_E/r) eps / 2 above the sharp law's (on or off,
    whichever is larger), and tends to it as eps -> 0."""
    law, a_c = spatial_law("refined", None, 1.0 * MM_S2)
    on, off = law.modes
    for y in _states():
        a_nd = 0.1
        sharp = max(spatial_hamiltonian(list(y), on.pars(a_nd), NUMPY_OPS, 1.0, on.kind),
                    spatial_hamiltonian(list(y), off.pars(a_nd), NUMPY_OPS, 1.0, off.kind))
        bound = a_nd / np.linalg.norm(y[:3]) * 0.5
        for eps in (1e-1, 1e-3, 1e-6):
            m = law.smoothed(eps).modes[0]
            h = spatial_hamiltonian(list(y), m.pars(a_nd), NUMPY_OPS, 1.0, m.kind)
            assert sharp - 1e-12 <= h <= sharp + bound * eps + 1e-12


def test_smoothed_law_has_one_mode_that_never_exits_and_refuses_other_laws() -> None:
    law, _ = spatial_law("refined", None, 1.0 * MM_S2)
    s = law.smoothed(0.05)
    assert len(s.modes) == 1 and s.modes[0].kind == "smooth" and s.modes[0].event == (0.0, 0.0, -1.0)
    assert law.modes[0].kind == "axial"         # the law itself is untouched
    for model in ("classical", "photon"):
        other, _ = spatial_law(model, None, 1.0 * MM_S2)
        with pytest.raises(InputError, match="law"):
            other.smoothed(0.05)
    with pytest.raises(InputError, match="eps"):
        law.smoothed(0.0)


def test_earth_venus_at_half_a_mm_s2_no_longer_needs_the_smoothed_rest() -> None:
    """On 2031-07-02 the phase stage used to stall at its first step, the leap failed and the smoothed
    law carried it to the rendezvous (662.50 days, 1.4e5 work units). The stall was heyoka missing
    switches on arcs that start exactly on their exit surface (tests/core/test_heyoka_zero_start.py);
    with the start window integrated as a leg of its own the sharp law's phase stage converges by
    itself to the same extremal, for about half the work (measured 662.5004 days, 7.5e4 units)."""
    res = body_transfer("earth", "venus", "2031-07-02", 0.5 * MM_S2)
    assert res.success, res.message
    notes = [a.start for a in res.transfer.attempts]
    assert not any("smoothed" in n for n in notes), notes
    assert res.tof / DAY == pytest.approx(662.5004, abs=1e-3)     # the smoothed route's time
    assert res.transfer.wait == 0.0
    # the arrival meets Venus
    assert np.linalg.norm(res.transfer.history.position[-1] - res.target_state[:3]) < 1e3


@pytest.mark.slow
def test_earth_venus_at_half_a_mm_s2_agrees_with_the_direct_method() -> None:
    """The rescued rendezvous of 2032-01-01 (the phase stage leapt over a vanishing coast arc) is
    what the 3-D collocation from it finds too (201 nodes: measured 548.8404 against 548.8406 days)."""
    from esail.bodies import BodyTrajectory
    from esail.transfer.spatial.boundary import StateDeparture, TargetArrival
    from esail.transfer.spatial.direct import DirectOptions3D, direct_transfer_3d
    from esail.transfer.spatial.missions import _Spanned, departure_epoch

    res = body_transfer("earth", "venus", "2032-01-01", 0.5 * MM_S2)
    assert res.success, res.message
    epoch = departure_epoch("2032-01-01")
    x0 = BodyTrajectory("earth", epoch).state_si(0.0)
    dep = StateDeparture(tuple(x0[:3]), tuple(x0[3:]))
    arr = TargetArrival(_Spanned(BodyTrajectory("venus", epoch)), "venus")
    d = direct_transfer_3d(dep, arr, 0.5 * MM_S2, guess=res.transfer, options=DirectOptions3D(nodes=201))
    assert d.success, d.message
    assert math.isclose(d.tof, res.tof, rel_tol=1e-5)


@pytest.mark.slow
def test_a_neighbouring_date_is_continued_in_the_departure_date() -> None:
    """Earth-Mercury at 1 mm/s^2: 2032-01-21 fails from a cold start and from its neighbour's
    extremal taken directly, and converges when that extremal (2032-01-11) is continued in the
    departure date (:mod:`esail.transfer.spatial.date_march`)."""
    from esail.transfer.spatial.date_march import Neighbour

    near = body_transfer("earth", "mercury", "2032-01-11", 1.0 * MM_S2)
    assert near.success, near.message
    carry = near.carry()
    assert isinstance(carry, Neighbour) and carry.epoch == near.departure_epoch
    res = body_transfer("earth", "mercury", "2032-01-21", 1.0 * MM_S2, guess=carry)
    assert res.success, res.message
    assert res.transfer.attempts[0].start == "the guess given"     # the continued extremal, verified
    assert abs(res.tof / DAY - near.tof / DAY) < 20.0               # the same family, 10 days on
    assert np.linalg.norm(res.transfer.history.position[-1] - res.target_state[:3]) < 1e3


def test_the_waiting_bound_flags_only_longer_extremals() -> None:
    from esail.transfer.results import Attempt
    from esail.transfer.spatial.waiting import WAITING_BOUND, longer_than_waiting

    attempts = [Attempt("planar solver", True, True, 0.0, 400 * DAY, 0, ""),
                Attempt(WAITING_BOUND, False, False, math.inf, 1000 * DAY, 0, "")]
    assert longer_than_waiting(attempts, 999 * DAY) == ""
    note = longer_than_waiting(attempts, 1001 * DAY)
    assert "local extremal" in note and "1000 days" in note
    assert longer_than_waiting(attempts[:1], 5000 * DAY) == ""      # no cold start, no bound
