"""Artificial-equilibrium-point figures (Niccolai, Caruso, Quarta & Mengali, Figs. 3-7, and the
Monte Carlo and lower-tail figures of esail) drawn from result objects; nothing is computed here
beyond unit conversion."""

from __future__ import annotations

from typing import Sequence

import numpy as np
from matplotlib.axes import Axes

from ..constants import AU, DEG, KM, KV, MM_S2, NPA, YEAR
from ..equilibria.linear import EigenvalueCurves
from ..equilibria.montecarlo import MonteCarloResult
from ..equilibria.sensitivity import PressureTail, SensitivityStudy
from ..equilibria.closed_loop import AnomalyScan
from ..equilibria.results import ClosedLoopResult, RandomWindResult
from .figure import _ax

__all__ = ["plot_eigenvalues", "plot_trajectory", "plot_distance", "plot_beta_variation", "plot_radial_history",
           "plot_monte_carlo", "plot_sensitivity", "plot_pressure_tail", "plot_voltage", "plot_scan"]


def plot_eigenvalues(curves: EigenvalueCurves, ax: Axes | None = None) -> Axes:
    """Real parts of the closed-loop eigenvalues against the gain, one colour per AEP, k* dotted (Figs. 3, 5).

    Parameters
    ----------
    curves : esail.equilibria.EigenvalueCurves
        The eigenvalues [1/canonical time] against the gain, for each AEP.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    for i, a_c0 in enumerate(curves.a_c0):
        re = curves.eigenvalues[i].real
        for j in range(re.shape[1]):
            ax.plot(curves.k, re[:, j], "-", color=f"C{i}", lw=1.2,
                    label=f"$a_{{c_0}}$ = {a_c0 / MM_S2:.3g} mm/s$^2$" if j == 0 else None)
        ax.axvline(curves.k_star[i], color=f"C{i}", ls=":", lw=0.9)
    ax.axhline(0.0, color="k", lw=0.6)
    kind = "k" if curves.derivative_ratio else "k_1"
    ax.set_xlabel(f"gain ${kind}$" + (f" ($k_2$ = {curves.derivative_ratio:g} $k_1$)" if curves.derivative_ratio else " ($k_2$ = 0)"))
    ax.set_ylabel(r"Re $\lambda_i$ [1/canonical time]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="x-small")
    return ax


def plot_trajectory(result: ClosedLoopResult, ax: Axes | None = None, label: str | None = None) -> Axes:
    """The path relative to the AEP in the ecliptic (synodic axes) [km]; AEP green, start red (Figs. 4, 6).

    Parameters
    ----------
    result : esail.equilibria.ClosedLoopResult
        The closed-loop simulation.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    label : str or None, optional
        The legend label of the path.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    ax.plot(result.offset[:, 0] / KM, result.offset[:, 1] / KM, "-", lw=0.5, color="C0", label=label)
    ax.plot([0.0], [0.0], "o", color="green", ms=6, label="AEP")
    ax.plot(result.offset[:1, 0] / KM, result.offset[:1, 1] / KM, "o", color="red", ms=5, label="start (Eq. 28)")
    ax.set_xlabel(r"$x - x_0$ [km] (radial)")
    ax.set_ylabel(r"$y$ [km] (transverse)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="x-small")
    ax.set_title(f"{result.feedback.kind} control, $k_1$ = {result.feedback.k1:g}, $k_2$ = {result.feedback.k2:g}, "
                 f"{result.model}", fontsize="small")
    return ax


def plot_distance(results: Sequence[ClosedLoopResult], labels: Sequence[str] | None = None,
                  ax: Axes | None = None) -> Axes:
    """Distance from the AEP [km] against time [years]; each run's largest distance marked.

    Parameters
    ----------
    results : sequence of esail.equilibria.ClosedLoopResult
        The closed-loop simulations, one line each.
    labels : sequence of str or None, optional
        One legend label per result; None (default): ``"<feedback kind>, <model>"``.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    labels = list(labels) if labels is not None else [f"{r.feedback.kind}, {r.model}" for r in results]
    for i, (r, lab) in enumerate(zip(results, labels)):
        ax.plot(r.t / YEAR, r.distance / KM, "-", lw=0.8, color=f"C{i}", label=lab)
        ax.plot([r.t_max_distance / YEAR], [r.max_distance / KM], "v", color=f"C{i}", ms=5)
    ax.set_xlabel("time [years]")
    ax.set_ylabel("distance from the AEP [km]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="x-small")
    return ax


def plot_beta_variation(results: Sequence[ClosedLoopResult], labels: Sequence[str] | None = None,
                        ax: Axes | None = None) -> Axes:
    """(beta - beta0) / beta0 [%] against time [years]: the relative voltage change of the feedback.

    Parameters
    ----------
    results : sequence of esail.equilibria.ClosedLoopResult
        The closed-loop simulations, one line each.
    labels : sequence of str or None, optional
        One legend label per result; None (default): ``"<feedback kind>, <model>"``.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    labels = list(labels) if labels is not None else [f"{r.feedback.kind}, {r.model}" for r in results]
    for i, (r, lab) in enumerate(zip(results, labels)):
        ax.plot(r.t / YEAR, 100.0 * (r.beta / r.aep.beta0 - 1.0), "-", lw=0.8, color=f"C{i}", label=lab)
    ax.set_xlabel("time [years]")
    ax.set_ylabel(r"$(\beta - \beta_0)/\beta_0$ [%]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="x-small")
    return ax


def plot_radial_history(random: RandomWindResult, constant: ClosedLoopResult | None = None,
                        ax: Axes | None = None) -> Axes:
    """Synodic x [au] against time [years]: constant pressure (black), random (blue), AEP (green) (Fig. 7).

    Legs on which the voltage saturated are marked in red.

    Parameters
    ----------
    random : esail.equilibria.RandomWindResult
        The simulation under a random solar-wind pressure.
    constant : esail.equilibria.ClosedLoopResult or None, optional
        The same AEP under constant pressure, drawn in black when given.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    x0 = random.aep.x0
    if constant is not None:
        ax.plot(constant.t / YEAR, x0 + constant.offset[:, 0] / AU, "-", color="k", lw=0.8, label="constant pressure")
    ax.plot(random.t / YEAR, x0 + random.offset[:, 0] / AU, "-", color="C0", lw=0.8, label="random pressure")
    ax.axhline(x0, color="green", lw=1.2, label="AEP")
    sat = np.nonzero(random.saturated)[0]
    if len(sat):
        ax.plot(sat * random.leg / YEAR, np.full(len(sat), x0), "|", color="red", ms=8, label="saturated legs")
    ax.set_xlabel("time [years]")
    ax.set_ylabel(r"$x$ [au] (synodic)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="x-small")
    return ax


def plot_voltage(result: RandomWindResult, ax: Axes | None = None) -> Axes:
    """Grid voltage [kV] against time [years]: per-leg feedforward (steps), V_max and V_0.

    Parameters
    ----------
    result : esail.equilibria.RandomWindResult
        The simulation under a random solar-wind pressure.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    n = len(result.leg_voltage)
    t = np.arange(n + 1) * result.leg / YEAR
    ax.stairs(result.leg_voltage / KV, t, color="C0", lw=0.6, label="leg voltage (Eq. 26)")
    ax.axhline(result.law.V_max / KV, color="red", ls="--", lw=0.8, label=r"$V_{max}$")
    ax.axhline(result.law.V0 / KV, color="green", ls=":", lw=0.8, label=r"$V_0$")
    ax.set_xlabel("time [years]")
    ax.set_ylabel("grid voltage [kV]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="x-small")
    return ax


def plot_monte_carlo(mc: MonteCarloResult, ax: Axes | None = None) -> Axes:
    """Histograms over runs of the largest and of the time-mean distance [km].

    Parameters
    ----------
    mc : esail.equilibria.MonteCarloResult
        The Monte Carlo runs (those with status 0 or 1 are counted).
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    tab = mc.table
    ok = tab[tab["status"].isin([0, 1])]
    mx = ok["max_distance"].to_numpy(dtype=float) / KM
    mean = ok["mean_distance"].to_numpy(dtype=float) / KM
    bins = np.linspace(0.0, max(mx.max(), 1.0) * 1.05, 31)
    ax.hist(mx, bins=bins, alpha=0.6, color="C0", label="largest distance of a run")
    ax.hist(mean, bins=bins, alpha=0.6, color="C1", label="time-mean distance of a run")
    ax.axvline(mc.mean_max_distance / KM, color="C0", ls="--", lw=0.9)
    ax.axvline(mc.mean_distance / KM, color="C1", ls="--", lw=0.9)
    ax.set_xlabel("distance from the AEP [km]")
    ax.set_ylabel(f"runs (of {mc.runs})")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="x-small")
    ax.set_title(mc.pressure, fontsize="x-small")
    return ax


def plot_sensitivity(study: SensitivityStudy, ax: Axes | None = None, published: Sequence[float] = ()) -> Axes:
    """Distance statistics [km] against the probability of a saturating pressure (log scale).

    Parameters
    ----------
    study : esail.equilibria.SensitivityStudy
        The Monte Carlo statistics of each pressure model.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    published : sequence of float, optional
        Published distances [m], drawn as grey horizontal lines.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    rows = [r for r in study.rows if r.p_below_saturation > 0]
    zero = [r for r in study.rows if r.p_below_saturation <= 0]
    x = np.array([r.p_below_saturation for r in rows])
    order = np.argsort(x)
    for key, lab, mk, c in (("global_max_distance", "global maximum", "^", "C3"),
                            ("mean_max_distance", "mean of the run maxima", "o", "C0"),
                            ("mean_distance", "mean of the time means", "s", "C1")):
        y = np.array([getattr(r, key) for r in rows]) / KM
        ax.plot(x[order], y[order], mk + "-", color=c, lw=0.8, label=lab)
    for r in zero:
        ax.annotate(f"{r.label}: P = 0", (0.02, 0.02), xycoords="axes fraction", fontsize="xx-small")
    for v, ls in zip(published, ("--", ":")):
        ax.axhline(v / KM, color="grey", ls=ls, lw=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(f"P(p < p_sat = {study.saturation_pressure / NPA:.3g} nPa)")
    ax.set_ylabel("distance from the AEP [km]")
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize="x-small")
    return ax


def plot_pressure_tail(tail: PressureTail, ax: Axes | None = None) -> Axes:
    """CDFs of the pressure models in the lower tail [nPa], p_sat dashed; measured data as steps.

    Parameters
    ----------
    tail : esail.equilibria.PressureTail
        The models' CDFs over a pressure grid, and the measured pressures when present.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    if tail.data is not None:
        d = tail.data
        ax.step(d / NPA, np.arange(1, len(d) + 1) / len(d), where="post", color="k", lw=1.0, label="OMNI days")
    for i, lab in enumerate(tail.labels):
        ax.plot(tail.p / NPA, tail.cdf[i], "-", color=f"C{i}", lw=1.0, label=lab)
    ax.axvline(tail.saturation_pressure / NPA, color="red", ls="--", lw=0.8, label="saturation pressure")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(tail.p[0] / NPA, tail.p[-1] / NPA)
    ax.set_ylim(1e-6, 1.0)
    ax.set_xlabel("dynamic pressure at 1 au [nPa]")
    ax.set_ylabel("P(pressure below)")
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize="xx-small")
    return ax


def plot_scan(scan: AnomalyScan, ax: Axes | None = None, published: Sequence[float] = ()) -> Axes:
    """Largest distance [au] against the initial true anomaly [deg] (the elliptic problem's unknown input).

    Parameters
    ----------
    scan : esail.equilibria.AnomalyScan
        The largest distance of each run over the initial true anomaly f0.
    ax : matplotlib.axes.Axes or None, optional
        The axes to draw on; None (default) draws on a new figure.
    published : sequence of float, optional
        Published distances [m], one per line of ``scan``, drawn dashed in the same colours.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    for i, lab in enumerate(scan.labels):
        ax.plot(scan.f0 / DEG, scan.max_distance[i] / AU, "o-", ms=3, color=f"C{i}", label=lab)
    for i, v in enumerate(published):
        ax.axhline(v / AU, color=f"C{i}", ls="--", lw=0.8)
    ax.set_xlabel(r"initial true anomaly $f_0$ [deg]")
    ax.set_ylabel("largest distance from the AEP [au]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="x-small")
    ax.set_title(f"elliptic problem, e = {scan.eccentricity:.5f}" + (", with feedforward" if scan.feedforward else ""),
                 fontsize="small")
    return ax
