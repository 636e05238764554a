"""Scenario files of the transfer analysis: ``analysis = "transfer"``.

One transfer::

    analysis = "transfer"
    [transfer]
    r0_au = 1.0
    r1_au = 1.524
    a_c_mm_s2 = 1.0
    model = "refined"          # refined | circle | classical
    # alpha_max_deg = 30.0     # classical only, (0, 90) deg
    # theta1_deg = 120.0       # fixed final polar angle (omit: free)
    # moving_target = false    # theta1_deg is then the target's angle at t0

A study (Quarta & Mengali 2016, Figs. 13 and 15): add ``[study]`` with ``param = "r1_au"`` or
``"a_c_mm_s2"`` and ``values`` (a list or ``{ start, stop, num }``) and ``models``.

A 3-D transfer (:mod:`esail.transfer.spatial`): ``[departure]`` and ``[arrival]`` hold the orbits
(elements, or a planet's mean orbit) and ``[transfer]`` the model keys only::

    analysis = "transfer"
    [transfer]
    a_c_mm_s2 = 1.0
    model = "refined"          # refined | circle | classical | photon | radial
    [departure]                # omit: the circular 1 au orbit in the ecliptic
    planet = "earth"
    circular = true
    [arrival]                  # or a_au, e, i_deg, raan_deg, argp_deg; nu_deg fixes the phase
    planet = "venus"
    # escape_radius_au = 100.0 # instead of an orbit: an escape goal (min_radius_au, speed_km_s)

Real bodies on real dates (:mod:`esail.transfer.scenario_bodies`): ``[departure]`` with ``body``
and ``date`` (or a ``[window]`` of dates), ``[arrival]`` with ``body`` or a small body's elements.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import BeforeValidator, Field, model_validator

from ..scenario import RangeSpec, ScenarioModel, register_scenario
from .quantities import BODY_QUANTITIES, ESCAPE_KEYS, ORBIT_KEYS, QUANTITIES, SPATIAL_QUANTITIES
from .scenario_bodies import BODY_ONLY_ARRIVAL, WindowSpec, check_bodies, date_key, text_key

__all__ = ["TransferSpec", "StudySpec", "OrbitSpec", "DepartureSpec", "ArrivalSpec", "TransferScenario"]

_Q = QUANTITIES
_S = SPATIAL_QUANTITIES
_PLANAR_ONLY = ("r0_au", "r1_au", "theta1_deg", "moving_target", "effort")
_MODELS_3D_ONLY = ("photon", "radial")


def _closed_orbit(e: Any) -> Any:
    """Refuse e >= 1 with the reason (before the range check, whose message says only the range)."""
    if isinstance(e, (int, float)) and not isinstance(e, bool) and e >= 1.0:
        raise ValueError(f"a hyperbolic or parabolic orbit (e >= 1) has no period to transfer to or from; "
                         f"valid range {_S['e'].range_text()}")
    return e


def _optional(q: Any, kind: Any = None) -> Any:
    """An optional field of quantity ``q`` (None: not given), described at the top level so that the
    scenario reference shows its meaning and range; ``kind`` replaces ``q.field()``."""
    return Annotated[(q.field() if kind is None else kind) | None, Field(description=f"{q.doc}; {q.range_text()}")]


class TransferSpec(ScenarioModel):
    """``[transfer]``: the model keys, and the circular orbits of a planar transfer (units in the key names).

    Parameters
    ----------
    r0_au, r1_au : float
        Initial and final circular orbit radii [au], [0.05, 100]; r1 != r0. r0 defaults to 1;
        r1 is required unless ``[arrival]`` makes the transfer 3-D.
    a_c_mm_s2 : float
        Characteristic acceleration [mm/s^2], (0, 1000].
    model : str
        ``"refined"`` (default), ``"circle"`` or ``"classical"``; a 3-D transfer also ``"photon"``
        and ``"radial"``.
    alpha_max_deg : float or None
        Classical model: largest cone angle [deg], (0, 90); default 30.
    theta1_deg : float or None
        Fixed final polar angle [deg]; None leaves it free.
    moving_target : bool
        With ``theta1_deg``: the target moves on the final orbit and ``theta1_deg`` is its angle at t0.
    effort : str
        ``"quick"``, ``"normal"`` (default) or ``"thorough"``.
    max_work : float
        Budget of the search in work units (integration steps), (0, 1e12]; default 3e7, and for a
        3-D transfer the 3-D solver's own default (2e7, more for a long pure plane change:
        :func:`esail.transfer.spatial.orbit_search.plane_change_budget`).
    time_limit_s : float
        Outer wall-clock guard of the search [s], (0, 86400]; default 1800, and for a 3-D transfer 1.8e-4 s
        a unit of its budget (3600 s for 2e7, at least 1800).
    """

    r0_au: _Q["r0_au"].field() = 1.0
    r1_au: _optional(_Q["r1_au"]) = None
    a_c_mm_s2: _Q["a_c_mm_s2"].field()
    model: Annotated[Literal[_S["model"].choices], Field(description=_S["model"].doc)] = "refined"
    alpha_max_deg: _optional(_Q["alpha_max_deg"]) = None
    theta1_deg: float | None = None
    moving_target: bool = False
    effort: Literal["quick", "normal", "thorough"] = "normal"
    max_work: _Q["max_work"].field() = 3.0e7
    time_limit_s: _Q["time_limit_s"].field() = 1800.0

    @property
    def search_seconds(self) -> float:
        """The outer wall-clock guard [s] (``time_limit_s``)."""
        return self.time_limit_s

    @model_validator(mode="after")
    def _consistent(self) -> "TransferSpec":
        if self.r1_au is not None and abs(self.r1_au - self.r0_au) <= 1e-9 * self.r0_au:
            raise ValueError(f"r1_au = {self.r1_au!r} equals r0_au: a transfer needs r1 != r0")
        if self.moving_target and self.theta1_deg is None:
            raise ValueError("moving_target = true needs theta1_deg (the target's polar angle at t0)")
        if self.theta1_deg is not None and not math.isfinite(self.theta1_deg):
            raise ValueError("theta1_deg must be a finite number")
        return self


class StudySpec(ScenarioModel):
    """``[study]``: minimum time against one parameter, for one or more models.

    Parameters
    ----------
    param : str
        ``"r1_au"`` or ``"a_c_mm_s2"``: the parameter varied.
    values : list of float or RangeSpec
        Its values (in the key's unit), a list or ``{ start, stop, num }``; each > 0.
    models : list of str
        The models solved at every value; default refined and classical.
    """

    param: Literal["r1_au", "a_c_mm_s2"]
    values: list[float] | RangeSpec
    models: list[Literal["refined", "circle", "classical"]] = ["refined", "classical"]

    def value_list(self) -> list[float]:
        """The values as a list (a ``{ start, stop, num }`` table expanded)."""
        return self.values.values() if isinstance(self.values, RangeSpec) else list(self.values)

    @model_validator(mode="after")
    def _values(self) -> "StudySpec":
        vals = self.value_list()
        if not vals:
            raise ValueError("values: empty; a study needs at least one value")
        for v in vals:
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"values contains {v!r}: every {self.param} must be > 0")
        if not self.models:
            raise ValueError("models: empty; give at least one of refined, circle, classical")
        return self


class OrbitSpec(ScenarioModel):
    """``[departure]`` of a 3-D transfer: a Keplerian orbit (units in the key names).

    Either ``planet`` (its J2000 mean orbit) or the elements (``a_au`` and optionally ``e``,
    ``i_deg``, ``raan_deg``, ``argp_deg``), heliocentric ecliptic J2000.

    Parameters
    ----------
    planet : str or None
        ``"mercury"``, ``"venus"``, ``"earth"`` or ``"mars"``.
    circular : bool
        With ``planet``: keep its orbit's plane and size, set e = 0.
    a_au : float or None
        Semi-major axis [au], [0.05, 1000].
    e : float or None
        Eccentricity, [0, 0.95] (e >= 1 is refused: no closed orbit); default 0.
    i_deg : float or None
        Inclination [deg], [0, 180]; default 0.
    raan_deg, argp_deg : float or None
        Longitude of the ascending node and argument of perihelion [deg], [-360, 360]; default 0.
    nu_deg : float or None
        A fixed true anomaly at this end [deg]; None (default): the phase is free.
    body : str or None
        A real body (:func:`esail.bodies.body_names`) instead of an orbit: a transfer between
        bodies on real dates (with ``[departure].date`` or a ``[window]``).
    """

    body: text_key("body") = None
    planet: _optional(_S["planet"], Literal[_S["planet"].choices]) = None
    circular: Annotated[bool, Field(description="With planet: its orbit's plane and size, e = 0")] = False
    a_au: _optional(_S["a_au"]) = None
    e: _optional(_S["e"], Annotated[_S["e"].field(), BeforeValidator(_closed_orbit)]) = None
    i_deg: _optional(_S["i_deg"]) = None
    raan_deg: _optional(_S["raan_deg"]) = None
    argp_deg: _optional(_S["argp_deg"]) = None
    nu_deg: _optional(_S["nu_deg"]) = None

    def _goal(self) -> bool:
        return False

    @model_validator(mode="after")
    def _one_orbit(self) -> "OrbitSpec":
        if self._goal():
            return self
        elements = [k for k in ORBIT_KEYS if getattr(self, k) is not None]
        if self.body is not None:
            other = [k for k in ("planet", *ORBIT_KEYS, "nu_deg") if getattr(self, k) is not None]
            if other or self.circular:
                raise ValueError(f"body = {self.body!r} and {other[0] if other else 'circular'}: give a body or "
                                 "an orbit, not both")
            return self
        if self.planet is not None and elements:
            raise ValueError(f"planet = {self.planet!r} and {elements[0]}: give a planet or the elements, not both")
        if self.planet is None and not elements:
            raise ValueError("give the orbit: planet, or a_au (with e, i_deg, raan_deg, argp_deg)")
        if self.planet is None and self.a_au is None:
            raise ValueError(f"a_au: missing (required with {elements[0]}; or give planet)")
        if self.circular and self.planet is None:
            raise ValueError("circular = true goes with planet (with the elements, e = 0 is circular)")
        return self

    def orbit(self) -> Any:
        """The orbit in SI.

        Returns
        -------
        Orbit
            The planet's mean orbit (circular if asked), or the orbit of the elements.
        """
        from .spatial.orbits import Orbit, planet_orbit

        if self.planet is not None:
            return planet_orbit(self.planet, circular=self.circular)
        return Orbit(*(_S[k].to_si(getattr(self, k) or 0.0) for k in ORBIT_KEYS))

    def nu(self) -> float | None:
        """The fixed true anomaly [rad], or None (free).

        Returns
        -------
        float or None
            ``nu_deg`` in rad.
        """
        return None if self.nu_deg is None else _S["nu_deg"].to_si(self.nu_deg)

    def departure(self) -> Any:
        """The departure boundary condition.

        Returns
        -------
        OrbitDeparture
            The orbit, its phase free or fixed.
        """
        from .spatial.boundary import OrbitDeparture

        return OrbitDeparture(self.orbit(), self.nu())


class DepartureSpec(OrbitSpec):
    """``[departure]``: an orbit (the keys of :class:`OrbitSpec`), or a real body on a date.

    Parameters
    ----------
    planet, circular, a_au, e, i_deg, raan_deg, argp_deg, nu_deg, body
        As for :class:`OrbitSpec`.
    date : str or None
        With ``body``: the departure date, ISO 8601 (a bare date is UTC); not with ``[window]``.
    v_inf_km_s : float or None
        With ``body``: the hyperbolic excess speed [km/s], [0, 10] (direction optimised); default 0.
    """

    date: date_key("date") = None
    v_inf_km_s: _optional(BODY_QUANTITIES["v_inf_km_s"]) = None

    @model_validator(mode="after")
    def _with_body(self) -> "DepartureSpec":
        if self.body is None:
            for key in ("date", "v_inf_km_s"):
                if getattr(self, key) is not None:
                    raise ValueError(f"{key}: goes with body (a departure from a real body on a date)")
        return self


class ArrivalSpec(OrbitSpec):
    """``[arrival]`` of a 3-D transfer: an orbit (the keys of ``[departure]``) or an escape goal.

    An orbit with ``nu_deg`` is a fixed point of it (position and the orbit's velocity there).
    An escape goal: reach ``escape_radius_au`` in any direction, optionally never closer to the
    Sun than ``min_radius_au`` and at ``speed_km_s``.

    Parameters
    ----------
    planet, circular, a_au, e, i_deg, raan_deg, argp_deg, nu_deg
        The orbit, as for :class:`OrbitSpec`.
    escape_radius_au : float or None
        The solar distance to reach [au], (0.1, 10000], beyond the departure orbit.
    min_radius_au : float or None
        The smallest solar distance allowed [au], (0.01, escape_radius_au), inside the
        departure orbit; None: no bound.
    speed_km_s : float or None
        The speed required at the escape radius [km/s], (0, 1000]; None: free.
    body : str or None
        With ``[departure].body``: the target body (:func:`esail.bodies.body_names`).
    flyby : bool or None
        With ``[departure].body``: position only (true) or position and velocity (rendezvous).
    mean_anomaly_deg : float or None
        A small body from the elements ``a_au`` .. ``argp_deg``: its mean anomaly [deg] at ``epoch``.
    epoch, name, source : str or None
        The small body's elements' epoch (ISO 8601; bare: UTC), its name and the elements' source.
    date : str or None
        With ``[departure].body``, the arrival date (ISO 8601; bare: UTC). With a ``[window]`` the
        command finds the latest departure in the window whose minimum-time transfer arrives on it;
        with ``[departure].date`` the smallest a_c whose minimum-time transfer arrives on it, and
        whether ``transfer.a_c_mm_s2`` reaches it (the sail then flies it throttled).
    """

    escape_radius_au: _optional(_S["escape_radius_au"]) = None
    min_radius_au: _optional(_S["min_radius_au"]) = None
    speed_km_s: _optional(_S["speed_km_s"]) = None
    flyby: text_key("flyby", bool) = None
    mean_anomaly_deg: _optional(BODY_QUANTITIES["mean_anomaly_deg"]) = None
    epoch: date_key("epoch") = None
    name: text_key("name") = None
    source: text_key("source") = None
    date: date_key("date") = None

    @model_validator(mode="after")
    def _small_body(self) -> "ArrivalSpec":
        given = [k for k in ("epoch", "name", "source") if getattr(self, k) is not None]
        if self.mean_anomaly_deg is None:
            if given:
                raise ValueError(f"{given[0]}: a key of a small body from elements; give mean_anomaly_deg")
            return self
        if self.a_au is None:
            raise ValueError("a_au: missing (required for a small body from elements)")
        if self.epoch is None:
            raise ValueError("epoch: missing (required with mean_anomaly_deg: the elements' epoch)")
        if self.nu_deg is not None:
            raise ValueError("nu_deg and mean_anomaly_deg: give the small body's mean anomaly only")
        return self

    def _goal(self) -> bool:
        return self.escape_radius_au is not None

    @model_validator(mode="after")
    def _orbit_or_goal(self) -> "ArrivalSpec":
        extra = [k for k in ESCAPE_KEYS[1:] if getattr(self, k) is not None]
        if not self._goal():
            if extra:
                raise ValueError(f"{extra[0]}: an option of an escape goal; give escape_radius_au")
            return self
        orbit = [k for k in ("planet", "body", *ORBIT_KEYS, "nu_deg") if getattr(self, k) is not None]
        if orbit or self.circular:
            raise ValueError(f"escape_radius_au and {orbit[0] if orbit else 'circular'}: the arrival is an "
                             "orbit or an escape goal, not both")
        if self.min_radius_au is not None and self.min_radius_au >= self.escape_radius_au:
            raise ValueError(f"min_radius_au = {self.min_radius_au!r}: must be below escape_radius_au = "
                             f"{self.escape_radius_au!r}")
        return self

    def arrival(self) -> Any:
        """The arrival boundary condition.

        Returns
        -------
        OrbitArrival or TargetArrival or EscapeGoal
            The orbit (free phase), its fixed point (``nu_deg``), or the escape goal.
        """
        from .spatial.boundary import EscapeGoal, OrbitArrival, PointArrival

        if self._goal():
            si = {k: None if getattr(self, k) is None else _S[k].to_si(getattr(self, k)) for k in ESCAPE_KEYS}
            return EscapeGoal(si["escape_radius_au"], si["min_radius_au"], si["speed_km_s"])
        nu = self.nu()
        return OrbitArrival(self.orbit()) if nu is None else PointArrival(self.orbit(), nu)


@register_scenario("transfer")
class TransferScenario(ScenarioModel):
    """A minimum-time transfer (``esail transfer``), or a study of them with ``[study]``.

    With ``[arrival]`` (and ``[departure]``) the transfer is 3-D: orbit to orbit, to a fixed
    point of an orbit, or an escape; ``[transfer]`` then holds only the model keys (a_c_mm_s2,
    model, alpha_max_deg, max_work, time_limit_s).

    Parameters
    ----------
    analysis : str
        ``"transfer"``.
    transfer : TransferSpec
        The ``[transfer]`` table.
    study : StudySpec or None
        The ``[study]`` table, for a study over r1 or a_c (planar transfers).
    departure : DepartureSpec or None
        The ``[departure]`` table of a 3-D transfer (an orbit, or ``body`` on ``date``); omitted: the circular 1 au orbit in the
        ecliptic.
    arrival : ArrivalSpec or None
        The ``[arrival]`` table of a 3-D transfer: an orbit or an escape goal; with
        ``[departure].body`` a body or a small body from elements.
    window : WindowSpec or None
        With ``[departure].body``: the departure dates scanned (instead of ``[departure].date``).
    """

    analysis: Literal["transfer"]
    transfer: TransferSpec
    study: StudySpec | None = None
    departure: DepartureSpec | None = None
    arrival: ArrivalSpec | None = None
    window: WindowSpec | None = None

    @property
    def spatial(self) -> bool:
        """Whether the scenario is a 3-D transfer (it has ``[departure]`` or ``[arrival]``)."""
        return self.departure is not None or self.arrival is not None

    @property
    def bodies(self) -> bool:
        """Whether the scenario is a transfer between real bodies (``[departure].body``)."""
        return self.departure is not None and self.departure.body is not None

    def boundaries(self) -> tuple[Any, Any]:
        """The SI boundary conditions of a 3-D transfer.

        Returns
        -------
        departure : OrbitDeparture
            The departure (the circular 1 au orbit in the ecliptic when ``[departure]`` is omitted).
        arrival : OrbitArrival or TargetArrival or EscapeGoal
            The arrival.
        """
        from ..constants import AU
        from .spatial.boundary import OrbitDeparture
        from .spatial.orbits import circular_orbit

        dep = self.departure.departure() if self.departure is not None else OrbitDeparture(circular_orbit(AU))
        return dep, self.arrival.arrival()

    @model_validator(mode="before")
    @classmethod
    def _planar_keys(cls, data: Any) -> Any:
        if isinstance(data, dict) and "window" in data and "departure" not in data:
            raise ValueError("window: a [window] scans the departure dates of [departure].body; give [departure]")
        if not (isinstance(data, dict) and ("departure" in data or "arrival" in data)):
            return data
        given = [k for k in _PLANAR_ONLY if isinstance(data.get("transfer"), dict) and k in data["transfer"]]
        if given:
            raise ValueError(f"transfer.{given[0]}: a key of the planar (circle-to-circle) transfer; with "
                             "[departure]/[arrival] the orbits come from those tables: remove it")
        if data.get("study") is not None:
            raise ValueError("study: a [study] is of planar transfers; for 3-D transfers sweep the target "
                             "\"transfer3d\" (esail sweep)")
        return data

    @model_validator(mode="after")
    def _study_fits(self) -> "TransferScenario":
        t = self.transfer
        models = self.study.models if self.study is not None else [t.model]
        if t.alpha_max_deg is not None and "classical" not in models:
            raise ValueError(f"transfer.alpha_max_deg is an option of the classical model only "
                             f"(model{'s' if self.study else ''} = {models if self.study else t.model!r})")
        if self.spatial:
            return self._spatial_fits()
        if t.r1_au is None:
            raise ValueError("transfer.r1_au: missing (required); or give [arrival] for a 3-D transfer")
        if t.model in _MODELS_3D_ONLY:
            raise ValueError(f"transfer.model = {t.model!r}: a model of 3-D transfers only (give [arrival]); "
                             "the planar solver takes refined, circle or classical")
        if self.study is None:
            return self
        if self.study.param == "r1_au":
            for v in self.study.value_list():
                if abs(v - t.r0_au) <= 1e-9 * t.r0_au:
                    raise ValueError(f"study.values contains r1_au = {v!r} = r0_au: not a transfer")
        if t.theta1_deg is not None:
            raise ValueError("a study leaves the final angle free: remove transfer.theta1_deg")
        return self

    def _spatial_fits(self) -> "TransferScenario":
        from ..errors import InputError
        from .spatial.boundary import check_goal

        if self.bodies:
            check_bodies(self)
            return self
        if self.window is not None:
            raise ValueError("window: a [window] scans the departure dates of [departure].body; give "
                             "departure.body")
        given = [k for k in BODY_ONLY_ARRIVAL if self.arrival is not None and getattr(self.arrival, k) is not None]
        if given:
            raise ValueError(f"arrival.{given[0]}: goes with [departure].body (a transfer between real bodies)")
        if self.arrival is None:
            raise ValueError("arrival: missing (required); a 3-D transfer needs [arrival]: an orbit or an "
                             "escape goal")
        if not _S["a_c_mm_s2"].contains(self.transfer.a_c_mm_s2):
            raise ValueError(f"transfer.a_c_mm_s2 = {self.transfer.a_c_mm_s2!r}: outside the valid range "
                             f"{_S['a_c_mm_s2'].range_text()} of a 3-D transfer")
        try:
            check_goal(*self.boundaries())
        except InputError as exc:   # the solver's own check, named by the scenario's keys
            msg = str(exc)
            for name, key in (("min_radius", "min_radius_au"), ("radius", "escape_radius_au")):
                if msg.startswith(f"{name} = "):
                    msg = f"arrival.{key}{msg[len(name):]}"
                    break
            raise ValueError(msg) from None
        return self
