"""Niccolai, Caruso, Quarta & Mengali, "Artificial collinear Lagrangian point maintenance with
electric solar wind sail" (AEP): the L1-type AEP (Eq. 12), linear stability and the critical gain
(Sec. III, Figs. 3 and 5), P and PD feedback over 50 years (Figs. 4 and 6), the elliptic problem,
the random solar wind and its Monte Carlo (Sec. IV-C, Fig. 7), and how that Monte Carlo depends on
the pressure distribution's lower tail (not in the paper; its distribution is not given).
"""

from __future__ import annotations

import math

import numpy as np

from ..constants import AU, DAY, DEG, G_SUN_1AU, HOUR, KM, MASS_RATIO_SUN_EARTH_MOON, MM_S2, NPA, YEAR
from .. import plotting  # lazy packages: the report's process imports no matplotlib or scipy
from .base import Paper, PartContext, register_paper

AEP = register_paper(Paper(
    "AEP",
    "Artificial collinear Lagrangian point maintenance with electric solar wind sail",
    "L. Niccolai, A. Caruso, A. A. Quarta, G. Mengali (2019/2020)",
))

# the paper's three points (Sec. IV) and the case of Figs. 4, 6, 7
POINTS = ((0.987730, "0.1", "6.272", "1.27"), (0.980521, "0.3", "3.816", "2.02"), (0.943555, "1", "3.043", "5.86"))
RHO_FIG = 0.980521
MC_RUNS, MC_SEED = 100, 0
F0_SCAN_DEG = np.arange(0.0, 360.0, 15.0)
# Tolerance of the Jacobi-constant drift (docs/design.md, "Invariants in the report"): error per
# step within rtol = 1e-12, adding at worst linearly over the ~500 steps of the 50-year run.
INVARIANT_TOL = 1e-9
NO_INVARIANT = "none (controlled)"


@AEP.part("Constants (Eqs. 11-12)")
def constants(ctx: PartContext) -> None:
    ctx.number("Eq. (12)", "solar gravity at 1 au, G m_sun / l^2 (a_c0 = 5.93 beta0 mm/s^2)", "mm/s^2",
               "5.93", G_SUN_1AU / MM_S2)
    ctx.number("Sec. II", "mass ratio mu of [Earth+Moon]", "", "3.0404e-6", MASS_RATIO_SUN_EARTH_MOON)


@AEP.part("The L1-type AEP and the early-warning time (Eqs. 6-12, 28; Sec. IV)")
def equilibrium(ctx: PartContext) -> None:
    from ..equilibria import aep_at_distance, aep_for_acceleration, natural_l1_distance, synodic_scales

    for rho, ac, _, warn in POINTS:
        a = aep_at_distance(rho)
        ctx.number("Sec. IV, Eqs. (11)-(12)", f"a_c0 of the AEP at rho_sun0 = {rho}", "mm/s^2", ac, a.a_c0 / MM_S2)
        inv = aep_for_acceleration(float(ac) * MM_S2)
        reason = ""
        if abs(inv.rho_sun0 - rho) > 5e-7:
            reason = (f"the printed distance gives a_c0 = {a.a_c0 / MM_S2:.6f} mm/s^2, which rounds to the printed "
                      f"{ac}; exactly {ac} mm/s^2 is held at {inv.rho_sun0:.7f} ({(rho - inv.rho_sun0) * AU / KM:.0f} km "
                      "nearer the Sun): the printed a_c0 are rounded")
        ctx.number("Sec. IV, Eq. (12) inverted", f"rho_sun0 held by a_c0 = {ac} mm/s^2", "au", f"{rho:.6f}",
                   inv.rho_sun0, reason=reason)
        ctx.number("Sec. IV", f"early-warning time at rho_sun0 = {rho} (400 km/s wind)", "h", warn,
                   a.warning_time() / HOUR)
    sc = synodic_scales(MASS_RATIO_SUN_EARTH_MOON)
    ctx.number("Eq. (28)", "insertion error 1000 km in canonical units", "", "6.684e-6", 1000 * KM / AU,
               reason="1000 km / 1 au = 6.6846e-6: the paper truncates (rounded, 6.685e-6)")
    ctx.number("Eq. (28)", "insertion error 1 m/s in canonical units", "", "3.357e-5", 1.0 / sc.velocity)
    ctx.note(f"The natural L1 point lies at rho = {natural_l1_distance():.7f} (beta0 = 0 in Eq. 12); an E-sail, "
             "which cannot thrust towards the Sun, holds only points nearer the Sun. Canonical units: 1 au and "
             f"1/omega = {sc.time / DAY:.4f} days with omega^2 = G (m_sun + m_earth)/au^3 (velocity unit "
             f"{sc.velocity / KM:.4f} km/s).")


