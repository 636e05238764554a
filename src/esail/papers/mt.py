"""Quarta & Mengali (2016), "Minimum-time trajectories of electric sail with advanced thrust model".

Parts: the thrust models (Secs. 2 and 4: Figs. 3, 5, 6, 10, 11 and the numbers of Eqs. 29-30,
41-42); the optimal control law (Figs. 7-9); the minimum-time transfers (Sec. 5: Figs. 13-18,
Eq. 49 and the published flight times), computed by :mod:`esail.transfer`; five of their
extremals against direct collocation; the 3-D solver (:mod:`esail.papers.mt_spatial`: the
coplanar case against the planar solver, an ideal photon sail against the E-sail, Kelley's
Earth-Mars problem of an ideal sail; then the escapes to 100 au). The Fig. 13 and Fig. 15 studies
are two shared results of the paper (:meth:`~esail.papers.base.Paper.shares`): computed once
each, as tasks of their own, when the parts run in parallel; by the first part that needs them
(in one sweep) when they run in order.
"""

from __future__ import annotations

import math

import numpy as np

from ..constants import DEG, MM_S2
from .. import plotting, thrust  # lazy packages: the report's process imports no matplotlib or scipy
from .base import Paper, PartContext, register_paper

MT = register_paper(Paper(
    "MT",
    "Minimum-time trajectories of electric sail with advanced thrust model",
    "A. A. Quarta, G. Mengali, Aerospace Science and Technology 55 (2016) 419-430",
    pending="",
))


@MT.part("Thrust models (Secs. 2 and 4)", independent=True)
def thrust_models(ctx: PartContext) -> None:
    a_c = 1.0 * MM_S2
    refined = thrust.get_model("refined", a_c=a_c)
    circle = thrust.get_model("circle", a_c=a_c)
    opt = _thrust_numbers(ctx, refined, circle)
    _thrust_figures(ctx, refined, circle, opt)


def _thrust_numbers(ctx: PartContext, refined, circle):
    """The published numbers of the refined model and its circle form; returns the optimal-pitch table."""
    g90 = refined.gamma(0.5 * math.pi)
    ctx.number("Eq. (29)", "circle centre d = [gamma(0) + gamma(90 deg)]/2", "", "0.7477", circle.d,
               reason="the polynomial gives d = 0.747807: MT rounds it down to 0.7477 (four digits: 0.7478; "
                      "docs/papers-notes.md#mt-d-r)")
    ctx.number("Eq. (30)", "circle radius R = [gamma(0) - gamma(90 deg)]/2", "", "0.2523", circle.R,
               reason="the polynomial gives R = 0.252193: MT rounds it up to 0.2523 (four digits: 0.2522; "
                      "docs/papers-notes.md#mt-d-r)")
    ctx.number("Sec. 2", "minimum gamma, at alpha_n = 90 deg ('about 0.5')", "", "0.5", g90, tol=0.05)
    ctx.number("Eq. (41)", "thrust-off primer angle arccos(-R/d)", "deg", "109.7", circle.thrust_off_angle / DEG)
    ctx.number("Eq. (42)", "maximum cone angle of the optimal law arccos(-R/d) - 90 deg ('about 20')", "deg", "20",
               circle.alpha_max_optimal / DEG, tol=0.5)
    x_max, a_max = refined.pitch_at_cone_max, refined.cone_angle_max
    ctx.number("Sec. 2, Fig. 3", "maximum polynomial cone angle ('slightly less than 20')", "deg", "20",
               a_max / DEG, tol=0.5)
    ctx.number("Sec. 2, Fig. 3", "pitch angle of the maximum cone angle ('about 55')", "deg", "55", x_max / DEG)
    ctx.number("Sec. 2, Fig. 3", "gamma at the maximum cone angle ('about 0.7')", "", "0.7",
               refined.gamma(x_max), tol=0.05)
    ctx.number("Sec. 2", "cone angle at alpha_n = 20 deg, where alpha = alpha_n/2 still holds", "deg", "10",
               refined.cone_angle(20 * DEG) / DEG, tol=0.5)
    ctx.number("Sec. 5, Eq. (49)", "gamma_bar = gamma(45 deg)", "", "0.7891", refined.gamma(45 * DEG),
               reason="the polynomial gives 0.789012 (four digits: 0.7890); MT prints 0.7891 "
                      "(docs/papers-notes.md#mt-gamma-alpha-bar)")
    ctx.number("Sec. 5, Eq. (49)", "alpha_bar = alpha(45 deg)", "deg", "18.6", refined.cone_angle(45 * DEG) / DEG,
               reason="the polynomial gives 18.660 deg (two decimals: 18.66); MT truncates to 18.6 "
                      "(docs/papers-notes.md#mt-gamma-alpha-bar)")

    opt = thrust.optimal_pitch_table(refined, num=181)
    ctx.number("Fig. 6(b), Eq. (26)", "critical primer angle delta_tilde, numerical maximum of H' ('about 110')",
               "deg", "110", opt.delta_tilde / DEG)
    on = np.abs(opt.delta) <= opt.delta_tilde
    dev = np.max(np.abs(opt.alpha_n_star[on] - 0.5 * opt.delta[on])) / DEG
    ctx.number("Fig. 6(a)", "largest |alpha_n* - delta/2| with the thrust on (the paper: 'linear')", "deg", "0",
               dev, tol=0.5)
    ctrl = circle.optimal_control(np.linspace(-math.pi, math.pi, 3601))
    i_best = int(np.argmax(np.abs(ctrl["a_theta"])))
    ctx.number("Fig. 9, Eq. (44)", "|delta| of the largest transverse thrust", "deg", "90",
               abs(ctrl["nu"][i_best]) / DEG, tol=0.1)
    return opt


