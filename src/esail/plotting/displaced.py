"""Displaced-orbit figures (Niccolai, Quarta & Mengali 2018, Figs. 3-8) from result objects."""

from __future__ import annotations

from typing import Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import ListedColormap

from ..constants import AU, DEG, MM_S2, YEAR
from ..displaced import EclipticCurves, GrowthComparison, HeliostationaryCurve, StabilityMap, Type2Curves
from .figure import _ax

__all__ = ["plot_type2", "plot_ecliptic", "plot_heliostationary", "plot_stability_map", "plot_admissible",
           "plot_growth_comparison"]


def plot_type2(curves: Type2Curves, branch: int = 1, ax: Axes | None = None, style: str = "-",
               label_prefix: str = "") -> Axes:
    """Required a_c [mm/s^2] of Type II orbits against psi [deg], one line per r (Figs. 3-4).

    Parameters
    ----------
    curves : esail.displaced.Type2Curves
        The Type II requirement over (r, psi).
    branch : int, optional
        The solution branch to draw, 1 or 2 (the model's branches, 1-based).
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    style : str, optional
        The matplotlib line style.
    label_prefix : str, optional
        Text put before each legend label ``r = ... au``.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    for i, r in enumerate(curves.r):
        ax.plot(curves.psi / DEG, curves.a_c[branch - 1, i] / MM_S2, style, color=f"C{i}",
                label=f"{label_prefix}r = {r / AU:g} au")
    ax.set_xlabel(r"elevation $\psi$ [deg]")
    ax.set_ylabel(r"$a_c$ [mm/s$^2$]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="x-small")
    return ax


def plot_ecliptic(curves: Sequence[EclipticCurves], ax: Axes | None = None,
                  styles: Sequence[str] = ("-", "--"), labels: Sequence[str] = ("", "")) -> Axes:
    """Ecliptic-orbit radius [au] against a_c [mm/s^2], one line per period (Fig. 5).

    Parameters
    ----------
    curves : sequence of esail.displaced.EclipticCurves
        One set of curves per thrust model, each with one line per orbital period.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    styles : sequence of str, optional
        One matplotlib line style per entry of ``curves``.
    labels : sequence of str, optional
        One legend prefix per entry of ``curves`` (for example the thrust model).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    for c, st, lab in zip(curves, styles, labels):
        for i, T in enumerate(c.period):
            ax.plot(c.a_c / MM_S2, c.r[i] / AU, st, color=f"C{i}", label=f"{lab}T = {T / YEAR:g} yr")
    ax.set_xlabel(r"$a_c$ [mm/s$^2$]")
    ax.set_ylabel(r"$r$ [au]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="x-small")
    return ax


def plot_heliostationary(curves: Sequence[HeliostationaryCurve], ax: Axes | None = None,
                         styles: Sequence[str] = ("-", "--"), labels: Sequence[str] = ("", "")) -> Axes:
    """Heliostationary distance [au] against a_c [mm/s^2] (Fig. 6).

    Parameters
    ----------
    curves : sequence of esail.displaced.HeliostationaryCurve
        One curve per thrust model.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    styles : sequence of str, optional
        One matplotlib line style per entry of ``curves``.
    labels : sequence of str, optional
        One legend label per entry of ``curves`` (for example the thrust model).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    for c, st, lab in zip(curves, styles, labels):
        ax.plot(c.a_c / MM_S2, c.r / AU, st, label=lab)
    ax.set_xlabel(r"$a_c$ [mm/s$^2$]")
    ax.set_ylabel(r"$r_l$ [au]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


_CMAP = ListedColormap(["#4c9a2a", "#d9d9d9", "#9e9e9e", "#5f5f5f"])


def plot_stability_map(m: StabilityMap, variant: str = "corrected", ax: Axes | None = None) -> Axes:
    """Stable (green), unstable, cone angle above the maximum, thrust towards the Sun (Fig. 7).

    Parameters
    ----------
    m : esail.displaced.StabilityMap
        The stability and feasibility map over (psi, w).
    variant : str, optional
        The coefficients whose stability is drawn: ``"corrected"`` (default) or ``"paper"``.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    cat = np.where(m.status == 1, 3, np.where(m.status == 2, 2, np.where(m.stable[variant], 0, 1)))
    ax.pcolormesh(m.psi / DEG, m.w, cat, cmap=_CMAP, vmin=-0.5, vmax=3.5, shading="nearest", rasterized=True)
    from matplotlib.patches import Patch

    names = ["feasible, stable", "feasible, unstable", "cone angle > max", "thrust towards the Sun"]
    ax.legend(handles=[Patch(color=_CMAP(i), label=n) for i, n in enumerate(names)], fontsize="x-small",
              loc="upper right")
    ax.set_xlabel(r"elevation $\psi$ [deg]")
    ax.set_ylabel(r"$\omega^2/\tilde\omega^2$")
    ax.set_title(f"{variant} coefficients", fontsize="small")
    return ax


def plot_admissible(m: StabilityMap, ax: Axes | None = None, variants: Sequence[str] = ("paper", "corrected")) -> Axes:
    """Admissible (feasible and stable) band of w against psi [deg] (Fig. 8).

    Parameters
    ----------
    m : esail.displaced.StabilityMap
        The stability and feasibility map over (psi, w).
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    variants : sequence of str, optional
        The coefficients whose bands are drawn, one colour each.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    for i, v in enumerate(variants):
        lo, hi = m.admissible_w_range(v)
        ax.fill_between(m.psi / DEG, lo, hi, alpha=0.35, color=f"C{i}", label=f"{v} coefficients", step="mid")
    ax.set_xlabel(r"elevation $\psi$ [deg]")
    ax.set_ylabel(r"admissible $\omega^2/\tilde\omega^2$")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def plot_growth_comparison(c: GrowthComparison, ax: Axes | None = None) -> Axes:
    """Nonlinear growth rate against the two linear predictions [units of omega_tilde].

    Parameters
    ----------
    c : esail.displaced.GrowthComparison
        Measured and predicted growth rates at sample points (only the successful ones drawn).
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    ok = c.success
    top = float(np.nanmax(np.r_[c.measured[ok], c.paper[ok], c.corrected[ok], 0.1]))
    ax.plot([0, top], [0, top], ":", color="0.5")
    ax.plot(c.corrected[ok], c.measured[ok], "o", ms=4, label="corrected coefficients")
    ax.plot(c.paper[ok], c.measured[ok], "x", ms=5, label="paper's coefficients (Eqs. 28-31)")
    ax.set_xlabel(r"linear growth rate [$\tilde\omega$]")
    ax.set_ylabel(r"simulated growth rate [$\tilde\omega$]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax
