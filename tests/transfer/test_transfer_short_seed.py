"""The smoothed spiral seed on the classical law's shorter inward transfers (issue 18): the cold
start reaches the extremal that a continuation from a neighbour reaches, with little work."""

import numpy as np
import pytest

from esail.constants import AU, MM_S2
from esail.transfer import min_time_transfer


def test_seed_beyond_r1_reaches_the_neighbours_extremal():
    # classical, 1 au -> 0.3481 au at 1 mm/s^2 (Fig. 13's second radius): the seed's first solve
    # fails at r1 (a fold of the sharp family lies next to it) and is made at the farther orbit,
    # then walked back in r1; the cold start went through the chain of final orbits before
    # (1.4e6 work units). The same extremal as the continuation from the 0.3 au transfer.
    r1 = np.linspace(0.3, 1.6, 28)[1] * AU
    cold = min_time_transfer(AU, r1, 1.0 * MM_S2, "classical")
    assert cold.success and cold.method.startswith("smoothed spiral seed"), cold.method
    assert cold.work < 2e5
    near = min_time_transfer(AU, 0.3 * AU, 1.0 * MM_S2, "classical")
    assert near.success, near.message
    cont = min_time_transfer(AU, r1, 1.0 * MM_S2, "classical", guess=near)
    assert cont.success and cont.method.startswith("continued from the neighbour"), cont.method
    assert cold.tof == pytest.approx(cont.tof, rel=1e-9)


def test_seed_fails_cheaply_under_a_tenth_of_a_revolution():
    # classical 1 au -> 0.974 au at 1 mm/s^2 (0.03 revolutions): no smoothed start converges, at
    # r1 or beyond it; the cold start goes on to its other stages (the attempt says why)
    res = min_time_transfer(AU, 0.974 * AU, 1.0 * MM_S2, "classical")
    assert res.success, res.message
    seed = [a for a in res.attempts if a.start.startswith("smoothed spiral seed")]
    assert len(seed) == 1 and not seed[0].converged
    assert "no start of the smoothed problem converged" in seed[0].note
