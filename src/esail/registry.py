"""The registry of analyses: every list of analyses in esail reads from here.

An analysis is a package (``esail.transfer``, or a third-party package) with the same shape:
model modules, ``kernels.py``, ``scenario.py``, ``targets.py``, ``cli.py`` and ``analysis.py``, the
last holding :data:`ANALYSIS` (an :class:`Analysis`), ``run(spec)`` and ``write_outputs(result,
directory)``. Packages announce their analyses through the entry-point group ``esail.analyses``
(:mod:`importlib.metadata`), each entry naming the ``ANALYSIS`` object of an ``analysis.py``; so a
package installed beside esail adds an analysis, its command, its scenario model and its sweep
targets without editing esail. The command-line group, the scenario loader, the sweep layer,
``esail cases --kind``, the report and the API docs all take their lists from :func:`analyses`.

Loading the registry imports only the light ``analysis.py`` modules; looking up one of esail's
own analyses by its name imports only that one (the entry points are read when the whole list,
an alias or another package's analysis is asked for).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from functools import lru_cache
from importlib import metadata
from types import ModuleType

from .errors import check_choice

__all__ = ["Analysis", "ENTRY_POINT_GROUP", "BUILTIN", "analyses", "get_analysis", "canonical_name", "resolve_name",
           "analysis_module"]

ENTRY_POINT_GROUP = "esail.analyses"

#: esail's own analyses, always registered (also from a source tree that is not installed, where
#: the entry points are absent). Their order is the order of the report: the papers they implement
#: are reproduced in this order (ATT, MT, DNKO, AEP).
BUILTIN = ("thrust", "attitude", "transfer", "displaced", "equilibria", "fly")


@dataclass(frozen=True, kw_only=True)
class Analysis:
    """What the registry knows of one analysis.

    Parameters
    ----------
    name : str
        The one name of the analysis: its command (``esail <name>``), its scenario key
        (``analysis = "<name>"``), its sweep-target prefix, its test folder and plot module.
    package : str
        The importable package holding its modules (``esail.equilibria``).
    title : str
        One line saying what it computes.
    aliases : tuple of str
        Older names still accepted for the command and the scenario key (``("aep",)``).
    papers : tuple of str
        Keys of the papers of the reproduction report it implements (``("AEP",)``).
    """

    name: str
    package: str
    title: str
    aliases: tuple[str, ...] = ()
    papers: tuple[str, ...] = ()

    def module(self, part: str) -> ModuleType:
        """Import one of the analysis's modules.

        Parameters
        ----------
        part : str
            Module name inside the package: ``"cli"``, ``"scenario"``, ``"targets"``, ``"analysis"``.

        Returns
        -------
        module
            The imported module ``<package>.<part>``.
        """
        return importlib.import_module(f"{self.package}.{part}")


def _from_entry_points() -> list[Analysis]:
    found = []
    for ep in metadata.entry_points(group=ENTRY_POINT_GROUP):
        obj = ep.load()
        if not isinstance(obj, Analysis):
            raise TypeError(f"entry point {ep.name!r} of {ENTRY_POINT_GROUP!r} is not an esail.registry.Analysis")
        found.append(obj)
    return found


@lru_cache(maxsize=1)
def analyses() -> dict[str, Analysis]:
    """Every registered analysis, esail's own first (in :data:`BUILTIN` order), then third-party ones.

    Returns
    -------
    dict of str to Analysis
        Name -> analysis. Read once from the entry points of group ``esail.analyses``; esail's
        own analyses are always present.
    """
    own = {name: importlib.import_module(f"esail.{name}.analysis").ANALYSIS for name in BUILTIN}
    others = {a.name: a for a in _from_entry_points() if a.name not in own}
    return {**own, **dict(sorted(others.items()))}


def canonical_name(name: str) -> str:
    """The current name of an analysis given its name or an alias.

    Parameters
    ----------
    name : str
        A name (``"equilibria"``) or an alias (``"aep"``).

    Returns
    -------
    str
        The analysis name.

    Raises
    ------
    InputError
        When no registered analysis has that name or alias.
    """
    if name in BUILTIN:  # esail's own names are always its own analyses: no need to read the table
        return name
    table = analyses()
    if name in table:
        return name
    for a in table.values():
        if name in a.aliases:
            return a.name
    check_choice("analysis", name, tuple(table))
    raise AssertionError("unreachable")  # check_choice raised


def resolve_name(name: str) -> str:
    """:func:`canonical_name` of an analysis's name or alias; any other name unchanged.

    Parameters
    ----------
    name : str
        An ``analysis =`` value or a case kind: an analysis name, an older alias, or a name
        that is not an analysis (``"sweep"``).

    Returns
    -------
    str
        The analysis name for a name or alias, else ``name`` itself.
    """
    if name in BUILTIN:  # as in canonical_name: esail's own names need no table
        return name
    table = analyses()
    if name in table:
        return name
    return next((a.name for a in table.values() if name in a.aliases), name)


def get_analysis(name: str) -> Analysis:
    """The analysis of a name or alias.

    Parameters
    ----------
    name : str
        A name or an alias.

    Returns
    -------
    Analysis
        The registered analysis.

    Raises
    ------
    InputError
        When no registered analysis has that name or alias.
    """
    if name in BUILTIN:  # its own module only, not every analysis and the entry points
        return importlib.import_module(f"esail.{name}.analysis").ANALYSIS
    return analyses()[canonical_name(name)]


def analysis_module(name: str, part: str) -> ModuleType | None:
    """Import ``<package>.<part>`` of an analysis, or None when the package has no such module.

    Parameters
    ----------
    name : str
        The analysis name or alias.
    part : str
        The module: ``"cli"``, ``"scenario"``, ``"targets"``, ``"analysis"``.

    Returns
    -------
    module or None
        The module, or None when it does not exist (an import error inside it is raised).
    """
    a = get_analysis(name)
    full = f"{a.package}.{part}"
    try:
        return importlib.import_module(full)
    except ModuleNotFoundError as exc:
        if exc.name is not None and full.startswith(exc.name):
            return None
        raise
