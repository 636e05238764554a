"""``esail attitude``: attitude dynamics and torque removal of a spinning E-sail (ATT).

Parse, run (:func:`esail.attitude.analysis.run`), write (:func:`~esail.attitude.analysis.write_outputs`,
into a directory replaced whole on success), print. Registered into the ``esail`` command by
:mod:`esail.cli` (module attribute ``command``); module-level imports stay light (the options are
made from :mod:`.quantities`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from ..cli_types import FLOAT
from .quantities import CONTROL_QUANTITIES, INITIAL_QUANTITIES, RUN_QUANTITIES, SAIL_QUANTITIES

_TABLE = {**{k: "sail" for k in ("N", *SAIL_QUANTITIES)}, **{k: "initial" for k in INITIAL_QUANTITIES},
          **{k: "run" for k in ("num", *RUN_QUANTITIES)}}
_S, _I, _R, _C = SAIL_QUANTITIES, INITIAL_QUANTITIES, RUN_QUANTITIES, CONTROL_QUANTITIES


def _spec(scenario: Path | None, case: str | None, options: dict[str, Any], control: dict[str, Any]) -> Any:
    """The validated scenario: the file, then the case (``[sail] case``), then the options; the
    sail of Figs. 6-7 (att-sail-5) is the base of partial sail options."""
    from ..cli_common import scenario_data
    from ..scenario import parse_scenario

    data, source = scenario_data("attitude", scenario, case, options, table=_TABLE.__getitem__,
                                 from_case=lambda params: {"case": case}, case_table="sail")
    if case is not None:
        source = "command line"
    if control["control"] is False:
        data.pop("control", None)
        source = "command line"
    elif control["control"] or any(control[k] is not None for k in ("law", "duration_h", "start")):
        c = data.setdefault("control", {})
        c.update({k: control[k] for k in ("law", "duration_h", "start") if control[k] is not None})
        source = "command line"
    sail = data.setdefault("sail", {})
    if "case" not in sail and not any(k in sail for k in ("N", "L_km", "omega_rph")):
        sail["case"] = "att-sail-5"
    return parse_scenario(data, source), source


def _print(run_: Any, out: Path, files: list[str]) -> None:
    import numpy as np

    from ..constants import DEG

    sail, hist, s = run_.sail, run_.history, run_.summary
    lin, meas = run_.periods["linear"], run_.periods["measured"]
    click.echo(f"sail {run_.label}: sigma = {sail.sigma:.6g} kg/m/s, b_l = {sail.b_l:.5g}, M = {sail.M_eq8:.5g}, "
               f"h = {hist.h:.5g}")
    for w in hist.warnings:
        click.echo(f"warning: {w}")
    click.echo(f"free motion: {hist.message}; alpha_n in [{np.min(hist.alpha_n) / DEG:.4f}, "
               f"{np.max(hist.alpha_n) / DEG:.4f}] deg")
    click.echo(f"  pitch period {meas.nutation:.6g} s (linear {lin.pitch:.6g} s), precession period "
               f"{meas.precession:.6g} s (linear {lin.precession:.6g} s)")
    click.echo(f"  invariants kept to: angular momentum about the Sun line {hist.sun_line_momentum_drift:.1e}, "
               f"energy {hist.energy_drift:.1e}, spin rate {hist.spin_drift:.1e} (relative)")
    if "removal_at_alpha_n0" in s:
        r = s["removal_at_alpha_n0"]
        a0 = run_.spec.initial_si()["alpha_n0"]
        click.echo(f"torque removal at alpha_n = {a0 / DEG:g} deg: sigma1/sigma = {r['sigma1_ratio_eq40']:.6f} (Eq. 40), "
                   f"{r['sigma1_ratio_root']:.6f} (tether-by-tether root); V1 = {r['V1_kv']:.4f} kV, "
                   f"V2 = {r['V2_kv']:.4f} kV")
        if r["warning"]:
            click.echo(f"warning: {r['warning']}")
    closed = run_.closed
    if closed is not None:
        cl = s["closed_loop"]
        click.echo(f"closed loop ({closed.law}): {closed.message}; pitch offset {cl['pitch_offset_deg']:+.5f} deg, "
                   f"range {cl['pitch_range_deg']:.5f} deg, azimuth drift {cl['drift_deg_h']:+.4g} deg/h "
                   f"(predicted {cl['predicted_drift_deg_h']:+.4g}), |F| change {cl['thrust_change']:.2e}")
    click.echo(f"wrote {out}/" + ", ".join(files))


@click.command("attitude")
@click.argument("scenario", required=False, type=click.Path(path_type=Path))
@click.option("--case", help="An ATT Table 1 preset, att-sail-1 ... att-sail-5 (see `esail cases --kind attitude`).")
@click.option("--tethers", "N", type=int, help="Number of tethers N [-], even, in [4, 100000].")
@_S["L_km"].option("--length-km")
@_S["omega_rph"].option("--omega-rph")
@_S["V_kv"].option("--voltage-kv", default_text="20")
@_S["I_t_kg_m2"].option("--inertia-kg-m2")
@_S["lam"].option("--lam")
@_I["alpha_n_deg"].option("--alpha-n-deg", default_text="10")
@_I["delta_n_deg"].option("--delta-n-deg", default_text="90")
@_I["psi_deg"].option("--psi-deg", default_text="0")
@_R["duration_h"].option("--duration-h", default_text="four precession periods")
@click.option("--num", type=int, help="Output points [-], [2, 2000001]; default 2001.")
@_R["form"].option("--form", default_text="quaternion")
@_R["torque"].option("--torque", default_text="eq10")
@click.option("--control/--no-control", default=None,
              help="Also hold the pitch angle by voltage modulation, in closed loop [-].")
@_C["law"].option("--law", default_text="eq40")
@click.option("--control-duration-h", type=FLOAT, default=None, help=_C["duration_h"].help_text("20 spin periods"))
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
    from ..io import atomic_output_dir
    from .analysis import run, write_outputs

    spec, source = _spec(scenario, case, options, {"control": control, "law": law, "duration_h": control_duration_h,
                                                   "start": "zero-drift" if zero_drift_start else None})
    result = run(spec, source=source)
    with atomic_output_dir(out) as tmp:
        files = write_outputs(result, tmp)
    _print(result, out, [f.name for f in files])
