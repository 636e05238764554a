"""The scenario keys of a transfer between real bodies on real dates (:mod:`esail.bodies`).

A body transfer has ``[departure]`` with ``body`` (and ``date``, or a ``[window]`` of dates)::

    analysis = "transfer"
    [transfer]
    a_c_mm_s2 = 1.0
    [departure]
    body = "earth"
    date = "2032-03-01"        # ISO 8601; a bare date is UTC
    # v_inf_km_s = 0.0         # hyperbolic excess speed, direction optimised
    [arrival]
    body = "mars"              # or a small body: name, a_au, e, i_deg, raan_deg, argp_deg,
    flyby = false              #   mean_anomaly_deg, epoch (and source)
    # [window]                 # instead of [departure].date: scan departure dates
    # start = "2031-01-01"
    # end = "2033-01-01"
    # dates = 8

This module holds the ``[window]`` table, the key types and the checks that need the ephemeris
(made in :func:`check_bodies` when the scenario is validated, so that bad input is one line and
nothing is written); :mod:`esail.transfer.scenario` holds the tables' fields.
"""

from __future__ import annotations

import datetime as _dt
from typing import Annotated, Any

from pydantic import BeforeValidator, Field, model_validator

from ..scenario import ScenarioModel
from .quantities import BODY_QUANTITIES, BODY_TEXT, ORBIT_KEYS, SPATIAL_QUANTITIES

__all__ = ["WindowSpec", "text_key", "date_key", "check_bodies", "target", "BODY_ONLY_ARRIVAL"]

_B = BODY_QUANTITIES
#: The ``[arrival]`` keys that go with ``[departure].body`` only.
BODY_ONLY_ARRIVAL = ("body", "flyby", "mean_anomaly_deg", "epoch", "name", "source", "date")


def _iso(value: Any) -> Any:
    """A TOML date or date-time (unquoted) as its ISO string; anything else as it is."""
    if isinstance(value, (_dt.date, _dt.datetime, _dt.time)):
        return value.isoformat()
    return value


def text_key(key: str, kind: Any = str) -> Any:
    """An optional text (or switch) field described by :data:`BODY_TEXT`.

    Parameters
    ----------
    key : str
        The key.
    kind : type
        The field's type (``str`` or ``bool``).

    Returns
    -------
    typing.Annotated
        ``kind | None`` with the description.
    """
    return Annotated[kind | None, Field(description=BODY_TEXT[key])]


def date_key(key: str, optional: bool = True) -> Any:
    """A date field: an ISO string, or a TOML date / date-time (read as its ISO string).

    Parameters
    ----------
    key : str
        The key (its description from :data:`BODY_TEXT`).
    optional : bool
        Whether the field may be left out (None).

    Returns
    -------
    typing.Annotated
        The field's type.
    """
    kind = str | None if optional else str
    return Annotated[kind, BeforeValidator(_iso), Field(description=BODY_TEXT[key])]


def _one_line(exc: Exception) -> str:
    return str(exc).splitlines()[0] if str(exc) else type(exc).__name__


class WindowSpec(ScenarioModel):
    """``[window]``: scan departure dates from ``start`` to ``end`` (``[departure].date`` is then not given).

    Parameters
    ----------
    start, end : str
        The first and last departure dates, ISO 8601 (bare: UTC), within the ephemeris.
    dates : int
        Departure dates scanned, evenly spaced, [2, 100000].
    photon : bool
        Also scan an ideal photon sail of the same a_c.
    refine : bool
        Refine the best date by a 1-D search between its neighbours (default true).
    """

    start: date_key("start", optional=False)
    end: date_key("end", optional=False)
    dates: _B["dates"].field()
    photon: Annotated[bool, Field(description=BODY_TEXT["photon"])] = False
    refine: Annotated[bool, Field(description=BODY_TEXT["refine"])] = True

    @model_validator(mode="after")
    def _dates_read(self) -> "WindowSpec":
        from ..errors import InputError
        from .spatial.missions import departure_epoch

        try:
            t0, t1 = departure_epoch(self.start), departure_epoch(self.end)
        except InputError as exc:
            raise ValueError(_one_line(exc)) from None
        if not t1 > t0:
            raise ValueError(f"end = {self.end!r}: must come after start = {self.start!r}")
        return self


