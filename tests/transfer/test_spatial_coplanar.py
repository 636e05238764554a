"""The coplanar circular special case of the 3-D solver against the planar solver (issue 16).

Between coplanar circles the 3-D minimum-time problem is the planar one of Quarta & Mengali (2016),
so :func:`esail.transfer.spatial.min_time_transfer_3d` must give the planar solver's flight times:
seeded with the planar extremal (``guess=``), and from a perturbed start with the departure phase
fixed, where its own shooting has to converge (out-of-plane costates included). Checked to
1e-6 relative on the grids of MT Fig. 13 (r1 = 0.3-1.6 au, a_c = 1 mm/s^2) and Fig. 15 (Earth-Mars,
a_c = 0.1-1 mm/s^2): a few points of each in the default run, the whole grids under ``slow``;
and the MT flight times of the report's numbers recomputed by the 3-D solver.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from esail.constants import AU, DAY, MM_S2
from esail.papers.mt_spatial import perturbed_fixed_phase
from esail.transfer import CircleLaw, min_time_transfer
from esail.transfer.spatial import circular_orbit, min_time_transfer_3d

RTOL = 1e-6
R13 = np.linspace(0.3, 1.6, 28)          # au: MT Fig. 13's radii, as in esail.papers.mt
AC15 = np.linspace(1.0, 0.1, 19)         # mm/s^2: MT Fig. 15's a_c values
R_MARS = 1.524                           # au
MODELS = ("refined", "classical")

# the default run's points (each planar cold start under ~2 s): (r1 [au], a_c [mm/s^2])
SUBSET = [pytest.param(float(r1), float(a_c), id=f"r1={r1:.3f}au-ac={a_c:.2f}") for r1, a_c in
          ((R13[4], 1.0), (R13[19], 1.0), (R13[27], 1.0), (R_MARS, AC15[0]), (R_MARS, AC15[12]), (R_MARS, AC15[18]))]


@functools.cache
def planar(model: str, r1_au: float, a_c_mm: float):
    res = min_time_transfer(AU, r1_au * AU, a_c_mm * MM_S2, model)
    assert res.success, res.message
    return res


def seeded_3d(p):
    return min_time_transfer_3d(circular_orbit(p.r0), circular_orbit(p.r1), p.a_c, p.model, guess=p)


def check_against_planar(p) -> list[str]:
    """Mismatches of the 3-D solver against the planar result ``p`` (empty when it agrees)."""
    where = f"{p.model}, r1 = {p.r1 / AU:.4f} au, a_c = {p.a_c / MM_S2:.3f} mm/s^2"
    s = seeded_3d(p)
    if not s.success:
        return [f"{where}: seeded: {s.message}"]
    q = perturbed_fixed_phase(s, p.model, p.r0, p.r1, p.a_c)
    if not q.success:
        return [f"{where}: perturbed: {q.message}"]
    bad = [f"{where}: {label} {r.tof_days:.6f} days against {p.tof_days:.6f}" for label, r in
           (("seeded", s), ("perturbed", q)) if abs(r.tof / p.tof - 1.0) > RTOL]
    if np.max(np.abs(q.history.position[:, 2])) > 1e-9 * AU:
        bad.append(f"{where}: the perturbed start left the plane")
    return bad


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("r1_au,a_c_mm", SUBSET)
def test_quarta2016_figs13_15_subset_3d_gives_the_planar_time(model, r1_au, a_c_mm):
    assert check_against_planar(planar(model, r1_au, a_c_mm)) == []


def test_the_perturbed_start_is_solved_by_the_3d_shooting():
    p = planar("refined", R_MARS, 1.0)
    s = seeded_3d(p)
    q = perturbed_fixed_phase(s, "refined", p.r0, p.r1, p.a_c)
    assert q.success and q.method == "the guess given"
    assert q.attempts[0].iterations > 3               # it did converge by itself
    assert q.tof == pytest.approx(p.tof, rel=RTOL) and q.nu0 == 0.0


def test_quarta2016_sec5_published_times_by_the_3d_solver():
    """The report's MT flight times (Sec. 5, Figs. 15 and 17) from the 3-D solver, with the
    report's tolerances: 3281 days at 0.1 mm/s^2 (to 0.1%; printed d, R to the printed digit),
    1500 days shorter and +30% with the classical model at 0.1 and 1 mm/s^2."""
    t = {(m, a): seeded_3d(planar(m, R_MARS, a)) for m in MODELS for a in (1.0, float(AC15[18]))}
    assert all(r.success for r in t.values())
    low = t[("refined", 0.1)]
    assert low.tof_days == pytest.approx(3281.0, abs=3.281)
    assert low.tof == pytest.approx(planar("refined", R_MARS, 0.1).tof, rel=RTOL)
    printed = min_time_transfer(AU, R_MARS * AU, 0.1 * MM_S2, CircleLaw(0.7477, 0.2523), guess=planar(
        "refined", R_MARS, 0.1), effort="quick")
    p3 = min_time_transfer_3d(circular_orbit(AU), circular_orbit(R_MARS * AU), 0.1 * MM_S2,
                              CircleLaw(0.7477, 0.2523), guess=printed)
    assert p3.success and p3.tof == pytest.approx(printed.tof, rel=RTOL)
    assert p3.tof_days == pytest.approx(3281.0, abs=0.5)
    assert (low.tof - t[("classical", 0.1)].tof) / DAY == pytest.approx(1500.0, abs=50.0)
    assert 100.0 * (t[("refined", 1.0)].tof / t[("classical", 1.0)].tof - 1.0) == pytest.approx(30.0, abs=2.0)


def _grid_mismatches(study) -> list[str]:
    from esail.transfer.study import study_point_result

    bad = []
    for model in MODELS:
        for i in range(len(study.values)):
            p = study_point_result(study, model, i, n_output=2)
            bad += check_against_planar(p) if p.success else [f"{model} point {i}: planar {p.message}"]
    return bad


@pytest.mark.slow
def test_quarta2016_fig13_whole_grid_3d_gives_the_planar_time():
    from esail.transfer.study import transfer_study

    study = transfer_study("r1", R13 * AU, a_c=1.0 * MM_S2, workers=None)
    assert _grid_mismatches(study) == []


@pytest.mark.slow
def test_quarta2016_fig15_whole_grid_3d_gives_the_planar_time():
    from esail.transfer.study import transfer_study

    study = transfer_study("a_c", AC15 * MM_S2, r1=R_MARS * AU, workers=None)
    assert _grid_mismatches(study) == []


def test_a_short_coast_from_a_start_on_its_exit_surface_is_not_run_through():
    """A perturbed-start extremal of the Fig. 15 point 1.524 au, a_c = 0.3 mm/s^2 (the unknowns as
    the shooting converged to them): its 0.17-unit coast starts on the coast's exit surface, where
    heyoka missed the coast's end within its first step and the plain re-integration ran on coasting
    (modes [0, 1], boundary residual 2.69) while the tangent one switched back. With the start
    window as a leg of its own (esail.core.propagate.lead_in_edges) both integrations agree."""
    from esail.scales import HELIO
    from esail.transfer.hamiltonian import thrust_scale_nd
    from esail.transfer.spatial.boundary import OrbitArrival, OrbitDeparture
    from esail.transfer.spatial.laws import spatial_law
    from esail.transfer.spatial.shooting import SpatialProblem

    law, a_c = spatial_law("refined", None, 0.0002999999999999999)
    prob = SpatialProblem(law, thrust_scale_nd(a_c, law.exponent, HELIO), OrbitDeparture(circular_orbit(AU), nu=0.0),
                          OrbitArrival(circular_orbit(227987154946.80002)))
    z = np.array([0.8024416842420908, 0.006124842239608277, -1.8973926179239384e-23, 0.006124842263293364,
                  0.9999812429777626, 1.613946951744567e-22, 2.9432634073991095, 12.54237748420776])
    F0, _, plain = prob.evaluate(z, jacobian=False)
    F1, _, tangent = prob.evaluate(z, jacobian=True)
    assert plain.modes == tangent.modes == [0, 1, 0]
    assert 0.17 < plain.switch_t[1] - plain.switch_t[0] < 0.171
    assert np.max(np.abs(F0)) < 1e-9 and np.max(np.abs(F1)) < 1e-9
