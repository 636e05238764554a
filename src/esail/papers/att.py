"""Bassetto, Mengali & Quarta (2019), "Attitude dynamics of an electric sail model with a realistic shape".

Parts: the sail model and Table 1 (Secs. 2-3); the uncontrolled attitude of sails 1 and 5 (Sec. 3,
Figs. 4-7) with nutation and precession periods measured against the linearised and the exact
(heavy-top) values; torque removal (Sec. 4, Fig. 9, Eqs. 40 and 42) against the numerical root of
the tether-by-tether balance; and the closed-loop check the paper leaves open.
"""

from __future__ import annotations

import math

import numpy as np

from ..constants import AU, DEG, GM_SUN, HOUR, KM, RPH
from .. import plotting  # lazy packages: the report's process imports no matplotlib or scipy
from .base import Paper, PartContext, register_paper

ATT = register_paper(Paper(
    "ATT",
    "Attitude dynamics of an electric sail model with a realistic shape",
    "M. Bassetto, G. Mengali, A. A. Quarta, Acta Astronautica 159 (2019) 250-257",
))

TABLE1 = (("att-sail-1", "43.46"), ("att-sail-2", "21.73"), ("att-sail-3", "14.49"), ("att-sail-4", "10.86"),
          ("att-sail-5", "8.69"))
# Time spans and output grids of Figs. 4-7 (the paper gives neither): about four precession periods
# of sail 1 and nine of sail 5; the grid resolves the fast turn of k's azimuth near alpha_n min.
SPAN_SAIL1, NUM_SAIL1 = 2000.0, 4001
SPAN_SAIL5, NUM_SAIL5 = 300.0, 6001
CLOSED_LOOP_SPIN_PERIODS = 20
DRIFT_N = (20, 50, 100, 200, 500)


def _sails() -> dict[str, object]:
    from ..attitude import from_case

    return {name: from_case(name) for name, _ in TABLE1}


@ATT.part("Sail model and Table 1 (Secs. 2-3)")
def sail_model(ctx: PartContext) -> None:
    from ..attitude import compact_loads, tether_loads

    sails = _sails()
    s1 = sails["att-sail-1"]
    wl = s1.omega * s1.L            # rad/s m: omega L is the same for the five sails (omega_max ~ 1/L)
    for i, (name, printed) in enumerate(TABLE1[1:], start=2):
        s = sails[name]
        ctx.number("Table 1", f"spin rate of E-sail {i} from omega L of E-sail 1 ({wl / RPH / KM:.2f} rph km)",
                   "rph", printed, wl / s.L / RPH)
    for i, (name, _) in enumerate(TABLE1, start=1):
        s = sails[name]
        nl = s.N * s.L / KM
        ctx.number("Sec. 3", f"N L of E-sail {i} ('(NL) = 1000 km')", "km", "1000", nl,
                   reason="" if abs(nl - 1000) < 0.5 else
                   f"N must be even: 1000 km / {s.L / KM:g} km is not an even integer and Table 1 rounds it up to "
                   f"N = {s.N} (N L = 1008 km for sails 3 and 4; docs/papers-notes.md#att-nl)")
    ctx.number("Sec. 3", "mean motion of a circular heliocentric orbit at 1 au", "rad/s", "1.99e-7",
               math.sqrt(GM_SUN / AU**3))
    rows = []
    worst_t = worst_f = 0.0
    for i, (name, _) in enumerate(TABLE1, start=1):
        s = sails[name]
        ints = s.shape().integrals()
        for a in (2.0, 10.0, 30.0):
            tl = tether_loads(s, a * DEG, 1.234)
            f_c, t_c = compact_loads(s, a * DEG, 1.234, coefficients="shape")
            worst_t = max(worst_t, float(np.max(np.abs(tl.torque - t_c)) / np.linalg.norm(t_c)))
            worst_f = max(worst_f, float(np.max(np.abs(tl.force - f_c)) / np.linalg.norm(f_c)))
        rows.append((f"{i}", f"{s.sigma:.4e}", f"{s.b_l:.5f}", f"{s.M_eq8:.5f}", f"{ints.M:.5f}", f"{ints.P:.6f}",
                     f"{s.shape().x_t / s.L:.6f}", f"{s.h:.4g}"))
    ctx.table("Derived parameters of the five sails at 20 kV, n = 5 cm^-3 (Notes on the papers, att-density) and "
              "rho = 1e-5 kg/m.", ("E-sail", "sigma [kg/m/s]", "b_l [-]", "M, Eq. (8) [-]", "M, shape [-]",
                                   "P, shape [-]", "x_t/L [-]", "h [-]"), rows)
    ctx.note(f"The tether-by-tether sum (Eqs. 43-51, 32-point Gauss-Legendre quadrature along every tether, "
             f"logarithmic shape with the tip where the arc length is L) equals the compact Eqs. (4) and (6) with "
             f"the shape's own P and M to {max(worst_f, worst_t):.1e} (relative) at pitch 2, 10 and 30 deg for the "
             "five sails. Eq. (8)'s P = 1 and M = ln4 sigma u/(rho omega^2 L) are its small-slope limit: they differ "
             "from the shape's values by O(b_l^2), below 0.03% here.")