def _thrust_figures(ctx: PartContext, refined, circle, opt) -> None:
    """The circle form against the polynomial, and Figs. 3, 5, 6, 10 and 11."""
    linear = thrust.get_model("classical", a_c=refined.a_c, alpha_max=45.0 * DEG)  # alpha = alpha_n/2 on [0, 90] deg
    t_ref = thrust.tabulate(refined, num=361)
    t_ref_signed = thrust.tabulate(refined, num=721, signed=True)
    t_circle = thrust.tabulate(circle, num=361)
    t_circle_signed = thrust.tabulate(circle, num=721, signed=True)
    t_linear = thrust.tabulate(linear, num=361)
    err_alpha = np.max(np.abs(t_ref.alpha - t_circle.alpha)) / DEG
    err_gamma = np.max(np.abs(t_ref.gamma - t_circle.gamma))
    ctx.note(
        f"Circle form against the polynomial (Fig. 11) on [0, 90] deg: largest cone-angle difference "
        f"{err_alpha:.3f} deg, largest gamma difference {err_gamma:.4f}. The polynomial's own edge: its raw "
        f"cone angle at 90 deg is {thrust.RefinedModel.cone_angle_raw(0.5 * math.pi) / DEG:.3f} deg and it crosses zero "
        f"at {thrust.RefinedModel.cone_zero_crossing() / DEG:.2f} deg; esail holds the cone angle at 0 beyond the "
        f"crossing. The numerical optimum of H' gives delta_tilde = {opt.delta_tilde / DEG:.2f} deg = 90 deg + "
        f"the polynomial's maximum cone angle, against arccos(-R/d) = {circle.thrust_off_angle / DEG:.2f} deg "
        f"for the circle form."
    )

    fig, (a, b) = plotting.new_axes(2)
    plotting.plot_cone_angle([t_ref, t_linear], ax=a, labels=["refined (Eq. 4)", r"$\alpha = \alpha_n/2$"])
    plotting.plot_gamma([t_ref], ax=b, labels=["refined (Eq. 6)"])
    ctx.figure("MT-fig3", "Fig. 3", "Cone angle (a) and dimensionless thrust (b) of the refined model "
               "against the pitch angle on [0, 90] deg; the dotted line is the linear law of the older model.", fig)

    fig, (a, b) = plotting.new_axes(2)
    plotting.plot_cone_angle([t_ref_signed], ax=a, labels=["refined, signed (Eq. 9)"])
    plotting.plot_gamma([t_ref_signed], ax=b, labels=["refined (Eq. 10)"])
    ctx.figure("MT-fig5", "Fig. 5", "Signed planar form: the cone angle is odd and gamma even in the pitch "
               "angle on [-90, 90] deg.", fig)

    fig, (a, b) = plotting.new_axes(2)
    plotting.plot_optimal_pitch(opt, axes=[a, b])
    ctx.figure("MT-fig6", "Fig. 6", "Pitch angle maximising H' (golden section and parabolic interpolation) "
               "against the primer cone angle (a), and the maximum of H' (b); dashed: delta_tilde.", fig)

    fig, (a,) = plotting.new_axes(1, size=(5.5, 5.0))
    plotting.plot_locus([t_ref_signed, t_circle_signed], ax=a, labels=["refined polynomial", "circle (Eqs. 29-35)"])
    ctx.figure("MT-fig10", "Fig. 10", "Normalised transverse and radial thrust for pitch angles in [-90, 90] deg; "
               "dotted rays are lines of constant cone angle. The circle has centre (0, d) and radius R.", fig)

    fig, (a, b) = plotting.new_axes(2)
    plotting.plot_cone_angle([t_ref, t_circle], ax=a, labels=["polynomial (Eq. 4)", "circle (Eq. 34)"])
    plotting.plot_gamma([t_ref, t_circle], ax=b, labels=["polynomial (Eq. 6)", "circle (Eq. 33)"])
    ctx.figure("MT-fig11", "Fig. 11", "The polynomial model against its analytical circle form with "
               "nu = 2 alpha_n: cone angle (a) and gamma (b).", fig)


