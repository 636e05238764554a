"""Monte Carlo over the solar-wind pressure (AEP Sec. IV-C), through :mod:`esail.sweep`.

Run i draws its leg pressures from the i-th child of ``SeedSequence(seed)``
(:func:`esail.sweep.point_rng`), the only random numbers it uses, so a seeded Monte Carlo gives the
same table serially, on a local cluster or on a remote one, and :func:`monte_carlo_run` can
re-run any single run with its full history (for figures).

* :func:`random_wind_point` -- one run as a sweep point function (SI keyword arguments; the sweep
  target ``aep-montecarlo`` of :mod:`esail.equilibria.targets`).
* :func:`run_monte_carlo` -- N runs; returns a :class:`MonteCarloResult` with the per-run table
  and the statistics: distribution of the maximum and of the time-mean distance, saturated-leg
  fraction, voltage statistics.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from enum import IntEnum
from functools import lru_cache
from typing import Any, Mapping

import numpy as np

from ..constants import DAY, KM, KV, MASS_RATIO_SUN_EARTH_MOON, SOLAR_WIND_PRESSURE_1AU, YEAR
from ..errors import InputError, check_range
from ..solarwind import PressureModel, pressure_model
from ..sweep import PointResult, monte_carlo, point_rng, run_sweep
from .control import Feedback, Perturbation, VoltageLaw
from .design import Aep, aep_at_distance, aep_for_acceleration
from .closed_loop import MAX_LEGS
from .random_wind import simulate_random_wind
from .results import RandomWindResult

__all__ = ["random_wind_point", "run_monte_carlo", "monte_carlo_run", "MonteCarloResult", "MonteCarloStatus",
           "MonteCarloOptions", "RandomWindSettings", "PAPER_RHO_SUN0", "OUTPUTS", "MC_SAMPLE_INTERVAL",
           "random_wind_run", "n_legs_for"]

PAPER_RHO_SUN0 = 0.980521     # AEP Sec. IV-C (a_c0 = 0.3 mm/s^2)
MC_SAMPLE_INTERVAL = 5.0 * DAY   # samples of a run, plus every leg edge (max distance within ~10 m of daily samples)

OUTPUTS = {
    "max_distance": "m, largest distance from the AEP (continuous solution)",
    "mean_distance": "m, time mean of the distance from the AEP",
    "final_distance": "m, distance at the end of the run",
    "t_max_distance": "s, time of the largest distance",
    "max_beta_variation": "-, max |beta - beta0| / beta0",
    "saturated_fraction": "-, fraction of legs with V_opt > V_max",
    "n_saturated": "-, number of saturated legs",
    "voltage_mean": "V, mean leg (feedforward) voltage",
    "voltage_std": "V, standard deviation of the leg voltage",
    "voltage_peak": "V, largest total voltage (feedback included) at the samples",
    "voltage_low": "V, smallest leg voltage",
    "pressure_mean": "Pa, mean of the drawn leg pressures",
    "t_lost": "s, when the run left the neighbourhood (nan: it did not)",
    "n_legs_integrated": "-, legs integrated after merging equal ones",
}


@lru_cache(maxsize=32)
def _named_model(name: str, convention: str, median: float | None, sigma: float | None, mean: float | None,
                 std: float | None, path: str | None, scale: float) -> PressureModel:
    return pressure_model(name, convention=convention, median=median, sigma=sigma, mean=mean, std=std, path=path,
                          scale=scale)


def _model(pressure: Any, **params: Any) -> PressureModel:
    if isinstance(pressure, PressureModel):
        return pressure
    if not isinstance(pressure, str):
        raise InputError(f"pressure_model = {pressure!r}: a model name or an esail.solarwind.PressureModel")
    return _named_model(pressure, params.get("convention", "omni"), params.get("median"), params.get("sigma"),
                        params.get("mean"), params.get("std"), params.get("path"), float(params.get("scale", 1.0)))


def _aep(rho_sun0: float | None, a_c0: float | None, mass_ratio: float) -> Aep:
    if rho_sun0 is not None and a_c0 is not None:
        raise InputError("give one of rho_sun0 and a_c0, not both")
    if a_c0 is not None:
        return aep_for_acceleration(a_c0, mass_ratio)
    return aep_at_distance(PAPER_RHO_SUN0 if rho_sun0 is None else rho_sun0, mass_ratio)


def n_legs_for(duration: float, leg: float) -> int:
    """Legs of a run: duration / leg rounded up (the last leg then overruns the duration slightly).

    Parameters
    ----------
    duration : float
        Length of the run [s], in (0, 1000 years].
    leg : float
        Length of a leg [s], in (0, duration].

    Returns
    -------
    int
        The number of legs, at least 1.

    Raises
    ------
    InputError
        When an input is outside its range or the run would have more than 10^6 legs.
    """
    duration = float(check_range("duration", duration, 0.0, 1000 * YEAR, lo_open=True, unit="s"))
    leg = float(check_range("leg", leg, 0.0, duration, lo_open=True, unit="s"))
    n = duration / leg
    if n > MAX_LEGS:
        raise InputError(f"leg = {leg!r} s: {n:.3g} legs in {duration:g} s; at most {MAX_LEGS:g} legs in a run")
    return max(1, int(math.ceil(n - 1e-9)))


@dataclass(frozen=True, kw_only=True)
class RandomWindSettings:
    """The settings of one random-wind run, SI (the keyword arguments of :func:`random_wind_run` and
    of the sweep target ``aep-montecarlo``); validated on construction.

    Parameters
    ----------
    rho_sun0 : float or None
        Sun-AEP distance over 1 au [-]; None: the paper's 0.980521 (unless ``a_c0`` is given).
    a_c0 : float or None
        Characteristic acceleration of the AEP [m/s^2] (instead of ``rho_sun0``).
    mass_ratio : float
        mu of the Sun-[Earth+Moon] problem [-].
    k1, k2 : float
        Feedback gains of Eq. (22) [-, canonical units].
    V0, V_max : float
        Nominal and largest grid voltage [V] (Eqs. 24-25).
    p_mean : float
        Mean pressure of Eq. (24) [Pa].
    cap : str
        What V_max caps: ``"total"`` or ``"feedforward"``.
    duration, leg : float
        Length of the run and of a leg [s].
    pressure_model : str or PressureModel
        A model name of :func:`esail.solarwind.pressure_model`, or a model.
    convention : str
        Pressure convention of the named model (``"omni"`` or ``"protons"``).
    p_median, p_sigma, p_model_mean, p_std : float or None
        Options of the named model: lognormal median [Pa] and sigma [-], gamma mean and
        standard deviation [Pa].
    pressure_path : str or None
        File of the ``samples`` / ``tabulated`` models.
    pressure_scale : float
        Factor on the drawn pressures [-].
    dx, dy, dz : float
        Insertion position error [m].
    dvx, dvy, dvz : float
        Insertion velocity error [m/s].
    sample_interval : float
        Time between samples [s] (leg edges are samples too).
    lost_distance : float or None
        Radius of the neighbourhood [m]; None: a quarter of the Earth-AEP distance.
    merge_legs : bool
        Integrate consecutive equal legs as one.
    """

    rho_sun0: float | None = None
    a_c0: float | None = None
    mass_ratio: float = MASS_RATIO_SUN_EARTH_MOON
    k1: float = 5.0
    k2: float = 0.0
    V0: float = 25.0 * KV
    V_max: float = 80.0 * KV
    p_mean: float = SOLAR_WIND_PRESSURE_1AU
    cap: str = "total"
    duration: float = 10.0 * YEAR
    leg: float = DAY
    pressure_model: Any = "empirical"
    convention: str = "omni"
    p_median: float | None = None
    p_sigma: float | None = None
    p_model_mean: float | None = None
    p_std: float | None = None
    pressure_path: str | None = None
    pressure_scale: float = 1.0
    dx: float = 1000.0 * KM
    dy: float = 1000.0 * KM
    dz: float = 0.0
    dvx: float = 1.0
    dvy: float = 1.0
    dvz: float = 0.0
    sample_interval: float = MC_SAMPLE_INTERVAL
    lost_distance: float | None = None
    merge_legs: bool = True

    def __post_init__(self) -> None:
        self.objects()
        self.model()

    def objects(self) -> tuple[Aep, Feedback, VoltageLaw, Perturbation, int]:
        """The validated objects of the run (built once for equal settings).

        Returns
        -------
        tuple
            ``(aep, feedback, law, perturbation, n_legs)``.

        Raises
        ------
        InputError
            When a setting is outside its range.
        """
        return _settings_objects((self.rho_sun0, self.a_c0, self.mass_ratio, self.k1, self.k2, self.V0, self.V_max,
                                  self.p_mean, self.cap, self.duration, self.leg, self.dx, self.dy, self.dz, self.dvx,
                                  self.dvy, self.dvz))

    def model(self) -> PressureModel:
        """The pressure model the legs are drawn from.

        Returns
        -------
        PressureModel
            ``pressure_model`` itself, or the named model with its options.

        Raises
        ------
        InputError
            When the name or an option is not valid.
        """
        return _model(self.pressure_model, convention=self.convention, median=self.p_median, sigma=self.p_sigma,
                      mean=self.p_model_mean, std=self.p_std, path=self.pressure_path, scale=self.pressure_scale)


def random_wind_run(rng: np.random.Generator, settings: RandomWindSettings | None = None, /,
                    **keywords: Any) -> RandomWindResult:
    """One random-wind run with its leg pressures drawn from ``rng``.

    Parameters
    ----------
    rng : numpy.random.Generator
        The run's generator (the only random numbers it uses).
    settings : RandomWindSettings, optional
        The run's settings; default :class:`RandomWindSettings` of ``keywords``.
    **keywords
        Fields of :class:`RandomWindSettings` (SI), replacing those of ``settings``.

    Returns
    -------
    RandomWindResult
        The run.

    Raises
    ------
    InputError
        When a setting is outside its range.
    """
    if settings is None:
        settings = RandomWindSettings(**keywords)
    elif keywords:
        settings = replace(settings, **keywords)
    aep, feedback, law, pert, n = settings.objects()
    pressures = np.asarray(settings.model().draw(rng, n), dtype=float)
    return simulate_random_wind(aep, feedback, law, pressures, settings.leg, perturbation=pert,
                                sample_interval=min(settings.sample_interval, n * settings.leg),
                                lost_distance=settings.lost_distance, merge_legs=settings.merge_legs)


@lru_cache(maxsize=64)
def _settings_objects(key: tuple) -> tuple[Aep, Feedback, VoltageLaw, Perturbation, int]:
    """The validated objects of a run's settings (the same for every run of a Monte Carlo: built once)."""
    rho_sun0, a_c0, mass_ratio, k1, k2, V0, V_max, p_mean, cap, duration, leg, dx, dy, dz, dvx, dvy, dvz = key
    return (_aep(rho_sun0, a_c0, mass_ratio), Feedback(k1, k2), VoltageLaw(V0, V_max, p_mean, cap),
            Perturbation((dx, dy, dz), (dvx, dvy, dvz)), n_legs_for(duration, leg))


