"""The transfer analysis as the command and the registry run it: ``run(spec)`` and ``write_outputs``.

:func:`run` takes a validated :class:`~esail.transfer.scenario.TransferScenario` and returns a
:class:`TransferRun` (one planar transfer, its optional direct cross-check, a study, or a 3-D
transfer of :mod:`esail.transfer.spatial` when the scenario has ``[departure]``/``[arrival]``);
:func:`write_outputs` writes its files. The solver is imported when :func:`run` is called, so
importing this module (as the registry does) stays cheap.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..registry import Analysis
from ..results import OutcomeOf

__all__ = ["ANALYSIS", "TransferRun", "run", "write_outputs", "write_tables", "write_figures"]

ANALYSIS = Analysis(name="transfer", package="esail.transfer",
                    title="Minimum-time transfers by the indirect method (circle to circle; 3-D orbits and escapes)",
                    papers=("MT",))


@dataclass(frozen=True, kw_only=True)
class TransferRun(OutcomeOf):
    """What :func:`run` computed for a transfer scenario.

    Parameters
    ----------
    spec : TransferScenario
        The validated scenario.
    result : TransferResult or SpatialTransferResult or None
        The minimum-time transfer, planar or 3-D (None for a study).
    direct : object or None
        The direct-collocation cross-check (a ``DirectResult``), when asked for.
    study : TransferStudy or None
        The study over ``[study].param``, when the scenario has one.
    window : WindowResult or ArrivalDateResult or None
        The launch window scan, when the scenario has ``[window]`` (:mod:`.analysis_bodies`), or
        the search for the latest departure arriving on ``[arrival].date``.
    """

    spec: Any
    result: Any = None
    direct: Any = None
    study: Any = None
    window: Any = None

    @property
    def outcome(self) -> Any:
        """The result whose success, status and message this run reports (the study, the window or
        the transfer)."""
        if self.study is not None:
            return self.study
        return self.window if self.window is not None else self.result


def _alpha_max(t: Any) -> float | None:
    from ..constants import DEG

    return None if t.alpha_max_deg is None else t.alpha_max_deg * DEG


def _study(spec: Any) -> Any:
    from ..constants import AU, MM_S2
    from .study import transfer_study

    t, s = spec.transfer, spec.study
    param = "r1" if s.param == "r1_au" else "a_c"
    factor = AU if param == "r1" else MM_S2
    return transfer_study(param, [v * factor for v in s.value_list()], models=s.models, r0=t.r0_au * AU,
                          r1=t.r1_au * AU, a_c=t.a_c_mm_s2 * MM_S2, alpha_max=_alpha_max(t), workers=1,
                          effort=t.effort)


def _direct(res: Any, t: Any) -> Any:
    from ..constants import GM_SUN
    from ..errors import EsailError
    from .direct import DirectOptions, available, direct_transfer

    if not available():
        raise EsailError("--direct needs CasADi: pip install casadi")
    n1 = math.sqrt(GM_SUN / res.r1 ** 3) if res.moving_target else 0.0
    # a fixed final angle: the same goal, the total angle the solution meets
    fixed = {} if res.theta1 is None else {"theta1": res.theta_final - n1 * res.tof, "target_rate": n1}
    opts = DirectOptions(max_wall_time=t.search_seconds, interpolate_controls=res.theta1 is not None)
    return direct_transfer(res.r0, res.r1, res.a_c, t.model, alpha_max=_alpha_max(t), initial=res,
                           segments=200, options=opts, **fixed)


def _spatial(spec: Any, direct: bool) -> Any:
    from ..constants import MM_S2
    from ..errors import InputError
    from .spatial.solve import min_time_transfer_3d

    if direct:
        raise InputError("--direct: the direct cross-check solves planar transfers only")
    t = spec.transfer
    departure, arrival = spec.boundaries()
    given = t.model_fields_set     # what the scenario does not set takes the 3-D solver's defaults (None)
    max_work = t.max_work if "max_work" in given else None
    time_limit = t.search_seconds if "time_limit_s" in given else None
    return min_time_transfer_3d(departure, arrival, t.a_c_mm_s2 * MM_S2, t.model, alpha_max=_alpha_max(t),
                                max_work=max_work, time_limit=time_limit)


def run(spec: Any, *, direct: bool = False) -> TransferRun:
    """Solve the transfer (or the study) a scenario describes.

    Parameters
    ----------
    spec : TransferScenario
        The validated scenario (``[transfer]`` and optionally ``[study]``).
    direct : bool
        Also solve the transfer by direct collocation (CasADi/IPOPT), once the indirect
        method has converged.

    Returns
    -------
    TransferRun
        The transfer or the study; a transfer that does not converge is returned with its
        status and message (and no direct solution).

    Raises
    ------
    EsailError
        When ``direct`` is asked for and CasADi is not installed.
    InputError
        When ``direct`` is asked for a 3-D transfer, or the 3-D solver refuses its input
        (identical orbits, a_c beyond its range).
    """
    import heyoka

    from ..constants import AU, DEG, MM_S2
    from ..errors import InputError
    from .settings import SearchSettings
    from .solve import min_time_transfer

    # trial shots that dive into the Sun make heyoka log warnings on stderr; the search handles
    # them (a failed trial is a rejected step), so the command keeps stderr for its own message
    heyoka.set_logger_level_error()
    if spec.study is not None:
        return TransferRun(spec=spec, study=_study(spec))
    if spec.bodies:
        from .analysis_bodies import run_bodies

        if direct:
            raise InputError("--direct: the direct cross-check solves planar transfers only")
        result, window = run_bodies(spec)
        return TransferRun(spec=spec, result=result, window=window)
    if spec.spatial:
        return TransferRun(spec=spec, result=_spatial(spec, direct))
    t = spec.transfer
    res = min_time_transfer(t.r0_au * AU, t.r1_au * AU, t.a_c_mm_s2 * MM_S2, t.model, alpha_max=_alpha_max(t),
                            theta1=None if t.theta1_deg is None else t.theta1_deg * DEG,
                            moving_target=t.moving_target, effort=t.effort,
                            settings=SearchSettings(max_work=t.max_work, time_limit=t.search_seconds))
    d = _direct(res, t) if direct and res.success else None
    return TransferRun(spec=spec, result=res, direct=d)


def summary(run_: TransferRun) -> dict[str, Any]:
    """The ``summary.json`` content of a one-transfer run.

    Parameters
    ----------
    run_ : TransferRun
        A run with a converged transfer.

    Returns
    -------
    dict
        The result's summary, with ``direct`` (success, tof_days, message, relative difference)
        when the cross-check was asked for.
    """
    res, d = run_.result, run_.direct
    out = res.summary()
    if d is not None:
        out["direct"] = {"success": d.success, "tof_days": d.tof_days, "message": d.message,
                         "relative_difference": (d.tof - res.tof) / res.tof if d.success else math.nan}
    return out


def write_outputs(run_: TransferRun, directory: Path) -> list[Path]:
    """Write the files of a run into ``directory``.

    One transfer: summary.json, history.csv (state, costates, cone and pitch angles, gamma,
    h = r v, H, switching function), trajectory.png and diagnostics.png. A 3-D transfer:
    summary.json (with the attempts), history.csv (position, velocity, controls, thrust, sail
    normal, H), trajectory.png (a 3-D view and the x-y, x-z and y-z projections) and
    diagnostics.png (cone, pitch and primer angles, throttle, H - 1). A transfer between real
    bodies also trajectory.oem (CCSDS OEM) and attitude.csv; a launch window window.csv,
    window.png and the best departure's files. A study: study.csv, study.png and summary.json.

    Parameters
    ----------
    run_ : TransferRun
        What :func:`run` returned (a converged transfer, or a study).
    directory : pathlib.Path
        An existing directory (the command writes into a temporary one and renames it).

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    if run_.study is None and not run_.spec.bodies and not run_.spec.spatial:
        return write_tables(run_, directory) + write_figures(run_, directory)
    import matplotlib

    matplotlib.use("Agg")
    if run_.study is not None:
        return _write_study(run_, directory)
    if run_.spec.bodies:
        from .analysis_bodies import write_arrival_date, write_body_transfer, write_window

        if run_.window is not None and hasattr(run_.window, "arrival_epoch"):     # an arrival date searched
            return write_arrival_date(run_.window, directory)
        if run_.window is not None:
            return write_window(run_.window, directory)
        return write_body_transfer(run_.result, directory)
    return _write_spatial(run_, directory)