# --- minimum-time transfers (Secs. 3-5) -----------------------------------------------------

# Tolerance of the H drift (docs/design.md, "Invariants in the report"): the transfer solver's own
# acceptance bound for an indirect extremal (SearchSettings.h_drift_accept of esail.transfer.settings). The direct
# collocation cross-check is not a propagation and has no invariant here.
H_TOL = 1e-8
H_NAME = "H (maximised Hamiltonian, H/H(t0) - 1)"


def _study_invariant(ctx: PartContext, st, label: str):
    """One invariant record per study: the largest H drift over its verified indirect extremals."""
    t = st.table
    ok = t[t["success"].astype(bool)]
    ind = ok[ok["solver"].astype(str) != "direct"] if "solver" in ok else ok
    drift = float(np.max(ind["h_drift"].to_numpy(dtype=float))) if len(ind) else float("nan")
    return ctx.invariant(f"{label}: {len(ind)} extremals ({', '.join(st.models)})", H_NAME, drift, H_TOL)


def _r1_values() -> np.ndarray:
    from ..constants import AU

    return np.linspace(0.3, 1.6, 28) * AU   # 28 radii (r1 = 1 au, no transfer, is not among them)


#: The keys of ``ctx.shared`` under which the Fig. 13 study and the Fig. 15 study are left for the
#: parts that use them (:func:`studies`).
FIG13_KEY = "MT Fig. 13 study"
FIG15_KEY = "MT Fig. 15 study"


def _ac_values() -> np.ndarray:
    return np.linspace(1.0, 0.1, 19) * MM_S2   # Fig. 15's a_c values


def _specs() -> tuple[dict, dict]:
    from ..constants import AU

    return ({"param": "r1", "values": _r1_values(), "a_c": 1.0 * MM_S2},
            {"param": "a_c", "values": _ac_values(), "r1": 1.524 * AU})


def fig13_fig15_studies():
    """The Fig. 13 study (r1 = 0.3-1.6 au, a_c = 1 mm/s^2) and the Fig. 15 study (Earth-Mars,
    a_c = 1-0.1 mm/s^2), both models, through the sweep layer.

    Returns
    -------
    tuple
        (st13, st15, ac_vals): the two :class:`~esail.transfer.study.TransferStudy` objects and
        the a_c values of Fig. 15 [m/s^2].
    """
    from ..transfer.study import transfer_studies

    # one sweep: the six chains of the two studies share one pool of workers
    st13, st15 = transfer_studies(list(_specs()), workers=None)
    return st13, st15, _ac_values()


