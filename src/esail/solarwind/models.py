"""The distributions of the daily solar-wind dynamic pressure at 1 au [Pa].

Each model draws from a ``numpy.random.Generator`` (``draw(rng, n)`` [Pa]) and gives its
``cdf(p)`` and ``mean`` [Pa]; :mod:`esail.solarwind` describes the choice of models.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..constants import NPA
from ..errors import InputError, check_finite, check_range

__all__ = [
    "PressureModel", "EmpiricalPressure", "SequencePressure", "LognormalPressure", "GammaPressure",
    "TabulatedPressure", "ScaledPressure", "P_MAX",
]

P_MAX = 1.0e-6                   # Pa (1000 nPa): a bound against unit slips (measured daily values: 0.1-20 nPa)


class PressureModel:
    """A distribution of the daily dynamic pressure at 1 au [Pa].

    Subclasses implement ``draw(rng, n)`` (n values [Pa], independent unless the model says
    otherwise), ``cdf(p)`` and ``mean`` [Pa], and set ``name``.

    Attributes
    ----------
    name : str
        The model's name in :data:`MODEL_NAMES` (``"scaled"`` for :class:`ScaledPressure`).
    mean : float
        The mean pressure [Pa].
    """

    name = "?"

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """Draw ``n`` daily pressures.

        Parameters
        ----------
        rng : numpy.random.Generator
            The random generator (seed it for a reproducible run).
        n : int
            The number of values, >= 0.

        Returns
        -------
        numpy.ndarray
            ``n`` pressures [Pa], independent unless the model says otherwise.

        Raises
        ------
        InputError
            If ``n`` is not a whole number >= 0.
        """
        raise NotImplementedError

    def cdf(self, p: Any) -> Any:
        """The probability of a daily pressure below ``p``.

        Parameters
        ----------
        p : float or array_like
            Pressure [Pa].

        Returns
        -------
        float or numpy.ndarray
            P(pressure < p), in [0, 1], of the shape of ``p``.

        Raises
        ------
        InputError
            If ``p`` is not finite.
        """
        raise NotImplementedError

    mean: float   # [Pa], a field or a property of each model

    def describe(self) -> str:
        """A one-line description with the model's parameters in nPa (for reports and logs).

        Returns
        -------
        str
            For example ``"lognormal (median 1.234 nPa, sigma 0.567)"``.
        """
        return self.name

    @staticmethod
    def _n(n: Any) -> int:
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
            raise InputError(f"n = {n!r}: the number of draws must be a whole number >= 0")
        return int(n)


def _positive_samples(name: str, values: Any) -> np.ndarray:
    v = np.asarray(check_finite(name, values), dtype=float).ravel()
    if v.size and v.max() > P_MAX:
        raise InputError(f"{name} = {float(v.max())!r} Pa: above {P_MAX:g} Pa (1000 nPa); are the values in Pa?")
    if v.size < 2:
        raise InputError(f"{name}: {v.size} value(s); an empirical distribution needs at least 2")
    if np.any(v <= 0):
        raise InputError(f"{name} = {float(v[v <= 0][0])!r} Pa: pressures must be > 0 (the model's support "
                         f"must lie in (0, inf) Pa)")
    return v


@dataclass(frozen=True, eq=False)
class EmpiricalPressure(PressureModel):
    """The empirical distribution of measured pressures ``values`` [Pa], drawn with replacement.

    Parameters
    ----------
    values : array_like
        The measured pressures [Pa]: at least 2, each > 0 and at most 1e-6 Pa (1000 nPa).
    label : str, optional
        The name shown by :meth:`describe`.

    Raises
    ------
    InputError
        If ``values`` has fewer than 2 values, a value that is not finite, <= 0, or above
        1e-6 Pa (a unit slip).
    """

    values: np.ndarray = field(repr=False)
    label: str = "empirical"
    name = "empirical"

    def __post_init__(self) -> None:
        v = _positive_samples("values", self.values)
        object.__setattr__(self, "values", v)
        object.__setattr__(self, "_sorted", np.sort(v))

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` of the measured values drawn with replacement [Pa] (see :meth:`PressureModel.draw`)."""
        return self.values[rng.integers(0, self.values.size, self._n(n))]

    def cdf(self, p: Any) -> Any:
        """The fraction of measured values below ``p`` [Pa] (see :meth:`PressureModel.cdf`)."""
        p = check_finite("p", p)
        return np.searchsorted(self._sorted, p, side="left") / self._sorted.size

    @property
    def mean(self) -> float:
        """The mean of the measured values [Pa]."""
        return float(self.values.mean())

    def describe(self) -> str:
        """The label, the number of values and their mean [nPa]."""
        return f"{self.label} ({self.values.size} values, mean {self.mean / NPA:.3f} nPa)"

    def __repr__(self) -> str:
        return f"EmpiricalPressure(label={self.label!r}, n={self.values.size}, mean={self.mean!r})"