def write_tables(run_: TransferRun, directory: Path) -> list[Path]:
    """Write the data files of a one-transfer run: summary.json and history.csv.

    The first half of :func:`write_outputs` for a planar transfer; it imports no plotting.

    Parameters
    ----------
    run_ : TransferRun
        What :func:`run` returned for a planar transfer (converged).
    directory : pathlib.Path
        An existing directory.

    Returns
    -------
    list of pathlib.Path
        The two files written.
    """
    import json

    from ..io import write_csv

    res = run_.result
    files = [directory / "summary.json", directory / "history.csv"]
    files[0].write_text(json.dumps(summary(run_), indent=2, default=float))
    write_csv(files[1], res.history.columns(),
              [f"esail transfer: {res.message}", f"law: {res.law}", f"method: {res.method}"])
    return files


def write_figures(run_: TransferRun, directory: Path) -> list[Path]:
    """Draw the figures of a one-transfer run: trajectory.png and diagnostics.png.

    The second half of :func:`write_outputs` for a planar transfer. The axes are plain (labels,
    ticks, a legend inside), so they are laid out by fixed margins, with no layout pass at
    each save (:func:`esail.plotting.new_axes`).

    Parameters
    ----------
    run_ : TransferRun
        What :func:`run` returned for a planar transfer (converged).
    directory : pathlib.Path
        An existing directory.

    Returns
    -------
    list of pathlib.Path
        The two files written.
    """
    import matplotlib

    matplotlib.use("Agg")
    from ..plotting import new_axes
    from ..plotting.transfer import plot_diagnostics, plot_throttle, plot_trajectory

    res = run_.result
    files = [directory / "trajectory.png", directory / "diagnostics.png"]
    fig, (a,) = new_axes(1, size=(5.5, 5.5), layout="fixed")
    plot_trajectory([res], ax=a)
    fig.savefig(files[0], dpi=110)
    fig, axes = new_axes(3, layout="fixed")
    plot_diagnostics(res, axes=axes[:2])
    plot_throttle(res, ax=axes[2])
    fig.savefig(files[1], dpi=110)
    return files


