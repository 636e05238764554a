"""Sweep targets of the equilibria analysis (``esail sweep``): ``aep-montecarlo`` and ``aep-closed-loop``.

``aep-montecarlo``: one random-wind run per point (AEP Sec. IV-C), its leg pressures drawn from the
point's generator, so ``[monte_carlo] samples = N`` is an N-run Monte Carlo with reproducible
seeds (and a grid over, e.g., V_max_kv repeats it for each value). ``aep-closed-loop``: one
constant-wind run (P/PD feedback, circular or elliptic problem) per point, for gain studies.
The parameters are the quantities of :mod:`.quantities` (the same ranges as the scenario files).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from ..constants import ECC_EARTH_MOON_BARYCENTRE, KM, MASS_RATIO_SUN_EARTH_MOON, YEAR
from ..params import Quantity
from ..solarwind import MODEL_NAMES
from ..sweep.targets import Target, register_target
from .montecarlo import OUTPUTS, random_wind_point
from .quantities import (AEP_QUANTITIES, CONTROL_QUANTITIES, PERTURBATION_QUANTITIES, PRESSURE_QUANTITIES,
                         RANDOM_WIND_QUANTITIES, SIMULATION_QUANTITIES)

__all__ = ["ClosedLoopSettings", "closed_loop_point"]

_SIM = SIMULATION_QUANTITIES
_AEP_PARAMS = {
    "rho_sun0": AEP_QUANTITIES["rho_sun0"], "a_c0_mm_s2": AEP_QUANTITIES["a_c0_mm_s2"], **CONTROL_QUANTITIES,
    "duration_years": _SIM["duration_years"], **PERTURBATION_QUANTITIES, "sample_days": _SIM["sample_days"],
    "lost_distance_km": _SIM["lost_distance_km"], "mass_ratio": AEP_QUANTITIES["mass_ratio"],
}
_P = PRESSURE_QUANTITIES

register_target(Target(
    "aep-montecarlo", random_wind_point,
    {
        **_AEP_PARAMS,
        **{k: RANDOM_WIND_QUANTITIES[k] for k in ("V0_kv", "V_max_kv", "p_mean_npa", "cap", "leg_days")},
        "pressure_model": replace(_P["model"], choices=tuple(n for n in MODEL_NAMES if n not in ("samples", "tabulated")),
                                  doc="pressure model (esail.solarwind; file models via esail equilibria)"),
        "convention": _P["convention"],
        "p_median_npa": _P["median_npa"], "p_sigma": _P["sigma"], "p_model_mean_npa": _P["mean_npa"],
        "p_std_npa": _P["std_npa"], "pressure_scale": _P["scale"],
    },
    OUTPUTS,
    "one random-solar-wind run near an L1-type AEP (AEP Sec. IV-C): distances, saturation, voltages",
    {"pressure_model": "empirical", "duration_years": 10.0, "leg_days": 1.0},
))


@dataclass(frozen=True, kw_only=True)
class ClosedLoopSettings:
    """The settings of one constant-wind closed-loop run (SI; the arguments of :func:`closed_loop_point`).

    Parameters
    ----------
    rho_sun0 : float or None
        Sun-AEP distance over 1 au [-]; None: the paper's 0.980521 (unless ``a_c0`` is given).
    a_c0 : float or None
        Characteristic acceleration of the AEP [m/s^2] (instead of ``rho_sun0``).
    k1, k2 : float
        Feedback gains of Eq. (22) [-, canonical units].
    duration : float
        Length of the run [s].
    model : str
        ``"circular"`` or ``"elliptic"``.
    eccentricity : float or None
        Elliptic model: eccentricity [-]; None: the Earth+Moon barycentre's.
    f0 : float
        Elliptic model: initial true anomaly [rad].
    feedforward : str
        Elliptic model: ``"yes"`` adds the nominal beta0 / r(f).
    dx, dy, dz : float
        Insertion position error [m].
    dvx, dvy, dvz : float
        Insertion velocity error [m/s].
    sample_interval : float or None
        Time between samples [s].
    lost_distance : float or None
        Radius of the neighbourhood [m].
    mass_ratio : float
        mu of the Sun-[Earth+Moon] problem [-].
    """

    rho_sun0: float | None = None
    a_c0: float | None = None
    k1: float = 5.0
    k2: float = 0.0
    duration: float = 50.0 * YEAR
    model: str = "circular"
    eccentricity: float | None = None
    f0: float = 0.0
    feedforward: str = "no"
    dx: float = 1000.0 * KM
    dy: float = 1000.0 * KM
    dz: float = 0.0
    dvx: float = 1.0
    dvy: float = 1.0
    dvz: float = 0.0
    sample_interval: float | None = None
    lost_distance: float | None = None
    mass_ratio: float = MASS_RATIO_SUN_EARTH_MOON


def closed_loop_point(**settings: Any) -> Any:
    """Sweep point function: one constant-wind closed-loop run (the target ``aep-closed-loop``).

    Parameters
    ----------
    **settings
        Fields of :class:`ClosedLoopSettings` (SI).

    Returns
    -------
    PointResult
        The outputs of a :class:`~esail.equilibria.ClosedLoopResult`; ``success`` False with
        status 1 when the run did not hold the point.
    """
    from ..sweep import PointResult
    from .closed_loop import simulate
    from .control import Feedback, Perturbation
    from .montecarlo import _aep

    s = ClosedLoopSettings(**settings)
    r = simulate(_aep(s.rho_sun0, s.a_c0, s.mass_ratio), Feedback(s.k1, s.k2), s.duration,
                 perturbation=Perturbation((s.dx, s.dy, s.dz), (s.dvx, s.dvy, s.dvz)), elliptic=s.model == "elliptic",
                 eccentricity=ECC_EARTH_MOON_BARYCENTRE if s.eccentricity is None else s.eccentricity, f0=s.f0,
                 feedforward=s.feedforward == "yes", sample_interval=s.sample_interval, lost_distance=s.lost_distance)
    out = {"max_distance": r.max_distance, "t_max_distance": r.t_max_distance, "mean_distance": r.mean_distance,
           "max_beta_variation": r.max_beta_variation, "final_distance": float(r.distance[-1]), "t_lost": r.t_lost}
    return PointResult(out, success=r.success, status=0 if r.success else 1, message="" if r.success else r.message)


register_target(Target(
    "aep-closed-loop", closed_loop_point,
    {
        **_AEP_PARAMS,
        "model": _SIM["model"],
        "eccentricity": _SIM["eccentricity"],
        "f0_deg": _SIM["f0_deg"],
        "feedforward": Quantity("feedforward", choices=("no", "yes"), doc="elliptic: nominal beta0 / r(f)"),
    },
    {"max_distance": "m, largest distance from the AEP", "t_max_distance": "s, when",
     "mean_distance": "m, time mean of the distance", "max_beta_variation": "-, max |beta - beta0| / beta0",
     "final_distance": "m, distance at the end", "t_lost": "s, when the point was lost (nan: held)"},
    "one constant-wind closed-loop run near an L1-type AEP (AEP Secs. IV-A/B): max distance, beta variation",
    {"model": "circular"},
))
