"""A closed-loop run under a random solar wind: one pressure per leg, the voltage law of AEP Eqs. 24-27.

On each leg beta_cmd = beta0 q_k - K x with q_k = 1 (``cap="total"``) or min(1, V_max/V_opt)
(``cap="feedforward"``), and beta = min(beta_cmd, beta0 s_k) with s_k = V_max/V_opt for the
total cap. Consecutive legs with equal parameters are integrated as one (exact: the equations are
the same); for the total cap, legs with s_k above a shared cap (1.1 beta0, then
:data:`~esail.equilibria.closed_loop.MERGE_CAP` or more) share it, and a terminal event watches
beta_cmd reaching it -- should it, the run is repeated with the next cap, and last leg by leg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from ..constants import AU, DAY, YEAR
from ..errors import InputError, check_finite, check_range
from . import dynamics as dyn
from . import kernels as kern
from .closed_loop import MAX_DURATION, MAX_LEGS, MERGE_CAP, RunOptions, RunSetup, _initial_state, check_common, outcome
from .control import PAPER_PERTURBATION, Feedback, Perturbation, VoltageLaw
from .design import Aep
from .results import STATUS_OK, RandomWindResult
from .sampling import postprocess, postprocess_legs, sample_grid, samples, scales

__all__ = ["simulate_random_wind"]


@dataclass(frozen=True)
class _Legs:
    """The legs of a run: ``qc`` (2, n) their feedforward factor ``q`` and cap ``s_cap`` (over beta0),
    leg edges (canonical time), the parameter columns every leg shares and the squared
    neighbourhood radius (canonical)."""

    qc: np.ndarray
    edges: np.ndarray
    base: list
    r_lost2: float

    @property
    def q(self) -> np.ndarray:
        return self.qc[0]

    @property
    def s_cap(self) -> np.ndarray:
        return self.qc[1]

    @property
    def n(self) -> int:
        return self.qc.shape[1]

    def rows(self, idx: np.ndarray, s_cap: np.ndarray, s_event: float) -> np.ndarray:
        """Parameter rows (len(idx), n_par) of the legs ``idx`` with caps ``s_cap`` and guard ``s_event``."""
        r = np.empty((len(idx), len(kern.CIRCULAR_PARS)))
        r[:, :5] = self.base
        r[:, 5], r[:, 6], r[:, 7], r[:, 8] = self.q[idx], s_cap[idx], s_event, self.r_lost2
        return r


def _optimal_voltages(law: VoltageLaw, p: np.ndarray) -> np.ndarray:
    """V_opt = V0 sqrt(p_mean / p) of each leg (Eq. 24), in place (p checked > 0)."""
    v = law.p_mean / p
    np.sqrt(v, out=v)
    v *= law.V0
    return v


@lru_cache(maxsize=16)
def _leg_edges(n: int, step: float) -> np.ndarray:
    """``np.arange(n + 1) * step``, read-only and kept: every run of a Monte Carlo has the same legs."""
    edges = np.arange(n + 1) * step
    edges.flags.writeable = False
    return edges


def _legs_of(aep: Aep, feedback: Feedback, law: VoltageLaw, v_opt: np.ndarray, edges: np.ndarray,
             lost_distance: float) -> _Legs:
    """The legs' feedforward factors and caps for the leg-wise optimal voltages ``v_opt`` [V]."""
    qc = np.empty((2, len(v_opt)))          # q and s_cap side by side (the compiled pass takes both)
    if law.cap == "feedforward":
        np.minimum(1.0, law.V_max / v_opt, out=qc[0])
        qc[1] = kern.NO_CAP
    else:
        qc[0] = 1.0
        np.divide(law.V_max, v_opt, out=qc[1])
    return _Legs(qc, edges, [aep.mass_ratio, aep.beta0, feedback.k1, feedback.k2, aep.x0],
                 (lost_distance / AU) ** 2)


def _check_pressures(law: Any, pressures: Any, leg: Any) -> tuple[np.ndarray, float]:
    if not isinstance(law, VoltageLaw):
        raise InputError(f"law = {law!r}: must be a VoltageLaw")
    p = pressures
    if not (type(p) is np.ndarray and p.dtype == np.float64 and p.ndim == 1 and 1 <= p.size <= MAX_LEGS
            and np.minimum.reduce(p) > 0.0 and np.maximum.reduce(p) < math.inf):   # else the checks below
        p = _checked_pressures(pressures)
    leg = float(check_range("leg", leg, 0.0, MAX_DURATION / p.size, lo_open=True, unit="s"))
    return p, leg


def _checked_pressures(pressures: Any) -> np.ndarray:
    """The pressures as a float array, or the InputError that says what is wrong with them."""
    p = np.atleast_1d(np.asarray(check_finite("pressures", pressures), dtype=float))
    if p.ndim != 1 or p.size < 1:
        raise InputError(f"pressures has shape {p.shape}: give one pressure per leg (1-D, at least one)")
    if np.any(p <= 0):
        raise InputError(f"pressures = {float(p[p <= 0][0])!r} Pa: every pressure must be > 0")
    if p.size > MAX_LEGS:
        raise InputError(f"pressures: {p.size} legs; at most {MAX_LEGS:g} in one run")
    return p


def _integrate(prop: Any, y0: np.ndarray, legs: _Legs, shared: float | None, law: VoltageLaw,
               step: float) -> tuple[Any, int]:
    """Integrate with legs sharing the cap ``shared`` (over beta0) where theirs is above it (None:
    every leg its own parameters), consecutive equal legs merged; returns (result, legs integrated)."""
    total = law.cap == "total"
    sc_ = legs.s_cap if shared is None or not total else np.minimum(legs.s_cap, shared)
    se = kern.NO_EVENT if shared is None or not total else shared
    keep = np.ones(legs.n, dtype=bool)
    if shared is not None:
        keep[1:] = (legs.q[1:] != legs.q[:-1]) | (sc_[1:] != sc_[:-1])
    idx = np.nonzero(keep)[0]
    m_edges = np.concatenate((legs.edges[idx], legs.edges[-1:]))
    grid = sample_grid(legs.edges[-1], step, m_edges)
    return prop.advance_legs(y0, m_edges, legs.rows(idx, sc_, se), grid), len(idx)   # inputs valid by construction


def _merged_run(prop: Any, y0: np.ndarray, legs: _Legs, run: RunSetup, aep: Aep, feedback: Feedback,
                law: VoltageLaw, merge_legs: bool) -> tuple[Any, int]:
    """The run with merged legs under the shared caps tried in turn: 1.1 beta0 (the guard event
    fires only if the feedback asks for +10 %), then a cap the proportional term cannot reach
    before the "lost" event ends the run; a guard event in the last level means leg by leg."""
    safe = max(MERGE_CAP, 1.0 + 1.01 * feedback.k1 * (run.lost_distance / AU) / aep.beta0 + 0.01)
    levels: list[float | None] = ([1.1, safe] if law.cap == "total" else [kern.NO_CAP]) if merge_legs else []
    iv = 3 if run.spatial else 2
    b_start = (aep.beta0 - feedback.k1 * (y0[0] - aep.x0) - feedback.k2 * y0[iv]) / aep.beta0
    levels = [lv for lv in levels if b_start < 0.99 * lv] + [None]
    step = run.sample_interval / scales(aep.mass_ratio).time
    for shared in levels:
        res, n_int = _integrate(prop, y0, legs, shared, law, step)
        if not (res.success and res.terminal_event == "merge"):
            break
    if res.success and res.terminal_event == "merge":   # cannot happen: no guard without shared caps
        raise AssertionError("merge event in a leg-by-leg run")
    return res, n_int


def _leg_of_samples(s: np.ndarray, edges: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """The leg of each sample (a sample on a leg edge belongs to the leg before it, as in
    propagate_legs) and the leg of each interval between samples."""
    # np.minimum/np.maximum: np.clip costs ~10 us more a call on these small arrays
    leg_of = np.minimum(np.maximum(np.searchsorted(edges, s, side="right") - 1, 0), n - 1)
    on_edge = (np.abs(s - edges[leg_of]) <= 1e-12 * max(1.0, edges[-1])) & (leg_of > 0)
    leg_of = np.where(on_edge, leg_of - 1, leg_of)
    mid_leg = np.minimum(np.maximum(np.searchsorted(edges, 0.5 * (s[:-1] + s[1:]), side="right") - 1, 0), n - 1)
    return leg_of, mid_leg


def _mean_std(v: np.ndarray) -> tuple[float, float]:
    """``(v.mean(), v.std())`` of a 1-D float array, the same operations as numpy's (pairwise sums, then
    the division; the squared deviations summed the same way) without its layers of Python (~12 us
    of a Monte Carlo run; equal to the bit, tested)."""
    n = len(v)
    mean = np.add.reduce(v) / n
    d = v - mean
    np.multiply(d, d, out=d)
    return float(mean), math.sqrt(np.add.reduce(d) / n)


def simulate_random_wind(aep: Aep, feedback: Feedback, law: VoltageLaw, pressures: Any, leg: float = DAY, *,
                         perturbation: Perturbation = PAPER_PERTURBATION, merge_legs: bool = True,
                         **options: Any) -> RandomWindResult:
    """One run of the circular problem with the pressure ``pressures[k]`` on leg k (AEP Eqs. 24-27).

    The run lasts len(pressures) legs; see the module docstring for the voltage law and the
    merging of legs.

    Parameters
    ----------
    aep : Aep
        The equilibrium point.
    feedback : Feedback
        The gains k1, k2 of Eq. (22).
    law : VoltageLaw
        The leg-wise voltage law (V0, V_max, p_mean, cap).
    pressures : array_like
        Solar-wind pressure of each leg [Pa], > 0, at most 10^6 legs.
    leg : float
        Length of a leg [s].
    perturbation : Perturbation
        Insertion error [m, m/s]; default Eq. (28).
    merge_legs : bool
        Integrate consecutive legs with equal parameters as one (exact: the equations are the same).
    **options
        :class:`~esail.equilibria.closed_loop.RunOptions`: ``spatial``, ``sample_interval`` [s],
        ``lost_distance`` [m], ``rtol``, ``backend``.

    Returns
    -------
    RandomWindResult
        The run with its leg voltages; ``success`` False with status LOST or FAILED when it did
        not hold the point.

    Raises
    ------
    InputError
        When an input is of the wrong type or outside its range.
    """
    opts = RunOptions(**options)
    p, leg = _check_pressures(law, pressures, leg)
    run = check_common(aep, feedback, leg * p.size, perturbation, opts)
    sc = scales(aep.mass_ratio)
    y0 = _initial_state(aep, perturbation, run.spatial)
    prop = dyn.propagator(False, run.spatial, opts.rtol, opts.backend)
    v_opt = _optimal_voltages(law, p)
    n = p.size
    legs = _legs_of(aep, feedback, law, v_opt, _leg_edges(n, leg / sc.time), run.lost_distance)
    s_cap = legs.s_cap
    res, n_int = _merged_run(prop, y0, legs, run, aep, feedback, law, merge_legs)

    def t_of(s: Any) -> Any:
        return np.asarray(s) * sc.time

    status, message, t_lost = outcome(res, t_of, run.lost_distance)
    s, y = samples(res)
    if feedback.k2 == 0.0 and len(s) >= 2:     # one compiled pass (the same numbers as the rows below)
        post, leg_of = postprocess_legs(aep, s, y, t_of, np.array(legs.base), (legs.edges, legs.qc))
    else:
        leg_of, mid_leg = _leg_of_samples(s, legs.edges, n)
        post = postprocess(aep, (False, run.spatial, 0.0), s, y, legs.rows(leg_of, s_cap, kern.NO_EVENT), t_of,
                           interval_pars=legs.rows(mid_leg, s_cap, kern.NO_EVENT))
    voltage = v_opt[leg_of] * post["beta"] / aep.beta0
    saturated = v_opt > law.V_max
    n_done = int(min(n, math.ceil(post["t_end"] / leg - 1e-9))) if status != STATUS_OK else n
    n_done = max(n_done, 1)
    sat_frac = np.count_nonzero(saturated[:n_done]) / n_done      # = saturated[:n_done].mean()
    leg_voltage = np.minimum(v_opt, law.V_max)
    v_mean, v_std = _mean_std(leg_voltage[:n_done])
    if status == STATUS_OK:
        message = (f"held the AEP for {run.duration / YEAR:.6g} years under a random wind: max distance "
                   f"{post['max_distance'] / 1e3:.6g} km, {sat_frac:.3%} of legs saturated")
    return RandomWindResult(
        success=status == STATUS_OK, status=status, message=message, aep=aep, feedback=feedback, model="circular",
        eccentricity=0.0, f0=0.0, feedforward=False, spatial=run.spatial, duration=run.duration,
        lost_distance=run.lost_distance, t_lost=t_lost, n_steps=res.n_steps, s_nd=s, y_nd=y, **post,
        law=law, leg=leg, pressures=p, leg_voltage=leg_voltage, saturated=saturated,
        voltage=voltage, saturated_fraction=sat_frac, voltage_mean=v_mean, voltage_std=v_std,
        voltage_peak=float(voltage.max()), voltage_low=float(leg_voltage[:n_done].min()), n_legs_integrated=n_int,
        merged=n_int < n)
