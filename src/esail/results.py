"""The contract every solver result keeps: ``success``, ``status`` and ``message``.

Each result type has its own :class:`enum.IntEnum` of statuses (``PropagationStatus``,
``TransferStatus``, ``ClosedLoopStatus``, ``SweepStatus``, ...), so a status is read by its name
where it is made and compared as an integer where that is all that is needed. Non-convergence
is a result with ``success = False``, never an exception. :func:`outcome_row` turns any such
result into the columns the sweep layer stores for a point.
"""

from __future__ import annotations

from enum import IntEnum
from typing import Any, Protocol, runtime_checkable

__all__ = ["Outcome", "OutcomeOf", "outcome_row", "is_outcome"]


@runtime_checkable
class Outcome(Protocol):
    """A result of a solver or simulation.

    Attributes
    ----------
    success : bool
        Whether the computation reached what it was asked for.
    status : IntEnum
        Why it ended, as a member of the result type's own status enum.
    message : str
        One line saying what happened, for a person.
    """

    success: bool
    status: Any
    message: str


class OutcomeOf:
    """Mixin of a run that reports the outcome of one of its parts.

    A class using it defines ``outcome`` (a property giving the part's result, e.g. the study
    when there is one, else the single solve); ``success``, ``status`` and ``message`` are that
    result's.
    """

    outcome: Any

    @property
    def success(self) -> bool:
        """Whether the part reported succeeded."""
        return bool(self.outcome.success)

    @property
    def status(self) -> Any:
        """The status of the part reported."""
        return self.outcome.status

    @property
    def message(self) -> str:
        """How the part reported ended."""
        return self.outcome.message


def is_outcome(obj: Any) -> bool:
    """Whether ``obj`` keeps the result contract (has ``success``, ``status`` and ``message``).

    Parameters
    ----------
    obj : object
        Anything.

    Returns
    -------
    bool
        True when ``obj`` has the three attributes.
    """
    return all(hasattr(obj, name) for name in ("success", "status", "message"))


def outcome_row(result: Any) -> dict[str, Any]:
    """The columns recorded for a result in tables: success, status (int and name), message.

    Parameters
    ----------
    result : Outcome
        Any object with ``success``, ``status`` and ``message``.

    Returns
    -------
    dict
        ``{"success": bool, "status": int, "status_name": str, "message": str}``; the name is
        the enum member's (lower case) when ``status`` is an IntEnum, else ``str(status)``.

    Raises
    ------
    TypeError
        When ``result`` does not have the three attributes.
    """
    if not is_outcome(result):
        raise TypeError(f"{type(result).__name__} has no success/status/message")
    status = result.status
    name = status.name.lower() if isinstance(status, IntEnum) else str(status)
    return {"success": bool(result.success), "status": int(status), "status_name": name,
            "message": str(result.message)}
