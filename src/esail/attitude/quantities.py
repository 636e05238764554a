"""The inputs of the attitude analysis, each declared once (:class:`esail.params.Quantity`).

The scenario fields (:mod:`.scenario`), the options of ``esail attitude`` (:mod:`.cli`) and the
parameters of the sweep targets (:mod:`.targets`) are made from these declarations, so each range
is written once. Keys carry the unit of the scenario file; SI names are the arguments of the
library. The counts (tethers N, output points) are integers with their own checks in
:mod:`.scenario`. This module imports nothing heavy: ``esail`` imports it at start-up.
"""

from __future__ import annotations

from ..constants import CM3, DEG, HOUR, KM, KV, RPH
from ..params import Quantity

__all__ = ["SAIL_QUANTITIES", "INITIAL_QUANTITIES", "RUN_QUANTITIES", "CONTROL_QUANTITIES", "REMOVAL_QUANTITIES",
           "TETHERS"]

#: The number of tethers (even: ATT Sec. 2), as a sweep parameter; the scenario checks evenness too.
TETHERS = Quantity("N", 1.0, 4.0, 1e5, "tethers", doc="Number of tethers N, even", key="N")

#: ``[sail]``: the sail's parameters (SI names of :class:`~esail.attitude.SpinningSail`).
SAIL_QUANTITIES = {
    "L_km": Quantity("L", KM, 0.0, 1000.0, "km", lo_open=True, doc="Tether length L", key="L_km"),
    "omega_rph": Quantity("omega", RPH, 0.0, 3600.0, "rph", lo_open=True, doc="Spin rate omega", key="omega_rph"),
    "V_kv": Quantity("V", KV, 0.0, 1000.0, "kV", lo_open=True,
                     doc="Tether voltage V (above the solar-wind potential V_w)", key="V_kv"),
    "I_t_kg_m2": Quantity("I_t", 1.0, 0.0, 1e15, "kg m^2", lo_open=True, doc="Transverse moment of inertia I_t",
                          key="I_t_kg_m2"),
    "lam": Quantity("lam", 1.0, -1.0, 1.0, hi_open=True, doc="lambda = (I_t - I_z)/I_t", key="lam"),
    "rho_kg_m": Quantity("rho", 1.0, 0.0, 1.0, "kg/m", lo_open=True, doc="Tether mass per unit length",
                         key="rho_kg_m"),
    "n_cm3": Quantity("n", 1.0 / CM3, 0.0, 1e6, "cm^-3", lo_open=True, doc="Solar-wind number density",
                      key="n_cm3"),
    "u_km_s": Quantity("u", KM, 0.0, 1e4, "km/s", lo_open=True, doc="Solar-wind speed", key="u_km_s"),
    "V_w_kv": Quantity("V_w", KV, 0.0, 1000.0, "kV", doc="Solar-wind electric potential V_w", key="V_w_kv"),
}

#: ``[initial]``: the attitude at t = 0 (the paper: 10 deg, 90 deg, at rest; psi is not given).
INITIAL_QUANTITIES = {
    "alpha_n_deg": Quantity("alpha_n", DEG, 0.0, 180.0, "deg", doc="Initial pitch angle", key="alpha_n_deg"),
    "delta_n_deg": Quantity("delta_n", DEG, -360.0, 360.0, "deg", doc="Initial clock angle", key="delta_n_deg"),
    "psi_deg": Quantity("psi", DEG, -360.0, 360.0, "deg", doc="Initial 3-1-2 angle psi", key="psi_deg"),
    "Omega_x_deg_s": Quantity("Omega_x", DEG, -500.0, 500.0, "deg/s", doc="Initial transverse rate Omega_x",
                              key="Omega_x_deg_s"),
    "Omega_y_deg_s": Quantity("Omega_y", DEG, -500.0, 500.0, "deg/s", doc="Initial transverse rate Omega_y",
                              key="Omega_y_deg_s"),
}

#: ``[run]``: the uncontrolled simulation.
RUN_QUANTITIES = {
    "duration_h": Quantity("duration", HOUR, 0.0, 1e5, "h", lo_open=True, doc="Simulated time", key="duration_h"),
    "form": Quantity("form", choices=("quaternion", "euler312"), key="form",
                     doc="Attitude coordinates: quaternion or the paper's 3-1-2 Euler angles"),
    "torque": Quantity("torque", choices=("eq10", "shape"), key="torque",
                       doc="Torque model: eq10 (ATT Eq. 10) or shape (Eq. 6, M of the log tether shape)"),
    "rtol": Quantity("rtol", 1.0, 1e-15, 1e-6, doc="Relative tolerance of the integrator", key="rtol"),
}

#: ``[control]``: holding the pitch angle by two-half-sail voltage modulation (closed loop).
CONTROL_QUANTITIES = {
    "law": Quantity("law", choices=("eq40", "exact", "averaged"), key="law",
                    doc="Voltage law of the closed loop: eq40, exact, averaged"),
    "alpha_n_deg": Quantity("alpha_n", DEG, 0.0, 90.0, "deg", lo_open=True, hi_open=True,
                            doc="Pitch angle to hold", key="alpha_n_deg"),
    "duration_h": Quantity("duration", HOUR, 0.0, 1e4, "h", lo_open=True, doc="Closed-loop simulated time",
                           key="duration_h"),
    "start": Quantity("start", choices=("clock", "zero-drift"), key="start",
                      doc="Where the modulation starts: at the initial clock angle or at zero switching drift"),
}

#: ``[removal]``: the table of sigma1/sigma against pitch angle (ATT Fig. 9), and the pitch of the
#: ``attitude-removal`` sweep target.
REMOVAL_QUANTITIES = {
    "alpha_max_deg": Quantity("alpha_max", DEG, 0.0, 89.0, "deg", lo_open=True, doc="Largest pitch angle of the table",
                              key="alpha_max_deg"),
    "alpha_n_deg": Quantity("alpha_n", DEG, 0.0, 89.0, "deg", doc="Pitch angle of the torque removal",
                            key="alpha_n_deg"),
}
