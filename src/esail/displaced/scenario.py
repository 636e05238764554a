"""Scenario tables of ``analysis = "displaced"`` (older name ``"dnko"``): ``[model]``, ``[orbit]``, ``[map]``.

Each input of ``[orbit]`` is declared once as a :class:`esail.params.Quantity`; the scenario fields
and the options of ``esail displaced`` are made from those declarations.
"""

from __future__ import annotations

from typing import Literal

from pydantic import model_validator

from ..scenario import RangeSpec, ScenarioModel, register_scenario
from ..thrust.scenario import ThrustModelSpec
from .quantities import BRANCH, OMEGA_DEG_DAY, PERIOD_DAYS, PSI_DEG, R_AU

__all__ = ["DisplacedOrbitSpec", "DisplacedMapSpec", "DisplacedScenario"]

PSI_MAP_DEG = (0.0, 90.0)
W_MAP = (0.0, 1e6)
MAX_MAP_POINTS = 25_000_000


class DisplacedOrbitSpec(ScenarioModel):
    """``[orbit]``: one circular displaced orbit; give one of period_days, omega_deg_day, type2.

    Parameters
    ----------
    r_au : float
        Sun distance [au], (0, 1000].
    psi_deg : float
        Elevation [deg], [0, 90].
    period_days : float, optional
        Orbital period [days], (0, 1e7].
    omega_deg_day : float, optional
        Angular rate [deg/day], [0, 1e4].
    type2 : bool
        A Type II orbit: the Keplerian period at r (DNKO Eq. 13).
    branch : int, optional
        Keep one pitch branch, 1 or 2.
    """

    r_au: R_AU.field()
    psi_deg: PSI_DEG.field()
    period_days: PERIOD_DAYS.field() | None = None
    omega_deg_day: OMEGA_DEG_DAY.field() | None = None
    type2: bool = False
    branch: BRANCH.field() | None = None

    @model_validator(mode="after")
    def _one_rate(self) -> "DisplacedOrbitSpec":
        given = [k for k in ("period_days", "omega_deg_day") if getattr(self, k) is not None] + (
            ["type2"] if self.type2 else [])
        if len(given) != 1:
            raise ValueError("give exactly one of period_days, omega_deg_day and type2 = true"
                             + (f" (got {', '.join(given)})" if given else ""))
        return self


class DisplacedMapSpec(ScenarioModel):
    """``[map]``: the stability/feasibility map over elevation and w = (omega/omega_tilde)^2.

    Parameters
    ----------
    psi_deg : RangeSpec
        Elevations [deg], within [0, 90]; default 361 points on [0, 90].
    w : RangeSpec
        Values of w [-], within [0, 1e6]; default 601 points on [0, 3].
    """

    psi_deg: RangeSpec = RangeSpec(start=0.0, stop=90.0, num=361)
    w: RangeSpec = RangeSpec(start=0.0, stop=3.0, num=601)

    @model_validator(mode="after")
    def _ranges(self) -> "DisplacedMapSpec":
        for key, spec, (lo, hi) in (("psi_deg", self.psi_deg, PSI_MAP_DEG), ("w", self.w, W_MAP)):
            for end in (spec.start, spec.stop):
                if not lo <= end <= hi:
                    raise ValueError(f"map.{key} = {end!r}: outside the valid range [{lo:g}, {hi:g}]")
        if self.psi_deg.num * self.w.num > MAX_MAP_POINTS:
            raise ValueError("map: at most 25 million grid points")
        return self


@register_scenario("dnko")  # the older name: a file keeps its own word in messages
@register_scenario("displaced")
class DisplacedScenario(ScenarioModel):
    """Displaced non-Keplerian orbits (``esail displaced``): design one orbit and/or map a region.

    Parameters
    ----------
    analysis : str
        ``"displaced"`` (a file may say ``"dnko"``, the older name).
    model : ThrustModelSpec
        The thrust model; default the refined one.
    orbit : DisplacedOrbitSpec, optional
        The orbit to design.
    map : DisplacedMapSpec, optional
        The region to map.
    """

    analysis: Literal["displaced", "dnko"]
    model: ThrustModelSpec = ThrustModelSpec(name="refined")
    orbit: DisplacedOrbitSpec | None = None
    map: DisplacedMapSpec | None = None

    @model_validator(mode="after")
    def _something(self) -> "DisplacedScenario":
        if self.orbit is None and self.map is None:
            raise ValueError("nothing to do: give [orbit] and/or [map]")
        return self
