"""The ``esail`` command group: the analyses' commands, ``reproduce``, ``sweep``, ``cases``, ``info``.

Each analysis's command lives in its package (``esail.<name>.cli``) and is found here through
the registry (:mod:`esail.registry`), imported only when it is looked up, so that ``esail
transfer`` loads no other command's module; nothing is computed in this module. Every user
mistake ends in one line on stderr and a non-zero exit status; output directories are written
whole or not at all (:func:`esail.io.atomic_output_dir`).
"""

from __future__ import annotations

import sys
from collections.abc import MutableMapping
from functools import cached_property
from pathlib import Path
from typing import Any, Callable, Iterator, Sequence

import click

from . import __version__
from .errors import EsailError, InputError
from .io import check_output_dir

__all__ = ["cli", "main", "console_main", "EXIT_USAGE", "EXIT_FAILED"]

EXIT_USAGE = 2
EXIT_FAILED = 1


class _Commands(MutableMapping):
    """The group's commands, each analysis's (and ``sweep``) imported when it is first looked up.

    ``esail transfer`` imports ``esail.transfer.cli`` and no other command's module; listing the
    commands (``esail --help``, iterating over ``cli.commands``) reads the registry and imports
    them all. An analysis's older names (its registry aliases, e.g. ``aep``) are hidden commands.
    """

    def __init__(self) -> None:
        self._loaded: dict[str, click.Command] = {}

    def __getitem__(self, name: str) -> click.Command:
        if name not in self._loaded:
            command = _load_command(name)
            if command is None:
                raise KeyError(name)
            self._loaded[name] = command
        return self._loaded[name]

    def __setitem__(self, name: str, command: click.Command) -> None:
        self._loaded[name] = command

    def __delitem__(self, name: str) -> None:
        del self._loaded[name]

    def __iter__(self) -> Iterator[str]:
        from .registry import analyses

        names = {"sweep", *self._loaded}
        for a in analyses().values():
            if _analysis_command(a.name) is not None:
                names.update((a.name, *a.aliases))
        return iter(sorted(names))

    def __len__(self) -> int:
        return sum(1 for _ in self)


def _analysis_command(name: str) -> click.Command | None:
    """``esail.<package>.cli.command`` of a registered analysis name, or None (no such analysis or module)."""
    import importlib

    from .registry import BUILTIN, analysis_module

    if name in BUILTIN:  # esail's own: no need to read the registry (its entry points) first
        return importlib.import_module(f"esail.{name}.cli").command
    from .registry import analyses

    mod = analysis_module(name, "cli") if name in analyses() else None
    return None if mod is None else mod.command


def _load_command(name: str) -> click.Command | None:
    """The command ``esail <name>``: ``sweep``, an analysis's, or a hidden copy under an alias."""
    import copy

    if name == "sweep":
        from .sweep.cli import command

        return command
    command = _analysis_command(name)
    if command is not None:
        return command
    from .registry import analyses

    of = next((a.name for a in analyses().values() if name in a.aliases), None)
    command = None if of is None else _analysis_command(of)
    if command is None:
        return None
    old = copy.copy(command)
    old.hidden = True
    return old


class _Group(click.Group):
    """The ``esail`` group, its analysis commands loaded on demand (:class:`_Commands`)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.commands = _Commands()


class _RegistryChoice(click.Choice):
    """A :class:`click.Choice` whose values are read (from the registry) when first needed, not at import."""

    def __init__(self, read: Callable[[], Sequence[str]], case_sensitive: bool = True) -> None:
        self._read = read
        self.case_sensitive = case_sensitive

    @cached_property
    def choices(self) -> tuple[str, ...]:  # type: ignore[override]
        """The values, read once."""
        return tuple(self._read())


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, "--version", prog_name="esail")
def cli() -> None:
    """esail: mission analysis of Electric Solar Wind Sail spacecraft.

    Thrust models, minimum-time transfers, displaced orbits, equilibrium points, attitude,
    sweeps and Monte Carlo, and the reproduction report of the four papers esail implements.
    """


# --- esail reproduce ---------------------------------------------------------------------
def _paper_keys() -> list[str]:
    from .registry import analyses

    return [key for a in analyses().values() for key in a.papers]


@cli.command()
@click.option("--paper", type=_RegistryChoice(lambda: [*_paper_keys(), "all"], case_sensitive=False),
              default="all", show_default=True, help="Which paper to reproduce.")
@click.option("--out", type=click.Path(path_type=Path), default=Path("esail-report"), show_default=True,
              help="Output directory for index.html, numbers.csv and figures/ (replaced whole on success).")
@click.option("--quiet", is_flag=True, help="No progress display and no summary table.")
@click.option("--workers", type=click.IntRange(1, 4096),
              help="Processes running the parts in parallel (1: in order, in this process); default one per core.")
def reproduce(paper: str, out: Path, quiet: bool, workers: int | None) -> None:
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
        report = run_report(keys, on_part=lambda k, t: progress.update(task, description=f"{k}: {t}"),
                            workers=workers)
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

    from .papers.report import percent_text

    table = Table(title="Published numbers recomputed", show_lines=False)
    for col in ("paper", "ref", "quantity", "published", "esail", "difference", "verdict"):
        table.add_column(col)
    colors = {"match": "green", "explained": "yellow", "MISMATCH": "bold red"}
    for n in report.numbers:
        table.add_row(n.paper, escape(n.ref), escape(n.quantity), escape(f"{n.published} {n.unit}".strip()),
                      f"{n.computed:.6g}", percent_text(n.rel_diff),
                      f"[{colors[n.verdict]}]{n.verdict}[/]")
    console = Console()
    console.print(table)
    c = report.counts()
    console.print(f"{c['match']} match, {c['explained']} explained, {c['MISMATCH']} unexplained")


# --- esail cases / info ------------------------------------------------------------------
def _case_kinds() -> list[str]:
    from .registry import analyses

    return [name for a in analyses().values() for name in (a.name, *a.aliases)]


@cli.command()
@click.option("--kind", type=_RegistryChoice(_case_kinds), help="Only this analysis (its name or an older alias).")
def cases(kind: str | None) -> None:
    """List the named presets taken from the papers (for --case)."""
    from .cases import CASES, case_names

    for c in (CASES[name] for name in case_names(kind)):
        click.echo(f"{c.name:22s} {c.kind:10s} {c.title}  [{c.source}]")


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


# --- entry point -------------------------------------------------------------------------
def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``esail`` command; return its exit status.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after ``esail``; default ``sys.argv[1:]``.

    Returns
    -------
    int
        0 on success, 2 for a user error (one line on stderr), 1 for a failed run, 130 when
        interrupted.
    """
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


def console_main() -> int:
    """The ``esail`` script: :func:`main`, then an exit without the final cycle collections.

    When the command is done the process ends, so the objects it leaves (matplotlib's and
    heyoka's modules, the result) are frozen out of the cyclic garbage collector
    (:func:`gc.freeze`) rather than traversed again and again while the interpreter tears its
    modules down: about 0.2 s of a 2 s ``esail transfer`` on a 2-core machine. Exit handlers and
    the joining of threads still run as usual. :func:`main` itself (called in-process by tests
    and scripts) leaves the collector as it is.

    Returns
    -------
    int
        The exit status of :func:`main`.
    """
    import gc

    status = main()
    gc.freeze()
    return status


if __name__ == "__main__":  # pragma: no cover
    sys.exit(console_main())
