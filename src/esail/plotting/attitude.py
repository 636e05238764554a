"""Attitude figures (Bassetto, Mengali & Quarta 2019, Figs. 4-7 and 9, and the closed-loop check).

Every function draws result objects of :mod:`esail.attitude` (``AttitudeHistory``,
``RemovalCurves``, ``ClosedLoopHistory``) on ``ax`` (a new figure when None) and returns the axes;
nothing is computed here beyond unit conversion.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
from matplotlib.axes import Axes

from ..constants import DEG, HOUR
from .figure import _ax

__all__ = ["plot_pitch", "plot_axis", "plot_thrust", "plot_removal", "plot_closed_loop_pitch",
           "plot_closed_loop_azimuth", "plot_drift_vs_tethers"]

_STYLES = ("-", "--", "-.", ":")


def plot_pitch(history, ax: Axes | None = None, label: str | None = None, style: str = "-") -> Axes:
    """Pitch angle alpha_n [deg] against time [s] (ATT Figs. 4 and 6, top).

    Parameters
    ----------
    history : esail.attitude.AttitudeHistory
        The attitude propagation to draw.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    label : str or None, optional
        The legend label; None (default) uses ``history.label`` (no legend when both are empty).
    style : str, optional
        The matplotlib line style.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    ax.plot(history.t, history.alpha_n / DEG, style, label=label or history.label or None)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(r"$\alpha_n$ [deg]")
    ax.grid(True, alpha=0.3)
    if label or history.label:
        ax.legend(fontsize="small")
    return ax


def plot_axis(history, ax: Axes | None = None) -> Axes:
    """Components k_x, k_y of the spin axis in the inertial frame against time [s] (Figs. 4 and 6).

    Parameters
    ----------
    history : esail.attitude.AttitudeHistory
        The attitude propagation to draw.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    ax.plot(history.t, history.k_inertial[:, 0], "-", label=r"$k_x$")
    ax.plot(history.t, history.k_inertial[:, 1], "--", label=r"$k_y$")
    ax.set_xlabel("time [s]")
    ax.set_ylabel(r"$k_x,\ k_y$")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def plot_thrust(history, ax: Axes | None = None, component: str = "xyz") -> Axes:
    """Thrust components F_x, F_y, F_z [mN] in the inertial frame against time [s] (Figs. 5 and 7).

    Parameters
    ----------
    history : esail.attitude.AttitudeHistory
        The attitude propagation to draw (its thrust in N, drawn in mN).
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    component : str, optional
        The components to draw, any of ``"x"``, ``"y"``, ``"z"`` (default all three).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    for i, (c, st) in enumerate(zip("xyz", _STYLES)):
        if c in component:
            ax.plot(history.t, history.thrust[:, i] * 1e3, st, label=f"$F_{c}$")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("thrust [mN]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def plot_removal(curves, ax: Axes | None = None, toivanen: bool = True) -> Axes:
    """sigma1/sigma against alpha_n [deg]: Eq. (40), Eq. (42) and the tether-by-tether roots (Fig. 9).

    Eq. (40) is solid, Eq. (42) (scaled) dotted, the numerical roots of the tether-by-tether
    torque balance are markers; one colour per sail.

    Parameters
    ----------
    curves : esail.attitude.RemovalCurves
        The torque-removal curves of one or more sails.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    toivanen : bool, optional
        Whether to draw the Eq. (42) curves.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    a = curves.alpha_n / DEG
    for i, lab in enumerate(curves.labels):
        line, = ax.plot(a, curves.eq40[i], "-", label=lab)
        if toivanen:
            ax.plot(a, curves.toivanen[i], ":", color=line.get_color())
        if len(curves.alpha_root):
            ax.plot(curves.alpha_root / DEG, curves.root[i], "o", ms=3.5, mfc="none", color=line.get_color())
    ax.set_xlabel(r"pitch angle $\alpha_n$ [deg]")
    ax.set_ylabel(r"$\sigma_1/\sigma$")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="x-small", title="solid Eq. (40), dotted Eq. (42),\no tether-by-tether root",
              title_fontsize="x-small")
    return ax


def plot_closed_loop_pitch(runs: Sequence, ax: Axes | None = None, free=None, offset: bool = False,
                           t_max: float | None = None) -> Axes:
    """Pitch angle under voltage modulation against time [s] (and, dashed, without control: ``free``).

    Parameters
    ----------
    runs : sequence of esail.attitude.ClosedLoopHistory
        The closed-loop runs, one line each.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    free : esail.attitude.AttitudeHistory or None, optional
        The same sail without control, drawn dashed (not drawn when ``offset``).
    offset : bool, optional
        Plot alpha_n - alpha_n* [mdeg] instead of alpha_n [deg].
    t_max : float or None, optional
        The right end of the time axis [s] (a view limit); None: matplotlib's choice.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    if free is not None and not offset:
        ax.plot(free.t, free.alpha_n / DEG, "--", color="0.6", lw=0.8, label="no control")
    for i, r in enumerate(runs):
        y = (r.alpha_n - r.alpha_target) / DEG * 1e3 if offset else r.alpha_n / DEG
        ax.plot(r.t, y, _STYLES[i % 4], lw=1.0, label=r.label or r.law)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(r"$\alpha_n - \alpha_n^*$ [mdeg]" if offset else r"$\alpha_n$ [deg]")
    if t_max is not None:
        ax.set_xlim(0.0, t_max)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="x-small")
    return ax


def plot_closed_loop_azimuth(runs: Sequence, ax: Axes | None = None) -> Axes:
    """Azimuth of the spin axis about the Sun line [deg] against time [h] (the turn of the transverse thrust).

    Parameters
    ----------
    runs : sequence of esail.attitude.ClosedLoopHistory
        The closed-loop runs, one line each; the azimuth is drawn from its start value.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    for i, r in enumerate(runs):
        ax.plot(r.t / HOUR, (r.azimuth - r.azimuth[0]) / DEG, _STYLES[i % 4], lw=1.0, label=r.label or r.law)
    ax.set_xlabel("time [h]")
    ax.set_ylabel("azimuth of k about the Sun line [deg]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="x-small")
    return ax


def plot_drift_vs_tethers(runs: Sequence, ax: Axes | None = None, labels: Sequence[str] = ()) -> Axes:
    """|azimuth drift| [deg/h] against the number of tethers: measured (markers) and predicted (lines).

    Parameters
    ----------
    runs : sequence of sequences of esail.attitude.ClosedLoopHistory
        Groups of closed-loop runs, one group per start condition, one run per number of
        tethers N.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    labels : sequence of str, optional
        One legend label per group; missing ones are ``"group i"``.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    for i, group in enumerate(runs):
        n = np.array([r.N for r in group])
        meas = np.abs([r.drift_rate for r in group]) / DEG * HOUR
        pred = np.abs([r.predicted_drift_rate for r in group]) / DEG * HOUR
        lab = labels[i] if i < len(labels) else f"group {i + 1}"
        line, = ax.loglog(n, meas, "o", label=f"{lab}: simulated")
        ax.loglog(n, np.maximum(pred, 1e-6), "-", color=line.get_color(), lw=0.9, label=f"{lab}: averaged theory")
    from matplotlib.ticker import NullFormatter, ScalarFormatter

    ax.set_xticks(sorted({r.N for group in runs for r in group}))
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("number of tethers N")
    ax.set_ylabel("|azimuth drift| [deg/h]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="x-small")
    return ax
