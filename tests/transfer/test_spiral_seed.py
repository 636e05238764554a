"""The smoothed spiral seed (esail.transfer.spiral_seed): its Hamiltonian, its extremals and the
long classical spirals it starts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from esail.constants import AU, MM_S2
from esail.core.propagate import NUMPY_OPS
from esail.scales import HELIO
from esail.transfer import SearchSettings, eq49_flight_time, min_time_transfer
from esail.transfer.hamiltonian import hamiltonian, law_for, thrust_scale_nd
from esail.transfer.spiral_seed import SmoothedProblem, _propagator, smoothed_hamiltonian


def _states(n: int, seed: int = 3) -> np.ndarray:
    rng = np.random.default_rng(seed)
    y = rng.normal(size=(n, 8))
    y[:, 0] = rng.uniform(0.3, 1.6, n)
    y[:, 3] = 1.0 / np.sqrt(y[:, 0]) + 0.05 * rng.normal(size=n)
    return y


@pytest.mark.parametrize("model", ["classical", "refined"])
def test_smoothed_hamiltonian_tends_to_the_sharp_one(model):
    # eps -> 0: H of the thrust-on mode where its switching function is positive, else the
    # coast's (Quarta & Mengali 2016, Eqs. 17-18 with max(0, S))
    law, _ = law_for(model)
    on = law.modes[law.mode_index(-0.5 * math.pi)]
    off = next(m for m in law.modes if m.tau == 0.0)
    a_c = 0.1
    for y in _states(40):
        lam = math.hypot(y[6], y[7])
        s = on.k0_r * y[6] + on.k0_theta * y[7] + on.k1 * lam
        p = [a_c, on.k0_r, on.k0_theta, on.k1, 1e-9]
        sharp = hamiltonian(list(y), (on if s > 0 else off).pars(a_c), NUMPY_OPS)
        assert smoothed_hamiltonian(list(y), p, NUMPY_OPS) == pytest.approx(sharp, rel=1e-12, abs=1e-9)


def test_smoothed_extremal_keeps_its_hamiltonian():
    # the smoothed system is autonomous and Hamiltonian: H is constant along any extremal
    law, _ = law_for("classical")
    sp = SmoothedProblem(law, thrust_scale_nd(1.0 * MM_S2, 1.0, HELIO), 1.0, 0.5, 0.01)
    y0 = np.array([1.0, 0.0, 0.0, 1.0, -0.85, 0.0, math.cos(-1.8), math.sin(-1.8)])
    res = _propagator(0, 1e-12).propagate(y0, 0.0, 12.0, sp.pars)
    assert res.success
    h0 = smoothed_hamiltonian(list(y0), list(sp.pars), NUMPY_OPS)
    h1 = smoothed_hamiltonian(list(res.y_final), list(sp.pars), NUMPY_OPS)
    assert abs(h1 - h0) < 1e-9 * abs(h0)


def test_smoothed_seed_converges_on_a_long_classical_spiral():
    # classical (alpha_max = 30 deg), 1 au to 0.3 au at 0.3 mm/s^2, about 7 revolutions: no spiral
    # start converges and the older stages did not within 1e7 work units; the seed does within
    # a budget 25 times smaller
    budget = 4e5
    res = min_time_transfer(AU, 0.3 * AU, 0.3 * MM_S2, "classical", settings=SearchSettings(max_work=budget))
    assert res.success, res.message
    assert res.method.startswith("smoothed spiral seed")
    assert res.work < budget
    revs = (res.history.theta[-1] - res.history.theta[0]) / (2.0 * math.pi)
    assert 6.5 < revs < 8.0
    # Eq. (49) with the largest transverse thrust is a strict lower bound here: dh/dt = r a_theta
    # <= a_c r_E sin(alpha_max) for a thrust falling as 1/r
    law, _ = law_for("classical")
    t_low = eq49_flight_time(AU, 0.3 * AU, 0.3 * MM_S2, law=law)
    assert t_low < res.tof < 1.2 * t_low


@pytest.mark.slow
def test_smoothed_path_finds_the_chain_of_final_orbits_extremal():
    # the same extremal two ways: the smoothed path with the sharp shooting from its end (the
    # cold start's stage on this spiral), and the chain of final orbits (the stage that found it
    # before, as the Fig. 13 study runs it): classical, 1 au to 0.3 au at 1 mm/s^2, about 2
    # revolutions
    from esail.transfer.chain import chain_r1
    from esail.transfer.search import Search, consider
    from esail.transfer.shooting import lm_solve
    from esail.transfer.spiral_seed import smoothed_path
    from esail.transfer.work import WorkMeter

    law, _ = law_for("classical")
    st = SearchSettings()

    def search():
        return Search(law, law.name, 1.0, 0.3, thrust_scale_nd(1.0 * MM_S2, 1.0, HELIO), st,
                      WorkMeter(st.max_work, 1e6))

    s = search()
    p = smoothed_path(law, s.a_c_nd, 1.0, 0.3, meter=s.meter)
    assert p.success, p.message
    sp = s.shooting()
    assert consider(s, sp, lm_solve(sp, p.z, tol=st.residual_tol, max_iter=40), "smoothed path")
    assert s.meter.spent < 1e5
    c = search()
    chain_r1(c, st.max_work)
    assert c.found
    assert s.fastest().tof == pytest.approx(c.fastest().tof, rel=1e-8)


@pytest.mark.slow
def test_smoothed_seed_on_the_22_revolution_spiral():
    # issue 18's case: classical, 1 au to 0.3 au at 0.1 mm/s^2 (the chain of final orbits needed
    # 2.27e7 work units); the seed within 2e6, verified (boundary residual, H constant)
    res = min_time_transfer(AU, 0.3 * AU, 0.1 * MM_S2, "classical", settings=SearchSettings(max_work=2e6))
    assert res.success, res.message
    assert res.method.startswith("smoothed spiral seed")
    assert res.residual < 1e-8 and res.h_drift < 1e-8
    revs = (res.history.theta[-1] - res.history.theta[0]) / (2.0 * math.pi)
    assert 21.0 < revs < 23.0
    law, _ = law_for("classical")
    t_low = eq49_flight_time(AU, 0.3 * AU, 0.1 * MM_S2, law=law)
    assert t_low < res.tof < 1.05 * t_low
