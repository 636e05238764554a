"""``esail fly``: fly a minimum-time transfer's optimal attitude with a spinning E-sail.

Parse, run (:func:`esail.fly.analysis.run`), write (:func:`~esail.fly.analysis.write_outputs`,
into a directory replaced whole on success), print. Registered into the ``esail`` command by
:mod:`esail.cli` (module attribute ``command``); module-level imports stay light (the options are
made from :mod:`.quantities`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from ..attitude.quantities import SAIL_QUANTITIES
from .quantities import FLIGHT_QUANTITIES, GUIDANCE_QUANTITIES, LAW_QUANTITIES, TRANSFER

_S, _L, _F, _T = SAIL_QUANTITIES, LAW_QUANTITIES, FLIGHT_QUANTITIES, TRANSFER
_TABLE = {**{k: "transfer" for k in TRANSFER},
          **{k: "sail" for k in ("case", "N", "L_km", "omega_rph", "V_kv", "tether_inertia")},
          **{k: "law" for k in LAW_QUANTITIES}, **{k: "flight" for k in FLIGHT_QUANTITIES},
          **{k: "guidance" for k in GUIDANCE_QUANTITIES}}


def _spec(scenario: Path | None, case: str | None, options: dict[str, Any]) -> tuple[Any, str]:
    """The validated scenario: the file, then the case (``[sail] case``), then the options; ATT's
    sail 3 is the base of partial sail options."""
    from ..cli_common import scenario_data
    from ..scenario import parse_scenario

    # the cases are the attitude analysis's sails: the case is the [sail] table's key
    data, source = scenario_data("fly", scenario, None, {**options, "case": case}, table=_TABLE.__getitem__)
    sail = data.get("sail")
    if sail is not None and "case" not in sail and not all(k in sail for k in ("N", "L_km", "omega_rph")):
        sail["case"] = "att-sail-3"
    return parse_scenario(data, source), source


def _print(run_: Any, out: Path, files: list[str]) -> None:
    from ..constants import DAY, DEG

    fl, tr = run_.flight, run_.transfer
    click.echo(f"transfer ({tr.tof / DAY:.4f} days): {tr.message}")
    click.echo(f"flight ({fl.status.name}): {fl.message}")
    click.echo(f"  largest pointing error on thrust {fl.max_pointing_error / DEG:.4g} deg; modulation needed "
               f"{fl.modulation_needed:.4g}, applied at most {fl.max_modulation:.4g}; spin {fl.spin} "
               f"(x{fl.spin_ratio:.3g} at arrival)")
    for e, t in zip(fl.switch_errors, fl.recovery_times):
        click.echo(f"  switch back to thrust: {e / DEG:.4g} deg off the command, recovered in {t / DAY:.3g} days")
    if run_.guided is not None:
        click.echo(f"guidance ({run_.spec.guidance.method}, {run_.guided.status.name}): {run_.guided.message}")
    click.echo(f"wrote {out}/" + ", ".join(files))


@click.command("fly")
@click.argument("scenario", required=False, type=click.Path(path_type=Path))
@click.option("--case", help="An ATT Table 1 sail, att-sail-1 ... att-sail-5 (see `esail cases --kind attitude`); "
                             "default att-sail-3.")
@_T["r0_au"].option("--r0-au", default_text="1")
@_T["r1_au"].option("--r1-au", default_text="1.524")
@_T["a_c_mm_s2"].option("--a-c-mm-s2", default_text="1")
@_T["max_work"].option("--max-work", default_text="3e7")
@_T["time_limit_s"].option("--time-limit-s", default_text="1800")
@click.option("--tethers", "N", type=int, help="Number of tethers N [-], even, in [4, 100000].")
@_S["L_km"].option("--length-km")
@_S["omega_rph"].option("--omega-rph")
@_S["V_kv"].option("--voltage-kv", default_text="20")
@click.option("--tether-inertia/--no-tether-inertia", "tether_inertia", default=None,
              help="Add the tethers' inertia to the hub's [-]; default on (ATT's hub alone spins too slowly "
                   "for the averaging, and the flight refuses it).")
@_L["m_max"].option("--m-max", default_text="0.05")
@_L["time_constant_days"].option("--time-constant-days", default_text="1")
@_F["coast"].option("--coast", default_text="hold")
@_F["spin"].option("--spin", default_text="held")
@_F["rtol"].option("--rtol", default_text="1e-9")
@_F["num"].option("--num", default_text="1001")
@GUIDANCE_QUANTITIES["method"].option("--guidance", default_text="none; resolve with a [guidance] table")
@click.option("--out", type=click.Path(path_type=Path), default=Path("esail-fly"), show_default=True,
              help="Output directory (replaced whole when the command succeeds).")
def command(scenario: Path | None, case: str | None, out: Path, **options: Any) -> None:
    """Fly a minimum-time transfer (refined model, MT) with a spinning E-sail steered by voltage
    modulation (ATT): the orbit under the thrust of the actual attitude, the spin axis under the
    spin-averaged dynamics and the tracking law, voltage off on the coasts.

    Writes flight.csv, pointing.png, modulation.png, voltages.png, spin.png, summary.json and, with
    --guidance replan or resolve, guidance.csv (one row per re-plan).
    """
    from ..io import atomic_output_dir
    from .analysis import run, write_outputs

    spec, source = _spec(scenario, case, options)
    result = run(spec, source=source)
    with atomic_output_dir(out) as tmp:
        files = write_outputs(result, tmp)
    _print(result, out, [f.name for f in files])