def fig13_study():
    """The Fig. 13 study alone, its chains in order in this process: a task of the parallel report
    (a chain is its own task of the sweep, so its points are the same alone, in order, or in
    the sweep of both studies).

    Returns
    -------
    TransferStudy
        The study.
    """
    from ..transfer.study import transfer_studies

    return transfer_studies([_specs()[0]], workers=1)[0]


def fig15_study():
    """The Fig. 15 study alone, its chains in order in this process (as :func:`fig13_study`).

    Returns
    -------
    TransferStudy
        The study.
    """
    from ..transfer.study import transfer_studies

    return transfer_studies([_specs()[1]], workers=1)[0]


def studies(ctx: PartContext) -> tuple:
    """(st13, st15, ac_vals): the studies from ``ctx.shared``, computed and left there where missing
    (both in one sweep where both are: the serial report, or a part run alone).

    Parameters
    ----------
    ctx : PartContext
        The part's context.

    Returns
    -------
    tuple
        The Fig. 13 study, the Fig. 15 study and Fig. 15's a_c values [m/s^2].
    """
    from ..transfer.study import transfer_studies

    if FIG13_KEY not in ctx.shared and FIG15_KEY not in ctx.shared:
        ctx.shared[FIG13_KEY], ctx.shared[FIG15_KEY], _ = fig13_fig15_studies()
    for key, spec in zip((FIG13_KEY, FIG15_KEY), _specs()):
        if key not in ctx.shared:
            ctx.shared[key] = transfer_studies([spec], workers=None)[0]
    return ctx.shared[FIG13_KEY], ctx.shared[FIG15_KEY], _ac_values()


# the two studies are tasks of their own in the parallel report, the longest ones
MT.shares(FIG13_KEY, fig13_study, cost=15.0)
MT.shares(FIG15_KEY, fig15_study, cost=14.0)


@MT.part("Optimal control law (Sec. 3.1 and 4: Figs. 7-9, 12)", independent=True)
def control_law(ctx: PartContext) -> None:
    from ..plotting.transfer import plot_control_law, plot_thrust_off
    from ..transfer import CircleLaw, PolynomialLaw, control_law_table, law_for

    law = law_for("refined")[0]
    assert isinstance(law, CircleLaw)
    t_circle = control_law_table(law, num=721)
    t_poly = control_law_table(PolynomialLaw(), num=181)
    on = t_poly.tau > 0
    dev = np.max(np.abs(t_poly.alpha_n[on] - 0.5 * t_poly.delta[on])) / DEG
    i_best = int(np.argmax(np.abs(t_circle.a_theta)))
    ctx.number("Fig. 8, Eq. (38)", "largest optimal cone angle |alpha*| ('about 20')", "deg", "20",
               np.max(np.abs(np.where(t_circle.tau > 0, t_circle.alpha, 0.0))) / DEG, tol=0.5)
    ctx.number("Fig. 9, Eq. (44)", "largest |a_theta*| / (a_c r_E/r) = R", "", "0.2523",
               np.max(np.abs(t_circle.a_theta)),
               reason="R = 0.252193 from the polynomial at full precision; MT rounds it to 0.2523")
    ctx.note(f"Figs. 7-9: the pitch angle maximising H' of the polynomial model numerically (Eq. 25) "
             f"departs from alpha_n* = delta/2 by at most {dev:.2f} deg with the thrust on (181 primer angles); "
             f"its thrust-off angle is {t_poly.thrust_off_angle / DEG:.2f} deg against arccos(-R/d) = "
             f"{t_circle.thrust_off_angle / DEG:.2f} deg of the circle form. The largest transverse thrust is at "
             f"|delta| = {abs(t_circle.delta[i_best]) / DEG:.1f} deg.")
    fig, (a, b) = plotting.new_axes(2)
    plot_control_law([t_circle, t_poly], "pitch", ax=a, labels=["circle (Eq. 37)", "polynomial (Eq. 25)"])
    plot_control_law([t_circle, t_poly], "switching", ax=b, labels=["circle (Eq. 40)", "polynomial (Eq. 25)"])
    ctx.figure("MT-fig7", "Fig. 7", "(a) Optimal pitch angle alpha_n* and switch tau* (grey, x 90) against the "
               "primer cone angle delta: the analytical law (solid) and the numerical maximum of H' of the "
               "polynomial model (dashed); dotted lines: the thrust-off angle. (b) The maximum of H' per unit, "
               "whose sign sets tau* (Eqs. 26, 40-41).", fig)
    fig, (a, b) = plotting.new_axes(2)
    plot_control_law([t_circle, t_poly], "cone", ax=a, labels=["circle (Eq. 38)", "polynomial"])
    plot_control_law([t_circle, t_poly], "gamma", ax=b, labels=["circle (Eq. 39)", "polynomial"])
    ctx.figure("MT-fig8", "Fig. 8", "Optimal cone angle (a) and dimensionless thrust (b) against delta, "
               "thrust on.", fig)
    fig, (a,) = plotting.new_axes(1)
    plot_control_law([t_circle], "components", ax=a, labels=["Eqs. (43)-(44)"])
    ctx.figure("MT-fig9", "Fig. 9", "Optimal radial and transverse thrust (normalised by a_c r_E/r) against "
               "delta; the transverse thrust is largest at |delta| = 90 deg.", fig)
    fig, (a,) = plotting.new_axes(1, size=(5.0, 5.0))
    plot_thrust_off(t_circle, ax=a)
    ctx.figure("MT-fig12", "Fig. 12", "Thrust-off condition (Eq. 41) in the (a_theta, a_r) plane: the arc of the "
               "thrust circle between the two tangents from the origin (dotted, cone angle arccos(-R/d) - 90 deg, "
               "Eq. 42) is never used.", fig)


