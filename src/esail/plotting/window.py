"""Launch-window figure, drawn from a :class:`esail.transfer.spatial.WindowResult` (it computes nothing).

The minimum flight time [days] against the departure date (the E-sail counterpart of a porkchop
plot): the E-sail's scan, the photon sail's beside it when the result has one, the dates that did
not converge as crosses on the axis, and the best (refined) departure marked.
"""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes

from ..constants import DAY
from .figure import new_axes

__all__ = ["plot_window"]


def _scan(ax: Axes, result, label: str, style: str) -> None:
    days = np.where(result.converged, result.tof / DAY, np.nan)
    dates = result.departure_dates()
    ax.plot(dates, days, style, label=label)
    failed = ~np.asarray(result.converged, bool)
    if failed.any():
        ax.plot(dates[failed], np.zeros(int(failed.sum())), "x", color="0.4", clip_on=False,
                label=f"{label}: not converged")


def plot_window(result, ax: Axes | None = None) -> Axes:
    """Minimum flight time against departure date over a launch window.

    Parameters
    ----------
    result : esail.transfer.spatial.WindowResult
        The scan (``epochs``, ``tof``, ``converged``, ``best``, ``photon``).
    ax : matplotlib.axes.Axes, optional
        Where to draw; default a new figure's axes.

    Returns
    -------
    matplotlib.axes.Axes
        The axes.
    """
    if ax is None:
        ax = new_axes(1, size=(6.4, 4.0))[1][0]
    _scan(ax, result, f"E-sail ({result.model})", "o-")
    if result.photon is not None:
        _scan(ax, result.photon, "photon sail", "s--")
    best = result.best
    if best is not None and best.success:
        ax.plot(best.departure_dates(), [best.tof_days], "*", color="C3", markersize=14,
                label=f"best: {best.tof_days:.1f} days")
    ax.set_xlabel("departure date (UTC)")
    ax.set_ylabel("minimum flight time [days]")
    ax.set_title(f"{result.departure_body} to {result.target}, a_c = {result.a_c * 1e3:g} mm/s$^2$")
    ax.set_ylim(bottom=0.0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    ax.figure.autofmt_xdate()
    return ax