@ATT.part("Attitude without control (Sec. 3, Figs. 4-7)")
def free_motion(ctx: PartContext) -> None:
    from ..attitude import from_case, heavy_top_periods, linear_periods, measure_periods, simulate_attitude

    columns = []
    for name, span, num, figs in (("att-sail-1", SPAN_SAIL1, NUM_SAIL1, ("4", "5")),
                                  ("att-sail-5", SPAN_SAIL5, NUM_SAIL5, ("6", "7"))):
        s = from_case(name)
        h = simulate_attitude(s, span, num=num, label=name)
        he = simulate_attitude(s, span, num=num, form="euler312")
        if not (h.success and he.success):
            raise RuntimeError(f"{name}: {h.message}; {he.message}")
        m = measure_periods(h)
        lp = linear_periods(s.h, s.lam, s.omega)
        ex = heavy_top_periods(s.h, s.lam, s.omega, 10 * DEG)
        _free_motion_invariants(ctx, s, name, span, num, h, he)
        columns.append((
            f"{s.h:.4g}", f"{np.min(h.alpha_n) / DEG:.3f}", f"{ex.alpha_min / DEG:.3f}", f"{m.nutation:.4f}",
            f"{ex.nutation:.4f}", f"{lp.pitch:.4f} ({(lp.pitch / m.nutation - 1):+.2%})", f"{m.precession:.3f}",
            f"{ex.precession:.3f}", f"{lp.precession:.3f} ({(lp.precession / m.precession - 1):+.2%})",
            f"{lp.nutation_inertial:.3f}", f"{h.sun_line_momentum_drift:.1e}", f"{h.energy_drift:.1e}",
            f"{h.spin_drift:.0e}", f"{np.max(np.abs(h.alpha_n - he.alpha_n)) / DEG:.1e}"))
        _free_motion_figures(ctx, name, span, figs, h)
    ctx.note("Integration: heyoka (Taylor, rtol 1e-12) through esail.core.propagate, time scaled by omega; "
             "quaternion kinematics (the 3-1-2 form of Eqs. 11-13 run beside it as a check). psi0 is not given by "
             "the paper: psi0 = 0 (it only turns the k_x, k_y curves about the Sun line). The span is not given "
             f"either: {SPAN_SAIL1:g} s for sail 1, {SPAN_SAIL5:g} s for sail 5 (about 4 and 9 precession periods). "
             "Pitch period = period of alpha_n (the nutation of the figures); precession = mean turn of k about the "
             "Sun line; exact values from Lagrange's heavy top (the torque of Eq. 10 derives from -C cos alpha_n).")
    ctx.table(f"Free motion from alpha_n = 10 deg, at rest: sail 1 over {SPAN_SAIL1:g} s, sail 5 over "
              f"{SPAN_SAIL5:g} s. Linear values with their difference from the measured ones; drifts relative.",
              ("quantity", "att-sail-1", "att-sail-5"),
              [(q, *vals) for q, vals in zip(FREE_MOTION_ROWS, zip(*columns))])
    ctx.note("As the paper says, the nutation and precession are faster, and the nutation wider, for longer "
             "tethers: h grows as L^3 at fixed N L and omega L, from 0.29 (sail 1, gyroscopic: alpha_n stays "
             "within 8.1-10 deg) to 182 (sail 5, close to a spherical pendulum through the Sun line).")


