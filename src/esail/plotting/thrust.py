"""Thrust-model figures: cone angle and gamma against pitch angle, and the thrust locus.

Quarta & Mengali (2016), Figs. 3, 5, 10, 11; Niccolai, Quarta & Mengali (2018), Fig. 1.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Iterable, Sequence

import numpy as np
from matplotlib.axes import Axes

from ..constants import DEG
from .figure import _ax, new_axes

if TYPE_CHECKING:  # the tables module needs scipy.optimize; a figure only reads a table's arrays
    from ..thrust.tables import OptimalPitchTable, ThrustTable

__all__ = ["plot_cone_angle", "plot_gamma", "plot_locus", "plot_cone_and_gamma", "plot_optimal_pitch"]

_STYLES = ("-", "--", "-.", ":")


def _plot_against_pitch(tables: Sequence[ThrustTable], values, ylabel: str, ax: Axes | None,
                        labels: Iterable[str] | None) -> Axes:
    ax = _ax(ax)
    labels = list(labels) if labels is not None else [t.label for t in tables]
    for i, (t, lab) in enumerate(zip(tables, labels)):
        ax.plot(t.alpha_n / DEG, values(t), _STYLES[i % 4], label=lab)
    ax.set_xlabel(r"pitch angle $\alpha_n$ [deg]")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def plot_cone_angle(tables: Sequence[ThrustTable], ax: Axes | None = None,
                    labels: Iterable[str] | None = None) -> Axes:
    """Cone angle [deg] against pitch angle [deg] for each table (QM2016 Figs. 3a, 5a, 11a).

    Parameters
    ----------
    tables : sequence of esail.thrust.tables.ThrustTable
        The tables to draw, one line each.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    labels : iterable of str or None, optional
        One legend label per table; None (default) uses each table's ``label``.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    return _plot_against_pitch(tables, lambda t: t.alpha / DEG, r"cone angle $\alpha$ [deg]", ax, labels)


def plot_gamma(tables: Sequence[ThrustTable], ax: Axes | None = None,
               labels: Iterable[str] | None = None) -> Axes:
    """Dimensionless thrust gamma against pitch angle [deg] (QM2016 Figs. 3b, 5b, 11b).

    Parameters
    ----------
    tables : sequence of esail.thrust.tables.ThrustTable
        The tables to draw, one line each.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    labels : iterable of str or None, optional
        One legend label per table; None (default) uses each table's ``label``.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    return _plot_against_pitch(tables, lambda t: t.gamma, r"dimensionless thrust $\gamma$", ax, labels)


def plot_locus(tables: Sequence[ThrustTable], ax: Axes | None = None,
               iso_cone_deg: Sequence[float] = (-20, -15, -10, -5, 5, 10, 15, 20),
               labels: Iterable[str] | None = None) -> Axes:
    """Normalised (a_theta, a_r) locus with dotted lines of constant cone angle (QM2016 Fig. 10).

    Parameters
    ----------
    tables : sequence of esail.thrust.tables.ThrustTable
        The tables to draw, one line each.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    iso_cone_deg : sequence of float, optional
        The cone angles of the dotted lines [deg].
    labels : iterable of str or None, optional
        One legend label per table; None (default) uses each table's ``label``.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    labels = list(labels) if labels is not None else [t.label for t in tables]
    for i, (t, lab) in enumerate(zip(tables, labels)):
        ax.plot(t.a_theta, t.a_r, _STYLES[i % 4], label=lab)
    for a in iso_cone_deg:
        ax.plot([0.0, np.sin(a * DEG)], [0.0, np.cos(a * DEG)], ":", color="0.6", lw=0.8)
        ax.annotate(f"{a:g}°", (1.02 * np.sin(a * DEG), 1.02 * np.cos(a * DEG)), fontsize="x-small",
                    color="0.4", ha="center")
    ax.set_xlabel(r"$a_\theta / [a_c (r_\oplus/r)]$")
    ax.set_ylabel(r"$a_r / [a_c (r_\oplus/r)]$")
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="lower center")
    return ax


def plot_cone_and_gamma(table: ThrustTable, ax: Axes | None = None) -> Axes:
    """Cone angle (solid, left axis) and gamma (dashed, right axis) on one plot (DNKO Fig. 1).

    Parameters
    ----------
    table : esail.thrust.tables.ThrustTable
        The thrust model's table against the pitch angle.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    ax.plot(table.alpha_n / DEG, table.alpha / DEG, "-", color="C0", label=r"$\alpha$")
    ax.set_xlabel(r"pitch angle $\alpha_n$ [deg]")
    ax.set_ylabel(r"cone angle $\alpha$ [deg]", color="C0")
    right = ax.twinx()
    right.plot(table.alpha_n / DEG, table.gamma, "--", color="C1", label=r"$\gamma$")
    right.set_ylabel(r"dimensionless thrust $\gamma$", color="C1")
    ax.grid(True, alpha=0.3)
    return ax


def plot_optimal_pitch(table: OptimalPitchTable, axes: Sequence[Axes] | None = None) -> list[Axes]:
    """Optimal pitch angle and max H'_alpha_n against delta, with alpha_n = delta/2 (QM2016 Fig. 6).

    Parameters
    ----------
    table : esail.thrust.tables.OptimalPitchTable
        The optimal pitch angle against the primer cone angle delta.
    axes : sequence of two matplotlib.axes.Axes, or None, optional
        The two axes to draw on (pitch angle, then max H'); None (default) draws on a new
        figure.

    Returns
    -------
    list of matplotlib.axes.Axes
        The two axes drawn on.
    """
    if axes is None:
        axes = new_axes(2)[1]
    a, b = axes
    d = table.delta / DEG
    a.plot(d, table.alpha_n_star / DEG, "-", label="numerical maximum of H'")
    a.plot(d, d / 2.0, ":", color="k", label=r"$\alpha_n = \delta/2$")
    a.set_xlabel(r"primer cone angle $\delta$ [deg]")
    a.set_ylabel(r"$\alpha_n^\star$ [deg]")
    a.legend(fontsize="small")
    b.plot(d, table.h_max, "-")
    b.axhline(0.0, color="0.5", lw=0.8)
    for s in (-1, 1):
        b.axvline(s * table.delta_tilde / DEG, color="C3", ls="--", lw=0.8)
    b.set_xlabel(r"primer cone angle $\delta$ [deg]")
    b.set_ylabel(r"max $\mathcal{H}'_{\alpha_n}$")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    return list(axes)
