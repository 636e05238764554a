"""Scenario files: TOML validated by pydantic models.

A scenario names its analysis (``analysis = "thrust"``) and holds that analysis's inputs with
units in the key names (``a_c_mm_s2``, ``alpha_max_deg``). Unknown keys, missing fields, wrong
types and out-of-range values are rejected with one message naming the key, the value and
the valid range. Each analysis registers its scenario model with :func:`register_scenario`.
"""

from __future__ import annotations

import inspect
import math
import tomllib
from pathlib import Path
from typing import Annotated, Any, Callable, Literal

from pydantic import AfterValidator, BaseModel, ConfigDict, ValidationError, field_validator, model_validator

from .constants import DEG, MM_S2
from .errors import InputError

__all__ = [
    "ScenarioError", "ScenarioModel", "ranged", "register_scenario", "SCENARIO_TYPES",
    "load_scenario", "parse_scenario", "ThrustModelSpec", "ThrustScenario",
]


class ScenarioError(InputError):
    """A scenario file that cannot be used; the message is one line."""


class ScenarioModel(BaseModel):
    """Base of every scenario table: no unknown keys, no type coercion, no NaN or infinity."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


def ranged(lo: float = -math.inf, hi: float = math.inf, unit: str = "", *, lo_open: bool = False,
           hi_open: bool = False) -> Any:
    """A float type limited to [lo, hi] (open ends as asked); the error states the range.

    Parameters
    ----------
    lo, hi : float
        The bounds, in the key's unit.
    unit : str
        The key's unit, written after the range in the message.
    lo_open, hi_open : bool
        Whether the lower / upper bound is excluded.

    Returns
    -------
    typing.Annotated
        ``float`` with a validator. A quantity used by more than one front end is better
        declared as an :class:`esail.params.Quantity` (its :meth:`~esail.params.Quantity.field`).
    """

    def check(v: float) -> float:
        bad = (v <= lo if lo_open else v < lo) or (v >= hi if hi_open else v > hi)
        if bad:
            u = f" {unit}" if unit else ""
            raise ValueError(
                f"outside the valid range {'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}{u}"
            )
        return float(v)

    return Annotated[float, AfterValidator(check)]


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


# --- thrust models -----------------------------------------------------------------------
# scenario key -> (constructor argument, factor to SI)
_MODEL_OPTIONS = {"alpha_max_deg": ("alpha_max", DEG), "exponent": ("exponent", 1.0),
                  "gamma_90": ("gamma_90", 1.0), "P": ("P", 1.0)}


def _model_names() -> tuple[str, ...]:
    from .thrust import model_names

    return model_names()


class ThrustModelSpec(ScenarioModel):
    """``[model]``: a registered thrust model and its options."""

    name: str
    a_c_mm_s2: ranged(0.0, 1000.0, "mm/s^2", lo_open=True) = 1.0
    alpha_max_deg: ranged(0.0, 45.0, "deg", lo_open=True) | None = None
    exponent: ranged(0.0, 3.0, lo_open=True) | None = None
    gamma_90: ranged(0.0, 1.0, lo_open=True, hi_open=True) | None = None
    P: ranged(2.0 / 3.0, 1.0) | None = None

    @field_validator("name")
    @classmethod
    def _known(cls, v: str) -> str:
        names = _model_names()
        if v not in names:
            raise ValueError(f"unknown thrust model; valid names are {', '.join(names)}")
        return v

    @model_validator(mode="after")
    def _options_fit_model(self) -> "ThrustModelSpec":
        allowed = self.allowed_options(self.name)
        for key in _MODEL_OPTIONS:
            if getattr(self, key) is not None and key not in allowed:
                raise ValueError(
                    f"{key} is not an option of model {self.name!r} (its options: {', '.join(allowed) or 'none'})"
                )
        return self

    @staticmethod
    def allowed_options(name: str) -> tuple[str, ...]:
        from .thrust import REGISTRY

        args = inspect.signature(REGISTRY[name].__init__).parameters
        return tuple(key for key, (arg, _) in _MODEL_OPTIONS.items() if arg in args)

    def build(self) -> Any:
        """The :class:`esail.thrust.ThrustModel` this table describes."""
        from .thrust import get_model

        kwargs = {arg: getattr(self, key) * f for key, (arg, f) in _MODEL_OPTIONS.items()
                  if getattr(self, key) is not None}
        return get_model(self.name, a_c=self.a_c_mm_s2 * MM_S2, **kwargs)


class ThrustTableSpec(ScenarioModel):
    """``[table]``: how to sample the pitch angle."""

    num: Annotated[int, AfterValidator(lambda v: _int_range(v, 2, 100_001))] = 181
    signed: bool = False


def _int_range(v: int, lo: int, hi: int) -> int:
    if not lo <= v <= hi:
        raise ValueError(f"outside the valid range [{lo}, {hi}]")
    return v


@register_scenario("thrust")
class ThrustScenario(ScenarioModel):
    """A thrust-model tabulation (``esail thrust``)."""

    analysis: Literal["thrust"]
    model: ThrustModelSpec
    table: ThrustTableSpec = ThrustTableSpec()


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
    from .registry import analyses, analysis_module, canonical_name

    for name in analyses():  # each analysis package registers its scenario model in its module ``scenario``
        analysis_module(name, "scenario")
    if not isinstance(data, dict):
        raise ScenarioError(f"{source}: expected a TOML table at the top level")
    kinds = ", ".join(repr(k) for k in SCENARIO_TYPES)
    if "analysis" not in data:
        raise ScenarioError(f"{source}: analysis: missing (required); valid values are {kinds}")
    kind = data["analysis"]
    if isinstance(kind, str) and kind not in SCENARIO_TYPES:
        try:  # an older name of an analysis (``aep``, ``dnko``) still reads
            canonical = canonical_name(kind)
        except InputError:
            canonical = kind
        if canonical in SCENARIO_TYPES:
            kind = canonical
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


# --- sweeps ------------------------------------------------------------------------------
class RangeSpec(ScenarioModel):
    """``{ start = ..., stop = ..., num = ... }``: ``num`` evenly spaced values, both ends included."""

    start: float
    stop: float
    num: Annotated[int, AfterValidator(lambda v: _int_range(v, 1, 10_000_000))]

    def values(self) -> list[float]:
        import numpy as np

        return np.linspace(self.start, self.stop, self.num).tolist()


_DIST_FIELDS = {"uniform": ("low", "high"), "normal": ("mean", "std"), "lognormal": ("median", "sigma"),
                "gamma": ("mean", "std")}


class DistSpec(ScenarioModel):
    """A random parameter: uniform(low, high), normal(mean, std), lognormal(median, sigma) or
    gamma(mean, std), in the unit of its key."""

    dist: Literal["uniform", "normal", "lognormal", "gamma"]
    low: float | None = None
    high: float | None = None
    mean: float | None = None
    std: float | None = None
    median: float | None = None
    sigma: float | None = None

    @model_validator(mode="after")
    def _fields_fit(self) -> "DistSpec":
        need = _DIST_FIELDS[self.dist]
        for k in ("low", "high", "mean", "std", "median", "sigma"):
            given = getattr(self, k) is not None
            if given and k not in need:
                raise ValueError(f"{k} is not a parameter of a {self.dist} distribution (it takes {', '.join(need)})")
            if not given and k in need:
                raise ValueError(f"a {self.dist} distribution needs {', '.join(need)}; {k} is missing")
        a, b = (getattr(self, k) for k in need)
        if self.dist == "uniform" and not a < b:
            raise ValueError(f"uniform: low = {a} must be below high = {b}")
        if self.dist in ("normal", "gamma", "lognormal") and b <= 0:
            raise ValueError(f"{need[1]} = {b}: must be > 0")
        if self.dist in ("lognormal", "gamma") and a <= 0:
            raise ValueError(f"{need[0]} = {a}: must be > 0")
        return self

    def ab(self) -> tuple[float, float]:
        a, b = (getattr(self, k) for k in _DIST_FIELDS[self.dist])
        return float(a), float(b)


class MonteCarloSpec(ScenarioModel):
    samples: Annotated[int, AfterValidator(lambda v: _int_range(v, 1, 100_000_000))]
    params: dict[str, DistSpec] = {}


class RunSpec(ScenarioModel):
    seed: Annotated[int, AfterValidator(lambda v: _int_range(v, 0, 2**63 - 1))] = 0
    batch_size: Annotated[int, AfterValidator(lambda v: _int_range(v, 1, 10_000_000))] | None = None
    chain: str | None = None


@register_scenario("sweep")
class SweepScenario(ScenarioModel):
    """A sweep (``esail sweep``): a target, fixed parameters, a grid and/or Monte Carlo samples."""

    analysis: Literal["sweep"]
    target: str
    fixed: dict[str, float | str] = {}
    grid: dict[str, list[float] | RangeSpec] = {}
    monte_carlo: MonteCarloSpec | None = None
    run: RunSpec = RunSpec()

    @field_validator("target")
    @classmethod
    def _known_target(cls, v: str) -> str:
        from .sweep.targets import all_targets

        TARGETS = all_targets()
        if v not in TARGETS:
            raise ValueError(f"unknown sweep target; valid names are {', '.join(TARGETS)}")
        return v

    @model_validator(mode="after")
    def _consistent(self) -> "SweepScenario":
        from .sweep.targets import get_target

        t = get_target(self.target)
        valid = ", ".join(t.params)
        mc = self.monte_carlo.params if self.monte_carlo else {}
        seen: dict[str, str] = {}
        for where, keys in (("fixed", self.fixed), ("grid", self.grid), ("monte_carlo.params", mc)):
            for k in keys:
                if k not in t.params:
                    raise ValueError(f"{where}.{k}: not a parameter of target {self.target!r} (valid: {valid})")
                if k in seen:
                    raise ValueError(f"{k} is given in both {seen[k]} and {where}")
                seen[k] = where
        for k, v in self.fixed.items():
            _check_param(t.params[k], f"fixed.{k}", v)
        for k, v in self.grid.items():
            vals = v.values() if isinstance(v, RangeSpec) else v
            if not vals:
                raise ValueError(f"grid.{k} = []: empty range")
            for x in vals:
                _check_param(t.params[k], f"grid.{k}", x)
        for k in mc:
            if t.params[k].choices:
                raise ValueError(f"monte_carlo.params.{k}: a name cannot be random")
        if not self.grid and self.monte_carlo is None:
            raise ValueError("nothing to sweep: give [grid] and/or [monte_carlo]")
        if self.run.chain is not None and self.run.chain not in self.grid:
            raise ValueError(f"run.chain = {self.run.chain!r}: not a [grid] parameter (grid: {', '.join(self.grid) or 'none'})")
        required = [p.name for p in inspect.signature(t.fn).parameters.values()
                    if p.default is inspect.Parameter.empty and p.kind is p.POSITIONAL_OR_KEYWORD]
        given = {t.params[k].si_name for k in {**t.defaults, **seen}}
        missing = [k for k, prm in t.params.items() if prm.si_name in required and prm.si_name not in given]
        if missing:
            raise ValueError(f"target {self.target!r} needs {', '.join(missing)} (in [fixed], [grid] or [monte_carlo.params])")
        return self

    def build(self) -> tuple[Any, Any, dict[str, Any]]:
        """(target, design, fixed SI parameters) ready for :func:`esail.sweep.run_sweep`."""
        import numpy as np

        from .sweep import grid as make_grid
        from .sweep import monte_carlo as make_mc
        from .sweep import point_list
        from .sweep.targets import Distribution, Sampler, get_target

        t = get_target(self.target)

        def si(k: str, v: Any) -> Any:
            p = t.params[k]
            return v if isinstance(v, str) else float(v) * p.factor

        fixed = {t.params[k].si_name: si(k, v) for k, v in {**t.defaults, **self.fixed}.items()
                 if k not in self.grid and not (self.monte_carlo and k in self.monte_carlo.params)}
        axes = {t.params[k].si_name: [si(k, x) for x in (v.values() if isinstance(v, RangeSpec) else v)]
                for k, v in self.grid.items()}
        chain = t.params[self.run.chain].si_name if self.run.chain else None
        sampler = None
        if self.monte_carlo is not None:
            sampler = Sampler(tuple((t.params[k].si_name, Distribution(d.dist, *d.ab(), t.params[k].factor))
                                    for k, d in self.monte_carlo.params.items()))
        if axes and self.monte_carlo is None:
            design = make_grid(chain=chain, seed=self.run.seed, **axes)
        elif not axes:
            design = make_mc(self.monte_carlo.samples, sampler, seed=self.run.seed)
        else:  # every grid point repeated with its own samples
            g = make_grid(seed=self.run.seed, **axes)
            rows = [{**g.point(i), "sample": s} for i in range(g.n) for s in range(self.monte_carlo.samples)]
            d = point_list(rows, seed=self.run.seed)
            design = type(d)(d.params, d.n, None, sampler, d.seed, labels=("sample",))
        del np
        return t, design, fixed


def _check_param(p: Any, key: str, v: Any) -> None:
    if p.choices:
        if not isinstance(v, str) or v not in p.choices:
            raise ValueError(f"{key} = {v!r}: valid values are {', '.join(p.choices)}")
        return
    if isinstance(v, str):
        raise ValueError(f"{key} = {v!r}: wrong type, expected a number")
    if not math.isfinite(v):
        raise ValueError(f"{key} = {v!r}: must be finite")
    bad = (v <= p.lo if p.lo_open else v < p.lo) or v > p.hi
    if bad:
        u = f" {p.unit}" if p.unit else ""
        raise ValueError(f"{key} = {v!r}: outside the valid range {'(' if p.lo_open else '['}{p.lo:g}, {p.hi:g}]{u}")


# --- displaced orbits --------------------------------------------------------------------
class DnkoOrbitSpec(ScenarioModel):
    """``[orbit]``: one circular displaced orbit; give one of period_days, omega_deg_day, type2."""

    r_au: ranged(0.0, 1000.0, "au", lo_open=True)
    psi_deg: ranged(0.0, 90.0, "deg")
    period_days: ranged(0.0, 1e7, "days", lo_open=True) | None = None
    omega_deg_day: ranged(0.0, 1e4, "deg/day") | None = None
    type2: bool = False
    branch: Annotated[int, AfterValidator(lambda v: _int_range(v, 1, 2))] | None = None

    @model_validator(mode="after")
    def _one_rate(self) -> "DnkoOrbitSpec":
        given = [k for k in ("period_days", "omega_deg_day") if getattr(self, k) is not None] + (
            ["type2"] if self.type2 else [])
        if len(given) != 1:
            raise ValueError("give exactly one of period_days, omega_deg_day and type2 = true"
                             + (f" (got {', '.join(given)})" if given else ""))
        return self


class DnkoMapSpec(ScenarioModel):
    """``[map]``: the stability/feasibility map over elevation and w = (omega/omega_tilde)^2."""

    psi_deg: RangeSpec = RangeSpec(start=0.0, stop=90.0, num=361)
    w: RangeSpec = RangeSpec(start=0.0, stop=3.0, num=601)

    @model_validator(mode="after")
    def _ranges(self) -> "DnkoMapSpec":
        for key, spec, lo, hi in (("psi_deg", self.psi_deg, 0.0, 90.0), ("w", self.w, 0.0, 1e6)):
            for end in (spec.start, spec.stop):
                if not lo <= end <= hi:
                    raise ValueError(f"map.{key} = {end!r}: outside the valid range [{lo:g}, {hi:g}]")
        if self.psi_deg.num * self.w.num > 25_000_000:
            raise ValueError("map: at most 25 million grid points")
        return self


@register_scenario("dnko")
class DnkoScenario(ScenarioModel):
    """Displaced non-Keplerian orbits (``esail dnko``): design one orbit and/or map a region."""

    analysis: Literal["dnko"]
    model: ThrustModelSpec = ThrustModelSpec(name="refined")
    orbit: DnkoOrbitSpec | None = None
    map: DnkoMapSpec | None = None

    @model_validator(mode="after")
    def _something(self) -> "DnkoScenario":
        if self.orbit is None and self.map is None:
            raise ValueError("nothing to do: give [orbit] and/or [map]")
        return self
