"""The ATT part "Flying MT's Earth-Mars transfers with the Table 1 sails" (issue 19, beyond the
papers): the voltage modulation each of ATT's sails needs to follow the optimal attitude of MT's
Earth-Mars transfers, and whether it fits within 1, 2 and 5 %.

Each sail, with its tethers' own inertia (:func:`esail.attitude.with_tether_inertia`: the Table 1
value of 1000 kg m^2 is too small for the spin-averaged model, which refuses it), flies each
transfer with an unconstraining bound and an ideal coast actuator, so that it follows the ideal
path; the largest modulation the law needs on the thrust arcs is read from the flight
(:mod:`esail.fly`, docs/fly.md). The flights at each bound, with the axis held on the coast, and
the switch back to thrust after it (the hardest part) are in docs/fly.md; the table has each
sail's flight at 5 % (the axis held on the coast, voltage off): its largest pointing error on the
thrust arcs, flight-time penalty and arrival miss.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..constants import AU, DAY, DEG, MM_S2
from .base import PartContext

__all__ = ["fly_part", "TRANSFERS", "BOUNDS", "FLOWN"]

#: MT's Earth-Mars transfers flown: a_c [mm/s^2] (refined model, free final angle).
TRANSFERS = (1.0, 0.1)
#: The modulation bounds of the table [-].
BOUNDS = (0.01, 0.02, 0.05)
#: The bound each sail also flies with, the axis held on the coast (the default of SteeringLaw) [-].
FLOWN = 0.05


def _flown(f) -> list[str]:
    """The cells of a flight at the bound: largest pointing error on thrust, penalty, miss."""
    if not f.success:
        return [f"{f.max_pointing_error / DEG:.3g}", f"({f.status.name})", ""]
    penalty = f.tof_penalty / DAY
    return [f"{f.max_pointing_error / DEG:.3g}", "0.00" if abs(penalty) < 0.005 else f"{penalty:+.2f}",
            f"{f.miss_position / 1e3:.3g}"]


def fly_part(ctx: PartContext, transfers: Sequence[float] = TRANSFERS) -> None:
    """The table of the modulation needed, per transfer and sail.

    Parameters
    ----------
    ctx : PartContext
        The part's context.
    transfers : sequence of float
        The transfers flown, by a_c [mm/s^2] (the report gives each its own part, so that they
        run in parallel).
    """
    from ..attitude import SteeringLaw, from_case, with_tether_inertia
    from ..fly import FlightOptions, fly_transfers
    from ..fly.study import UNCONSTRAINED
    from ..transfer import min_time_transfer

    rows, worst, pointing = [], {}, {}
    for a_mm in transfers:
        tr = min_time_transfer(AU, 1.524 * AU, a_mm * MM_S2, "refined")
        if not tr.success:
            ctx.note(f"Earth-Mars at {a_mm:g} mm/s^2 did not converge ({tr.message}): not flown.")
            continue
        for k in range(1, 6):
            sail = with_tether_inertia(from_case(f"att-sail-{k}"))
            # one flight where the 5% flight is provably the ideal path's (no coast, the need under 5%)
            f, bound = fly_transfers(tr, sail, [
                (SteeringLaw(m_max=UNCONSTRAINED, time_constant=DAY), FlightOptions(coast="actuator", spin="held")),
                (SteeringLaw(m_max=FLOWN, time_constant=DAY), FlightOptions(spin="held"))])
            h = f.history
            on = h.thrust_on & (h.t <= tr.tof)
            i = int(np.argmax(np.where(on, h.modulation_needed, -1.0)))
            need = float(h.modulation_needed[i])
            worst[a_mm] = max(worst.get(a_mm, 0.0), need)
            pointing[a_mm] = max(pointing.get(a_mm, 0.0), bound.max_pointing_error / DEG)
            rows.append([f"{a_mm:g}", f"{tr.tof_days:.2f}", str(k), f"{100.0 * need:.2f}", f"{h.t[i] / DAY:.0f}",
                         f"{np.linalg.norm(h.position[i]) / AU:.3f}",
                         *("yes" if need <= b else "no" for b in BOUNDS), *_flown(bound)])
    ctx.table("The largest voltage modulation the steering law needs to follow the optimal attitude of MT's "
              "Earth-Mars transfers (1 -> 1.524 au, refined model), ATT's Table 1 sails with their tethers' "
              "inertia, spin held, on the ideal path (m_max = 0.5, ideal coast actuator)",
              ["a_c [mm/s^2]", "flight time [days]", "sail", "needed [%]", "where [day]", "where [au]",
               *(f"within {100 * b:g}%" for b in BOUNDS), f"at {100 * FLOWN:g}%: largest pointing error [deg]",
               f"at {100 * FLOWN:g}%: flight-time penalty [days]", f"at {100 * FLOWN:g}%: arrival miss [km]"], rows)
    ctx.note("Spin held means an ideal spin-rate actuator: with the spin free, the modulation's torque along the "
             "spin axis, tied to the transverse torque, spins the sail up as the axis turns with the orbit "
             "(docs/fly.md measures it), so a real sail needs spin control too. Flyable means the need fits within "
             "the bound. The hardest part is the switch back to thrust after the coast at 1 mm/s^2: with the "
             "voltage off the axis keeps its direction, far from the attitude the law then asks for (the largest "
             "pointing error of the 5% flights: " + "; ".join(f"{p:.3g} deg at {a:g} mm/s^2" for a, p in
                                                           pointing.items()) + "). "
             + "; ".join(f"largest need at {a:g} mm/s^2: {100 * w:.2f}%" for a, w in worst.items()) + ".")
