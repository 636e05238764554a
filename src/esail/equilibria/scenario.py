"""Scenario files of the equilibria analysis (``analysis = "equilibria"``; the older name ``"aep"``
is accepted): deterministic runs, random-wind runs and Monte Carlo cases.

Every number field is made from its declaration in :mod:`.quantities` (one range per quantity).

```toml
analysis = "equilibria"
[aep]
a_c0_mm_s2 = 0.3               # or rho_sun0 = 0.980521 (Sun distance over 1 au)
[control]
k1 = 5.0
k2 = 0.0
[simulation]
duration_years = 50.0
model = "circular"             # or "elliptic" (pulsating frame; eccentricity, f0_deg, feedforward)
[perturbation]                 # insertion error, AEP Eq. (28) by default
dx_km = 1000.0
dvx_m_s = 1.0
[random_wind]                  # leg-wise random pressure (Eqs. 24-27): one run, or a Monte Carlo with [monte_carlo]
V0_kv = 25.0
V_max_kv = 80.0
leg_days = 1.0
[random_wind.pressure]
model = "empirical"            # sequence | lognormal | gamma | samples | tabulated
[monte_carlo]
runs = 100
seed = 0
```
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, model_validator

from ..constants import DAY, DEG, ECC_EARTH_MOON_BARYCENTRE, KM, KV, MASS_RATIO_SUN_EARTH_MOON, MM_S2, NPA, YEAR
from ..scenario import ScenarioModel, register_scenario
from .quantities import (AEP_QUANTITIES as _A, CONTROL_QUANTITIES as _K, PERTURBATION_QUANTITIES as _D,
                         PRESSURE_QUANTITIES as _P, RANDOM_WIND_QUANTITIES as _W, SIMULATION_QUANTITIES as _S)

__all__ = ["AepSpec", "ControlSpec", "SimulationSpec", "PerturbationSpec", "PressureSpec", "RandomWindSpec",
           "MonteCarloRunSpec", "EquilibriaScenario", "EquilibriaPlan"]


def _int_range(lo: int, hi: int) -> Any:
    def check(v: int) -> int:
        if not lo <= v <= hi:
            raise ValueError(f"outside the valid range [{lo}, {hi}]")
        return v

    return Annotated[int, AfterValidator(check)]


class AepSpec(ScenarioModel):
    """``[aep]``: the equilibrium point, by its characteristic acceleration (up to 10 mm/s^2, an AEP
    at 0.36 au) or its Sun distance (from 0.3 au to the natural L1 point); give exactly one.

    Parameters
    ----------
    a_c0_mm_s2 : float or None
        Characteristic acceleration of the AEP (Eq. 12) [mm/s^2], (0, 10].
    rho_sun0 : float or None
        Sun-AEP distance over 1 au [-], [0.3, 1) and below the natural L1 point.
    mass_ratio : float
        mu of the Sun-[Earth+Moon] problem [-], (0, 0.5].
    """

    a_c0_mm_s2: _A["a_c0_mm_s2"].field() | None = None
    rho_sun0: _A["rho_sun0"].field() | None = None
    mass_ratio: _A["mass_ratio"].field() = MASS_RATIO_SUN_EARTH_MOON

    @model_validator(mode="after")
    def _one(self) -> "AepSpec":
        if (self.a_c0_mm_s2 is None) == (self.rho_sun0 is None):
            raise ValueError("give exactly one of a_c0_mm_s2 and rho_sun0")
        if self.rho_sun0 is not None:
            from .design import natural_l1_distance

            l1 = natural_l1_distance(self.mass_ratio)
            if self.rho_sun0 >= l1:
                raise ValueError(f"rho_sun0 = {self.rho_sun0!r}: outside the valid range (0, {l1:.9f}) "
                                 "(below the natural L1 point: beyond it the AEP needs a thrust towards the Sun)")
        return self


class ControlSpec(ScenarioModel):
    """``[control]``: feedback gains of AEP Eq. (22), canonical units.

    Parameters
    ----------
    k1 : float
        Proportional gain [-], [0, 1000].
    k2 : float
        Derivative gain [-], [0, 1000]; 0 is P control.
    """

    k1: _K["k1"].field() = 5.0
    k2: _K["k2"].field() = 0.0


class SimulationSpec(ScenarioModel):
    """``[simulation]``: length of the run and the dynamical model.

    Parameters
    ----------
    duration_years : float
        Length of a run [years], (0, 1000].
    model : str
        ``"circular"`` or ``"elliptic"`` (the pulsating frame).
    eccentricity : float
        Elliptic model: eccentricity of the Earth+Moon orbit [-], [0, 0.9].
    f0_deg : float
        Elliptic model: initial true anomaly [deg], [-3600, 3600].
    feedforward : bool
        Elliptic model only: add the nominal beta0 / r(f) of the pulsating AEP.
    spatial : bool or None
        3-D motion; None: when the perturbation has out-of-plane parts.
    sample_days : float or None
        Time between samples [days], (0, 3650]; None: one day.
    lost_distance_km : float or None
        Radius of the neighbourhood of the AEP [km], (0, 7.5e+07]; None: a quarter of the
        Earth-AEP distance.
    """

    duration_years: _S["duration_years"].field() = 50.0
    model: Literal[_S["model"].choices] = "circular"
    eccentricity: _S["eccentricity"].field() = ECC_EARTH_MOON_BARYCENTRE
    f0_deg: _S["f0_deg"].field() = 0.0
    feedforward: bool = False
    spatial: bool | None = None
    sample_days: _S["sample_days"].field() | None = None
    lost_distance_km: _S["lost_distance_km"].field() | None = None

    @model_validator(mode="after")
    def _elliptic_only(self) -> "SimulationSpec":
        if self.model == "circular" and self.feedforward:
            raise ValueError("feedforward = true: only for model = \"elliptic\"")
        return self


class PerturbationSpec(ScenarioModel):
    """``[perturbation]``: insertion error along the synodic axes (AEP Eq. 28 by default).

    Parameters
    ----------
    dx_km, dy_km, dz_km : float
        Position error [km], each in [-1e+06, 1e+06].
    dvx_m_s, dvy_m_s, dvz_m_s : float
        Velocity error [m/s], each in [-10000, 10000].
    """

    dx_km: _D["dx_km"].field() = 1000.0
    dy_km: _D["dy_km"].field() = 1000.0
    dz_km: _D["dz_km"].field() = 0.0
    dvx_m_s: _D["dvx_m_s"].field() = 1.0
    dvy_m_s: _D["dvy_m_s"].field() = 1.0
    dvz_m_s: _D["dvz_m_s"].field() = 0.0


class PressureSpec(ScenarioModel):
    """``[random_wind.pressure]``: the pressure model (:func:`esail.solarwind.pressure_model`).

    Parameters
    ----------
    model : str
        empirical, sequence, lognormal, gamma, samples or tabulated.
    convention : str
        ``"omni"`` or ``"protons"``.
    median_npa : float or None
        Lognormal model: median pressure [nPa], (0, 1000].
    sigma : float or None
        Lognormal model: sigma of ln p [-], (0, 5].
    mean_npa : float or None
        Gamma model: mean pressure [nPa], (0, 1000].
    std_npa : float or None
        Gamma model: standard deviation [nPa], (0, 1000].
    path : str or None
        File of the samples / tabulated models (pressures in nPa), relative to the scenario file.
    scale : float
        Factor on the drawn pressures [-], (0, 100].
    """

    model: Literal[_P["model"].choices] = "empirical"
    convention: Literal[_P["convention"].choices] = "omni"
    median_npa: _P["median_npa"].field() | None = None
    sigma: _P["sigma"].field() | None = None
    mean_npa: _P["mean_npa"].field() | None = None
    std_npa: _P["std_npa"].field() | None = None
    path: str | None = None
    scale: _P["scale"].field() = 1.0

    @model_validator(mode="after")
    def _fit(self) -> "PressureSpec":
        allowed = {"lognormal": ("median_npa", "sigma"), "gamma": ("mean_npa", "std_npa"),
                   "samples": ("path",), "tabulated": ("path",)}.get(self.model, ())
        for k in ("median_npa", "sigma", "mean_npa", "std_npa", "path"):
            if getattr(self, k) is not None and k not in allowed:
                raise ValueError(f"{k} is not an option of pressure model {self.model!r} "
                                 f"(its options: {', '.join(allowed) or 'none'})")
        if self.model in ("samples", "tabulated") and self.path is None:
            raise ValueError(f"pressure model {self.model!r} needs path = \"FILE\" (pressures in nPa)")
        return self

    def options(self, base: str | None = None) -> dict[str, Any]:
        """Options of :func:`esail.solarwind.pressure_model` (SI).

        Parameters
        ----------
        base : str, optional
            Directory against which a relative ``path`` is taken.

        Returns
        -------
        dict
            convention, median, sigma, mean, std [Pa], path and scale.
        """
        from pathlib import Path

        path = None
        if self.path is not None:
            path = Path(self.path)
            if not path.is_absolute() and base is not None:
                path = Path(base) / path
            path = str(path)
        return {"convention": self.convention, "median": None if self.median_npa is None else self.median_npa * NPA,
                "sigma": self.sigma, "mean": None if self.mean_npa is None else self.mean_npa * NPA,
                "std": None if self.std_npa is None else self.std_npa * NPA, "path": path, "scale": self.scale}


class RandomWindSpec(ScenarioModel):
    """``[random_wind]``: leg-wise voltage law under a random pressure (AEP Eqs. 24-27).

    Parameters
    ----------
    V0_kv : float
        Nominal grid voltage [kV], (0, 1000].
    V_max_kv : float
        Largest grid voltage [kV], (0, 1000] and at least V0_kv.
    p_mean_npa : float
        Mean pressure of Eq. (24) [nPa], (0, 1000].
    leg_days : float
        Leg length [days], (0, 36525], at most 1e6 legs in a run.
    cap : str
        What V_max caps: ``"total"`` or ``"feedforward"``.
    pressure : PressureSpec
        The pressure model.
    """

    V0_kv: _W["V0_kv"].field() = 25.0
    V_max_kv: _W["V_max_kv"].field() = 80.0
    p_mean_npa: _W["p_mean_npa"].field() = 2.0
    leg_days: _W["leg_days"].field() = 1.0   # and at most 1e6 legs in a run
    cap: Literal[_W["cap"].choices] = "total"
    pressure: PressureSpec = PressureSpec()

    @model_validator(mode="after")
    def _vmax(self) -> "RandomWindSpec":
        if self.V_max_kv < self.V0_kv:
            raise ValueError(f"V_max_kv = {self.V_max_kv!r}: must be >= V0_kv = {self.V0_kv!r} "
                             f"(valid range [{self.V0_kv:g}, 1000] kV)")
        return self


class MonteCarloRunSpec(ScenarioModel):
    """``[monte_carlo]``: number of runs and seed (run i uses the i-th child of SeedSequence(seed)).

    Parameters
    ----------
    runs : int
        Number of runs [-], [1, 100000000].
    seed : int
        Seed [-], [0, 2^63 - 1].
    """

    runs: _int_range(1, 100_000_000) = 100
    seed: _int_range(0, 2**63 - 1) = 0


@dataclass(frozen=True)
class EquilibriaPlan:
    """What a scenario asks for, in SI objects (see :meth:`EquilibriaScenario.plan`).

    Parameters
    ----------
    aep : Aep
        The equilibrium point.
    feedback : Feedback
        The gains.
    perturbation : Perturbation
        The insertion error.
    duration : float
        Length of a run [s].
    elliptic : bool
        The elliptic problem.
    eccentricity : float
        Its eccentricity [-].
    f0 : float
        Its initial true anomaly [rad].
    feedforward : bool
        Its feedforward of the pulsating AEP.
    spatial : bool or None
        3-D motion (None: from the perturbation).
    sample_interval : float or None
        Time between samples [s].
    lost_distance : float or None
        Radius of the neighbourhood [m].
    law : VoltageLaw or None
        The voltage law of a random-wind run (None: constant wind).
    leg : float or None
        Leg length [s].
    pressure : str or None
        The pressure model's name.
    pressure_options : dict or None
        Its options (SI).
    runs : int or None
        Monte Carlo runs (None: one run).
    seed : int or None
        The Monte Carlo's seed.
    """

    aep: Any
    feedback: Any
    perturbation: Any
    duration: float
    elliptic: bool
    eccentricity: float
    f0: float
    feedforward: bool
    spatial: bool | None
    sample_interval: float | None
    lost_distance: float | None
    law: Any = None
    leg: float | None = None
    pressure: str | None = None
    pressure_options: dict | None = None
    runs: int | None = None
    seed: int | None = None

    @property
    def kind(self) -> str:
        """``"montecarlo"``, ``"random"`` (one random-wind run) or ``"deterministic"``."""
        return "montecarlo" if self.runs is not None else ("random" if self.law is not None else "deterministic")


@register_scenario("equilibria")
class EquilibriaScenario(ScenarioModel):
    """An L1-type AEP analysis (``esail equilibria``): a deterministic run, a random-wind run or a Monte Carlo.

    Parameters
    ----------
    analysis : str
        ``"equilibria"`` (a file may say ``"aep"``).
    aep : AepSpec
        The equilibrium point.
    control : ControlSpec
        The gains.
    simulation : SimulationSpec
        Length and model of a run.
    perturbation : PerturbationSpec
        The insertion error.
    random_wind : RandomWindSpec or None
        A random solar wind (None: constant wind).
    monte_carlo : MonteCarloRunSpec or None
        A Monte Carlo over the pressure (needs ``random_wind``).
    """

    analysis: Literal["equilibria"]
    aep: AepSpec
    control: ControlSpec = ControlSpec()
    simulation: SimulationSpec = SimulationSpec()
    perturbation: PerturbationSpec = PerturbationSpec()
    random_wind: RandomWindSpec | None = None
    monte_carlo: MonteCarloRunSpec | None = None

    @model_validator(mode="after")
    def _consistent(self) -> "EquilibriaScenario":
        if self.monte_carlo is not None and self.random_wind is None:
            raise ValueError("[monte_carlo] needs [random_wind] (a Monte Carlo over the pressure)")
        if self.random_wind is not None and self.simulation.model != "circular":
            raise ValueError("[random_wind] is implemented for simulation.model = \"circular\" only")
        return self

    def plan(self, base: str | None = None) -> EquilibriaPlan:
        """The SI objects of the scenario.

        Parameters
        ----------
        base : str, optional
            Directory against which a relative pressure-file path is taken.

        Returns
        -------
        EquilibriaPlan
            The equilibrium point, gains, perturbation and run settings.
        """
        from .control import Feedback, Perturbation, VoltageLaw
        from .design import aep_at_distance, aep_for_acceleration

        a = self.aep
        aep = (aep_for_acceleration(a.a_c0_mm_s2 * MM_S2, a.mass_ratio) if a.a_c0_mm_s2 is not None
               else aep_at_distance(a.rho_sun0, a.mass_ratio))
        p = self.perturbation
        pert = Perturbation((p.dx_km * KM, p.dy_km * KM, p.dz_km * KM), (p.dvx_m_s, p.dvy_m_s, p.dvz_m_s))
        s = self.simulation
        kw: dict[str, Any] = {}
        if self.random_wind is not None:
            w = self.random_wind
            kw.update(law=VoltageLaw(w.V0_kv * KV, w.V_max_kv * KV, w.p_mean_npa * NPA, w.cap), leg=w.leg_days * DAY,
                      pressure=w.pressure.model, pressure_options=w.pressure.options(base))
        if self.monte_carlo is not None:
            kw.update(runs=self.monte_carlo.runs, seed=self.monte_carlo.seed)
        return EquilibriaPlan(aep, Feedback(self.control.k1, self.control.k2), pert, s.duration_years * YEAR,
                       s.model == "elliptic", s.eccentricity, s.f0_deg * DEG, s.feedforward, s.spatial,
                       None if s.sample_days is None else s.sample_days * DAY,
                       None if s.lost_distance_km is None else s.lost_distance_km * KM, **kw)
