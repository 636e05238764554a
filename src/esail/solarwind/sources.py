"""Where a pressure model comes from: the shipped OMNI series, fits to data, user files, a name.

Data: NASA/GSFC Space Physics Data Facility, OMNIWeb (OMNI daily data set; public domain). The
shipped file ``esail/data/omni_daily_pressure.csv`` holds p = 2.0e-6 n V^2 nPa (the OMNI
convention, about 4% helium included) for every day without a fill value; its header says how it
was derived. Nothing is fetched at run time.
"""

from __future__ import annotations

import math
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from ..constants import NPA
from ..errors import InputError, check_choice, check_range
from .models import (
    EmpiricalPressure, GammaPressure, LognormalPressure, PressureModel, ScaledPressure, SequencePressure,
    TabulatedPressure, _positive_samples,
)

__all__ = ["omni_pressures", "omni_dates", "omni_model", "fit_lognormal", "fit_gamma", "pressure_model",
           "MODEL_NAMES", "PROTON_FACTOR", "OMNI_FILE"]

OMNI_FILE = "omni_daily_pressure.csv"
PROTON_FACTOR = 1.6726 / 2.0     # protons-only pressure over the OMNI convention (data README)
MODEL_NAMES = ("empirical", "sequence", "lognormal", "gamma", "tabulated", "samples")


@lru_cache(maxsize=2)
def _omni_table() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    text = resources.files("esail").joinpath("data", OMNI_FILE).read_text(encoding="utf-8")
    rows = [line for line in text.splitlines() if line and not line.startswith(("#", "year"))]
    arr = np.array([[float(x) for x in r.split(",")] for r in rows])
    return arr[:, 0].astype(int), arr[:, 1].astype(int), arr[:, 2] * NPA


def omni_pressures(convention: str = "omni") -> np.ndarray:
    """The shipped daily pressures [Pa], in date order (4381 days, 2014-01-10 to 2026-01-10).

    Parameters
    ----------
    convention : {"omni", "protons"}, optional
        ``"omni"`` (default): p = 2.0e-6 n V^2 nPa, the data set's own convention, about 4%
        helium included; ``"protons"``: m_p n V^2, that is x :data:`PROTON_FACTOR` (0.8363).

    Returns
    -------
    numpy.ndarray
        The daily pressures [Pa].

    Raises
    ------
    InputError
        If ``convention`` is not one of the two names.
    """
    check_choice("convention", convention, ("omni", "protons"))
    p = _omni_table()[2]
    return p * (PROTON_FACTOR if convention == "protons" else 1.0)


def omni_dates() -> tuple[np.ndarray, np.ndarray]:
    """(year, day of year) of each value of :func:`omni_pressures`.

    Returns
    -------
    year : numpy.ndarray
        The calendar year of each value (int).
    day : numpy.ndarray
        The day of the year of each value, 1 = 1 January (int).
    """
    y, d, _ = _omni_table()
    return y.copy(), d.copy()


def omni_model(convention: str = "omni", sequence: bool = False) -> EmpiricalPressure:
    """The OMNI empirical model (resampled days), or the measured sequence when ``sequence``.

    Parameters
    ----------
    convention : {"omni", "protons"}, optional
        The pressure convention, as in :func:`omni_pressures`.
    sequence : bool, optional
        False (default): days drawn with replacement (:class:`EmpiricalPressure`); True: the
        series in its own order from a random start day (:class:`SequencePressure`).

    Returns
    -------
    EmpiricalPressure
        The model (a :class:`SequencePressure` when ``sequence``).

    Raises
    ------
    InputError
        If ``convention`` is not one of the two names.
    """
    cls = SequencePressure if sequence else EmpiricalPressure
    label = ("OMNI 2014-2026 daily" + (", protons only" if convention == "protons" else "")
             + (" (sequence)" if sequence else ""))
    return cls(omni_pressures(convention), label=label)


def fit_lognormal(values: Any) -> LognormalPressure:
    """Maximum-likelihood lognormal fit: median = exp(mean ln p), sigma = std of ln p (ddof 0).

    Parameters
    ----------
    values : array_like
        Measured pressures [Pa]: at least 2, each > 0 and at most 1e-6 Pa.

    Returns
    -------
    LognormalPressure
        The fitted model.

    Raises
    ------
    InputError
        If ``values`` breaks the rules of :class:`EmpiricalPressure`, or the fit lies outside
        the ranges of :class:`LognormalPressure`.
    """
    v = _positive_samples("values", values)
    lv = np.log(v)
    return LognormalPressure(float(np.exp(lv.mean())), float(lv.std()))


def fit_gamma(values: Any) -> GammaPressure:
    """Maximum-likelihood gamma fit (location fixed at 0), returned as (mean, std).

    Parameters
    ----------
    values : array_like
        Measured pressures [Pa]: at least 2, each > 0 and at most 1e-6 Pa.

    Returns
    -------
    GammaPressure
        The fitted model.

    Raises
    ------
    InputError
        If ``values`` breaks the rules of :class:`EmpiricalPressure`, or the fit lies outside
        the ranges of :class:`GammaPressure`.
    """
    from scipy import stats

    v = _positive_samples("values", values)
    shape, _, scale = stats.gamma.fit(v / NPA, floc=0.0)
    return GammaPressure(float(shape * scale) * NPA, float(math.sqrt(shape) * scale) * NPA)


def _read_column(path: str | Path, name: str) -> np.ndarray:
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"{name} = {str(path)!r}: cannot read ({exc.strerror or exc})") from None
    rows = []
    for line in text.splitlines():
        s = line.split("#")[0].strip()
        if not s:
            continue
        try:
            rows.append([float(x) for x in s.replace(",", " ").split()])
        except ValueError:
            if rows:
                raise InputError(f"{name} = {str(path)!r}: not a number in line {line!r}") from None
            continue  # a header line
    if not rows:
        raise InputError(f"{name} = {str(path)!r}: no numbers in the file")
    width = {len(r) for r in rows}
    if len(width) != 1:
        raise InputError(f"{name} = {str(path)!r}: rows have different numbers of columns")
    return np.array(rows)


def pressure_model(name: str, *, convention: str = "omni", median: float | None = None,
                   sigma: float | None = None, mean: float | None = None, std: float | None = None,
                   path: str | Path | None = None, scale: float = 1.0) -> PressureModel:
    """A pressure model by name (SI arguments; what scenario files and sweep targets call).

    * ``"empirical"``: the OMNI days resampled; ``"sequence"``: the OMNI series in order;
    * ``"lognormal"``: ``median`` [Pa] and ``sigma``, default the fit to the OMNI data;
    * ``"gamma"``: ``mean`` [Pa] and ``std`` [Pa], default the fit to the OMNI data;
    * ``"samples"``: the values [nPa] in the text file ``path`` (one per line, or the last column);
    * ``"tabulated"``: a file ``path`` of two columns, pressure [nPa] and CDF.

    Parameters
    ----------
    name : str
        One of :data:`MODEL_NAMES`.
    convention : {"omni", "protons"}, optional
        The pressure convention of the OMNI data and of the fits' defaults (see
        :func:`omni_pressures`).
    median : float or None, optional
        ``"lognormal"``: the median [Pa]; None for the fit to the OMNI data.
    sigma : float or None, optional
        ``"lognormal"``: the standard deviation of ln p [-]; None for the fit.
    mean : float or None, optional
        ``"gamma"``: the mean [Pa]; None for the fit to the OMNI data.
    std : float or None, optional
        ``"gamma"``: the standard deviation [Pa]; None for the fit.
    path : str or path-like or None, optional
        ``"samples"`` and ``"tabulated"``: the text file to read (values in nPa; ``#``
        comments, a header line, commas or spaces between columns).
    scale : float, optional
        A factor on every pressure of the model [-], in (0, 100]; 1 (default) leaves the model
        as it is, any other value wraps it in a :class:`ScaledPressure`.

    Returns
    -------
    PressureModel
        The model.

    Raises
    ------
    InputError
        If ``name`` or ``convention`` is unknown, ``scale`` or a model parameter is out of its
        range, a file model has no ``path``, or the file is unreadable or malformed.
    """
    check_choice("pressure model", name, MODEL_NAMES)
    scale = float(check_range("scale", scale, 0.0, 100.0, lo_open=True))
    if name in ("empirical", "sequence"):
        m: PressureModel = omni_model(convention, sequence=name == "sequence")
    elif name == "lognormal":
        fit = fit_lognormal(omni_pressures(convention))
        m = LognormalPressure(fit.median if median is None else median, fit.sigma if sigma is None else sigma)
    elif name == "gamma":
        fit = fit_gamma(omni_pressures(convention))
        m = GammaPressure(fit.mean if mean is None else mean, fit.std if std is None else std)
    else:
        if path is None:
            raise InputError(f"pressure model {name!r} needs a file: path = None")
        data = _read_column(path, "path")
        if name == "samples":
            m = EmpiricalPressure(data[:, -1] * NPA, label=f"samples from {Path(path).name}")
        else:
            if data.shape[1] != 2:
                raise InputError(f"path = {str(path)!r}: a tabulated distribution needs 2 columns "
                                 f"(pressure [nPa], CDF); got {data.shape[1]}")
            m = TabulatedPressure(data[:, 0] * NPA, data[:, 1], label=f"tabulated from {Path(path).name}")
    return m if scale == 1.0 else ScaledPressure(m, scale)
