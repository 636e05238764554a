"""Sweep targets of the AEP analysis (``esail sweep``): ``aep-montecarlo`` and ``aep-closed-loop``.

``aep-montecarlo``: one random-wind run per point (AEP Sec. IV-C), its leg pressures drawn from the
point's generator, so ``[monte_carlo] samples = N`` is an N-run Monte Carlo with reproducible
seeds (and a grid over, e.g., V_max_kv repeats it for each value). ``aep-closed-loop``: one
constant-wind run (P/PD feedback, circular or elliptic problem) per point, for gain studies.
"""

from __future__ import annotations

from typing import Any

from ..constants import DAY, DEG, KM, KV, MASS_RATIO_SUN_EARTH_MOON, MM_S2, NPA, YEAR
from ..solarwind import MODEL_NAMES
from ..sweep.targets import Param, Target, register_target
from .montecarlo import OUTPUTS, random_wind_point

__all__ = ["closed_loop_point"]

_AEP_PARAMS = {
    "rho_sun0": Param("rho_sun0", 1.0, 0.3, 1.0, "", doc="Sun-AEP distance over 1 au (below L1)"),
    "a_c0_mm_s2": Param("a_c0", MM_S2, 0.0, 10.0, "mm/s^2", lo_open=True, doc="characteristic acceleration (Eq. 12)"),
    "k1": Param("k1", 1.0, 0.0, 1000.0, "", doc="proportional gain (Eq. 22)"),
    "k2": Param("k2", 1.0, 0.0, 1000.0, "", doc="derivative gain (Eq. 22)"),
    "duration_years": Param("duration", YEAR, 0.0, 1000.0, "years", lo_open=True),
    "dx_km": Param("dx", KM, -1e6, 1e6, "km"), "dy_km": Param("dy", KM, -1e6, 1e6, "km"),
    "dz_km": Param("dz", KM, -1e6, 1e6, "km"),
    "dvx_m_s": Param("dvx", 1.0, -1e4, 1e4, "m/s"), "dvy_m_s": Param("dvy", 1.0, -1e4, 1e4, "m/s"),
    "dvz_m_s": Param("dvz", 1.0, -1e4, 1e4, "m/s"),
    "sample_days": Param("sample_interval", DAY, 0.0, 3650.0, "days", lo_open=True),
    "lost_distance_km": Param("lost_distance", KM, 0.0, 7.5e7, "km", lo_open=True),
    "mass_ratio": Param("mass_ratio", 1.0, 0.0, 0.5, "", lo_open=True),
}

register_target(Target(
    "aep-montecarlo", random_wind_point,
    {
        **_AEP_PARAMS,
        "V0_kv": Param("V0", KV, 0.0, 1000.0, "kV", lo_open=True, doc="nominal voltage (Eq. 24)"),
        "V_max_kv": Param("V_max", KV, 0.0, 1000.0, "kV", lo_open=True, doc="largest voltage (Eq. 25)"),
        "p_mean_npa": Param("p_mean", NPA, 0.0, 1000.0, "nPa", lo_open=True, doc="mean pressure of Eq. (24)"),
        "cap": Param("cap", choices=("total", "feedforward"), doc="what the V_max cap applies to"),
        "leg_days": Param("leg", DAY, 0.0, 36525.0, "days", lo_open=True),
        "pressure_model": Param("pressure_model", choices=tuple(n for n in MODEL_NAMES if n not in ("samples", "tabulated")),
                                doc="pressure model (esail.solarwind; file models via esail aep)"),
        "convention": Param("convention", choices=("omni", "protons")),
        "p_median_npa": Param("p_median", NPA, 0.0, 1000.0, "nPa", lo_open=True),
        "p_sigma": Param("p_sigma", 1.0, 0.0, 5.0, "", lo_open=True),
        "p_model_mean_npa": Param("p_model_mean", NPA, 0.0, 1000.0, "nPa", lo_open=True),
        "p_std_npa": Param("p_std", NPA, 0.0, 1000.0, "nPa", lo_open=True),
        "pressure_scale": Param("pressure_scale", 1.0, 0.0, 100.0, "", lo_open=True),
    },
    OUTPUTS,
    "one random-solar-wind run near an L1-type AEP (AEP Sec. IV-C): distances, saturation, voltages",
    {"pressure_model": "empirical", "duration_years": 10.0, "leg_days": 1.0},
))


def closed_loop_point(rho_sun0: float | None = None, a_c0: float | None = None, k1: float = 5.0, k2: float = 0.0,
                      duration: float = 50.0 * YEAR, model: str = "circular", eccentricity: float | None = None,
                      f0: float = 0.0, feedforward: str = "no", dx: float = 1000.0 * KM, dy: float = 1000.0 * KM,
                      dz: float = 0.0, dvx: float = 1.0, dvy: float = 1.0, dvz: float = 0.0,
                      sample_interval: float | None = None, lost_distance: float | None = None,
                      mass_ratio: float = MASS_RATIO_SUN_EARTH_MOON) -> Any:
    """One constant-wind closed-loop run (SI arguments); the outputs of a :class:`ClosedLoopResult`."""
    from ..constants import ECC_EARTH_MOON_BARYCENTRE
    from ..sweep import PointResult
    from .control import Feedback, Perturbation
    from .montecarlo import _aep
    from .closed_loop import simulate

    r = simulate(_aep(rho_sun0, a_c0, mass_ratio), Feedback(k1, k2), duration,
                 perturbation=Perturbation((dx, dy, dz), (dvx, dvy, dvz)), elliptic=model == "elliptic",
                 eccentricity=ECC_EARTH_MOON_BARYCENTRE if eccentricity is None else eccentricity, f0=f0,
                 feedforward=feedforward == "yes", sample_interval=sample_interval, lost_distance=lost_distance)
    out = {"max_distance": r.max_distance, "t_max_distance": r.t_max_distance, "mean_distance": r.mean_distance,
           "max_beta_variation": r.max_beta_variation, "final_distance": float(r.distance[-1]), "t_lost": r.t_lost}
    return PointResult(out, success=r.success, status=0 if r.success else 1, message="" if r.success else r.message)


register_target(Target(
    "aep-closed-loop", closed_loop_point,
    {
        **_AEP_PARAMS,
        "model": Param("model", choices=("circular", "elliptic")),
        "eccentricity": Param("eccentricity", 1.0, 0.0, 0.9, ""),
        "f0_deg": Param("f0", DEG, -3600.0, 3600.0, "deg"),
        "feedforward": Param("feedforward", choices=("no", "yes"), doc="elliptic: nominal beta0 / r(f)"),
    },
    {"max_distance": "m, largest distance from the AEP", "t_max_distance": "s, when",
     "mean_distance": "m, time mean of the distance", "max_beta_variation": "-, max |beta - beta0| / beta0",
     "final_distance": "m, distance at the end", "t_lost": "s, when the point was lost (nan: held)"},
    "one constant-wind closed-loop run near an L1-type AEP (AEP Secs. IV-A/B): max distance, beta variation",
    {"model": "circular"},
))