@MT.part("Minimum-time transfers (Sec. 5: Figs. 13-18, Eq. 49)", cost=2.5)
def transfers(ctx: PartContext) -> None:
    from ..constants import AU

    r_mars = 1.524 * AU
    st13, st15, ac_vals, inv15 = _transfer_studies(ctx)
    em_low, em_printed, inv_low, inv_pr = _earth_mars_times(ctx, st15, ac_vals, inv15, r_mars)
    _eq49_numbers(ctx, em_low, em_printed, inv_low, inv_pr, r_mars)
    e49 = _eq49_validity(ctx, em_low, st15, ac_vals, inv_low)
    _transfer_figures(ctx, st13, st15, ac_vals, em_low, e49)


@MT.part("Minimum-time transfers: indirect against direct collocation (Sec. 5)", cost=6.0)
def collocation(ctx: PartContext) -> None:
    from ..constants import AU

    st13, st15, ac_vals = studies(ctx)
    _collocation_check(ctx, st13, st15, ac_vals, 1.524 * AU)


def _transfer_studies(ctx: PartContext):
    """The Fig. 13 and Fig. 15 studies (sweep layer, continuation chains both ways) and their invariants;
    the studies are left in ``ctx.shared`` for the later parts."""
    st13, st15, ac_vals = studies(ctx)
    took = (f"both in one sweep of {st13.seconds:.1f} s" if st13.seconds == st15.seconds else
            f"in {st13.seconds:.1f} s and {st15.seconds:.1f} s, each study in one process")
    ctx.note(f"Fig. 13: {st13.message}; Fig. 15: {st15.message} ({took}, each continuation chain out and back).")
    # Fig. 13 has no published number: its drift is in the invariants table only.
    _study_invariant(ctx, st13, "Fig. 13 study, a_c = 1 mm/s^2, r1 = 0.3-1.6 au")
    inv15 = _study_invariant(ctx, st15, "Fig. 15 study, Earth-Mars, a_c = 0.1-1 mm/s^2")
    return st13, st15, ac_vals, inv15


