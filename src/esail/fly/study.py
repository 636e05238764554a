"""Which sails can fly which transfers: the modulation each needs, and what each bound gives (issue 19, part 5).

For a transfer and a sail, :func:`flyability` first flies the transfer with an unconstraining bound
(m_max = 0.5) and an ideal coast actuator, which follows the ideal trajectory, to read the
modulation the optimal law needs with the axis on the command (its largest value and where); then
flies it with each bound and the axis held on the coasts (voltage off), for the pointing error,
the flight-time penalty and the arrival miss.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from ..attitude.sail import SpinningSail
from ..attitude.steering import SteeringLaw
from ..errors import InputError
from .coupled import FlightOptions, fly_transfer, fly_transfers

__all__ = ["FlyabilityRow", "flyability", "UNCONSTRAINED"]

UNCONSTRAINED = 0.5    # -, the bound of the reference flight (above any need found; sail 5 at 0.99 is too slow to average)


@dataclass(frozen=True)
class FlyabilityRow:
    """One sail on one transfer.

    Parameters
    ----------
    label : str
        The sail's name.
    modulation_needed : float
        Largest modulation the law needs on the ideal path, thrust arcs [-].
    t_needed : float
        When [s].
    r_needed : float
        At which Sun distance [m].
    flights : tuple of FlightResult
        One flight per bound (axis held on the coasts).
    modulation_needed_free : float
        The same with the spin left free (the modulation's axial torque changes it) [-].
    spin_ratio_free : float
        Spin rate at arrival over the nominal one, spin free [-].
    """

    label: str
    modulation_needed: float
    t_needed: float
    r_needed: float
    flights: tuple
    modulation_needed_free: float
    spin_ratio_free: float

    def flyable(self, m_max: float) -> bool:
        """Whether the law fits in ``m_max`` on the ideal path.

        Parameters
        ----------
        m_max : float
            A bound [-].

        Returns
        -------
        bool
            modulation_needed <= m_max.
        """
        return self.modulation_needed <= m_max


def flyability(transfer: Any, sail: SpinningSail, bounds: Sequence[float] = (0.01, 0.02, 0.05), *,
               label: str = "", time_constant: float = 86400.0, spin: str = "held") -> FlyabilityRow:
    """The modulation a sail needs on a transfer, and its flights at each bound.

    Parameters
    ----------
    transfer : TransferResult
        A converged free-angle refined-model transfer.
    sail : SpinningSail
        The sail (fast enough for the averaging at m_max = 0.5).
    bounds : sequence of float
        Modulation bounds, each in (0, 1) [-].
    label : str
        The sail's name.
    time_constant : float
        The controller's time constant [s].
    spin : str
        The spin mode of the reference flight and of the flights per bound (``"held"``: an ideal
        spin-rate actuator; ``"free"``); the spin-free reference is flown in any case.

    Returns
    -------
    FlyabilityRow
        The row.

    Raises
    ------
    InputError
        As :func:`~esail.fly.fly_transfer`.
    """
    if not len(bounds):
        raise InputError("bounds: give at least one modulation bound in (0, 1)")
    ref_law = SteeringLaw(m_max=UNCONSTRAINED, time_constant=time_constant)
    # the reference first: a bound's flight that is provably the reference's is not flown again
    ref, *flights = fly_transfers(transfer, sail, [(ref_law, FlightOptions(coast="actuator", spin=spin))] + [
        (SteeringLaw(m_max=b, time_constant=time_constant), FlightOptions(spin=spin)) for b in bounds])
    free = ref if spin == "free" else fly_transfer(transfer, sail, ref_law, FlightOptions(coast="actuator", spin="free"))
    h = ref.history
    on = h.thrust_on & (h.t <= transfer.tof)
    i = int(np.argmax(np.where(on, h.modulation_needed, -1.0)))
    return FlyabilityRow(label=label, modulation_needed=float(h.modulation_needed[i]), t_needed=float(h.t[i]),
                         r_needed=float(np.linalg.norm(h.position[i])), flights=tuple(flights),
                         modulation_needed_free=free.modulation_needed, spin_ratio_free=free.spin_ratio)
