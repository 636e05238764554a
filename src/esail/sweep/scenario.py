"""Scenario files of the sweep layer: ``analysis = "sweep"``.

A sweep names a registered target (:mod:`esail.sweep.targets`), fixes some of its parameters,
varies others over a grid and/or draws them at random::

    analysis = "sweep"
    target = "thrust"
    [fixed]
    model = "refined"
    [grid]
    alpha_n_deg = { start = 0.0, stop = 90.0, num = 91 }
    [monte_carlo]
    samples = 1000
    params.r_au = { dist = "uniform", low = 0.5, high = 1.5 }

Every value is checked against the target's quantity for that key (its unit and range).
"""

from __future__ import annotations

import inspect
import math
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, field_validator, model_validator

from ..scenario import RangeSpec, ScenarioModel, _int_range, register_scenario

__all__ = ["DistSpec", "MonteCarloSpec", "RunSpec", "SweepScenario"]

_DIST_FIELDS = {"uniform": ("low", "high"), "normal": ("mean", "std"), "lognormal": ("median", "sigma"),
                "gamma": ("mean", "std")}


class DistSpec(ScenarioModel):
    """A random parameter of ``[monte_carlo.params]``, in the unit of its key.

    Parameters
    ----------
    dist : str
        ``"uniform"`` (give low, high), ``"normal"`` (mean, std), ``"lognormal"`` (median,
        sigma) or ``"gamma"`` (mean, std).
    low, high : float, optional
        Bounds of a uniform distribution (low < high).
    mean, std : float, optional
        Mean and standard deviation (> 0) of a normal or gamma distribution (gamma: mean > 0).
    median : float, optional
        Median (> 0) of a lognormal distribution.
    sigma : float, optional
        Standard deviation (> 0) of the logarithm of a lognormal distribution [-].
    """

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
        """The distribution's two parameters, in the order :class:`~esail.sweep.targets.Distribution` takes.

        Returns
        -------
        tuple of float
            (low, high), (mean, std) or (median, sigma).
        """
        a, b = (getattr(self, k) for k in _DIST_FIELDS[self.dist])
        return float(a), float(b)


class MonteCarloSpec(ScenarioModel):
    """``[monte_carlo]``: how many random points, and the random parameters.

    Parameters
    ----------
    samples : int
        Number of points (with a grid: per grid point), 1 to 10^8.
    params : dict of str to DistSpec
        Scenario key -> its distribution.
    """

    samples: Annotated[int, AfterValidator(lambda v: _int_range(v, 1, 100_000_000))]
    params: dict[str, DistSpec] = {}


class RunSpec(ScenarioModel):
    """``[run]``: seed, batching and continuation chain.

    Parameters
    ----------
    seed : int
        Seed of the points' random generators, 0 to 2^63 - 1.
    batch_size : int, optional
        Points per task; default automatic.
    chain : str, optional
        A ``[grid]`` key along which points form continuation chains.
    """

    seed: Annotated[int, AfterValidator(lambda v: _int_range(v, 0, 2**63 - 1))] = 0
    batch_size: Annotated[int, AfterValidator(lambda v: _int_range(v, 1, 10_000_000))] | None = None
    chain: str | None = None


@register_scenario("sweep")
class SweepScenario(ScenarioModel):
    """A sweep (``esail sweep``): a target, fixed parameters, a grid and/or Monte Carlo samples.

    Parameters
    ----------
    analysis : str
        ``"sweep"``.
    target : str
        A registered sweep target (:func:`esail.sweep.all_targets`).
    fixed : dict of str to float or str
        Target parameters held fixed, scenario key (with its unit) -> value.
    grid : dict of str to list of float or RangeSpec
        Swept parameters, scenario key -> values (a cartesian grid, first key slowest).
    monte_carlo : MonteCarloSpec, optional
        Random points.
    run : RunSpec
        Seed, batching and chain.
    """

    analysis: Literal["sweep"]
    target: str
    fixed: dict[str, float | str] = {}
    grid: dict[str, list[float] | RangeSpec] = {}
    monte_carlo: MonteCarloSpec | None = None
    run: RunSpec = RunSpec()

    @field_validator("target")
    @classmethod
    def _known_target(cls, v: str) -> str:
        from .targets import all_targets

        TARGETS = all_targets()
        if v not in TARGETS:
            raise ValueError(f"unknown sweep target; valid names are {', '.join(TARGETS)}")
        return v

    @model_validator(mode="after")
    def _consistent(self) -> "SweepScenario":
        from .targets import get_target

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
        """The target, the design and the fixed SI parameters, ready for :func:`esail.sweep.run_sweep`.

        Returns
        -------
        target : Target
            The registered target.
        design : Design
            The points, in SI units.
        fixed : dict
            SI argument name -> value of every parameter not swept (the target's defaults
            included).
        """
        import numpy as np

        from . import grid as make_grid
        from . import monte_carlo as make_mc
        from . import point_list
        from .targets import Distribution, Sampler, get_target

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
    if not p.contains(v):
        raise ValueError(f"{key} = {v!r}: outside the valid range {p.range_text()}")