FREE_MOTION_ROWS = ("h [-]", "smallest alpha_n, simulated [deg]", "smallest alpha_n, heavy top [deg]",
                    "pitch period, measured [s]", "pitch period, exact [s]", "pitch period, linear [s]",
                    "precession period, measured [s]", "precession period, exact [s]",
                    "precession period, linear [s]", "inertial nutation period, linear [s]",
                    "drift of the angular momentum about the Sun line [-]", "drift of the energy [-]",
                    "drift of omega [-]", "largest difference in alpha_n, quaternions vs 3-1-2 [deg]")


def _free_motion_figures(ctx: PartContext, name: str, span: float, figs: tuple[str, str], h) -> None:
    """Figs. 4-5 (sail 1) or 6-7 (sail 5): pitch angle and spin axis, then the thrust components."""
    from ..plotting.attitude import plot_axis, plot_pitch, plot_thrust

    fig, (a, b) = plotting.new_axes(2)
    plot_pitch(h, ax=a)
    plot_axis(h, ax=b)
    ctx.figure(f"ATT-fig{figs[0]}", f"Fig. {figs[0]}", f"Pitch angle and inertial components k_x, k_y of the spin "
               f"axis of {name} from alpha_n = 10 deg, delta_n = 90 deg, psi = 0, at rest; {span:g} s.", fig)
    fig, (a, b) = plotting.new_axes(2)
    plot_thrust(h, ax=a, component="xy")
    plot_thrust(h, ax=b, component="z")
    ctx.figure(f"ATT-fig{figs[1]}", f"Fig. {figs[1]}", f"Thrust components in the inertial frame (z: the Sun "
               f"line), Eq. (9), {name}: the transverse components average out, the mean thrust is radial.", fig)


# Tolerance of an invariant's drift over a report run (docs/design.md, "Invariants in the report"):
# heyoka's error per step is within rtol = 1e-12 of the state; over the few hundred steps of a run
# the errors add at worst linearly, so 1000 rtol.
INVARIANT_TOL = 1e-9
TORQUE_FREE_RATES = (0.1, -0.05)   # transverse rates of the torque-free control runs, over omega0


def _free_motion_invariants(ctx: PartContext, s, name: str, span: float, num: int, h, he) -> None:
    """Invariant records of the two runs of ``name`` and of its torque-free control runs."""
    from ..attitude import simulate_attitude

    for hist, form in ((h, "quaternions"), (he, "3-1-2 Euler angles")):
        run = f"{name}, {span:g} s, {form}"
        ctx.invariant(run, "L_z, angular momentum about the Sun line (/|L|)", hist.sun_line_momentum_drift,
                      INVARIANT_TOL, case="Eq. (10) torque: normal to the Sun line")
        ctx.invariant(run, "energy T - C cos(alpha_n)", hist.energy_drift, INVARIANT_TOL,
                      case="Eq. (10) torque derives from -C cos(alpha_n)")
    om = tuple(x * s.omega for x in TORQUE_FREE_RATES)
    for form, label in (("quaternion", "quaternions"), ("euler312", "3-1-2 Euler angles")):
        free = simulate_attitude(s, span, num=num, form=form, torque="none", Omega0=om)
        if not free.success:
            raise RuntimeError(f"{name}, torque-free: {free.message}")
        ctx.invariant(f"{name}, {span:g} s, {label}, torque-free control run (transverse rates "
                      f"{TORQUE_FREE_RATES[0]:g}, {TORQUE_FREE_RATES[1]:g} omega0)", "angular momentum vector L (/|L|)",
                      free.angular_momentum_drift, INVARIANT_TOL,
                      case="torque-free (h = 0): the control experiment for the whole vector")


