"""The inputs of a transfer, each declared once (:class:`esail.params.Quantity`).

The ``[transfer]`` scenario fields, the ``esail transfer`` options and the ``transfer`` sweep
target's parameters are made from these. This module imports no pydantic, so the command starts
quickly.
"""

from __future__ import annotations

from ..constants import AU, DEG
from ..params import A_C_MM_S2, Quantity

__all__ = ["QUANTITIES", "MODELS", "EFFORTS"]

MODELS = ("refined", "circle", "classical")
EFFORTS = ("quick", "normal", "thorough")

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
    Quantity("time_limit", 1.0, 0.0, 3600.0, "s", lo_open=True, key="time_limit_s",
             doc="Outer wall-clock guard of the search"),
)}
