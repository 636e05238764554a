"""The inputs of a displaced orbit, each declared once (:class:`esail.params.Quantity`).

The ``[orbit]`` scenario fields, the ``esail displaced`` options and the sweep targets' parameters
are made from these. This module imports no pydantic, so the command starts quickly.
"""

from __future__ import annotations

from ..constants import AU, DAY, DEG
from ..params import Quantity

__all__ = ["R_AU", "PSI_DEG", "PERIOD_DAYS", "OMEGA_DEG_DAY", "BRANCH", "ORBIT_QUANTITIES"]

R_AU = Quantity("r", AU, 0.0, 1000.0, "au", lo_open=True, key="r_au", doc="Sun distance of the orbit")
PSI_DEG = Quantity("psi", DEG, 0.0, 90.0, "deg", key="psi_deg",
                   doc="Elevation of the Sun line above the orbit plane")
PERIOD_DAYS = Quantity("period", DAY, 0.0, 1e7, "days", lo_open=True, key="period_days", doc="Orbital period")
OMEGA_DEG_DAY = Quantity("omega", DEG / DAY, 0.0, 1e4, "deg/day", key="omega_deg_day",
                         doc="Angular rate (0: heliostationary)")
BRANCH = Quantity("branch", 1.0, 1, 2, key="branch", integer=True,
                  doc="Keep one pitch branch: 1 (smaller pitch) or 2")
#: The quantities of ``[orbit]``, by key (``type2`` is a flag, not a quantity).
ORBIT_QUANTITIES = {q.key: q for q in (R_AU, PSI_DEG, PERIOD_DAYS, OMEGA_DEG_DAY, BRANCH)}
