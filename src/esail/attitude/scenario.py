"""Scenario files of the attitude analysis (``analysis = "attitude"``, ``esail attitude``).

Keys carry their units. Example (examples/attitude.toml)::

    analysis = "attitude"
    [sail]
    case = "att-sail-5"        # an ATT Table 1 preset; keys given here override it
    V_kv = 20.0
    [initial]
    alpha_n_deg = 10.0
    delta_n_deg = 90.0
    [run]
    duration_h = 0.1
    [control]                  # torque removal in closed loop (optional)
    law = "eq40"
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, model_validator

from ..constants import DEG, HOUR
from ..scenario import ScenarioModel, register_scenario
from .quantities import (CONTROL_QUANTITIES as _C, INITIAL_QUANTITIES as _I, REMOVAL_QUANTITIES, RUN_QUANTITIES,
                         SAIL_QUANTITIES)

_S = SAIL_QUANTITIES

__all__ = ["AttitudeSailSpec", "AttitudeInitialSpec", "AttitudeRunSpec", "AttitudeControlSpec",
           "AttitudeRemovalSpec", "AttitudeScenario"]


def _int_in(lo: int, hi: int) -> Any:
    def check(v: int) -> int:
        if not lo <= v <= hi:
            raise ValueError(f"outside the valid range [{lo}, {hi}]")
        return v

    return Annotated[int, AfterValidator(check)]


def _even_tethers(v: int) -> int:
    if v < 4 or v % 2 or v > 100_000:
        raise ValueError("the sail needs an even number of tethers in [4, 100000] (ATT Sec. 2: N > 2, even)")
    return v


def _case_names() -> tuple[str, ...]:
    from ..cases import case_names

    return case_names("attitude")


class AttitudeSailSpec(ScenarioModel):
    """``[sail]``: a preset (``case``) and/or the sail's parameters (keys given override the preset).

    Parameters
    ----------
    case : str or None
        An ATT Table 1 preset, att-sail-1 ... att-sail-5.
    N : int or None
        Number of tethers [-], even, in [4, 100000].
    L_km : float or None
        Tether length [km], (0, 1000].
    omega_rph : float or None
        Spin rate [rph], (0, 3600].
    V_kv : float or None
        Tether voltage [kV], (0, 1000], above V_w_kv (default 20).
    I_t_kg_m2 : float or None
        Transverse moment of inertia [kg m^2], (0, 1e+15].
    lam : float or None
        lambda = (I_t - I_z)/I_t [-], [-1, 1).
    rho_kg_m : float or None
        Tether mass per unit length [kg/m], (0, 1].
    n_cm3 : float or None
        Solar-wind number density [cm^-3], (0, 1e+06].
    u_km_s : float or None
        Solar-wind speed [km/s], (0, 10000].
    V_w_kv : float or None
        Solar-wind electric potential [kV], [0, 1000] (default 1).
    """

    case: str | None = None
    N: Annotated[int, AfterValidator(_even_tethers)] | None = None
    L_km: _S["L_km"].field() | None = None
    omega_rph: _S["omega_rph"].field() | None = None
    V_kv: _S["V_kv"].field() | None = None
    I_t_kg_m2: _S["I_t_kg_m2"].field() | None = None
    lam: _S["lam"].field() | None = None
    rho_kg_m: _S["rho_kg_m"].field() | None = None
    n_cm3: _S["n_cm3"].field() | None = None
    u_km_s: _S["u_km_s"].field() | None = None
    V_w_kv: _S["V_w_kv"].field() | None = None

    @model_validator(mode="after")
    def _complete(self) -> "AttitudeSailSpec":
        if self.case is not None and self.case not in _case_names():
            raise ValueError(f"case = {self.case!r}: unknown; valid names are {', '.join(_case_names())}")
        if self.case is None:
            missing = [k for k in ("N", "L_km", "omega_rph") if getattr(self, k) is None]
            if missing:
                raise ValueError(f"give case = \"att-sail-N\" or all of N, L_km, omega_rph (missing: {', '.join(missing)})")
        v = self.V_kv if self.V_kv is not None else 20.0
        vw = self.V_w_kv if self.V_w_kv is not None else 1.0
        if v <= vw:
            raise ValueError(f"V_kv = {v!r}: must exceed the solar-wind potential V_w_kv = {vw!r} (no thrust below it)")
        return self

    def build(self) -> Any:
        """The sail this table describes.

        Returns
        -------
        SpinningSail
            The preset's values with the keys given here replacing them (SI).
        """
        from ..cases import get_case
        from .sail import SpinningSail

        kw: dict[str, Any] = {}
        if self.case is not None:
            p = get_case(self.case, kind="attitude").params
            kw = {"N": p["N"], "L": p["L"], "omega": p["omega"], "V": p["V"], "I_t": p["I_t"], "lam": p["lam"]}
        if self.N is not None:
            kw["N"] = self.N
        for key, q in SAIL_QUANTITIES.items():
            value = getattr(self, key)
            if value is not None:
                kw[q.si_name] = q.to_si(value)
        return SpinningSail(**kw)


class AttitudeInitialSpec(ScenarioModel):
    """``[initial]``: the attitude at t = 0 (the paper: 10 deg, 90 deg, at rest; psi is not given).

    Parameters
    ----------
    alpha_n_deg : float
        Initial pitch angle [deg], [0, 180].
    delta_n_deg : float
        Initial clock angle [deg], [-360, 360].
    psi_deg : float
        Initial 3-1-2 angle psi [deg], [-360, 360].
    Omega_x_deg_s, Omega_y_deg_s : float
        Initial transverse rates [deg/s], each in [-500, 500].
    """

    alpha_n_deg: _I["alpha_n_deg"].field() = 10.0
    delta_n_deg: _I["delta_n_deg"].field() = 90.0
    psi_deg: _I["psi_deg"].field() = 0.0
    Omega_x_deg_s: _I["Omega_x_deg_s"].field() = 0.0
    Omega_y_deg_s: _I["Omega_y_deg_s"].field() = 0.0


class AttitudeRunSpec(ScenarioModel):
    """``[run]``: the uncontrolled simulation.

    Parameters
    ----------
    duration_h : float or None
        Simulated time [h], (0, 100000]; None: four precession periods.
    num : int
        Output points [-], [2, 2000001].
    form : str
        ``"quaternion"`` or ``"euler312"``.
    torque : str
        ``"eq10"`` (ATT Eq. 10) or ``"shape"`` (Eq. 6 with M of the log tether shape).
    rtol : float
        Relative tolerance of the integrator [-], [1e-15, 1e-06].
    """

    duration_h: RUN_QUANTITIES["duration_h"].field() | None = None
    num: _int_in(2, 2_000_001) = 2001
    form: Literal["quaternion", "euler312"] = "quaternion"
    torque: Literal["eq10", "shape"] = "eq10"
    rtol: RUN_QUANTITIES["rtol"].field() = 1e-12


class AttitudeControlSpec(ScenarioModel):
    """``[control]``: hold the pitch angle by two-half-sail voltage modulation (closed loop).

    Parameters
    ----------
    law : str
        ``"eq40"``, ``"exact"`` or ``"averaged"``.
    alpha_n_deg : float or None
        Pitch angle to hold [deg], (0, 90); None: the initial pitch (which must then be in (0, 90)).
    duration_h : float or None
        Closed-loop simulated time [h], (0, 10000]; None: 20 spin periods.
    start : str
        ``"clock"`` (at the initial clock angle) or ``"zero-drift"``.
    num : int
        Output points [-], [2, 2000001].
    """

    law: Literal["eq40", "exact", "averaged"] = "eq40"
    alpha_n_deg: _C["alpha_n_deg"].field() | None = None
    duration_h: _C["duration_h"].field() | None = None
    start: Literal["clock", "zero-drift"] = "clock"
    num: _int_in(2, 2_000_001) = 2001


class AttitudeRemovalSpec(ScenarioModel):
    """``[removal]``: the table of sigma1/sigma against pitch angle (Fig. 9 for this sail).

    Parameters
    ----------
    alpha_max_deg : float
        Largest pitch angle of the table [deg], (0, 89].
    num : int
        Rows [-], [2, 10001].
    """

    alpha_max_deg: REMOVAL_QUANTITIES["alpha_max_deg"].field() = 10.0
    num: _int_in(2, 10_001) = 21


@register_scenario("attitude")
class AttitudeScenario(ScenarioModel):
    """Attitude dynamics and torque removal of a spinning E-sail (ATT), ``esail attitude``.

    Parameters
    ----------
    analysis : str
        ``"attitude"``.
    sail : AttitudeSailSpec
        The sail.
    initial : AttitudeInitialSpec
        The attitude at t = 0.
    run : AttitudeRunSpec
        The uncontrolled simulation.
    control : AttitudeControlSpec or None
        The closed loop, if asked for.
    removal : AttitudeRemovalSpec
        The removal table.
    """

    analysis: Literal["attitude"]
    sail: AttitudeSailSpec
    initial: AttitudeInitialSpec = AttitudeInitialSpec()
    run: AttitudeRunSpec = AttitudeRunSpec()
    control: AttitudeControlSpec | None = None
    removal: AttitudeRemovalSpec = AttitudeRemovalSpec()

    @model_validator(mode="after")
    def _pitch_to_hold(self) -> "AttitudeScenario":
        if self.control is not None:
            a_hold = self.hold_pitch()
            if not 0.0 < a_hold < 0.5 * math.pi:
                raise ValueError(f"control.alpha_n_deg = {a_hold / DEG:g}: the pitch angle to hold must be in (0, 90) deg")
        return self

    def initial_si(self) -> dict[str, Any]:
        """The initial attitude in SI: the keyword arguments of :func:`~esail.attitude.simulate_attitude`.

        Returns
        -------
        dict
            ``alpha_n0``, ``delta_n0``, ``psi0`` [rad] and ``Omega0`` (two rates) [rad/s].
        """
        i = self.initial
        return {"alpha_n0": i.alpha_n_deg * DEG, "delta_n0": i.delta_n_deg * DEG, "psi0": i.psi_deg * DEG,
                "Omega0": (i.Omega_x_deg_s * DEG, i.Omega_y_deg_s * DEG)}

    def duration(self) -> float | None:
        """The span of the free motion.

        Returns
        -------
        float or None
            ``run.duration_h`` in s; None for the default (four precession periods).
        """
        return None if self.run.duration_h is None else self.run.duration_h * HOUR

    def hold_pitch(self) -> float:
        """The pitch angle the closed loop holds: ``control.alpha_n_deg``, else the initial pitch.

        Returns
        -------
        float
            The pitch angle [rad].
        """
        c = self.control
        if c is not None and c.alpha_n_deg is not None:
            return c.alpha_n_deg * DEG
        return self.initial.alpha_n_deg * DEG

