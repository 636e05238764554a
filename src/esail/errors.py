"""The package's exceptions and the input checks every public function uses.

A user mistake raises :class:`InputError` (a ``ValueError``) whose message names the
parameter, the value given and the valid range; the CLI turns it into one line on stderr.
Non-convergence of a solver is never an exception: it is a result with ``success=False``.
"""

from __future__ import annotations

import math
from typing import Any

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # numpy is imported where an array is met, so the command starts without it
    import numpy as np

__all__ = ["EsailError", "InputError", "check_finite", "check_range", "check_choice"]


class EsailError(Exception):
    """Base class of every error raised by esail.

    Catch it to handle any esail failure at once; a solver that does not converge raises
    nothing (its result has ``success=False``).
    """


class InputError(EsailError, ValueError):
    """Bad input: the message names the parameter, the value and the valid range.

    A ``ValueError`` too, so code that catches ``ValueError`` keeps working. The CLI prints
    the message on one line of stderr and exits with status 2.
    """


def _fmt(value: Any) -> str:
    import numpy as np

    arr = np.asarray(value)
    if arr.ndim == 0:
        return repr(arr.item()) if arr.dtype.kind in "fiub" else repr(value)
    bad = arr.ravel()
    return f"array of shape {arr.shape} (first values {bad[:3].tolist()})"


def check_finite(name: str, value: Any) -> np.ndarray | float:
    """Return ``value`` as float (scalar) or float array; reject NaN, infinity and non-numbers.

    Parameters
    ----------
    name : str
        The parameter's name, used in the error message.
    value : float or array_like
        The value to check, in whatever unit the caller uses.

    Returns
    -------
    float or numpy.ndarray
        ``value`` as a Python float (a scalar) or a float64 array (anything else).

    Raises
    ------
    InputError
        If ``value`` is not a real number (or array of them), or any element is NaN or
        infinite.
    """
    if type(value) is float:  # the common case, without numpy (solvers call this per step)
        if value - value == 0.0:  # False for NaN and for +-infinity
            return value
        raise InputError(f"{name} = {value!r}: must be finite (not NaN or infinity)")
    import numpy as np

    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} = {value!r}: must be a real number") from None
    if arr.ndim == 0:
        x = float(arr)
        if x - x != 0.0:
            raise InputError(f"{name} = {x!r}: must be finite (not NaN or infinity)")
        return x
    if not np.isfinite(arr).all():
        bad = arr[~np.isfinite(arr)].ravel()[0]
        raise InputError(f"{name} = {bad!r}: must be finite (not NaN or infinity)")
    return arr


def check_range(
    name: str,
    value: Any,
    lo: float = -math.inf,
    hi: float = math.inf,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
    unit: str = "",
) -> np.ndarray | float:
    """Check ``lo <= value <= hi`` (open ends as asked) elementwise; return the float value.

    Parameters
    ----------
    name : str
        The parameter's name, used in the error message.
    value : float or array_like
        The value to check, in the unit of ``lo`` and ``hi``.
    lo, hi : float, optional
        The bounds of the valid range, in the unit of ``value`` (default: unbounded).
    lo_open, hi_open : bool, optional
        Whether the bound itself is excluded (default: both ends included).
    unit : str, optional
        The unit shown after the value and the range in the message (for example ``"m"``).

    Returns
    -------
    float or numpy.ndarray
        ``value`` as returned by :func:`check_finite`.

    Raises
    ------
    InputError
        If ``value`` is not finite (see :func:`check_finite`) or an element lies outside the
        range; the message names the first offending value and the range, for example
        ``x = 5.0 m: outside the valid range (0, 1] m``.
    """
    v = check_finite(name, value)
    if type(v) is float:  # a scalar, without numpy
        bad = (v <= lo if lo_open else v < lo) or (v >= hi if hi_open else v > hi)
        first = v
    else:
        import numpy as np

        arr = np.asarray(v)
        low_bad = arr <= lo if lo_open else arr < lo
        high_bad = arr >= hi if hi_open else arr > hi
        mask = low_bad | high_bad
        bad = bool(np.any(mask))
        first = arr[mask].ravel()[0] if bad else None
    if bad:
        left = "(" if lo_open else "["
        right = ")" if hi_open else "]"
        u = f" {unit}" if unit else ""
        raise InputError(
            f"{name} = {first!r}{u}: outside the valid range {left}{lo:g}, {hi:g}{right}{u}"
        )
    return v


def check_choice(name: str, value: Any, choices: list[str] | tuple[str, ...]) -> str:
    """Check that ``value`` is one of ``choices``; the message lists them.

    Parameters
    ----------
    name : str
        The parameter's name, used in the error message.
    value : str
        The name given.
    choices : sequence of str
        The valid names.

    Returns
    -------
    str
        ``value`` unchanged.

    Raises
    ------
    InputError
        If ``value`` is not in ``choices``; the message lists the valid names.
    """
    if value not in choices:
        raise InputError(f"{name} = {value!r}: unknown; valid names are {', '.join(choices)}")
    return value
