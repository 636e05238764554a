"""The ``esail sweep`` command: parse the scenario, run the sweep, write both tables, print.

Importing this module is light (click only); the sweep layer is imported when the command runs.
"""

from __future__ import annotations

from pathlib import Path

import click

__all__ = ["command"]


@click.command("sweep")
@click.argument("scenario", type=click.Path(path_type=Path))
@click.option("--scheduler", envvar="ESAIL_SCHEDULER", metavar="ADDRESS",
              help="Address of a running Dask scheduler (e.g. tcp://host:8786); default $ESAIL_SCHEDULER, "
                   "else an embedded local cluster.")
@click.option("--workers", type=click.IntRange(1, 4096), help="Worker processes of the local cluster [-]; default one per core.")
@click.option("--serial", is_flag=True, help="Run in this process (for debugging; same numbers).")
@click.option("--seed", type=click.IntRange(0, 2**63 - 1), help="Seed of the random numbers [-] (overrides run.seed).")
@click.option("--batch-size", type=click.IntRange(1, 10_000_000), help="Points per task [-]; default automatic.")
@click.option("--out", type=click.Path(path_type=Path), default=Path("esail-sweep"), show_default=True,
              help="Output directory: table.parquet, table.csv, parts/ (re-running resumes).")
@click.option("--quiet", is_flag=True, help="No progress bar.")
def command(scenario: Path, scheduler: str | None, workers: int | None, serial: bool, seed: int | None,
            batch_size: int | None, out: Path, quiet: bool) -> None:
    """Run a parameter sweep or Monte Carlo described by SCENARIO.toml (analysis = "sweep")."""
    from ..io import OutputError, atomic_write, check_output_dir
    from ..scenario import load_scenario
    from .scenario import SweepScenario
    from .engine import run_sweep

    check_output_dir(out)
    spec = load_scenario(scenario)
    if not isinstance(spec, SweepScenario):
        from ..cli_common import analysis_as_written, needs_analysis

        raise needs_analysis(scenario, analysis_as_written(scenario, spec.analysis), "sweep", "sweep")
    if seed is not None:
        spec = spec.model_copy(update={"run": spec.run.model_copy(update={"seed": seed})})
    target, design, fixed = spec.build()
    result = run_sweep(target.fn, design, fixed=fixed, out=out, workers=1 if serial else workers,
                       scheduler=None if serial else scheduler,
                       batch_size=batch_size or spec.run.batch_size, progress=not quiet,
                       metadata={"scenario": spec.model_dump(mode="json"), "target": target.name,
                                 "outputs": dict(target.outputs)})
    try:
        atomic_write(out / "table.csv", result.table.to_csv)
    except OutputError:
        (out / "table.parquet").unlink(missing_ok=True)  # both tables or neither; the parts stay for a re-run
        raise
    click.echo(f"{result.message}; wrote {out}/table.parquet and {out}/table.csv")