@AEP.part("Linear stability and the critical gain (Sec. III, Figs. 3 and 5)")
def linear_stability(ctx: PartContext) -> None:
    from ..equilibria import (aep_at_distance, closed_loop_eigenvalues, critical_gain, eigenvalue_curves,
                              out_of_plane_frequency, synodic_scales, unstable_eigenvalue)
    from ..plotting.equilibria import plot_eigenvalues

    aeps = [aep_at_distance(rho) for rho, *_ in POINTS]
    for a, (rho, ac, kstar, _) in zip(aeps, POINTS):
        cg = critical_gain(a)
        ctx.number("Sec. IV-A, Fig. 3", f"critical gain k* for a_c0 = {ac} mm/s^2 (root of det C)", "", kstar, cg.k_star)
        pd = critical_gain(a, 1.0)
        above = closed_loop_eigenvalues(a, 1.01 * pd.k_star, 1.01 * pd.k_star).real.max()
        below = closed_loop_eigenvalues(a, 0.99 * pd.k_star, 0.99 * pd.k_star).real.max()
        p_above = closed_loop_eigenvalues(a, 1.01 * cg.k_star, 0.0).real.max()
        ctx.note(f"a_c0 = {ac} mm/s^2: uncontrolled unstable eigenvalue {unstable_eigenvalue(a):.4f} per canonical "
                 f"time (e-folding {synodic_scales(a.mass_ratio).time / unstable_eigenvalue(a) / DAY:.1f} days); k* = "
                 f"{cg.k_star:.6f} by Brent on det C, a31/b3 = {cg.k_star_closed_form:.6f} in closed form; PD (k1 = k2 = k) "
                 f"k* = {pd.k_star:.6f}, the same; largest real part at 1.01 k*: P {p_above:.1e} (marginal), "
                 f"PD {above:.2e} (asymptotically stable); at 0.99 k* (PD) {below:.2e}. Out-of-plane frequency "
                 f"omega_z = {out_of_plane_frequency(a):.4f} (period "
                 f"{2 * math.pi / out_of_plane_frequency(a) * synodic_scales(a.mass_ratio).time / DAY:.1f} days): "
                 "z oscillates and does not affect stability, as Sec. III says.")
    k = np.linspace(0.0, 10.0, 401)
    fig, (ax,) = plotting.new_axes(1)
    plot_eigenvalues(eigenvalue_curves(aeps, k, 0.0), ax=ax)
    ax.set_ylim(-0.5, 3.0)
    ctx.figure("AEP-fig3", "Fig. 3", "Real parts of the closed-loop eigenvalues against k1 for P control (k2 = 0), "
               "a_c0 = 0.1, 0.3, 1 mm/s^2; k* dotted.", fig)
    fig, (ax,) = plotting.new_axes(1)
    plot_eigenvalues(eigenvalue_curves(aeps, k, 1.0), ax=ax)
    ax.set_ylim(-1.0, 3.0)
    ctx.figure("AEP-fig5", "Fig. 5", "Real parts of the closed-loop eigenvalues against k = k1 = k2 for PD control; "
               "k* dotted (the same as for P control).", fig)


