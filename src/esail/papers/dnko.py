"""Niccolai, Quarta & Mengali (2018), "Electric sail-based displaced orbits with a refined thrust model".

Parts: the thrust model (Sec. 2, Fig. 1); the displaced-orbit design with the Type II, ecliptic and
heliostationary families (Secs. 2.1 and 3, Figs. 3-6); the linear stability (Sec. 4, Figs. 7-8)
with the corrected Eq. (24) coefficients, checked against nonlinear 3-D simulation.
"""

from __future__ import annotations

import numpy as np

from ..constants import DEG, MM_S2
from .. import plotting, thrust  # lazy packages: the report's process imports no matplotlib or scipy
from .base import Paper, PartContext, register_paper

DNKO = register_paper(Paper(
    "DNKO",
    "Electric sail-based displaced orbits with a refined thrust model",
    "L. Niccolai, A. A. Quarta, G. Mengali, Proc. IMechE Part G 232 (2018) 423-432",
))


@DNKO.part("Thrust model (Sec. 2)")
def thrust_model(ctx: PartContext) -> None:
    refined = thrust.get_model("refined", a_c=1.0 * MM_S2)
    table = thrust.tabulate(refined, num=361)
    ctx.number("Sec. 2, Fig. 1", "maximum cone angle ('slightly less than 20')", "deg", "20",
               refined.cone_angle_max / DEG, tol=0.5)
    ctx.number("Sec. 2, Fig. 1", "pitch angle of the maximum cone angle ('about 55')", "deg", "55",
               refined.pitch_at_cone_max / DEG)
    ctx.number("Sec. 2, Fig. 1", "cone angle at alpha_n = 20 deg, the end of the linear law ('alpha <= 10')",
               "deg", "10", refined.cone_angle(20 * DEG) / DEG, tol=0.5)
    ctx.number("Sec. 2", "gamma at alpha_n = 90 deg ('about 0.5')", "", "0.5", refined.gamma(90 * DEG), tol=0.05)
    a1, a2 = refined.pitch_angles(10 * DEG)
    ctx.note(
        f"Inverse map (Sec. 2.1): a cone angle of 10 deg is given by alpha_n1 = {a1 / DEG:.2f} deg "
        f"(gamma {refined.gamma(a1):.4f}) and alpha_n2 = {a2 / DEG:.2f} deg (gamma {refined.gamma(a2):.4f}); "
        f"the branches split at alpha_n = {refined.pitch_at_cone_max / DEG:.2f} deg."
    )
    fig, (ax,) = plotting.new_axes(1)
    plotting.plot_cone_and_gamma(table, ax=ax)
    ctx.figure("DNKO-fig1", "Fig. 1", "Cone angle (solid) and dimensionless thrust (dashed) of the refined "
               "model against the pitch angle.", fig)


# Grids of the figures (the paper does not give its own): see docs/design.md, "Displaced orbits".
TYPE2_R_AU = (0.5, 0.75, 1.0, 1.25, 1.5)
ECLIPTIC_T_YEARS = (0.5, 1.0, 1.5, 2.0)
MAP_PSI_DEG = (0.0, 90.0, 361)
MAP_W = (0.0, 3.0, 601)
CHECK_PSI_DEG = (2.0, 8.0, 12.0, 14.0, 17.0, 20.0, 30.0, 45.0, 60.0)
CHECK_W = (0.2, 0.4, 0.55, 0.62, 0.7, 0.9, 1.0)
# Tolerance of the h_z drift (docs/design.md, "Invariants in the report"): error per step within
# rtol = 1e-12, adding at worst linearly over the few hundred steps of a run.
INVARIANT_TOL = 1e-9


