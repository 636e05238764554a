"""The equilibria analysis as the command and the registry run it: ``run(spec)`` and ``write_outputs``.

:func:`run` takes a validated :class:`~esail.equilibria.scenario.EquilibriaScenario` and returns an
:class:`EquilibriaRun`: one closed-loop run (constant wind, or a random wind with the constant-wind
run beside it), or a Monte Carlo over the pressure with its largest-distance run re-run in full;
:func:`write_outputs` writes ``summary.json``, the tables and the figures. The numerical modules are
imported when :func:`run` is called, so importing this module (as the registry does) stays cheap.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..registry import Analysis
from ..results import OutcomeOf

__all__ = ["ANALYSIS", "EquilibriaRun", "run", "write_outputs"]

ANALYSIS = Analysis(name="equilibria", package="esail.equilibria",
                    title="Artificial equilibrium points near L1 kept by voltage feedback",
                    aliases=("aep",), papers=("AEP",))


@dataclass(frozen=True, kw_only=True)
class EquilibriaRun(OutcomeOf):
    """What :func:`run` computed for an equilibria scenario.

    Parameters
    ----------
    spec : EquilibriaScenario
        The validated scenario.
    plan : EquilibriaPlan
        Its SI objects.
    summary : dict
        The content of ``summary.json``.
    result : ClosedLoopResult or None
        The run (a :class:`~esail.equilibria.RandomWindResult` under a random wind); None for a
        Monte Carlo.
    constant : ClosedLoopResult or None
        Beside a random-wind run: the constant-wind run of the same length.
    monte_carlo : MonteCarloResult or None
        The Monte Carlo, when the scenario has ``[monte_carlo]``.
    worst : RandomWindResult or None
        The Monte Carlo's run with the largest distance, re-run with its full history.
    worst_index : int or None
        Its index.
    worst_constant : ClosedLoopResult or None
        The constant-wind run beside it.
    """

    spec: Any
    plan: Any
    summary: dict[str, Any]
    result: Any = None
    constant: Any = None
    monte_carlo: Any = None
    worst: Any = None
    worst_index: int | None = None
    worst_constant: Any = None

    @property
    def outcome(self) -> Any:
        """The result whose success, status and message this run reports (the Monte Carlo or the run)."""
        return self.monte_carlo if self.monte_carlo is not None else self.result


def _aep_summary(plan: Any) -> dict[str, Any]:
    from ..constants import HOUR, MM_S2
    from .linear import closed_loop_eigenvalues, critical_gain, unstable_eigenvalue

    a, fb = plan.aep, plan.feedback
    ev = closed_loop_eigenvalues(a, fb.k1, fb.k2)
    return {"rho_sun0": a.rho_sun0, "a_c0_mm_s2": a.a_c0 / MM_S2, "beta0": a.beta0, "mass_ratio": a.mass_ratio,
            "warning_time_h": a.warning_time() / HOUR, "k_star": critical_gain(a).k_star,
            "unstable_eigenvalue_uncontrolled": unstable_eigenvalue(a), "k1": fb.k1, "k2": fb.k2,
            "closed_loop_eigenvalues": [[float(e.real), float(e.imag)] for e in ev]}


def _run_summary(r: Any) -> dict[str, Any]:
    from ..constants import AU, KM, YEAR

    out = {"status": r.status, "success": r.success, "message": r.message, "model": r.model,
           "max_distance_km": r.max_distance / KM, "max_distance_au": r.max_distance / AU,
           "t_max_distance_years": r.t_max_distance / YEAR, "mean_distance_km": r.mean_distance / KM,
           "final_distance_km": float(r.distance[-1]) / KM, "max_beta_variation_percent": 100 * r.max_beta_variation,
           "t_end_years": r.t_end / YEAR, "t_lost_years": None if r.t_lost != r.t_lost else r.t_lost / YEAR,
           "steps": r.n_steps,
           # the Jacobi constant is an integral only without feedback in the circular problem
           "jacobi_drift": None if r.jacobi_drift != r.jacobi_drift else r.jacobi_drift}
    if hasattr(r, "saturated_fraction"):
        out.update(saturated_legs=int(r.saturated.sum()), saturated_fraction=r.saturated_fraction,
                   voltage_mean_kv=r.voltage_mean / 1e3, voltage_std_kv=r.voltage_std / 1e3,
                   voltage_peak_kv=r.voltage_peak / 1e3, voltage_low_kv=r.voltage_low / 1e3,
                   legs_integrated=r.n_legs_integrated)
    return out


def _mc_summary(mc: Any) -> dict[str, Any]:
    from ..constants import AU, KM

    return {
        "status": mc.status, "success": mc.success, "message": mc.message, "runs": mc.runs, "seed": mc.seed,
        "pressure_model": mc.pressure, "mean_distance_km": mc.mean_distance / KM,
        "mean_max_distance_km": mc.mean_max_distance / KM, "global_max_distance_km": mc.global_max_distance / KM,
        "global_max_distance_au": mc.global_max_distance / AU,
        "max_distance_percentiles_km": {str(k): v / KM for k, v in mc.max_distance_percentiles.items()},
        "saturated_fraction": mc.saturated_fraction, "runs_lost": mc.n_lost,
        "max_beta_variation_percent": 100 * mc.max_beta_variation, "voltage_mean_kv": mc.voltage_mean / 1e3,
        "voltage_peak_kv": mc.voltage_peak / 1e3, "elapsed_s": mc.elapsed}


def _common(plan: Any) -> dict[str, Any]:
    common = {"perturbation": plan.perturbation, "spatial": plan.spatial, "lost_distance": plan.lost_distance}
    if plan.sample_interval is not None:
        common["sample_interval"] = plan.sample_interval
    return common


def _single_run(plan: Any) -> tuple[Any, Any]:
    """The run of a deterministic or random-wind scenario, and the constant-wind run beside the latter."""
    import numpy as np

    from ..solarwind import pressure_model
    from .closed_loop import simulate
    from .montecarlo import n_legs_for
    from .random_wind import simulate_random_wind

    common = _common(plan)
    if plan.law is None:
        r = simulate(plan.aep, plan.feedback, plan.duration, elliptic=plan.elliptic, eccentricity=plan.eccentricity,
                     f0=plan.f0, feedforward=plan.feedforward, **common)
        return r, None
    model = pressure_model(plan.pressure, **plan.pressure_options)
    rng = np.random.default_rng(0 if plan.seed is None else plan.seed)
    p = model.draw(rng, n_legs_for(plan.duration, plan.leg))
    r = simulate_random_wind(plan.aep, plan.feedback, plan.law, p, plan.leg, **common)
    const = simulate(plan.aep, plan.feedback, len(p) * plan.leg, **common)
    return r, const


def _monte_carlo(plan: Any, workers: int | None, scheduler: str | None, progress: bool) -> dict[str, Any]:
    """The Monte Carlo, its largest-distance run re-run in full and the constant-wind run beside it."""
    from ..constants import DAY
    from .closed_loop import simulate
    from .montecarlo import monte_carlo_run, run_monte_carlo

    kw: dict[str, Any] = {}
    if plan.sample_interval is not None:
        kw["sample_interval"] = plan.sample_interval
    mc = run_monte_carlo(plan.aep, plan.feedback, plan.law, plan.pressure, runs=plan.runs, seed=plan.seed,
                         duration=plan.duration, leg=plan.leg, perturbation=plan.perturbation,
                         lost_distance=plan.lost_distance, pressure_options=plan.pressure_options,
                         workers=1 if (workers is None and not scheduler) else workers, scheduler=scheduler,
                         progress=progress, **kw)
    i_worst = int(mc.table["max_distance"].to_numpy(dtype=float).argmax())
    worst = monte_carlo_run(i_worst, mc)
    const = simulate(plan.aep, plan.feedback, worst.duration, perturbation=plan.perturbation,
                     spatial=worst.spatial, sample_interval=DAY)
    return {"monte_carlo": mc, "worst": worst, "worst_index": i_worst, "worst_constant": const}


def run(spec: Any, *, source: str = "command line", base: str | None = None, workers: int | None = None,
        scheduler: str | None = None, progress: bool = False) -> EquilibriaRun:
    """Run an equilibria scenario: one closed-loop run, or a Monte Carlo.

    Parameters
    ----------
    spec : EquilibriaScenario
        The validated scenario.
    source : str
        Where it came from, recorded in ``summary.json``.
    base : str, optional
        Directory against which a relative pressure-file path is taken.
    workers : int, optional
        Monte Carlo: worker processes (default 1, this process; N > 1 a local Dask cluster).
    scheduler : str, optional
        Monte Carlo: address of a running Dask scheduler.
    progress : bool
        Monte Carlo: show a progress bar.

    Returns
    -------
    EquilibriaRun
        Everything :func:`write_outputs` writes and the command prints.

    Raises
    ------
    InputError
        When a setting cannot be used (for example a pressure file that cannot be read).
    """
    plan = spec.plan(base)
    summary: dict[str, Any] = {"source": source, "scenario": spec.model_dump(mode="json"), "aep": _aep_summary(plan)}
    if plan.kind == "montecarlo":
        parts = _monte_carlo(plan, workers, scheduler, progress)
        summary["monte_carlo"] = _mc_summary(parts["monte_carlo"])
        return EquilibriaRun(spec=spec, plan=plan, summary=summary, **parts)
    result, constant = _single_run(plan)
    summary["run"] = _run_summary(result)
    return EquilibriaRun(spec=spec, plan=plan, summary=summary, result=result, constant=constant)


def _write_json(path: Path, obj: Any) -> None:
    path.write_text(json.dumps(obj, indent=2, default=float) + "\n")


def _trajectory_csv(path: Path, r: Any) -> None:
    from ..constants import DAY, KM
    from ..io import write_csv

    cols = {"t_days": r.t / DAY, "dx_km": r.offset[:, 0] / KM, "dy_km": r.offset[:, 1] / KM,
            "dz_km": r.offset[:, 2] / KM, "distance_km": r.distance / KM, "beta": r.beta,
            "delta_beta_percent": 100 * (r.beta / r.aep.beta0 - 1)}
    if hasattr(r, "voltage"):
        cols["voltage_kv"] = r.voltage / 1e3
    write_csv(path, cols, [f"esail aep: {r.model} problem, {r.feedback.kind} control (k1 = {r.feedback.k1:g}, "
                           f"k2 = {r.feedback.k2:g}); offsets from the AEP along the synodic axes",
                           f"status {r.status}: {r.message}"])


def _figures(tmp: Path, plan: Any, r: Any, constant: Any) -> None:
    import numpy as np

    from ..plotting import new_axes
    from ..plotting.equilibria import (plot_beta_variation, plot_distance, plot_eigenvalues, plot_radial_history,
                                       plot_trajectory, plot_voltage)
    from .linear import critical_gain, eigenvalue_curves

    fig, (a,) = new_axes(1, size=(5.5, 5.0))
    plot_trajectory(r, ax=a)
    fig.savefig(tmp / "trajectory.png", dpi=110)
    fig, (a, b) = new_axes(2)
    plot_distance([r], ax=a)
    plot_beta_variation([r], ax=b)
    fig.savefig(tmp / "distance_beta.png", dpi=110)
    ratio = plan.feedback.k2 / plan.feedback.k1 if plan.feedback.k1 > 0 else 0.0
    ks = critical_gain(plan.aep, ratio).k_star
    fig, (a,) = new_axes(1)
    plot_eigenvalues(eigenvalue_curves([plan.aep], np.linspace(0.0, 3.0 * ks, 301), ratio), ax=a)
    fig.savefig(tmp / "eigenvalues.png", dpi=110)
    if constant is not None:
        fig, (a, b) = new_axes(2)
        plot_radial_history(r, constant, ax=a)
        plot_voltage(r, ax=b)
        fig.savefig(tmp / "radial_voltage.png", dpi=110)


def _runs_table(mc: Any) -> Any:
    """The Monte Carlo's per-run table in the units of runs.csv."""
    from ..constants import KM, YEAR

    tab = mc.table.copy()
    units = {"max_distance": KM, "mean_distance": KM, "final_distance": KM, "t_max_distance": YEAR,
             "voltage_mean": 1e3, "voltage_std": 1e3, "voltage_peak": 1e3, "voltage_low": 1e3, "pressure_mean": 1e-9,
             "t_lost": YEAR}
    names = {"max_distance": "max_distance_km", "mean_distance": "mean_distance_km", "final_distance": "final_distance_km",
             "t_max_distance": "t_max_distance_years", "voltage_mean": "voltage_mean_kv", "voltage_std": "voltage_std_kv",
             "voltage_peak": "voltage_peak_kv", "voltage_low": "voltage_low_kv", "pressure_mean": "pressure_mean_npa",
             "t_lost": "t_lost_years"}
    for k, f in units.items():
        if k in tab:
            tab[k] = tab[k] / f
    return tab.rename(columns=names)


