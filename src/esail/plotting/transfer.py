"""Minimum-time transfer figures, drawn from result objects (they compute nothing).

Quarta & Mengali (2016): Figs. 7-9 (control law against the primer cone angle, from
:class:`esail.transfer.ControlLawTable`), Figs. 13 and 15 (minimum time against r1 or a_c, from
:class:`esail.transfer.TransferStudy`), Figs. 14 and 16 (trajectories, coast arcs dashed), Fig. 17
(time histories) and Fig. 18 (Eq. 49 against the actual time), from
:class:`esail.transfer.TransferResult`; plus the diagnostics of an extremal (switching function
and H along it).
"""

from __future__ import annotations

from typing import Iterable, Sequence

import numpy as np
from matplotlib.axes import Axes

from ..constants import AU, DAY, DEG, GM_SUN, MM_S2
from .figure import new_axes

__all__ = ["plot_trajectory", "plot_diagnostics", "plot_throttle", "plot_histories", "plot_study", "plot_eq49",
           "plot_control_law", "plot_thrust_off"]

_STYLES = ("-", "--", "-.", ":")


def _ax(ax: Axes | None) -> Axes:
    return new_axes()[1][0] if ax is None else ax


def plot_trajectory(results: Sequence, ax: Axes | None = None, labels: Iterable[str] | None = None,
                    circles: bool = True) -> Axes:
    """Trajectories in the orbit plane [au]: thrust arcs solid, coast arcs dashed (Figs. 14, 16).

    Parameters
    ----------
    results : sequence of esail.transfer.TransferResult
        The transfers, one colour each.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    labels : iterable of str or None, optional
        One legend label per transfer; None (default): the flight time in days.
    circles : bool, optional
        Whether to draw the initial and final circular orbits (dotted).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    labels = list(labels) if labels is not None else [f"{r.tof_days:.0f} days" for r in results]
    drawn = set()
    for i, (res, lab) in enumerate(zip(results, labels)):
        h = res.history
        color = f"C{i % 10}"
        x, y = h.r * np.cos(h.theta) / AU, h.r * np.sin(h.theta) / AU
        first = True
        for k in np.unique(h.arc):
            sel = h.arc == k
            on = h.tau[sel][0] > 0
            ax.plot(x[sel], y[sel], "-" if on else "--", color=color, lw=1.2,
                    label=lab if first else None)
            first = False
        ax.plot(x[-1:], y[-1:], "o", color=color, ms=3)
        if circles:
            for rr in (res.r0, res.r1):
                key = round(rr / AU, 9)
                if key in drawn:
                    continue
                drawn.add(key)
                s = np.linspace(0, 2 * np.pi, 361)
                ax.plot(rr / AU * np.cos(s), rr / AU * np.sin(s), ":", color="0.6", lw=0.8)
    ax.plot([0], [0], "*", color="orange", ms=10)
    ax.set_aspect("equal")
    ax.set_xlabel("x [au]")
    ax.set_ylabel("y [au]")
    ax.grid(True, alpha=0.3)
    if results:
        ax.legend(fontsize="small", loc="upper right")
    return ax


def plot_diagnostics(result, axes: Sequence[Axes] | None = None) -> list[Axes]:
    """The switching function (thrust on where positive) and H - 1 along the extremal.

    Parameters
    ----------
    result : esail.transfer.TransferResult
        A converged transfer (its ``history`` is drawn).
    axes : sequence of two matplotlib.axes.Axes, or None, optional
        The axes to draw on (switching function, then H - 1); None (default) draws on a new
        figure.

    Returns
    -------
    list of matplotlib.axes.Axes
        The axes drawn on.
    """
    if axes is None:
        axes = new_axes(2)[1]
    a, b = axes
    h = result.history
    s = h.t / result.tof
    for k in np.unique(h.arc):
        sel = h.arc == k
        a.plot(s[sel], h.switching[sel], "-" if h.tau[sel][0] > 0 else "--", color="C0")
    a.axhline(0.0, color="0.4", lw=0.8)
    for t in result.switch_times:
        a.axvline(t / result.tof, color="0.7", lw=0.6, ls=":")
    a.set_xlabel(r"$t / \Delta t^\star$")
    a.set_ylabel("switching function (max H' per unit)")
    a.grid(True, alpha=0.3)
    b.plot(s, h.hamiltonian - 1.0, color="C1")
    b.set_xlabel(r"$t / \Delta t^\star$")
    b.set_ylabel(r"$\mathcal{H}(t) - 1$")
    b.ticklabel_format(axis="y", style="sci", scilimits=(0, 0))
    b.grid(True, alpha=0.3)
    return [a, b]


def plot_throttle(result, ax: Axes | None = None) -> Axes:
    """The throttle tau against t / dt*, with the singular arcs shaded.

    tau is 1 with the thrust on, 0 with it off, and in between on a singular arc.

    Parameters
    ----------
    result : esail.transfer.TransferResult
        A converged transfer (its ``history`` is drawn).
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    if ax is None:
        ax = new_axes(1)[1][0]
    h = result.history
    ax.plot(h.t / result.tof, h.tau, color="C2")
    for a, b in result.singular_arcs:
        ax.axvspan(a / result.tof, b / result.tof, color="C2", alpha=0.12, lw=0)
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlabel(r"$t / \Delta t^\star$")
    ax.set_ylabel(r"throttle $\tau$ (shaded: singular arcs)")
    ax.grid(True, alpha=0.3)
    return ax


