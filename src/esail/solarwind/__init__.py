"""Solar-wind dynamic pressure at 1 au as a random variable: measured, fitted and user-given models.

Niccolai, Caruso, Quarta & Mengali (AEP), Sec. III-B, treat the dynamic pressure as a random
variable whose value on each leg (1 day) is independent of the previous ones; the distribution
they used (from their Ref. [34]) is not given. esail offers:

* :class:`EmpiricalPressure` -- the measured daily pressures, resampled with replacement
  (:func:`omni_model`: the OMNI 2014-2026 series shipped in ``esail/data``);
* :class:`SequencePressure` -- the measured series in its own order from a random start day
  (keeps the day-to-day correlation the paper's model leaves out);
* :class:`LognormalPressure`, :class:`GammaPressure` -- parametric models, with maximum-likelihood
  fits to the data (:func:`fit_lognormal`, :func:`fit_gamma`);
* :class:`TabulatedPressure` -- a user-given distribution: a table of (pressure, CDF), sampled by
  inverting the piecewise-linear CDF;
* :func:`pressure_model` -- build any of them by name (what scenario files and sweeps use).

Every model draws from a ``numpy.random.Generator`` (``draw(rng, n)`` [Pa]), so a seeded run is
reproducible, and gives ``cdf(p)``, the probability of a pressure below ``p`` [Pa]. Pressures are
in Pa everywhere (``esail.constants.NPA`` = 1e-9 Pa); a model whose support includes zero or
negative pressures is refused (``InputError``).

Data: NASA/GSFC Space Physics Data Facility, OMNIWeb (OMNI daily data set; public domain). The
shipped file ``esail/data/omni_daily_pressure.csv`` holds p = 2.0e-6 n V^2 nPa (the OMNI
convention, about 4% helium included) for every day without a fill value; its header says how it
was derived. Nothing is fetched at run time.

Map of the package: ``models`` holds the distributions, ``sources`` the shipped OMNI series, the
fits, the user files and :func:`pressure_model`.
"""

from .models import (
    EmpiricalPressure, GammaPressure, LognormalPressure, PressureModel, ScaledPressure, SequencePressure,
    TabulatedPressure,
)
from .sources import (
    MODEL_NAMES, OMNI_FILE, PROTON_FACTOR, fit_gamma, fit_lognormal, omni_dates, omni_model, omni_pressures,
    pressure_model,
)

__all__ = [
    "PressureModel", "EmpiricalPressure", "SequencePressure", "LognormalPressure", "GammaPressure",
    "TabulatedPressure", "ScaledPressure", "omni_pressures", "omni_dates", "omni_model", "fit_lognormal",
    "fit_gamma", "pressure_model", "MODEL_NAMES", "PROTON_FACTOR", "OMNI_FILE",
]
