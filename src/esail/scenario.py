"""Scenario files: TOML validated by pydantic models.

A scenario names its analysis (``analysis = "thrust"``, a name of :mod:`esail.registry`) and holds that analysis's inputs with
units in the key names (``a_c_mm_s2``, ``alpha_max_deg``). Unknown keys, missing fields, wrong
types and out-of-range values are rejected with one message naming the key, the value and
the valid range. Each analysis registers its scenario model with :func:`register_scenario`.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Annotated, Any, Callable, get_args

from pydantic import AfterValidator, BaseModel, ConfigDict, ValidationError

from .errors import InputError

__all__ = [
    "ScenarioError", "ScenarioModel", "register_scenario", "SCENARIO_TYPES",
    "load_scenario", "parse_scenario", "RangeSpec",
]


class ScenarioError(InputError):
    """A scenario file that cannot be used; the message is one line."""


class ScenarioModel(BaseModel):
    """Base of every scenario table: no unknown keys, no type coercion, no NaN or infinity."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


SCENARIO_TYPES: dict[str, type[ScenarioModel]] = {}


def register_scenario(kind: str) -> Callable[[type[ScenarioModel]], type[ScenarioModel]]:
    """Class decorator registering the scenario model of analysis ``kind``.

    Parameters
    ----------
    kind : str
        The analysis name (``analysis = "<kind>"`` in a file).

    Returns
    -------
    callable
        The decorator; it returns the class unchanged.
    """

    def deco(cls: type[ScenarioModel]) -> type[ScenarioModel]:
        SCENARIO_TYPES[kind] = cls
        return cls

    return deco


def _int_range(v: int, lo: int, hi: int) -> int:
    if not lo <= v <= hi:
        raise ValueError(f"outside the valid range [{lo}, {hi}]")
    return v


# --- loading -----------------------------------------------------------------------------
def _loc(loc: tuple[Any, ...]) -> str:
    return ".".join(str(p) for p in loc if not (isinstance(p, str) and p.startswith("function-"))) or "(top level)"


def _model_names_in_loc() -> set[str]:
    out, todo = set(), [ScenarioModel]
    while todo:
        c = todo.pop()
        out.add(c.__name__)
        todo.extend(c.__subclasses__())
    return out


def _clean_loc(loc: tuple[Any, ...]) -> tuple[Any, ...]:
    """The key path of an error, without pydantic's union-member and validator tags."""
    members = _model_names_in_loc()
    return tuple(p for p in loc if not (isinstance(p, str) and ("[" in p or p.startswith("function-")
                                                                 or p in members or p in ("str", "float", "int"))))


def _describe(err: dict[str, Any], cls: type[ScenarioModel]) -> str:
    loc = _clean_loc(err["loc"])
    key = _loc(loc)
    kind = err["type"]
    value = err.get("input")
    msg = str(err["msg"]).removeprefix("Value error, ")
    if kind == "missing":
        return f"{key}: missing (required)"
    if kind == "extra_forbidden":
        fields = _fields_at(cls, loc[:-1])
        return f"{key} = {value!r}: unknown key; valid keys here are {', '.join(fields)}"
    if kind == "finite_number":
        return f"{key} = {value!r}: must be finite (not NaN or infinity)"
    if kind in ("model_type", "model_attributes_type", "dict_type"):
        return f"{key} = {value!r}: expected a table ([{key}] with keys)"
    if kind.endswith("_type") or kind.endswith("_parsing"):
        return f"{key} = {value!r}: wrong type ({msg.lower()})"
    if kind == "literal_error":
        return f"{key} = {value!r}: {msg.lower()}"
    if isinstance(value, dict):
        return f"{key}: {msg}" if loc else msg
    return f"{key} = {value!r}: {msg}"


def _fields_at(cls: type[BaseModel], loc: tuple[Any, ...]) -> list[str]:
    for part in loc:
        field = cls.model_fields.get(str(part))
        ann = getattr(field, "annotation", None)
        # an optional table (``T | None``): the model among the union's members
        ann = next((a for a in get_args(ann) if isinstance(a, type) and issubclass(a, BaseModel)), ann)
        if not (isinstance(ann, type) and issubclass(ann, BaseModel)):
            return []
        cls = ann
    return list(cls.model_fields)