def random_wind_point(rng: np.random.Generator, **settings: Any) -> PointResult:
    """Sweep point function: one random-wind run (the sweep target ``aep-montecarlo``).

    Parameters
    ----------
    rng : numpy.random.Generator
        The point's generator.
    **settings
        Fields of :class:`RandomWindSettings` (SI).

    Returns
    -------
    PointResult
        The outputs of :data:`OUTPUTS`; ``success`` False with the run's status (1: lost, 2:
        the integrator failed) when it did not hold the point.
    """
    r = random_wind_run(rng, RandomWindSettings(**settings))
    out = {
        "max_distance": r.max_distance, "mean_distance": r.mean_distance, "final_distance": float(r.distance[-1]),
        "t_max_distance": r.t_max_distance, "max_beta_variation": r.max_beta_variation,
        "saturated_fraction": r.saturated_fraction, "n_saturated": int(np.count_nonzero(r.saturated)),
        "voltage_mean": r.voltage_mean, "voltage_std": r.voltage_std, "voltage_peak": r.voltage_peak,
        "voltage_low": r.voltage_low, "pressure_mean": float(np.add.reduce(r.pressures) / len(r.pressures)),
        "t_lost": r.t_lost, "n_legs_integrated": r.n_legs_integrated,
    }
    return PointResult(out, success=r.success, status=int(r.status), message=r.message if not r.success else "")


