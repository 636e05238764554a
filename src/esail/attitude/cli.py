"""``esail attitude``: attitude dynamics and torque removal of a spinning E-sail (ATT).

Registered into the ``esail`` command by :mod:`esail.cli` (module attribute ``command``). Module-level
imports stay light; the numerical modules load when the command runs.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from ..cli_types import FLOAT

_SAIL_OPTIONS = {"tethers": "N", "length_km": "L_km", "omega_rph": "omega_rph", "voltage_kv": "V_kv",
                 "inertia_kg_m2": "I_t_kg_m2", "lam": "lam"}
_INITIAL_OPTIONS = {"alpha_n_deg": "alpha_n_deg", "delta_n_deg": "delta_n_deg", "psi_deg": "psi_deg"}
_RUN_OPTIONS = {"duration_h": "duration_h", "num": "num", "form": "form", "torque": "torque"}


@click.command("attitude")
@click.argument("scenario", required=False, type=click.Path(path_type=Path))
@click.option("--case", help="An ATT Table 1 preset, att-sail-1 ... att-sail-5 (see `esail cases --kind attitude`).")
@click.option("--tethers", type=int, help="Number of tethers N [-], even, in [4, 100000].")
@click.option("--length-km", type=FLOAT, help="Tether length L [km], (0, 1000].")
@click.option("--omega-rph", type=FLOAT, help="Spin rate omega [rph, revolutions per hour], (0, 3600].")
@click.option("--voltage-kv", type=FLOAT, help="Tether voltage V [kV], above V_w = 1 kV.")
@click.option("--inertia-kg-m2", type=FLOAT, help="Transverse moment of inertia I_t [kg m^2], > 0.")
@click.option("--lam", type=FLOAT, help="lambda = (I_t - I_z)/I_t [-], [-1, 1).")
@click.option("--alpha-n-deg", type=FLOAT, help="Initial pitch angle [deg], [0, 180]; default 10.")
@click.option("--delta-n-deg", type=FLOAT, help="Initial clock angle [deg]; default 90.")
@click.option("--psi-deg", type=FLOAT, help="Initial 3-1-2 angle psi [deg]; default 0.")
@click.option("--duration-h", type=FLOAT, help="Simulated time [h], > 0; default four precession periods.")
@click.option("--num", type=int, help="Output points [-], [2, 2000001]; default 2001.")
@click.option("--form", type=click.Choice(["quaternion", "euler312"]),
              help="Attitude coordinates [-]: quaternion (default) or the paper's 3-1-2 Euler angles.")
@click.option("--torque", type=click.Choice(["eq10", "shape"]),
              help="Torque model [-]: eq10 (ATT Eq. 10, default) or shape (Eq. 6, M of the log tether shape).")
@click.option("--control/--no-control", default=None,
              help="Also hold the pitch angle by voltage modulation, in closed loop [-].")
@click.option("--law", type=click.Choice(["eq40", "exact", "averaged"]),
              help="Voltage law of the closed loop [-]: eq40 (default), exact, averaged.")
@click.option("--control-duration-h", type=FLOAT, help="Closed-loop simulated time [h], > 0; default 20 spin periods.")
@click.option("--zero-drift-start", is_flag=True, default=None,
              help="Start the modulation at the partition phase that leaves no switching drift [-].")
@click.option("--out", type=click.Path(path_type=Path), default=Path("esail-attitude"), show_default=True,
              help="Output directory (replaced whole when the command succeeds).")
def command(scenario: Path | None, case: str | None, control: bool | None, law: str | None,
            control_duration_h: float | None, zero_drift_start: bool | None, out: Path, **options: Any) -> None:
    """Simulate the attitude of a spinning E-sail under its tether-shape torque (ATT Eqs. 11-20), tabulate
    the torque-removal voltages (Eq. 40, Fig. 9) and optionally hold the attitude in closed loop.

    Writes history.csv, attitude.png, thrust.png, removal.csv, removal.png, summary.json, and with
    --control closed_loop.csv and closed_loop.png.
    """
    data = _scenario_data(scenario, case, options, control, law, control_duration_h, zero_drift_start)
    source = str(scenario) if scenario is not None and data.pop("_only_file", False) else "command line"
    data.pop("_only_file", None)
    _run(data, source, out)


def _scenario_data(scenario: Path | None, case: str | None, options: dict[str, Any], control: bool | None,
                   law: str | None, control_duration_h: float | None, zero_drift_start: bool | None) -> dict[str, Any]:
    data: dict[str, Any] = {"analysis": "attitude", "sail": {}}
    only_file = scenario is not None
    if scenario is not None:
        from ..errors import InputError
        from ..scenario import load_scenario

        spec = load_scenario(scenario)
        if spec.analysis != "attitude":
            raise InputError(f"{scenario}: analysis = {spec.analysis!r}: esail attitude needs analysis = \"attitude\"")
        data = spec.model_dump(exclude_none=True)
    if case is not None:
        data["sail"] = {"case": case}
        only_file = False
    for table, names in (("sail", _SAIL_OPTIONS), ("initial", _INITIAL_OPTIONS), ("run", _RUN_OPTIONS)):
        for opt, key in names.items():
            if options.get(opt) is not None:
                data.setdefault(table, {})[key] = options[opt]
                only_file = False
    if control is False:
        data.pop("control", None)
        only_file = False
    elif control or law is not None or control_duration_h is not None or zero_drift_start:
        c = data.setdefault("control", {})
        if law is not None:
            c["law"] = law
        if control_duration_h is not None:
            c["duration_h"] = control_duration_h
        if zero_drift_start:
            c["start"] = "zero-drift"
        only_file = False
    sail = data.setdefault("sail", {})
    if "case" not in sail and not any(k in sail for k in ("N", "L_km", "omega_rph")):
        sail["case"] = "att-sail-5"     # the paper's Figs. 6-7 sail, as the base of partial options
    data["_only_file"] = only_file
    return data


def _run(data: dict[str, Any], source: str, out: Path) -> None:
    """Validate, compute, write the outputs (atomically) and print a summary."""
    import json
    import math

    import numpy as np

    from .. import __version__
    from ..constants import DEG, HOUR, RPH
    from ..errors import EsailError
    from ..io import atomic_output_dir, write_csv
    from ..scenario import parse_scenario
    from . import control as ctl
    from .dynamics import heavy_top_periods, linear_periods, measure_periods, simulate_attitude
    from .scenario import AttitudeScenario

    spec = parse_scenario(data, source)
    assert isinstance(spec, AttitudeScenario)
    sail = spec.sail.build()
    init = spec.initial_si()
    hist = simulate_attitude(sail, spec.duration(), num=spec.run.num, form=spec.run.form, torque=spec.run.torque,
                             rtol=spec.run.rtol, **init)
    if not hist.success and len(hist.t) < 2:
        raise EsailError(f"attitude simulation failed: {hist.message}")
    lin = linear_periods(hist.h, sail.lam, sail.omega)
    meas = measure_periods(hist)
    exact = None
    if init["alpha_n0"] > 0 and init["Omega0"] == (0.0, 0.0) and init["alpha_n0"] < math.pi:
        exact = heavy_top_periods(hist.h, sail.lam, sail.omega, init["alpha_n0"])
    alphas = np.linspace(0.0, spec.removal.alpha_max_deg, spec.removal.num) * DEG
    label = spec.sail.case or f"N={sail.N}, L={sail.L / 1e3:g} km"
    roots = alphas[1:] if len(alphas) <= 51 else alphas[np.unique(np.linspace(1, len(alphas) - 1, 50).astype(int))]
    curves = ctl.removal_curves({label: sail}, alphas, roots)
    closed = None
    c = spec.control
    if c is not None:
        a_hold = (c.alpha_n_deg * DEG) if c.alpha_n_deg is not None else init["alpha_n0"]
        if not 0.0 < a_hold < 0.5 * math.pi:
            from ..errors import InputError

            raise InputError(f"control.alpha_n_deg = {a_hold / DEG:g}: the pitch angle to hold must be in (0, 90) deg")
        d0 = ctl.zero_drift_clock_angle(sail.N, init["delta_n0"]) if c.start == "zero-drift" else init["delta_n0"]
        closed = ctl.simulate_torque_removal(sail, None if c.duration_h is None else c.duration_h * HOUR,
                                             alpha_n=a_hold, delta_n0=d0, law=c.law, num=c.num, label=c.law)
    summary: dict[str, Any] = {
        "esail": __version__, "sail": sail.summary(), "warnings": list(hist.warnings),
        "free": {"success": hist.success, "message": hist.message, "form": hist.form, "torque": hist.torque_model,
                 "duration_s": float(hist.t[-1]), "h": hist.h,
                 "alpha_n_min_deg": float(np.min(hist.alpha_n) / DEG),
                 "alpha_n_max_deg": float(np.max(hist.alpha_n) / DEG),
                 "pitch_period_s": {"measured": meas.nutation, "linear": lin.pitch,
                                    "exact": exact.nutation if exact else None},
                 "precession_period_s": {"measured": meas.precession, "linear": lin.precession,
                                         "exact": exact.precession if exact else None},
                 "nutation_inertial_period_s": lin.nutation_inertial, "period_message": meas.message,
                 "invariant_drift": {"sun_line_momentum": hist.sun_line_momentum_drift, "energy": hist.energy_drift,
                                     "spin_rate": hist.spin_drift}},
    }
    a0 = init["alpha_n0"]
    if 0.0 < a0 < 0.5 * math.pi:
        rem = ctl.torque_removal(sail, a0)
        root = ctl.torque_balance_root(sail, a0)
        summary["removal_at_alpha_n0"] = {"sigma1_ratio_eq40": rem.sigma1_ratio, "sigma2_ratio_eq40": rem.sigma2_ratio,
                                          "V1_kv": rem.V1 / 1e3, "V2_kv": rem.V2 / 1e3,
                                          "sigma1_ratio_root": root.sigma1_ratio, "warning": rem.warning}
    if closed is not None:
        summary["closed_loop"] = {
            "success": closed.success, "message": closed.message, "law": closed.law,
            "sigma1_ratio": closed.sigma1_ratio, "start_phase_pi_over_N": closed.start_phase * sail.N / math.pi,
            "pitch_offset_deg": closed.pitch_offset / DEG, "pitch_range_deg": closed.pitch_range / DEG,
            "drift_deg_h": closed.drift_rate / DEG * HOUR, "predicted_drift_deg_h": closed.predicted_drift_rate / DEG * HOUR,
            "thrust_change": closed.thrust_change, "spin_change": closed.spin_change,
            "residual_fraction": closed.residual_fraction, "warnings": list(closed.warnings)}
    with atomic_output_dir(out) as tmp:
        head = [f"esail {__version__} attitude ({source})",
                f"sail: N = {sail.N}, L = {sail.L:g} m, omega = {sail.omega / RPH:.6g} rph, V = {sail.V:g} V, "
                f"I_t = {sail.I_t:g} kg m^2, lambda = {sail.lam:g}; h = {hist.h:.6g}, form {hist.form}, torque {hist.torque_model}",
                hist.message]
        write_csv(tmp / "history.csv", hist.columns(), head)
        root_col = np.full(len(alphas), np.nan)
        root_col[np.searchsorted(alphas, roots)] = curves.root[0]
        root_col[0] = 1.0
        write_csv(tmp / "removal.csv", {"alpha_n_deg": curves.alpha_n / DEG, "sigma1_ratio_eq40": curves.eq40[0],
                                        "sigma1_ratio_root": root_col, "sigma1_ratio_eq42": curves.toivanen[0]},
                  head[:2] + ["eq40: ATT Eq. (40); root: tether-by-tether balance at Eq. (33) (at most 50 rows, "
                              "nan elsewhere); eq42: Toivanen-Janhunen scaled to Eq. (40)'s small-angle slope"])
        _figures(tmp, hist, curves, closed)
        if closed is not None:
            write_csv(tmp / "closed_loop.csv", closed.columns(), head[:2] + [closed.message])
        (tmp / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    click.echo(f"sail {label}: sigma = {sail.sigma:.6g} kg/m/s, b_l = {sail.b_l:.5g}, M = {sail.M_eq8:.5g}, "
               f"h = {hist.h:.5g}")
    for w in hist.warnings:
        click.echo(f"warning: {w}")
    click.echo(f"free motion: {hist.message}; alpha_n in [{np.min(hist.alpha_n) / DEG:.4f}, "
               f"{np.max(hist.alpha_n) / DEG:.4f}] deg")
    click.echo(f"  pitch period {meas.nutation:.6g} s (linear {lin.pitch:.6g} s), precession period "
               f"{meas.precession:.6g} s (linear {lin.precession:.6g} s)")
    click.echo(f"  invariants kept to: angular momentum about the Sun line {hist.sun_line_momentum_drift:.1e}, "
               f"energy {hist.energy_drift:.1e}, spin rate {hist.spin_drift:.1e} (relative)")
    if "removal_at_alpha_n0" in summary:
        r = summary["removal_at_alpha_n0"]
        click.echo(f"torque removal at alpha_n = {a0 / DEG:g} deg: sigma1/sigma = {r['sigma1_ratio_eq40']:.6f} (Eq. 40), "
                   f"{r['sigma1_ratio_root']:.6f} (tether-by-tether root); V1 = {r['V1_kv']:.4f} kV, "
                   f"V2 = {r['V2_kv']:.4f} kV")
        if r["warning"]:
            click.echo(f"warning: {r['warning']}")
    if closed is not None:
        cl = summary["closed_loop"]
        click.echo(f"closed loop ({closed.law}): {closed.message}; pitch offset {cl['pitch_offset_deg']:+.5f} deg, "
                   f"range {cl['pitch_range_deg']:.5f} deg, azimuth drift {cl['drift_deg_h']:+.4g} deg/h "
                   f"(predicted {cl['predicted_drift_deg_h']:+.4g}), |F| change {cl['thrust_change']:.2e}")
    files = "history.csv, attitude.png, thrust.png, removal.csv, removal.png, summary.json"
    click.echo(f"wrote {out}/{files}" + (", closed_loop.csv, closed_loop.png" if closed is not None else ""))


def _figures(tmp: Path, hist: Any, curves: Any, closed: Any) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from ..plotting import new_axes
    from ..plotting.attitude import (
        plot_axis, plot_closed_loop_azimuth, plot_closed_loop_pitch, plot_pitch, plot_removal, plot_thrust,
    )

    fig, (a, b) = new_axes(2)
    plot_pitch(hist, ax=a)
    plot_axis(hist, ax=b)
    fig.savefig(tmp / "attitude.png", dpi=110)
    fig, (a,) = new_axes(1)
    plot_thrust(hist, ax=a)
    fig.savefig(tmp / "thrust.png", dpi=110)
    fig, (a,) = new_axes(1)
    plot_removal(curves, ax=a)
    fig.savefig(tmp / "removal.png", dpi=110)
    if closed is not None:
        fig, (a, b) = new_axes(2)
        plot_closed_loop_pitch([closed], ax=a)
        plot_closed_loop_azimuth([closed], ax=b)
        fig.savefig(tmp / "closed_loop.png", dpi=110)
