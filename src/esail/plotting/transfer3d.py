"""3-D minimum-time transfer figures, drawn from result objects (they compute nothing).

From an :class:`esail.transfer.spatial.SpatialTransferResult`: the trajectory in a 3-D view and
in its three projections (x-y, x-z, y-z of the heliocentric ecliptic J2000 frame), thrust arcs
solid and coast arcs dashed, with the departure and arrival orbits (dotted, from their
:class:`~esail.transfer.spatial.Orbit` objects), circles of given solar distances (an escape
radius, a perihelion bound) and the Sun; and the controls against time (cone, pitch and primer
cone angles, throttle, H - 1).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..constants import AU, DAY, DEG
from .figure import new_axes

__all__ = ["new_axes_3d", "plot_trajectory_3d", "plot_projection", "plot_transfer_3d", "plot_controls_3d"]

_PLANES = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}
_ORBIT_SAMPLES = 361


def new_axes_3d(size: tuple[float, float] = (4.6, 4.2)) -> tuple[Figure, list[Axes]]:
    """A 2 x 2 figure: a 3-D view, then the x-y, x-z and y-z projections (no pyplot).

    Parameters
    ----------
    size : tuple of float, optional
        (width, height) of each panel [inch].

    Returns
    -------
    fig : matplotlib.figure.Figure
        The figure (save it with ``fig.savefig``).
    axes : list of matplotlib.axes.Axes
        The 3-D axes and the three projection axes.
    """
    fig = Figure(figsize=(2 * size[0], 2 * size[1]), layout="constrained")
    axes = [fig.add_subplot(2, 2, 1, projection="3d")] + [fig.add_subplot(2, 2, k) for k in (2, 3, 4)]
    return fig, axes


def _arcs(tau: np.ndarray) -> list[tuple[slice, bool]]:
    """(samples, thrust on) of each run of constant thrust state, sharing their end samples."""
    on = tau > 0
    edges = [0, *(np.flatnonzero(on[1:] != on[:-1]) + 1), len(tau)]
    return [(slice(max(a - 1, 0), b), bool(on[a])) for a, b in zip(edges[:-1], edges[1:]) if b > a]


def _orbit_points(orbit) -> np.ndarray:
    """Positions [au] (n, 3) around an orbit, from its own state function."""
    return np.array([orbit.state(nu)[:3] for nu in np.linspace(0.0, 2.0 * np.pi, _ORBIT_SAMPLES)]) / AU


def plot_trajectory_3d(result, orbits: Sequence = (), radii: Sequence[float] = (), ax: Axes | None = None) -> Axes:
    """The transfer in a 3-D view [au]: thrust arcs solid, coast arcs dashed, the Sun a star.

    Parameters
    ----------
    result : esail.transfer.spatial.SpatialTransferResult
        A converged transfer (its ``history`` is drawn).
    orbits : sequence of esail.transfer.spatial.Orbit, optional
        Orbits drawn dotted (the departure and arrival orbits).
    radii : sequence of float, optional
        Solar distances [m] drawn as circles in the ecliptic (an escape radius, a bound).
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D or None, optional
        3-D axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    mpl_toolkits.mplot3d.axes3d.Axes3D
        The axes drawn on.
    """
    if ax is None:
        ax = Figure(figsize=(5.0, 4.6), layout="constrained").add_subplot(projection="3d")
    h = result.history
    p = h.position / AU
    for sel, on in _arcs(h.tau):
        ax.plot(p[sel, 0], p[sel, 1], p[sel, 2], "-" if on else "--", color="C0", lw=1.2)
    ax.plot(p[:1, 0], p[:1, 1], p[:1, 2], "o", color="C2", ms=4)
    ax.plot(p[-1:, 0], p[-1:, 1], p[-1:, 2], "o", color="C3", ms=4)
    for i, orbit in enumerate(orbits):
        q = _orbit_points(orbit)
        ax.plot(q[:, 0], q[:, 1], q[:, 2], ":", color=("C2", "C3")[i % 2], lw=0.9)
    s = np.linspace(0.0, 2.0 * np.pi, _ORBIT_SAMPLES)
    for r in radii:
        ax.plot(r / AU * np.cos(s), r / AU * np.sin(s), 0.0 * s, "-.", color="0.6", lw=0.8)
    ax.plot([0], [0], [0], "*", color="orange", ms=10)
    ax.set_box_aspect((1, 1, 1), zoom=0.85)   # room for the z label beside the next panel
    reach = max([float(np.max(np.abs(p)))] + [r / AU for r in radii]
                + [float(np.max(np.abs(_orbit_points(o)))) for o in orbits])
    for setter in (ax.set_xlim, ax.set_ylim, ax.set_zlim):
        setter(-reach, reach)
    ax.set_xlabel("x [au]")
    ax.set_ylabel("y [au]")
    ax.set_zlabel("z [au]")
    ax.set_title(f"{result.tof_days:.1f} days", fontsize="medium")
    return ax


def plot_projection(result, plane: str = "xy", orbits: Sequence = (), radii: Sequence[float] = (),
                    ax: Axes | None = None) -> Axes:
    """The transfer projected on a coordinate plane [au]: thrust arcs solid, coast arcs dashed.

    The start is a green dot, the end a red one; the departure orbit is dotted green, the
    arrival orbit dotted red, the spheres of ``radii`` (their outlines) dash-dotted grey, the Sun
    a star.

    Parameters
    ----------
    result : esail.transfer.spatial.SpatialTransferResult
        A converged transfer (its ``history`` is drawn).
    plane : {"xy", "xz", "yz"}, optional
        The projection plane.
    orbits : sequence of esail.transfer.spatial.Orbit, optional
        The departure and arrival orbits (drawn dotted).
    radii : sequence of float, optional
        Solar distances [m] drawn as spheres (an escape radius, a bound).
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    ValueError
        If ``plane`` is not one of the three names.
    """
    if plane not in _PLANES:
        raise ValueError(f"plane = {plane!r}: valid values are {', '.join(_PLANES)}")
    ax = new_axes()[1][0] if ax is None else ax
    j, k = _PLANES[plane]
    p = result.history.position / AU
    for sel, on in _arcs(result.history.tau):
        ax.plot(p[sel, j], p[sel, k], "-" if on else "--", color="C0", lw=1.2,
                label=None if sel.start else "thrust on (solid) / off (dashed)")
    ax.plot(p[:1, j], p[:1, k], "o", color="C2", ms=4, label="departure")
    ax.plot(p[-1:, j], p[-1:, k], "o", color="C3", ms=4, label="arrival")
    for i, orbit in enumerate(orbits):
        q = _orbit_points(orbit)
        ax.plot(q[:, j], q[:, k], ":", color=("C2", "C3")[i % 2], lw=0.9)
    s = np.linspace(0.0, 2.0 * np.pi, _ORBIT_SAMPLES)
    for r in radii:   # a sphere's outline in any projection
        ax.plot(r / AU * np.cos(s), r / AU * np.sin(s), "-.", color="0.6", lw=0.8)
    ax.plot([0], [0], "*", color="orange", ms=10)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(f"{plane[0]} [au]")
    ax.set_ylabel(f"{plane[1]} [au]")
    ax.grid(True, alpha=0.3)
    return ax


def plot_transfer_3d(result, orbits: Sequence = (), radii: Sequence[float] = (),
                     axes: Sequence[Axes] | None = None) -> list[Axes]:
    """The 3-D view and the x-y, x-z and y-z projections of a transfer.

    Parameters
    ----------
    result : esail.transfer.spatial.SpatialTransferResult
        A converged transfer.
    orbits : sequence of esail.transfer.spatial.Orbit, optional
        The departure and arrival orbits (drawn dotted).
    radii : sequence of float, optional
        Solar distances [m] drawn as circles (an escape radius, a bound).
    axes : sequence of four axes, or None, optional
        A 3-D axes and three axes (:func:`new_axes_3d`); None (default) makes them.

    Returns
    -------
    list of matplotlib.axes.Axes
        The four axes drawn on.
    """
    axes = list(new_axes_3d()[1] if axes is None else axes)
    plot_trajectory_3d(result, orbits, radii, ax=axes[0])
    for plane, ax in zip(_PLANES, axes[1:]):
        plot_projection(result, plane, orbits, radii, ax=ax)
    axes[1].legend(fontsize="small", loc="upper right")
    return axes


def plot_controls_3d(result, axes: Sequence[Axes] | None = None) -> list[Axes]:
    """The controls against time: cone, pitch and primer cone angles; throttle; H - 1.

    The cone and pitch angles are drawn on the thrust arcs only; the thrust switches are
    dotted vertical lines.

    Parameters
    ----------
    result : esail.transfer.spatial.SpatialTransferResult
        A converged transfer (its ``history`` is drawn).
    axes : sequence of three matplotlib.axes.Axes, or None, optional
        The axes to draw on (angles, throttle, H - 1); None (default) draws on a new figure.

    Returns
    -------
    list of matplotlib.axes.Axes
        The axes drawn on.
    """
    a, b, c = list(new_axes(3)[1] if axes is None else axes)
    h = result.history
    t = h.t / DAY
    on = h.tau > 0
    a.plot(t, np.where(on, h.cone / DEG, np.nan), label=r"cone $\alpha$")
    a.plot(t, np.where(on, h.pitch / DEG, np.nan), "--", label=r"pitch $\alpha_n$")
    a.plot(t, h.delta / DEG, ":", color="0.4", label=r"primer cone $\delta$")
    a.set_ylabel("[deg]")
    a.legend(fontsize="small")
    b.plot(t, h.tau, color="C2")
    b.set_ylim(-0.05, 1.05)
    b.set_ylabel(r"throttle $\tau$")
    c.plot(t, h.hamiltonian - 1.0, color="C1")
    c.set_ylabel(r"$\mathcal{H}(t) - 1$")
    c.ticklabel_format(axis="y", style="sci", scilimits=(0, 0))
    for ax in (a, b, c):
        for s in result.switch_times:
            ax.axvline(s / DAY, color="0.7", lw=0.6, ls=":")
        ax.set_xlabel("t [days]")
        ax.grid(True, alpha=0.3)
    return [a, b, c]