class MonteCarloStatus(IntEnum):
    """How a Monte Carlo ended."""

    OK = 0       #: every run held the AEP
    LOST = 1     #: some runs lost the point (a result, not a failure)
    FAILED = 2   #: some runs failed (integrator or worker)


@dataclass(frozen=True, kw_only=True)
class MonteCarloOptions:
    """The keyword options (``**options``) of :func:`run_monte_carlo` besides the run's core settings.

    Parameters
    ----------
    perturbation : Perturbation
        Insertion error of every run [m, m/s]; default AEP Eq. (28).
    sample_interval : float
        Time between samples of a run [s] (leg edges are samples too).
    lost_distance : float or None
        Radius of the neighbourhood [m]; None: a quarter of the Earth-AEP distance.
    pressure_options : mapping or None
        Options of a named pressure model: convention, median, sigma, mean, std, path, scale (SI).
    workers : int or None
        1: in this process; otherwise a local cluster of that many processes (None: one per core).
    scheduler : str or None
        Address of a running Dask scheduler.
    client : object
        A ``dask.distributed.Client`` to run on.
    out : path-like or None
        Directory of the sweep's parts and table (:func:`esail.sweep.run_sweep`).
    batch_size : int or None
        Runs per task.
    progress : bool
        Show a progress bar.
    """

    perturbation: Perturbation = Perturbation()
    sample_interval: float = MC_SAMPLE_INTERVAL
    lost_distance: float | None = None
    pressure_options: Mapping[str, Any] | None = None
    workers: int | None = 1
    scheduler: str | None = None
    client: Any = None
    out: Any = None
    batch_size: int | None = None
    progress: bool = False


