"""The flight analysis as the command and the registry run it: ``run(spec)`` and ``write_outputs``.

:func:`run` takes a validated :class:`~esail.fly.scenario.FlyScenario`: it solves the planar
minimum-time transfer of ``[transfer]`` (refined model, MT), builds the sail of ``[sail]`` and flies
the transfer's optimal attitude with it (:func:`~esail.fly.fly_transfer`), then, with
``[guidance]``, closes the loop on the trajectory. It returns a :class:`FlyRun`;
:func:`write_outputs` writes its table, figures and ``summary.json``. A transfer that did not
converge, a spin too slow for the averaging or a bound outside (0, 1) are input errors (one line,
nothing written); a transfer the sail cannot follow is a result (status NOT_FLYABLE). The numerical
modules are imported when :func:`run` is called, so importing this module stays cheap.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from ..registry import Analysis
from ..results import OutcomeOf

__all__ = ["ANALYSIS", "FlyRun", "run", "write_outputs"]

ANALYSIS = Analysis(name="fly", package="esail.fly",
                    title="A transfer's optimal attitude flown by a spinning E-sail (steering by voltage modulation)",
                    aliases=(), papers=())


@dataclass(frozen=True, kw_only=True)
class FlyRun(OutcomeOf):
    """What :func:`run` computed for a flight scenario.

    Parameters
    ----------
    spec : FlyScenario
        The validated scenario.
    source : str
        Where the scenario came from, for the file headers.
    transfer : TransferResult or SpatialTransferResult
        The ideal minimum-time transfer.
    sail : SpinningSail
        The sail flown.
    flight : FlightResult
        The open-loop flight.
    guided : GuidedFlight or ResolvedFlight or None
        The flight with the loop closed on the trajectory, with ``[guidance]``.
    """

    spec: Any
    source: str
    transfer: Any
    sail: Any
    flight: Any
    guided: Any = None

    @property
    def outcome(self) -> Any:
        """The flight whose success, status and message this run reports (the guided one, if any)."""
        return self.flight if self.guided is None else self.guided


@lru_cache(maxsize=4)
def _transfer(t: Any) -> Any:
    """The minimum-time transfer of ``[transfer]`` (kept per process: a sweep flies one transfer
    with many sails)."""
    from ..constants import AU, MM_S2
    from ..transfer import min_time_transfer
    from ..transfer.settings import SearchSettings

    return min_time_transfer(t.r0_au * AU, t.r1_au * AU, t.a_c_mm_s2 * MM_S2, "refined", effort=t.effort,
                             settings=SearchSettings(max_work=t.max_work, time_limit=t.time_limit_s))


@lru_cache(maxsize=4)
def _transfer_3d(t: Any, arrival: Any) -> Any:
    """The 3-D minimum-time transfer from the circular r0 orbit to ``[arrival]`` (kept per process)."""
    from ..constants import AU, MM_S2
    from ..transfer.spatial import min_time_transfer_3d
    from ..transfer.spatial.orbits import circular_orbit

    return min_time_transfer_3d(circular_orbit(t.r0_au * AU), arrival.orbit(), t.a_c_mm_s2 * MM_S2, "refined",
                                max_work=t.max_work, time_limit=t.time_limit_s)


def _guided(spec: Any, tr: Any, sail: Any, law: Any, opts: Any) -> Any:
    from .guidance import GuidanceOptions, guided_flight
    from .resolve import ResolveOptions, resolved_flight

    g = spec.guidance
    if g is None or g.method == "none":
        return None
    if g.method == "resolve":
        return resolved_flight(tr, sail, law, opts, ResolveOptions(replans=tuple(g.replans)))
    return guided_flight(tr, sail, law, opts, GuidanceOptions(replans=tuple(g.replans)))


def run(spec: Any, *, source: str = "command line") -> FlyRun:
    """Solve the transfer, fly it, and close the loop when ``[guidance]`` asks for it.

    Parameters
    ----------
    spec : FlyScenario
        The validated scenario.
    source : str
        Where it came from, for the headers of the written files.

    Returns
    -------
    FlyRun
        Everything :func:`write_outputs` writes and the command prints.

    Raises
    ------
    InputError
        When the transfer did not converge, the spin is too slow for the averaging or the
        modulation bound is outside (0, 1).
    """
    from ..constants import DAY
    from ..attitude.steering import SteeringLaw
    from .coupled import FlightOptions, fly_transfer

    tr = _transfer(spec.transfer) if spec.arrival is None else _transfer_3d(spec.transfer, spec.arrival)
    sail = spec.sail.build()
    law = SteeringLaw(m_max=spec.law.m_max, time_constant=spec.law.time_constant_days * DAY)
    f = spec.flight
    opts = FlightOptions(coast=f.coast, spin=f.spin, coast_level=f.coast_level, rtol=f.rtol, num=f.num,
                         window=f.window)
    flight = fly_transfer(tr, sail, law, opts)
    return FlyRun(spec=spec, source=source, transfer=tr, sail=sail, flight=flight,
                  guided=_guided(spec, tr, sail, law, opts))


def summary(run_: FlyRun) -> dict[str, Any]:
    """The content of summary.json (units in the names).

    Parameters
    ----------
    run_ : FlyRun
        What :func:`run` returned.

    Returns
    -------
    dict of str to Any
        The transfer, the sail, the flight and the guided flight.
    """
    from .. import __version__
    from ..constants import DAY

    tr, g = run_.transfer, run_.guided
    out: dict[str, Any] = {
        "esail": __version__, "success": run_.success, "status": int(run_.status), "message": run_.message,
        "transfer": {"tof_days": tr.tof / DAY, "message": tr.message},
        "sail": run_.sail.summary(), "flight": run_.flight.summary()}
    if g is not None:
        out["guidance"] = {"method": run_.spec.guidance.method, "success": g.success, "status": int(g.status),
                           "message": g.message, "tof_days": g.tof / DAY, "tof_penalty_days": g.tof_penalty / DAY,
                           "miss_position_km": g.miss_position / 1e3, "miss_velocity_m_s": g.miss_velocity,
                           "replans": len(g.replans)}
    return out


def write_outputs(run_: FlyRun, directory: Path) -> list[Path]:
    """Write the flight's table, figures and summary into ``directory``.

    Parameters
    ----------
    run_ : FlyRun
        What :func:`run` returned.
    directory : pathlib.Path
        An existing (empty) directory; the command makes it atomically.

    Returns
    -------
    list of pathlib.Path
        flight.csv, pointing.png, modulation.png, voltages.png, spin.png, with guidance guidance.csv,
        and summary.json.
    """
    import json

    from .. import __version__
    from ..io import write_csv

    fl, sail = run_.flight, run_.sail
    head = [f"esail {__version__} fly ({run_.source})",
            f"sail: N = {sail.N}, L = {sail.L:g} m, omega = {sail.omega:.6g} rad/s, V = {sail.V:g} V; "
            f"m_max = {fl.m_max:g}, coast {fl.coast}, spin {fl.spin}", fl.message]
    write_csv(directory / "flight.csv", fl.history.columns(), head)
    _figures(directory, fl)
    names = ["flight.csv", "pointing.png", "modulation.png", "voltages.png", "spin.png", "summary.json"]
    if run_.guided is not None:
        write_csv(directory / "guidance.csv", _replans(run_), head[:2] + [run_.guided.message])
        names.insert(5, "guidance.csv")
    (directory / "summary.json").write_text(json.dumps(summary(run_), indent=2, default=float))
    return [directory / n for n in names]


def _replans(run_: FlyRun) -> dict[str, Any]:
    """The columns of guidance.csv: one row per re-plan or re-solve."""
    import numpy as np

    from ..constants import DAY, DEG

    rows = np.array(run_.guided.replans, dtype=float).reshape(-1, len(run_.guided.replans[0]) if run_.guided.replans else 1)
    if run_.spec.guidance.method == "resolve":
        names, scale = ("t_days", "converged", "arrival_days", "work"), (DAY, 1.0, DAY, 1.0)
    else:
        names, scale = ("t_days", "b0_deg", "b1_deg", "arrival_days", "residual", "iterations"), (DAY, DEG, DEG, DAY,
                                                                                               1.0, 1.0)
    return {n: (rows[:, i] / f if len(run_.guided.replans) else np.zeros(0)) for i, (n, f) in enumerate(zip(names, scale))}


def _figures(tmp: Path, fl: Any) -> None:
    """pointing.png, modulation.png, voltages.png and spin.png."""
    import matplotlib

    matplotlib.use("Agg")
    from ..plotting import new_axes
    from ..plotting.fly import plot_modulation, plot_pointing_error, plot_spin, plot_voltages

    for name, plot in (("pointing", plot_pointing_error), ("modulation", plot_modulation),
                       ("voltages", plot_voltages), ("spin", plot_spin)):
        fig, (a,) = new_axes(1)
        plot(fl, ax=a)
        fig.savefig(tmp / f"{name}.png", dpi=110)