def _step_only_maximum(aep, k1: float) -> tuple[float, float]:
    """Largest distance [m] over the steps alone of scipy's DOP853 at rtol = atol = 1e-12, and over its
    dense output (the steps alone miss the peak)."""
    from scipy.integrate import solve_ivp

    from ..core.propagate import NUMPY_OPS
    from ..equilibria.dynamics import circular_system, synodic_scales

    sysm = circular_system(False)
    sc = synodic_scales(aep.mass_ratio)
    p = [aep.mass_ratio, aep.beta0, k1, 0.0, aep.x0, 1.0, 1.0e6, 1.0e6, 1.0]
    y0 = [aep.x0 + 1000 * KM / AU, 1000 * KM / AU, 1.0 / sc.velocity, 1.0 / sc.velocity]
    t1 = 50 * YEAR / sc.time
    sol = solve_ivp(lambda t, y: np.asarray(sysm.rhs(t, list(y), p, NUMPY_OPS), dtype=float), (0.0, t1), y0,
                    method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
    d_steps = np.hypot(sol.y[0] - aep.x0, sol.y[1]).max() * AU
    ts = np.linspace(0.0, t1, 200_001)
    yd = sol.sol(ts)
    return float(d_steps), float(np.hypot(yd[0] - aep.x0, yd[1]).max() * AU)


@AEP.part("P and PD feedback in the circular problem (Sec. IV-A/B, Figs. 4 and 6)")
def circular_control(ctx: PartContext) -> None:
    from ..equilibria import Feedback, aep_at_distance, simulate
    from ..plotting.equilibria import plot_beta_variation, plot_distance, plot_trajectory

    a = aep_at_distance(RHO_FIG)
    p = simulate(a, Feedback(5.0, 0.0), 50 * YEAR)
    pd = simulate(a, Feedback(5.0, 5.0), 50 * YEAR)
    for r in (p, pd):
        if not r.success:
            raise RuntimeError(r.message)
    free = simulate(a, Feedback(0.0, 0.0), 50 * YEAR, lost_distance=10 * AU)
    if free.status == 2:
        raise RuntimeError(free.message)
    case = ("the feedback does work on the sail: no integral; the uncontrolled run below checks the same "
            "integration where the Jacobi constant is one")
    inv_p = ctx.invariant(f"P control k1 = 5, 50 years ({p.n_steps} steps)", NO_INVARIANT, p.jacobi_drift,
                          float("nan"), case=case)
    inv_pd = ctx.invariant(f"PD control k1 = k2 = 5, 50 years ({pd.n_steps} steps)", NO_INVARIANT, pd.jacobi_drift,
                           float("nan"), case=case)
    ctx.invariant(f"uncontrolled (k1 = k2 = 0, constant beta0), the same start, 50 years ({free.n_steps} steps; "
                  f"it leaves the AEP, largest distance {free.max_distance / AU:.2f} au)",
                  "Jacobi constant C = 2U - v^2 with beta0 (1 - mu) ln rho_s in U", free.jacobi_drift, INVARIANT_TOL,
                  case="control experiment: the circular problem without feedback")
    ctx.number("Sec. IV-A, Fig. 4", "P control (k1 = 5): largest distance from the AEP in 50 years", "au", "4.93e-5",
               p.max_distance / AU, invariant=inv_p)
    ctx.number("Sec. IV-A, Fig. 4", "P control (k1 = 5): the same in km, as printed", "km", "7.381", p.max_distance / KM,
               reason="misprint: 4.93e-5 au is 7375 km, and the printed '7.381 km' is 7381 km with the thousands "
                      "separator read as a decimal point; esail's continuous maximum is 7381.6 km (4.934e-5 au)",
               invariant=inv_p)
    ctx.number("Sec. IV-A", "P control: largest |beta - beta0| / beta0", "%", "0.35", 100 * p.max_beta_variation,
               invariant=inv_p)
    ctx.number("Sec. IV-B, Fig. 6", "PD control (k1 = k2 = 5): largest distance", "au", "3.02e-5", pd.max_distance / AU,
               invariant=inv_pd)
    ctx.number("Sec. IV-B, Fig. 6", "PD control: largest distance", "km", "4514", pd.max_distance / KM, invariant=inv_pd)
    ctx.number("Sec. IV-B", "PD control: largest grid-voltage change (V proportional to beta)", "%", "0.40",
               100 * pd.max_beta_variation, invariant=inv_pd)
    t1000 = pd.last_time_above(1000 * KM)
    ctx.number("Sec. IV-B", "PD control: time after which the distance stays below 1000 km ('still larger than "
               "1000 km after 1 year')", "years", "1", t1000 / YEAR, invariant=inv_pd)
    ctx.note(f"PD settling: {pd.distance_at(YEAR) / KM:.0f} km after 1 year (above 1000 km, as the paper says), "
             f"{pd.distance_at(4 * YEAR) / KM:.0f} km after 4 years ('practically negligible'), "
             f"{pd.distance[-1] / KM:.2g} km after 50 years. P control keeps oscillating: time-mean distance "
             f"{p.mean_distance / KM:.0f} km, largest at t = {p.t_max_distance / YEAR:.2f} years.")
    d_steps, d_dense = _step_only_maximum(a, 5.0)
    ctx.note(f"Maxima come from the continuous solution: over the 50 years scipy's DOP853 at rtol 1e-12 reports "
             f"{d_steps / KM:.1f} km at its steps alone and {d_dense / KM:.1f} km on its dense output; esail (heyoka, "
             f"Hermite refinement of daily samples of its Taylor output) {p.max_distance / KM:.3f} km. Integration: "
             f"heyoka Taylor method, rtol 1e-12, {p.n_steps} steps (P) and {pd.n_steps} (PD).")
    fig, (ax,) = plotting.new_axes(1, size=(5.5, 5.0))
    plot_trajectory(p, ax=ax)
    ctx.figure("AEP-fig4", "Fig. 4", "Path relative to the AEP (rho_sun0 = 0.980521) in the ecliptic, P control k1 = 5, "
               "50 years from the insertion error of Eq. (28).", fig)
    fig, (ax,) = plotting.new_axes(1, size=(5.5, 5.0))
    plot_trajectory(pd, ax=ax)
    ctx.figure("AEP-fig6", "Fig. 6", "Path relative to the AEP, PD control k1 = k2 = 5, 50 years.", fig)
    fig, (a1, a2) = plotting.new_axes(2)
    plot_distance([p, pd], ["P, k1 = 5", "PD, k1 = k2 = 5"], ax=a1)
    plot_beta_variation([p, pd], ["P, k1 = 5", "PD, k1 = k2 = 5"], ax=a2)
    ctx.figure("AEP-distance", "Figs. 4 and 6 (time histories)", "Distance from the AEP (largest marked) and the "
               "relative change of beta (= of the grid voltage) against time.", fig)


@AEP.part("The elliptic restricted problem (Sec. IV-B, last paragraph)")
def elliptic(ctx: PartContext) -> None:
    from ..constants import ECC_EARTH_MOON_BARYCENTRE
    from ..equilibria import Feedback, aep_at_distance, anomaly_scan, simulate
    from ..plotting.equilibria import plot_distance, plot_scan

    a = aep_at_distance(RHO_FIG)
    e = ECC_EARTH_MOON_BARYCENTRE
    fbs = (Feedback(5.0, 0.0), Feedback(5.0, 5.0))
    p, pd = (simulate(a, fb, 50 * YEAR, elliptic=True, eccentricity=e, f0=0.0) for fb in fbs)
    scan = anomaly_scan(a, fbs, F0_SCAN_DEG * DEG, 50 * YEAR, eccentricity=e, sample_interval=5 * DAY)
    ctx.invariant(f"elliptic, P and PD, f0 = 0 and the scan over {len(F0_SCAN_DEG)} start anomalies, 50 years",
                  NO_INVARIANT, math.nan, math.nan,
                  case="the elliptic problem has no Jacobi integral and the feedback does work; the circular "
                       "part's uncontrolled run checks the integrator")
    lo, hi = np.nanmin(scan.max_distance, axis=1), np.nanmax(scan.max_distance, axis=1)
    blo, bhi = np.nanmin(scan.max_beta_variation, axis=1), np.nanmax(scan.max_beta_variation, axis=1)
    why = ("the paper 'adapts' its elliptic model from another paper without stating it, nor the starting true "
           "anomaly; esail uses the standard pulsating frame (true anomaly as time, lengths over r(f)), the E-sail "
           "thrust ~1/r, the circular beta0 and gains unchanged (no feedforward), and starts at perihelion (f0 = 0). "
           f"Over f0 in [0, 360) deg the largest distance spans {lo[0] / AU:.3e}-{hi[0] / AU:.3e} au (P) and "
           f"{lo[1] / AU:.3e}-{hi[1] / AU:.3e} au (PD)"
           + (": the paper's values lie inside" if lo[0] < 7.23e-4 * AU < hi[0] and lo[1] < 4.04e-4 * AU < hi[1]
              else ": the paper's values lie outside"))
    ctx.number("Sec. IV-B", "elliptic, P control: largest distance", "au", "7.23e-4", p.max_distance / AU, reason=why)
    ctx.number("Sec. IV-B", "elliptic, P control: largest distance", "km", "108184", p.max_distance / KM, reason=why)
    ctx.number("Sec. IV-B", "elliptic, PD control: largest distance", "au", "4.04e-4", pd.max_distance / AU, reason=why)
    ctx.number("Sec. IV-B", "elliptic, PD control: largest distance", "km", "60010", pd.max_distance / KM,
               reason=why + "; besides, the printed 60010 km does not match the printed 4.04e-4 au (= 60437 km)")
    above = blo[0] > 0.0306 and blo[1] > 0.0130
    bwhy = (f"same model choices; over f0 the largest change spans {100 * blo[0]:.2f}-{100 * bhi[0]:.2f} % (P) and "
            f"{100 * blo[1]:.2f}-{100 * bhi[1]:.2f} % (PD)"
            + (": esail's variations are larger than the paper's at every f0, so the paper's controller or its "
               "'nominal value' differs from this one in a way it does not state" if above else
               ": the paper's values are within that range"))
    ctx.number("Sec. IV-B", "elliptic, P control: largest |beta - beta0| / beta0", "%", "3.06", 100 * p.max_beta_variation,
               reason=bwhy)
    ctx.number("Sec. IV-B", "elliptic, PD control: largest |beta - beta0| / beta0", "%", "1.30",
               100 * pd.max_beta_variation, reason=bwhy)
    pf, pdf = (simulate(a, fb, 50 * YEAR, elliptic=True, eccentricity=e, f0=0.0, feedforward=True) for fb in fbs)
    ctx.note(f"Pulsating frame, e = {e}: a constant beta0 does not hold the AEP there (the thrust falls as 1/r, gravity "
             "as 1/r^2), so the feedback alone absorbs the eccentricity, which forces an oscillation of about a year "
             f"and the 10 times larger distances. With the feedforward beta0/r(f) the pulsating AEP is an exact "
             f"equilibrium and the largest distances fall to {pf.max_distance / AU:.3g} au (P) and "
             f"{pdf.max_distance / AU:.3g} au (PD), with beta changing by {100 * pf.max_beta_variation:.2f} % and "
             f"{100 * pdf.max_beta_variation:.2f} % (mostly the feedforward's +-{100 * e / (1 - e):.2f} %). The paper's "
             "numbers match the run without feedforward. At e = 0 the elliptic equations reduce to the circular ones "
             "(tested).")
    fig, (ax,) = plotting.new_axes(1)
    plot_scan(scan, ax=ax, published=(7.23e-4 * AU, 4.04e-4 * AU))
    ctx.figure("AEP-elliptic-f0", "Sec. IV-B (no figure in the paper)", "Largest distance in 50 years against the "
               "unknown initial true anomaly, P and PD; the paper's values dashed.", fig)
    fig, (ax,) = plotting.new_axes(1)
    plot_distance([p, pd, pf], ["P", "PD", "P with feedforward"], ax=ax)
    ctx.figure("AEP-elliptic", "Sec. IV-B (no figure in the paper)", "Distance from the pulsating AEP in the elliptic "
               "problem (f0 = 0).", fig)


def _mc(**kw):
    from ..equilibria import Feedback, VoltageLaw, aep_at_distance, run_monte_carlo

    base = dict(aep=aep_at_distance(RHO_FIG), feedback=Feedback(5.0, 0.0), law=VoltageLaw(), pressure="empirical",
                runs=MC_RUNS, seed=MC_SEED, duration=10 * YEAR, leg=DAY, workers=1)
    base.update(kw)
    return run_monte_carlo(**base)


@AEP.part("Random solar wind: Monte Carlo of the P control (Sec. IV-C, Fig. 7)")
def random_wind(ctx: PartContext) -> None:
    from ..equilibria import Feedback, Perturbation, VoltageLaw, aep_at_distance, monte_carlo_run, simulate
    from ..plotting.equilibria import plot_monte_carlo, plot_radial_history, plot_voltage

    mc = _mc()
    if not mc.success:
        raise RuntimeError(mc.message)
    ctx.invariant(f"Monte Carlo, {MC_RUNS} runs of 10 years, 1-day legs, and its two variants", NO_INVARIANT,
                  math.nan, math.nan, case="the feedback and the leg-wise pressure do work on the sail; the circular "
                                           "part's uncontrolled run checks the integrator")
    why = ("the paper's pressure distribution (from its Ref. [34]) is not given; esail draws each 1-day leg from the "
           f"measured OMNI days 2014-2026 ({mc.pressure}), where the voltage saturates (p < 0.195 nPa) on "
           f"{100 * mc.saturated_fraction:.2f} % of the legs; 100 runs, seed {MC_SEED}; the result depends on the "
           "lower tail of the distribution (next part: a lognormal of mean 2 nPa and sigma 0.8, saturating on 0.6 % "
           "of the days, gives values near both of the paper's)")
    ctx.number("Sec. IV-C", "random wind, 100 runs: mean distance (time mean of each run, averaged over runs)", "km",
               "26123", mc.mean_distance / KM, reason=why)
    ctx.number("Sec. IV-C", "random wind, 100 runs: global maximum distance", "km", "176335", mc.global_max_distance / KM,
               reason=why)
    ctx.note(f"'Mean value of the distance' is read as the time mean of the distance over a run, averaged over the runs "
             f"({mc.mean_distance / KM:.0f} km). Read instead as the mean of the runs' largest distances it is "
             f"{mc.mean_max_distance / KM:.0f} km. Distribution of the runs' largest distances: median "
             f"{mc.max_distance_percentiles[50] / KM:.0f} km, 90 % {mc.max_distance_percentiles[90] / KM:.0f} km, "
             f"99 % {mc.max_distance_percentiles[99] / KM:.0f} km; {mc.n_lost} run(s) lost the point. Grid voltage: "
             f"mean leg voltage {mc.voltage_mean / 1e3:.2f} kV, peak {mc.voltage_peak / 1e3:.1f} kV (the cap applies "
             f"to the total); largest |beta - beta0|/beta0 {100 * mc.max_beta_variation:.1f} % (on saturated legs). "
             f"Sweep layer, serial, {mc.elapsed:.2f} s for the 100 runs.")
    ff = _mc(law=VoltageLaw(cap="feedforward"))
    ctx.note(f"Cap on the feedforward part only (the feedback may exceed V_max; the literal reading of Eqs. 26-27 "
             f"plus Eq. 21): mean of the run maxima {ff.mean_max_distance / KM:.0f} km, global maximum "
             f"{ff.global_max_distance / KM:.0f} km, peak voltage {ff.voltage_peak / 1e3:.2f} kV.")
    z = _mc(perturbation=Perturbation((1000 * KM, 1000 * KM, 1000 * KM), (1.0, 1.0, 1.0)))
    ctx.note(f"Out-of-plane insertion error (1000 km and 1 m/s along z as well; 3-D runs, Sec. IV-C): mean of the run "
             f"maxima {z.mean_max_distance / KM:.0f} km (planar {mc.mean_max_distance / KM:.0f} km), global maximum "
             f"{z.global_max_distance / KM:.0f} km (planar {mc.global_max_distance / KM:.0f} km), time-mean "
             f"{z.mean_distance / KM:.0f} km (planar {mc.mean_distance / KM:.0f} km): close to the planar case, as the "
             "paper says.")
    i = int(mc.table["max_distance"].to_numpy(dtype=float).argmax())
    run = monte_carlo_run(i, mc)
    const = simulate(aep_at_distance(RHO_FIG), Feedback(5.0, 0.0), run.duration)
    fig, (ax,) = plotting.new_axes(1)
    plot_radial_history(run, const, ax=ax)
    ctx.figure("AEP-fig7", "Fig. 7", f"Synodic x against time, rho_sun0 = 0.980521, V_max = 80 kV: constant pressure "
               f"(black), random pressure (blue; run {i} of the Monte Carlo, the one with the largest distance), AEP "
               "(green); saturated legs marked.", fig)
    fig, (a1, a2) = plotting.new_axes(2)
    plot_monte_carlo(mc, ax=a1)
    plot_voltage(run, ax=a2)
    ctx.figure("AEP-montecarlo", "Sec. IV-C (no figure in the paper)", "Left: the runs' largest and time-mean distances "
               "(means dashed). Right: leg voltage of the run of Fig. 7.", fig)


@AEP.part("Sensitivity to the lower tail of the pressure distribution (not in the paper)", cost=6.7)
def tail(ctx: PartContext) -> None:
    from ..equilibria import Feedback, VoltageLaw, aep_at_distance, lognormal_family, pressure_tail, tail_sensitivity
    from ..plotting.equilibria import plot_pressure_tail, plot_sensitivity
    from ..solarwind import fit_gamma, fit_lognormal, omni_model, omni_pressures

    law = VoltageLaw()
    data = omni_pressures()
    sigmas = (0.6, 0.8, 1.0, 1.2)
    fam = lognormal_family(2.0 * NPA, sigmas)
    models = [omni_model(), omni_model("protons"), omni_model(sequence=True), fit_gamma(data), fit_lognormal(data), *fam]
    labels = ["OMNI days (resampled)", "OMNI days, protons only", "OMNI sequence (in order)", "gamma fit to OMNI",
              "lognormal fit to OMNI", *[f"lognormal, mean 2 nPa, sigma {s:g}" for s in sigmas]]
    study = tail_sensitivity(models, labels, law=law, runs=MC_RUNS, seed=MC_SEED, aep=aep_at_distance(RHO_FIG),
                             feedback=Feedback(5.0, 0.0), duration=10 * YEAR, leg=DAY, workers=1)
    ctx.invariant(f"Monte Carlo for each of the {len(models)} pressure models, {MC_RUNS} runs of 10 years",
                  NO_INVARIANT, math.nan, math.nan,
                  case="the feedback and the leg-wise pressure do work on the sail; the circular part's "
                       "uncontrolled run checks the integrator")
    ctx.table(f"The voltage saturates on legs with p < p_sat = p_mean (V0/V_max)^2 = "
              f"{law.saturation_pressure / NPA:.4f} nPa. Same 100 runs (seed 0) for each pressure model: 10 years, "
              "1-day legs, k1 = 5, V0 = 25 kV, V_max = 80 kV.",
              ("pressure model", "P(p < p_sat) [-]", "mean thrust shortfall 1 - sqrt(p/p_sat) of a saturated leg [-]",
               "saturated legs drawn [%]", "mean of the time-mean distances [km]", "mean of the run maxima [km]",
               "global maximum [km]", "runs lost"),
              [(r.label, f"{r.p_below_saturation:.2e}", f"{r.tail_depth:.2f}", f"{100 * r.saturated_fraction:.3f}",
                f"{r.mean_distance / KM:,.0f}", f"{r.mean_max_distance / KM:,.0f}", f"{r.global_max_distance / KM:,.0f}",
                f"{r.n_lost}") for r in study.rows])
    fit = [r for r in study.rows if r.n_lost == 0 and r.p_below_saturation >= 3e-4 and r.tail_depth > 0]
    c = [r.mean_max_distance / (math.sqrt(r.p_below_saturation) * r.tail_depth) for r in fit]
    best = min((r for r in study.rows if r.n_lost == 0),
               key=lambda r: abs(math.log(r.mean_distance / (26123 * KM))) + abs(math.log(r.global_max_distance
                                                                                     / (176335 * KM))))
    ctx.note(f"Each saturated day is a velocity kick whose size follows the thrust shortfall, and the P control does "
             "not damp the kicks, so they add like a random walk: over the models with P >= 3e-4 that held the point, "
             f"the mean of the run maxima equals {min(c) / KM / 1e6:.1f}-{max(c) / KM / 1e6:.1f} x 10^6 km times "
             "sqrt(P) times the mean shortfall. Nearest to the paper's 26 123 km (time mean) and 176 335 km (global "
             f"maximum): {best.label}, with {best.mean_distance / KM:,.0f} km and {best.global_max_distance / KM:,.0f} km "
             f"(P = {best.p_below_saturation:.2e}, {best.p_below_saturation / study.rows[0].p_below_saturation:.1f} "
             "times the measured days'). The paper's distribution thus has a heavier lower tail than 2014-2026, or the "
             "paper's runs differ in a way it does not state.")
    fig, (ax,) = plotting.new_axes(1)
    plot_sensitivity(study, ax=ax, published=(176335 * KM, 26123 * KM))
    ctx.figure("AEP-tail", "Sec. IV-C (no figure in the paper)", "Monte Carlo distances against the probability of a "
               "saturating pressure, for the models listed above; the paper's global maximum (dashed) and mean "
               "(dotted).", fig)
    p = np.geomspace(0.05, 10.0, 300) * NPA
    fig, (ax,) = plotting.new_axes(1)
    plot_pressure_tail(pressure_tail(models[3:], labels[3:], p, law.saturation_pressure, data=data), ax=ax)
    ctx.figure("AEP-pressure", "Sec. III-B (no figure in the paper)", "Lower tail of the pressure models: the measured "
               "OMNI days (steps), the gamma and lognormal fits and the lognormal family; saturation pressure dashed. "
               "Data: NASA/GSFC Space Physics Data Facility, OMNIWeb.", fig)
