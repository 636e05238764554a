"""Nonlinear closed-loop propagation near an L1-type AEP under a constant solar wind (AEP Secs.
III-B and IV-A/B), and the results of every closed-loop run.

* :func:`simulate` -- P or PD feedback from an insertion error (Eq. 28), circular problem (Figs. 4
  and 6) or the elliptic problem in the pulsating frame (Sec. IV-B, last paragraph).
* :class:`RunOptions` (how a run is integrated and sampled) and the checks every run shares; the
  results are in :mod:`.results`, the random wind in :mod:`.random_wind`.

Runs integrate through :mod:`esail.core.propagate` (heyoka, rtol 1e-12 by default) and sample the
solution on a time grid taken from the integrator's continuous (Taylor) output. Extrema and time
means are taken from the continuous solution, not from the samples or the steps alone: between
two samples the squared distance (and the squared lightness-number change) is the cubic Hermite
interpolant of its values and exact time derivatives (from the state and the right-hand side),
whose maximum is found in closed form (:mod:`.hermite`; error ~ h^4 |f''''| / 384: below 1 m for
daily samples; tested against a Brent search on dense output); the time mean of the distance
integrates the square root of that interpolant by Gauss-Legendre. Leg edges are always sample
times, so each interpolation interval lies inside one leg.

A run that leaves the neighbourhood of the AEP (distance > ``lost_distance``, default a quarter
of the Earth-AEP distance) stops there with status :attr:`ClosedLoopStatus.LOST` and says when;
an integrator failure is :attr:`ClosedLoopStatus.FAILED`. Neither raises.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..constants import AU, DAY, ECC_EARTH_MOON_BARYCENTRE, YEAR
from ..core.propagate.heyoka_fast import TAYLOR_GRID_MIN
from ..core.propagate.taylor import TaylorSegment
from ..errors import InputError, check_finite, check_range
from . import dynamics as dyn
from . import kernels as kern
from . import simulate_kernels as skern
from .control import PAPER_PERTURBATION, Feedback, Perturbation
from .design import Aep
from .results import STATUS_FAILED, STATUS_LOST, STATUS_OK, ClosedLoopResult, ClosedLoopStatus
from .hermite import hermite_integral, hermite_max, hermite_sqrt_integral  # noqa: F401  (callers import them from here)
from .sampling import postprocess, samples, scales, shared_grid

__all__ = ["RunOptions", "RunSetup", "simulate", "AnomalyScan", "anomaly_scan", "check_common", "outcome", "MERGE_CAP",
           "MAX_LEGS"]


MERGE_CAP = 1.25      # least "safe" shared cap of merged legs, over beta0 (see random_wind.simulate_random_wind)
MAX_DURATION = 1000.0 * YEAR
MAX_LEGS = 1_000_000
LOST_DISTANCE_MAX = 10.0 * AU   # m; beyond 3 au from the AEP a run near 1 au never goes: "never lost"


@dataclass(frozen=True, kw_only=True)
class RunOptions:
    """How a closed-loop run is integrated and sampled: the keyword options (``**options``) of
    :func:`simulate` and :func:`~esail.equilibria.simulate_random_wind`.

    Parameters
    ----------
    spatial : bool or None
        3-D motion; None: when the perturbation has out-of-plane parts.
    sample_interval : float or None
        Time between samples [s]; None: one day, or the whole run if shorter.
    lost_distance : float or None
        Radius of the neighbourhood of the AEP [m] beyond which the point is lost; None: a
        quarter of the Earth-AEP distance. At most 10 au.
    rtol : float
        Relative tolerance of the propagation layer [-].
    backend : str
        Propagation backend, ``"heyoka"`` or ``"scipy"``.
    """

    spatial: bool | None = None
    sample_interval: float | None = None
    lost_distance: float | None = None
    rtol: float = 1e-12
    backend: str = "heyoka"


@dataclass(frozen=True)
class RunSetup:
    """The validated settings every closed-loop run shares (see :func:`check_common`).

    Parameters
    ----------
    duration : float
        Length of the run [s].
    sample_interval : float
        Time between samples [s].
    lost_distance : float
        Radius of the neighbourhood [m].
    spatial : bool
        Whether the motion is 3-D.
    """

    duration: float
    sample_interval: float
    lost_distance: float
    spatial: bool


# --- checks and helpers shared with the random-wind runs ------------------------------------------
def check_common(aep: Any, feedback: Any, duration: Any, perturbation: Any, options: RunOptions) -> RunSetup:
    """Validate the inputs every closed-loop run shares.

    Parameters
    ----------
    aep : Aep
        The equilibrium point.
    feedback : Feedback
        The gains.
    duration : float
        Length of the run [s], in (0, 1000 years].
    perturbation : Perturbation
        The insertion error.
    options : RunOptions
        Sampling, neighbourhood and integration options.

    Returns
    -------
    RunSetup
        The duration, sample interval, neighbourhood radius and dimension of the run.

    Raises
    ------
    InputError
        When an object has the wrong type or a value is outside its range.
    """
    if not isinstance(aep, Aep):
        raise InputError(f"aep = {aep!r}: must be an Aep (esail.equilibria.aep_at_distance or aep_for_acceleration)")
    if not isinstance(feedback, Feedback):
        raise InputError(f"feedback = {feedback!r}: must be a Feedback(k1, k2)")
    if not isinstance(perturbation, Perturbation):
        raise InputError(f"perturbation = {perturbation!r}: must be a Perturbation")
    duration = float(check_range("duration", duration, 0.0, MAX_DURATION, lo_open=True, unit="s"))
    sample_interval = options.sample_interval
    if sample_interval is None:
        sample_interval = min(DAY, duration)
    sample_interval = float(check_range("sample_interval", sample_interval, 0.0, duration, lo_open=True, unit="s"))
    if duration / sample_interval > 2e7:
        raise InputError(f"sample_interval = {sample_interval!r} s: more than 2e7 samples over {duration:g} s")
    lost_distance = options.lost_distance
    if lost_distance is None:
        lost_distance = 0.25 * aep.earth_distance
    lost_distance = float(check_range("lost_distance", lost_distance, 0.0, LOST_DISTANCE_MAX, lo_open=True, unit="m"))
    spatial = bool(perturbation.out_of_plane if options.spatial is None else options.spatial)
    if perturbation.out_of_plane and not spatial:
        raise InputError("spatial = False: the perturbation has out-of-plane components; use spatial=True")
    if perturbation.size >= lost_distance:
        raise InputError(f"perturbation of {perturbation.size:g} m: must be inside lost_distance = {lost_distance:g} m")
    return RunSetup(duration, sample_interval, lost_distance, spatial)


def _initial_state(aep: Aep, perturbation: Perturbation, spatial: bool) -> np.ndarray:
    """Canonical initial state: the AEP plus the insertion error (in canonical units, as Eq. 28)."""
    vel = scales(aep.mass_ratio).velocity
    (dx, dy, dz), (dvx, dvy, dvz) = perturbation.position, perturbation.velocity
    if spatial:
        return np.array([aep.x0 + dx / AU, dy / AU, dz / AU, dvx / vel, dvy / vel, dvz / vel])
    return np.array([aep.x0 + dx / AU, dy / AU, dvx / vel, dvy / vel])


def outcome(res: Any, s_of: Any, lost_distance: float) -> tuple[ClosedLoopStatus, str, float]:
    """Status, message and time lost of a propagation result.

    Parameters
    ----------
    res : PropagationResult
        The propagation layer's result.
    s_of : callable
        Time [s] of the independent variable.
    lost_distance : float
        Radius of the neighbourhood [m] (for the message).

    Returns
    -------
    status : ClosedLoopStatus
        OK, LOST (the ``lost`` event fired) or FAILED.
    message : str
        Why it ended (empty when OK: the caller writes that message).
    t_lost : float
        When the point was lost [s]; NaN otherwise.
    """
    if res.success and res.terminal_event == "lost":
        t_lost = float(s_of(res.t_final))
        return (STATUS_LOST, f"left the neighbourhood of the AEP (distance {lost_distance / 1e3:.6g} km) at "
                f"t = {t_lost / YEAR:.6g} years: the controller lost the point", t_lost)
    if not res.success:
        return STATUS_FAILED, f"integration failed: {res.message}", math.nan
    return STATUS_OK, "", math.nan


# --- constant wind ----------------------------------------------------------------------------------
def simulate(aep: Aep, feedback: Feedback = Feedback(), duration: float = 50.0 * YEAR, *,
             perturbation: Perturbation = PAPER_PERTURBATION, elliptic: bool = False,
             eccentricity: float = ECC_EARTH_MOON_BARYCENTRE, f0: float = 0.0, feedforward: bool = False,
             **options: Any) -> ClosedLoopResult:
    """Closed-loop run from the AEP plus ``perturbation`` (AEP Sec. IV-A/B; Figs. 4 and 6).

    The insertion error is applied in canonical units as Eq. (28) does (pulsating coordinates and
    d/df in the elliptic case).

    Parameters
    ----------
    aep : Aep
        The equilibrium point.
    feedback : Feedback
        The gains k1, k2 of Eq. (22).
    duration : float
        Length of the run [s], in (0, 1000 years].
    perturbation : Perturbation
        Insertion error [m, m/s]; default Eq. (28).
    elliptic : bool
        The pulsating-frame elliptic problem instead of the circular one.
    eccentricity : float
        Elliptic problem: eccentricity of the Earth+Moon orbit [-], in [0, 0.9].
    f0 : float
        Elliptic problem: true anomaly at t = 0 [rad].
    feedforward : bool
        Elliptic problem: add the nominal beta0 / r(f) that makes the pulsating AEP an exact
        equilibrium (default off: the feedback alone, as the paper's numbers imply;
        docs/equilibria.md).
    **options
        :class:`RunOptions`: ``spatial`` (3-D motion; default when the perturbation has
        out-of-plane parts), ``sample_interval`` [s] (default one day, or the whole run if
        shorter), ``lost_distance`` [m], ``rtol``, ``backend``.

    Returns
    -------
    ClosedLoopResult
        The run; ``success`` False with status LOST or FAILED when it did not hold the point.

    Raises
    ------
    InputError
        When an input is of the wrong type or outside its range.
    """
    opts = RunOptions(**options)
    run = check_common(aep, feedback, duration, perturbation, opts)
    ecc = float(check_range("eccentricity", eccentricity, 0.0, 0.9))
    f0 = float(check_finite("f0", f0))
    sc = scales(aep.mass_ratio)
    y0 = _initial_state(aep, perturbation, run.spatial)
    prop = dyn.propagator(elliptic, run.spatial, opts.rtol, opts.backend, merge_event=False)
    tau_end = run.duration / sc.time
    tau = shared_grid(tau_end, run.sample_interval / sc.time)     # read-only: the layer copies what it returns
    r_lost2 = (run.lost_distance / AU) ** 2
    if elliptic:
        M0 = float(dyn.true_to_mean_anomaly(f0, ecc))
        s_grid = dyn.mean_to_true_anomaly(M0 + tau, ecc)
        s_grid[0] = f0
        pars = np.array([aep.mass_ratio, aep.beta0, feedback.k1, feedback.k2, aep.x0, ecc, float(bool(feedforward)),
                         r_lost2])
        res = prop.propagate(y0, f0, float(s_grid[-1]), pars, t_eval=s_grid)

        def t_of(s: Any) -> Any:
            return (dyn.true_to_mean_anomaly(s, ecc) - M0) * sc.time
    else:
        pars = np.array([aep.mass_ratio, aep.beta0, feedback.k1, feedback.k2, aep.x0, 1.0, kern.NO_CAP,
                         *kern.constant_wind_lost_pars(aep.mass_ratio, aep.x0, r_lost2)])   # CONSTANT_WIND_PARS
        res = _circular_run(prop, y0, tau_end, pars, tau, run.spatial, opts, r_lost2)

        def t_of(s: Any) -> Any:
            return np.asarray(s) * sc.time
    return _constant_wind_result(aep, feedback, run, res, pars, t_of, elliptic=elliptic, ecc=ecc, f0=f0,
                                 feedforward=feedforward)


LOST_FREE_MAX_R2 = 0.25
"""Largest r_lost^2 (canonical, (0.5 au)^2) of a run integrated without the ``lost`` event: with a
larger one the event function's magnitude enters heyoka's step-size control (measured: the same
steps up to r_lost^2 = 1, fewer from 2; the report's uncontrolled run uses 10 au)."""

LOST_MARGIN = 1e-9
"""Relative margin between the bound of :func:`~esail.equilibria.simulate_kernels.lost_reach` and
r_lost^2 under which a run without the ``lost`` event is accepted (the rounding of heyoka's event
polynomial and of the bound are ~1e-14 relative)."""


def _circular_run(prop: Any, y0: np.ndarray, tau_end: float, pars: np.ndarray, tau: np.ndarray, spatial: bool,
                  opts: RunOptions, r_lost2: float) -> Any:
    """The propagation of a circular constant-wind run: ``prop.advance`` with the ``lost`` event,
    or, for a long grid on heyoka, the same run without the event when its steps prove that the
    event could not have fired (``pars``: :data:`~esail.equilibria.kernels.CONSTANT_WIND_PARS`;
    ``r_lost2`` the squared radius of the neighbourhood).

    Locating the event costs ~13 % of the integration on every step, and it never fires on a
    held run. A long grid is evaluated from the recorded steps anyway, so their Taylor
    polynomials come at no extra cost: when the bound of
    :func:`~esail.equilibria.simulate_kernels.lost_reach` on every step stays below r_lost^2 by
    :data:`LOST_MARGIN`, heyoka's event polynomial is negative on every step, so the run with
    the event would have found no zero. Its steps are then the same: heyoka's step-size control
    sees an event only through the magnitudes of its series next to the state's (an event
    function larger than the state, r_lost^2 >= 2, changes the steps: measured), and here
    |g| <= r_lost^2 <= :data:`LOST_FREE_MAX_R2` < 1 while ``lost_reach`` checks that the event
    series' two top coefficients stay below the state's on every step (tested bit for bit
    against the event runs). Otherwise (a larger neighbourhood, the bound reaching its edge, a
    failure or the step limit) the run is redone with the event: the result is the event run's;
    a lost run costs one event-free run more.
    """
    if opts.backend == "heyoka" and len(tau) - 1 >= TAYLOR_GRID_MIN and r_lost2 <= LOST_FREE_MAX_R2:
        free = dyn.propagator(False, spatial, opts.rtol, opts.backend, lost_event=False)
        res = free.advance(y0, 0.0, tau_end, pars[:7], tau, dense=True)
        pieces = res.dense.pieces if res.success and res.dense is not None else ()
        if len(pieces) == 1 and isinstance(pieces[0], TaylorSegment):
            seg = pieces[0]
            reach = skern.lost_reach(seg.times, seg.tcs, pars[4], 3 if spatial else 2)
            if reach * (1.0 + LOST_MARGIN) < r_lost2:
                return res
    return prop.advance(y0, 0.0, tau_end, pars, tau)     # the grid is valid by construction


def _constant_wind_result(aep: Aep, feedback: Feedback, run: RunSetup, res: Any, pars: np.ndarray, t_of: Any,
                          **problem: Any) -> ClosedLoopResult:
    """The :class:`ClosedLoopResult` of a constant-wind propagation (``problem``: elliptic, ecc, f0,
    feedforward)."""
    elliptic, ecc = problem["elliptic"], problem["ecc"]
    status, message, t_lost = outcome(res, t_of, run.lost_distance)
    s, y = samples(res)
    if not elliptic and pars[3] == 0.0 and len(s) >= 2:
        # one leg without a derivative gain (t_of is s T): postprocess's own shortcut in one compiled call
        post = skern.postprocess_one_leg(aep, s, y, pars)
    else:
        pars_rows = np.broadcast_to(pars, (len(s), len(pars)))
        post = postprocess(aep, (elliptic, run.spatial, ecc if elliptic else 0.0), s, y, pars_rows, t_of)
    uncontrolled = not elliptic and feedback.k1 == 0.0 and feedback.k2 == 0.0
    jd = dyn.jacobi_drift(y, aep.beta0, aep.mass_ratio) if uncontrolled else math.nan
    if status == STATUS_OK and uncontrolled:
        message = (f"uncontrolled for {run.duration / YEAR:.6g} years within {run.lost_distance / 1e3:.6g} km of the "
                   f"AEP: max distance {post['max_distance'] / 1e3:.6g} km, Jacobi constant kept to {jd:.1e}")
    elif status == STATUS_OK:
        message = (f"held the AEP for {run.duration / YEAR:.6g} years: max distance {post['max_distance'] / 1e3:.6g} "
                   f"km, max |delta beta|/beta0 {post['max_beta_variation']:.4%}")
    return ClosedLoopResult.filled(
        success=status == STATUS_OK, status=status, message=message, aep=aep, feedback=feedback,
        model="elliptic" if elliptic else "circular", eccentricity=ecc if elliptic else 0.0,
        f0=problem["f0"] if elliptic else 0.0, feedforward=bool(problem["feedforward"]) and elliptic,
        spatial=run.spatial, duration=run.duration, lost_distance=run.lost_distance, t_lost=t_lost,
        n_steps=res.n_steps, s_nd=s, y_nd=y, jacobi_drift=jd, **post)



# --- the elliptic problem's unknown start -----------------------------------------------------------
@dataclass(frozen=True)
class AnomalyScan:
    """Elliptic-problem runs against the initial true anomaly f0 (not given by the paper).

    Parameters
    ----------
    f0 : numpy.ndarray
        (n_f0,) initial true anomalies [rad].
    labels : tuple of str
        One per feedback.
    max_distance : numpy.ndarray
        (n_feedback, n_f0) largest distances [m] (NaN where the run failed).
    max_beta_variation : numpy.ndarray
        (n_feedback, n_f0) max |beta - beta0| / beta0 [-].
    feedforward : bool
        The feedforward of the pulsating AEP.
    eccentricity : float
        Eccentricity [-].
    """

    f0: np.ndarray                    # rad, (n_f0,)
    labels: tuple[str, ...]           # one per feedback
    max_distance: np.ndarray          # m, (n_feedback, n_f0)
    max_beta_variation: np.ndarray    # -, (n_feedback, n_f0)
    feedforward: bool
    eccentricity: float


def anomaly_scan(aep: Aep, feedbacks: Any, f0: Any, duration: float = 50.0 * YEAR, *, feedforward: bool = False,
                 eccentricity: float = ECC_EARTH_MOON_BARYCENTRE, sample_interval: float | None = None) -> AnomalyScan:
    """:func:`simulate` (elliptic) for each feedback and each initial true anomaly.

    Parameters
    ----------
    aep : Aep
        The equilibrium point.
    feedbacks : iterable of Feedback
        The gains (at least one).
    f0 : array_like
        Initial true anomalies [rad].
    duration : float
        Length of each run [s].
    feedforward : bool
        Add the nominal beta0 / r(f).
    eccentricity : float
        Eccentricity [-].
    sample_interval : float, optional
        Time between samples [s].

    Returns
    -------
    AnomalyScan
        The largest distance and beta variation of each run.

    Raises
    ------
    InputError
        When no feedback is given or an input is outside its range.
    """
    f0 = np.atleast_1d(np.asarray(check_finite("f0", f0), dtype=float))
    fbs = list(feedbacks)
    if not fbs:
        raise InputError("feedbacks = []: give at least one Feedback")
    dmax = np.full((len(fbs), len(f0)), math.nan)
    bmax = np.full_like(dmax, math.nan)
    for i, fb in enumerate(fbs):
        for j, f in enumerate(f0):
            r = simulate(aep, fb, duration, elliptic=True, eccentricity=eccentricity, f0=float(f),
                         feedforward=feedforward, sample_interval=sample_interval)
            if r.success:
                dmax[i, j], bmax[i, j] = r.max_distance, r.max_beta_variation
    labels = tuple(f"{fb.kind} (k1 = {fb.k1:g}, k2 = {fb.k2:g})" for fb in fbs)
    return AnomalyScan(f0, labels, dmax, bmax, bool(feedforward), float(eccentricity))