@DNKO.part("Displaced orbits: design and the special families (Secs. 2.1 and 3)")
def families(ctx: PartContext) -> None:
    from ..constants import AU, YEAR
    from ..displaced import (
        default_model, ecliptic_curves, heliostationary_curve, original_model, type2_curves, type2_orbit,
    )
    from ..plotting.displaced import plot_ecliptic, plot_heliostationary, plot_type2

    refined, original = default_model(), original_model()
    edge = 90.0 - refined.cone_angle_max / DEG
    ctx.number("Sec. 3, Eq. (13)", "smallest elevation of a Type II orbit, 90 deg - alpha_max ('approximately 70')",
               "deg", "70", edge, tol=0.5)
    a1 = type2_curves(np.array([AU]), np.linspace(edge + 0.01, 89.999, 4000) * DEG, refined).a_c[0, 0]
    ctx.number("Sec. 3, Fig. 3(a)", "least a_c of a Type II orbit at r = 1 au, branch alpha_n1 ('greater than 6')",
               "mm/s^2", "6", a1.min() / MM_S2, tol=0.5,
               reason="")
    ctx.note(
        f"Type II at 1 au: the requirement of the alpha_n1 branch falls with psi towards mu/r_E^2 = "
        f"{a1.min() / MM_S2:.3f} mm/s^2, reached as psi -> 90 deg (the heliostationary limit); at psi = 80 deg it is "
        f"{type2_orbit(AU, 80 * DEG).branch(1).a_c / MM_S2:.2f} mm/s^2 (alpha_n2 branch: "
        f"{type2_orbit(AU, 80 * DEG).branch(2).a_c / MM_S2:.2f}). The paper's 'greater than 6' rounds this up."
    )
    psi = np.linspace(edge + 0.05, 89.9, 200) * DEG
    r = np.array(TYPE2_R_AU) * AU
    c_ref = type2_curves(r, psi, refined)
    psi_o = np.linspace(55.05, 89.9, 200) * DEG
    c_orig = type2_curves(r, psi_o, original)
    fig, (a, b) = plotting.new_axes(2)
    plot_type2(c_ref, 1, ax=a)
    a.set_title(r"(a) $\alpha_{n_1}$", fontsize="small")
    plot_type2(c_ref, 2, ax=b)
    b.set_title(r"(b) $\alpha_{n_2} \geq \alpha_{n_1}$", fontsize="small")
    ctx.figure("DNKO-fig3", "Fig. 3", "Characteristic acceleration needed for a Type II orbit against elevation, "
               f"for r = {', '.join(f'{x:g}' for x in TYPE2_R_AU)} au, on the two pitch branches.", fig)
    fig, (a,) = plotting.new_axes(1)
    plot_type2(c_ref, 1, ax=a)
    plot_type2(c_orig, 1, ax=a, style="--", label_prefix="original, ")
    ctx.figure("DNKO-fig4", "Fig. 4", "Type II requirement, refined model (solid, alpha_n1) against the original "
               "2009 model (dashed: 1/r^(7/6), alpha = alpha_n/2 up to 35 deg, so Type II from psi = 55 deg).", fig)
    i1 = list(TYPE2_R_AU).index(1.0)
    j80 = int(np.argmin(np.abs(psi - 80 * DEG)))
    j80o = int(np.argmin(np.abs(psi_o - 80 * DEG)))
    ratios = [c_ref.a_c[0, i, j80] / c_orig.a_c[0, i, j80o] for i in range(len(TYPE2_R_AU))]
    ctx.table(f"Type II requirement at psi = 80 deg, refined over original model (the two coincide in exponent "
              f"only at 1 au: ratio {ratios[i1]:.3f} there).", ("r [au]", "a_c refined / a_c original [-]"),
              [(f"{x:g}", f"{q:.3f}") for x, q in zip(TYPE2_R_AU, ratios)])

    a_c = np.linspace(0.02, 3.0, 150) * MM_S2
    T = np.array(ECLIPTIC_T_YEARS) * YEAR
    fig, (a,) = plotting.new_axes(1)
    plot_ecliptic([ecliptic_curves(a_c, T, refined), ecliptic_curves(a_c, T, original)], ax=a,
                  labels=("", "original, "))
    ctx.figure("DNKO-fig5", "Fig. 5", "Radius of an ecliptic circular orbit (psi = 0, Sun-facing sail) against a_c "
               f"for periods {', '.join(f'{x:g}' for x in ECLIPTIC_T_YEARS)} years; refined model solid, original dashed.",
               fig)
    a_c = np.linspace(0.5, 12.0, 150) * MM_S2
    fig, (a,) = plotting.new_axes(1)
    plot_heliostationary([heliostationary_curve(a_c, refined), heliostationary_curve(a_c, original)], ax=a,
                         labels=("refined (1/r)", "original (1/r^(7/6))"))
    ctx.figure("DNKO-fig6", "Fig. 6", "Heliostationary distance over the Sun's pole against a_c (Eq. 15).", fig)


