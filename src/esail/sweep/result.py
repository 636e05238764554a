"""What a point function returns, the status of a point, the row recorded for it, and the
result of a whole sweep."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import IntEnum
from pathlib import Path
from typing import Any, Mapping

from ..results import outcome_row
from .design import _py

__all__ = ["SweepStatus", "PointResult", "SweepResult", "STATUS_OK", "STATUS_FAILED", "STATUS_EXCEPTION",
           "STATUS_WORKER_LOST"]


class SweepStatus(IntEnum):
    """Status of a sweep point (the ``status`` column of a sweep table) and of a sweep.

    A point function may report any integer status of its own through :class:`PointResult`;
    these are the values the sweep layer gives.
    """

    OK = 0
    FAILED = 1        # the point function reported failure (e.g. no convergence)
    EXCEPTION = 2     # the point function raised
    WORKER_LOST = 3   # the task could not be completed by any worker


STATUS_OK = SweepStatus.OK
STATUS_FAILED = SweepStatus.FAILED
STATUS_EXCEPTION = SweepStatus.EXCEPTION
STATUS_WORKER_LOST = SweepStatus.WORKER_LOST

#: The columns of a sweep table that say how each point ended (last in the table).
_FLAGS = ("success", "status", "message")


@dataclass(frozen=True)
class PointResult:
    """What a point function may return: outputs, whether it worked, and a chain carry.

    Parameters
    ----------
    outputs : mapping of str to object
        Output name -> value (one column each in the table).
    success : bool
        Whether the point reached what it was asked for.
    status : int
        Why it ended: a :class:`SweepStatus` or the point function's own (Int)enum value.
    message : str
        One line saying what happened.
    carry : object
        What the next point of a continuation chain receives as ``guess`` (successful points
        only).
    """

    outputs: Mapping[str, Any] = field(default_factory=dict)
    success: bool = True
    status: int = SweepStatus.OK
    message: str = ""
    carry: Any = None

    @classmethod
    def from_outcome(cls, result: Any, outputs: Mapping[str, Any] | None = None, carry: Any = None) -> "PointResult":
        """The point result of any solver result that has ``success``, ``status`` and ``message``.

        Parameters
        ----------
        result : esail.results.Outcome
            The solver's result; its own status (an IntEnum) is recorded as its integer.
        outputs : mapping of str to object, optional
            The point's outputs (one column each).
        carry : object, optional
            What the next point of a chain receives as ``guess``.

        Returns
        -------
        PointResult
            The outputs with ``result``'s success, status and message.
        """
        row = outcome_row(result)
        return cls(dict(outputs or {}), row["success"], result.status, row["message"], carry)


def _point_record(point_id: int, params: Mapping[str, Any], result: PointResult) -> dict[str, Any]:
    """The table row of one point: its id, its parameters, its outputs and how it ended.

    The flag columns are those of :func:`esail.results.outcome_row` but the status name (the
    table keeps the integer), read here directly: this runs once per point, where the sweep's
    overhead per point is counted in microseconds. An output named like a parameter or a flag
    column is recorded as ``out_<name>``.
    """
    row = {"point_id": int(point_id), **params}
    for k, v in result.outputs.items():
        if k in row or k in _FLAGS:
            k = f"out_{k}"
        row[k] = _py(v)
    row.update(success=bool(result.success), status=int(result.status), message=str(result.message))
    return row


@dataclass(frozen=True, kw_only=True)
class SweepResult:
    """The result of a sweep: one row per point, and how the sweep ended.

    Parameters
    ----------
    table : pandas.DataFrame
        One row per point, indexed by ``point_id``: the swept and sampled parameters, every
        output, then ``success``, ``status`` (an integer, :class:`SweepStatus` or the point
        function's own) and ``message``.
    success : bool
        Whether the sweep ran to its end (failed points do not make it fail).
    status : SweepStatus
        ``SweepStatus.OK`` when it ran to its end.
    message : str
        One line: points, failures, resumed points, damaged part files.
    n_points : int
        Number of points.
    n_failed : int
        Points whose ``success`` is False.
    n_resumed : int
        Points read back from an earlier run into the same ``out``.
    out : pathlib.Path, optional
        The sweep directory, if any.
    metadata : dict
        What the sweep directory's ``sweep.json`` and ``table.parquet`` record.
    damaged_parts : tuple of str
        Part files found unreadable, deleted and recomputed.
    """

    table: Any
    success: bool
    status: SweepStatus
    message: str
    n_points: int
    n_failed: int
    n_resumed: int
    out: Path | None = None
    metadata: dict[str, Any] = field(default_factory=dict)
    damaged_parts: tuple[str, ...] = ()
