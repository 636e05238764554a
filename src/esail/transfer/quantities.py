"""The inputs of a transfer, each declared once (:class:`esail.params.Quantity`).

The ``[transfer]`` scenario fields, the ``esail transfer`` options and the ``transfer`` sweep
target's parameters are made from :data:`QUANTITIES`; the ``[departure]`` and ``[arrival]``
fields of a 3-D transfer and the ``transfer3d`` sweep target's parameters from
:data:`SPATIAL_QUANTITIES`. This module imports no pydantic (nor numpy), so the command starts
quickly.
"""

from __future__ import annotations

from dataclasses import replace

from ..constants import AU, DEG, KM
from ..params import A_C_MM_S2, Quantity

__all__ = ["QUANTITIES", "SPATIAL_QUANTITIES", "SWEEP_3D_QUANTITIES", "BODY_QUANTITIES", "BODY_TEXT", "MODELS", "MODELS_3D", "EFFORTS",
           "PLANETS", "ORBIT_KEYS", "ESCAPE_KEYS"]

MODELS = ("refined", "circle", "classical")
#: The 3-D solver also takes the ideal photon sail and the purely radial thrust.
MODELS_3D = MODELS + ("photon", "radial")
EFFORTS = ("quick", "normal", "thorough")
#: The planets of :data:`esail.transfer.spatial.orbits.PLANET_ELEMENTS` (tested to agree).
PLANETS = ("mercury", "venus", "earth", "mars")

#: The inputs of a transfer, each declared once: the scenario fields, the ``esail transfer``
#: options and the ``transfer`` sweep target's parameters are generated from these.
QUANTITIES: dict[str, Quantity] = {q.key: q for q in (
    Quantity("r0", AU, 0.05, 100.0, "au", key="r0_au", doc="Initial circular orbit radius"),
    Quantity("r1", AU, 0.05, 100.0, "au", key="r1_au", doc="Final circular orbit radius (!= r0)"),
    A_C_MM_S2,
    Quantity("model", choices=MODELS, key="model",
             doc="Thrust model: refined (= circle, the analytical optimal law) or classical"),
    # MT Eq. (3): the cone angle itself is limited, so any limit below 90 deg is a valid model
    Quantity("alpha_max", DEG, 0.0, 90.0, "deg", lo_open=True, hi_open=True, key="alpha_max_deg",
             doc="Classical model: largest cone angle"),
    Quantity("theta1", DEG, -1e6, 1e6, "deg", key="theta1_deg",
             doc="Fixed final polar angle, modulo 360 (omit: free)"),
    Quantity("effort", choices=EFFORTS, key="effort",
             doc="Search effort: stop at the first verified extremal, the default, or try every start"),
    # the search's budget counts work (integration steps), so it is the same search on every machine
    Quantity("max_work", 1.0, 0.0, 1e12, "work units", lo_open=True, key="max_work",
             doc="Budget of the search in work units (integration steps)"),
    # only an outer guard: a search cut short by it is reported with its own status
    Quantity("time_limit", 1.0, 0.0, 86400.0, "s", lo_open=True, key="time_limit_s",
             doc="Outer wall-clock guard of the search"),
)}

#: The keys of a 3-D transfer: the model (with photon and radial), the orbit elements of
#: ``[departure]`` and ``[arrival]`` (ranges as :class:`esail.transfer.spatial.Orbit` checks them)
#: and the escape goal of ``[arrival]`` (as :class:`esail.transfer.spatial.EscapeGoal`).
SPATIAL_QUANTITIES: dict[str, Quantity] = {q.key: q for q in (
    # the 3-D solver's range (esail.transfer.spatial.min_time_transfer_3d: a_c <= 0.01 m/s^2)
    replace(A_C_MM_S2, hi=10.0),
    Quantity("model", choices=MODELS_3D, key="model",
             doc="Thrust model: refined (= circle, the analytical optimal law) or classical; "
                 "3-D transfers also photon (ideal solar sail) and radial"),
    Quantity("planet", choices=PLANETS, key="planet",
             doc="The planet's J2000 mean orbit (Standish & Williams), instead of the elements"),
    Quantity("a", AU, 0.05, 1000.0, "au", key="a_au", doc="Semi-major axis"),
    # an ellipse: a hyperbola has no period and no orbit to arrive on (the message says so)
    Quantity("e", 1.0, 0.0, 0.95, key="e", doc="Eccentricity (an ellipse); default 0"),
    Quantity("i", DEG, 0.0, 180.0, "deg", key="i_deg", doc="Inclination to the ecliptic of J2000; default 0"),
    Quantity("raan", DEG, -360.0, 360.0, "deg", key="raan_deg", doc="Longitude of the ascending node; default 0"),
    Quantity("argp", DEG, -360.0, 360.0, "deg", key="argp_deg", doc="Argument of perihelion; default 0"),
    Quantity("nu", DEG, -360.0, 360.0, "deg", key="nu_deg",
             doc="Fixed true anomaly at this end of the transfer (omit: the phase is free)"),
    Quantity("radius", AU, 0.1, 1.0e4, "au", lo_open=True, key="escape_radius_au",
             doc="Escape: the solar distance to reach (beyond the departure orbit), in any direction"),
    Quantity("min_radius", AU, 0.01, 1.0e4, "au", lo_open=True, hi_open=True, key="min_radius_au",
             doc="Escape: the smallest solar distance allowed on the way (inside the departure orbit; "
                 "omit: no bound)"),
    Quantity("speed", KM, 0.0, 1000.0, "km/s", lo_open=True, key="speed_km_s",
             doc="Escape: the speed at the escape radius (omit: free)"),
)}