def write_outputs(run_: EquilibriaRun, directory: Path) -> list[Path]:
    """Write the summary, tables and figures of a run into ``directory``.

    Parameters
    ----------
    run_ : EquilibriaRun
        What :func:`run` returned.
    directory : pathlib.Path
        An existing (empty) directory; the command makes it atomically.

    Returns
    -------
    list of pathlib.Path
        A run: summary.json, trajectory.csv and its figures; a Monte Carlo: summary.json, runs.csv
        and montecarlo.png.
    """
    import matplotlib

    matplotlib.use("Agg")
    _write_json(directory / "summary.json", run_.summary)
    if run_.monte_carlo is not None:
        from ..plotting import new_axes
        from ..plotting.equilibria import plot_monte_carlo, plot_radial_history

        _runs_table(run_.monte_carlo).to_csv(directory / "runs.csv")
        fig, (a, b) = new_axes(2)
        plot_monte_carlo(run_.monte_carlo, ax=a)
        plot_radial_history(run_.worst, run_.worst_constant, ax=b)
        b.set_title(f"run {run_.worst_index} (largest distance)", fontsize="small")
        fig.savefig(directory / "montecarlo.png", dpi=110)
        return [directory / n for n in ("summary.json", "runs.csv", "montecarlo.png")]
    _trajectory_csv(directory / "trajectory.csv", run_.result)
    _figures(directory, run_.plan, run_.result, run_.constant)
    names = ["summary.json", "trajectory.csv", "trajectory.png", "distance_beta.png", "eigenvalues.png"]
    if run_.constant is not None:
        names.append("radial_voltage.png")
    return [directory / n for n in names]
