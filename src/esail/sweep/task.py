"""One task of a sweep: some points (or one continuation chain) run in order, on a worker or
in-process.

The point function is called as ``fn(**params, **fixed)`` plus ``rng=`` and/or ``guess=`` when
its signature names them; it returns a mapping of outputs or a
:class:`~esail.sweep.result.PointResult`. A point that raises is a row with status
``SweepStatus.EXCEPTION`` and the exception in its message.
"""

from __future__ import annotations

import inspect
from typing import Any, Callable, Mapping, Sequence

from .design import Design, _point_params
from .result import PointResult, SweepStatus, _point_record

__all__: list[str] = []


def _call(fn: Callable[..., Any], kw: Mapping[str, Any], rng: Any, guess: Any, wants: tuple[bool, bool]) -> PointResult:
    extra = {}
    if wants[0]:
        extra["rng"] = rng
    if wants[1]:
        extra["guess"] = guess
    try:
        out = fn(**kw, **extra)
    except Exception as exc:
        msg = f"{type(exc).__name__}: {exc}".replace("\n", " ")
        return PointResult({}, False, SweepStatus.EXCEPTION, msg)
    if isinstance(out, PointResult):
        return out
    if not isinstance(out, Mapping):
        return PointResult({}, False, SweepStatus.EXCEPTION,
                           f"TypeError: the point function returned {type(out).__name__}, not a mapping or PointResult")
    return PointResult(dict(out))


def _run_task(fn: Callable[..., Any], design: Design, fixed: Mapping[str, Any], ids: Sequence[int],
             chained: bool, sliced: bool = False) -> list[dict[str, Any]]:
    """Run points ``ids`` in order (a continuation chain when ``chained``).

    Parameters
    ----------
    fn : callable
        The point function (importable by the workers).
    design : Design
        The sweep's design, or its slice for ``ids`` when ``sliced``.
    fixed : mapping of str to object
        Parameters passed to every point (SI units).
    ids : sequence of int
        Indices of the points to run.
    chained : bool
        Whether each point receives the previous successful point's ``carry`` as ``guess``.
    sliced : bool
        Whether ``design`` is ``esail.sweep.design._task_design`` of ``ids`` (row j holds
        point ``ids[j]``).

    Returns
    -------
    list of dict
        One table row per point, in the order of ``ids``.
    """
    sig = inspect.signature(fn).parameters
    wants = ("rng" in sig, "guess" in sig)
    rows = []
    carry = None
    for j, i in enumerate(ids):
        params, rng = _point_params(design, i, j if sliced else None)
        kw = {k: v for k, v in params.items() if k not in design.labels}
        res = _call(fn, {**kw, **fixed}, rng, carry, wants)
        if chained and res.success:
            carry = res.carry
        rows.append(_point_record(i, params, res))
    return rows
