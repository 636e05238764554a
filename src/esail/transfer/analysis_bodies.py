"""A transfer between real bodies on real dates, as the command runs it and writes its files.

:func:`run_bodies` solves one body transfer (:func:`esail.transfer.spatial.body_transfer`) or
scans a launch window (:func:`esail.transfer.spatial.launch_window`) for a scenario with
``[departure].body``; :func:`write_body_transfer` and :func:`write_window` write the files
(summary.json, history.csv, trajectory.oem, attitude.csv, the figures; window.csv and
window.png). The solver is imported when they are called.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

__all__ = ["run_bodies", "write_body_transfer", "write_window", "write_arrival_date", "write_fixed_dates",
           "oem_states", "attitude_columns"]


def _options(spec: Any) -> dict[str, Any]:
    from ..constants import DEG

    t = spec.transfer
    opts: dict[str, Any] = {"max_work": t.max_work, "time_limit": t.search_seconds}
    if t.alpha_max_deg is not None:
        opts["alpha_max"] = t.alpha_max_deg * DEG
    return opts


def run_bodies(spec: Any, progress: bool = True) -> tuple[Any, Any]:
    """Solve the body transfer, or scan the window, of a scenario with ``[departure].body``.

    Parameters
    ----------
    spec : TransferScenario
        The validated scenario.
    progress : bool
        Show the sweep layer's progress bar during a window scan.

    Returns
    -------
    result : BodyTransferResult or None
        The transfer (None for a window).
    window : WindowResult, ArrivalDateResult, FixedDatesResult or None
        The scan (with its best departure), when the scenario has ``[window]``; with
        ``[arrival].date`` the latest departure arriving on that date; with ``[departure].date``
        and ``[arrival].date`` both, the smallest a_c that makes them.

    Raises
    ------
    InputError
        When the solver refuses the input.
    """
    from ..constants import MM_S2
    from .scenario_bodies import target
    from .spatial.missions import body_transfer
    from .spatial.window import launch_window

    t, dep, arr, win = spec.transfer, spec.departure, spec.arrival, spec.window
    a_c, v_inf, flyby = t.a_c_mm_s2 * MM_S2, (dep.v_inf_km_s or 0.0) * 1e3, bool(arr.flyby)
    body, tgt = dep.body.strip().lower(), target(arr)
    if win is None and arr.date is not None:      # both dates fixed: the a_c that makes them
        from .spatial.fixed_dates import required_acceleration

        opts = {k: v for k, v in _options(spec).items() if k != "time_limit"}
        return None, required_acceleration(body, tgt, dep.date, arr.date, a_c, t.model, v_inf=v_inf, flyby=flyby,
                                           **opts)
    if win is None:
        return body_transfer(body, tgt, dep.date, a_c, t.model, v_inf=v_inf, flyby=flyby, **_options(spec)), None
    opts = {k: v for k, v in _options(spec).items() if k != "time_limit"}     # each date's budget is in work
    if arr.date is not None:
        from .spatial.arrival_date import arrival_on

        found = arrival_on(body, tgt, arr.date, win.start, win.end, a_c, t.model, dates=min(win.dates, 1000),
                           v_inf=v_inf, flyby=flyby, **opts)
        return None, found
    w = launch_window(body, tgt, win.start, win.end, win.dates, a_c, t.model, v_inf=v_inf, flyby=flyby,
                      photon=win.photon, refine=win.refine, sweep={"progress": progress}, **opts)
    return None, w


def oem_states(result: Any) -> tuple[Any, Any]:
    """The epochs and states of a body transfer's history, for :func:`esail.ccsds.write_oem`.

    Parameters
    ----------
    result : BodyTransferResult
        A converged transfer.

    Returns
    -------
    epochs : numpy.ndarray
        (n,) [s TDB past J2000]: the departure epoch plus the history's times.
    states : numpy.ndarray
        (n, 6) heliocentric ecliptic J2000 position [m] and velocity [m/s].
    """
    import numpy as np

    h = result.transfer.history
    return result.departure_epoch + np.asarray(h.t, float), np.hstack([h.position, h.velocity])


def attitude_columns(result: Any, throttle: float = 1.0) -> dict[str, Any]:
    """The sail attitude and throttle against time (attitude.csv, beside trajectory.oem).

    Parameters
    ----------
    result : BodyTransferResult
        A converged transfer.
    throttle : float
        The flying sail's throttle scale on it (a larger sail flying the transfer of a smaller
        one: the ratio of their a_c), in (0, 1].

    Returns
    -------
    dict
        ``t_days``, ``epoch_tdb_s``, ``date_utc``, ``tau`` (throttle, 0 on a coast arc),
        ``pitch_deg``, ``cone_deg`` and the sail normal ``nx``, ``ny``, ``nz`` (ecliptic J2000).
    """
    import numpy as np

    from ..bodies import format_date
    from ..constants import DAY

    h = result.transfer.history
    epochs, _ = oem_states(result)
    out = {"t_days": np.asarray(h.t) / DAY, "epoch_tdb_s": epochs,
           "date_utc": list(np.atleast_1d(format_date(epochs, precision=3))), "tau": np.asarray(h.tau) * throttle,
           "pitch_deg": np.degrees(h.pitch), "cone_deg": np.degrees(h.cone)}
    for i, c in enumerate("xyz"):
        out[f"n{c}"] = h.normal[:, i]
    return out


def write_body_transfer(result: Any, directory: Path, extra: dict[str, Any] | None = None,
                        throttle: float = 1.0) -> list[Path]:
    """Write a converged body transfer's files into ``directory``.

    summary.json, history.csv, trajectory.oem (CCSDS OEM: ICRF, Sun-centred, TDB), attitude.csv,
    trajectory.png and diagnostics.png.

    Parameters
    ----------
    result : BodyTransferResult
        The transfer.
    directory : pathlib.Path
        An existing directory.
    extra : dict or None
        More entries for summary.json (a window's message).
    throttle : float
        The throttle scale of attitude.csv (:func:`attitude_columns`).

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    import json

    from ..ccsds import write_oem
    from ..io import write_csv
    from ..plotting import new_axes
    from ..plotting.transfer3d import new_axes_3d, plot_controls_3d, plot_transfer_3d

    res = result.transfer
    names = ("summary.json", "history.csv", "trajectory.oem", "attitude.csv", "trajectory.png", "diagnostics.png")
    files = [directory / n for n in names]
    files[0].write_text(json.dumps({**result.summary(), **(extra or {})}, indent=2, default=float))
    head = [f"esail transfer: {result.departure_body} -> {result.target}: {res.message}", f"law: {res.law}",
            f"departure {result.summary()['departure_date']} (t = 0), epoch {result.departure_epoch!r} s TDB "
            "past J2000", f"method: {res.method}"]
    write_csv(files[1], res.history.columns(), head)
    epochs, states = oem_states(result)
    write_oem(files[2], epochs, states, object_name=f"ESAIL {result.departure_body.upper()}-"
              f"{result.target.upper()}", comments=[f"{res.law}; {res.message}"])
    write_csv(files[3], attitude_columns(result, throttle), [*head[:2], "tau: throttle (0 coast, 1 full thrust"
                                                             f"{'' if throttle == 1.0 else ' of the given sail'}); "
                                                             "n: sail normal, heliocentric ecliptic J2000"])
    fig, axes = new_axes_3d()
    plot_transfer_3d(res, axes=axes)
    fig.savefig(files[4], dpi=110)
    fig, axes = new_axes(3)
    plot_controls_3d(res, axes=axes)
    fig.savefig(files[5], dpi=110)
    return files


def write_window(window: Any, directory: Path) -> list[Path]:
    """Write a window scan's files: window.csv, window.png and the best transfer's files.

    Parameters
    ----------
    window : WindowResult
        The scan.
    directory : pathlib.Path
        An existing directory.

    Returns
    -------
    list of pathlib.Path
        The files written (the best transfer's only when it converged).
    """
    import json

    from ..io import write_csv
    from ..plotting import new_axes
    from ..plotting.window import plot_window

    files = [directory / "window.csv", directory / "window.png"]
    write_csv(files[0], window.table(), [f"esail transfer window: {window.departure_body} -> {window.target}, "
                                         f"a_c = {window.a_c * 1e3:g} mm/s^2, {window.model}: {window.message}"])
    fig, (ax,) = new_axes(1, size=(6.4, 4.0))
    plot_window(window, ax=ax)
    fig.savefig(files[1], dpi=110)
    best = window.best
    extra = {"window": {"status": window.status, "message": window.message, "seconds": window.seconds}}
    if best is not None and best.success:
        files += write_body_transfer(best, directory, extra)
    else:
        files.append(directory / "summary.json")
        files[-1].write_text(json.dumps(extra, indent=2, default=float))
    return files


def write_arrival_date(found: Any, directory: Path) -> list[Path]:
    """Write the files of an arrival-date search: the transfer's files, summary.json with the search.

    Parameters
    ----------
    found : ArrivalDateResult or FixedDatesResult
        A successful search (a fixed-dates one: :func:`write_fixed_dates`).
    directory : pathlib.Path
        An existing directory.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    from ..bodies import format_date

    if hasattr(found, "a_req"):
        return write_fixed_dates(found, directory)
    extra = {"arrival_date_search": {
        "arrival_date": format_date(found.arrival_epoch, precision=0), "status": found.status.name,
        "message": found.message, "solves": found.solves,
        "scanned_departures": [format_date(e, precision=0) for e in found.epochs],
        "scanned_arrivals": [format_date(e, precision=0) if e == e else None for e in found.arrivals]}}
    return write_body_transfer(found.transfer, directory, extra)


def write_fixed_dates(found: Any, directory: Path) -> list[Path]:
    """Write the files of a fixed-dates search: the transfer at a_req (attitude.csv throttled for the
    given sail), summary.json with the search.

    Parameters
    ----------
    found : FixedDatesResult
        A successful search.
    directory : pathlib.Path
        An existing directory.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    from ..bodies import format_date
    from ..constants import DAY, MM_S2

    extra = {"fixed_dates_search": {
        "arrival_date": format_date(found.arrival_epoch, precision=0), "status": found.status.name,
        "message": found.message, "a_c_mm_s2": found.a_c / MM_S2, "required_a_c_mm_s2": found.a_req / MM_S2,
        "throttle": found.throttle, "solves": found.solves,
        "searched_a_c_mm_s2": list(found.accelerations / MM_S2),
        "flight_times_days": [t / DAY if t == t else None for t in found.flight_times]}}
    return write_body_transfer(found.transfer, directory, extra, throttle=found.throttle)
