"""Indirect against direct: the minimum times of the shooting solver and of an independent
Hermite-Simpson collocation (CasADi + IPOPT) agree to 0.1% at points of both studies."""

import pytest

from esail.constants import AU, MM_S2
from esail.transfer import SearchSettings, min_time_transfer
from esail.transfer import direct

pytestmark = pytest.mark.skipif(not direct.available(), reason="CasADi is not installed")

MARS = 1.524 * AU


@pytest.mark.parametrize("model,a_c_mm_s2,r1_au", [
    ("refined", 1.0, 1.524),      # Fig. 15, one coast arc
    ("classical", 1.0, 1.524),    # Fig. 15, classical, four switches
    ("refined", 0.1, 1.524),      # Fig. 15/17, six-revolution spiral
    ("refined", 1.0, 0.5),        # Fig. 13, inward
])
def test_indirect_equals_direct_to_0p1_percent(model, a_c_mm_s2, r1_au):
    ind = min_time_transfer(AU, r1_au * AU, a_c_mm_s2 * MM_S2, model, settings=SearchSettings(n_output=801))
    assert ind.success, ind.message
    d = direct.direct_transfer(AU, r1_au * AU, a_c_mm_s2 * MM_S2, model, segments=100, initial=ind)
    assert d.success, d.message
    assert d.tof == pytest.approx(ind.tof, rel=1e-3)


@pytest.mark.parametrize("model,a_c_mm_s2", [("refined", 0.5), ("classical", 0.25)])
def test_direct_from_its_own_guess_is_never_faster(model, a_c_mm_s2):
    # IPOPT started from the tangential spiral (nothing from the indirect solution) finds the same
    # optimum or a slower local one: the indirect search kept the fastest
    ind = min_time_transfer(AU, MARS, a_c_mm_s2 * MM_S2, model)
    d = direct.direct_transfer(AU, MARS, a_c_mm_s2 * MM_S2, model, segments=100)
    assert d.success, d.message
    assert d.tof >= ind.tof * (1 - 1e-3)


def test_direct_multipliers_estimate_the_costates():
    ind = min_time_transfer(AU, MARS, 1.0 * MM_S2, "refined")
    d = direct.direct_transfer(AU, MARS, 1.0 * MM_S2, "refined", segments=100, initial=ind)
    import math

    lam = d.lam0_nd
    assert math.atan2(lam[3], lam[2]) == pytest.approx(ind.delta0, abs=0.03)


@pytest.mark.parametrize("model", ["refined", "classical"])
def test_the_expanded_graph_gives_the_same_optimum(model):
    # DirectOptions(expand=True): IPOPT on CasADi's scalar graph, the same iterates to rounding
    ind = min_time_transfer(AU, MARS, 1.0 * MM_S2, model, settings=SearchSettings(n_output=201))
    runs = [direct.direct_transfer(AU, MARS, 1.0 * MM_S2, model, segments=40, initial=ind,
                                   options=direct.DirectOptions(expand=expand)) for expand in (False, True)]
    assert all(d.success for d in runs), [d.message for d in runs]
    assert runs[0].iterations == runs[1].iterations
    assert runs[1].tof == pytest.approx(runs[0].tof, rel=1e-12)
