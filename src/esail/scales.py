"""Canonical (non-dimensional) units built from named scales.

A ``Scales`` object fixes a length and a gravitational parameter; time, velocity and
acceleration scales follow. Solvers convert to canonical values on entry and back on exit
through one of these objects, and nowhere else.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .constants import AU, GM_SUN
from .errors import check_range

__all__ = ["Scales", "HELIO"]


@dataclass(frozen=True)
class Scales:
    """Canonical units: ``length`` [m] and gravitational parameter ``gm`` [m^3 s^-2].

    With these, GM = 1 and length = 1; one time unit is the inverse mean motion of a
    circular orbit of radius ``length`` (1/(2 pi) of its period).

    Parameters
    ----------
    length : float
        The length unit [m], > 0.
    gm : float
        The gravitational parameter of the central body [m^3/s^2], > 0.

    Raises
    ------
    InputError
        If ``length`` or ``gm`` is not a finite positive number.
    """

    length: float
    gm: float

    def __post_init__(self) -> None:
        check_range("length", self.length, 0.0, lo_open=True, unit="m")
        check_range("gm", self.gm, 0.0, lo_open=True, unit="m^3/s^2")

    @property
    def time(self) -> float:
        """Time unit [s] = sqrt(length^3 / gm)."""
        return math.sqrt(self.length**3 / self.gm)

    @property
    def velocity(self) -> float:
        """Velocity unit [m/s] = sqrt(gm / length)."""
        return math.sqrt(self.gm / self.length)

    @property
    def acceleration(self) -> float:
        """Acceleration unit [m/s^2] = gm / length^2."""
        return self.gm / self.length**2

    @property
    def angular_rate(self) -> float:
        """Angular-rate unit [rad/s] = 1 / time."""
        return 1.0 / self.time


HELIO = Scales(length=AU, gm=GM_SUN)
"""Heliocentric canonical units: 1 au, GM_sun (time unit 58.13 days, acceleration 5.930 mm/s^2)."""
