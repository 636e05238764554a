"""The default call's economies (issue 18): a start that converges to a root found already stops
there, a twin extremal reuses its twin's checks, and effort="normal" stops at the first verified
extremal."""

import math

import numpy as np

from esail.constants import AU, MM_S2
from esail.scales import HELIO
from esail.transfer import min_time_transfer
from esail.transfer.hamiltonian import law_for, thrust_scale_nd
from esail.transfer.search import Search, consider, known_roots, lm_both
from esail.transfer.settings import DEFAULT_SETTINGS, Effort
from esail.transfer.shooting import ShootingProblem, _lands_on, lm_solve
from esail.transfer.starts import STARTS, _spiral_starts, spiral_start
from esail.transfer.work import WorkMeter


def _search(model="refined", r1=1.524):
    law, _ = law_for(model)
    meter = WorkMeter(DEFAULT_SETTINGS.max_work, DEFAULT_SETTINGS.time_limit)
    return Search(law, law.name, 1.0, r1, thrust_scale_nd(1.0 * MM_S2, law.exponent, HELIO), DEFAULT_SETTINGS, meter)


def test_a_start_stops_on_the_root_it_converges_to():
    s = _search()
    sp = s.shooting()
    first = lm_solve(sp, spiral_start(s, s.a_c_nd, *STARTS["refined"][0]), tol=1e-10, max_iter=50)
    assert first.success
    z2 = spiral_start(s, s.a_c_nd, *STARTS["refined"][1])
    alone = lm_solve(sp, z2, tol=1e-10, max_iter=50)
    landed = lm_solve(sp, z2, tol=1e-10, max_iter=50, known=(first.z,))
    # the start converges to the same root on its own: landing there changes nothing but the cost
    assert alone.success and np.max(np.abs(alone.z - first.z)) < 1e-8
    assert landed.success and landed.landed and not alone.landed
    assert np.array_equal(landed.z, first.z)
    assert landed.iterations < alone.iterations


def test_landing_needs_the_gauss_newton_step_to_reach_the_root():
    s = _search()
    sp = s.shooting()
    root = lm_solve(sp, spiral_start(s, s.a_c_nd), tol=1e-10, max_iter=50).z
    z = root + np.array([2e-4, -1e-4, 1e-4])
    F, J, _ = sp.evaluate(z)
    assert np.array_equal(_lands_on(z, F, J, (root,)), root)
    # another root (here a fictitious one 1e-3 away) is not taken for it
    assert _lands_on(z, F, J, (root + 1e-3,)) is None
    # far from every root (a large step) nothing is claimed
    zf = root + np.array([0.2, 0.1, -0.1])
    Ff, Jf, _ = sp.evaluate(zf)
    assert _lands_on(zf, Ff, Jf, (root,)) is None


def test_a_twin_extremal_reuses_the_checks_of_the_first():
    s = _search()
    sp = s.shooting()
    _spiral_starts(s, sp, Effort("all four", 4), math.inf)
    assert len(s.found) >= 2
    twins = [a for a in s.attempts if a.note.startswith("verified (the extremal of")]
    assert twins, [a.note for a in s.attempts]
    first = s.found[0]
    assert all(f.check is first.check for f in s.found if np.array_equal(f.z, first.z))
    assert len(known_roots(s, sp)) == len(s.found)
    # a converged run that is not a twin is verified afresh
    other = _search(r1=1.3)
    sp2 = other.shooting()
    res = lm_both(other, sp2, spiral_start(other, other.a_c_nd), 50)
    assert consider(other, sp2, res, "start") and other.attempts[-1].note == "verified"


def test_normal_effort_returns_the_first_verified_extremal_and_it_is_the_fastest():
    normal = min_time_transfer(AU, 1.524 * AU, 1.0 * MM_S2, "classical")
    assert normal.success and len([a for a in normal.attempts if a.verified]) == 1
    s = _search("classical")
    sp = s.shooting()
    _spiral_starts(s, sp, Effort("all four", 4), math.inf)
    assert math.isclose(normal.tof, s.fastest().tof, rel_tol=1e-9)
