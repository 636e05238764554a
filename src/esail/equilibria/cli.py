"""``esail aep``: an L1-type artificial equilibrium point held by voltage feedback.

Parse options and/or a scenario file (``analysis = "aep"``), call :mod:`esail.equilibria`, write
the output directory whole or not at all. Only click, pathlib and the shared option types are
imported at module level: the ``esail`` command imports this module at every start.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from ..cli_types import FLOAT

_PRESSURE_MODELS = ["empirical", "sequence", "lognormal", "gamma", "samples", "tabulated"]


def _data_from(scenario: Path | None, case: str | None, opts: dict[str, Any]) -> tuple[dict[str, Any], str, str | None]:
    """Scenario data: the file, then the case, then the options (later ones win)."""
    from ..cases import get_case
    from ..constants import DAY, KM, KV, MM_S2, YEAR
    from ..errors import InputError
    from ..scenario import load_scenario

    data: dict[str, Any] = {"analysis": "aep"}
    source, base = "command line", None
    if scenario is not None:
        spec = load_scenario(scenario)
        if spec.analysis != "aep":
            raise InputError(f"{scenario}: analysis = {spec.analysis!r}: esail aep needs analysis = \"aep\"")
        data = spec.model_dump(exclude_none=True)
        source, base = str(scenario), str(Path(scenario).resolve().parent)
    if case is not None:
        c = get_case(case, kind="aep")
        p = dict(c.params)
        data["aep"] = {"a_c0_mm_s2": p["a_c0"] / MM_S2, "mass_ratio": p["mass_ratio"]}
        if "V0" in p:
            data["random_wind"] = {**data.get("random_wind", {}), "V0_kv": p["V0"] / KV, "V_max_kv": p["V_max"] / KV,
                                   "leg_days": p["leg"] / DAY}
            data.setdefault("simulation", {})["duration_years"] = p["duration"] / YEAR
            data["monte_carlo"] = {**data.get("monte_carlo", {}), "runs": int(p["runs"])}
            data["perturbation"] = {"dx_km": p["perturbation_position"] / KM, "dy_km": p["perturbation_position"] / KM,
                                    "dvx_m_s": p["perturbation_velocity"], "dvy_m_s": p["perturbation_velocity"]}
        source = f"case {case}"
    o = {k: v for k, v in opts.items() if v is not None and v is not False}
    if "seed" in o and "runs" not in o and "monte_carlo" not in data:
        raise InputError("--seed: only for a Monte Carlo (give --runs N)")
    if "a_c0_mm_s2" in o or "rho_sun0" in o:
        data["aep"] = {k: v for k, v in data.get("aep", {}).items() if k == "mass_ratio"}
    table_of = {"a_c0_mm_s2": "aep", "rho_sun0": "aep", "k1": "control", "k2": "control",
                "duration_years": "simulation", "model": "simulation", "eccentricity": "simulation",
                "f0_deg": "simulation", "feedforward": "simulation", "spatial": "simulation",
                "dz_km": "perturbation", "dvz_m_s": "perturbation", "V0_kv": "random_wind", "V_max_kv": "random_wind",
                "leg_days": "random_wind", "cap": "random_wind", "runs": "monte_carlo", "seed": "monte_carlo"}
    for key, table in table_of.items():
        if key in opts and opts[key] is not None:
            data.setdefault(table, {})[key] = opts[key]
            source = "command line"
    if o.get("random_wind") or "runs" in o or "seed" in o or o.get("pressure_model") or o.get("pressure_file"):
        data.setdefault("random_wind", {})
    if o.get("pressure_model") or o.get("pressure_file"):
        pr = data["random_wind"].setdefault("pressure", {})
        if o.get("pressure_model"):
            pr.clear()
            pr["model"] = o["pressure_model"]
        if o.get("pressure_file"):
            pr["path"] = str(o["pressure_file"])
            pr.setdefault("model", "samples")
            base = None
    if "aep" not in data:
        raise InputError("no equilibrium point: give a scenario file, --case, --a-c0-mm-s2 or --rho-sun0")
    if "random_wind" in data and "duration_years" not in data.get("simulation", {}) and scenario is None:
        data.setdefault("simulation", {})["duration_years"] = 10.0   # the paper's random-wind span
    return data, source, base


def _write_json(path: Path, obj: Any) -> None:
    import json

    path.write_text(json.dumps(obj, indent=2, default=float) + "\n")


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


def _aep_summary(plan: Any) -> dict[str, Any]:
    from ..constants import HOUR, MM_S2
    from .linear import closed_loop_eigenvalues, critical_gain, unstable_eigenvalue

    a, fb = plan.aep, plan.feedback
    ev = closed_loop_eigenvalues(a, fb.k1, fb.k2)
    return {"rho_sun0": a.rho_sun0, "a_c0_mm_s2": a.a_c0 / MM_S2, "beta0": a.beta0, "mass_ratio": a.mass_ratio,
            "warning_time_h": a.warning_time() / HOUR, "k_star": critical_gain(a).k_star,
            "unstable_eigenvalue_uncontrolled": unstable_eigenvalue(a), "k1": fb.k1, "k2": fb.k2,
            "closed_loop_eigenvalues": [[float(e.real), float(e.imag)] for e in ev]}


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


@click.command("aep")
@click.argument("scenario", required=False, type=click.Path(path_type=Path))
@click.option("--case", help="A named AEP preset [-] (see `esail cases --kind aep`): aep-0.1, aep-0.3, aep-1, "
                             "aep-random-wind.")
@click.option("--a-c0-mm-s2", "a_c0_mm_s2", type=FLOAT, help="Characteristic acceleration of the AEP [mm/s^2], (0, 10].")
@click.option("--rho-sun0", type=FLOAT, help="Sun-AEP distance over 1 au [-], [0.3, 0.98999) (below the natural L1 point).")
@click.option("--k1", type=FLOAT, help="Proportional gain of Eq. (22) [-, canonical units], [0, 1000]; default 5.")
@click.option("--k2", type=FLOAT, help="Derivative gain of Eq. (22) [-, canonical units], [0, 1000]; default 0.")
@click.option("--duration-years", type=FLOAT, help="Length of a run [years], (0, 1000]; default 50 (10 with a random wind).")
@click.option("--model", type=click.Choice(["circular", "elliptic"]), help="Dynamical model [-]; default circular.")
@click.option("--eccentricity", type=FLOAT, help="Elliptic model: Earth+Moon eccentricity [-], [0, 0.9]; default 0.0167086.")
@click.option("--f0-deg", type=FLOAT, help="Elliptic model: initial true anomaly [deg]; default 0 (perihelion).")
@click.option("--feedforward/--no-feedforward", default=None,
              help="Elliptic model: add the nominal beta0/r(f) that holds the pulsating AEP [-]; default off.")
@click.option("--spatial/--planar", default=None, help="3-D motion [-]; default: when the perturbation has z parts.")
@click.option("--dz-km", type=FLOAT, help="Out-of-plane insertion error [km]; default 0.")
@click.option("--dvz-m-s", "dvz_m_s", type=FLOAT, help="Out-of-plane insertion velocity error [m/s]; default 0.")
@click.option("--random-wind", is_flag=True, help="Random solar-wind pressure on each leg (AEP Sec. III-B) [-].")
@click.option("--v0-kv", "V0_kv", type=FLOAT, help="Nominal grid voltage V0 [kV], > 0; default 25.")
@click.option("--v-max-kv", "V_max_kv", type=FLOAT, help="Largest grid voltage V_max [kV], >= V0; default 80.")
@click.option("--leg-days", type=FLOAT, help="Leg length [days], > 0; default 1.")
@click.option("--cap", type=click.Choice(["total", "feedforward"]),
              help="What V_max caps [-]: the total voltage (default) or the feedforward part only.")
@click.option("--pressure-model", type=click.Choice(_PRESSURE_MODELS),
              help="Pressure model [-]; default empirical (OMNI 2014-2026 days, resampled).")
@click.option("--pressure-file", type=click.Path(path_type=Path),
              help="Pressures [nPa], one per line (samples), or two columns pressure [nPa], CDF [-] (tabulated).")
@click.option("--runs", type=click.IntRange(1, 100_000_000), help="Monte Carlo runs [-] (implies --random-wind).")
@click.option("--seed", type=click.IntRange(0, 2**63 - 1), help="Seed of the Monte Carlo [-]; default 0.")
@click.option("--workers", type=click.IntRange(1, 4096),
              help="Monte Carlo worker processes [-]; default 1 (this process); N > 1 starts a local Dask cluster.")
@click.option("--scheduler", envvar="ESAIL_SCHEDULER", metavar="ADDRESS",
              help="Address of a running Dask scheduler for the Monte Carlo [-] (e.g. tcp://host:8786).")
@click.option("--out", type=click.Path(path_type=Path), default=Path("esail-aep"), show_default=True,
              help="Output directory (replaced whole when the command succeeds).")
@click.option("--quiet", is_flag=True, help="No progress bar.")
def command(scenario: Path | None, case: str | None, workers: int | None, scheduler: str | None, out: Path,
            quiet: bool, **opts: Any) -> None:
    """Hold an L1-type artificial equilibrium point with voltage feedback (Niccolai et al.): a run
    from the insertion error of Eq. (28), circular or elliptic problem, constant or random solar
    wind, or a Monte Carlo over the pressure. Writes summary.json, CSV tables and figures."""
    from ..constants import KM
    from ..errors import InputError
    from ..scenario import parse_scenario
    from .scenario import AepScenario

    if opts.get("pressure_file") is not None and not Path(opts["pressure_file"]).is_file():
        raise InputError(f"--pressure-file = {str(opts['pressure_file'])!r}: no such file")
    data, source, base = _data_from(scenario, case, opts)
    spec = parse_scenario(data, source)
    assert isinstance(spec, AepScenario)
    plan = spec.plan(base)
    if plan.kind != "montecarlo" and (workers is not None or scheduler):
        if workers is not None:
            raise InputError("--workers: only for a Monte Carlo (give --runs N)")
    import matplotlib

    matplotlib.use("Agg")
    from ..io import atomic_output_dir

    summary: dict[str, Any] = {"source": source, "scenario": spec.model_dump(mode="json"), "aep": _aep_summary(plan)}
    if plan.kind == "montecarlo":
        _monte_carlo(plan, summary, workers, scheduler, quiet, out)
        return
    result, constant = _single_run(plan)
    summary["run"] = _run_summary(result)
    with atomic_output_dir(out) as tmp:
        _write_json(tmp / "summary.json", summary)
        _trajectory_csv(tmp / "trajectory.csv", result)
        _figures(tmp, plan, result, constant)
    click.echo(f"AEP rho_sun0 = {plan.aep.rho_sun0:.7f} (a_c0 = {summary['aep']['a_c0_mm_s2']:.6g} mm/s^2), "
               f"k* = {summary['aep']['k_star']:.4f}; {result.feedback.kind} control k1 = {result.feedback.k1:g}, "
               f"k2 = {result.feedback.k2:g}, {result.model} problem")
    click.echo(f"status {result.status}: {result.message}")
    click.echo(f"max distance {result.max_distance / KM:.6g} km at t = {summary['run']['t_max_distance_years']:.4g} years; "
               f"max |delta beta|/beta0 = {100 * result.max_beta_variation:.4f} %")
    click.echo(f"wrote {out}/summary.json, trajectory.csv and figures")


def _single_run(plan: Any) -> tuple[Any, Any]:
    import numpy as np

    from .montecarlo import n_legs_for
    from .closed_loop import simulate
    from .random_wind import simulate_random_wind
    from ..solarwind import pressure_model

    common = {"perturbation": plan.perturbation, "spatial": plan.spatial, "lost_distance": plan.lost_distance}
    if plan.sample_interval is not None:
        common["sample_interval"] = plan.sample_interval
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


def _monte_carlo(plan: Any, summary: dict[str, Any], workers: int | None, scheduler: str | None, quiet: bool,
                 out: Path) -> None:
    from ..constants import AU, DAY, KM, YEAR
    from ..io import atomic_output_dir
    from ..plotting import new_axes
    from ..plotting.equilibria import plot_monte_carlo, plot_radial_history
    from .montecarlo import monte_carlo_run, run_monte_carlo
    from .closed_loop import simulate

    kw: dict[str, Any] = {}
    if plan.sample_interval is not None:
        kw["sample_interval"] = plan.sample_interval
    mc = run_monte_carlo(plan.aep, plan.feedback, plan.law, plan.pressure, runs=plan.runs, seed=plan.seed,
                         duration=plan.duration, leg=plan.leg, perturbation=plan.perturbation,
                         lost_distance=plan.lost_distance, pressure_options=plan.pressure_options,
                         workers=1 if (workers is None and not scheduler) else workers, scheduler=scheduler,
                         progress=not quiet, **kw)
    summary["monte_carlo"] = {
        "status": mc.status, "success": mc.success, "message": mc.message, "runs": mc.runs, "seed": mc.seed,
        "pressure_model": mc.pressure, "mean_distance_km": mc.mean_distance / KM,
        "mean_max_distance_km": mc.mean_max_distance / KM, "global_max_distance_km": mc.global_max_distance / KM,
        "global_max_distance_au": mc.global_max_distance / AU,
        "max_distance_percentiles_km": {str(k): v / KM for k, v in mc.max_distance_percentiles.items()},
        "saturated_fraction": mc.saturated_fraction, "runs_lost": mc.n_lost,
        "max_beta_variation_percent": 100 * mc.max_beta_variation, "voltage_mean_kv": mc.voltage_mean / 1e3,
        "voltage_peak_kv": mc.voltage_peak / 1e3, "elapsed_s": mc.elapsed}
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
    tab = tab.rename(columns=names)
    i_worst = int(mc.table["max_distance"].to_numpy(dtype=float).argmax())
    worst = monte_carlo_run(i_worst, mc)
    const = simulate(plan.aep, plan.feedback, worst.duration, perturbation=plan.perturbation,
                     spatial=worst.spatial, sample_interval=DAY)
    with atomic_output_dir(out) as tmp:
        _write_json(tmp / "summary.json", summary)
        tab.to_csv(tmp / "runs.csv")
        fig, (a, b) = new_axes(2)
        plot_monte_carlo(mc, ax=a)
        plot_radial_history(worst, const, ax=b)
        b.set_title(f"run {i_worst} (largest distance)", fontsize="small")
        fig.savefig(tmp / "montecarlo.png", dpi=110)
    m = summary["monte_carlo"]
    click.echo(f"Monte Carlo: {mc.runs} runs of {plan.duration / YEAR:g} years, legs of {plan.leg / DAY:g} days, "
               f"seed {mc.seed}, pressure {mc.pressure}")
    click.echo(f"status {mc.status}: {mc.message}")
    click.echo(f"mean of the time-mean distances {m['mean_distance_km']:.6g} km; mean of the run maxima "
               f"{m['mean_max_distance_km']:.6g} km; global maximum {m['global_max_distance_km']:.6g} km; "
               f"saturated legs {100 * mc.saturated_fraction:.3f} %")
    click.echo(f"wrote {out}/summary.json, runs.csv and montecarlo.png")
