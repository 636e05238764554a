"""Scenario files of the transfer analysis: ``analysis = "transfer"``.

One transfer::

    analysis = "transfer"
    [transfer]
    r0_au = 1.0
    r1_au = 1.524
    a_c_mm_s2 = 1.0
    model = "refined"          # refined | circle | classical
    # alpha_max_deg = 30.0     # classical only, (0, 90) deg
    # theta1_deg = 120.0       # fixed final polar angle (omit: free)
    # moving_target = false    # theta1_deg is then the target's angle at t0

A study (Quarta & Mengali 2016, Figs. 13 and 15): add ``[study]`` with ``param = "r1_au"`` or
``"a_c_mm_s2"`` and ``values`` (a list or ``{ start, stop, num }``) and ``models``.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import model_validator

from ..scenario import RangeSpec, ScenarioModel, register_scenario
from .quantities import QUANTITIES

__all__ = ["TransferSpec", "StudySpec", "TransferScenario"]

_Q = QUANTITIES


class TransferSpec(ScenarioModel):
    """``[transfer]``: the circle-to-circle transfer (units in the key names).

    Parameters
    ----------
    r0_au, r1_au : float
        Initial and final circular orbit radii [au], [0.05, 100]; r1 != r0. r0 defaults to 1.
    a_c_mm_s2 : float
        Characteristic acceleration [mm/s^2], (0, 1000].
    model : str
        ``"refined"`` (default), ``"circle"`` or ``"classical"``.
    alpha_max_deg : float or None
        Classical model: largest cone angle [deg], (0, 90); default 30.
    theta1_deg : float or None
        Fixed final polar angle [deg]; None leaves it free.
    moving_target : bool
        With ``theta1_deg``: the target moves on the final orbit and ``theta1_deg`` is its angle at t0.
    effort : str
        ``"quick"``, ``"normal"`` (default) or ``"thorough"``.
    max_work : float
        Budget of the search in work units (integration steps), (0, 1e12]; default 3e7.
    time_limit_s : float
        Outer wall-clock guard of the search [s], (0, 3600]; default 1800.
    """

    r0_au: _Q["r0_au"].field() = 1.0
    r1_au: _Q["r1_au"].field()
    a_c_mm_s2: _Q["a_c_mm_s2"].field()
    model: Literal["refined", "circle", "classical"] = "refined"
    alpha_max_deg: _Q["alpha_max_deg"].field() | None = None
    theta1_deg: float | None = None
    moving_target: bool = False
    effort: Literal["quick", "normal", "thorough"] = "normal"
    max_work: _Q["max_work"].field() = 3.0e7
    time_limit_s: _Q["time_limit_s"].field() = 1800.0

    @property
    def search_seconds(self) -> float:
        """The outer wall-clock guard [s] (``time_limit_s``)."""
        return self.time_limit_s

    @model_validator(mode="after")
    def _consistent(self) -> "TransferSpec":
        if abs(self.r1_au - self.r0_au) <= 1e-9 * self.r0_au:
            raise ValueError(f"r1_au = {self.r1_au!r} equals r0_au: a transfer needs r1 != r0")
        if self.moving_target and self.theta1_deg is None:
            raise ValueError("moving_target = true needs theta1_deg (the target's polar angle at t0)")
        if self.theta1_deg is not None and not math.isfinite(self.theta1_deg):
            raise ValueError("theta1_deg must be a finite number")
        return self


class StudySpec(ScenarioModel):
    """``[study]``: minimum time against one parameter, for one or more models.

    Parameters
    ----------
    param : str
        ``"r1_au"`` or ``"a_c_mm_s2"``: the parameter varied.
    values : list of float or RangeSpec
        Its values (in the key's unit), a list or ``{ start, stop, num }``; each > 0.
    models : list of str
        The models solved at every value; default refined and classical.
    """

    param: Literal["r1_au", "a_c_mm_s2"]
    values: list[float] | RangeSpec
    models: list[Literal["refined", "circle", "classical"]] = ["refined", "classical"]

    def value_list(self) -> list[float]:
        """The values as a list (a ``{ start, stop, num }`` table expanded)."""
        return self.values.values() if isinstance(self.values, RangeSpec) else list(self.values)

    @model_validator(mode="after")
    def _values(self) -> "StudySpec":
        vals = self.value_list()
        if not vals:
            raise ValueError("values: empty; a study needs at least one value")
        for v in vals:
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"values contains {v!r}: every {self.param} must be > 0")
        if not self.models:
            raise ValueError("models: empty; give at least one of refined, circle, classical")
        return self


@register_scenario("transfer")
class TransferScenario(ScenarioModel):
    """A minimum-time transfer (``esail transfer``), or a study of them with ``[study]``.

    Parameters
    ----------
    analysis : str
        ``"transfer"``.
    transfer : TransferSpec
        The ``[transfer]`` table.
    study : StudySpec or None
        The ``[study]`` table, for a study over r1 or a_c.
    """

    analysis: Literal["transfer"]
    transfer: TransferSpec
    study: StudySpec | None = None

    @model_validator(mode="after")
    def _study_fits(self) -> "TransferScenario":
        t = self.transfer
        models = self.study.models if self.study is not None else [t.model]
        if t.alpha_max_deg is not None and "classical" not in models:
            raise ValueError(f"transfer.alpha_max_deg is an option of the classical model only "
                             f"(model{'s' if self.study else ''} = {models if self.study else t.model!r})")
        if self.study is None:
            return self
        if self.study.param == "r1_au":
            for v in self.study.value_list():
                if abs(v - t.r0_au) <= 1e-9 * t.r0_au:
                    raise ValueError(f"study.values contains r1_au = {v!r} = r0_au: not a transfer")
        if t.theta1_deg is not None:
            raise ValueError("a study leaves the final angle free: remove transfer.theta1_deg")
        return self
