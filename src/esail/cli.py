"""The ``esail`` command: parse, call the library, write files. Nothing is computed here.

Every user mistake ends in one line on stderr and a non-zero exit status; output directories
are written whole or not at all (:func:`esail.io.atomic_output_dir`).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Any, Sequence

import click

from . import __version__
from .constants import DEG, MM_S2
from .errors import EsailError, InputError
from .io import OutputError, atomic_write, check_output_dir

EXIT_USAGE = 2
EXIT_FAILED = 1


from .cli_types import FLOAT, FiniteFloat  # noqa: E402,F401  (shared with the analyses' commands)


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, "--version", prog_name="esail")
def cli() -> None:
    """esail: mission analysis of Electric Solar Wind Sail spacecraft.

    Thrust models, the reproduction report of the four papers esail implements, and (as
    they land) transfers, displaced orbits, equilibrium points, attitude and sweeps.
    """


# --- esail thrust ------------------------------------------------------------------------
def _thrust_scenario_data(scenario: Path | None, case: str | None, options: dict[str, Any]) -> tuple[dict[str, Any], str]:
    import tomllib

    from .cases import get_case
    from .scenario import load_scenario

    data: dict[str, Any] = {"analysis": "thrust", "model": {}, "table": {}}
    source = "command line"
    if scenario is not None:
        loaded = load_scenario(scenario)  # validates the file on its own first
        if loaded.analysis != "thrust":  # e.g. a dnko file: refused, as the other commands refuse theirs
            raise InputError(f"{scenario}: analysis = {loaded.analysis!r}: esail thrust needs analysis = \"thrust\"")
        data = loaded.model_dump(exclude_none=True)
        source = str(scenario)
    if case is not None:
        params = dict(get_case(case, kind="thrust").params)
        model = {"name": params.pop("model"), "a_c_mm_s2": params.pop("a_c") / MM_S2}
        if "alpha_max" in params:
            model["alpha_max_deg"] = params.pop("alpha_max") / DEG
        model.update(params)
        data["model"] = model
    for key, value in options.items():
        if value is None:
            continue
        table = "table" if key in ("num", "signed") else "model"
        data.setdefault(table, {})[key] = value
        if scenario is not None or case is not None:
            source = "command line"
    if "name" not in data.get("model", {}):
        data.setdefault("model", {})["name"] = "refined"
    del tomllib
    return data, source


@cli.command()
@click.argument("scenario", required=False, type=click.Path(path_type=Path))
@click.option("--model", "name", help="Thrust model name (see --list-models); default refined.")
@click.option("--case", help="A named thrust preset (see `esail cases --kind thrust`).")
@click.option("--a-c-mm-s2", "a_c_mm_s2", type=FLOAT, help="Characteristic acceleration [mm/s^2], (0, 1000].")
@click.option("--alpha-max-deg", type=FLOAT, help="Classical model: maximum cone angle [deg], (0, 45].")
@click.option("--exponent", type=FLOAT, help="Radial/classical: exponent of 1/r [-], (0, 3].")
@click.option("--gamma-90", "gamma_90", type=FLOAT, help="Circle form: gamma at 90 deg pitch [-], (0, 1).")
@click.option("--shape-p", "P", type=FLOAT, help="Shape model: thrust shape coefficient P [-], [2/3, 1].")
@click.option("--num", type=int, help="Number of pitch angles [-], [2, 100001]; default 181.")
@click.option("--signed/--unsigned", default=None, help="Pitch angles on [-90, 90] deg instead of [0, 90] deg.")
@click.option("--out", type=click.Path(path_type=Path), default=Path("esail-thrust"), show_default=True,
              help="Output directory (replaced whole when the command succeeds).")
@click.option("--list-models", is_flag=True, help="List the thrust models and exit.")
def thrust(scenario: Path | None, name: str | None, case: str | None, out: Path, list_models: bool,
           **options: Any) -> None:
    """Tabulate and plot a thrust model: cone angle and gamma against pitch angle [deg],
    and the (a_theta, a_r) locus; writes thrust.csv, cone_gamma.png and locus.png."""
    from .thrust import REGISTRY

    if list_models:
        for key, cls in REGISTRY.items():
            click.echo(f"{key:10s} {cls.label}  [{cls.source}]")
        return
    from .io import atomic_output_dir, write_csv
    from .plotting import new_axes, plot_cone_angle, plot_gamma, plot_locus
    from .scenario import ThrustScenario, parse_scenario
    from .thrust import tabulate

    if name is not None:
        options["name"] = name
    check_output_dir(out)
    data, source = _thrust_scenario_data(scenario, case, options)
    spec = parse_scenario(data, source)
    assert isinstance(spec, ThrustScenario)
    model = spec.model.build()
    table = tabulate(model, num=spec.table.num, signed=spec.table.signed)
    with atomic_output_dir(out) as tmp:
        comments = [f"esail {__version__} thrust table", f"model {model.name}: {model.label} [{model.source}]",
                    "parameters (SI): " + ", ".join(f"{k}={v:.10g}" for k, v in model.params().items()),
                    "a_r_norm, a_theta_norm: thrust components over a_c (r_E/r)^exponent"]
        write_csv(tmp / "thrust.csv", table.columns(), comments)
        fig, (a, b) = new_axes(2)
        plot_cone_angle([table], ax=a)
        plot_gamma([table], ax=b)
        fig.savefig(tmp / "cone_gamma.png", dpi=110)
        fig, (a,) = new_axes(1, size=(5.5, 5.0))
        plot_locus([table], ax=a)
        fig.savefig(tmp / "locus.png", dpi=110)
    click.echo(f"{model!r}")
    click.echo(f"largest cone angle {table.cone_angle_max / DEG:.3f} deg at pitch {table.pitch_at_cone_max / DEG:.3f} deg")
    click.echo(f"wrote {out}/thrust.csv, cone_gamma.png, locus.png")


# --- esail reproduce ---------------------------------------------------------------------
@cli.command()
@click.option("--paper", type=click.Choice(["ATT", "MT", "DNKO", "AEP", "all"], case_sensitive=False),
              default="all", show_default=True, help="Which paper to reproduce.")
@click.option("--out", type=click.Path(path_type=Path), default=Path("esail-report"), show_default=True,
              help="Output directory for index.html, numbers.csv and figures/ (replaced whole on success).")
@click.option("--quiet", is_flag=True, help="No progress display and no summary table.")
def reproduce(paper: str, out: Path, quiet: bool) -> None:
    """Recompute the figures and published numbers of the papers and write the report."""
    import matplotlib

    matplotlib.use("Agg")
    from rich.console import Console
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    from .io import atomic_output_dir
    from .papers import PAPER_KEYS, run_report, write_report

    check_output_dir(out)  # before minutes of work, not after
    keys = list(PAPER_KEYS) if paper.lower() == "all" else [paper.upper()]
    console = Console(stderr=True, quiet=quiet)
    with Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(),
                  console=console, transient=True, disable=quiet) as progress:
        task = progress.add_task("starting", total=None)
        report = run_report(keys, on_part=lambda k, t: progress.update(task, description=f"{k}: {t}"))
        progress.update(task, description="writing the report")
        with atomic_output_dir(out) as tmp:
            write_report(report, tmp)
    if not quiet:
        _print_summary(report)
    click.echo(f"wrote {out}/index.html and {out}/numbers.csv")
    if report.failed_parts:
        raise EsailError(f"{len(report.failed_parts)} report part(s) failed: {report.failed_parts[0]}")


def _print_summary(report: Any) -> None:
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    table = Table(title="Published numbers recomputed", show_lines=False)
    for col in ("paper", "ref", "quantity", "published", "esail", "verdict"):
        table.add_column(col)
    colors = {"match": "green", "explained": "yellow", "MISMATCH": "bold red"}
    for n in report.numbers:
        table.add_row(n.paper, escape(n.ref), escape(n.quantity), escape(f"{n.published} {n.unit}".strip()),
                      f"{n.computed:.6g}",
                      f"[{colors[n.verdict]}]{n.verdict}[/]")
    console = Console()
    console.print(table)
    c = report.counts()
    console.print(f"{c['match']} match, {c['explained']} explained, {c['MISMATCH']} unexplained")


# --- esail dnko --------------------------------------------------------------------------
@cli.command()
@click.argument("scenario", required=False, type=click.Path(path_type=Path))
@click.option("--r-au", type=FLOAT, help="Sun distance of the orbit [au], (0, 1000].")
@click.option("--psi-deg", type=FLOAT, help="Elevation of the Sun line above the orbit plane [deg], [0, 90].")
@click.option("--period-days", type=FLOAT, help="Orbital period [days], > 0.")
@click.option("--omega-deg-day", type=FLOAT, help="Angular rate [deg/day], >= 0 (0: heliostationary).")
@click.option("--type2", is_flag=True, default=None, help="Type II orbit: the Keplerian period at r (DNKO Eq. 13).")
@click.option("--branch", type=int, help="Keep one pitch branch [-]: 1 (smaller pitch) or 2.")
@click.option("--model", "model_name", help="Thrust model name; default refined.")
@click.option("--map", "do_map", is_flag=True, help="Also compute the stability/feasibility map (default grid).")
@click.option("--out", type=click.Path(path_type=Path), default=None,
              help="Output directory for design.json, map.npz and the map figures (replaced whole on success).")
def dnko(scenario: Path | None, r_au: float | None, psi_deg: float | None, period_days: float | None,
         omega_deg_day: float | None, type2: bool | None, branch: int | None, model_name: str | None,
         do_map: bool, out: Path | None) -> None:
    """Design a displaced non-Keplerian orbit and/or map its stability (Niccolai et al. 2018)."""
    import json

    from .constants import AU, DAY
    from .displaced import design_orbit, stability_map, type2_orbit
    from .scenario import DnkoScenario, parse_scenario

    if out is not None:
        check_output_dir(out)
    data: dict[str, Any] = {"analysis": "dnko"}
    source = "command line"
    if scenario is not None:
        from .scenario import load_scenario

        data = load_scenario(scenario).model_dump(exclude_none=True, exclude_defaults=False)
        if data.get("analysis") != "dnko":
            raise InputError(f"{scenario}: analysis = {data.get('analysis')!r}: esail dnko needs analysis = \"dnko\"")
        source = str(scenario)
    orbit_opts = {"r_au": r_au, "psi_deg": psi_deg, "period_days": period_days, "omega_deg_day": omega_deg_day,
                  "type2": type2, "branch": branch}
    if any(v is not None for v in orbit_opts.values()):
        data.setdefault("orbit", {}).update({k: v for k, v in orbit_opts.items() if v is not None})
        source = "command line"
    if model_name is not None:
        data["model"] = {"name": model_name}
    if do_map:
        data.setdefault("map", {})
    spec = parse_scenario(data, source)
    assert isinstance(spec, DnkoScenario)
    model = spec.model.build()
    result: dict[str, Any] = {}
    if spec.orbit is not None:
        o = spec.orbit
        r = o.r_au * AU
        psi = o.psi_deg * DEG
        if o.type2:
            orbit = type2_orbit(r, psi, model)
        elif o.period_days is not None:
            orbit = design_orbit(r, psi, period=o.period_days * DAY, model=model, branch=o.branch)
        else:
            orbit = design_orbit(r, psi, omega=o.omega_deg_day * DEG / DAY, model=model, branch=o.branch)
        if not orbit.success:
            raise EsailError(f"orbit r = {o.r_au:g} au, psi = {o.psi_deg:g} deg: {orbit.message}")
        click.echo(f"orbit: r = {o.r_au:g} au, psi = {o.psi_deg:g} deg, period = {orbit.period / DAY:.6g} days, "
                   f"(omega/omega_tilde)^2 = {orbit.w:.6g}, cone angle = {orbit.alpha / DEG:.4f} deg [{model.name}]")
        for b in orbit.branches:
            click.echo(f"  branch {b.branch}: pitch {b.alpha_n / DEG:.4f} deg, gamma {b.gamma:.4f}, "
                       f"a_c = {b.a_c / MM_S2:.6g} mm/s^2")
        result["orbit"] = {"r_au": o.r_au, "psi_deg": o.psi_deg, "period_days": orbit.period / DAY, "w": orbit.w,
                           "alpha_deg": orbit.alpha / DEG, "model": model.name,
                           "branches": [{"branch": b.branch, "alpha_n_deg": b.alpha_n / DEG, "gamma": b.gamma,
                                         "a_c_mm_s2": b.a_c / MM_S2} for b in orbit.branches]}
    m = None
    if spec.map is not None:
        import numpy as np

        from .displaced import critical_elevation

        psi = np.asarray(spec.map.psi_deg.values()) * DEG
        w = np.asarray(spec.map.w.values())
        m = stability_map(psi, w, model)
        for variant in ("paper", "corrected"):
            tip, w_tip = critical_elevation(model, variant, w_max=max(float(w.max()), 1.0))
            click.echo(f"map ({variant} coefficients): {m.admissible(variant).mean():.1%} of the grid admissible; "
                       f"none above psi = {tip / DEG:.2f} deg (at w = {w_tip:.4f})")
            result.setdefault("map", {})[variant] = {"critical_elevation_deg": tip / DEG, "w_at_tip": w_tip}
    if out is not None:
        import numpy as np

        from .io import atomic_output_dir

        with atomic_output_dir(out) as tmp:
            (tmp / "result.json").write_text(json.dumps(result, indent=2))
            if m is not None:
                import matplotlib

                matplotlib.use("Agg")
                from .plotting import new_axes
                from .plotting.displaced import plot_admissible, plot_stability_map

                np.savez_compressed(tmp / "map.npz", psi=m.psi, w=m.w, alpha=m.alpha, status=m.status,
                                    **{f"{k}_{v}": getattr(m, k)[v] for k in ("b", "c", "stable", "growth")
                                       for v in ("paper", "corrected")})
                fig, (a, b) = new_axes(2)
                plot_stability_map(m, "paper", ax=a)
                plot_stability_map(m, "corrected", ax=b)
                fig.savefig(tmp / "map.png", dpi=110)
                fig, (a,) = new_axes(1)
                plot_admissible(m, ax=a)
                fig.savefig(tmp / "admissible.png", dpi=110)
        click.echo(f"wrote {out}/result.json" + (", map.npz, map.png, admissible.png" if m is not None else ""))


# --- esail sweep: the sweep layer's command (esail.sweep.cli) -----------------------------
from .sweep.cli import command as _sweep_command  # noqa: E402

cli.add_command(_sweep_command, "sweep")


# --- esail cases / info ------------------------------------------------------------------
def _case_kinds() -> list[str]:
    from .registry import analyses

    return [name for a in analyses().values() for name in (a.name, *a.aliases)]


@cli.command()
@click.option("--kind", type=click.Choice(_case_kinds()), help="Only this analysis (its name or an older alias).")
def cases(kind: str | None) -> None:
    """List the named presets taken from the papers (for --case)."""
    from .cases import CASES
    from .registry import canonical_name

    want = None if kind is None else canonical_name(kind)
    for c in CASES.values():
        if want is None or canonical_name(c.kind) == want:
            click.echo(f"{c.name:22s} {c.kind:9s} {c.title}  [{c.source}]")


@cli.command()
def info() -> None:
    """Print the versions of esail and its dependencies, and where its data files come from."""
    from importlib import metadata

    from importlib import resources

    click.echo(f"esail {__version__}  (python {sys.version.split()[0]})")
    for dist in ("numpy", "scipy", "numba", "heyoka", "matplotlib", "pydantic", "click", "rich", "dask",
                 "distributed", "pandas", "pyarrow", "casadi"):
        try:
            click.echo(f"  {dist:11s} {metadata.version(dist)}")
        except metadata.PackageNotFoundError:
            click.echo(f"  {dist:11s} not installed")
    click.echo("data files shipped with esail:")
    for item in sorted(resources.files("esail").joinpath("data").iterdir(), key=lambda p: p.name):
        if item.name.startswith("."):
            continue
        header = [line[2:].strip() for line in item.read_text(encoding="utf-8").splitlines()[:8] if line.startswith("#")]
        source = next((h for h in header if h.lower().startswith("source")), "source: see the file header")
        click.echo(f"  {item.name}: {source}")
    from .core.propagate import cache_dir

    click.echo(f"compiled-integrator cache: {cache_dir()}")


# --- the analyses' own commands ----------------------------------------------------------
def _add_analysis_commands() -> None:
    """Add ``esail <name>`` for every registered analysis (its module ``cli``, command ``command``).

    An analysis's older names (its registry aliases, e.g. ``aep``) stay as hidden commands.
    """
    import copy

    from .registry import analyses, analysis_module

    for a in analyses().values():
        mod = analysis_module(a.name, "cli")
        if mod is None:
            continue
        cli.add_command(mod.command, a.name)
        for alias in a.aliases:
            old = copy.copy(mod.command)
            old.hidden = True
            cli.add_command(old, alias)


_add_analysis_commands()


# --- entry point -------------------------------------------------------------------------
def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; return the exit status (user errors: one line on stderr)."""
    try:
        cli.main(args=list(argv) if argv is not None else None, prog_name="esail", standalone_mode=False)
    except click.exceptions.Exit as exc:
        return int(exc.exit_code)
    except click.exceptions.Abort:  # click's form of a KeyboardInterrupt (Ctrl-C)
        click.echo("esail: interrupted", err=True)
        return 130
    except click.ClickException as exc:
        click.echo(f"esail: error: {exc.format_message()}", err=True)
        return EXIT_USAGE
    except InputError as exc:
        click.echo(f"esail: error: {exc}", err=True)
        return EXIT_USAGE
    except EsailError as exc:
        click.echo(f"esail: error: {exc}", err=True)
        return EXIT_FAILED
    except KeyboardInterrupt:
        click.echo("esail: interrupted", err=True)
        return 130
    except OSError as exc:  # an output or input the system refused, outside the paths above
        where = f" ({exc.filename})" if exc.filename else ""
        click.echo(f"esail: error: {exc.strerror or exc}{where}", err=True)
        return EXIT_FAILED
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
