"""Scenario files of a flight (``analysis = "fly"``, ``esail fly``).

Keys carry their units. Example (examples/fly.toml)::

    analysis = "fly"
    [transfer]                 # the planar refined-model transfer to fly (MT Earth-Mars)
    r1_au = 1.524
    a_c_mm_s2 = 1.0
    [sail]
    case = "att-sail-3"        # an ATT Table 1 preset; keys given here override it
    tether_inertia = true      # add the tethers' inertia (the paper's hub alone spins too slowly)
    [law]
    m_max = 0.05
    [flight]
    coast = "hold"
    spin = "held"
    [guidance]                 # optional: close the loop on the trajectory
    method = "resolve"
    replans = [0.25, 0.5, 0.75]

A 3-D transfer replaces ``r1_au`` by an ``[arrival]`` orbit (``a_au``, ``e``, ``i_deg``,
``raan_deg``, ``argp_deg``), flown open loop.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, model_validator

from ..attitude.scenario import AttitudeSailSpec
from ..scenario import ScenarioModel, register_scenario
from .quantities import ARRIVAL as _A, FLIGHT_QUANTITIES as _F, GUIDANCE_METHODS, GUIDANCE_QUANTITIES as _G, LAW_QUANTITIES as _L, TRANSFER as _T

__all__ = ["FlyArrivalSpec", "FlyTransferSpec", "FlySailSpec", "FlyLawSpec", "FlyFlightSpec", "FlyGuidanceSpec", "FlyScenario"]


class FlyTransferSpec(ScenarioModel):
    """``[transfer]``: the planar minimum-time transfer of the refined model that is flown.

    Parameters
    ----------
    r0_au, r1_au : float
        Initial and final circular orbit radii [au], [0.05, 100]; r1 != r0 (default MT's Earth-Mars,
        1 -> 1.524).
    a_c_mm_s2 : float
        Characteristic acceleration [mm/s^2], (0, 1000]; default 1.
    effort : str
        ``"quick"``, ``"normal"`` (default) or ``"thorough"``.
    max_work : float
        Budget of the search in work units (integration steps), (0, 1e12]; default 3e7.
    time_limit_s : float
        Outer wall-clock guard of the search [s], (0, 86400]; default 1800.
    """

    r0_au: _T["r0_au"].field() = 1.0
    r1_au: _T["r1_au"].field() = 1.524
    a_c_mm_s2: _T["a_c_mm_s2"].field() = 1.0
    effort: Annotated[Literal["quick", "normal", "thorough"], Field(description=_T["effort"].doc)] = "normal"
    max_work: _T["max_work"].field() = 3.0e7
    time_limit_s: _T["time_limit_s"].field() = 1800.0

    @model_validator(mode="after")
    def _distinct(self) -> "FlyTransferSpec":
        if abs(self.r1_au - self.r0_au) <= 1e-9 * self.r0_au:
            raise ValueError(f"r1_au = {self.r1_au!r} equals r0_au: a transfer needs r1 != r0")
        return self


class FlyArrivalSpec(ScenarioModel):
    """``[arrival]``: the target orbit of a 3-D transfer (from the circular ``r0_au`` orbit in the ecliptic).

    Parameters
    ----------
    a_au : float
        Semi-major axis [au], [0.05, 1000].
    e : float
        Eccentricity [-], [0, 0.95]; default 0.
    i_deg : float
        Inclination to the ecliptic [deg], [0, 180]; default 0.
    raan_deg : float
        Longitude of the ascending node [deg], [-360, 360]; default 0.
    argp_deg : float
        Argument of perihelion [deg], [-360, 360]; default 0.
    """

    a_au: _A["a_au"].field()
    e: _A["e"].field() = 0.0
    i_deg: _A["i_deg"].field() = 0.0
    raan_deg: _A["raan_deg"].field() = 0.0
    argp_deg: _A["argp_deg"].field() = 0.0

    def orbit(self):
        """The target orbit (SI).

        Returns
        -------
        Orbit
            :class:`esail.transfer.spatial.Orbit` of these elements.
        """
        from ..transfer.spatial.orbits import Orbit

        return Orbit(_A["a_au"].to_si(self.a_au), self.e, _A["i_deg"].to_si(self.i_deg),
                     _A["raan_deg"].to_si(self.raan_deg), _A["argp_deg"].to_si(self.argp_deg))


class FlySailSpec(AttitudeSailSpec):
    """``[sail]``: the attitude analysis's sail (a preset and/or its keys), with its tethers' inertia.

    Parameters
    ----------
    case : str or None
        An ATT Table 1 preset, att-sail-1 ... att-sail-5.
    N : int or None
        Number of tethers [-], even, in [4, 100000].
    L_km : float or None
        Tether length [km], (0, 1000].
    omega_rph : float or None
        Spin rate [rph], (0, 3600].
    V_kv : float or None
        Tether voltage [kV], (0, 1000], above V_w_kv (default 20).
    I_t_kg_m2 : float or None
        The hub's transverse moment of inertia [kg m^2], (0, 1e+15].
    lam : float or None
        The hub's lambda = (I_t - I_z)/I_t [-], [-1, 1).
    rho_kg_m : float or None
        Tether mass per unit length [kg/m], (0, 1].
    n_cm3 : float or None
        Solar-wind number density [cm^-3], (0, 1e+06].
    u_km_s : float or None
        Solar-wind speed [km/s], (0, 10000].
    V_w_kv : float or None
        Solar-wind electric potential [kV], [0, 1000] (default 1).
    tether_inertia : bool
        Add the tethers' own inertia to the hub's (default true: ATT's I_t = 1000 kg m^2 spins too
        slowly for the averaging, and the flight refuses it).
    """

    tether_inertia: Annotated[bool, Field(description="Add the tethers' inertia N rho L^3/3 (axial) and "
                                                      "/6 (transverse) to the hub's")] = True

    def build(self):
        """The sail this table describes, with its tethers' inertia when asked for.

        Returns
        -------
        SpinningSail
            The sail (SI).
        """
        from ..attitude.averaged import with_tether_inertia

        sail = super().build()
        return with_tether_inertia(sail) if self.tether_inertia else sail


class FlyLawSpec(ScenarioModel):
    """``[law]``: the steering law.

    Parameters
    ----------
    m_max : float
        Largest relative modulation [-], (0, 1); default 0.05.
    time_constant_days : float
        Time constant of the pointing error's decay [days], (0, 1000]; default 1.
    """

    m_max: _L["m_max"].field() = 0.05
    time_constant_days: _L["time_constant_days"].field() = 1.0


class FlyFlightSpec(ScenarioModel):
    """``[flight]``: coast and spin modes, tolerance and samples.

    Parameters
    ----------
    coast : str
        ``"hold"`` (default), ``"actuator"`` or ``"low-voltage"``.
    spin : str
        ``"held"`` (default: an ideal spin-rate actuator) or ``"free"``.
    coast_level : float
        sigma on the coasts with ``coast = "low-voltage"`` [-], (0, 1]; default 0.01.
    rtol : float
        Relative tolerance [-], [1e-13, 1e-6]; default 1e-9.
    num : int
        Output samples [-], [10, 1000001]; default 1001.
    window : float
        Half-width of the flight-time search over the ideal flight time [-], (0, 0.5]; default 0.1.
    """

    coast: Annotated[Literal["hold", "actuator", "low-voltage"], Field(description=_F["coast"].doc)] = "hold"
    spin: Annotated[Literal["held", "free"], Field(description=_F["spin"].doc)] = "held"
    coast_level: _F["coast_level"].field() = 0.01
    rtol: _F["rtol"].field() = 1e-9
    num: _F["num"].field() = 1001
    window: _F["window"].field() = 0.1


class FlyGuidanceSpec(ScenarioModel):
    """``[guidance]``: closing the loop on the trajectory.

    Parameters
    ----------
    method : str
        ``"none"``, ``"replan"`` (reshape the rest of the schedule, :func:`~esail.fly.guided_flight`)
        or ``"resolve"`` (re-solve the remaining minimum-time transfer, :func:`~esail.fly.resolved_flight`);
        default ``"resolve"``.
    replans : list of float
        When, as fractions of the ideal flight time, each in (0, 1) (the switches back to thrust
        are added); default [0.25, 0.5, 0.75, 0.9].
    """

    method: Annotated[Literal[GUIDANCE_METHODS], Field(description=_G["method"].doc)] = "resolve"
    replans: Annotated[list[float], Field(description="Re-plan times as fractions of the ideal flight time, "
                                                      "each in (0, 1)")] = [0.25, 0.5, 0.75, 0.9]

    @model_validator(mode="after")
    def _fractions(self) -> "FlyGuidanceSpec":
        if len(self.replans) > 100:
            raise ValueError(f"replans: {len(self.replans)} values; at most 100")
        for f in self.replans:
            if not (math.isfinite(f) and 0.0 < f < 1.0):
                raise ValueError(f"replans contains {f!r}: each must be in (0, 1)")
        return self


@register_scenario("fly")
class FlyScenario(ScenarioModel):
    """A transfer's optimal attitude flown by a spinning E-sail (``esail fly``).

    Parameters
    ----------
    analysis : str
        ``"fly"``.
    transfer : FlyTransferSpec
        The transfer flown.
    sail : FlySailSpec
        The sail.
    law : FlyLawSpec
        The steering law.
    flight : FlyFlightSpec
        Coast and spin modes, tolerance and samples.
    guidance : FlyGuidanceSpec or None
        Closing the loop on the trajectory, if asked for (planar transfers).
    arrival : FlyArrivalSpec or None
        A 3-D transfer's target orbit (solved by :func:`esail.transfer.spatial.min_time_transfer_3d`
        from the circular ``[transfer] r0_au`` orbit); ``[transfer] r1_au`` is then not given.
    """

    analysis: Literal["fly"]
    transfer: FlyTransferSpec = FlyTransferSpec()
    sail: FlySailSpec = FlySailSpec(case="att-sail-3")
    law: FlyLawSpec = FlyLawSpec()
    flight: FlyFlightSpec = FlyFlightSpec()
    guidance: FlyGuidanceSpec | None = None
    arrival: FlyArrivalSpec | None = None

    @model_validator(mode="after")
    def _one_target(self) -> "FlyScenario":
        if self.arrival is not None:
            if "r1_au" in self.transfer.model_fields_set:
                raise ValueError("transfer.r1_au: with [arrival] the target is that orbit; remove r1_au")
            if self.guidance is not None and self.guidance.method != "none":
                raise ValueError("guidance: re-plans and re-solves fly planar transfers only; remove [guidance] "
                                 "or [arrival]")
        return self
