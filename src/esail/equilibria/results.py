"""The results of the closed-loop runs near an L1-type AEP, and their status.

:class:`ClosedLoopResult` (a constant-wind run, :func:`~esail.equilibria.simulate`) and
:class:`RandomWindResult` (a run under leg-wise pressures,
:func:`~esail.equilibria.simulate_random_wind`), each with ``success``, ``status`` (a
:class:`ClosedLoopStatus`) and ``message``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields as dataclass_fields
from enum import IntEnum
from typing import Any

import numpy as np

from ..constants import DAY
from ..errors import check_range
from .control import Feedback, VoltageLaw
from .design import Aep

__all__ = ["ClosedLoopStatus", "ClosedLoopResult", "RandomWindResult", "STATUS_OK", "STATUS_LOST", "STATUS_FAILED"]


class ClosedLoopStatus(IntEnum):
    """How a closed-loop run ended."""

    OK = 0       #: held the AEP for the whole run
    LOST = 1     #: the spacecraft left the neighbourhood: the controller lost the point
    FAILED = 2   #: the integrator failed (message from the propagation layer)


STATUS_OK = ClosedLoopStatus.OK
STATUS_LOST = ClosedLoopStatus.LOST
STATUS_FAILED = ClosedLoopStatus.FAILED


@dataclass(frozen=True, eq=False, kw_only=True)
class ClosedLoopResult:
    """One closed-loop run: arrays at the sample times ``t``, extrema from the continuous solution.

    Parameters
    ----------
    success : bool
        Whether the run held the AEP for its whole duration.
    status : ClosedLoopStatus
        OK, LOST or FAILED.
    message : str
        What happened.
    aep : Aep
        The equilibrium point.
    feedback : Feedback
        The gains.
    model : str
        ``"circular"`` or ``"elliptic"``.
    eccentricity : float
        Eccentricity of the elliptic problem [-] (0 for the circular one).
    f0 : float
        True anomaly of the Earth+Moon at t = 0 [rad] (elliptic problem).
    feedforward : bool
        Elliptic problem: the nominal beta0 / r(f) (the pulsating AEP) added.
    spatial : bool
        3-D motion.
    duration : float
        Requested length [s].
    t : numpy.ndarray
        Sample times [s].
    offset : numpy.ndarray
        (m, 3) position relative to the AEP along the synodic axes [m] (elliptic problem: the
        pulsating offset times r(f), a physical length).
    distance : numpy.ndarray
        |offset| [m].
    beta : numpy.ndarray
        Lightness number applied [-].
    beta_nominal : numpy.ndarray
        Its nominal (feedforward) value [-].
    max_distance : float
        Largest distance of the continuous solution [m].
    t_max_distance : float
        When [s].
    mean_distance : float
        Time mean of the distance over [0, t_end] [m].
    max_beta_variation : float
        max |beta - beta0| / beta0 with beta0 of Eq. (12), any feedforward part included [-].
    t_end : float
        End of the run [s] (the duration, or where it stopped).
    t_lost : float
        When the run left the neighbourhood [s] (NaN if it did not).
    lost_distance : float
        Radius of the neighbourhood [m].
    n_steps : int
        Integrator steps.
    s_nd : numpy.ndarray
        Independent variable at the samples (canonical time, or f).
    y_nd : numpy.ndarray
        (m, n_state) canonical states.
    jacobi_drift : float
        max |C(t) - C(0)| / |C(0)| over the samples (:func:`~esail.equilibria.dynamics.jacobi_drift`)
        where the Jacobi constant is an integral: the circular problem without feedback (k1 = k2 = 0,
        constant beta0); NaN otherwise (the feedback does work on the sail; the elliptic problem has
        no such integral) [-].
    """

    success: bool
    status: ClosedLoopStatus
    message: str
    aep: Aep
    feedback: Feedback
    model: str                   # "circular" or "elliptic"
    eccentricity: float
    f0: float                    # rad, true anomaly of the Earth+Moon at t = 0 (elliptic problem)
    feedforward: bool            # elliptic problem: nominal beta0 / r(f) (the pulsating AEP) added
    spatial: bool
    duration: float              # s, requested
    t: np.ndarray = field(repr=False)             # s
    offset: np.ndarray = field(repr=False)        # m, (m, 3)
    distance: np.ndarray = field(repr=False)      # m
    beta: np.ndarray = field(repr=False)          # -
    beta_nominal: np.ndarray = field(repr=False)  # -
    max_distance: float          # m
    t_max_distance: float        # s
    mean_distance: float         # m, time mean over [0, t_end]
    max_beta_variation: float    # -
    t_end: float                 # s, end of the run (duration, or where it stopped)
    t_lost: float                # s, when the run left the neighbourhood (nan if it did not)
    lost_distance: float         # m, radius of the neighbourhood
    n_steps: int
    s_nd: np.ndarray = field(repr=False)          # independent variable at the samples (canonical time or f)
    y_nd: np.ndarray = field(repr=False)          # canonical states (m, n_state)
    jacobi_drift: float = math.nan                # -, see the class docstring

    @classmethod
    def filled(cls, **fields: Any) -> "ClosedLoopResult":
        """The result from every field by name, without the frozen dataclass's ``__init__``
        (``object.__setattr__`` per field: ~5 us of a 0.7 ms run); the same object (tested).

        Parameters
        ----------
        **fields
            Every field of the class, by name.

        Returns
        -------
        ClosedLoopResult
            The result.

        Raises
        ------
        TypeError
            When a field is missing or unknown.
        """
        if fields.keys() != _CLOSED_LOOP_FIELDS:
            raise TypeError(f"ClosedLoopResult.filled: fields {sorted(set(fields) ^ _CLOSED_LOOP_FIELDS)} "
                            "missing or unknown")
        res = object.__new__(cls)
        res.__dict__.update(fields)
        return res

    def last_time_above(self, d: float) -> float:
        """The last sample time at which the distance exceeds ``d``, refined linearly to the crossing.

        Parameters
        ----------
        d : float
            A distance [m], > 0.

        Returns
        -------
        float
            The time [s]; NaN if never above, 0 if above only at the start.
        """
        d = float(check_range("d", d, 0.0, lo_open=True, unit="m"))
        above = np.nonzero(self.distance > d)[0]
        if not len(above):
            return math.nan
        i = int(above[-1])
        if i + 1 >= len(self.t):
            return float(self.t[i])
        d0, d1 = self.distance[i], self.distance[i + 1]
        return float(self.t[i] + (self.t[i + 1] - self.t[i]) * (d0 - d) / (d0 - d1))

    def distance_at(self, t: Any) -> Any:
        """Distance at time(s) ``t``, interpolated linearly between samples.

        Parameters
        ----------
        t : float or array_like
            Times [s] in [0, t_end].

        Returns
        -------
        float or numpy.ndarray
            The distance [m].
        """
        t = check_range("t", t, 0.0, self.t_end, unit="s")
        return np.interp(t, self.t, self.distance)


@dataclass(frozen=True, eq=False, kw_only=True)
class RandomWindResult(ClosedLoopResult):
    """A run under leg-wise random pressures (Eqs. 24-27), with the voltage history.

    Parameters
    ----------
    success : bool
        Whether the run held the AEP for its whole duration.
    status : ClosedLoopStatus
        OK, LOST or FAILED.
    message : str
        What happened.
    aep : Aep
        The equilibrium point.
    feedback : Feedback
        The gains.
    model : str
        ``"circular"`` or ``"elliptic"``.
    eccentricity : float
        Eccentricity of the elliptic problem [-] (0 for the circular one).
    f0 : float
        True anomaly of the Earth+Moon at t = 0 [rad] (elliptic problem).
    feedforward : bool
        Elliptic problem: the nominal beta0 / r(f) (the pulsating AEP) added.
    spatial : bool
        3-D motion.
    duration : float
        Requested length [s].
    t : numpy.ndarray
        Sample times [s].
    offset : numpy.ndarray
        (m, 3) position relative to the AEP along the synodic axes [m] (elliptic problem: the
        pulsating offset times r(f), a physical length).
    distance : numpy.ndarray
        |offset| [m].
    beta : numpy.ndarray
        Lightness number applied [-].
    beta_nominal : numpy.ndarray
        Its nominal (feedforward) value [-].
    max_distance : float
        Largest distance of the continuous solution [m].
    t_max_distance : float
        When [s].
    mean_distance : float
        Time mean of the distance over [0, t_end] [m].
    max_beta_variation : float
        max |beta - beta0| / beta0 with beta0 of Eq. (12), any feedforward part included [-].
    t_end : float
        End of the run [s] (the duration, or where it stopped).
    t_lost : float
        When the run left the neighbourhood [s] (NaN if it did not).
    lost_distance : float
        Radius of the neighbourhood [m].
    n_steps : int
        Integrator steps.
    s_nd : numpy.ndarray
        Independent variable at the samples (canonical time, or f).
    y_nd : numpy.ndarray
        (m, n_state) canonical states.
    jacobi_drift : float
        max |C(t) - C(0)| / |C(0)| over the samples (:func:`~esail.equilibria.dynamics.jacobi_drift`)
        where the Jacobi constant is an integral: the circular problem without feedback (k1 = k2 = 0,
        constant beta0); NaN otherwise (the feedback does work on the sail; the elliptic problem has
        no such integral) [-].
    law : VoltageLaw
        The voltage law.
    leg : float
        Leg length [s].
    pressures : numpy.ndarray
        Pressure of each leg [Pa].
    leg_voltage : numpy.ndarray
        Feedforward voltage of each leg, min(V_opt, V_max) (Eq. 26) [V].
    saturated : numpy.ndarray
        Legs with V_opt > V_max (bool).
    voltage : numpy.ndarray
        Total voltage at the samples, V_opt beta / beta0 (feedback included) [V].
    saturated_fraction : float
        Saturated legs over the legs flown [-].
    voltage_mean : float
        Mean leg voltage over the legs flown (each leg weighted by its length) [V].
    voltage_std : float
        Its standard deviation [V].
    voltage_peak : float
        Largest total voltage at the samples [V].
    voltage_low : float
        Smallest leg voltage [V].
    n_legs_integrated : int
        Legs integrated after merging equal parameter rows.
    merged : bool
        Whether legs were merged.
    """

    law: VoltageLaw = field(default_factory=VoltageLaw)
    leg: float = DAY                              # s
    pressures: np.ndarray = field(default=None, repr=False)
    leg_voltage: np.ndarray = field(default=None, repr=False)
    saturated: np.ndarray = field(default=None, repr=False)
    voltage: np.ndarray = field(default=None, repr=False)
    saturated_fraction: float = 0.0
    voltage_mean: float = math.nan               # V, mean leg voltage
    voltage_std: float = math.nan                # V, standard deviation of the leg voltage
    voltage_peak: float = math.nan               # V, largest total voltage at the samples
    voltage_low: float = math.nan                # V, smallest leg voltage
    n_legs_integrated: int = 0                   # legs after merging equal parameter rows
    merged: bool = True


_CLOSED_LOOP_FIELDS = frozenset(f.name for f in dataclass_fields(ClosedLoopResult))