def _earth_mars_times(ctx: PartContext, st15, ac_vals: np.ndarray, inv15, r_mars: float):
    """The published Earth-Mars flight times: a_c = 0.1 mm/s^2 (full-precision and printed d, R) and
    the refined-over-classical ratios of Fig. 15."""
    from ..constants import AU, DAY
    from ..transfer import CircleLaw, SearchSettings, min_time_transfer

    t_ref = st15.tof("refined")
    t_cla = st15.tof("classical")
    i01 = int(np.argmin(np.abs(ac_vals - 0.1 * MM_S2)))
    i1 = int(np.argmin(np.abs(ac_vals - 1.0 * MM_S2)))
    em_low = min_time_transfer(AU, r_mars, 0.1 * MM_S2, "refined", guess=st15.seed("refined", i01),
                               effort="quick", settings=SearchSettings(n_output=2001))
    tof_low = em_low.tof_days
    printed = CircleLaw(0.7477, 0.2523)
    em_printed = min_time_transfer(AU, r_mars, 0.1 * MM_S2, printed, guess=em_low,
                                   effort="quick", settings=SearchSettings(n_output=2))
    inv_low = ctx.invariant(f"Earth-Mars, refined, a_c = 0.1 mm/s^2 ({em_low.tof_days:.1f} days)", H_NAME,
                            em_low.h_drift, H_TOL)
    inv_pr = ctx.invariant("Earth-Mars, a_c = 0.1 mm/s^2, printed d = 0.7477, R = 0.2523", H_NAME,
                           em_printed.h_drift, H_TOL)
    ctx.number("Sec. 5, Fig. 17", "Earth-Mars minimum time, refined model, a_c = 0.1 mm/s^2 ('about'; "
               "d, R at full precision)", "days", "3281", tof_low, tol=0.001 * 3281, invariant=inv_low)
    ctx.number("Sec. 5, Fig. 17", "the same with MT's printed d = 0.7477, R = 0.2523", "days", "3281",
               em_printed.tof_days, invariant=inv_pr)
    ctx.note(f"Earth-Mars at a_c = 0.1 mm/s^2: {tof_low:.2f} days with d, R from the polynomial at full "
             f"precision, {em_printed.tof_days:.2f} days with the printed 4-digit values: a 0.08% "
             f"difference (Notes on the papers, mt-d-r). esail uses the full-precision values.")
    diff_low = (t_ref[i01] - t_cla[i01]) / DAY
    ctx.number("Sec. 5, Fig. 15", "refined minus classical time at a_c = 0.1 mm/s^2 ('about')", "days", "1500",
               diff_low, tol=50.0, invariant=inv15)
    ctx.number("Sec. 5, Fig. 15", "increase over the classical time at a_c = 0.1 mm/s^2", "%", "100",
               100.0 * (t_ref[i01] / t_cla[i01] - 1.0), tol=5.0,
               reason="the paper's own numbers (3281 days, about 1500 days shorter) give +84%, "
                      "not 100%: the 100% is loose wording", invariant=inv15)
    ctx.number("Sec. 5, Fig. 15", "increase of the refined over the classical time at a_c = 1 mm/s^2 ('about')",
               "%", "30", 100.0 * (t_ref[i1] / t_cla[i1] - 1.0), tol=2.0, invariant=inv15)
    return em_low, em_printed, inv_low, inv_pr


def _eq49_numbers(ctx: PartContext, em_low, em_printed, inv_low, inv_pr, r_mars: float) -> None:
    """The approximate flight time of Eq. (49) in its two printed forms and its error."""
    from ..constants import AU, DAY
    from ..transfer import eq49_flight_time, law_for

    tof_low = em_low.tof_days
    law = law_for("refined")[0]
    e49_paper = eq49_flight_time(AU, r_mars, 0.1 * MM_S2, gamma_bar=0.7891, alpha_bar=18.6 * DEG) / DAY
    e49_tan = eq49_flight_time(AU, r_mars, 0.1 * MM_S2, gamma_bar=0.7891, alpha_bar=18.65 * DEG) / DAY
    e49_exact = eq49_flight_time(AU, r_mars, 0.1 * MM_S2, law=law) / DAY
    ctx.number("Eq. (49)", "approximate time, gamma_bar = 0.7891, alpha_bar = atan(R/d) = 18.65 deg (printed d, R)",
               "days", "3204", e49_tan)
    ctx.number("Eq. (49)", "approximate time with gamma_bar = 0.7891, alpha_bar = 18.6 deg (as printed)", "days",
               "3212", e49_paper)
    ctx.number("Eq. (49)", "error of Eq. (49) (3204-day form) against the actual time (printed d, R)", "%", "2.3",
               100.0 * (em_printed.tof_days - e49_tan) / em_printed.tof_days, invariant=inv_pr)
    ctx.number("Eq. (49)", "error of Eq. (49) (3204-day form) against the actual time (full-precision d, R)", "%",
               "2.3", 100.0 * (tof_low - e49_tan) / tof_low,
               reason=f"the full-precision actual time {tof_low:.1f} days is 0.08% above the printed-d, R one",
               invariant=inv_low)
    ctx.note(f"Eq. (49) with the circle form's exact largest transverse thrust R = {law.R:.6f} (gamma_bar "
             f"sin(alpha_bar) at alpha_n = 45 deg): {e49_exact:.1f} days. MT's remark on the error of Eq. (49) "
             f"(2.3%, with a stray '75 days') reads as 77 days, 2.3% of 3281 days (Notes on the papers, mt-75-days).")


