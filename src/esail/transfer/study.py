"""Parametric studies of minimum-time transfers through the sweep layer (continuation chains).

Quarta & Mengali (2016), Fig. 13 (flight time against r1 at a_c = 1 mm/s^2) and Fig. 15 (against
a_c for Earth-Mars), both for the refined and the classical model. Each study is a
:func:`esail.sweep.run_sweep` over an explicit point list whose points form continuation
chains: along r1, one chain outward and one inward from r0 (the neighbour of r0 first), along
a_c from the largest value down. Each point receives the previous point's solution as its
guess, tries a few cold starts as well, and keeps the fastest verified extremal; each chain then
runs back, every point starting from its neighbour on the way back and from its own first
answer (:func:`esail.transfer.targets.study_point`). Several studies can share one sweep
(:func:`transfer_studies`), so that their chains share one pool of workers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from ..constants import AU, MM_S2
from ..errors import InputError, check_range
from .results import Seed, TransferResult
from .settings import SearchSettings
from .solve import eq49_flight_time, min_time_transfer

__all__ = ["TransferStudy", "transfer_study", "transfer_studies", "study_point_result"]


@dataclass(frozen=True)
class TransferStudy:
    """A study's table and its set-up.

    Parameters
    ----------
    param : str
        "r1" or "a_c".
    values : numpy.ndarray
        The swept values (SI: m or m/s^2).
    models : tuple of str
        The thrust models.
    r0 : float
        Initial orbit radius [m].
    fixed : dict
        The fixed inputs (r0 [m], alpha_max [rad]).
    table : pandas.DataFrame
        One row per point and model: the swept value, tof_days, revolutions, n_switches,
        residual, method, the seed z0..z3, success/status/message.
    seconds : float
        Wall-clock time of the study [s].
    success : bool
        Whether every point converged.
    message : str
        How many points, how many not converged.
    """

    param: str                 # "r1" or "a_c"
    values: np.ndarray         # SI
    models: tuple[str, ...]
    r0: float
    fixed: dict[str, float]
    table: Any                 # pandas DataFrame
    seconds: float
    success: bool
    message: str

    def tof(self, model: str) -> np.ndarray:
        """Flight times of ``model`` in the order of ``values``.

        Parameters
        ----------
        model : str
            The thrust model.

        Returns
        -------
        numpy.ndarray
            Flight times [s] (NaN where not converged).
        """
        t = self.table[self.table["model"] == model]
        out = np.full(len(self.values), math.nan)
        for _, row in t.iterrows():
            i = int(row["index"])
            if bool(row["success"]):
                out[i] = row["tof"]
        return out

    def column(self, model: str, name: str) -> np.ndarray:
        """A column of the table for ``model``, in the order of ``values``.

        Parameters
        ----------
        model : str
            The thrust model.
        name : str
            The column.

        Returns
        -------
        numpy.ndarray
            Its values.
        """
        t = self.table[self.table["model"] == model].sort_values("index")
        return np.asarray(t[name])

    def seed(self, model: str, i: int) -> Seed | None:
        """The solution of point ``i`` of ``model`` as a guess (to recompute its trajectory).

        Parameters
        ----------
        model : str
            The thrust model.
        i : int
            The point's index in ``values``.

        Returns
        -------
        Seed or None
            The seed, None where the point did not converge.
        """
        t = self.table[(self.table["model"] == model) & (self.table["index"] == i)]
        if not len(t) or not bool(t.iloc[0]["success"]):
            return None
        row = t.iloc[0]
        z = tuple(float(row[f"z{k}"]) for k in range(3))
        return Seed(z, self.r0, float(row["r1"]), float(row["a_c"]), str(row["law"]))

    def eq49(self, model: str = "refined") -> np.ndarray:
        """Eq. (49) at every point (the law's largest transverse thrust).

        Parameters
        ----------
        model : str
            The thrust model.

        Returns
        -------
        numpy.ndarray
            Flight times [s].
        """
        from .hamiltonian import law_for

        law = law_for(model, alpha_max=self.fixed.get("alpha_max") if model == "classical" else None)[0]
        rows = self.table[self.table["model"] == model].sort_values("index")
        return np.array([eq49_flight_time(self.r0, r.r1, r.a_c, law=law) for r in rows.itertuples()])


def _chains(param: str, values: np.ndarray, r0: float) -> list[list[int]]:
    if param == "a_c":
        return [list(np.argsort(-values, kind="stable"))]
    out_idx = [i for i in np.argsort(values, kind="stable") if values[i] > r0]
    in_idx = [i for i in np.argsort(-values, kind="stable") if values[i] < r0]
    return [c for c in (out_idx, in_idx) if c]


def transfer_study(param: str, values: Sequence[float], *, models: Sequence[str] = ("refined", "classical"),
                   r0: float = AU, r1: float = 1.524 * AU, a_c: float = 1.0 * MM_S2,
                   alpha_max: float | None = None, workers: int | None = 1,
                   progress: bool = False, effort: str = "normal") -> TransferStudy:
    """Minimum time against ``param`` for each model (Quarta & Mengali 2016, Figs. 13 and 15).

    The other two of r0, r1, a_c are fixed. Each chain of points runs out and back in one task
    of :func:`esail.sweep.run_sweep` (:func:`esail.transfer.targets.study_point`), so every
    point has seen both neighbours.

    Parameters
    ----------
    param : str
        "r1" or "a_c".
    values : sequence of float
        The values of ``param`` (r1 [m] or a_c [m/s^2]).
    models : sequence of str
        "refined", "circle" or "classical".
    r0 : float
        Initial orbit radius [m].
    r1 : float
        Final orbit radius [m] (when ``param`` is "a_c").
    a_c : float
        Characteristic acceleration [m/s^2] (when ``param`` is "r1").
    alpha_max : float or None
        The classical model's largest cone angle [rad].
    workers : int or None
        As in :func:`esail.sweep.run_sweep` (1: in-process; None: one process per core); chains
        run in parallel.
    progress : bool
        Show the sweep's progress.
    effort : str
        The search effort of each point.

    Returns
    -------
    TransferStudy
        The table and its set-up.

    Raises
    ------
    esail.errors.InputError
        If ``param``, a value, ``r0`` or a model is not valid.
    """
    spec = {"param": param, "values": values, "models": models, "r1": r1, "a_c": a_c}
    return transfer_studies([spec], r0=r0, alpha_max=alpha_max, workers=workers, progress=progress,
                            effort=effort)[0]


def transfer_studies(studies: Sequence[Mapping[str, Any]], *, r0: float = AU, alpha_max: float | None = None,
                     workers: int | None = 1, progress: bool = False, effort: str = "normal") -> list[TransferStudy]:
    """Several studies of :func:`transfer_study` in one sweep: one pool of workers, every chain in parallel.

    Parameters
    ----------
    studies : sequence of mapping
        Each study's ``param``, ``values`` and optionally ``models``, ``r1``, ``a_c`` (as
        :func:`transfer_study` takes them).
    r0 : float
        Initial orbit radius [m], common to the studies.
    alpha_max : float or None
        The classical model's largest cone angle [rad].
    workers : int or None
        As in :func:`esail.sweep.run_sweep`.
    progress : bool
        Show the sweep's progress.
    effort : str
        The search effort of each point.

    Returns
    -------
    list of TransferStudy
        One per study, in order; each one's ``seconds`` is the whole sweep's.

    Raises
    ------
    esail.errors.InputError
        If a study's ``param``, a value, ``r0`` or a model is not valid.
    """
    import time

    r0 = float(check_range("r0", r0, 0.0, lo_open=True, unit="m"))
    rows: list[dict] = []
    chains: list[list[int]] = []
    setups = []
    for k, spec in enumerate(studies):
        param, vals, models = _checked_study(spec)
        base = len(rows)
        r, c = _study_rows(param, vals, models, r0, (spec.get("r1", 1.524 * AU), spec.get("a_c", 1.0 * MM_S2)))
        rows += [{"study": k, **row} for row in r]
        chains += [[base + i for i in ch] for ch in c]
        setups.append((param, vals, models, base, len(r)))
    fixed: dict[str, Any] = {"r0": r0, "effort": effort}
    if alpha_max is not None:
        fixed["alpha_max"] = float(alpha_max)
    t0 = time.perf_counter()
    table = _out_and_back(rows, chains, fixed, workers, progress)
    seconds = time.perf_counter() - t0
    out = []
    for param, vals, models, base, n in setups:
        key = table["key"].to_numpy()
        both = table[(key >= base) & (key < base + n)]
        first = both[both["pass_no"] == 1].sort_values("key")
        t = both[both["pass_no"] == 2].sort_values("key").drop(columns=["study", "pass_no"])
        t = t.assign(point_id=t["key"] - base).drop(columns=["key"]).reset_index(drop=True)
        t["pass1_tof_days"] = np.asarray(first["tof_days"])
        n_bad = int((~t["success"].astype(bool)).sum())
        out.append(TransferStudy(param, vals, models, r0, {k: v for k, v in fixed.items() if k != "effort"},
                                 t, seconds, n_bad == 0, f"{len(t)} points, {n_bad} not converged"))
    return out


def _checked_study(spec: Mapping[str, Any]) -> tuple[str, np.ndarray, tuple[str, ...]]:
    """A study's param, values (SI) and models, checked."""
    param = spec.get("param")
    if param not in ("r1", "a_c"):
        raise InputError(f"param = {param!r}: valid values are r1, a_c")
    vals = np.asarray([float(check_range(param, v, 0.0, lo_open=True)) for v in spec.get("values", ())])
    if vals.size == 0:
        raise InputError(f"values = []: a study needs at least one {param}")
    models = tuple(spec.get("models", ("refined", "classical")))
    for m in models:
        if m not in ("refined", "circle", "classical"):
            raise InputError(f"models contains {m!r}: valid models are refined, circle, classical")
    return param, vals, models