def parse_scenario(data: Any, source: str = "scenario") -> ScenarioModel:
    """Validate parsed TOML ``data``; raise :class:`ScenarioError` with one line naming the problem.

    Parameters
    ----------
    data : dict
        The parsed file: a table with ``analysis`` (a registered name, or an older alias) and
        that analysis's tables.
    source : str
        What to name in messages (the file name).

    Returns
    -------
    ScenarioModel
        The validated scenario of the analysis it names.

    Raises
    ------
    ScenarioError
        With one line naming the key, the value and the valid range (or the valid keys).
    """
    from .registry import BUILTIN, analyses, analysis_module, resolve_name

    named = data.get("analysis") if isinstance(data, dict) else None
    named = resolve_name(named) if isinstance(named, str) else None
    # the one model needed (each package registers its model in its module ``scenario``); for a
    # sweep, or a name to refuse with the list of valid ones, every model
    known = named in BUILTIN or named in analyses()
    if not known or analysis_module(named, "scenario") is None or named not in SCENARIO_TYPES:
        import esail.sweep.scenario  # noqa: F401  (registers analysis = "sweep")

        for name in analyses():
            analysis_module(name, "scenario")
    if not isinstance(data, dict):
        raise ScenarioError(f"{source}: expected a TOML table at the top level")
    kinds = ", ".join(repr(k) for k in SCENARIO_TYPES)
    if "analysis" not in data:
        raise ScenarioError(f"{source}: analysis: missing (required); valid values are {kinds}")
    kind = data["analysis"]
    if isinstance(kind, str) and kind not in SCENARIO_TYPES and resolve_name(kind) in SCENARIO_TYPES:
        kind = resolve_name(kind)  # an older name of an analysis (``aep``, ``dnko``) still reads
        data = {**data, "analysis": kind}
    if not isinstance(kind, str) or kind not in SCENARIO_TYPES:
        raise ScenarioError(f"{source}: analysis = {kind!r}: unknown; valid values are {kinds}")
    cls = SCENARIO_TYPES[kind]
    try:
        return cls.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors()
        # For a value that may take several forms (a list or a {start, stop, num} table), the
        # "wrong type" errors of the forms it does not take say nothing useful: prefer the others.
        errors.sort(key=lambda e: e["type"].endswith("_type") or e["type"] == "model_type")
        first = errors[0]
        more = len({_clean_loc(e["loc"]) for e in errors}) - 1
        tail = f" (and {more} more problem{'s' if more > 1 else ''})" if more else ""
        raise ScenarioError(f"{source}: {_describe(first, cls)}{tail}") from None


def load_scenario(path: str | Path) -> ScenarioModel:
    """Read and validate the TOML scenario file at ``path``.

    Parameters
    ----------
    path : str or pathlib.Path
        The scenario file.

    Returns
    -------
    ScenarioModel
        The validated scenario.

    Raises
    ------
    ScenarioError
        When the file is missing, unreadable, not UTF-8 TOML, or not a valid scenario.
    """
    p = Path(path)
    try:
        raw = p.read_bytes()
    except FileNotFoundError:
        raise ScenarioError(f"{path}: no such scenario file") from None
    except IsADirectoryError:
        raise ScenarioError(f"{path}: is a directory, not a scenario file") from None
    except OSError as exc:
        raise ScenarioError(f"{path}: cannot read ({exc.strerror})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise ScenarioError(f"{path}: not a text (UTF-8) file") from None
    if not text.strip():
        raise ScenarioError(f"{path}: empty file; a scenario needs at least analysis = \"...\"")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{path}: not valid TOML ({exc})") from None
    return parse_scenario(data, str(path))


# --- value forms shared by the analyses ---------------------------------------------------
class RangeSpec(ScenarioModel):
    """``{ start = ..., stop = ..., num = ... }``: ``num`` evenly spaced values, both ends included.

    Parameters
    ----------
    start, stop : float
        The first and last values, in the key's unit.
    num : int
        The number of values, [1, 1e7].
    """

    start: float
    stop: float
    num: Annotated[int, AfterValidator(lambda v: _int_range(v, 1, 10_000_000))]

    def values(self) -> list[float]:
        """The ``num`` values from ``start`` to ``stop``."""
        import numpy as np

        return np.linspace(self.start, self.stop, self.num).tolist()
