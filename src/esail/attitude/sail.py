"""A spinning, axially symmetric E-sail as a rigid body: tethers, voltage, spin and inertia.

Bassetto, Mengali & Quarta (2019) (ATT), Sec. 2-3. The thrust and torque model of Sec. 2
(Eqs. 4-10) lives in :class:`esail.thrust.SailDesign`; :class:`SpinningSail` adds what the
attitude dynamics needs (even N, the inertias, b_l of Eq. 35, h and lambda of Eq. 17) and
checks every input.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Any

from ..constants import (
    SOLAR_WIND_DENSITY_1AU,
    SOLAR_WIND_POTENTIAL,
    SOLAR_WIND_SPEED,
    TETHER_LINEAR_DENSITY,
)
from ..errors import InputError, check_range
from ..thrust.design import V_MAX, SailDesign
from .shape import QUADRATURE_POINTS, TetherShape

__all__ = ["SpinningSail", "from_case", "HIGH_SPIN_B_L"]

HIGH_SPIN_B_L = 0.2   # b_l above this: the small-slope / high-spin approximations (Eq. 8) are doubtful
OMEGA_MAX = 10.0      # rad/s; a guard against unit slips (E-sails spin at a few to tens of rph)


@dataclass(frozen=True)
class SpinningSail:
    """N tethers of length L at voltage V, spinning at omega about the symmetry axis.

    Parameters
    ----------
    N : int
        Number of tethers, even, >= 4.
    L : float
        Tether length [m].
    omega : float
        Spin rate [rad/s].
    V : float
        Tether voltage [V].
    I_t : float
        Transverse moment of inertia [kg m^2].
    lam : float
        lambda = (I_t - I_z)/I_t (ATT Eq. 17; I_z is the spin-axis inertia, the paper's sentence
        after Eq. 17 swaps the two names) [-], in [-1, 1): I_z > 0 and I_z <= 2 I_t for a rigid body.
    rho : float
        Tether linear density [kg/m].
    n : float
        Solar-wind number density [m^-3].
    u : float
        Solar-wind speed [m/s].
    V_w : float
        Solar-wind electric potential of Eq. (5) [V].
    """

    N: int
    L: float
    omega: float
    V: float = 20.0e3
    I_t: float = 1000.0
    lam: float = -0.5
    rho: float = TETHER_LINEAR_DENSITY
    n: float = SOLAR_WIND_DENSITY_1AU
    u: float = SOLAR_WIND_SPEED
    V_w: float = SOLAR_WIND_POTENTIAL

    def __post_init__(self) -> None:
        N = self.N
        if isinstance(N, bool) or not isinstance(N, numbers.Real) or not math.isfinite(N) or int(N) != N:
            raise InputError(f"N = {N!r}: must be a whole number of tethers (even, >= 4)")
        if N < 4 or int(N) % 2:
            raise InputError(f"N = {N!r}: the sail needs an even number of tethers N >= 4 (ATT Sec. 2: N > 2, even), "
                             "so that the two half-sails of Sec. 4 are equal")
        object.__setattr__(self, "N", int(N))
        if self.N > 100_000:
            raise InputError(f"N = {self.N}: outside the valid range [4, 100000]")
        for name, hi, unit in (("L", 1e6, "m"), ("omega", OMEGA_MAX, "rad/s"), ("I_t", 1e15, "kg m^2"),
                               ("rho", 1.0, "kg/m"), ("n", 1e12, "m^-3"), ("u", 1e7, "m/s")):
            object.__setattr__(self, name, float(check_range(name, getattr(self, name), 0.0, hi,
                                                             lo_open=True, unit=unit)))
        object.__setattr__(self, "V_w", float(check_range("V_w", self.V_w, 0.0, V_MAX, unit="V")))
        V = float(check_range("V", self.V, 0.0, V_MAX, unit="V"))
        if V <= self.V_w:
            raise InputError(f"V = {V!r} V: outside the valid range ({self.V_w:g}, {V_MAX:g}] V; below the solar-wind "
                             f"potential V_w = {self.V_w:g} V the tethers give no thrust (ATT Eq. 5)")
        object.__setattr__(self, "V", V)
        object.__setattr__(self, "lam", float(check_range("lam", self.lam, -1.0, 1.0, hi_open=True)))

    # ---- the design level (esail.thrust) ----------------------------------------------------

    @property
    def design(self) -> SailDesign:
        """The :class:`esail.thrust.SailDesign` of this sail (Eqs. 4-8, P = 1)."""
        return SailDesign(N=self.N, L=self.L, V=self.V, n=self.n, u=self.u, V_w=self.V_w, rho=self.rho,
                          omega=self.omega)

    @property
    def sigma(self) -> float:
        """sigma [kg m^-1 s^-1] (ATT Eq. 5)."""
        return self.design.sigma

    @property
    def I_z(self) -> float:
        """Spin-axis moment of inertia [kg m^2] = (1 - lam) I_t."""
        return (1.0 - self.lam) * self.I_t

    @property
    def b_l(self) -> float:
        """b_l = 2 sigma u / (rho omega^2 L) of the logarithmic shape (ATT Eq. 35)."""
        return 2.0 * self.sigma * self.u / (self.rho * self.omega**2 * self.L)

    @property
    def M_eq8(self) -> float:
        """M = ln(4) sigma u / (rho omega^2 L) = b_l ln 2 (ATT Eq. 8)."""
        return self.design.M

    @property
    def thrust_sun_facing(self) -> float:
        """N L sigma u [N] (ATT Eq. 9 with k = r_hat)."""
        return self.N * self.L * self.sigma * self.u

    @property
    def torque_coefficient(self) -> float:
        """C [N m] of T = C (k x r_hat): ln(2) N L (sigma u)^2 / (rho omega^2) (ATT Eq. 10)."""
        return math.log(2.0) * self.N * self.L * (self.sigma * self.u) ** 2 / (self.rho * self.omega**2)

    @property
    def h(self) -> float:
        """h = ln(2) N L (sigma u)^2 / (rho omega^4 I_t) (ATT Eq. 17)."""
        return self.torque_coefficient / (self.I_t * self.omega**2)

    def shape(self, tip: str = "arc", n: int = QUADRATURE_POINTS) -> TetherShape:
        """The logarithmic tether shape of this sail (ATT Eqs. 34-35)."""
        return TetherShape.log_arc(self.L, self.b_l, tip=tip, n=n)

    @property
    def warnings(self) -> tuple[str, ...]:
        """Where this sail leaves the paper's assumptions (empty when it does not)."""
        out = []
        if self.b_l > HIGH_SPIN_B_L:
            out.append(f"b_l = {self.b_l:.3g} > {HIGH_SPIN_B_L}: the spin is too slow for the small-slope, high-spin "
                       "approximations of ATT Eqs. (8) and (40) (tether slope at the root = b_l)")
        return tuple(out)

    def summary(self) -> dict[str, float]:
        """The derived parameters, SI."""
        return {"N": self.N, "L": self.L, "omega": self.omega, "V": self.V, "sigma": self.sigma, "b_l": self.b_l,
                "M_eq8": self.M_eq8, "h": self.h, "lam": self.lam, "I_t": self.I_t, "I_z": self.I_z,
                "torque_coefficient": self.torque_coefficient, "thrust_sun_facing": self.thrust_sun_facing}


def from_case(name: str, **overrides: Any) -> SpinningSail:
    """The sail of an ``att-sail-N`` preset of :mod:`esail.cases` (ATT Table 1), with overrides.

    Parameters
    ----------
    name : str
        The preset, att-sail-1 ... att-sail-5.
    **overrides
        Fields of :class:`SpinningSail` (SI) replacing the preset's.

    Returns
    -------
    SpinningSail
        The sail.

    Raises
    ------
    InputError
        When the name is unknown or an override is not valid.
    """
    from ..cases import get_case

    p = dict(get_case(name, kind="attitude").params)
    kwargs = {"N": p["N"], "L": p["L"], "omega": p["omega"], "V": p["V"], "I_t": p["I_t"], "lam": p["lam"]}
    kwargs.update(overrides)
    return SpinningSail(**kwargs)
