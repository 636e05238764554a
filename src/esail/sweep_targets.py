"""What ``esail sweep`` can sweep: named targets, their parameters (with units) and outputs.

A target is a module-level point function taking SI keyword arguments, plus a table of the
scenario keys it accepts (``alpha_n_deg`` -> ``alpha_n`` in rad, with the valid range). Each
analysis registers its targets here as it lands (transfers, displaced orbits, AEP Monte Carlo).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping

import numpy as np

from .constants import AU, DEG, KM, KV, MM_S2, NPA
from .errors import check_choice

__all__ = ["Param", "Target", "TARGETS", "register_target", "get_target", "all_targets", "Distribution", "Sampler"]


@dataclass(frozen=True)
class Param:
    """A scenario key of a target: its SI argument name, factor to SI, range (in the key's unit)."""

    si_name: str
    factor: float = 1.0
    lo: float = -math.inf
    hi: float = math.inf
    unit: str = ""
    choices: tuple[str, ...] = ()
    lo_open: bool = False
    doc: str = ""


@dataclass(frozen=True)
class Target:
    name: str
    fn: Callable[..., Mapping[str, Any]]
    params: Mapping[str, Param]
    outputs: Mapping[str, str]          # output name -> unit and meaning
    description: str
    defaults: Mapping[str, Any] = field(default_factory=dict)   # scenario key -> value


TARGETS: dict[str, Target] = {}


def register_target(target: Target) -> Target:
    TARGETS[target.name] = target
    return target


def all_targets() -> dict[str, Target]:
    """Every registered target, including those of the analysis packages (module ``targets``)."""
    from ._plugins import import_optional

    import_optional("targets")
    return TARGETS


def get_target(name: str) -> Target:
    check_choice("target", name, tuple(all_targets()))
    return TARGETS[name]


# --- Monte Carlo distributions ------------------------------------------------------------
@dataclass(frozen=True)
class Distribution:
    """A random parameter: ``kind`` uniform(low, high), normal(mean, std), lognormal(median, sigma)
    or gamma(mean, std); values in the scenario key's unit, ``factor`` converts to SI."""

    kind: str
    a: float
    b: float
    factor: float = 1.0

    def draw(self, rng: np.random.Generator) -> float:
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
    """Draws every random parameter of a point, in a fixed order, from the point's generator."""

    dists: tuple[tuple[str, Distribution], ...]

    def __call__(self, rng: np.random.Generator) -> dict[str, float]:
        return {name: d.draw(rng) for name, d in self.dists}


# --- targets of the foundation -------------------------------------------------------------
def thrust_point(model: str, a_c: float, alpha_n: float, r: float = AU, **options: float) -> dict[str, float]:
    """Thrust of ``model`` at distance ``r`` [m] and signed pitch ``alpha_n`` [rad]."""
    from .thrust import get_model

    m = get_model(model, a_c=a_c, **options)
    a_r, a_theta = m.planar_acceleration(r, alpha_n)
    return {"alpha": m.cone_angle(alpha_n), "gamma": m.gamma(alpha_n), "a_r": a_r, "a_theta": a_theta}


def design_point(N: float, L: float, V: float, mass: float, p_dyn: float, V_w: float = 1.0e3) -> dict[str, float]:
    """Characteristic acceleration [m/s^2] of a sail design (AEP Eq. 8)."""
    from .thrust import characteristic_acceleration

    return {"a_c": float(characteristic_acceleration(N, L, V, mass, p_dyn, V_w))}


def _model_names() -> tuple[str, ...]:
    from .thrust import model_names

    return model_names()


register_target(Target(
    "thrust", thrust_point,
    {
        "model": Param("model", choices=("radial", "classical", "refined", "circle", "geometric", "shape"),
                       doc="thrust model name"),
        "a_c_mm_s2": Param("a_c", MM_S2, 0.0, 1000.0, "mm/s^2", lo_open=True),
        "alpha_n_deg": Param("alpha_n", DEG, -90.0, 90.0, "deg"),
        "r_au": Param("r", AU, 0.0, 1000.0, "au", lo_open=True),
        "alpha_max_deg": Param("alpha_max", DEG, 0.0, 45.0, "deg", lo_open=True),
        "exponent": Param("exponent", 1.0, 0.0, 3.0, lo_open=True),
        "P": Param("P", 1.0, 2.0 / 3.0, 1.0),
        "gamma_90": Param("gamma_90", 1.0, 0.0, 1.0, lo_open=True),
    },
    {"alpha": "rad, cone angle", "gamma": "-, thrust over Sun-facing thrust", "a_r": "m/s^2, radial thrust",
     "a_theta": "m/s^2, transverse thrust"},
    "thrust of a model against pitch angle, distance and its parameters",
    {"model": "refined", "a_c_mm_s2": 1.0, "r_au": 1.0},
))

register_target(Target(
    "design", design_point,
    {
        "N": Param("N", 1.0, 1.0, 1e5, "tethers"),
        "L_km": Param("L", KM, 0.0, 1000.0, "km", lo_open=True),
        "V_kv": Param("V", KV, 0.0, 1000.0, "kV"),
        "mass_kg": Param("mass", 1.0, 0.0, 1e6, "kg", lo_open=True),
        "p_dyn_npa": Param("p_dyn", NPA, 0.0, 1e3, "nPa", lo_open=True),
        "V_w_kv": Param("V_w", KV, 0.0, 1000.0, "kV"),
    },
    {"a_c": "m/s^2, characteristic acceleration"},
    "characteristic acceleration of a sail design (AEP Eq. 8)",
    {"V_w_kv": 1.0, "p_dyn_npa": 2.0},
))


def dnko_growth_point(psi: float, w: float) -> Any:
    """Nonlinear and linear growth rates of a displaced orbit at (psi [rad], w) (DNKO Sec. 4)."""
    from .displaced import growth_point

    return growth_point(psi, w)


register_target(Target(
    "dnko-growth", dnko_growth_point,
    {"psi_deg": Param("psi", DEG, 0.0, 89.9, "deg"), "w": Param("w", 1.0, 0.0, 1000.0)},
    {"growth": "omega_tilde, simulated growth rate", "growth_paper": "omega_tilde, linear (paper's a_ij)",
     "growth_corrected": "omega_tilde, linear (corrected a_ij)",
     "hz_drift": "-, largest relative change of h_z = rho^2 dphi/dt along the run (an integral)"},
    "growth of a perturbed displaced orbit in the full 3-D motion against the linear predictions",
))