def _study_rows(param: str, vals: np.ndarray, models: tuple[str, ...], r0: float,
                other: tuple[float, float]) -> tuple[list[dict], list[list[int]]]:
    """The sweep's points (one per value and model) and its chains."""
    r1, a_c = other
    rows, chains = [], []
    for m in models:
        base = len(rows)
        for i, v in enumerate(vals):
            rows.append({"index": i, "model": m, "r1": float(v) if param == "r1" else float(r1),
                         "a_c": float(v) if param == "a_c" else float(a_c)})
        for c in _chains(param, vals, r0):
            chains.append([base + int(i) for i in c])
    if param == "r1" and np.any(np.abs(vals - r0) <= 1e-9 * r0):
        raise InputError("values: r1 = r0 is not a transfer; leave it out of the study")
    return rows, chains


def _out_and_back(rows: list[dict], chains: list[list[int]], fixed: dict[str, Any], workers: int | None,
                  progress: bool) -> Any:
    """Every chain out (outward from r0, or down in a_c) and back in one task, so every point has
    seen both neighbours; the second pass's points also start from their first-pass solution.
    Returns the sweep's table (both passes; ``key`` is the point's row in ``rows``)."""
    from ..sweep import point_list, run_sweep
    from .targets import study_point

    n = len(rows)
    both = [{**r, "key": i, "pass_no": 1} for i, r in enumerate(rows)]
    both += [{**r, "key": i, "pass_no": 2} for i, r in enumerate(rows)]
    design = point_list(both, chains=[c + [n + i for i in c[::-1]] for c in chains])
    design = type(design)(design.params, design.n, design.chains, None, design.seed, labels=("index", "study"))
    return run_sweep(study_point, design, fixed=fixed, workers=workers, out=None, progress=progress).table


def study_point_result(study: TransferStudy, model: str, i: int, n_output: int = 1001) -> TransferResult:
    """Recompute point ``i`` of ``model`` with its trajectory (continued from the table's seed).

    Parameters
    ----------
    study : TransferStudy
        The study.
    model : str
        The thrust model.
    i : int
        The point's index in ``values``.
    n_output : int
        Samples of the history.

    Returns
    -------
    TransferResult
        The result with its history.
    """
    seed = study.seed(model, i)
    row = study.table[(study.table["model"] == model) & (study.table["index"] == i)].iloc[0]
    return min_time_transfer(study.r0, float(row["r1"]), float(row["a_c"]), model,
                             alpha_max=study.fixed.get("alpha_max") if model == "classical" else None,
                             guess=seed, effort="quick",
                             settings=SearchSettings(n_output=n_output))

