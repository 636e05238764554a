"""Sweep targets of the displaced orbits: ``dnko-growth`` (nonlinear against linear growth rates)."""

from __future__ import annotations

from typing import Any

from ..constants import DEG
from ..params import Quantity
from ..sweep.targets import Target, register_target

__all__ = ["dnko_growth_point"]


def dnko_growth_point(psi: float, w: float) -> Any:
    """Nonlinear and linear growth rates of a displaced orbit (target ``dnko-growth``; DNKO Sec. 4).

    Parameters
    ----------
    psi : float
        Elevation of the orbit [rad].
    w : float
        ``(omega / omega_tilde)^2`` of the orbit [-].

    Returns
    -------
    PointResult
        The growth rates (:func:`esail.displaced.growth_point`).
    """
    from .nonlinear import growth_point

    return growth_point(psi, w)


register_target(Target(
    "dnko-growth", dnko_growth_point,
    {"psi_deg": Quantity("psi", DEG, 0.0, 89.9, "deg"), "w": Quantity("w", 1.0, 0.0, 1000.0)},
    {"growth": "omega_tilde, simulated growth rate", "growth_paper": "omega_tilde, linear (paper's a_ij)",
     "growth_corrected": "omega_tilde, linear (corrected a_ij)",
     "hz_drift": "-, largest relative change of h_z = rho^2 dphi/dt along the run (an integral)"},
    "growth of a perturbed displaced orbit in the full 3-D motion against the linear predictions",
))