@dataclass(frozen=True, eq=False)
class SequencePressure(EmpiricalPressure):
    """The measured series in its own order, from a uniformly random start day.

    The draw wraps round the end of the series: consecutive legs see consecutive measured
    days, so slow episodes of low pressure are kept. ``cdf`` and ``mean`` are those of the
    values, as for :class:`EmpiricalPressure`.

    Parameters
    ----------
    values : array_like
        The measured pressures [Pa] in date order: at least 2, each > 0 and at most 1e-6 Pa.
    label : str, optional
        The name shown by :meth:`describe`.

    Raises
    ------
    InputError
        As :class:`EmpiricalPressure`.
    """

    label: str = "measured sequence"
    name = "sequence"

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` consecutive measured values from a random start day [Pa] (see :meth:`PressureModel.draw`)."""
        n = self._n(n)
        start = int(rng.integers(0, self.values.size))
        return self.values[(start + np.arange(n)) % self.values.size]

    def __repr__(self) -> str:
        return f"SequencePressure(label={self.label!r}, n={self.values.size}, mean={self.mean!r})"


@dataclass(frozen=True)
class LognormalPressure(PressureModel):
    """ln p normal: ``median`` [Pa] = exp(mean of ln p), ``sigma`` = standard deviation of ln p.

    Parameters
    ----------
    median : float
        The median pressure [Pa], in (0, 1e-6].
    sigma : float
        The standard deviation of ln p [-], in (0, 5].

    Raises
    ------
    InputError
        If ``median`` or ``sigma`` is outside its range.
    """

    median: float
    sigma: float
    name = "lognormal"

    def __post_init__(self) -> None:
        object.__setattr__(self, "median", float(check_range("median", self.median, 0.0, P_MAX, lo_open=True, unit="Pa")))
        object.__setattr__(self, "sigma", float(check_range("sigma", self.sigma, 0.0, 5.0, lo_open=True)))

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` independent lognormal pressures [Pa] (see :meth:`PressureModel.draw`)."""
        return rng.lognormal(math.log(self.median), self.sigma, self._n(n))

    def cdf(self, p: Any) -> Any:
        """The lognormal CDF at ``p`` [Pa] (see :meth:`PressureModel.cdf`)."""
        from scipy.special import ndtr

        p = np.asarray(check_finite("p", p), dtype=float)
        with np.errstate(divide="ignore"):
            z = (np.log(np.maximum(p, 0.0)) - math.log(self.median)) / self.sigma
        return ndtr(z)

    @property
    def mean(self) -> float:
        """The mean, median exp(sigma^2 / 2) [Pa]."""
        return self.median * math.exp(0.5 * self.sigma**2)

    def describe(self) -> str:
        """The median [nPa] and sigma."""
        return f"lognormal (median {self.median / NPA:.3f} nPa, sigma {self.sigma:.3f})"


@dataclass(frozen=True)
class GammaPressure(PressureModel):
    """Gamma distribution with ``mean`` [Pa] and standard deviation ``std`` [Pa].

    The shape is (mean/std)^2 and the scale std^2/mean [Pa].

    Parameters
    ----------
    mean : float
        The mean pressure [Pa], in (0, 1e-6].
    std : float
        The standard deviation [Pa], in (0, 1e-6].

    Raises
    ------
    InputError
        If ``mean`` or ``std`` is outside its range, or the shape (mean/std)^2 is outside
        [1e-3, 1e6].
    """

    mean: float
    std: float
    name = "gamma"

    def __post_init__(self) -> None:
        object.__setattr__(self, "mean", float(check_range("mean", self.mean, 0.0, P_MAX, lo_open=True, unit="Pa")))
        object.__setattr__(self, "std", float(check_range("std", self.std, 0.0, P_MAX, lo_open=True, unit="Pa")))
        ratio = self.mean / self.std
        if not 10**-1.5 <= ratio <= 1e3:
            raise InputError(f"std = {self.std!r} Pa with mean = {self.mean!r} Pa: the shape (mean/std)^2 must lie "
                             "in [1e-3, 1e6]")

    @property
    def shape(self) -> float:
        """The shape parameter (mean/std)^2 [-]."""
        return (self.mean / self.std) ** 2

    @property
    def scale(self) -> float:
        """The scale parameter std^2/mean [Pa]."""
        return self.std**2 / self.mean

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` independent gamma-distributed pressures [Pa] (see :meth:`PressureModel.draw`)."""
        return rng.gamma(self.shape, self.scale, self._n(n))

    def cdf(self, p: Any) -> Any:
        """The gamma CDF at ``p`` [Pa] (see :meth:`PressureModel.cdf`)."""
        from scipy.special import gammainc

        p = np.asarray(check_finite("p", p), dtype=float)
        return gammainc(self.shape, np.maximum(p, 0.0) / self.scale)

    def describe(self) -> str:
        """The mean and std [nPa] and the shape."""
        return f"gamma (mean {self.mean / NPA:.3f} nPa, std {self.std / NPA:.3f} nPa, shape {self.shape:.3f})"