def _eq49_validity(ctx: PartContext, em_low, st15, ac_vals: np.ndarray, inv_low) -> np.ndarray:
    """The cone angle and coast arcs of the a_c = 0.1 mm/s^2 extremal (Figs. 16-17), and the error of
    Eq. (49) along the Fig. 15 study (Fig. 18); returns Eq. (49)'s times along the study [s]."""
    h = em_low.history
    on = h.tau > 0
    ctx.number("Fig. 17", "mean optimal cone angle at a_c = 0.1 mm/s^2 ('about 18')", "deg", "18",
               float(np.mean(h.alpha[on])) / DEG, tol=0.5, invariant=inv_low)
    ctx.number("Fig. 16-17", "coast arcs at a_c = 0.1 mm/s^2 (a spiral without coasting)", "", "0",
               len(em_low.coast_arcs), invariant=inv_low)
    t_ref = st15.tof("refined")
    e49 = st15.eq49("refined")
    err = (t_ref - e49) / t_ref
    i01 = int(np.argmin(np.abs(ac_vals - 0.1 * MM_S2)))
    i015 = int(np.argmin(np.abs(ac_vals - 0.15 * MM_S2)))
    rows = [(f"{ac_vals[i] / MM_S2:.2f}", f"{100 * err[i]:.1f}") for i in (i01, i015, 16, 14, 10, 0) if i < len(err)]
    ctx.table("Fig. 18: error of Eq. (49) (largest transverse thrust) against the actual Earth-Mars time; the paper "
              "calls it good for a_c <= 0.15 mm/s^2.", ("a_c [mm/s^2]", "error [%]"), rows)
    return e49


def _collocation_check(ctx: PartContext, st13, st15, ac_vals: np.ndarray, r_mars: float) -> None:
    """Five extremals of the studies against direct collocation initialised with them."""
    from ..constants import AU
    from ..transfer import direct as direct_mod
    from ..transfer.study import study_point_result

    if not direct_mod.available():
        ctx.note("Direct-collocation cross-check skipped: CasADi is not installed.")
        return
    rows, opts = [], direct_mod.DirectOptions(expand=True)     # the expanded graph: the same optimum, faster
    for model, ac, r1 in (("refined", 1.0, r_mars), ("classical", 1.0, r_mars), ("refined", 0.1, r_mars),
                          ("refined", 1.0, 0.5 * AU), ("classical", 1.0, 0.5 * AU)):
        st, i = (st15, int(np.argmin(np.abs(ac_vals - ac * MM_S2)))) if r1 == r_mars else \
            (st13, int(np.argmin(np.abs(st13.values - r1))))
        r1 = float(st.values[i]) if st is st13 else r1       # the study's own point
        ind = study_point_result(st, model, i, n_output=801)
        d = direct_mod.direct_transfer(AU, r1, ac * MM_S2, model, segments=120, initial=ind, options=opts)
        rows.append((model, f"{r1 / AU:.3g}", f"{ac:g}", f"{ind.tof_days:.3f}", f"{d.tof_days:.3f}",
                     f"{(d.tof - ind.tof) / ind.tof:+.1e}"))
    ctx.table("Indirect against direct collocation (CasADi/IPOPT, Hermite-Simpson, 120 segments, initialised "
              "with the indirect trajectory).", ("model", "r1 [au]", "a_c [mm/s^2]", "indirect [days]",
                                                  "direct [days]", "direct/indirect - 1"), rows)


