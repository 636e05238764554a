"""The inputs of a flight, each declared once (:class:`esail.params.Quantity`).

The scenario fields (:mod:`.scenario`), the options of ``esail fly`` (:mod:`.cli`) and the
parameters of the ``fly`` sweep target (:mod:`.targets`) are made from these. The transfer's own
keys are the transfer analysis's quantities (:data:`esail.transfer.quantities.QUANTITIES`) and the
sail's the attitude analysis's (:data:`esail.attitude.quantities.SAIL_QUANTITIES`). This module
imports nothing heavy: the command imports it at start-up.
"""

from __future__ import annotations

from ..constants import DAY
from ..params import Quantity
from ..transfer.quantities import ORBIT_KEYS, QUANTITIES as TRANSFER_QUANTITIES, SPATIAL_QUANTITIES

__all__ = ["ARRIVAL", "LAW_QUANTITIES", "FLIGHT_QUANTITIES", "GUIDANCE_QUANTITIES", "TRANSFER_KEYS", "COAST_MODES",
           "SPIN_MODES", "GUIDANCE_METHODS"]

COAST_MODES = ("hold", "actuator", "low-voltage")
SPIN_MODES = ("free", "held")
GUIDANCE_METHODS = ("none", "replan", "resolve")

#: ``[transfer]``: the planar refined-model transfer flown (the transfer analysis's quantities).
TRANSFER_KEYS = ("r0_au", "r1_au", "a_c_mm_s2", "effort", "max_work", "time_limit_s")

#: ``[law]``: the steering law of :class:`~esail.attitude.steering.SteeringLaw`.
LAW_QUANTITIES = {
    "m_max": Quantity("m_max", 1.0, 0.0, 1.0, lo_open=True, hi_open=True, key="m_max",
                      doc="Largest relative voltage modulation m (sigma (1 -+ m))"),
    "time_constant_days": Quantity("time_constant", DAY, 0.0, 1000.0, "days", lo_open=True,
                                   key="time_constant_days", doc="Time constant of the pointing error's decay"),
}

#: ``[flight]``: how the flight is flown and sampled (:class:`~esail.fly.FlightOptions`).
FLIGHT_QUANTITIES = {
    "coast": Quantity("coast", choices=COAST_MODES, key="coast",
                      doc="Coasts: hold (voltage off, the axis keeps its direction), actuator (an ideal "
                          "actuator keeps it on the command) or low-voltage (sigma at coast_level)"),
    "spin": Quantity("spin", choices=SPIN_MODES, key="spin",
                     doc="Spin: free (the modulation's axial torque changes it) or held (an ideal spin-rate actuator)"),
    "coast_level": Quantity("coast_level", 1.0, 0.0, 1.0, lo_open=True, key="coast_level",
                            doc="sigma on the coasts over its nominal value, with coast = low-voltage"),
    "rtol": Quantity("rtol", 1.0, 1e-13, 1e-6, key="rtol", doc="Relative tolerance of the flight's integration"),
    "num": Quantity("num", 1.0, 10, 1_000_001, key="num", integer=True, doc="Output samples over the flight"),
    "window": Quantity("window", 1.0, 0.0, 0.5, lo_open=True, key="window",
                       doc="Half-width of the search for the flown flight time, over the ideal one"),
}

#: ``[guidance]``: closing the loop on the trajectory (:mod:`esail.fly.guidance`, :mod:`esail.fly.resolve`).
GUIDANCE_QUANTITIES = {
    "method": Quantity("method", choices=GUIDANCE_METHODS, key="method",
                       doc="none (open loop), replan (reshape the rest of the schedule) or resolve "
                           "(re-solve the remaining minimum-time transfer from the flown state)"),
}

#: The transfer's quantities used by a flight (their keys, units and ranges).
TRANSFER = {k: TRANSFER_QUANTITIES[k] for k in TRANSFER_KEYS}

#: ``[arrival]``: the orbit of a 3-D transfer's arrival (the 3-D transfer's orbit keys).
ARRIVAL = {k: SPATIAL_QUANTITIES[k] for k in ORBIT_KEYS}
