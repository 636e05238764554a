"""Design level: from tethers, voltage and solar wind to sigma, a_c, thrust and torque.

Sources: Bassetto, Mengali & Quarta (2019), Eqs. (4)-(8) (ATT); Niccolai, Caruso, Quarta &
Mengali (AEP), Eq. (8). The two forms agree: sigma u = 0.18 (V - V_w) sqrt(eps0 m_p n u^2) and
m_p n u^2 is the (proton) dynamic pressure, so a_c = N L sigma u / m = 0.18 N L (V - V_w) sqrt(eps0 p) / m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..constants import (
    EPS0,
    M_PROTON,
    SIGMA_COEFFICIENT,
    SOLAR_WIND_DENSITY_1AU,
    SOLAR_WIND_POTENTIAL,
    SOLAR_WIND_PRESSURE_1AU,
    SOLAR_WIND_SPEED,
    TETHER_LINEAR_DENSITY,
)
from ..errors import InputError, check_range

__all__ = [
    "sigma",
    "characteristic_acceleration",
    "voltage_for_characteristic_acceleration",
    "torque_shape_coefficient",
    "SailDesign",
]

V_MAX = 1.0e6  # V; a guard against unit slips (E-sail voltages are tens of kV)


def _positive(name: str, value: Any, unit: str, hi: float = math.inf) -> Any:
    return check_range(name, value, 0.0, hi, lo_open=True, unit=unit)


_TINY = np.finfo(float).tiny  # the smallest normal float


def _first(value: Any, bad: np.ndarray) -> Any:
    """The first element of ``value`` (broadcast to the shape of ``bad``) where ``bad`` holds, as a float."""
    return np.broadcast_to(np.asarray(value, dtype=float), np.shape(bad))[bad].ravel()[0].item()


def sigma(V: Any, n: Any = SOLAR_WIND_DENSITY_1AU, V_w: float = SOLAR_WIND_POTENTIAL) -> Any:
    """Design parameter sigma = 0.18 max(0, V - V_w) sqrt(eps0 m_p n) (ATT Eq. 5).

    Parameters
    ----------
    V : float or array_like
        Tether voltage [V], in [0, 1e6].
    n : float or array_like
        Solar-wind number density [m^-3], > 0.
    V_w : float
        Solar-wind ion potential [V], in [0, 1e6].

    Returns
    -------
    float or numpy.ndarray
        sigma [kg m^-1 s^-1].

    Raises
    ------
    InputError
        An input outside its range.
    """
    V = check_range("V", V, 0.0, V_MAX, unit="V")
    n = _positive("n", n, "m^-3")
    V_w = check_range("V_w", V_w, 0.0, V_MAX, unit="V")
    return SIGMA_COEFFICIENT * np.maximum(0.0, np.asarray(V) - V_w) * np.sqrt(EPS0 * M_PROTON * np.asarray(n)) * 1.0


def characteristic_acceleration(
    N: Any, L: Any, V: Any, mass: Any, p_dyn: Any = SOLAR_WIND_PRESSURE_1AU, V_w: float = SOLAR_WIND_POTENTIAL
) -> Any:
    """a_c = 0.18 N L max(0, V - V_w) sqrt(eps0 p_dyn) / m (AEP Eq. 8, exact form).

    Pass ``V_w=0`` for the paper's approximate form.

    Parameters
    ----------
    N : float or array_like
        Number of tethers, in [1, 1e5].
    L : float or array_like
        Tether length [m], in (0, 1e6].
    V : float or array_like
        Tether voltage [V], in [0, 1e6].
    mass : float or array_like
        Spacecraft mass [kg], > 0.
    p_dyn : float or array_like
        Solar-wind dynamic pressure at 1 au [Pa], > 0.
    V_w : float
        Solar-wind ion potential [V], in [0, 1e6].

    Returns
    -------
    float or numpy.ndarray
        The characteristic acceleration [m/s^2].

    Raises
    ------
    InputError
        An input outside its range, or a ``mass`` so small that a_c overflows.
    """
    N = check_range("N", N, 1.0, 1e5)
    L = _positive("L", L, "m", 1e6)
    V = check_range("V", V, 0.0, V_MAX, unit="V")
    mass = _positive("mass", mass, "kg")
    p_dyn = _positive("p_dyn", p_dyn, "Pa")
    V_w = check_range("V_w", V_w, 0.0, V_MAX, unit="V")
    with np.errstate(all="ignore"):  # an overflow is refused below; an underflow is a true 0
        a_c = (
            SIGMA_COEFFICIENT * np.asarray(N) * np.asarray(L) * np.maximum(0.0, np.asarray(V) - V_w)
            * np.sqrt(EPS0 * np.asarray(p_dyn)) / np.asarray(mass)
        )
    bad = ~np.isfinite(a_c)
    if np.any(bad):  # only a vanishing mass overflows: N L (V - V_w) sqrt(eps0 p_dyn) is bounded
        m = _first(mass, bad)
        raise InputError(f"mass = {m!r} kg: too small, the characteristic acceleration N L (V - V_w) "
                         f"sqrt(eps0 p_dyn) / mass overflows (> {np.finfo(float).max:.3g} m/s^2)")
    return a_c


def voltage_for_characteristic_acceleration(
    a_c: Any, N: Any, L: Any, mass: Any, p_dyn: Any = SOLAR_WIND_PRESSURE_1AU, V_w: float = SOLAR_WIND_POTENTIAL
) -> Any:
    """Tether voltage that gives a characteristic acceleration: the inverse of AEP Eq. (8).

    Parameters
    ----------
    a_c : float or array_like
        Characteristic acceleration [m/s^2], in (0, 1].
    N : float or array_like
        Number of tethers, in [1, 1e5].
    L : float or array_like
        Tether length [m], in (0, 1e6].
    mass : float or array_like
        Spacecraft mass [kg], > 0.
    p_dyn : float or array_like
        Solar-wind dynamic pressure at 1 au [Pa], > 0.
    V_w : float
        Solar-wind ion potential [V], in [0, 1e6].

    Returns
    -------
    float or numpy.ndarray
        The voltage [V].

    Raises
    ------
    InputError
        An input outside its range, or an ``a_c`` that needs more than 1 MV with this ``N``, ``L``,
        ``mass`` and ``p_dyn`` (the message gives the voltage, taken in logarithms where it overflows).
    """
    a_c = _positive("a_c", a_c, "m/s^2", 1.0)
    N = check_range("N", N, 1.0, 1e5)
    L = _positive("L", L, "m", 1e6)
    mass = _positive("mass", mass, "kg")
    p_dyn = _positive("p_dyn", p_dyn, "Pa")
    V_w = check_range("V_w", V_w, 0.0, V_MAX, unit="V")
    with np.errstate(all="ignore"):  # under- and overflow handled below
        num = np.asarray(a_c) * np.asarray(mass)
        den = SIGMA_COEFFICIENT * np.asarray(N) * np.asarray(L) * np.sqrt(EPS0 * np.asarray(p_dyn))
        dV = num / den
        # a numerator or denominator that under- or overflowed (e.g. L = 1e-300 m with p_dyn = 1e-299 Pa
        # makes the denominator 0): the same quotient in logarithms, which cannot underflow to 0
        lost = ~np.isfinite(dV) | (num < _TINY) | (den < _TINY) | ~np.isfinite(den)
        log_dV = None
        if np.any(lost):
            log_dV = (np.log(np.asarray(a_c, dtype=float)) + np.log(np.asarray(mass, dtype=float))
                      - np.log(SIGMA_COEFFICIENT * np.asarray(N, dtype=float)) - np.log(np.asarray(L, dtype=float))
                      - 0.5 * (np.log(EPS0) + np.log(np.asarray(p_dyn, dtype=float))))
            dV = np.where(lost, np.exp(log_dV), dV)
        V = V_w + dV
    bad = ~(np.asarray(V) <= V_MAX)
    if np.any(bad):
        a = _first(a_c, bad)
        if log_dV is not None and _first(lost, bad):
            need = f"1e{_first(log_dV, bad) / math.log(10.0):.1f}"
        else:
            need = f"{_first(V, bad):.4g}"
        raise InputError(f"a_c = {a!r} m/s^2: needs a tether voltage of {need} V with these N, L, mass and "
                         f"p_dyn, outside the valid range [0, {V_MAX:g}] V")
    return V[()] if isinstance(V, np.ndarray) and V.ndim == 0 else V  # a scalar stays a scalar


def torque_shape_coefficient(
    sigma_: Any, L: Any, omega: Any, u: float = SOLAR_WIND_SPEED, rho: float = TETHER_LINEAR_DENSITY
) -> Any:
    """Torque shape coefficient M = ln(4) sigma u / (rho omega^2 L) (ATT Eq. 8; P = 1 there).

    Valid for a fast spin (M << 1).

    Parameters
    ----------
    sigma_ : float or array_like
        Design parameter sigma [kg m^-1 s^-1], >= 0.
    L : float or array_like
        Tether length [m], in (0, 1e6].
    omega : float or array_like
        Spin rate [rad/s], > 0.
    u : float
        Solar-wind speed [m/s], > 0.
    rho : float
        Tether linear density [kg/m], > 0.

    Returns
    -------
    float or numpy.ndarray
        M [-].

    Raises
    ------
    InputError
        An input outside its range.
    """
    sigma_ = check_range("sigma", sigma_, 0.0, unit="kg/m/s")
    L = _positive("L", L, "m", 1e6)
    omega = _positive("omega", omega, "rad/s")
    u = _positive("u", u, "m/s")
    rho = _positive("rho", rho, "kg/m")
    return math.log(4.0) * np.asarray(sigma_) * u / (rho * np.asarray(omega) ** 2 * np.asarray(L))


@dataclass(frozen=True)
class SailDesign:
    """A spinning, axially symmetric E-sail: tethers, voltage, mass and local solar wind.

    Thrust and torque follow Bassetto et al. (2019), Eqs. (4)-(8), with P = 1 unless given.

    Parameters
    ----------
    N : int
        Number of tethers, >= 1.
    L : float
        Tether length [m].
    V : float
        Tether voltage [V].
    mass : float
        Spacecraft mass [kg] (only for accelerations).
    n : float
        Solar-wind number density [m^-3].
    u : float
        Solar-wind speed [m/s].
    V_w : float
        Solar-wind ion potential [V].
    rho : float
        Tether linear density [kg/m].
    omega : float, optional
        Spin rate [rad/s] (needed for the torque coefficient).
    P : float
        Thrust shape coefficient (ATT Eq. 4) [-], in [2/3, 1].

    Raises
    ------
    InputError
        A field outside its range.
    """

    N: int                        # number of tethers
    L: float                      # m, tether length
    V: float                      # V, tether voltage
    mass: float = 1.0             # kg, spacecraft mass (only for accelerations)
    n: float = SOLAR_WIND_DENSITY_1AU   # m^-3, solar-wind number density
    u: float = SOLAR_WIND_SPEED         # m/s, solar-wind speed
    V_w: float = SOLAR_WIND_POTENTIAL   # V, solar-wind ion potential
    rho: float = TETHER_LINEAR_DENSITY  # kg/m, tether linear density
    omega: float | None = None    # rad/s, spin rate (needed for the torque coefficient)
    P: float = 1.0                # thrust shape coefficient (ATT Eq. 4), [2/3, 1]

    def __post_init__(self) -> None:
        if isinstance(self.N, bool) or int(self.N) != self.N or self.N < 1:
            raise InputError(f"N = {self.N!r}: must be a whole number of tethers >= 1")
        _positive("L", self.L, "m", 1e6)
        check_range("V", self.V, 0.0, V_MAX, unit="V")
        _positive("mass", self.mass, "kg")
        _positive("n", self.n, "m^-3")
        _positive("u", self.u, "m/s")
        check_range("V_w", self.V_w, 0.0, V_MAX, unit="V")
        _positive("rho", self.rho, "kg/m")
        if self.omega is not None:
            _positive("omega", self.omega, "rad/s")
        check_range("P", self.P, 2.0 / 3.0, 1.0)

    @property
    def sigma(self) -> float:
        """sigma [kg m^-1 s^-1] (ATT Eq. 5)."""
        return float(sigma(self.V, self.n, self.V_w))

    @property
    def dynamic_pressure(self) -> float:
        """Proton dynamic pressure m_p n u^2 [Pa]."""
        return M_PROTON * self.n * self.u**2

    @property
    def thrust_sun_facing(self) -> float:
        """Thrust [N] of the Sun-facing sail: P N L sigma u (ATT Eq. 4 with k_hat = r_hat)."""
        return self.P * self.N * self.L * self.sigma * self.u

    @property
    def a_c(self) -> float:
        """Characteristic acceleration [m/s^2] at these solar-wind conditions."""
        return self.thrust_sun_facing / self.mass

    @property
    def M(self) -> float:
        """Torque shape coefficient (ATT Eq. 8); needs ``omega``."""
        if self.omega is None:
            raise InputError("omega = None: the spin rate [rad/s] is needed for the torque coefficient M")
        return float(torque_shape_coefficient(self.sigma, self.L, self.omega, self.u, self.rho))

    def thrust(self, r_hat: Any, k_hat: Any) -> np.ndarray:
        """Thrust vector [N] for Sun-spacecraft direction ``r_hat`` and spin axis ``k_hat`` (ATT Eq. 4)."""
        r_hat, k_hat = _unit("r_hat", r_hat), _unit("k_hat", k_hat)
        c = np.sum(r_hat * k_hat, axis=-1, keepdims=True)
        return 0.5 * self.N * self.L * self.sigma * self.u * ((2.0 - self.P) * r_hat + (3.0 * self.P - 2.0) * c * k_hat)

    def torque(self, r_hat: Any, k_hat: Any) -> np.ndarray:
        """Torque vector [N m] = (1/2) M N L^2 sigma u (k_hat x r_hat) (ATT Eq. 6)."""
        r_hat, k_hat = _unit("r_hat", r_hat), _unit("k_hat", k_hat)
        return 0.5 * self.M * self.N * self.L**2 * self.sigma * self.u * np.cross(k_hat, r_hat)


def _unit(name: str, v: Any) -> np.ndarray:
    from ..errors import check_finite

    arr = np.asarray(check_finite(name, v), dtype=float)
    if arr.shape[-1:] != (3,):
        raise InputError(f"{name} must have a last axis of length 3; got shape {arr.shape}")
    norm = np.linalg.norm(arr, axis=-1, keepdims=True)
    if np.any(norm == 0):
        raise InputError(f"{name} = 0: must be a non-zero vector")
    return arr / norm