@ATT.part("Torque removal (Sec. 4, Fig. 9, Eqs. 40 and 42)")
def removal(ctx: PartContext) -> None:
    from ..attitude import removal_curves, toivanen_janhunen, torque_balance_root, torque_removal
    from ..attitude.control import law_ratio
    from ..plotting.attitude import plot_removal

    sails = _sails()
    s5 = sails["att-sail-5"]
    a10 = 10 * DEG
    eq40 = torque_removal(s5, a10)
    root = torque_balance_root(s5, a10)
    ctx.number("Sec. 4", "sigma1/sigma, E-sail 5, alpha_n = 10 deg (Eq. 40)", "", "0.9938", eq40.sigma1_ratio)
    ctx.number("Sec. 4", "sigma2/sigma, E-sail 5, alpha_n = 10 deg (Eq. 40)", "", "1.0062", eq40.sigma2_ratio)
    ctx.number("Sec. 4", "sigma1/sigma, E-sail 5, 10 deg: root of the tether-by-tether balance", "", "0.9938",
               root.sigma1_ratio)
    ctx.number("Sec. 4", "sigma2/sigma, E-sail 5, 10 deg: root of the tether-by-tether balance", "", "1.0062",
               2.0 - root.sigma1_ratio)
    dv = max((1.0 - torque_removal(s, a10).sigma1_ratio) * (s.V - s.V_w) / s.V for s in sails.values())
    ctx.number("Sec. 5", "largest voltage change |V1 - V|/V at 10 deg, five sails ('on the order of 1% or less')",
               "%", "1", 100 * dv, tol=0.5)
    ctx.note(f"At the instant of Eq. (33) the tether-by-tether root gives sigma1/sigma = {root.sigma1_ratio:.7f} "
             f"against Eq. (40)'s {eq40.sigma1_ratio:.7f}: Eq. (40)'s small-slope integrals (f'^2 = 0, x_t = L) "
             f"change the modulation depth by {((1 - root.sigma1_ratio) / (1 - eq40.sigma1_ratio) - 1):+.3%}. At "
             f"the root all three torque components vanish (|T| = {np.linalg.norm(root.residual_torque):.1e} N m "
             f"against {root.uncontrolled_torque:.3f} N m uncontrolled), as the paper states for Eqs. (24)-(26). "
             f"Voltages for sail 5: V1 = {eq40.V1 / 1e3:.4f} kV, V2 = {eq40.V2 / 1e3:.4f} kV.")
    alphas = np.linspace(0.0, 10.0, 101) * DEG
    curves = removal_curves({f"E-sail {i}": s for i, s in enumerate(sails.values(), start=1)}, alphas,
                            np.array([2.0, 4.0, 6.0, 8.0, 10.0]) * DEG)
    worst = float(np.max(np.abs((1 - curves.root) / (1 - curves.eq40[:, [20, 40, 60, 80, 100]]) - 1)))
    fig, (a,) = plotting.new_axes(1, size=(5.5, 4.2))
    plot_removal(curves, ax=a)
    ctx.figure("ATT-fig9", "Fig. 9", "sigma1/sigma against the pitch angle for the five sails of Table 1: Eq. (40) "
               "(solid), Toivanen-Janhunen's Eq. (42) with the same small-angle slope (dotted), and the numerical "
               f"root of the tether-by-tether balance (circles; within {worst:.2%} of Eq. 40 in 1 - sigma1/sigma).", fig)
    fine = np.linspace(1e-4, 45.0, 45001) * DEG
    ratio = (1.0 - toivanen_janhunen(s5, fine)) / law_ratio(s5, fine, "eq40")
    marks = []
    for lim in (0.01, 0.05, 0.10):
        idx = int(np.argmax(np.abs(ratio - 1.0) > lim))
        marks.append(f"{lim:.0%} up to alpha_n = {fine[idx] / DEG:.2f} deg")
    ctx.note("Eqs. (40) and (42): the paper gives Eq. (42) only as a proportionality, so its constant is set to "
             "Eq. (40)'s small-angle slope; their modulation depths then differ by the factor cos(alpha_n)(1 + "
             "sin(alpha_n)), whatever the sail: they agree to " + ", ".join(marks) +
             f"; at 10 deg Eq. (42) asks {ratio[np.argmin(np.abs(fine - a10))] - 1:+.1%} more modulation.")


