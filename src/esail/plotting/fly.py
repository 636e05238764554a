"""Figures of a flown transfer (issue 19): pointing error, modulation, voltages, spin, the averaging check.

Every function draws a result of :mod:`esail.fly` (``FlightResult``) or :mod:`esail.attitude.averaged`
(``AveragingCheck``) on ``ax`` (a new figure when None) and returns the axes; nothing is computed
here beyond unit conversion.
"""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes

from ..constants import DAY, DEG, HOUR
from .figure import _ax

__all__ = ["plot_pointing_error", "plot_modulation", "plot_voltages", "plot_spin", "plot_averaging_error"]


def _coasts(ax: Axes, flight) -> None:
    """Shade the coast arcs of a flight."""
    h = flight.history
    off = ~h.thrust_on
    if np.any(off):
        t = h.t / DAY
        ax.fill_between(t, 0, 1, where=off, transform=ax.get_xaxis_transform(), color="0.9", label="coast")


def plot_pointing_error(flight, ax: Axes | None = None, label: str | None = None) -> Axes:
    """Angle between the spin axis and the commanded sail normal [deg] against time [days].

    Parameters
    ----------
    flight : esail.fly.FlightResult
        The flight to draw.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    label : str or None, optional
        The legend label.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    h = flight.history
    _coasts(ax, flight)
    ax.semilogy(h.t / DAY, np.maximum(h.pointing_error / DEG, 1e-12), label=label or f"m_max = {flight.m_max:g}")
    ax.set_xlabel("time [days]")
    ax.set_ylabel("pointing error [deg]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def plot_modulation(flight, ax: Axes | None = None) -> Axes:
    """Modulation applied, requested and needed on the command, with the bound, against time [days].

    Parameters
    ----------
    flight : esail.fly.FlightResult
        The flight to draw.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    h = flight.history
    t = h.t / DAY
    _coasts(ax, flight)
    ax.plot(t, 100 * h.modulation, label="applied")
    ax.plot(t, 100 * np.minimum(h.modulation_request, 1.0), ":", label="requested")
    ax.plot(t, 100 * h.modulation_needed, "--", label="needed on the command")
    ax.axhline(100 * flight.m_max, color="k", lw=0.8, label="bound")
    ax.set_xlabel("time [days]")
    ax.set_ylabel("modulation m [%]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def plot_voltages(flight, ax: Axes | None = None) -> Axes:
    """The two tether voltages [kV] against time [days].

    Parameters
    ----------
    flight : esail.fly.FlightResult
        The flight to draw.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    h = flight.history
    t = h.t / DAY
    on = np.where(h.thrust_on, 1.0, np.nan)
    ax.plot(t, h.V_high / 1e3 * on, label="high half-sail")
    ax.plot(t, h.V_low / 1e3 * on, label="low half-sail")
    ax.set_xlabel("time [days]")
    ax.set_ylabel("tether voltage [kV]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def plot_spin(flight, ax: Axes | None = None) -> Axes:
    """Spin rate over its nominal value against time [days].

    Parameters
    ----------
    flight : esail.fly.FlightResult
        The flight to draw.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    h = flight.history
    ax.semilogy(h.t / DAY, h.omega / h.omega[0], label=f"spin {flight.spin}")
    ax.set_xlabel("time [days]")
    ax.set_ylabel(r"$\omega / \omega_0$")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def plot_averaging_error(check, ax: Axes | None = None, label: str | None = None) -> Axes:
    """Angle between the averaged and the full model's spin axis [deg] against time [h].

    Parameters
    ----------
    check : esail.attitude.AveragingCheck
        The comparison to draw.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    label : str or None, optional
        The legend label.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    ax.plot(check.t / HOUR, check.error / DEG, label=label)
    ax.set_xlabel("time [h]")
    ax.set_ylabel("averaged - full axis [deg]")
    ax.grid(True, alpha=0.3)
    if label:
        ax.legend(fontsize="small")
    return ax