def _transfer_figures(ctx: PartContext, st13, st15, ac_vals: np.ndarray, em_low, e49: np.ndarray) -> None:
    """Figs. 13-18 and the diagnostics of the a_c = 0.1 mm/s^2 extremal."""
    from ..constants import AU
    from ..plotting.transfer import plot_diagnostics, plot_eq49, plot_histories, plot_study, plot_trajectory
    from ..transfer.study import study_point_result

    fig, (a,) = plotting.new_axes(1)
    plot_study(st13, ax=a)
    ctx.figure("MT-fig13", "Fig. 13", "Minimum flight time against the final radius, r0 = 1 au, a_c = 1 mm/s^2: "
               "refined (solid) and classical, alpha_max = 30 deg (dashed). The steps are changes of the "
               "switching structure (extra revolutions and coast arcs), confirmed by direct collocation.", fig)
    picks = [0.3, 0.5, 0.7, 1.2, 1.6]
    res14 = [study_point_result(st13, "refined", int(np.argmin(np.abs(st13.values / AU - r)))) for r in picks]
    fig, (a,) = plotting.new_axes(1, size=(6.0, 6.0))
    plot_trajectory([r for r in res14 if r.success], ax=a,
                    labels=[f"r1 = {r.r1 / AU:.2g} au, {r.tof_days:.0f} d" for r in res14 if r.success])
    ctx.figure("MT-fig14", "Fig. 14", "Refined-model minimum-time trajectories for several final radii "
               "(a_c = 1 mm/s^2); dashed: coast arcs.", fig)
    fig, (a,) = plotting.new_axes(1)
    plot_study(st15, ax=a)
    a.set_yscale("log")
    ctx.figure("MT-fig15", "Fig. 15", "Earth-Mars minimum flight time against a_c: refined (solid) and "
               "classical (dashed).", fig)
    picks = [1.0, 0.5, 0.25, 0.1]
    res16 = [study_point_result(st15, "refined", int(np.argmin(np.abs(ac_vals / MM_S2 - v)))) for v in picks]
    fig, (a,) = plotting.new_axes(1, size=(6.0, 6.0))
    plot_trajectory([r for r in res16 if r.success], ax=a,
                    labels=[f"a_c = {r.a_c / MM_S2:.2g} mm/s^2, {r.tof_days:.0f} d" for r in res16 if r.success])
    ctx.figure("MT-fig16", "Fig. 16", "Earth-Mars refined-model trajectories for several a_c; dashed: coast arcs.",
               fig)
    fig, axes = plotting.new_axes(4, size=(4.0, 3.4))
    plot_histories(em_low, axes=axes)
    ctx.figure("MT-fig17", "Fig. 17", f"Earth-Mars, refined model, a_c = 0.1 mm/s^2 ({em_low.tof_days:.1f} days): "
               "radius, velocity components over the local circular speed, cone angle and angular momentum.", fig)
    fig, (a,) = plotting.new_axes(1)
    plot_eq49(st15, e49, ax=a)
    ctx.figure("MT-fig18", "Fig. 18", "Earth-Mars: actual minimum time (solid) and Eq. (49) (dashed).", fig)
    fig, axes = plotting.new_axes(2)
    plot_diagnostics(em_low, axes=axes)
    ctx.figure("MT-diag", "(diagnostics)", f"Switching function and H - 1 along the a_c = 0.1 mm/s^2 extremal "
               f"(residual {em_low.residual:.1e}, H drift {em_low.h_drift:.1e}).", fig)


@MT.part("The 3-D solver: the coplanar case, an ideal photon sail, Kelley's Earth-Mars problem", cost=17.8)
def spatial(ctx: PartContext) -> None:
    from .mt_spatial import spatial_part

    spatial_part(ctx)


@MT.part("The 3-D solver: escapes to 100 au with a perihelion bound (beyond the paper)", independent=True,
         cost=12.0)
def spatial_escapes(ctx: PartContext) -> None:
    from .mt_spatial import escape_part

    escape_part(ctx)