#: The numeric keys of a transfer between real bodies on real dates (:mod:`esail.bodies`):
#: ``[departure]`` ``v_inf_km_s``, ``[arrival]`` ``mean_anomaly_deg`` (a small body from elements,
#: with the orbit keys above) and ``[window]`` ``dates``.
BODY_QUANTITIES: dict[str, Quantity] = {q.key: q for q in (
    # esail.transfer.spatial.HyperbolicDeparture: [0, 10 km/s], the direction optimised
    Quantity("v_inf", KM, 0.0, 10.0, "km/s", key="v_inf_km_s",
             doc="Hyperbolic excess speed leaving the departure body (direction optimised); default 0"),
    Quantity("mean_anomaly", DEG, -360.0, 360.0, "deg", key="mean_anomaly_deg",
             doc="Small body from elements: mean anomaly at the elements' epoch"),
    Quantity("dates", 1.0, 2.0, 100000.0, key="dates", integer=True,
             doc="Window: departure dates scanned, evenly spaced from start to end"),
)}

#: The text and switch keys of a body transfer, each with its meaning (the scenario reference shows it).
BODY_TEXT: dict[str, str] = {
    "body": "A body of the ephemeris (mercury, venus, earth, mars, jupiter, ...) or a shipped small body "
            "(bennu, apophis, ryugu); see esail.bodies.body_names",
    "date": "Departure date, ISO 8601 (a bare date or time is UTC; '... TDB' names the scale), "
            "within the ephemeris 1899-07-29 .. 2053-10-09",
    "epoch": "Small body from elements: the elements' epoch, ISO 8601 (bare: UTC; '... TDB' names the scale)",
    "name": "Small body from elements: its name in messages and files",
    "source": "Small body from elements: where the elements come from (catalogue, solution, date)",
    "flyby": "Arrival: match the position only (true) or position and velocity (false: rendezvous)",
    "start": "Window: the first departure date, ISO 8601 (bare: UTC)",
    "end": "Window: the last departure date, ISO 8601 (bare: UTC), after start",
    "photon": "Window: also scan an ideal photon sail of the same a_c, beside the E-sail",
    "refine": "Window: refine the best departure date by a 1-D search between its neighbours",
}

#: The element keys of an orbit table, and the escape keys of ``[arrival]``.
ORBIT_KEYS = ("a_au", "e", "i_deg", "raan_deg", "argp_deg")
ESCAPE_KEYS = ("escape_radius_au", "min_radius_au", "speed_km_s")


def _end(key: str, new_key: str, doc: str) -> Quantity:
    """An orbit quantity of one end of a swept transfer: the same range, its own key and SI name."""
    return replace(SPATIAL_QUANTITIES[key], si_name=new_key.split("_")[0], key=new_key, doc=doc)


#: The ``transfer3d`` sweep target's parameters: the departure orbit lies in the reference plane
#: with its perihelion on the x axis; the arrival orbit's elements are relative to it (only the
#: relative geometry matters when both phases are free).
SWEEP_3D_QUANTITIES: dict[str, Quantity] = {q.key: q for q in (
    _end("a_au", "a0_au", "Departure orbit: semi-major axis"),
    _end("e", "e0", "Departure orbit: eccentricity"),
    _end("a_au", "a1_au", "Arrival orbit: semi-major axis"),
    _end("e", "e1", "Arrival orbit: eccentricity"),
    _end("i_deg", "i1_deg", "Arrival orbit: inclination to the departure orbit's plane"),
    _end("argp_deg", "argp1_deg", "Arrival orbit: argument of perihelion from the node on the departure "
                                   "orbit's perihelion line"),
    SPATIAL_QUANTITIES["a_c_mm_s2"],
    SPATIAL_QUANTITIES["model"],
    QUANTITIES["alpha_max_deg"],
)}
