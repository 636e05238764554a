"""Scenario tables of the thrust models: ``[model]`` (used by every analysis) and ``analysis = "thrust"``.

The option fields of ``[model]`` are made from the ``OPTIONS`` the registered model classes
declare (:class:`esail.params.Quantity`): one field per option key, its range that of the
quantity; a model registered later adds its options (:func:`refresh_model_options`).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import AfterValidator, field_validator, model_validator
from pydantic.fields import FieldInfo

from ..params import A_C_MM_S2
from ..scenario import ScenarioModel, register_scenario
from .models import REGISTRY, get_model, model_names, model_options

__all__ = ["ThrustModelSpec", "ThrustTableSpec", "ThrustScenario", "refresh_model_options"]


_SPEC_DOC = """``[model]``: a registered thrust model and its options (each model accepts only its own).

    Parameters
    ----------
    name : str
        A registered model name.
    a_c_mm_s2 : float
        Characteristic acceleration [mm/s^2], (0, 1000]; default 1.
"""


_BASE_FIELDS = ("name", "a_c_mm_s2")


class ThrustModelSpec(ScenarioModel):
    __doc__ = _SPEC_DOC

    name: str
    a_c_mm_s2: A_C_MM_S2.field() = 1.0

    @field_validator("name")
    @classmethod
    def _known(cls, v: str) -> str:
        names = model_names()
        if v not in names:
            raise ValueError(f"unknown thrust model; valid names are {', '.join(names)}")
        return v

    @model_validator(mode="after")
    def _options_fit_model(self) -> "ThrustModelSpec":
        allowed = self.allowed_options(self.name)
        for key in model_options():
            if getattr(self, key, None) is not None and key not in allowed:
                raise ValueError(
                    f"{key} is not an option of model {self.name!r} (its options: {', '.join(allowed) or 'none'})"
                )
        return self

    @staticmethod
    def allowed_options(name: str) -> tuple[str, ...]:
        """The option keys of model ``name``.

        Parameters
        ----------
        name : str
            A registered model name.

        Returns
        -------
        tuple of str
            Its options' keys, in the order the model declares them.
        """
        return tuple(q.key for q in REGISTRY[name].OPTIONS)

    def build(self) -> Any:
        """The :class:`esail.thrust.ThrustModel` this table describes.

        Returns
        -------
        ThrustModel
            The model, its options converted to SI.
        """
        kwargs = {q.si_name: q.to_si(getattr(self, q.key)) for q in REGISTRY[self.name].OPTIONS
                  if getattr(self, q.key, None) is not None}
        return get_model(self.name, a_c=A_C_MM_S2.to_si(self.a_c_mm_s2), **kwargs)


def _sync_option_fields() -> bool:
    """Make the option fields of ``[model]`` (and its docstring) those the registered models declare."""
    fields = ThrustModelSpec.model_fields
    wanted = model_options()
    new = {key: fields[key] for key in _BASE_FIELDS}
    for key, q in wanted.items():
        new[key] = fields[key] if key in fields else FieldInfo.from_annotated_attribute(q.field() | None, None)
    changed = list(new) != list(fields)
    fields.clear()
    fields.update(new)
    ThrustModelSpec.__doc__ = _SPEC_DOC + "".join(
        f"    {key} : float, optional\n        {q.help_text()}\n" for key, q in wanted.items())
    return changed


def refresh_model_options() -> None:
    """Make ``[model]`` hold the options of the models registered now, and rebuild the scenario
    models that hold a ``[model]`` table (called by :func:`esail.thrust.register`)."""
    if not _sync_option_fields():
        return
    ThrustModelSpec.model_rebuild(force=True)
    todo = list(ScenarioModel.__subclasses__())
    while todo:
        cls = todo.pop()
        todo.extend(cls.__subclasses__())
        if cls is not ThrustModelSpec:
            cls.model_rebuild(force=True)


def _int_range(lo: int, hi: int) -> Any:
    def check(v: int) -> int:
        if not lo <= v <= hi:
            raise ValueError(f"outside the valid range [{lo}, {hi}]")
        return v

    return Annotated[int, AfterValidator(check)]


class ThrustTableSpec(ScenarioModel):
    """``[table]``: how to sample the pitch angle.

    Parameters
    ----------
    num : int
        Number of pitch angles [-], in [2, 100001]; default 181.
    signed : bool
        Pitch angles on [-90, 90] deg instead of [0, 90] deg.
    """

    num: _int_range(2, 100_001) = 181
    signed: bool = False


_sync_option_fields()
ThrustModelSpec.model_rebuild(force=True)


@register_scenario("thrust")
class ThrustScenario(ScenarioModel):
    """A thrust-model tabulation (``esail thrust``).

    Parameters
    ----------
    analysis : str
        ``"thrust"``.
    model : ThrustModelSpec
        The ``[model]`` table.
    table : ThrustTableSpec
        The ``[table]`` table.
    """

    analysis: Literal["thrust"]
    model: ThrustModelSpec
    table: ThrustTableSpec = ThrustTableSpec()
