"""Sweep targets of the flight analysis (``esail sweep``, :mod:`esail.sweep.targets`).

* ``fly`` -- a sail design (N, L, omega, V) and a modulation bound flying a planar minimum-time
  transfer of the refined model (MT Earth-Mars by default): the modulation the law needs, the
  largest pointing error, the switch error after a coast, the flight-time penalty and the arrival
  miss (open loop, axis held on the coasts, spin held by an ideal actuator).

The transfer is solved once per worker process and transfer (:func:`transfer_for`); the sail
gets its tethers' inertia (:func:`~esail.attitude.averaged.with_tether_inertia`). A design whose
spin is too slow for the averaging is a failed point with the reason, not an error.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

from ..attitude.quantities import SAIL_QUANTITIES, TETHERS
from ..sweep.targets import Target, register_target
from .quantities import LAW_QUANTITIES, TRANSFER

__all__ = ["fly_point", "transfer_for"]


@lru_cache(maxsize=8)
def transfer_for(r0: float, r1: float, a_c: float) -> Any:
    """The planar refined-model minimum-time transfer r0 -> r1 (kept per process).

    Parameters
    ----------
    r0, r1 : float
        Circular orbit radii [m].
    a_c : float
        Characteristic acceleration [m/s^2].

    Returns
    -------
    TransferResult
        The transfer (possibly not converged).
    """
    from ..transfer import min_time_transfer

    return min_time_transfer(r0, r1, a_c, "refined")


def fly_point(N: float, L: float, omega: float, m_max: float, V: float = 20.0e3, r0: float = 1.495978707e11,
              r1: float = 2.2798715495e11, a_c: float = 1.0e-3) -> Any:
    """Sweep point function: a sail design with a modulation bound flying a minimum-time transfer.

    Parameters
    ----------
    N : float
        Number of tethers (even).
    L : float
        Tether length [m].
    omega : float
        Spin rate [rad/s].
    m_max : float
        Modulation bound [-], (0, 1).
    V : float
        Tether voltage [V].
    r0, r1 : float
        Circular orbit radii of the transfer [m] (default 1 -> 1.524 au).
    a_c : float
        Characteristic acceleration of the transfer [m/s^2].

    Returns
    -------
    PointResult
        The outputs of the target ``fly`` with the flight's status (NOT_FLYABLE is a failed point);
        a failed point when the transfer did not converge or the spin is too slow for the averaging.
    """
    from ..attitude.averaged import with_tether_inertia
    from ..attitude.sail import SpinningSail
    from ..attitude.steering import SteeringLaw
    from ..errors import InputError
    from ..sweep import PointResult, SweepStatus
    from .coupled import FlightOptions, fly_transfer

    tr = transfer_for(r0, r1, a_c)
    if not tr.success:
        return PointResult.from_outcome(tr)
    try:
        sail = with_tether_inertia(SpinningSail(N=int(N), L=L, omega=omega, V=V))
        fl = fly_transfer(tr, sail, SteeringLaw(m_max=m_max), FlightOptions(spin="held", rtol=1e-9, num=401))
    except InputError as exc:       # a spin too slow for the averaging: this design cannot be flown so
        return PointResult(outputs={}, success=False, status=SweepStatus.FAILED, message=str(exc))
    switch = fl.switch_errors[0] if fl.switch_errors else 0.0
    recovery = fl.recovery_times[0] if fl.recovery_times else 0.0
    out = {"flyable": float(fl.success), "modulation_needed": fl.modulation_needed,
           "max_pointing_error": fl.max_pointing_error, "switch_error": switch, "recovery_time": recovery,
           "tof_penalty": fl.tof_penalty, "miss_position": fl.miss_position, "miss_velocity": fl.miss_velocity}
    return PointResult.from_outcome(fl, {k: float(v) for k, v in out.items()})


register_target(Target(
    "fly", fly_point,
    {"N": TETHERS, **{key: SAIL_QUANTITIES[key] for key in ("L_km", "omega_rph", "V_kv")},
     "m_max": LAW_QUANTITIES["m_max"], **{key: TRANSFER[key] for key in ("r0_au", "r1_au", "a_c_mm_s2")}},
    {"flyable": "-, 1 when the law never needs more than m_max on a thrust arc",
     "modulation_needed": "-, largest modulation the law needs with the axis on the command",
     "max_pointing_error": "rad, largest pointing error on thrust arcs",
     "switch_error": "rad, pointing error at the first switch back to thrust (0: none)",
     "recovery_time": "s, time to come back within 0.1 deg after it",
     "tof_penalty": "s, flown minus ideal flight time", "miss_position": "m, distance to the target orbit",
     "miss_velocity": "m/s, velocity difference to the target orbit's circular motion"},
    "a sail design and modulation bound flying a minimum-time transfer (open loop, spin held)",
    {"V_kv": 20.0, "r0_au": 1.0, "r1_au": 1.524, "a_c_mm_s2": 1.0},
))
