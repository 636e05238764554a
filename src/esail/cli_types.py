"""Option types shared by every ``esail`` command (the analyses' commands import them from here)."""

from __future__ import annotations

import math
from typing import Any

import click

__all__ = ["FiniteFloat", "FLOAT"]


class FiniteFloat(click.ParamType):
    """A float option that refuses NaN and infinity.

    Use the shared instance :data:`FLOAT` as ``click.option(..., type=FLOAT)``; a value that
    is not a finite number makes click report a usage error naming the option.
    """

    name = "number"

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> float:
        """Convert the option's text to a finite float.

        Parameters
        ----------
        value : str or float
            The value given on the command line (or a default).
        param : click.Parameter or None
            The option being converted, named in the error message.
        ctx : click.Context or None
            The current click context.

        Returns
        -------
        float
            The value as a finite float.

        Raises
        ------
        click.BadParameter
            If ``value`` is not a number or is NaN or infinite.
        """
        try:
            x = float(value)
        except (TypeError, ValueError):
            self.fail(f"{value!r} is not a number", param, ctx)
        if not math.isfinite(x):
            self.fail(f"{value!r} is not finite", param, ctx)
        return x


FLOAT = FiniteFloat()
