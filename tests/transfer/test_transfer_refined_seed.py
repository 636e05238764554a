"""The smoothed spiral seed on the refined law's shorter inward transfers (issue 18): Earth to
0.3 au at 1 mm/s^2, the slowest point of the 48-point grid, from a cold start without the chain
of final orbits."""

import pytest

from esail.constants import AU, MM_S2
from esail.transfer import SearchSettings, min_time_transfer


def test_refined_earth_to_03_au_by_the_seed_is_the_neighbours_extremal():
    # about 4 revolutions, ending on a coast arc just born: no spiral start converges, and the
    # cold start went through the chain of 24 final orbits (4.49e6 work units). The seed's third
    # start (t1 = 1.07 x Eq. 49) converges; the same extremal is reached independently by
    # continuing the 0.5 mm/s^2 transfer (found by a spiral start) in a_c
    cold = min_time_transfer(AU, 0.3 * AU, 1.0 * MM_S2, "refined")
    assert cold.success and cold.method.startswith("smoothed spiral seed"), cold.method
    assert cold.work < 3e5
    assert cold.residual < 1e-8 and cold.h_drift < 1e-8 and cold.structure_ok
    near = min_time_transfer(AU, 0.3 * AU, 0.5 * MM_S2, "refined")
    assert near.success and near.method.startswith("start"), near.method
    cont = min_time_transfer(AU, 0.3 * AU, 1.0 * MM_S2, "refined", guess=near)
    assert cont.success and cont.method.startswith("continued from the neighbour"), cont.method
    assert cold.tof == pytest.approx(cont.tof, rel=1e-8)


def test_refined_seed_not_run_under_one_revolution():
    # refined 1 au -> 0.8778 au at 1 mm/s^2 (0.3 revolutions by Eq. 49): the spiral starts fail,
    # and the continuation in a_c finds it with about 1e4 work units; the seed is skipped there
    res = min_time_transfer(AU, 0.8778 * AU, 1.0 * MM_S2, "refined")
    assert res.success, res.message
    assert not any(a.start.startswith("smoothed spiral seed") for a in res.attempts)


@pytest.mark.slow
def test_refined_seed_finds_the_chain_of_final_orbits_extremal():
    # the stage that found Earth to 0.3 au at 1 mm/s^2 before (the chain of final orbits, run
    # here as a stage) and the seed reach the same extremal
    from esail.scales import HELIO
    from esail.transfer.chain import chain_r1
    from esail.transfer.hamiltonian import law_for, thrust_scale_nd
    from esail.transfer.search import Search
    from esail.transfer.work import WorkMeter

    law, _ = law_for("refined")
    st = SearchSettings()
    c = Search(law, law.name, 1.0, 0.3, thrust_scale_nd(1.0 * MM_S2, 1.0, HELIO), st,
               WorkMeter(st.max_work, st.time_limit))
    chain_r1(c, st.max_work)
    assert c.found
    cold = min_time_transfer(AU, 0.3 * AU, 1.0 * MM_S2, "refined")
    assert cold.success and cold.method.startswith("smoothed spiral seed"), cold.method
    assert cold.tof == pytest.approx(c.fastest().tof, rel=1e-8)
