"""Sweep targets of the attitude analysis (``esail sweep``, :mod:`esail.sweep.targets`).

* ``attitude-removal`` -- sigma1/sigma that removes the torque at a pitch angle (ATT Eq. 40, the
  numerical tether-by-tether root, the cycle-averaged law and Toivanen-Janhunen's Eq. 42).
* ``attitude-periods`` -- pitch (nutation) and precession periods of the uncontrolled motion, from the
  linearised equations and exactly (heavy-top quadratures), with h of Eq. (17).

The parameters are the quantities of :mod:`.quantities`, with the ranges of the scenario files:
the pitch of ``attitude-periods`` is the initial pitch, [0, 180] deg, and lambda is in [-1, 1).
"""

from __future__ import annotations

import math
from typing import Any

from ..sweep.targets import Target, register_target
from .quantities import INITIAL_QUANTITIES, REMOVAL_QUANTITIES, SAIL_QUANTITIES, TETHERS

__all__ = ["removal_point", "periods_point"]


def _sail(N: float, L: float, omega: float, V: float, **kw: Any) -> Any:
    from .sail import SpinningSail

    return SpinningSail(N=N, L=L, omega=omega, V=V, **kw)


def removal_point(N: float, L: float, omega: float, alpha_n: float, V: float = 20.0e3, n: float = 5.0e6,
                  rho: float = 1.0e-5) -> dict[str, float]:
    """Sweep point function: sigma1/sigma of the torque-removal laws for a sail at pitch ``alpha_n``.

    Parameters
    ----------
    N : float
        Number of tethers (even).
    L : float
        Tether length [m].
    omega : float
        Spin rate [rad/s].
    alpha_n : float
        Pitch angle [rad].
    V : float
        Tether voltage [V].
    n : float
        Solar-wind number density [m^-3].
    rho : float
        Tether linear density [kg/m].

    Returns
    -------
    dict of str to float
        The outputs of the target ``attitude-removal``.
    """
    from .control import toivanen_janhunen, torque_balance_root, torque_removal

    sail = _sail(N, L, omega, V, n=n, rho=rho)
    eq40 = torque_removal(sail, alpha_n)
    return {"sigma1_ratio_eq40": eq40.sigma1_ratio,
            "sigma1_ratio_root": torque_balance_root(sail, alpha_n).sigma1_ratio,
            "sigma1_ratio_averaged": torque_removal(sail, alpha_n, "averaged").sigma1_ratio,
            "sigma1_ratio_eq42": float(toivanen_janhunen(sail, alpha_n)),
            "V1": eq40.V1, "V2": eq40.V2, "b_l": sail.b_l}


def periods_point(N: float, L: float, omega: float, alpha_n: float, V: float = 20.0e3, I_t: float = 1000.0,
                  lam: float = -0.5) -> dict[str, float]:
    """Sweep point function: linear and exact pitch and precession periods from rest at ``alpha_n``.

    Parameters
    ----------
    N : float
        Number of tethers (even).
    L : float
        Tether length [m].
    omega : float
        Spin rate [rad/s].
    alpha_n : float
        Pitch angle [rad].
    V : float
        Tether voltage [V].
    I_t : float
        Transverse moment of inertia [kg m^2].
    lam : float
        lambda [-].

    Returns
    -------
    dict of str to float
        The outputs of the target ``attitude-periods`` [s]; the exact ones for 0 < alpha_n < pi.
    """
    from .periods import heavy_top_periods, linear_periods

    sail = _sail(N, L, omega, V, I_t=I_t, lam=lam)
    lin = linear_periods(sail.h, lam, omega)
    out = {"h": sail.h, "pitch_period_linear": lin.pitch, "precession_period_linear": lin.precession,
           "nutation_inertial_period_linear": lin.nutation_inertial}
    if 0.0 < alpha_n < math.pi:
        ex = heavy_top_periods(sail.h, lam, omega, alpha_n)
        out.update({"pitch_period_exact": ex.nutation, "precession_period_exact": ex.precession,
                    "alpha_n_min": ex.alpha_min})
    return out


_SAIL_PARAMS = {"N": TETHERS, **{key: SAIL_QUANTITIES[key] for key in ("L_km", "omega_rph", "V_kv")}}

register_target(Target(
    "attitude-removal", removal_point,
    {**_SAIL_PARAMS,
     "alpha_n_deg": REMOVAL_QUANTITIES["alpha_n_deg"],
     "n_cm3": SAIL_QUANTITIES["n_cm3"],
     "rho_kg_m": SAIL_QUANTITIES["rho_kg_m"]},
    {"sigma1_ratio_eq40": "-, ATT Eq. (40)", "sigma1_ratio_root": "-, root of the tether-by-tether balance",
     "sigma1_ratio_averaged": "-, torque cancelled on average over the switching cycle",
     "sigma1_ratio_eq42": "-, Toivanen-Janhunen (Eq. 42) scaled to Eq. (40)'s slope",
     "V1": "V, voltage of the low half-sail (Eq. 40)", "V2": "V, voltage of the high half-sail (Eq. 40)",
     "b_l": "-, ATT Eq. (35)"},
    "torque-removal voltages of a spinning sail against pitch angle (ATT Sec. 4)",
    {"V_kv": 20.0, "n_cm3": 5.0, "rho_kg_m": 1e-5},
))

register_target(Target(
    "attitude-periods", periods_point,
    {**_SAIL_PARAMS,
     "alpha_n_deg": INITIAL_QUANTITIES["alpha_n_deg"],
     "I_t_kg_m2": SAIL_QUANTITIES["I_t_kg_m2"],
     "lam": SAIL_QUANTITIES["lam"]},
    {"h": "-, ATT Eq. (17)", "pitch_period_linear": "s", "precession_period_linear": "s",
     "nutation_inertial_period_linear": "s", "pitch_period_exact": "s, heavy-top quadrature",
     "precession_period_exact": "s, heavy-top quadrature", "alpha_n_min": "rad, smallest pitch reached"},
    "nutation and precession periods of the uncontrolled attitude (ATT Sec. 3)",
    {"V_kv": 20.0, "I_t_kg_m2": 1000.0, "lam": -0.5, "alpha_n_deg": 10.0},
))