@DNKO.part("Linear stability (Sec. 4) against nonlinear simulation")
def stability(ctx: PartContext) -> None:
    from scipy.optimize import brentq

    from ..displaced import kernels as k
    from ..displaced import critical_elevation, default_model, growth_comparison, stability_map
    from ..plotting.displaced import plot_admissible, plot_growth_comparison, plot_stability_map

    model = default_model()
    psi_p, w_p = critical_elevation(model, "paper")
    psi_c, w_c = critical_elevation(model, "corrected")
    why = ("Eq. (24) keeps |h| = |r x v| constant in the centrifugal term h^2/(r^2 rho); with the thrust in the "
           "plane of the Sun line and the orbit axis there is no force along phi, so a perturbed sail keeps "
           "h_z = rho^2 phi_dot instead, and the centrifugal term is h_z^2/rho^3. That changes a_11 and a_12; the "
           "full 3-D simulation follows the corrected coefficients (see the figure below), so esail publishes 15.2 deg")
    ctx.number("Abstract, Sec. 4, Fig. 8", "elevation above which displaced orbits are unstable (paper's Eqs. 28-31)",
               "deg", "20", psi_p / DEG, tol=0.5)
    ctx.number("Abstract, Sec. 4, Fig. 8", "elevation above which displaced orbits are unstable (corrected a_ij)",
               "deg", "20", psi_c / DEG, tol=0.5, reason=why)

    def c_at_psi0(w: float) -> float:
        a = k.stability_coefficients(np.asarray(0.0), np.asarray(w), "corrected")
        return float(k.characteristic(*a)[1])

    ctx.number("Eq. (23)", "ecliptic orbits (psi = 0) are stable above this (omega/omega_tilde)^2", "", "0.5",
               brentq(c_at_psi0, 0.4, 0.6, xtol=1e-14), tol=1e-9)
    psi = np.linspace(*MAP_PSI_DEG[:2], MAP_PSI_DEG[2]) * DEG
    w = np.linspace(*MAP_W[:2], MAP_W[2])
    m = stability_map(psi, w, model)
    i1 = int(np.argmin(np.abs(w - 1.0)))
    for variant in ("paper", "corrected"):
        adm = m.admissible(variant)[i1]
        ctx.number("Sec. 4, Fig. 8", f"largest elevation of a stable Type II orbit ({variant} coefficients)", "deg",
                   "0", float(psi[adm].max() / DEG) if adm.any() else float("nan"), tol=0.25)
    ctx.note(f"The admissible region ends in a point: psi = {psi_p / DEG:.2f} deg at w = {w_p:.4f} with the paper's "
             f"coefficients (where the cone angle reaches its maximum), psi = {psi_c / DEG:.2f} deg at w = {w_c:.4f} "
             f"with the corrected ones. Map grid: psi {MAP_PSI_DEG[0]:g}-{MAP_PSI_DEG[1]:g} deg in {MAP_PSI_DEG[2]} "
             f"points, w = (omega/omega_tilde)^2 {MAP_W[0]:g}-{MAP_W[1]:g} in {MAP_W[2]} points.")
    fig, (a, b) = plotting.new_axes(2)
    plot_stability_map(m, "paper", ax=a)
    plot_stability_map(m, "corrected", ax=b)
    ctx.figure("DNKO-fig7", "Fig. 7", "Stability and feasibility over (psi, w) with the paper's coefficients (a) "
               "and the corrected ones (b); the cone-angle limit is the refined model's 19.76 deg.", fig)
    fig, (a,) = plotting.new_axes(1)
    plot_admissible(m, ax=a)
    ctx.figure("DNKO-fig8", "Fig. 8", "Admissible (feasible and linearly stable) band of w against elevation, "
               "for both sets of coefficients.", fig)
    comp = growth_comparison(np.array(CHECK_PSI_DEG) * DEG, np.array(CHECK_W))
    ok = comp.success
    ctx.invariant(f"nonlinear check, {int(ok.sum())} perturbed orbits, 60-400 / omega_tilde each",
                  "h_z = rho^2 dphi/dt (/|h_z(0)|)", float(np.max(comp.hz_drift[ok])) if ok.any() else float("nan"),
                  INVARIANT_TOL, case="thrust in the meridian plane: no torque about the orbit axis")
    scale = np.maximum(comp.measured[ok], 0.05)
    err_c = np.max(np.abs(comp.measured[ok] - comp.corrected[ok]) / scale)
    err_p = np.max(np.abs(comp.measured[ok] - comp.paper[ok]) / scale)
    wrong_p = int(np.sum((comp.paper[ok] == 0) != (comp.measured[ok] < 0.005)))
    wrong_c = int(np.sum((comp.corrected[ok] == 0) != (comp.measured[ok] < 0.005)))
    ctx.note(f"Nonlinear check at {ok.sum()} feasible points of psi {list(CHECK_PSI_DEG)} deg x w {list(CHECK_W)} "
             f"(3-D propagation at rtol 1e-12, perturbation 1e-7 r0 at the nominal h_z): largest difference of the "
             f"simulated growth rate from the corrected linear rate {err_c:.1%}, from the paper's {err_p:.0%} "
             f"(relative to max(rate, 0.05 omega_tilde)); stability verdicts wrong at {wrong_c} points with the "
             f"corrected coefficients and {wrong_p} with the paper's.")
    fig, (a,) = plotting.new_axes(1)
    plot_growth_comparison(comp, ax=a)
    ctx.figure("DNKO-growth", "Sec. 4 (check)", "Growth rate of a perturbation in the full nonlinear 3-D motion "
               "against the two linear predictions; the corrected coefficients lie on the diagonal.", fig)