@ATT.part("Torque removal in closed loop (beyond the paper)", cost=3.2)
def closed_loop(ctx: PartContext) -> None:
    from ..attitude import from_case, simulate_attitude
    from ..plotting.attitude import plot_closed_loop_azimuth, plot_closed_loop_pitch

    s5 = from_case("att-sail-5")
    span = CLOSED_LOOP_SPIN_PERIODS * 2 * math.pi / s5.omega
    runs, rows = _closed_loop_runs(s5, span)
    free = simulate_attitude(s5, 120.0, num=1201)
    ctx.invariant(f"E-sail 5 held at 10 deg, {len(runs)} runs of {span / HOUR:.2f} h and the runs over N",
                  "none (controlled)", float("nan"), float("nan"),
                  case="the modulation torque has components along the Sun line and the spin axis, so no integral "
                       "is left; the free-motion part checks the same integrator")
    ctx.note(f"E-sail 5 held at alpha_n = 10 deg for {CLOSED_LOOP_SPIN_PERIODS} spin periods ({span / HOUR:.2f} h), "
             "from rest, under the tether-by-tether torque of the logarithmic shape (exact tip), each tether switching "
             "between sigma1 and sigma2 = 2 sigma - sigma1 as it crosses the partition plane through k and T "
             f"(about {runs[0].switches} crossings, located as integration events). Laws: eq40 = Eq. (40); exact = the "
             "same balance with the exact shape integrals; averaged = the torque averaged over the switching cycle "
             "cancelled (factor pi/4 for N sin(pi/N)/4).")
    ctx.table("E-sail 5 held at 10 deg, per law and start: the residual torque is the cycle average of the "
              "tether-by-tether torque over the uncontrolled one; predictions from the averaging theory.",
              CLOSED_LOOP_COLUMNS, rows)
    fig, (a, b, c) = plotting.new_axes(3, size=(4.4, 3.8))
    plot_closed_loop_pitch([runs[0]], ax=a, free=free, t_max=120.0)
    plot_closed_loop_pitch([runs[0], runs[1]], ax=b, offset=True, t_max=120.0)
    plot_closed_loop_azimuth(runs, ax=c)
    for ax, tag in zip((a, b, c), "abc"):
        ax.set_title(f"({tag})", fontsize="small")
    ctx.figure("ATT-closed-loop", "Sec. 4 (check)", "E-sail 5 under two-half-sail voltage modulation (Eq. 40): (a) "
               "pitch angle held at 10 deg against the free motion; (b) its excursion in millidegrees, for a start at "
               "a partition crossing and at the zero-drift phase; (c) azimuth of the spin axis about the Sun line over "
               f"{span / HOUR:.1f} h for the three laws and both starts.", fig)
    _drift_against_tethers(ctx, s5)
    ctx.note("Reading: the pitch angle is held (to 0.01 deg) and the thrust magnitude is unchanged to 2e-5, as the "
             "paper claims, but the transverse thrust turns about the Sun line. Two causes, both separated by the "
             "runs above: (1) the torque left by the law, averaged over the switching cycle: Eq. (40) balances the "
             "torque at the one instant of Eq. (33); averaged over the cycle its modulation is short by "
             "1 - (N/pi) sin(pi/N) ~ pi^2/(6 N^2) (1.6e-4 for N = 100), and its small-slope integrals by another "
             "5.3e-4 for sail 5; (2) the switching ripple: between crossings the modulation torque is fixed in the "
             "body and sweeps +-pi/N about its mean, and its integral leaves an azimuthal rate set by the phase at "
             "which the modulation starts, B [cos(phi_0) - (N/pi) sin(pi/N)], zero at phi_0 = +-arccos((N/pi) "
             "sin(pi/N)) ~ +-pi/(sqrt(3) N). The averaged theory predicts both for N >= 50; at N <= 20 the "
             "switching frequency N omega nears the pitch oscillation frequency (13.5 omega for sail 5) and "
             "averaging fails. What is left at the zero-drift start (3.4 deg/h at N = 100) falls as 1/N^2. With "
             "the paper's I_t = 1000 kg m^2 these rates are large; a real sail's tethers alone have "
             "I_t ~ N rho L^3/6 ~ 2e8 kg m^2, which scales h, the ripple and the drift down by that factor.")


CLOSED_LOOP_COLUMNS = ("law", "start (phase [pi/N])", "residual torque [-]", "closed form [-]",
                       "mean pitch offset [deg] (predicted)", "pitch peak to peak [deg]",
                       "azimuth drift [deg/h] (predicted: residual + ripple)", "max | |F|/|F_equal| - 1 |",
                       "spin rate change [-]")


