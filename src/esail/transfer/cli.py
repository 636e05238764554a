"""``esail transfer``: one minimum-time transfer, a study of them, or a 3-D transfer (scenario file or options).

Parse (scenario file, case, options), run (:func:`esail.transfer.analysis.run`), write
(:func:`esail.transfer.analysis.write_outputs`), print. Module-level imports stay light (click and
the scenario's quantities): the solver is imported when the command runs.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from .quantities import QUANTITIES as Q
from .quantities import SPATIAL_QUANTITIES as S

__all__ = ["command"]


def _from_case(p: dict[str, Any]) -> dict[str, Any]:
    from ..constants import AU, DEG, MM_S2

    t = {"r0_au": p["r0"] / AU, "r1_au": p["r1"] / AU, "a_c_mm_s2": p["a_c"] / MM_S2, "model": p["model"]}
    if "alpha_max" in p:
        t["alpha_max_deg"] = p["alpha_max"] / DEG
    return t


def _spec(scenario: Path | None, case: str | None, options: dict[str, Any]) -> Any:
    from ..cli_common import scenario_data
    from ..scenario import parse_scenario

    data, source = scenario_data("transfer", scenario, case, options, table="transfer", from_case=_from_case)
    tr = data.setdefault("transfer", {})
    if options.get("model") not in (None, "classical") and options.get("alpha_max_deg") is None:
        tr.pop("alpha_max_deg", None)      # a preset's alpha_max does not carry to another model
    return parse_scenario(data, source)


@click.command("transfer")
@click.argument("scenario", required=False, type=click.Path(path_type=Path))
@click.option("--case", help="A named transfer preset (see `esail cases --kind transfer`).")
@Q["r0_au"].option(default_text="1")
@Q["r1_au"].option()
@Q["a_c_mm_s2"].option()
@S["model"].option(default_text="refined")
@Q["alpha_max_deg"].option(default_text="30")
@Q["theta1_deg"].option()
@click.option("--moving-target/--fixed-target", "moving_target", default=None,
              help="With --theta1-deg: the target moves on the final orbit (rendezvous); theta1 is its angle at t0.")
@Q["effort"].option(default_text="normal")
@Q["max_work"].option(default_text="3e7 (3-D: the 3-D solver's default, 2e7 or more); the same search on any machine")
@Q["time_limit_s"].option(default_text="1800 (3-D: 1.8e-4 s a unit of budget); cut short by it: exit 1, status 4")
@click.option("--direct/--no-direct", "direct", default=False, show_default=True,
              help="Also solve by direct collocation (CasADi/IPOPT) and compare the flight times.")
@click.option("--out", type=click.Path(path_type=Path), default=Path("esail-transfer"), show_default=True,
              help="Output directory (replaced whole when the command succeeds).")
def command(scenario: Path | None, case: str | None, direct: bool, out: Path, **options: Any) -> None:
    """Minimum-time circle-to-circle transfer (Quarta & Mengali 2016) by the indirect method.

    Writes summary.json, history.csv (state, costates, cone and pitch angles, gamma, h = r v,
    H, switching function), trajectory.png and diagnostics.png; with [study] in the scenario,
    study.csv and study.png. With [departure] and [arrival] in the scenario the transfer is
    3-D (orbit elements or a planet's mean orbit; an escape goal): the same four files, the
    trajectory in 3-D and its projections. With [departure] body and date (or a [window] of
    dates) and [arrival] body (or a small body's elements): a transfer between real bodies,
    also trajectory.oem (CCSDS OEM) and attitude.csv; a window writes window.csv, window.png
    and the best date's files. A transfer that does not converge is reported with
    its status, best residual and what was tried, and the exit status is 1.
    """
    from ..errors import EsailError
    from ..io import atomic_output_dir
    from .analysis import run, write_outputs

    spec = _spec(scenario, case, options)
    result = run(spec, direct=direct)
    if spec.bodies:
        from .cli_bodies import finish_bodies

        finish_bodies(result, out)
        return
    if result.study is None and not result.success:
        res, t = result.result, spec.transfer
        # a 3-D search continues from verified seeds: the attempts that failed say why
        shown = ([a for a in res.attempts if not a.verified] or res.attempts) if spec.spatial else res.attempts
        tried = "; ".join(f"{a.start}: {a.note or ('converged' if a.converged else 'no')}"
                          for a in shown[:6]) or "no start applies (a guess is needed)"
        what = (f"{res.departure} -> {res.arrival}" if spec.spatial
                else f"r0 = {t.r0_au:g} au -> r1 = {t.r1_au:g} au")
        raise EsailError(f"transfer {what}, a_c = {t.a_c_mm_s2:g} mm/s^2 ({res.law}): status {int(res.status)}, "
                         f"{res.message}. Tried: {tried}")
    with atomic_output_dir(out) as tmp:  # a study that missed points still writes its table
        write_outputs(result, tmp)
    if result.study is not None:
        _print_study(result, out)
    elif spec.spatial:
        _print_spatial(result, out)
    else:
        _print_transfer(result, out)


def _print_transfer(result: Any, out: Path) -> None:
    from .analysis import summary

    res, t, d = result.result, result.spec.transfer, result.direct
    click.echo(f"{res.law}: r0 = {t.r0_au:g} au -> r1 = {t.r1_au:g} au, a_c = {t.a_c_mm_s2:g} mm/s^2")
    click.echo(f"minimum flight time {res.tof_days:.2f} days ({res.revolutions:.3f} revolutions, "
               f"{res.n_switches} switches, {len(res.coast_arcs)} coast arcs"
               + (f", {len(res.singular_arcs)} singular arcs" if res.singular_arcs else "") + ")")
    click.echo(f"found by: {res.method}")
    if res.solver == "direct":
        click.echo(f"solved by direct collocation: {len(res.singular_arcs)} singular arc(s) (throttle between "
                   f"0 and 1); meshes differ by {res.mesh_difference:.1e}, H drift {res.h_drift:.1e} "
                   "(multipliers)")
    else:
        click.echo(f"checks: residual {res.residual:.1e}, H drift {res.h_drift:.1e}, switching structure "
                   f"{'consistent' if res.structure_ok else 'INCONSISTENT'}")
    if d is not None:
        click.echo(f"direct collocation: {d.tof_days:.2f} days "
                   f"({summary(result)['direct']['relative_difference']:+.2e})")
    click.echo(f"wrote {out}/summary.json, history.csv, trajectory.png, diagnostics.png")


def _print_spatial(result: Any, out: Path) -> None:
    from ..constants import AU

    res, t = result.result, result.spec.transfer
    click.echo(f"{res.law}, a_c = {t.a_c_mm_s2:g} mm/s^2 (3-D)")
    click.echo(f"from {res.departure}")
    click.echo(f"to {res.arrival}")
    click.echo(f"minimum flight time {res.tof_days:.2f} days ({len(res.switch_times)} switches, "
               f"{len(res.coast_arcs)} coast arcs; closest to the Sun {res.min_radius / AU:.3f} au)")
    click.echo(f"found by: {res.method}")
    click.echo(f"checks: residual {res.residual:.1e}, H drift {res.h_drift:.1e}, switching structure "
               f"{'consistent' if res.structure_ok else 'INCONSISTENT'}")
    click.echo(f"wrote {out}/summary.json, history.csv, trajectory.png, diagnostics.png")


def _print_study(result: Any, out: Path) -> None:
    from ..errors import EsailError

    st, s = result.study, result.spec.study
    click.echo(f"study over {s.param}: {st.message} in {st.seconds:.1f} s")
    click.echo(f"wrote {out}/study.csv, study.png, summary.json")
    if not st.success:
        raise EsailError(f"study: {st.message} (see {out}/study.csv)")
