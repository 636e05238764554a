"""``esail displaced`` (older name ``esail dnko``): design a displaced orbit and/or map its stability.

Parse, run, write, print. Registered into the ``esail`` command by :mod:`esail.cli` (module
attribute ``command``); module-level imports stay light.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from .quantities import BRANCH, OMEGA_DEG_DAY, PERIOD_DAYS, PSI_DEG, R_AU


def _spec(scenario: Path | None, orbit_opts: dict[str, Any], model_name: str | None, do_map: bool) -> Any:
    """The validated scenario: the file, then the ``[orbit]`` options, ``--model`` (a whole
    ``[model]`` table) and ``--map`` (the default ``[map]`` where the file has none)."""
    from ..cli_common import scenario_data
    from ..scenario import parse_scenario

    command = click.get_current_context().info_name
    data, source = scenario_data("displaced", scenario, None, orbit_opts, table="orbit", command=command)
    if model_name is not None:
        data["model"] = {"name": model_name}
    if do_map:
        data.setdefault("map", {})
    return parse_scenario(data, source)


def _print(result: Any) -> None:
    from ..constants import DAY, DEG, MM_S2

    if result.orbit is not None:
        o, orbit = result.spec.orbit, result.orbit
        click.echo(f"orbit: r = {o.r_au:g} au, psi = {o.psi_deg:g} deg, period = {orbit.period / DAY:.6g} days, "
                   f"(omega/omega_tilde)^2 = {orbit.w:.6g}, cone angle = {orbit.alpha / DEG:.4f} deg "
                   f"[{result.model.name}]")
        for b in orbit.branches:
            click.echo(f"  branch {b.branch}: pitch {b.alpha_n / DEG:.4f} deg, gamma {b.gamma:.4f}, "
                       f"a_c = {b.a_c / MM_S2:.6g} mm/s^2")
    if result.map is not None:
        for variant, (tip, w_tip) in result.tips.items():
            click.echo(f"map ({variant} coefficients): {result.map.admissible(variant).mean():.1%} of the grid "
                       f"admissible; none above psi = {tip / DEG:.2f} deg (at w = {w_tip:.4f})")


@click.command("displaced")
@click.argument("scenario", required=False, type=click.Path(path_type=Path))
@R_AU.option()
@PSI_DEG.option()
@PERIOD_DAYS.option()
@OMEGA_DEG_DAY.option()
@click.option("--type2", is_flag=True, default=None, help="Type II orbit: the Keplerian period at r (DNKO Eq. 13).")
@BRANCH.option()
@click.option("--model", "model_name", help="Thrust model name; default refined.")
@click.option("--map", "do_map", is_flag=True, help="Also compute the stability/feasibility map (default grid).")
@click.option("--out", type=click.Path(path_type=Path), default=None,
              help="Output directory for result.json, map.npz and the map figures (replaced whole on success).")
def command(scenario: Path | None, model_name: str | None, do_map: bool, out: Path | None,
            **orbit_opts: Any) -> None:
    """Design a displaced non-Keplerian orbit and/or map its stability (Niccolai et al. 2018)."""
    from ..io import atomic_output_dir, check_output_dir
    from .analysis import run, write_outputs

    if out is not None:
        check_output_dir(out)
    result = run(_spec(scenario, orbit_opts, model_name, do_map))
    _print(result)
    if out is not None:
        with atomic_output_dir(out) as tmp:
            files = write_outputs(result, tmp)
        click.echo(f"wrote {out}/" + ", ".join(f.name for f in files))
