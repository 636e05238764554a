"""``esail equilibria`` (older name ``esail aep``): an L1-type artificial equilibrium point held by voltage feedback.

Parse (a scenario file with ``analysis = "equilibria"`` or ``"aep"``, a named case, options), run
(:func:`esail.equilibria.analysis.run`), write (:func:`~esail.equilibria.analysis.write_outputs`, into
a directory replaced whole on success), print. Only click, pathlib and the declared quantities are
imported at module level: the ``esail`` command imports this module at every start.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from .quantities import (AEP_QUANTITIES as _A, CONTROL_QUANTITIES as _K, PERTURBATION_QUANTITIES as _D,
                         PRESSURE_MODELS, RANDOM_WIND_QUANTITIES as _W, SIMULATION_QUANTITIES as _S)

#: The scenario table of each command-line option that is a scenario key.
_TABLE_OF = {"a_c0_mm_s2": "aep", "rho_sun0": "aep", "k1": "control", "k2": "control",
             "duration_years": "simulation", "model": "simulation", "eccentricity": "simulation",
             "f0_deg": "simulation", "feedforward": "simulation", "spatial": "simulation",
             "dz_km": "perturbation", "dvz_m_s": "perturbation", "V0_kv": "random_wind", "V_max_kv": "random_wind",
             "leg_days": "random_wind", "cap": "random_wind", "runs": "monte_carlo", "seed": "monte_carlo"}


def _from_case(data: dict[str, Any], case: str) -> None:
    """Apply a named case to the scenario data (the point; for the random-wind case also the wind,
    the span, the runs and the perturbation of AEP Sec. IV-C)."""
    from ..cases import get_case
    from ..constants import DAY, KM, KV, MM_S2, YEAR

    p = dict(get_case(case, kind="equilibria").params)
    data["aep"] = {"a_c0_mm_s2": p["a_c0"] / MM_S2, "mass_ratio": p["mass_ratio"]}
    if "V0" in p:
        data["random_wind"] = {**data.get("random_wind", {}), "V0_kv": p["V0"] / KV, "V_max_kv": p["V_max"] / KV,
                               "leg_days": p["leg"] / DAY}
        data.setdefault("simulation", {})["duration_years"] = p["duration"] / YEAR
        data["monte_carlo"] = {**data.get("monte_carlo", {}), "runs": int(p["runs"])}
        data["perturbation"] = {"dx_km": p["perturbation_position"] / KM, "dy_km": p["perturbation_position"] / KM,
                                "dvx_m_s": p["perturbation_velocity"], "dvy_m_s": p["perturbation_velocity"]}


def _pressure(data: dict[str, Any], o: dict[str, Any]) -> None:
    """The random-wind table that the wind options imply, and the pressure model of the options."""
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


def _data_from(scenario: Path | None, case: str | None, opts: dict[str, Any]) -> tuple[dict[str, Any], str, str | None]:
    """Scenario data: the file, then the case, then the options (later ones win); with the source
    to name in messages and the directory of relative file paths."""
    from ..cli_common import scenario_data
    from ..errors import InputError

    command = click.get_current_context().info_name
    data, source = scenario_data("equilibria", scenario, None, {}, table="aep", command=command)
    base = None if scenario is None else str(Path(scenario).resolve().parent)
    if case is not None:
        _from_case(data, case)
        source = f"case {case}"
    o = {k: v for k, v in opts.items() if v is not None and v is not False}
    if "seed" in o and "runs" not in o and "monte_carlo" not in data:
        raise InputError("--seed: only for a Monte Carlo (give --runs N)")
    if "a_c0_mm_s2" in o or "rho_sun0" in o:
        data["aep"] = {k: v for k, v in data.get("aep", {}).items() if k == "mass_ratio"}
    for key, table in _TABLE_OF.items():
        if key in opts and opts[key] is not None:
            data.setdefault(table, {})[key] = opts[key]
            source = "command line"
    _pressure(data, o)
    if o.get("pressure_file"):
        base = None
    if "aep" not in data:
        raise InputError("no equilibrium point: give a scenario file, --case, --a-c0-mm-s2 or --rho-sun0")
    if "random_wind" in data and "duration_years" not in data.get("simulation", {}) and scenario is None:
        data.setdefault("simulation", {})["duration_years"] = 10.0   # the paper's random-wind span
    return data, source, base


def _print_run(r: Any, summary: dict[str, Any], out: Path) -> None:
    from ..constants import KM

    a = summary["aep"]
    click.echo(f"AEP rho_sun0 = {a['rho_sun0']:.7f} (a_c0 = {a['a_c0_mm_s2']:.6g} mm/s^2), "
               f"k* = {a['k_star']:.4f}; {r.feedback.kind} control k1 = {r.feedback.k1:g}, "
               f"k2 = {r.feedback.k2:g}, {r.model} problem")
    click.echo(f"status {r.status}: {r.message}")
    click.echo(f"max distance {r.max_distance / KM:.6g} km at t = {summary['run']['t_max_distance_years']:.4g} years; "
               f"max |delta beta|/beta0 = {100 * r.max_beta_variation:.4f} %")
    click.echo(f"wrote {out}/summary.json, trajectory.csv and figures")


def _print_monte_carlo(run_: Any, out: Path) -> None:
    from ..constants import DAY, YEAR

    mc, plan, m = run_.monte_carlo, run_.plan, run_.summary["monte_carlo"]
    click.echo(f"Monte Carlo: {mc.runs} runs of {plan.duration / YEAR:g} years, legs of {plan.leg / DAY:g} days, "
               f"seed {mc.seed}, pressure {mc.pressure}")
    click.echo(f"status {mc.status}: {mc.message}")
    click.echo(f"mean of the time-mean distances {m['mean_distance_km']:.6g} km; mean of the run maxima "
               f"{m['mean_max_distance_km']:.6g} km; global maximum {m['global_max_distance_km']:.6g} km; "
               f"saturated legs {100 * mc.saturated_fraction:.3f} %")
    click.echo(f"wrote {out}/summary.json, runs.csv and montecarlo.png")


@click.command("equilibria")
@click.argument("scenario", required=False, type=click.Path(path_type=Path))
@click.option("--case", help="A named AEP preset [-] (see `esail cases --kind equilibria`): aep-0.1, aep-0.3, "
                             "aep-1, aep-random-wind.")
@_A["a_c0_mm_s2"].option()
@_A["rho_sun0"].option()
@_K["k1"].option(default_text="5")
@_K["k2"].option(default_text="0")
@_S["duration_years"].option(default_text="50 (10 with a random wind)")
@_S["model"].option(default_text="circular")
@_S["eccentricity"].option(default_text="0.0167086")
@_S["f0_deg"].option(default_text="0 (perihelion)")
@click.option("--feedforward/--no-feedforward", default=None,
              help="Elliptic model: add the nominal beta0/r(f) that holds the pulsating AEP [-]; default off.")
@click.option("--spatial/--planar", default=None, help="3-D motion [-]; default: when the perturbation has z parts.")
@_D["dz_km"].option(default_text="0")
@_D["dvz_m_s"].option(default_text="0")
@click.option("--random-wind", is_flag=True, help="Random solar-wind pressure on each leg (AEP Sec. III-B) [-].")
@_W["V0_kv"].option("--v0-kv", default_text="25")
@_W["V_max_kv"].option("--v-max-kv", default_text="80")
@_W["leg_days"].option(default_text="1")
@_W["cap"].option(default_text="total")
@click.option("--pressure-model", type=click.Choice(list(PRESSURE_MODELS)),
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
    from ..errors import InputError
    from ..io import atomic_output_dir
    from ..scenario import parse_scenario
    from .analysis import run, write_outputs

    if opts.get("pressure_file") is not None and not Path(opts["pressure_file"]).is_file():
        raise InputError(f"--pressure-file = {str(opts['pressure_file'])!r}: no such file")
    data, source, base = _data_from(scenario, case, opts)
    spec = parse_scenario(data, source)
    if spec.monte_carlo is None and workers is not None:
        raise InputError("--workers: only for a Monte Carlo (give --runs N)")
    result = run(spec, source=source, base=base, workers=workers, scheduler=scheduler, progress=not quiet)
    with atomic_output_dir(out) as tmp:
        write_outputs(result, tmp)
    if result.monte_carlo is not None:
        _print_monte_carlo(result, out)
    else:
        _print_run(result.result, result.summary, out)
