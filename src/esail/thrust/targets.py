"""Sweep targets of the thrust models: ``thrust`` (thrust against pitch, distance and model options).

The parameter table is made from the registered models (:mod:`esail.thrust.models`) each time it
is read, so a model and its ``OPTIONS`` are sweep parameters as soon as the model is registered.
"""

from __future__ import annotations

from typing import Iterator, Mapping

from ..constants import AU, DEG
from ..params import A_C_MM_S2, Quantity
from ..sweep.targets import Target, register_target
from .models import model_names
from .models import model_options

__all__ = ["thrust_point", "ThrustParams"]


def thrust_point(model: str, a_c: float, alpha_n: float, r: float = AU, **options: float) -> dict[str, float]:
    """Thrust of ``model`` at distance ``r`` and signed pitch ``alpha_n`` (target ``thrust``).

    Parameters
    ----------
    model : str
        Thrust model name (:func:`esail.thrust.get_model`).
    a_c : float
        Characteristic acceleration [m/s^2].
    alpha_n : float
        Signed pitch angle of the spin plane [rad].
    r : float
        Distance from the Sun [m].
    **options : float
        The model's own options in SI (``alpha_max`` [rad], ``exponent``, ``P``, ``gamma_90``).

    Returns
    -------
    dict
        ``alpha`` (cone angle [rad]), ``gamma`` (thrust over Sun-facing thrust), ``a_r`` and
        ``a_theta`` (radial and transverse thrust [m/s^2]).
    """
    from .models import get_model

    m = get_model(model, a_c=a_c, **options)
    a_r, a_theta = m.planar_acceleration(r, alpha_n)
    return {"alpha": m.cone_angle(alpha_n), "gamma": m.gamma(alpha_n), "a_r": a_r, "a_theta": a_theta}


class ThrustParams(Mapping[str, Quantity]):
    """The parameter table of target ``thrust``: model name, a_c, pitch, distance and every
    option the registered models declare, read from the registry at each access."""

    FIXED = {
        "a_c_mm_s2": A_C_MM_S2,
        "alpha_n_deg": Quantity("alpha_n", DEG, -90.0, 90.0, "deg"),
        "r_au": Quantity("r", AU, 0.0, 1000.0, "au", lo_open=True),
    }

    def _table(self) -> dict[str, Quantity]:
        return {"model": Quantity("model", choices=model_names(), doc="thrust model name"), **self.FIXED,
                **model_options()}

    def __getitem__(self, key: str) -> Quantity:
        return self._table()[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._table())

    def __len__(self) -> int:
        return len(self._table())


register_target(Target(
    "thrust", thrust_point, ThrustParams(),
    {"alpha": "rad, cone angle", "gamma": "-, thrust over Sun-facing thrust", "a_r": "m/s^2, radial thrust",
     "a_theta": "m/s^2, transverse thrust"},
    "thrust of a model against pitch angle, distance and its parameters",
    {"model": "refined", "a_c_mm_s2": 1.0, "r_au": 1.0},
))
