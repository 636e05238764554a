"""The inputs of the equilibria analysis, each declared once (:class:`esail.params.Quantity`).

The scenario fields (:mod:`.scenario`), the options of ``esail equilibria`` (:mod:`.cli`) and the
parameters of the sweep targets (:mod:`.targets`) are all made from these declarations, so each
range is written once. The key carries the unit of the scenario file and the command line; the
SI name is the argument of the library function. Counts (``runs``, ``seed``) are integers with
their own checks in :mod:`.scenario`. This module imports nothing heavy: ``esail`` imports it at
start-up to build the command's options.
"""

from __future__ import annotations

from ..constants import DAY, DEG, KM, KV, MM_S2, NPA, YEAR
from ..params import Quantity

__all__ = ["AEP_QUANTITIES", "CONTROL_QUANTITIES", "SIMULATION_QUANTITIES", "PERTURBATION_QUANTITIES",
           "RANDOM_WIND_QUANTITIES", "PRESSURE_QUANTITIES", "PRESSURE_MODELS"]

#: Every pressure model of :func:`esail.solarwind.pressure_model` (the file models only from a scenario or the command).
PRESSURE_MODELS = ("empirical", "sequence", "lognormal", "gamma", "samples", "tabulated")


def _q(key: str, si_name: str, factor: float, lo: float, hi: float, unit: str = "", doc: str = "",
       **kw: object) -> Quantity:
    return Quantity(si_name, factor, lo, hi, unit, doc=doc, key=key, **kw)


#: ``[aep]``: the equilibrium point.
AEP_QUANTITIES = {
    "a_c0_mm_s2": _q("a_c0_mm_s2", "a_c0", MM_S2, 0.0, 10.0, "mm/s^2", lo_open=True,
                     doc="Characteristic acceleration of the AEP (Eq. 12)"),
    "rho_sun0": _q("rho_sun0", "rho_sun0", 1.0, 0.3, 1.0, hi_open=True,
                   doc="Sun-AEP distance over 1 au (below the natural L1 point)"),
    "mass_ratio": _q("mass_ratio", "mass_ratio", 1.0, 0.0, 0.5, lo_open=True,
                     doc="Mass ratio mu of the Sun-[Earth+Moon] problem"),
}

#: ``[control]``: the feedback gains of AEP Eq. (22), canonical units.
CONTROL_QUANTITIES = {
    "k1": _q("k1", "k1", 1.0, 0.0, 1000.0, doc="Proportional gain of Eq. (22) (canonical units)"),
    "k2": _q("k2", "k2", 1.0, 0.0, 1000.0, doc="Derivative gain of Eq. (22) (canonical units)"),
}

#: ``[simulation]``: the length of a run and the dynamical model.
SIMULATION_QUANTITIES = {
    "duration_years": _q("duration_years", "duration", YEAR, 0.0, 1000.0, "years", lo_open=True,
                         doc="Length of a run"),
    "model": Quantity("model", choices=("circular", "elliptic"), key="model", doc="Dynamical model"),
    "eccentricity": _q("eccentricity", "eccentricity", 1.0, 0.0, 0.9,
                       doc="Elliptic model: eccentricity of the Earth+Moon orbit"),
    "f0_deg": _q("f0_deg", "f0", DEG, -3600.0, 3600.0, "deg", doc="Elliptic model: initial true anomaly"),
    "sample_days": _q("sample_days", "sample_interval", DAY, 0.0, 3650.0, "days", lo_open=True,
                      doc="Time between samples"),
    "lost_distance_km": _q("lost_distance_km", "lost_distance", KM, 0.0, 7.5e7, "km", lo_open=True,
                           doc="Radius of the neighbourhood of the AEP beyond which the point is lost"),
}

#: ``[perturbation]``: the insertion error along the synodic axes (AEP Eq. 28 by default).
PERTURBATION_QUANTITIES = {
    **{f"d{c}_km": _q(f"d{c}_km", f"d{c}", KM, -1e6, 1e6, "km", doc=f"Insertion error along {c}")
       for c in "xyz"},
    **{f"dv{c}_m_s": _q(f"dv{c}_m_s", f"dv{c}", 1.0, -1e4, 1e4, "m/s", doc=f"Insertion velocity error along {c}")
       for c in "xyz"},
}

#: ``[random_wind]``: the leg-wise voltage law (AEP Eqs. 24-27).
RANDOM_WIND_QUANTITIES = {
    "V0_kv": _q("V0_kv", "V0", KV, 0.0, 1000.0, "kV", lo_open=True, doc="Nominal grid voltage V0 (Eq. 24)"),
    "V_max_kv": _q("V_max_kv", "V_max", KV, 0.0, 1000.0, "kV", lo_open=True,
                   doc="Largest grid voltage V_max (Eq. 25), at least V0"),
    "p_mean_npa": _q("p_mean_npa", "p_mean", NPA, 0.0, 1000.0, "nPa", lo_open=True,
                     doc="Mean pressure of Eq. (24)"),
    "leg_days": _q("leg_days", "leg", DAY, 0.0, 36525.0, "days", lo_open=True,
                   doc="Leg length (at most 1e6 legs in a run)"),
    "cap": Quantity("cap", choices=("total", "feedforward"), key="cap",
                    doc="What V_max caps: the total voltage or the feedforward part only"),
}

#: ``[random_wind.pressure]``: the pressure model and its options (SI names as in the sweep target).
PRESSURE_QUANTITIES = {
    "model": Quantity("pressure_model", choices=PRESSURE_MODELS, key="model", doc="Pressure model"),
    "convention": Quantity("convention", choices=("omni", "protons"), key="convention",
                           doc="Pressure convention of the named model"),
    "median_npa": _q("median_npa", "p_median", NPA, 0.0, 1000.0, "nPa", lo_open=True,
                     doc="Lognormal model: median pressure"),
    "sigma": _q("sigma", "p_sigma", 1.0, 0.0, 5.0, lo_open=True, doc="Lognormal model: sigma of ln p"),
    "mean_npa": _q("mean_npa", "p_model_mean", NPA, 0.0, 1000.0, "nPa", lo_open=True, doc="Gamma model: mean pressure"),
    "std_npa": _q("std_npa", "p_std", NPA, 0.0, 1000.0, "nPa", lo_open=True,
                  doc="Gamma model: standard deviation of the pressure"),
    "scale": _q("scale", "pressure_scale", 1.0, 0.0, 100.0, lo_open=True, doc="Factor on the drawn pressures"),
}