@dataclass(frozen=True, eq=False, kw_only=True)
class MonteCarloResult:
    """N random-wind runs: the per-run ``table`` and its statistics.

    Parameters
    ----------
    success : bool
        No run failed (runs that lost the point are results).
    status : MonteCarloStatus
        OK, LOST (some runs lost the point) or FAILED.
    message : str
        What happened.
    table : pandas.DataFrame
        One row per run (SI), the outputs of :data:`OUTPUTS` and the status columns.
    runs : int
        Number of runs.
    seed : int
        The seed.
    pressure : str
        Description of the pressure model.
    model : PressureModel
        The pressure model.
    settings : mapping
        The SI settings of every run (for :func:`monte_carlo_run`).
    mean_distance : float
        Mean over runs of each run's time-mean distance [m].
    mean_max_distance : float
        Mean over runs of each run's largest distance [m].
    global_max_distance : float
        The largest distance of all runs [m].
    max_distance_percentiles : mapping
        {50: m, 90: m, 99: m} of the runs' largest distances.
    saturated_fraction : float
        Saturated legs over the legs of all runs [-].
    n_lost : int
        Runs that lost the point.
    max_beta_variation : float
        Largest max |beta - beta0| / beta0 of the runs [-].
    voltage_mean : float
        Mean of the runs' mean leg voltages [V].
    voltage_peak : float
        Largest total voltage of all runs [V].
    elapsed : float
        Wall time of the sweep [s].
    """

    success: bool
    status: MonteCarloStatus
    message: str
    table: Any = field(repr=False)
    runs: int
    seed: int
    pressure: str                 # description of the pressure model
    model: PressureModel = field(repr=False)
    settings: Mapping[str, Any] = field(repr=False)
    mean_distance: float          # m
    mean_max_distance: float      # m
    global_max_distance: float    # m
    max_distance_percentiles: Mapping[int, float] = field(repr=False)   # {50: m, 90: m, 99: m}
    saturated_fraction: float
    n_lost: int
    max_beta_variation: float
    voltage_mean: float           # V
    voltage_peak: float           # V
    elapsed: float                # s, wall time of the sweep


def _settings(aep: Aep | None, feedback: Feedback, law: VoltageLaw, duration: float, leg: float,
              perturbation: Perturbation, sample_interval: float, lost_distance: float | None) -> dict[str, Any]:
    if aep is None:
        aep = aep_at_distance(PAPER_RHO_SUN0)
    if not isinstance(aep, Aep):
        raise InputError(f"aep = {aep!r}: must be an Aep")
    if not isinstance(feedback, Feedback) or not isinstance(law, VoltageLaw) or not isinstance(perturbation, Perturbation):
        raise InputError("feedback, law and perturbation must be Feedback, VoltageLaw and Perturbation objects")
    n_legs_for(duration, leg)
    s = {"rho_sun0": aep.rho_sun0, "mass_ratio": aep.mass_ratio, "k1": feedback.k1, "k2": feedback.k2,
         "V0": law.V0, "V_max": law.V_max, "p_mean": law.p_mean, "cap": law.cap, "duration": float(duration),
         "leg": float(leg), "dx": perturbation.position[0], "dy": perturbation.position[1],
         "dz": perturbation.position[2], "dvx": perturbation.velocity[0], "dvy": perturbation.velocity[1],
         "dvz": perturbation.velocity[2], "sample_interval": float(sample_interval)}
    if lost_distance is not None:
        s["lost_distance"] = float(lost_distance)
    return s