@dataclass(frozen=True, eq=False)
class TabulatedPressure(PressureModel):
    """A user-given distribution: CDF values ``cdf_values`` at pressures ``p`` [Pa], linear between.

    Draws invert the piecewise-linear CDF (a piecewise-uniform density).

    Parameters
    ----------
    p : array_like
        The pressures [Pa]: at least 2, strictly increasing, ``p[0] > 0``, ``p[-1] <= 1e-6``.
    cdf_values : array_like
        The CDF at ``p`` [-], as many values, non-decreasing from exactly 0 to exactly 1.
    label : str, optional
        The name shown by :meth:`describe`.

    Raises
    ------
    InputError
        If the table breaks one of these rules or holds a value that is not finite.
    """

    p: np.ndarray = field(repr=False)
    cdf_values: np.ndarray = field(repr=False)
    label: str = "tabulated"
    name = "tabulated"

    def __post_init__(self) -> None:
        p = np.asarray(check_finite("p", self.p), dtype=float).ravel()
        c = np.asarray(check_finite("cdf", self.cdf_values), dtype=float).ravel()
        if p.size < 2 or p.size != c.size:
            raise InputError(f"p and cdf have {p.size} and {c.size} values: need the same number, at least 2")
        if p[0] <= 0:
            raise InputError(f"p[0] = {float(p[0])!r} Pa: the support must lie in (0, inf) Pa")
        if p[-1] > P_MAX:
            raise InputError(f"p[-1] = {float(p[-1])!r} Pa: above {P_MAX:g} Pa (1000 nPa); are the values in Pa?")
        if not np.all(np.diff(p) > 0):
            raise InputError("p: must be strictly increasing")
        if c[0] != 0.0 or c[-1] != 1.0 or np.any(np.diff(c) < 0):
            raise InputError(f"cdf = [{float(c[0])!r}, ..., {float(c[-1])!r}]: must rise (non-decreasing) from 0 to 1")
        object.__setattr__(self, "p", p)
        object.__setattr__(self, "cdf_values", c)

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` pressures by inverting the piecewise-linear CDF [Pa] (see :meth:`PressureModel.draw`)."""
        return np.interp(rng.random(self._n(n)), self.cdf_values, self.p)

    def cdf(self, p: Any) -> Any:
        """The piecewise-linear CDF at ``p`` [Pa]: 0 below ``p[0]``, 1 above ``p[-1]``."""
        return np.interp(check_finite("p", p), self.p, self.cdf_values, left=0.0, right=1.0)

    @property
    def mean(self) -> float:
        """The mean of the piecewise-uniform density [Pa]."""
        # piecewise-linear CDF = piecewise-uniform density: mean of each piece is its midpoint
        w = np.diff(self.cdf_values)
        return float(np.sum(w * 0.5 * (self.p[1:] + self.p[:-1])))

    def describe(self) -> str:
        """The label, the number of points and the mean [nPa]."""
        return f"{self.label} ({self.p.size} points, mean {self.mean / NPA:.3f} nPa)"

    def __repr__(self) -> str:
        return f"TabulatedPressure(label={self.label!r}, n={self.p.size}, mean={self.mean!r})"


@dataclass(frozen=True)
class ScaledPressure(PressureModel):
    """``base`` with every pressure multiplied by ``factor``.

    Parameters
    ----------
    base : PressureModel
        The model scaled.
    factor : float
        The factor on every pressure [-] (:func:`pressure_model` accepts (0, 100]).
    """

    base: PressureModel
    factor: float
    name = "scaled"

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` pressures of ``base`` times ``factor`` [Pa] (see :meth:`PressureModel.draw`)."""
        return self.base.draw(rng, n) * self.factor

    def cdf(self, p: Any) -> Any:
        """The CDF of ``base`` at ``p / factor`` (``p`` [Pa])."""
        return self.base.cdf(np.asarray(check_finite("p", p), dtype=float) / self.factor)

    @property
    def mean(self) -> float:
        """The mean of ``base`` times ``factor`` [Pa]."""
        return self.base.mean * self.factor

    def describe(self) -> str:
        """The description of ``base`` and the factor."""
        return f"{self.base.describe()} x {self.factor:g}"
