"""The thrust-model tabulation as the command and the registry run it: ``run(spec)`` and ``write_outputs``.

:func:`run` takes a validated :class:`~esail.thrust.scenario.ThrustScenario` and returns a
:class:`ThrustRun` (the model and its table); :func:`write_outputs` writes thrust.csv,
cone_gamma.png and locus.png. Importing this module (as the registry does) stays cheap.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..registry import Analysis

__all__ = ["ANALYSIS", "ThrustRun", "run", "write_outputs"]

ANALYSIS = Analysis(name="thrust", package="esail.thrust",
                    title="E-sail thrust models: cone angle, thrust ratio and the thrust locus", papers=())

OUTPUTS = ("thrust.csv", "cone_gamma.png", "locus.png")


@dataclass(frozen=True, kw_only=True)
class ThrustRun:
    """What :func:`run` computed for a thrust scenario.

    Parameters
    ----------
    spec : ThrustScenario
        The validated scenario.
    model : ThrustModel
        The model built from ``[model]``.
    table : ThrustTable
        The model sampled as ``[table]`` asks.
    """

    spec: Any
    model: Any
    table: Any


def run(spec: Any) -> ThrustRun:
    """Build the model of a scenario and tabulate it.

    Parameters
    ----------
    spec : ThrustScenario
        The validated scenario (``[model]`` and ``[table]``).

    Returns
    -------
    ThrustRun
        The model and its table.
    """
    from .tables import tabulate

    model = spec.model.build()
    return ThrustRun(spec=spec, model=model, table=tabulate(model, num=spec.table.num, signed=spec.table.signed))


def write_outputs(run_: ThrustRun, directory: Path) -> list[Path]:
    """Write the files of a run into ``directory``.

    thrust.csv (the table, with the model and its SI parameters in the header), cone_gamma.png
    (cone angle and gamma against pitch angle) and locus.png (the (a_theta, a_r) locus).

    Parameters
    ----------
    run_ : ThrustRun
        What :func:`run` returned.
    directory : pathlib.Path
        An existing directory (the command writes into a temporary one and renames it).

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    import matplotlib

    matplotlib.use("Agg")
    from .. import __version__
    from ..io import write_csv
    from ..plotting import new_axes, plot_cone_angle, plot_gamma, plot_locus

    model, table = run_.model, run_.table
    files = [directory / n for n in OUTPUTS]
    comments = [f"esail {__version__} thrust table", f"model {model.name}: {model.label} [{model.source}]",
                "parameters (SI): " + ", ".join(f"{k}={v:.10g}" for k, v in model.params().items()),
                "a_r_norm, a_theta_norm: thrust components over a_c (r_E/r)^exponent"]
    write_csv(files[0], table.columns(), comments)
    fig, (a, b) = new_axes(2)
    plot_cone_angle([table], ax=a)
    plot_gamma([table], ax=b)
    fig.savefig(files[1], dpi=110)
    fig, (a,) = new_axes(1, size=(5.5, 5.0))
    plot_locus([table], ax=a)
    fig.savefig(files[2], dpi=110)
    return files
