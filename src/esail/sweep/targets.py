"""What ``esail sweep`` can sweep: named targets, their parameters (with units) and outputs.

A target is a module-level point function taking SI keyword arguments, plus a table of the
scenario keys it accepts, each a :class:`~esail.params.Quantity` (``alpha_n_deg`` -> ``alpha_n``
in rad, with the valid range). Each analysis package registers its own targets in its module
``targets``; :func:`all_targets` imports them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping

import numpy as np

from ..constants import KM, KV, NPA
from ..errors import check_choice
from ..params import Quantity

__all__ = ["Target", "TARGETS", "register_target", "get_target", "all_targets", "Distribution", "Sampler"]

@dataclass(frozen=True)
class Target:
    """A named point function of ``esail sweep`` and the scenario keys it accepts.

    Parameters
    ----------
    name : str
        The target's name (``target = "<name>"`` in a sweep scenario).
    fn : callable
        The point function: SI keyword arguments in, a mapping of outputs or a
        :class:`~esail.sweep.PointResult` out; module-level, so Dask workers can import it.
    params : mapping of str to Quantity
        Scenario key (with its unit, ``r_au``) -> the quantity: SI argument name, factor to SI,
        range.
    outputs : mapping of str to str
        Output name -> its unit and meaning.
    description : str
        One line saying what a point computes.
    defaults : mapping of str to object
        Scenario key -> value used where the scenario gives none.
    """

    name: str
    fn: Callable[..., Mapping[str, Any]]
    params: Mapping[str, Quantity]
    outputs: Mapping[str, str]
    description: str
    defaults: Mapping[str, Any] = field(default_factory=dict)


TARGETS: dict[str, Target] = {}


def register_target(target: Target) -> Target:
    """Add ``target`` to the registry (under its name, replacing one of the same name).

    Parameters
    ----------
    target : Target
        The target to register.

    Returns
    -------
    Target
        ``target`` itself.
    """
    TARGETS[target.name] = target
    return target


def all_targets() -> dict[str, Target]:
    """Every registered target, including those of the analysis packages (module ``targets``).

    Returns
    -------
    dict of str to Target
        Name -> target.
    """
    from ..registry import analyses, analysis_module

    for name in analyses():  # each analysis registers its targets in its module ``targets``
        analysis_module(name, "targets")
    return TARGETS


def get_target(name: str) -> Target:
    """The registered target called ``name``.

    Parameters
    ----------
    name : str
        The target's name.

    Returns
    -------
    Target
        The target.

    Raises
    ------
    InputError
        When no target has that name (the message lists the valid names).
    """
    check_choice("target", name, tuple(all_targets()))
    return TARGETS[name]


# --- Monte Carlo distributions ------------------------------------------------------------
@dataclass(frozen=True)
class Distribution:
    """A random parameter of a Monte Carlo sweep.

    Parameters
    ----------
    kind : str
        ``"uniform"`` (a = low, b = high), ``"normal"`` (a = mean, b = standard deviation),
        ``"lognormal"`` (a = median, b = sigma of the logarithm) or ``"gamma"`` (a = mean,
        b = standard deviation).
    a, b : float
        The two parameters of the distribution, in the scenario key's unit (sigma of a
        lognormal: dimensionless).
    factor : float
        Multiplier from the key's unit to SI.
    """

    kind: str
    a: float
    b: float
    factor: float = 1.0

    def draw(self, rng: np.random.Generator) -> float:
        """One draw of the parameter.

        Parameters
        ----------
        rng : numpy.random.Generator
            The point's generator.

        Returns
        -------
        float
            The value drawn, in SI units (the key's unit times ``factor``).
        """
        if self.kind == "uniform":
            x = rng.uniform(self.a, self.b)
        elif self.kind == "normal":
            x = rng.normal(self.a, self.b)
        elif self.kind == "lognormal":
            x = rng.lognormal(math.log(self.a), self.b)
        else:  # gamma with mean a and standard deviation b
            shape = (self.a / self.b) ** 2
            x = rng.gamma(shape, self.a / shape)
        return float(x) * self.factor


@dataclass(frozen=True)
class Sampler:
    """Draws every random parameter of a point, in a fixed order, from the point's generator.

    Parameters
    ----------
    dists : tuple of (str, Distribution)
        SI argument name -> distribution, in the order of the draws.
    """

    dists: tuple[tuple[str, Distribution], ...]

    def __call__(self, rng: np.random.Generator) -> dict[str, float]:
        """The random parameters of one point.

        Parameters
        ----------
        rng : numpy.random.Generator
            The point's generator.

        Returns
        -------
        dict of str to float
            SI argument name -> value drawn (SI units).
        """
        return {name: d.draw(rng) for name, d in self.dists}


# --- the sweep layer's own target -------------------------------------------------------------
def design_point(N: float, L: float, V: float, mass: float, p_dyn: float, V_w: float = 1.0e3) -> dict[str, float]:
    """Characteristic acceleration of a sail design (target ``design``; AEP Eq. 8).

    Parameters
    ----------
    N : float
        Number of tethers.
    L : float
        Tether length [m].
    V : float
        Tether voltage [V].
    mass : float
        Spacecraft mass [kg].
    p_dyn : float
        Solar-wind dynamic pressure [Pa].
    V_w : float
        Voltage equivalent of the solar-wind ions' kinetic energy [V].

    Returns
    -------
    dict
        ``a_c``: characteristic acceleration [m/s^2].
    """
    from ..thrust import characteristic_acceleration

    return {"a_c": float(characteristic_acceleration(N, L, V, mass, p_dyn, V_w))}


register_target(Target(
    "design", design_point,
    {
        "N": Quantity("N", 1.0, 1.0, 1e5, "tethers"),
        "L_km": Quantity("L", KM, 0.0, 1000.0, "km", lo_open=True),
        "V_kv": Quantity("V", KV, 0.0, 1000.0, "kV"),
        "mass_kg": Quantity("mass", 1.0, 0.0, 1e6, "kg", lo_open=True),
        "p_dyn_npa": Quantity("p_dyn", NPA, 0.0, 1e3, "nPa", lo_open=True),
        "V_w_kv": Quantity("V_w", KV, 0.0, 1000.0, "kV"),
    },
    {"a_c": "m/s^2, characteristic acceleration"},
    "characteristic acceleration of a sail design (AEP Eq. 8)",
    {"V_w_kv": 1.0, "p_dyn_npa": 2.0},
))