def _fixed_settings(pressure: Any, fixed: dict[str, Any], opts: dict[str, Any]) -> PressureModel:
    """Validate the pressure model and add it (its name and options, or the model) to ``fixed``."""
    unknown = set(opts) - {"convention", "median", "sigma", "mean", "std", "path", "scale"}
    if unknown:
        raise InputError(f"pressure_options: unknown key(s) {', '.join(sorted(unknown))}; valid keys are "
                         "convention, median, sigma, mean, std, path, scale")
    model = _model(pressure, **opts)          # validate before any work
    fixed["pressure_model"] = pressure
    if isinstance(pressure, str):
        for k, kk in (("convention", "convention"), ("median", "p_median"), ("sigma", "p_sigma"),
                      ("mean", "p_model_mean"), ("std", "p_std"), ("path", "pressure_path"), ("scale", "pressure_scale")):
            if k in opts and opts[k] is not None:
                fixed[kk] = str(opts[k]) if k in ("path", "convention") else float(opts[k])
    return model


def _statistics(tab: Any, runs: int, n_leg: int) -> dict[str, Any]:
    """Status, message and statistics of a Monte Carlo's table (the fields of :class:`MonteCarloResult`).

    On the table's columns as numpy arrays: pandas' boolean indexing cost ~2 ms a call (2 % of a
    100-run Monte Carlo); the reductions are pandas' own (NaN skipped) to the bit.
    """
    if not len(tab):
        ok_n, n_lost, first_failed, n_failed = 0, 0, None, 0
    else:
        st = tab["status"].to_numpy()
        is_ok = (st == 0) | (st == 1)
        failed = np.flatnonzero(~tab["success"].to_numpy(dtype=bool) & (st != 1))
        ok_n, n_lost, n_failed = int(np.count_nonzero(is_ok)), int(np.count_nonzero(st == 1)), len(failed)
        first_failed = failed[0] if n_failed else None

    def col(name: str) -> np.ndarray:
        return tab[name].to_numpy(dtype=float)[is_ok]

    def skipna(name: str, mean: bool) -> float:     # pandas' mean / max: NaN set to 0 (-inf), then reduced
        a = col(name)
        nan = np.isnan(a)
        cnt = a.size - np.count_nonzero(nan)
        a = np.where(nan, 0.0 if mean else -np.inf, a) if cnt < a.size else a
        return (float(np.sum(a) / cnt) if mean else float(np.max(a))) if cnt else math.nan

    mx = col("max_distance") if ok_n else np.array([math.nan])
    mean_d = col("mean_distance") if ok_n else np.array([math.nan])
    sat = float(tab["n_saturated"].to_numpy()[is_ok].sum() / (n_leg * max(ok_n, 1))) if ok_n else math.nan
    status = MonteCarloStatus.FAILED if n_failed else (MonteCarloStatus.LOST if n_lost else MonteCarloStatus.OK)
    if n_failed:
        msg = f"{n_failed} of {runs} runs failed: {tab['message'].iloc[first_failed]}"
    elif n_lost:
        first = float(np.nanmin(col("t_lost")))
        msg = f"{n_lost} of {runs} runs lost the point (first at t = {first / YEAR:.4g} years)"
    else:
        msg = f"{runs} runs held the AEP; global maximum distance {np.max(mx) / KM:.6g} km"
    return dict(
        success=n_failed == 0, status=status, message=msg, mean_distance=float(np.mean(mean_d)),
        mean_max_distance=float(np.mean(mx)), global_max_distance=float(np.max(mx)),
        max_distance_percentiles=dict(zip((50, 90, 99), np.percentile(mx, (50, 90, 99)).tolist())), saturated_fraction=sat,
        n_lost=n_lost, max_beta_variation=skipna("max_beta_variation", False) if ok_n else math.nan,
        voltage_mean=skipna("voltage_mean", True) if ok_n else math.nan,
        voltage_peak=skipna("voltage_peak", False) if ok_n else math.nan)