def _write_study(run_: TransferRun, directory: Path) -> list[Path]:
    import json

    from ..constants import AU, MM_S2
    from ..plotting import new_axes
    from ..plotting.transfer import plot_study

    st, s = run_.study, run_.spec.study
    cols = ["model", "r1", "a_c", "tof_days", "revolutions", "n_switches", "n_coast_arcs",
            "residual", "method", "success", "status", "message"]
    tb = st.table[cols].copy()
    tb.insert(1, "r1_au", tb.pop("r1") / AU)
    tb.insert(2, "a_c_mm_s2", tb.pop("a_c") / MM_S2)
    files = [directory / n for n in ("study.csv", "summary.json", "study.png")]
    tb.to_csv(files[0], index=False)
    files[1].write_text(json.dumps({"param": s.param, "seconds": st.seconds, "message": st.message}, indent=2))
    fig, (a,) = new_axes(1, layout="fixed")  # plain axes: no layout pass at the save
    plot_study(st, ax=a)
    fig.savefig(files[2], dpi=110)
    return files


def _write_spatial(run_: TransferRun, directory: Path) -> list[Path]:
    import json

    from ..io import write_csv
    from ..plotting import new_axes
    from ..plotting.transfer3d import new_axes_3d, plot_controls_3d, plot_transfer_3d

    res = run_.result
    departure, arrival = run_.spec.boundaries()
    orbits = [b.orbit for b in (departure, arrival) if hasattr(b, "orbit")]
    radii = [r for r in (getattr(arrival, "radius", None), getattr(arrival, "min_radius", None)) if r]
    files = [directory / n for n in ("summary.json", "history.csv", "trajectory.png", "diagnostics.png")]
    files[0].write_text(json.dumps(summary(run_), indent=2, default=float))
    write_csv(files[1], res.history.columns(), [f"esail transfer (3-D): {res.message}", f"law: {res.law}",
                                                f"departure: {res.departure}", f"arrival: {res.arrival}",
                                                f"method: {res.method}"])
    fig, axes = new_axes_3d()
    plot_transfer_3d(res, orbits=orbits, radii=radii, axes=axes)
    fig.savefig(files[2], dpi=110)
    fig, axes = new_axes(3, layout="fixed")
    plot_controls_3d(res, axes=axes)
    fig.savefig(files[3], dpi=110)
    return files