def _closed_loop_runs(s5, span: float) -> tuple[list, list[tuple[str, ...]]]:
    """Sail 5 held at 10 deg under the three laws, from a partition crossing and from the zero-drift
    phase: the runs and one table row per run."""
    from ..attitude import partition_average, simulate_torque_removal, torque_removal, zero_drift_clock_angle

    a10 = 10 * DEG
    d_zero = zero_drift_clock_angle(s5.N)
    runs, rows = [], []
    for law in ("eq40", "exact", "averaged"):
        pa = partition_average(s5, a10, torque_removal(s5, a10, law).sigma1_ratio)
        for start, d0 in (("at a crossing", 90 * DEG), ("zero-drift phase", d_zero)):
            c = simulate_torque_removal(s5, span, alpha_n=a10, delta_n0=d0, law=law, num=4001,
                                        label=f"{law}, {start}")
            if not c.success:
                raise RuntimeError(c.message)
            runs.append(c)
            rows.append((law, f"{start} ({c.start_phase * s5.N / math.pi:+.3f})", f"{pa.residual_fraction:.2e}",
                         f"{c.residual_fraction:.2e}",
                         f"{math.degrees(c.pitch_offset):+.4f} ({math.degrees(c.predicted_pitch_offset):+.4f})",
                         f"{math.degrees(c.pitch_range):.4f}",
                         f"{c.drift_rate / DEG * HOUR:+.2f} ({c.predicted_drift_rate / DEG * HOUR:+.2f}: "
                         f"{c.predicted_drift_residual / DEG * HOUR:+.2f} {c.predicted_drift_ripple / DEG * HOUR:+.2f})",
                         f"{c.thrust_change:.1e}", f"{c.spin_change:.1e}"))
    return runs, rows


def _drift_against_tethers(ctx: PartContext, s5) -> None:
    """The azimuth drift of the held sail against the number of tethers (law exact), both starts."""
    from ..attitude import SpinningSail, simulate_torque_removal, zero_drift_clock_angle
    from ..plotting.attitude import plot_drift_vs_tethers

    a10 = 10 * DEG
    groups = [[], []]
    for n in DRIFT_N:
        s = SpinningSail(N=n, L=s5.L, omega=s5.omega, V=s5.V, I_t=s5.I_t, lam=s5.lam)
        spn = (10 if n > 100 else 20) * 2 * math.pi / s.omega
        groups[0].append(simulate_torque_removal(s, spn, alpha_n=a10, law="exact", num=1001))
        groups[1].append(simulate_torque_removal(s, spn, alpha_n=a10, law="exact", num=1001,
                                                 delta_n0=zero_drift_clock_angle(n)))
    fig, (a,) = plotting.new_axes(1)
    plot_drift_vs_tethers(groups, ax=a, labels=("start at a crossing", "zero-drift start"))
    ctx.figure("ATT-drift-N", "Sec. 4 (check)", "Azimuth drift of the held sail against the number of tethers "
               "(E-sail 5's L, omega, V; law exact, so that only the discreteness of the tethers acts).", fig)
    ctx.table("How the residual drift of the held sail depends on the number of tethers N (E-sail 5's L, omega "
              "and V, law exact).", ("N", "drift from a crossing [deg/h]", "predicted [deg/h]",
                                     "drift from the zero-drift phase [deg/h]", "predicted [deg/h]"),
              [(f"{c.N}", f"{c.drift_rate / DEG * HOUR:+.2f}", f"{c.predicted_drift_rate / DEG * HOUR:+.2f}",
                f"{z.drift_rate / DEG * HOUR:+.3f}", f"{z.predicted_drift_rate / DEG * HOUR:+.3f}")
               for c, z in zip(*groups)])


@ATT.part("Flying MT's Earth-Mars transfer at a_c = 1 mm/s^2 with the Table 1 sails (issue 19, beyond the papers)",
          cost=2.2)
def flying(ctx: PartContext) -> None:
    from .att_fly import fly_part

    fly_part(ctx, (1.0,))


@ATT.part("Flying MT's Earth-Mars transfer at a_c = 0.1 mm/s^2 with the Table 1 sails (issue 19, beyond the papers)",
          cost=5.0)
def flying_low(ctx: PartContext) -> None:
    from .att_fly import fly_part

    fly_part(ctx, (0.1,))
