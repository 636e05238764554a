"""An arrival date fixed with the departure free in a window (issue 17): the latest departure
whose minimum-time transfer arrives on the date; the bracketing and the root on a model of the
flight time, the inputs, and one real case under -m slow."""

import math

import numpy as np
import pytest

from esail.constants import DAY, MM_S2
from esail.errors import InputError
from esail.transfer.spatial.arrival_date import (TOLERANCE, ArrivalDateStatus, _latest_bracket, arrival_on,
                                                 regula_falsi)


class _Model:
    """arrival(d) = d + T(d) for a smooth flight time that falls with the departure."""

    def __init__(self, t_a):
        self.t_a, self.solves = t_a, 0

    def arrival(self, e):
        self.solves += 1
        return e + (500.0 - 0.3 * e / DAY - 1e-4 * (e / DAY) ** 2) * DAY


def test_the_root_of_the_arrival_is_found_in_few_steps():
    m = _Model(700.0 * DAY)
    epochs = np.linspace(0.0, 400.0 * DAY, 9)
    f = np.array([m.arrival(e) for e in epochs]) - m.t_a
    bracket = _latest_bracket(epochs, f)
    d = regula_falsi(lambda e: m.arrival(e) - m.t_a, *bracket, 16)
    assert abs(m.arrival(d) - m.t_a) < TOLERANCE
    assert m.solves < 9 + 12


def test_the_latest_of_two_crossings_is_taken():
    epochs = np.arange(6.0)
    f = np.array([-1.0, 1.0, 2.0, 1.0, -1.0, -2.0])        # crosses up at 0.5, down at 3.5
    assert _latest_bracket(epochs, f)[:1] == (3.0,)
    assert _latest_bracket(epochs, np.array([1.0, 2.0, np.nan, 3.0, 1.0, 2.0])) is ArrivalDateStatus.TOO_EARLY
    assert _latest_bracket(epochs, -np.ones(6)) is ArrivalDateStatus.TOO_LATE
    assert _latest_bracket(epochs, np.full(6, np.nan)) is ArrivalDateStatus.NOT_CONVERGED


def test_inputs_are_checked():
    with pytest.raises(InputError, match="before the arrival date"):
        arrival_on("earth", "mars", "2033-01-01", "2032-01-01", "2033-06-01", MM_S2)
    with pytest.raises(InputError, match="after the start"):
        arrival_on("earth", "mars", "2034-01-01", "2032-06-01", "2032-01-01", MM_S2)
    with pytest.raises(InputError, match="dates"):
        arrival_on("earth", "mars", "2034-01-01", "2032-01-01", "2032-06-01", MM_S2, dates=1)


@pytest.mark.slow  # some ten DE421 rendezvous solves: minutes on two cores
def test_earth_mars_arriving_on_a_date():
    # measured: leaving on 2032-02-15 ... 2032-03-31 (4 dates) arrives from 2034-06-13 to 2034-09-07
    # (Mars behind the free-phase arrival point; in 2031-01 it is ahead, the departure slips and
    # every date of that window arrives on one date, 2032-08-18)
    res = arrival_on("earth", "mars", "2034-07-20", "2032-02-15", "2032-03-31", 1.0 * MM_S2, dates=4)
    assert res.success and res.status is ArrivalDateStatus.OK, res.message
    assert abs(res.transfer.arrival_epoch - res.arrival_epoch) <= TOLERANCE
    assert res.transfer.success and res.transfer.miss()[0] < 1e3
    # every scanned departure after the one found arrives after the date
    later = res.epochs > res.departure_epoch
    assert np.all(res.arrivals[later & np.isfinite(res.arrivals)] > res.arrival_epoch)
