"""Input quantities declared once: key with unit, SI name, conversion, range and help.

A :class:`Quantity` is the single description of one input. The scenario field
(:meth:`Quantity.field`), the command-line option (:meth:`Quantity.option`), the sweep-target
parameter (a sweep target's table holds quantities) and the API check (:meth:`Quantity.check`)
are all generated from it, so the range written in an error message, a ``--help`` text, the
scenario reference and the docs is the same everywhere.

>>> from esail.params import A_C_MM_S2
>>> A_C_MM_S2.range_text()
'(0, 1000] mm/s^2'
>>> A_C_MM_S2.to_si(1.0)
0.001
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Any, Callable

from .constants import DEG, MM_S2
from .errors import InputError, check_range

__all__ = ["Quantity", "A_C_MM_S2", "ALPHA_MAX_DEG", "EXPONENT", "GAMMA_90", "SHAPE_P"]


@dataclass(frozen=True)
class Quantity:
    """One input quantity: its SI name, the factor from its key's unit to SI, its range and help.

    The positional order (``si_name, factor, lo, hi, unit, choices, lo_open, doc``) is the one
    the sweep targets' tables use; ``key`` is the scenario/command-line key with its unit
    (``a_c_mm_s2``) and may be left empty where the table holding the quantity names it.

    Parameters
    ----------
    si_name : str
        Name of the SI argument of the library function (``a_c``).
    factor : float
        Multiplier from the key's unit to SI (``MM_S2`` for mm/s^2); 1 for SI or dimensionless.
    lo, hi : float
        Range of valid values, in the key's unit.
    unit : str
        Unit of the key, as written in messages (``"mm/s^2"``); empty for dimensionless.
    choices : tuple of str
        For a named choice instead of a number: the valid names (the range is then unused).
    lo_open, hi_open : bool
        Whether the lower / upper bound is excluded.
    doc : str
        One-line description (the start of the ``--help`` text).
    key : str
        Scenario and command-line key (``a_c_mm_s2``; the option is ``--a-c-mm-s2``).
    integer : bool
        Whether the value is an integer (a count) rather than a float.
    """

    si_name: str
    factor: float = 1.0
    lo: float = -math.inf
    hi: float = math.inf
    unit: str = ""
    choices: tuple[str, ...] = ()
    lo_open: bool = False
    doc: str = ""
    hi_open: bool = False
    key: str = ""
    integer: bool = False

    # --- the range -------------------------------------------------------------------------
    def range_text(self) -> str:
        """The valid range as written in every message, e.g. ``"(0, 1000] mm/s^2"``.

        Returns
        -------
        str
            The interval with its open or closed ends, followed by the unit if there is one;
            for a choice, the valid names.
        """
        if self.choices:
            return "one of " + ", ".join(self.choices)
        left = "(" if self.lo_open else "["
        right = ")" if self.hi_open else "]"
        unit = f" {self.unit}" if self.unit else ""
        return f"{left}{self.lo:g}, {self.hi:g}{right}{unit}"

    def contains(self, value: float) -> bool:
        """Whether ``value`` (in the key's unit) lies in the range.

        Parameters
        ----------
        value : float
            The value in the key's unit.

        Returns
        -------
        bool
            True when ``value`` is finite and inside the range.
        """
        if not math.isfinite(value):
            return False
        low_bad = value <= self.lo if self.lo_open else value < self.lo
        high_bad = value >= self.hi if self.hi_open else value > self.hi
        return not (low_bad or high_bad)

    def check(self, value: Any, name: str | None = None) -> Any:
        """Return ``value`` if it is valid, else raise :class:`~esail.errors.InputError`.

        Parameters
        ----------
        value : float or str
            The value in the key's unit (a name for a choice).
        name : str, optional
            Name used in the message; default the key (or the SI name).

        Returns
        -------
        float or int or str
            The value, as float (int for an integer quantity; unchanged for a choice).

        Raises
        ------
        InputError
            When the value is not a number, not finite, not an integer where one is needed,
            outside the range or not one of the choices; the message names it, the value and
            the valid range.
        """
        label = name or self.key or self.si_name
        if self.choices:
            if value not in self.choices:
                raise InputError(f"{label} = {value!r}: unknown; valid names are {', '.join(self.choices)}")
            return value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(f"{label} = {value!r}: must be a number")
        if self.integer and int(value) != value:
            raise InputError(f"{label} = {value!r}: must be an integer")
        check_range(label, float(value), self.lo, self.hi, lo_open=self.lo_open, hi_open=self.hi_open,
                    unit=self.unit)
        return int(value) if self.integer else float(value)

    # --- conversions -----------------------------------------------------------------------
    def to_si(self, value: float) -> float:
        """Convert ``value`` from the key's unit to SI.

        Parameters
        ----------
        value : float
            Value in the key's unit.

        Returns
        -------
        float
            ``value * factor``.
        """
        return value * self.factor

    def from_si(self, value: float) -> float:
        """Convert ``value`` from SI to the key's unit.

        Parameters
        ----------
        value : float
            Value in SI units.

        Returns
        -------
        float
            ``value / factor``.
        """
        return value / self.factor

    # --- generated front ends --------------------------------------------------------------
    def field(self) -> Any:
        """The pydantic type of a scenario field holding this quantity (in the key's unit).

        Returns
        -------
        typing.Annotated
            ``float`` (``int`` for an integer quantity) with a validator whose error states the
            range, as ``outside the valid range (0, 1000] mm/s^2``, and the description and range
            as the field's description (shown in the generated scenario reference).
        """
        from pydantic import AfterValidator, Field

        def _validate(v: float) -> float:
            if not self.contains(float(v)):
                raise ValueError(f"outside the valid range {self.range_text()}")
            return int(v) if self.integer else float(v)

        described = Field(description=f"{self.doc}; {self.range_text()}" if self.doc else self.range_text())
        return Annotated[int if self.integer else float, AfterValidator(_validate), described]

    def help_text(self, default_text: str | None = None) -> str:
        """The ``--help`` text: description, unit, range and default.

        Parameters
        ----------
        default_text : str, optional
            The default as the user should read it (``"1"``); omitted when None.

        Returns
        -------
        str
            ``"<doc> [<unit>], <range>; default <default_text>."``
        """
        if self.choices:  # click lists the choices itself
            text = self.doc
        else:
            unit = f" [{self.unit}]" if self.unit else " [-]"
            rng = self.range_text().removesuffix(f" {self.unit}") if self.unit else self.range_text()
            text = f"{self.doc}{unit}, {rng}"
        if default_text is not None:
            text += f"; default {default_text}"
        return text + "."

    def option(self, *flags: str, default_text: str | None = None, help: str | None = None) -> Callable:
        """A click option for this quantity: ``--a-c-mm-s2`` stored as ``a_c_mm_s2``.

        Parameters
        ----------
        *flags : str
            Option names; default ``--<key with dashes>``.
        default_text : str, optional
            The default as shown in the help (the value itself is left to the scenario model,
            so an option not given is None).
        help : str, optional
            A help text replacing the generated one.

        Returns
        -------
        callable
            The click decorator.
        """
        import click

        from .cli_types import FLOAT

        if not self.key:
            raise ValueError(f"quantity {self.si_name!r} has no key to make an option of")
        names = flags or (f"--{self.key.replace('_', '-')}",)
        kind = click.Choice(list(self.choices)) if self.choices else (int if self.integer else FLOAT)
        return click.option(*names, self.key, type=kind, default=None,
                            help=help or self.help_text(default_text))


# --- quantities shared by several analyses ---------------------------------------------------
A_C_MM_S2 = Quantity("a_c", MM_S2, 0.0, 1000.0, "mm/s^2", lo_open=True, key="a_c_mm_s2",
                     doc="Characteristic acceleration (thrust acceleration of the Sun-facing sail at 1 au)")
ALPHA_MAX_DEG = Quantity("alpha_max", DEG, 0.0, 45.0, "deg", lo_open=True, key="alpha_max_deg",
                         doc="Classical model: largest cone angle")
EXPONENT = Quantity("exponent", 1.0, 0.0, 3.0, lo_open=True, key="exponent",
                    doc="Radial/classical model: exponent of 1/r of the thrust")
GAMMA_90 = Quantity("gamma_90", 1.0, 0.0, 1.0, lo_open=True, hi_open=True, key="gamma_90",
                    doc="Circle form: thrust ratio gamma at 90 deg pitch")
SHAPE_P = Quantity("P", 1.0, 2.0 / 3.0, 1.0, key="P", doc="Shape model: thrust shape coefficient P")
