"""Controller settings: voltage feedback (AEP Eqs. 21-22), the leg-wise voltage law for a random
solar wind (Eqs. 24-27), and the insertion error (Eq. 28).

How they combine (docs/equilibria.md, "Decisions"): on each leg the feedforward voltage
V_opt = V0 sqrt(p_mean / p) (Eq. 24) restores beta0 whatever the pressure; the feedback acts on
top as a relative voltage correction, V_cmd = V_opt (1 + delta_beta / beta0), i.e.
beta_cmd = beta0 + delta_beta exactly as in the constant-pressure case; the cap V <= V_max (Eq. 25)
applies to the total (``cap="total"``, the default): beta = min(beta_cmd, beta0 V_max / V_opt).
``cap="feedforward"`` is the literal reading of Eqs. (26)-(27) with the feedback added after the
cap: beta = beta0(t) + delta_beta, which can ask for slightly more than V_max.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..constants import KM, KV, SOLAR_WIND_PRESSURE_1AU
from ..errors import InputError, check_choice, check_finite, check_range
from .linear import check_gains

__all__ = ["Feedback", "VoltageLaw", "Perturbation", "CAP_MODES", "PAPER_PERTURBATION"]

CAP_MODES = ("total", "feedforward")


@dataclass(frozen=True)
class Feedback:
    """delta beta = -k1 (x - x0) - k2 x_dot in canonical units (AEP Eqs. 21-22); k2 = 0 is P control.

    Parameters
    ----------
    k1 : float
        Proportional gain [-, canonical units], in [0, 1000].
    k2 : float
        Derivative gain [-, canonical units], in [0, 1000].
    """

    k1: float = 5.0
    k2: float = 0.0

    def __post_init__(self) -> None:
        k1, k2 = check_gains(self.k1, self.k2)
        object.__setattr__(self, "k1", k1)
        object.__setattr__(self, "k2", k2)

    @property
    def kind(self) -> str:
        """``"PD"`` when the derivative gain is used, else ``"P"``."""
        return "PD" if self.k2 > 0 else "P"


@dataclass(frozen=True)
class VoltageLaw:
    """Leg-wise grid voltage under a random pressure (AEP Eqs. 24-27).

    Parameters
    ----------
    V0 : float
        Nominal voltage [V] (gives beta0 at ``p_mean``), in (0, 1e6].
    V_max : float
        Largest allowed voltage [V], in [V0, 1e6].
    p_mean : float
        Mean pressure of Eq. (24) [Pa], in (0, 1e-6].
    cap : str
        ``"total"`` or ``"feedforward"``: what V_max caps (module docstring).
    """

    V0: float = 25.0 * KV
    V_max: float = 80.0 * KV
    p_mean: float = SOLAR_WIND_PRESSURE_1AU
    cap: str = "total"

    def __post_init__(self) -> None:
        V0 = float(check_range("V0", self.V0, 0.0, 1e6, lo_open=True, unit="V"))
        V_max = float(check_range("V_max", self.V_max, 0.0, 1e6, lo_open=True, unit="V"))
        if V_max < V0:
            raise InputError(f"V_max = {V_max!r} V: must be >= V0 = {V0!r} V (valid range [{V0:g}, 1e+06] V)")
        p_mean = float(check_range("p_mean", self.p_mean, 0.0, 1e-6, lo_open=True, unit="Pa"))
        check_choice("cap", self.cap, CAP_MODES)
        object.__setattr__(self, "V0", V0)
        object.__setattr__(self, "V_max", V_max)
        object.__setattr__(self, "p_mean", p_mean)

    @property
    def saturation_pressure(self) -> float:
        """The voltage saturates below this pressure [Pa]: p_mean (V0 / V_max)^2."""
        return self.p_mean * (self.V0 / self.V_max) ** 2

    def optimal_voltage(self, p: Any) -> Any:
        """V_opt = V0 sqrt(p_mean / p) [V] (Eq. 24)."""
        p = np.asarray(check_finite("p", p), dtype=float)
        if np.any(p <= 0):
            raise InputError(f"p = {float(p[p <= 0].ravel()[0])!r} Pa: pressures must be > 0")
        return self.V0 * np.sqrt(self.p_mean / p)

    def voltage(self, p: Any) -> Any:
        """The feedforward voltage of a leg, min(V_opt, V_max) [V] (Eq. 26)."""
        return np.minimum(self.optimal_voltage(p), self.V_max)

    def cap_ratio(self, p: Any) -> Any:
        """V_max / V_opt: the largest beta of a leg over beta0 (< 1 when the leg saturates)."""
        return self.V_max / self.optimal_voltage(p)

    def beta_factor(self, p: Any) -> Any:
        """beta0(t) / beta0_L1 of Eq. (27): min(1, V_max / V_opt)."""
        return np.minimum(1.0, self.cap_ratio(p))


@dataclass(frozen=True)
class Perturbation:
    """Insertion error in the synodic frame. The default is AEP Eq. (28): 1000 km and 1 m/s along x and y.

    Parameters
    ----------
    position : tuple of float
        (dx, dy, dz) [m].
    velocity : tuple of float
        (dvx, dvy, dvz) [m/s].
    """

    position: tuple[float, float, float] = (1000.0 * KM, 1000.0 * KM, 0.0)
    velocity: tuple[float, float, float] = (1.0, 1.0, 0.0)

    def __post_init__(self) -> None:
        for name in ("position", "velocity"):
            v = np.asarray(check_finite(name, getattr(self, name)), dtype=float).ravel()
            if v.shape != (3,):
                raise InputError(f"{name} has {v.size} components: give 3 (x, y, z)")
            object.__setattr__(self, name, tuple(float(c) for c in v))

    @property
    def out_of_plane(self) -> bool:
        """Whether the error has z components (then the motion is 3-D)."""
        return self.position[2] != 0.0 or self.velocity[2] != 0.0

    @property
    def size(self) -> float:
        """|position| [m]."""
        return math.sqrt(sum(c * c for c in self.position))


PAPER_PERTURBATION = Perturbation()