def target(arrival: Any) -> Any:
    """The target of ``[arrival]``: a body name, or a small body from the elements.

    Parameters
    ----------
    arrival : ArrivalSpec
        The validated table.

    Returns
    -------
    str or esail.bodies.SmallBody
        The name, or the body.

    Raises
    ------
    InputError
        For an element out of range or a malformed epoch.
    """
    if arrival.body is not None:
        return arrival.body.strip().lower()
    from ..bodies import SmallBody
    from .spatial.missions import departure_epoch

    si = [SPATIAL_QUANTITIES[k].to_si(getattr(arrival, k) or 0.0) for k in ORBIT_KEYS]
    return SmallBody(arrival.name or "target", *si, _B["mean_anomaly_deg"].to_si(arrival.mean_anomaly_deg),
                     departure_epoch(arrival.epoch), arrival.source or "")


def _arrival_fits(arrival: Any) -> None:
    if arrival._goal():
        raise ValueError("arrival.escape_radius_au: an escape goal does not go with [departure].body; "
                         "give arrival.body or a small body's elements")
    if arrival.body is None and arrival.mean_anomaly_deg is None:
        raise ValueError("arrival: with [departure].body give arrival.body (a planet or a shipped small body) "
                         "or a small body's elements with mean_anomaly_deg and epoch")
    for key in ("planet", "nu_deg"):
        if getattr(arrival, key) is not None:
            raise ValueError(f"arrival.{key}: a key of an orbit-to-orbit transfer; with [departure].body the "
                             "target is arrival.body or a small body's elements")
    if arrival.circular:
        raise ValueError("arrival.circular: a key of an orbit-to-orbit transfer; remove it")


def check_bodies(spec: Any) -> None:
    """Check a body transfer's keys against each other and the ephemeris (the bodies exist, the
    dates read and lie within the ephemeris, the elements are an ellipse).

    Parameters
    ----------
    spec : TransferScenario
        The scenario, with ``[departure].body``.

    Raises
    ------
    ValueError
        One line naming the key (the scenario loader reports it).
    """
    from ..bodies import BodyTrajectory, get_body
    from ..errors import InputError
    from .spatial.missions import departure_epoch

    dep, arr, win = spec.departure, spec.arrival, spec.window
    if arr is None:
        raise ValueError("arrival: missing (required); give arrival.body or a small body's elements")
    _arrival_fits(arr)
    if win is not None and dep.date is not None:
        raise ValueError(f"departure.date = {dep.date!r} and [window]: the window scans the departure dates; "
                         "give one or the other")
    if win is not None and "time_limit_s" in spec.transfer.model_fields_set:
        raise ValueError("transfer.time_limit_s: not an option of a [window] scan (each date's budget is "
                         "transfer.max_work, in work); remove it")
    if win is None and dep.date is None:
        raise ValueError("departure.date: missing (required with departure.body); or give a [window]")
    if arr.date is not None and win is not None and win.photon:
        raise ValueError("window.photon: not with arrival.date (the arrival-date search is for the model given)")
    if not SPATIAL_QUANTITIES["a_c_mm_s2"].contains(spec.transfer.a_c_mm_s2):
        raise ValueError(f"transfer.a_c_mm_s2 = {spec.transfer.a_c_mm_s2!r}: outside the valid range "
                         f"{SPATIAL_QUANTITIES['a_c_mm_s2'].range_text()} of a 3-D transfer")
    where = "departure.body"
    try:
        body = get_body(dep.body)
        where = "arrival"
        tgt = get_body(target(arr))
        dates = (("departure.date", dep.date),) if win is None else (("window.start", win.start),
                                                                     ("window.end", win.end))
        for key, date in dates + ((("arrival.date", arr.date),) if arr.date is not None else ()):
            where = key
            epoch = departure_epoch(date)
            BodyTrajectory(body, epoch).state_si(0.0)
            BodyTrajectory(tgt, epoch).state_si(0.0)
        last = win.end if win is not None else dep.date
        if arr.date is not None and not departure_epoch(arr.date) > departure_epoch(last):
            raise InputError(f"{arr.date!r}: must come after the {'window' if win is not None else 'departure'}"
                             f"'s {'end' if win is not None else 'date'} ({last!r})")
    except InputError as exc:
        raise ValueError(f"{where}: {_one_line(exc)}") from None
    if str(getattr(tgt, "name", tgt)).lower() == str(getattr(body, "name", body)).lower():
        raise ValueError(f"arrival.body = {arr.body!r}: the same body as the departure")