def run_monte_carlo(aep: Aep | None = None, feedback: Feedback = Feedback(5.0, 0.0), law: VoltageLaw = VoltageLaw(),
                    pressure: Any = "empirical", *, runs: int = 100, seed: int = 0, duration: float = 10.0 * YEAR,
                    leg: float = DAY, **options: Any) -> MonteCarloResult:
    """``runs`` random-wind runs of ``duration`` with legs of ``leg`` (AEP Sec. IV-C).

    The paper's case: 100 runs, 10 years, 1-day legs, V0 = 25 kV, V_max = 80 kV, k1 = 5, at
    rho_sun0 = 0.980521. Run i draws its pressures from ``point_rng(seed, i)``; the numbers are
    the same serially and on any cluster.

    Parameters
    ----------
    aep : Aep or None
        The equilibrium point; None: the paper's (rho_sun0 = 0.980521).
    feedback : Feedback
        The gains of Eq. (22).
    law : VoltageLaw
        The leg-wise voltage law.
    pressure : str or PressureModel
        A model name of :func:`esail.solarwind.pressure_model` (its options in
        ``pressure_options``) or a :class:`~esail.solarwind.PressureModel`.
    runs : int
        Number of runs.
    seed : int
        Seed of the Monte Carlo.
    duration : float
        Length of a run [s].
    leg : float
        Length of a leg [s].
    **options
        :class:`MonteCarloOptions`: ``perturbation``, ``sample_interval`` [s], ``lost_distance``
        [m], ``pressure_options``, and where to run: ``workers`` (1: this process; otherwise a
        local cluster of that many processes, None: one per core), ``scheduler``, ``client``,
        ``out``, ``batch_size``, ``progress``.

    Returns
    -------
    MonteCarloResult
        The per-run table and its statistics.

    Raises
    ------
    InputError
        When an input is of the wrong type or outside its range.
    """
    import pandas as pd

    o = MonteCarloOptions(**options)
    fixed = _settings(aep, feedback, law, duration, leg, o.perturbation, o.sample_interval, o.lost_distance)
    model = _fixed_settings(pressure, fixed, dict(o.pressure_options or {}))
    design = monte_carlo(runs, None, seed)
    t0 = time.perf_counter()
    sw = run_sweep(random_wind_point, design, fixed=fixed, workers=o.workers, scheduler=o.scheduler, client=o.client,
                   out=o.out, batch_size=o.batch_size, progress=o.progress,
                   metadata={"analysis": "aep-montecarlo", "pressure": model.describe()})
    elapsed = time.perf_counter() - t0
    tab = sw.table
    settings = {k: v for k, v in fixed.items() if k not in ("pressure_model", "convention", "p_median", "p_sigma",
                                                             "p_model_mean", "p_std", "pressure_path", "pressure_scale")}
    return MonteCarloResult(table=pd.DataFrame(tab), runs=int(runs), seed=int(seed), pressure=model.describe(),
                            model=model, settings=settings, elapsed=elapsed,
                            **_statistics(tab, runs, n_legs_for(duration, leg)))


def monte_carlo_run(i: int, result: MonteCarloResult | None = None, *, seed: int | None = None,
                    pressure: Any = None, **settings: Any) -> RandomWindResult:
    """Re-run run ``i`` of a Monte Carlo in this process, with its full history.

    The same generator (``point_rng(seed, i)``), hence the same pressures and trajectory.

    Parameters
    ----------
    i : int
        Index of the run, >= 0.
    result : MonteCarloResult, optional
        The Monte Carlo; or give ``seed``, ``pressure`` and the settings.
    seed : int, optional
        Its seed (without ``result``).
    pressure : str or PressureModel, optional
        Its pressure model (without ``result``).
    **settings
        Its SI settings, fields of :class:`RandomWindSettings` (without ``result``).

    Returns
    -------
    RandomWindResult
        The run.

    Raises
    ------
    InputError
        When ``i`` is not a valid index or neither ``result`` nor ``seed`` and ``pressure`` is given.
    """
    if isinstance(i, bool) or not isinstance(i, (int, np.integer)) or i < 0:
        raise InputError(f"i = {i!r}: a run index >= 0")
    if result is not None:
        if i >= result.runs:
            raise InputError(f"i = {i}: outside the valid range [0, {result.runs - 1}]")
        kw = {k: v for k, v in result.settings.items() if k != "pressure"}
        seed = result.seed
        kw["pressure_model"] = result.model
    else:
        if seed is None or pressure is None:
            raise InputError("give result=, or seed= and pressure= (and the settings of the Monte Carlo)")
        kw = dict(settings)
        kw["pressure_model"] = pressure
    return random_wind_run(point_rng(int(seed), int(i)), **kw)

