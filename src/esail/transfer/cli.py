"""``esail transfer``: one minimum-time transfer or a study of them (scenario file or options).

Module-level imports stay light (click, pathlib, esail.cli_types): the solver is imported when
the command runs.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from ..cli_types import FLOAT

__all__ = ["command"]


def _data(scenario: Path | None, case: str | None, options: dict[str, Any]) -> tuple[dict[str, Any], str]:
    from ..cases import get_case
    from ..constants import AU, DEG, MM_S2
    from ..errors import InputError
    from ..scenario import load_scenario

    data: dict[str, Any] = {"analysis": "transfer", "transfer": {}}
    source = "command line"
    if scenario is not None:
        loaded = load_scenario(scenario)
        data = loaded.model_dump(exclude_none=True)
        if data.get("analysis") != "transfer":
            raise InputError(f"{scenario}: analysis = {data.get('analysis')!r}: esail transfer needs "
                             "analysis = \"transfer\"")
        source = str(scenario)
    if case is not None:
        p = dict(get_case(case, kind="transfer").params)
        t = {"r0_au": p["r0"] / AU, "r1_au": p["r1"] / AU, "a_c_mm_s2": p["a_c"] / MM_S2,
             "model": p["model"]}
        if "alpha_max" in p:
            t["alpha_max_deg"] = p["alpha_max"] / DEG
        data["transfer"] = t
        source = f"case {case}"
    for key, value in options.items():
        if value is None:
            continue
        data.setdefault("transfer", {})[key] = value
        source = "command line"
    tr = data.setdefault("transfer", {})
    if options.get("model") not in (None, "classical") and options.get("alpha_max_deg") is None:
        tr.pop("alpha_max_deg", None)      # a preset's alpha_max does not carry to another model
    return data, source


@click.command("transfer")
@click.argument("scenario", required=False, type=click.Path(path_type=Path))
@click.option("--case", help="A named transfer preset (see `esail cases --kind transfer`).")
@click.option("--r0-au", "r0_au", type=FLOAT, help="Initial circular orbit radius [au], [0.05, 100]; default 1.")
@click.option("--r1-au", "r1_au", type=FLOAT, help="Final circular orbit radius [au], [0.05, 100], != r0.")
@click.option("--a-c-mm-s2", "a_c_mm_s2", type=FLOAT, help="Characteristic acceleration [mm/s^2], (0, 1000].")
@click.option("--model", type=click.Choice(["refined", "circle", "classical"]),
              help="Thrust model: refined (= circle, the analytical optimal law) or classical; default refined.")
@click.option("--alpha-max-deg", "alpha_max_deg", type=FLOAT,
              help="Classical model: largest cone angle [deg], (0, 90); default 30.")
@click.option("--theta1-deg", "theta1_deg", type=FLOAT,
              help="Fixed final polar angle [deg] (modulo 360); omit for a free final angle.")
@click.option("--moving-target/--fixed-target", "moving_target", default=None,
              help="With --theta1-deg: the target moves on the final orbit (rendezvous); theta1 is its angle at t0.")
@click.option("--effort", type=click.Choice(["quick", "normal", "thorough"]),
              help="Search effort: stop at the first verified extremal, the default, or try every start.")
@click.option("--max-work", "max_work", type=FLOAT,
              help="Budget of the search in work units (integration steps), (0, 1e12]; the same search "
                   "on any machine; default 3e7.")
@click.option("--time-limit-s", "time_limit_s", type=FLOAT,
              help="Outer wall-clock guard of the search [s], (0, 3600]; a search cut short by it exits 1 "
                   "with status 4; default 1800.")
@click.option("--direct/--no-direct", "direct", default=False, show_default=True,
              help="Also solve by direct collocation (CasADi/IPOPT) and compare the flight times.")
@click.option("--out", type=click.Path(path_type=Path), default=Path("esail-transfer"), show_default=True,
              help="Output directory (replaced whole when the command succeeds).")
def command(scenario: Path | None, case: str | None, direct: bool, out: Path, **options: Any) -> None:
    """Minimum-time circle-to-circle transfer (Quarta & Mengali 2016) by the indirect method.

    Writes summary.json, history.csv (state, costates, cone and pitch angles, gamma, h = r v,
    H, switching function), trajectory.png and diagnostics.png; with [study] in the scenario,
    study.csv and study.png. A transfer that does not converge is reported with its status,
    best residual and what was tried, and the exit status is 1.
    """
    import json
    import math

    import matplotlib

    matplotlib.use("Agg")
    from ..constants import AU, DEG, GM_SUN, MM_S2
    from ..errors import EsailError
    from ..io import atomic_output_dir, write_csv
    from ..scenario import parse_scenario
    from .scenario import TransferScenario
    from .solve import min_time_transfer

    data, source = _data(scenario, case, options)
    spec = parse_scenario(data, source)
    import heyoka

    # trial shots that dive into the Sun make heyoka log warnings on stderr; the search handles
    # them (a failed trial is a rejected step), so the command keeps stderr for its own message
    heyoka.set_logger_level_error()
    assert isinstance(spec, TransferScenario)
    t = spec.transfer
    am = None if t.alpha_max_deg is None else t.alpha_max_deg * DEG
    if spec.study is not None:
        _study(spec, out)
        return
    res = min_time_transfer(t.r0_au * AU, t.r1_au * AU, t.a_c_mm_s2 * MM_S2, t.model, alpha_max=am,
                            theta1=None if t.theta1_deg is None else t.theta1_deg * DEG,
                            moving_target=t.moving_target, effort=t.effort, max_work=t.max_work,
                            time_limit=t.search_seconds)
    if not res.success:
        tried = "; ".join(f"{a.start}: {a.note or ('converged' if a.converged else 'no')}"
                          for a in res.attempts[:6])
        raise EsailError(f"transfer r0 = {t.r0_au:g} au -> r1 = {t.r1_au:g} au, a_c = {t.a_c_mm_s2:g} mm/s^2 "
                         f"({res.law}): status {res.status}, {res.message}. Tried: {tried}")
    summary = res.summary()
    d = None
    if direct:
        from .direct import available, direct_transfer

        if not available():
            raise EsailError("--direct needs CasADi: pip install casadi")
        n1 = math.sqrt(GM_SUN / res.r1 ** 3) if res.moving_target else 0.0
        # a fixed final angle: the same goal, the total angle the solution meets
        fixed = {} if res.theta1 is None else {"theta1": res.theta_final - n1 * res.tof, "target_rate": n1,
                                               "interpolate_controls": True}
        d = direct_transfer(res.r0, res.r1, res.a_c, t.model, alpha_max=am, initial=res,
                            max_wall_time=t.search_seconds, segments=200, **fixed)
        summary["direct"] = {"success": d.success, "tof_days": d.tof_days, "message": d.message,
                             "relative_difference": (d.tof - res.tof) / res.tof if d.success else math.nan}
    from ..plotting import new_axes
    from ..plotting.transfer import plot_diagnostics, plot_throttle, plot_trajectory

    with atomic_output_dir(out) as tmp:
        (tmp / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
        write_csv(tmp / "history.csv", res.history.columns(),
                  [f"esail transfer: {res.message}", f"law: {res.law}", f"method: {res.method}"])
        fig, (a,) = new_axes(1, size=(5.5, 5.5))
        plot_trajectory([res], ax=a)
        fig.savefig(tmp / "trajectory.png", dpi=110)
        fig, axes = new_axes(3)
        plot_diagnostics(res, axes=axes[:2])
        plot_throttle(res, ax=axes[2])
        fig.savefig(tmp / "diagnostics.png", dpi=110)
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
        click.echo(f"direct collocation: {d.tof_days:.2f} days ({summary['direct']['relative_difference']:+.2e})")
    click.echo(f"wrote {out}/summary.json, history.csv, trajectory.png, diagnostics.png")


def _study(spec: Any, out: Path) -> None:
    import json

    from ..constants import AU, DEG, MM_S2
    from ..errors import EsailError
    from ..io import atomic_output_dir
    from ..plotting import new_axes
    from ..plotting.transfer import plot_study
    from .study import transfer_study

    t, s = spec.transfer, spec.study
    param = "r1" if s.param == "r1_au" else "a_c"
    factor = AU if param == "r1" else MM_S2
    am = None if t.alpha_max_deg is None else t.alpha_max_deg * DEG
    st = transfer_study(param, [v * factor for v in s.value_list()], models=s.models, r0=t.r0_au * AU,
                        r1=t.r1_au * AU, a_c=t.a_c_mm_s2 * MM_S2, alpha_max=am, workers=1, effort=t.effort)
    with atomic_output_dir(out) as tmp:
        cols = ["model", "r1", "a_c", "tof_days", "revolutions", "n_switches", "n_coast_arcs",
                "residual", "method", "success", "status", "message"]
        tb = st.table[cols].copy()
        tb.insert(1, "r1_au", tb.pop("r1") / AU)
        tb.insert(2, "a_c_mm_s2", tb.pop("a_c") / MM_S2)
        tb.to_csv(tmp / "study.csv", index=False)
        (tmp / "summary.json").write_text(json.dumps({"param": s.param, "seconds": st.seconds,
                                                      "message": st.message}, indent=2))
        fig, (a,) = new_axes(1)
        plot_study(st, ax=a)
        fig.savefig(tmp / "study.png", dpi=110)
    click.echo(f"study over {s.param}: {st.message} in {st.seconds:.1f} s")
    click.echo(f"wrote {out}/study.csv, study.png, summary.json")
    if not st.success:
        raise EsailError(f"study: {st.message} (see {out}/study.csv)")
