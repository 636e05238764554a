"""The parametric studies of Quarta & Mengali (2016), Figs. 13 and 15, through the sweep layer,
and the figures drawn from their results."""

import numpy as np
import pytest

from esail.constants import AU, DAY, MM_S2
from esail.transfer import transfer_study
from esail.transfer.study import study_point_result


@pytest.fixture(scope="module")
def small_r1_study():
    return transfer_study("r1", np.array([0.8, 0.9, 1.2, 1.4]) * AU, a_c=1.0 * MM_S2, workers=1)


def test_fig13_small_study_converges_and_orders(small_r1_study):
    st = small_r1_study
    assert st.success, st.message
    ref, cla = st.tof("refined"), st.tof("classical")
    assert np.all(ref > cla)                         # the refined model is slower everywhere
    assert np.all(np.diff(ref[2:]) > 0) and np.all(np.diff(ref[:2]) < 0)   # farther is longer
    assert set(st.table["model"]) == {"refined", "classical"}


def test_study_points_recompute_with_their_trajectory(small_r1_study):
    res = study_point_result(small_r1_study, "refined", 2)
    assert res.success and res.history is not None
    assert res.tof == pytest.approx(small_r1_study.tof("refined")[2], rel=1e-9)


def test_plots_from_results(small_r1_study):
    from esail.plotting.transfer import (plot_control_law, plot_diagnostics, plot_eq49, plot_histories,
                                         plot_study, plot_trajectory)
    from esail.transfer import control_law_table, law_for

    res = study_point_result(small_r1_study, "refined", 2)
    assert plot_study(small_r1_study) is not None
    ax = plot_trajectory([res])
    styles = {line.get_linestyle() for line in ax.get_lines()}
    assert "--" in styles and "-" in styles                   # coast arcs dashed
    assert len(plot_diagnostics(res)) == 2 and len(plot_histories(res)) == 4
    assert plot_eq49(small_r1_study, small_r1_study.eq49("refined")) is not None
    assert plot_control_law([control_law_table(law_for("refined")[0])], "components") is not None


@pytest.mark.slow
@pytest.mark.parametrize("which", ["fig13", "fig15"])
def test_full_studies_converge(which):
    # (their duration is measured by bench/bench_transfer.py, not asserted: a busy machine is slower)
    if which == "fig13":
        vals = np.linspace(0.3, 1.6, 28) * AU
        st = transfer_study("r1", vals, a_c=1.0 * MM_S2, workers=None)
    else:
        st = transfer_study("a_c", np.linspace(1.0, 0.1, 19) * MM_S2, r1=1.524 * AU, workers=None)
    assert st.success, st.message
    if which == "fig15":
        ref = st.tof("refined") / DAY
        assert ref[-1] == pytest.approx(3281, rel=1e-3)


def test_studies_in_one_sweep_match_each_study_alone(small_r1_study):
    # the report runs Fig. 13 and Fig. 15 in one sweep: every chain is its own task, so a study's
    # points do not depend on the other study beside it
    from esail.transfer.study import transfer_studies

    r1 = np.array([0.8, 0.9, 1.2, 1.4]) * AU
    st_r1, st_ac = transfer_studies([{"param": "r1", "values": r1, "a_c": 1.0 * MM_S2, "models": ("refined",)},
                                     {"param": "a_c", "values": np.array([1.0, 0.9]) * MM_S2,
                                      "models": ("refined",)}], workers=1)
    assert st_r1.success and st_ac.success
    np.testing.assert_array_equal(st_r1.tof("refined"), small_r1_study.tof("refined"))
    assert st_ac.tof("refined")[1] > st_ac.tof("refined")[0]          # less thrust, longer
    assert list(st_r1.table["point_id"]) == [0, 1, 2, 3] and "pass_no" not in st_r1.table


def test_second_pass_with_its_first_answer_runs_no_cold_start(monkeypatch):
    # the cold starts beside the guesses ran on this problem in the first pass: with the point's
    # first answer given they are not run again (and the answer is the same)
    import esail.transfer.solve as solve
    from esail.transfer.targets import StudyCarry, study_point

    calls = []
    cold = solve.cold_start
    monkeypatch.setattr(solve, "cold_start", lambda *a, **k: (calls.append(a[1].name), cold(*a, **k))[1])
    first = study_point(1.524 * AU, 1.0 * MM_S2, "refined", key=7)
    assert first.success and calls == ["normal"] and set(first.carry.first) == {7}
    calls.clear()
    again = study_point(1.524 * AU, 1.0 * MM_S2, "refined", key=7, pass_no=2, guess=first.carry)
    assert again.success and calls == []
    assert again.outputs["tof"] == first.outputs["tof"]
    calls.clear()
    other = study_point(1.524 * AU, 1.0 * MM_S2, "refined", key=8, pass_no=2, guess=StudyCarry(first.carry.seed, 2, {}))
    assert other.success and calls == ["neighbour"]          # no first answer: the starts beside the guess