def plot_histories(result, axes: Sequence[Axes] | None = None) -> list[Axes]:
    """Fig. 17: r, u and v, the cone angle and h against t / dt*.

    The four panels: r [au]; u and v over the local circular speed; the cone angle [deg] (on
    the thrust arcs); h over the initial and over the local circular angular momentum.

    Parameters
    ----------
    result : esail.transfer.TransferResult
        A converged transfer (its ``history`` is drawn).
    axes : sequence of four matplotlib.axes.Axes, or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    list of matplotlib.axes.Axes
        The axes drawn on.
    """
    if axes is None:
        axes = new_axes(4, size=(4.0, 3.4))[1]
    a, b, c, d = axes
    h = result.history
    s = h.t / result.tof
    vc = np.sqrt(GM_SUN / h.r)
    a.plot(s, h.r / AU)
    a.set_ylabel("r [au]")
    b.plot(s, h.u / vc, label=r"$u/\sqrt{\mu/r}$")
    b.plot(s, h.v / vc, "--", label=r"$v/\sqrt{\mu/r}$")
    b.legend(fontsize="small")
    c.plot(s, np.where(h.tau > 0, h.alpha / DEG, np.nan))
    c.set_ylabel(r"cone angle $\alpha^\star$ [deg]")
    d.plot(s, h.h / np.sqrt(GM_SUN * result.r0), label=r"$h/\sqrt{\mu r_0}$")
    d.plot(s, h.h / np.sqrt(GM_SUN * h.r), "--", label=r"$h/\sqrt{\mu r}$")
    d.legend(fontsize="small")
    for ax in axes:
        ax.set_xlabel(r"$t / \Delta t^\star$")
        ax.grid(True, alpha=0.3)
    return list(axes)


def plot_study(study, ax: Axes | None = None, labels: dict[str, str] | None = None) -> Axes:
    """Minimum flight time [days] against r1 [au] or a_c [mm/s^2] (Figs. 13, 15).

    The refined model is solid, the classical model dashed.

    Parameters
    ----------
    study : esail.transfer.TransferStudy
        The parametric study in r1 or in a_c.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    labels : dict of str to str, or None, optional
        Legend label by model name, replacing the default ones.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    x = study.values / (AU if study.param == "r1" else MM_S2)
    names = {"refined": "refined", "circle": "refined", "classical": "classical (Eq. 3)"}
    for i, m in enumerate(study.models):
        ax.plot(x, study.tof(m) / DAY, "-" if m != "classical" else "--", marker=".",
                label=(labels or {}).get(m, names.get(m, m)))
    ax.set_xlabel(r"$r_1$ [au]" if study.param == "r1" else r"$a_c$ [mm/s$^2$]")
    ax.set_ylabel(r"minimum flight time $\Delta t^\star$ [days]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def plot_eq49(study, eq49: np.ndarray, ax: Axes | None = None, model: str = "refined") -> Axes:
    """Fig. 18: the actual minimum time (solid) and Eq. (49) (dashed) against a_c [mm/s^2].

    Parameters
    ----------
    study : esail.transfer.TransferStudy
        The parametric study in a_c.
    eq49 : numpy.ndarray
        The flight times of Eq. (49) [s], one per value of ``study``
        (:func:`esail.transfer.eq49_flight_time`).
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    model : str, optional
        The model of ``study`` whose actual times are drawn.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    x = study.values / MM_S2
    ax.plot(x, study.tof(model) / DAY, "-", label="indirect (actual)")
    ax.plot(x, np.asarray(eq49) / DAY, "--", label="Eq. (49)")
    ax.set_xlabel(r"$a_c$ [mm/s$^2$]")
    ax.set_ylabel(r"$\Delta t^\star$ [days]")
    ax.set_yscale("log")
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize="small")
    return ax


