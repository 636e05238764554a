"""How the random-wind Monte Carlo depends on the pressure model's lower tail.

The voltage saturates only on legs with p < p_sat = p_mean (V0 / V_max)^2 (0.195 nPa for the
paper's 2 nPa, 25 kV and 80 kV): a model's probability of such a pressure, and how far below p_sat
it reaches, is what drives the departure from the AEP. :func:`tail_sensitivity` runs the same
Monte Carlo (same seeds) for several models and tabulates the lower-tail probability beside the
distance statistics; :func:`pressure_tail` tabulates the models' CDFs near p_sat for a figure.
:func:`lognormal_family` gives lognormal models of one mean and growing spread, whose lower tail
grows from nothing to several per cent.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from ..errors import InputError, check_range
from ..solarwind import LognormalPressure, PressureModel
from .control import VoltageLaw
from .montecarlo import MonteCarloResult, run_monte_carlo

__all__ = ["SensitivityRow", "SensitivityStudy", "tail_sensitivity", "PressureTail", "pressure_tail",
           "lognormal_family"]


def lognormal_family(mean: float, sigmas: Sequence[float]) -> list[LognormalPressure]:
    """Lognormal models with mean ``mean`` and log-spreads ``sigmas`` (median = mean e^(-sigma^2/2)).

    Parameters
    ----------
    mean : float
        Mean pressure [Pa], > 0.
    sigmas : sequence of float
        sigma of ln p of each model [-].

    Returns
    -------
    list of LognormalPressure
        One model per sigma.
    """
    mean = float(check_range("mean", mean, 0.0, lo_open=True, unit="Pa"))
    return [LognormalPressure(mean * math.exp(-0.5 * s * s), s) for s in sigmas]


@dataclass(frozen=True, kw_only=True)
class SensitivityRow:
    """One pressure model of a :class:`SensitivityStudy`.

    Parameters
    ----------
    label : str
        The model's name.
    p_below_saturation : float
        Model probability of p < p_sat [-].
    tail_depth : float
        Model E[1 - sqrt(p/p_sat) | p < p_sat] [-]: the mean thrust shortfall of a saturated leg.
    saturated_fraction : float
        Saturated legs of all legs of the Monte Carlo [-].
    mean_distance : float
        Mean of the runs' time-mean distances [m].
    mean_max_distance : float
        Mean of the runs' largest distances [m].
    global_max_distance : float
        Largest distance of all runs [m].
    n_lost : int
        Runs that lost the point.
    result : MonteCarloResult
        The Monte Carlo.
    """
    label: str
    p_below_saturation: float     # -, model probability of p < p_sat
    tail_depth: float             # -, model E[1 - sqrt(p/p_sat) | p < p_sat]: the mean thrust shortfall of a saturated leg
    saturated_fraction: float     # -, of all legs of the Monte Carlo
    mean_distance: float          # m
    mean_max_distance: float      # m
    global_max_distance: float    # m
    n_lost: int
    result: MonteCarloResult = field(repr=False)


@dataclass(frozen=True)
class SensitivityStudy:
    """One row per pressure model; the same runs, seed and settings for all.

    Parameters
    ----------
    rows : tuple of SensitivityRow
        The models.
    saturation_pressure : float
        p_sat of the voltage law [Pa].
    runs : int
        Runs per model.
    seed : int
        The seed of every Monte Carlo.
    """

    rows: tuple[SensitivityRow, ...]
    saturation_pressure: float    # Pa
    runs: int
    seed: int


def _tail(model: PressureModel, p_sat: float, rng: np.random.Generator, n: int = 200_000) -> tuple[float, float]:
    prob = float(model.cdf(p_sat))
    if prob <= 0.0:
        return prob, 0.0
    x = model.draw(rng, n)
    low = x[x < p_sat]
    depth = float(np.mean(1.0 - np.sqrt(low / p_sat))) if low.size else math.nan
    return prob, depth


def tail_sensitivity(models: Sequence[PressureModel], labels: Sequence[str] | None = None, *, law: VoltageLaw = VoltageLaw(),
                     runs: int = 100, seed: int = 0, **options: Any) -> SensitivityStudy:
    """The Monte Carlo of :func:`run_monte_carlo` once per model, with the same ``runs`` and ``seed``.

    Parameters
    ----------
    models : sequence of PressureModel
        The pressure models (at least one).
    labels : sequence of str, optional
        Their names; default each model's description.
    law : VoltageLaw
        The voltage law (its saturation pressure sets the tail).
    runs : int
        Runs per model.
    seed : int
        Seed of every Monte Carlo.
    **options
        Further arguments of :func:`run_monte_carlo` (aep, feedback, duration, leg, workers, ...).

    Returns
    -------
    SensitivityStudy
        One row per model.

    Raises
    ------
    InputError
        When no model is given or the labels do not match the models.
    """
    if not len(models):
        raise InputError("models = []: give at least one pressure model")
    labels = list(labels) if labels is not None else [m.describe() for m in models]
    if len(labels) != len(models):
        raise InputError(f"labels has {len(labels)} entries for {len(models)} models")
    p_sat = law.saturation_pressure
    rows = []
    for m, lab in zip(models, labels):
        mc = run_monte_carlo(law=law, pressure=m, runs=runs, seed=seed, **options)
        prob, depth = _tail(m, p_sat, np.random.default_rng(12345))
        rows.append(SensitivityRow(label=lab, p_below_saturation=prob, tail_depth=depth,
                                   saturated_fraction=mc.saturated_fraction, mean_distance=mc.mean_distance,
                                   mean_max_distance=mc.mean_max_distance, global_max_distance=mc.global_max_distance,
                                   n_lost=mc.n_lost, result=mc))
    return SensitivityStudy(tuple(rows), p_sat, int(runs), int(seed))


@dataclass(frozen=True)
class PressureTail:
    """CDFs of pressure models on a pressure grid (for the lower-tail figure).

    Parameters
    ----------
    p : numpy.ndarray
        The pressure grid [Pa].
    cdf : numpy.ndarray
        (n_models, n_p) CDF values [-].
    labels : tuple of str
        The models' names.
    saturation_pressure : float
        p_sat [Pa].
    data : numpy.ndarray or None
        Measured pressures [Pa], sorted (their empirical CDF is drawn as steps).
    """

    p: np.ndarray                 # Pa
    cdf: np.ndarray               # (n_models, n_p)
    labels: tuple[str, ...]
    saturation_pressure: float    # Pa
    data: np.ndarray | None = None   # Pa, measured values (their empirical CDF is drawn as steps)


def pressure_tail(models: Sequence[PressureModel], labels: Sequence[str], p: Any, saturation_pressure: float,
                  data: Any = None) -> PressureTail:
    """Tabulate ``model.cdf(p)`` for each model.

    Parameters
    ----------
    models : sequence of PressureModel
        The models.
    labels : sequence of str
        Their names.
    p : array_like
        Pressures [Pa], > 0.
    saturation_pressure : float
        p_sat [Pa].
    data : array_like, optional
        Measured pressures [Pa].

    Returns
    -------
    PressureTail
        The table.
    """
    p = np.asarray(check_range("p", p, 0.0, lo_open=True, unit="Pa"), dtype=float)
    cdf = np.array([np.asarray(m.cdf(p), dtype=float) for m in models])
    return PressureTail(p, cdf, tuple(labels), float(saturation_pressure),
                        None if data is None else np.sort(np.asarray(data, dtype=float)))

