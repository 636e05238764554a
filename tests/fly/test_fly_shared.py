"""Several laws on one transfer (esail.fly.fly_transfers): a flight shared only where it is provably
the same, and every result the bits of its own flight."""

import dataclasses
import math

import numpy as np
import pytest

from esail.attitude import from_case
from esail.attitude.averaged import with_tether_inertia
from esail.attitude.steering import SteeringLaw
from esail.constants import AU, DAY, MM_S2
from esail.fly import FlightOptions, coupled, fly_transfer, fly_transfers
from esail.transfer import min_time_transfer

pytest.importorskip("numba")


@pytest.fixture(scope="module")
def earth_mars():
    """MT's Earth-Mars transfer at a_c = 1 mm/s^2 (refined model): thrust, coast, thrust."""
    return min_time_transfer(AU, 1.524 * AU, 1.0 * MM_S2)


def _same(a, b) -> bool:
    """Field by field, arrays bitwise, nan equal to nan."""
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if dataclasses.is_dataclass(x):
            if not _same(x, y):
                return False
        elif isinstance(x, np.ndarray):
            if not np.array_equal(x, y, equal_nan=True):
                return False
        elif isinstance(x, float) and math.isnan(x):
            if not (isinstance(y, float) and math.isnan(y)):
                return False
        elif x != y:
            return False
    return True


def test_fly_transfers_shares_only_the_same_flight_and_gives_each_its_own_bits(earth_mars, monkeypatch):
    sail = with_tether_inertia(from_case("att-sail-3"))
    actuator = FlightOptions(coast="actuator", spin="held", rtol=1e-8)    # a loose tolerance: a short test
    cases = [(SteeringLaw(m_max=0.5, time_constant=DAY), actuator),
             (SteeringLaw(m_max=0.2, time_constant=DAY), actuator),         # the same flight: the need is ~2%
             (SteeringLaw(m_max=0.5, time_constant=DAY), FlightOptions(spin="held", rtol=1e-8)),   # coast held: another
             (SteeringLaw(m_max=1e-3, time_constant=DAY), actuator)]        # the bound saturates: another
    own = [fly_transfer(earth_mars, sail, law, opts) for law, opts in cases]
    flown = []
    propagate = coupled._propagate
    monkeypatch.setattr(coupled, "_propagate", lambda fl, *a: flown.append(fl) or propagate(fl, *a))
    shared = fly_transfers(earth_mars, sail, cases)
    assert len(flown) == 3                                    # the second case is the first's flight
    assert flown[0].track[0] < 0.2                            # the largest request over every evaluation
    assert own[1].status != own[3].status                     # the small bound does change the flight
    for a, b in zip(own, shared):
        assert _same(a, b)