def plot_control_law(tables: Sequence, which: str, ax: Axes | None = None,
                     labels: Iterable[str] | None = None) -> Axes:
    """Figs. 7-9: the optimal control law against the primer cone angle delta [deg].

    Parameters
    ----------
    tables : sequence of esail.transfer.ControlLawTable
        The control laws, one line style each.
    which : {"pitch", "cone", "gamma", "switching", "components"}
        What to draw: ``"pitch"`` alpha_n* [deg] and 90 tau* (Fig. 7); ``"cone"`` alpha* [deg]
        (Fig. 8a); ``"gamma"`` gamma* (Fig. 8b); ``"switching"`` the maximum of H' per unit,
        whose sign is tau*; ``"components"`` a_r* and a_theta* (Fig. 9).
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    labels : iterable of str or None, optional
        One legend label per table; None (default) uses each table's ``law``.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    ValueError
        If ``which`` is not one of the five names.
    """
    ax = _ax(ax)
    labels = list(labels) if labels is not None else [t.law for t in tables]
    for i, (t, lab) in enumerate(zip(tables, labels)):
        x = t.delta / DEG
        ls = _STYLES[i % 4]
        on = t.tau > 0
        if which == "pitch":
            ax.plot(x, np.where(on, t.alpha_n / DEG, np.nan), ls, label=rf"$\alpha_n^\star$, {lab}")
            ax.plot(x, 90.0 * t.tau, ls, color="0.5", lw=0.8, label=r"$90\,\tau^\star$" if i == 0 else None)
            ax.set_ylabel("[deg]")
        elif which == "cone":
            ax.plot(x, np.where(on, t.alpha / DEG, np.nan), ls, label=lab)
            ax.set_ylabel(r"$\alpha^\star$ [deg]")
        elif which == "gamma":
            ax.plot(x, np.where(on, t.gamma, np.nan), ls, label=lab)
            ax.set_ylabel(r"$\gamma^\star$")
        elif which == "switching":
            ax.plot(x, t.switching, ls, label=lab)
            ax.axhline(0.0, color="0.4", lw=0.8)
            ax.set_ylabel(r"max $\mathcal{H}'$ per unit (switching function)")
        elif which == "components":
            ax.plot(x, t.a_r, ls, label=rf"$a_r^\star$, {lab}")
            ax.plot(x, t.a_theta, ls, label=rf"$a_\theta^\star$, {lab}")
            ax.set_ylabel(r"thrust / $a_c (r_\oplus/r)$")
        else:
            raise ValueError(f"which = {which!r}: valid values are pitch, cone, gamma, switching, components")
        for s in (-1, 1):
            ax.axvline(s * t.thrust_off_angle / DEG, color="0.7", lw=0.6, ls=":")
    ax.set_xlabel(r"primer cone angle $\delta$ [deg]")
    ax.set_xlim(-180, 180)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def plot_thrust_off(table, ax: Axes | None = None) -> Axes:
    """Fig. 12: the refined model's thrust circle in the (a_theta, a_r) plane, with the thrust-off arc.

    The plane is normalised by a_c r_E/r. The arc used by the optimal law is solid, the arc it
    never uses (thrust off) dashed, and the two half-lines from the origin tangent to the
    circle that bound it dotted.

    Parameters
    ----------
    table : esail.transfer.ControlLawTable
        The refined (circle) control law's table.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    at = table.gamma * np.sin(table.alpha)
    ar = table.gamma * np.cos(table.alpha)
    on = table.tau > 0
    ax.plot(np.where(on, at, np.nan), np.where(on, ar, np.nan), "-", label=r"$\tau^\star = 1$")
    ax.plot(np.where(~on, at, np.nan), np.where(~on, ar, np.nan), "--", label=r"$\tau^\star = 0$")
    a_max = table.thrust_off_angle - 0.5 * np.pi          # Eq. (42): the tangent's cone angle
    reach = float(np.max(table.gamma))
    for s in (-1, 1):
        ax.plot([0, s * reach * np.sin(a_max)], [0, reach * np.cos(a_max)], ":", color="0.4", lw=0.9)
    ax.plot([0], [0], "k.")
    ax.set_aspect("equal")
    ax.set_xlabel(r"$a_\theta / [a_c (r_\oplus/r)]$")
    ax.set_ylabel(r"$a_r / [a_c (r_\oplus/r)]$")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax
