"""Launch windows: the minimum flight time against the departure date, on the sweep layer.

:func:`launch_window` solves :func:`.missions.body_transfer` at evenly spaced departure dates
through :func:`esail.sweep.run_sweep` (in-process, on a LocalCluster or on the user's cluster, with
a progress bar). The dates are cut into contiguous chains, one per task, in which each date starts
from its neighbour's extremal (rotated with the departure's orbit plane) and falls back to the
cold start when that fails, so that neighbouring dates continue each other and the chains run in
parallel. The best date is then refined by a bounded 1-D search (golden section on the flight
time, each solve started from the nearest converged neighbour), in the calling process.
Every date is a row with its status; a date that does not converge is a row, never an error.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...constants import DAY
from ...errors import InputError, check_range
from ...sweep.result import PointResult, STATUS_FAILED

__all__ = ["WindowResult", "launch_window", "window_point", "utc_datetimes"]

#: Dates per chain at most (a chain is one task: its dates run one after the other).
CHAIN_LENGTH = 25
#: Scans of this many dates or more are cut into two chains at least, so that two workers share
#: even a short scan (the cut depends on the number of dates only, never on the workers: the
#: same dates give the same chains, so the same answer, on any cluster).
SPLIT_FROM = 10


@dataclass(frozen=True)
class WindowResult:
    """Minimum flight time against departure date (epochs in s TDB past J2000, SI).

    Parameters
    ----------
    departure_body, target : str
        The bodies.
    model : str
        The thrust model.
    a_c : float
        Characteristic acceleration [m/s^2].
    epochs : numpy.ndarray
        Departure epochs of the scan (n,).
    tof : numpy.ndarray
        Minimum flight times [s] (nan where not converged) (n,).
    converged : numpy.ndarray
        Whether each date converged (n,).
    messages : tuple of str
        What happened at each date.
    best : BodyTransferResult or None
        The refined best departure (with ``refine`` False: the best scanned date solved again);
        None when no date converged.
    photon : WindowResult or None
        The same scan for an ideal photon sail of the same a_c, when asked for.
    seconds : float
        Wall-clock time of the scan [s] (information only).
    work : numpy.ndarray
        Integration work spent at each date (n,).
    """

    departure_body: str
    target: str
    model: str
    a_c: float
    epochs: np.ndarray
    tof: np.ndarray
    converged: np.ndarray
    messages: tuple[str, ...]
    best: Any = None
    photon: "WindowResult | None" = None
    seconds: float = 0.0
    work: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def success(self) -> bool:
        """Whether at least one date converged."""
        return bool(np.any(self.converged))

    @property
    def status(self) -> str:
        """"ok" (every date converged), "partial" or "none"."""
        n = int(np.sum(self.converged))
        return "ok" if n == len(self.epochs) else "partial" if n else "none"

    @property
    def message(self) -> str:
        """One line: dates converged and the best departure."""
        from ...bodies import format_date

        n = int(np.sum(self.converged))
        best = "" if self.best is None or not self.best.success else (
            f"; best departure {format_date(self.best.departure_epoch, precision=0)}, "
            f"{self.best.tof_days:.2f} days")
        return f"{n} of {len(self.epochs)} departure dates converged{best}"

    def departure_dates(self) -> np.ndarray:
        """The departure dates as numpy datetimes (UTC, to the second), for a date axis.

        Returns
        -------
        numpy.ndarray
            datetime64[s] (n,).
        """
        return utc_datetimes(self.epochs)

    def table(self) -> dict[str, np.ndarray]:
        """The scan as columns (units in the names), for window.csv.

        Returns
        -------
        dict
            Column name -> array or list.
        """
        from ...bodies import format_date

        arrival = [format_date(e + t, precision=0) if ok else "" for e, t, ok in
                   zip(self.epochs, self.tof, self.converged)]
        out = {"departure_date": [format_date(e, precision=0) for e in self.epochs],
               "departure_epoch_tdb_s": self.epochs, "tof_days": self.tof / DAY, "arrival_date": arrival,
               "converged": self.converged, "work": self.work, "message": list(self.messages)}
        if self.photon is not None:
            out["photon_tof_days"] = self.photon.tof / DAY
        return out


def utc_datetimes(epochs: Any) -> np.ndarray:
    """Epochs [s TDB past J2000] as numpy datetimes (UTC, to the second).

    Parameters
    ----------
    epochs : array_like
        The epochs.

    Returns
    -------
    numpy.ndarray
        datetime64[s], one per epoch.
    """
    from ...bodies import format_date

    text = np.atleast_1d(format_date(np.asarray(epochs, float), precision=0))
    return np.array([str(t).replace(" UTC", "") for t in text], dtype="datetime64[s]")


def window_point(departure_epoch: float, departure_body: str, target: Any, a_c: float, model: str = "refined",
                 v_inf: float = 0.0, flyby: bool = False, max_work: float = 2.0e7, guess: Any = None,
                 alpha_max: float | None = None) -> PointResult:
    """One departure date of a launch window, as a sweep point (SI arguments).

    Parameters
    ----------
    departure_epoch : float
        Departure [s TDB past J2000].
    departure_body, target : str or body
        The bodies.
    a_c : float
        Characteristic acceleration [m/s^2].
    model : str
        The thrust model.
    v_inf : float
        Departure excess speed [m/s].
    flyby : bool
        Position only at arrival.
    max_work : float
        The search budget (integration work).
    guess : object or None
        The neighbouring date's carry (the sweep layer passes it along a chain).
    alpha_max : float or None
        The classical model's cone limit [rad].

    Returns
    -------
    PointResult
        tof, tof_days, arrival epoch, work; the extremal carried to the next date.
    """
    from .missions import body_transfer

    res = body_transfer(departure_body, target, float(departure_epoch), a_c, model, v_inf=v_inf, flyby=flyby,
                        guess=guess, max_work=max_work, alpha_max=alpha_max, samples=51)
    from .date_march import pack_carry

    out = {"tof": res.tof, "tof_days": res.tof_days, "arrival_epoch": res.arrival_epoch, "work": res.transfer.work,
           "method": res.transfer.method, "carry": pack_carry(res.carry() if res.success else None)}
    return PointResult(out, res.success, 0 if res.success else STATUS_FAILED, res.message,
                       carry=res.carry() if res.success else None)


def _chains(n: int) -> tuple[tuple[int, ...], ...]:
    """Contiguous chains of the n dates: at most CHAIN_LENGTH each, two at least from SPLIT_FROM."""
    k = max(1 if n < SPLIT_FROM else 2, math.ceil(n / CHAIN_LENGTH))
    bounds = np.linspace(0, n, k + 1).round().astype(int)
    return tuple(tuple(range(bounds[j], bounds[j + 1])) for j in range(k))


def launch_window(departure_body: Any, target: Any, start: Any, end: Any, dates: int, a_c: float,
                  model: str = "refined", *, photon: bool = False, refine: bool = True, sweep: dict | None = None,
                  **transfer: Any) -> WindowResult:
    """Minimum flight time against departure date over a window, and the best date refined.

    Parameters
    ----------
    departure_body, target : str or body
        The bodies (names of :func:`esail.bodies.body_names`, or body objects).
    start, end : str or float
        The window: ISO dates (bare: UTC) or epochs [s TDB past J2000]; end after start.
    dates : int
        Departure dates scanned, evenly spaced, in [2, 100000].
    a_c : float
        Characteristic acceleration [m/s^2].
    model : str
        The thrust model.
    photon : bool
        Also scan an ideal photon sail of the same a_c (its column beside the E-sail's).
    refine : bool
        Refine the best date by a 1-D search between its neighbours (False: the best scanned
        date is solved again, for its trajectory).
    sweep : dict or None
        Options of :func:`esail.sweep.run_sweep` (``workers``, ``scheduler``, ``progress``,
        ``out``); default in-process without a progress bar.
    **transfer
        ``v_inf`` (departure excess speed [m/s], direction optimised; default 0), ``flyby``
        (position only at arrival; default False: rendezvous), ``max_work`` (each date's search
        budget in integration work; default 2e7) and ``alpha_max`` (the classical model's cone
        limit [rad]).

    Returns
    -------
    WindowResult
        The scan (every date a row with its status) and the best departure.

    Raises
    ------
    InputError
        For a malformed date, a window outside the ephemeris, end before start, an unknown body.
    """
    import time

    from .missions import departure_epoch

    check_range("dates", dates, 2, 100000)
    t_start, t_end = departure_epoch(start), departure_epoch(end)
    if not t_end > t_start:
        raise InputError(f"window end = {end!r}: must come after the start ({start!r})")
    epochs = np.linspace(t_start, t_end, int(dates))
    from ...bodies import BodyTrajectory

    for e in (t_start, t_end):       # the window inside the ephemeris, for both bodies
        BodyTrajectory(departure_body, e).state_si(0.0)
        BodyTrajectory(target, e).state_si(0.0)
    opts = {"v_inf": float(transfer.pop("v_inf", 0.0)), "flyby": bool(transfer.pop("flyby", False)),
            "max_work": float(transfer.pop("max_work", 2.0e7)), "alpha_max": transfer.pop("alpha_max", None)}
    if transfer:
        raise InputError(f"{', '.join(transfer)}: unknown option(s) of launch_window; valid: v_inf, flyby, max_work, "
                         "alpha_max")
    check_range("max_work", opts["max_work"], 1.0, lo_open=True)
    t0 = time.perf_counter()
    res = _scan(departure_body, target, epochs, a_c, model, opts, dict(sweep or {}))
    best = _refine(res, departure_body, target, epochs, a_c, model, opts, 12 if refine else 0)
    ph = None
    if photon and model != "photon":
        ph = launch_window(departure_body, target, t_start, t_end, dates, a_c, "photon", refine=refine, sweep=sweep,
                           v_inf=opts["v_inf"], flyby=opts["flyby"], max_work=opts["max_work"])
    tbl = res.table.sort_index()
    name = model if isinstance(model, str) else model.name
    return WindowResult(str(getattr(departure_body, "name", departure_body)), str(getattr(target, "name", target)),
                        name, a_c, epochs, tbl["tof"].to_numpy(float), tbl["success"].to_numpy(bool),
                        tuple(tbl["message"].astype(str)), best, ph, time.perf_counter() - t0,
                        tbl["work"].to_numpy(float))


def _scan(departure_body: Any, target: Any, epochs: np.ndarray, a_c: float, model: str, opts: dict,
          sweep: dict) -> Any:
    from ...sweep import point_list, run_sweep

    rows = [{"departure_epoch": float(e)} for e in epochs]
    design = point_list(rows, chains=_chains(len(epochs)))
    fixed = {"departure_body": departure_body, "target": target, "a_c": a_c, "model": model, **opts}
    sweep.setdefault("workers", 1)
    sweep.setdefault("progress", False)
    return run_sweep(window_point, design, fixed=fixed, **sweep)


def _refine(scan: Any, departure_body: Any, target: Any, epochs: np.ndarray, a_c: float, model: str, opts: dict,
            iterations: int = 12) -> Any:
    """Golden-section search on the flight time between the best date's neighbours (a fixed number
    of iterations: the same input gives the same answer), each solve from the nearest result;
    with no iterations the best scanned date solved again (its trajectory for the files)."""
    from .missions import NearestStart

    tbl = scan.table.sort_index()
    tof = tbl["tof"].to_numpy(float)
    if not np.any(np.isfinite(tof)):
        return None
    i = int(np.nanargmin(tof))
    lo, hi = epochs[max(i - 1, 0)], epochs[min(i + 1, len(epochs) - 1)]
    starts = NearestStart(departure_body, target, a_c, model, **opts)
    solved = starts.solved

    def solve(e: float) -> float:
        res = starts.solve(e)
        return res.tof if res.success else math.inf

    g = 0.5 * (math.sqrt(5.0) - 1.0)
    # the best scanned date again from its own extremal (the scan's chain may have reached a family
    # its cold start does not: measured on Earth-Venus at 0.5 mm/s^2, 531.58 days against 860.06)
    from .date_march import unpack_carry

    own = unpack_carry(tbl["carry"].iloc[i]) if "carry" in tbl else None
    if not starts.solve(float(epochs[i]), guess=own).success and own is not None:
        starts.solve(float(epochs[i]))
    if iterations == 0:
        return solved.get(float(epochs[i]))
    a, b = lo, hi
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = solve(c), solve(d)
    for _ in range(iterations):
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = solve(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = solve(d)
    return min(solved.values(), key=lambda r: r.tof) if solved else None
