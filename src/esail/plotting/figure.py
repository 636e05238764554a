"""New figures for the plotting functions: a row of axes, laid out by matplotlib or by fixed margins.

``layout="constrained"`` (the default) lets matplotlib's constrained layout measure every label
and place the axes; it costs a measuring pass over all the text before each save (about 0.1 s
per panel on a 2-core machine). ``layout="fixed"`` places the axes by margins written in inches,
with no measuring: the commands use it for their figures of plain axes (labels, ticks, a
legend inside, a title), where it draws the same panels in about half the time.
"""

from __future__ import annotations

from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..errors import InputError

__all__ = ["new_axes", "LAYOUTS"]

LAYOUTS = ("constrained", "fixed")

# Fixed margins [inch]: room for tick labels of up to ~7 characters and an axis label at 10 pt
# (left, between panels), tick labels and an x label (bottom), a title or an offset text such as
# "1e-9" (top).
_LEFT, _RIGHT, _BOTTOM, _TOP, _BETWEEN = 0.85, 0.2, 0.6, 0.35, 0.95


def new_axes(ncols: int = 1, size: tuple[float, float] = (5.0, 3.8),
             layout: str = "constrained") -> tuple[Figure, list[Axes]]:
    """A figure with ``ncols`` axes side by side (no pyplot, no GUI backend).

    Parameters
    ----------
    ncols : int, optional
        The number of axes, side by side.
    size : tuple of float, optional
        (width, height) of each axes' share of the figure [inch].
    layout : {"constrained", "fixed"}, optional
        ``"constrained"``: matplotlib's constrained layout (it measures the labels at each
        save); ``"fixed"``: margins fixed in inches, no measuring (cheaper, for plain axes
        whose labels fit the margins).

    Returns
    -------
    fig : matplotlib.figure.Figure
        The figure (save it with ``fig.savefig``).
    axes : list of matplotlib.axes.Axes
        Its ``ncols`` axes, left to right.

    Raises
    ------
    InputError
        If ``layout`` is not one of :data:`LAYOUTS`.
    """
    if layout not in LAYOUTS:
        raise InputError(f"layout = {layout!r}: valid values are {', '.join(LAYOUTS)}")
    width, height = size[0] * ncols, size[1]
    if layout == "constrained":
        fig = Figure(figsize=(width, height), layout="constrained")
    else:
        fig = Figure(figsize=(width, height))
        panel = (width - _LEFT - _RIGHT - (ncols - 1) * _BETWEEN) / ncols
        fig.subplots_adjust(left=_LEFT / width, right=1.0 - _RIGHT / width, bottom=_BOTTOM / height,
                            top=1.0 - _TOP / height, wspace=_BETWEEN / panel)
    axes = [fig.add_subplot(1, ncols, i + 1) for i in range(ncols)]
    return fig, axes


def _ax(ax: Axes | None) -> Axes:
    """``ax``, or the one axes of a new figure when it is None."""
    return new_axes()[1][0] if ax is None else ax
