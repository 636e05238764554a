"""The settings of a transfer search: its options, its tuning constants and its effort presets.

One frozen :class:`SearchSettings` holds everything the search of
:func:`esail.transfer.min_time_transfer` is tuned by, so a reader finds every number in one
place and a caller changes one (``SearchSettings(max_work=1e6)``) without touching the code:

* the options of a call: integration tolerance, history samples, the work budget, the
  wall-clock guard, the canonical scales;
* the verification thresholds (canonical units; docs/transfer.md, "Decisions");
* how the work is shared out among the stages of the cold start and how the continuations step;
* the fixed-final-angle search (direct collocation continued in the goal) and the structure
  continuation with singular arcs;
* one :class:`Effort` preset per ``effort`` ("quick", "normal", "thorough"), and the two
  internal plans of the nested cold starts (``"neighbour"``, ``"starts"``).

Work is counted in work units (integration steps, :mod:`esail.transfer.work`), so the search
does the same on every machine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping

from ..errors import check_range
from ..scales import HELIO, Scales

__all__ = ["Effort", "SearchSettings", "StructureSteps", "EFFORTS", "EFFORT_PRESETS", "DEFAULT_MAX_WORK",
           "DEFAULT_TIME_LIMIT", "DEFAULT_SETTINGS"]

EFFORTS = ("quick", "normal", "thorough")
# the budget of a search in work units: the longest cold start of the surveys (classical, Earth
# to 0.3 au at 0.1 mm/s^2: a chain of 25 final orbits over a 22-revolution spiral) spends 2.27e7
# and fails with 1.5e7 (docs/design.md, "Determinism")
DEFAULT_MAX_WORK = 3.0e7
# the outer wall-clock guard [s]: a safety net against a machine far slower than expected (or a
# bug); loaded to an average of 7, a 2-core machine spends the whole budget in about 600 s
DEFAULT_TIME_LIMIT = 1800.0


@dataclass(frozen=True)
class Effort:
    """How far a cold start goes.

    Parameters
    ----------
    name : str
        The preset's name.
    n_starts : int
        How many of the spiral starts are tried.
    stop_at_first : bool
        Return at the first verified extremal ("quick").
    exhaustive : bool
        Run every stage even after a verified extremal and keep the fastest ("thorough"); with
        guesses, the full cold start runs beside them.
    starts_only : bool
        The starts only, no continuation (the nested cold starts of the search).
    beside_guess : bool
        With a converged guess, two cheap starts beside it ("normal": competing extremals).
    ac_only : bool
        The starts and the continuation in a_c only (the outward problem of a short
        time-reversed start).
    """

    name: str
    n_starts: int
    stop_at_first: bool = False
    exhaustive: bool = False
    starts_only: bool = False
    beside_guess: bool = False
    ac_only: bool = False


EFFORT_PRESETS: Mapping[str, Effort] = MappingProxyType({
    "quick": Effort("quick", 10, stop_at_first=True),
    # "normal" stops at the first verified extremal of its 4 starts (issue 18): over 94 cold
    # starts of the Fig. 13 and Fig. 15 grids, both models, the first verified was the fastest
    # in every one, and the other starts only converged to it again (docs/design.md)
    "normal": Effort("normal", 4, stop_at_first=True, beside_guess=True),
    "thorough": Effort("thorough", 10, exhaustive=True),
    # internal: the cold starts beside a neighbour in the chain of final orbits, and the
    # starts of the outward problem of a time-reversed start
    "neighbour": Effort("neighbour", 2, starts_only=True),
    "starts": Effort("starts", 4, starts_only=True),
    # internal: the outward problem of the time-reversed start of a short inward transfer (under
    # one revolution: the classical 1 au -> 0.974 au at 1 mm/s^2 converges from its continuation
    # in a_c with 8e3 work units; the inward cold start went on to the collocation seed, 2.4e6)
    "short reversed": Effort("short reversed", 4, stop_at_first=True, ac_only=True),
})


@dataclass(frozen=True, kw_only=True)
class StructureSteps:
    """The step control of the structure continuation in r1 (multi-arc extremals).

    Parameters
    ----------
    first_step : float
        The first step of ln r1 [-] (and a quarter of it if no candidate converges).
    max_step : float
        The largest step of ln r1 [-].
    min_step : float
        A failed step below this ends the continuation [-].
    max_solves : int
        Multi-arc solves at most.
    candidate_work : float
        Work units (integration steps) for the candidate structures of the first step.
    past_change_steps : int
        Steps past a structure change whose repair failed, before the step is halved.
    """

    first_step: float = 0.005
    max_step: float = 0.1
    min_step: float = 1e-3
    max_solves: int = 400
    candidate_work: float = 2e6
    past_change_steps: int = 3


@dataclass(frozen=True, kw_only=True)
class SearchSettings:
    """Options and tuning constants of the transfer search (validated on construction).

    Parameters
    ----------
    rtol : float
        Integration tolerance [-], in [1e-15, 1e-6].
    n_output : int
        Samples of the returned history, in [2, 1e6].
    max_work : float
        The budget of the search in work units (integration steps), in (0, 1e12]; shared out
        among its stages.
    time_limit : float
        The outer wall-clock guard [s], in [0, 1e6]; if it fires the result has status
        ``TIME_LIMIT`` (the only outcome that depends on the machine's speed).
    scales : Scales
        The canonical units of the solver (default :data:`esail.scales.HELIO`).
    residual_tol : float
        Shooting tolerance on the boundary residual |F|_inf [-] (relative radius, velocities).
    residual_accept : float
        A verified extremal: boundary residual at most this [-].
    h_drift_accept : float
        A verified extremal: |H(t)/H(t0) - 1| along it at most this [-].
    r_min : float
        An extremal diving closer to the Sun than this is rejected [au].
    stage_shares : tuple of float
        Shares of the work left for the starts and for the continuation in a_c (each), then for
        the continuation in r1; the chain of final orbits keeps the rest.
    direct_iter_work : float
        Work units charged per IPOPT iteration of a direct collocation (80 segments take about
        the time of this many integration steps).
    chain_direct_iter : int
        IPOPT iterations of the chain's collocation from the last extremal.
    seed_direct_iter : int
        IPOPT iterations of the cold start's collocation seed (the last resort).
    chain_step : float
        Largest step of ln r1 in the chain of final orbits [-].
    near_grazing : float
        The chain halves its step before any cold start where a switch's |d phi/dt| t1 / |lam|
        falls below this [-].
    grazing_rate : float
        Largest |d phi/dt| t1 / |lam| at a switch where a singular arc is sought [-].
    grazing_phi : float
        Largest |phi| / |lam| inside an arc where a singular arc is sought [-].
    direct_step : float
        Largest step of the goal angle in the fixed-angle direct continuation [rad].
    direct_segments : tuple of int
        Segments of the fixed-angle continuation's mesh and of the final one.
    mesh_accept : float
        A direct solution: relative flight-time difference of the two meshes at most this [-]
        (the 0.1 % of the indirect-direct cross-check; switches inside a segment are resolved to
        O(h) with interpolated controls).
    direct_h_accept : float
        A direct solution: |H/H(t0) - 1| from the multipliers at most this [-] (O(h) error).
    singular_tau : float
        A collocation node with tau in (this, 1 - this) lies on a singular arc [-].
    structure : StructureSteps
        The step control of the structure continuation with singular arcs.
    efforts : Mapping of str to Effort
        The presets of ``effort`` (:data:`EFFORT_PRESETS`).

    Raises
    ------
    esail.errors.InputError
        If an option is out of its range.
    """

    rtol: float = 1e-12
    n_output: int = 1001
    max_work: float = DEFAULT_MAX_WORK
    time_limit: float = DEFAULT_TIME_LIMIT
    scales: Scales = HELIO
    residual_tol: float = 1e-10
    residual_accept: float = 1e-8
    h_drift_accept: float = 1e-8
    r_min: float = 0.05
    stage_shares: tuple[float, float] = (0.35, 0.3)
    direct_iter_work: float = 8000.0
    chain_direct_iter: int = 250
    seed_direct_iter: int = 750
    chain_step: float = math.log(1.06)
    near_grazing: float = 0.2
    grazing_rate: float = 0.05
    grazing_phi: float = 1e-3
    direct_step: float = 0.3
    direct_segments: tuple[int, int] = (80, 240)
    mesh_accept: float = 1e-3
    direct_h_accept: float = 0.05
    singular_tau: float = 0.01
    structure: StructureSteps = StructureSteps()
    efforts: Mapping[str, Effort] = field(default_factory=lambda: EFFORT_PRESETS, repr=False)

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "rtol", check_range("rtol", self.rtol, 1e-15, 1e-6))
        set_(self, "n_output", int(check_range("n_output", self.n_output, 2, 1_000_000)))
        set_(self, "max_work", check_range("max_work", self.max_work, 0.0, 1e12, lo_open=True,
                                           unit="work units (integration steps)"))
        set_(self, "time_limit", check_range("time_limit", self.time_limit, 0.0, 1e6, unit="s"))

    def effort(self, name: str) -> Effort:
        """The preset of ``effort`` ``name``.

        Parameters
        ----------
        name : str
            "quick", "normal", "thorough" (or an internal plan).

        Returns
        -------
        Effort
            The preset.
        """
        return self.efforts[name]


DEFAULT_SETTINGS = SearchSettings()
